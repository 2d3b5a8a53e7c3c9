//! Shared helpers of the integration tests.

/// The Python interpreter of the reference checks (`GEARCM_PYTHON`, set by `.ci/run` to its
/// venv). `None` skips the calling test outside CI; in CI a missing interpreter is a failure.
pub fn reference_python(test: &str) -> Option<String> {
    match std::env::var("GEARCM_PYTHON") {
        Ok(python) => Some(python),
        Err(_) if std::env::var_os("CI").is_none() => {
            eprintln!(
                "skipping {test}: set GEARCM_PYTHON to a Python with the packages of \
                 tests/python/requirements.txt (CI sets it)"
            );
            None
        }
        Err(_) => panic!("CI is set but GEARCM_PYTHON is not: .ci/run must create the venv"),
    }
}

/// The eight files of the NREL/OpenEI "Gearbox Fault Diagnosis Data" set that the GFD tests
/// read (healthy `h30hz*` and broken tooth `b30hz*` at loads 0, 30, 60 and 90 %; also on Kaggle
/// as brjapon/gearbox-fault-diagnosis).
pub const GFD_FILES: [&str; 8] = [
    "h30hz0", "h30hz30", "h30hz60", "h30hz90", "b30hz0", "b30hz30", "b30hz60", "b30hz90",
];

/// The folder of the GFD files (`GEARCM_GFD_DIR`, set by `.ci/run`). `None` skips the calling
/// test's GFD part outside CI; in CI an unset variable is a failure, and so is a folder without
/// all eight files anywhere.
pub fn gfd_dir(test: &str) -> Option<std::path::PathBuf> {
    let Some(dir) = std::env::var_os("GEARCM_GFD_DIR") else {
        if std::env::var_os("CI").is_some() {
            panic!(
                "{test}: CI is set but GEARCM_GFD_DIR is not: .ci/run must point it at the GFD files"
            );
        }
        eprintln!(
            "{test}: GEARCM_GFD_DIR is not set, the GFD part is skipped (set it to a folder with \
             the GFD *.csv.gz files; CI sets it)"
        );
        return None;
    };
    let dir = std::path::PathBuf::from(dir);
    for f in GFD_FILES {
        assert!(
            dir.join(format!("{f}.csv.gz")).is_file(),
            "{test}: GEARCM_GFD_DIR={}: {f}.csv.gz is missing",
            dir.display()
        );
    }
    Some(dir)
}

/// A command's stdout as the one JSON object `--json` promises; panics with stdout and stderr
/// when it is not.
pub fn json(out: &std::process::Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not one JSON object ({e}): {}\nstderr: {}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    })
}

/// Names of the files under `dir`, relative to it, `/`-separated, sorted.
pub fn files_under(dir: &std::path::Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else {
                let rel = path.strip_prefix(dir).unwrap();
                let parts: Vec<&str> = rel.iter().map(|p| p.to_str().unwrap()).collect();
                out.push(parts.join("/"));
            }
        }
    }
    out.sort();
    out
}

/// The gearcm binary under test.
pub fn gearcm() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_gearcm"))
}

/// The checkout (the working directory of [`run_in_root`]).
pub fn root() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// An empty folder of the temporary directory for one test of `module`.
pub fn fresh_dir(module: &str, test: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("gearcm-{module}-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// gearcm run with `args` in the checkout, to its end.
pub fn run_in_root(args: &[&std::ffi::OsStr]) -> std::process::Output {
    gearcm().current_dir(root()).args(args).output().unwrap()
}

/// A command's stderr as text.
pub fn stderr_of(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}
