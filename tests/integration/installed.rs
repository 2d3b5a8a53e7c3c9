//! gearcm away from its checkout: the datasets compiled into the binary (`gearcm demo` from
//! any directory) and `gearcm datasets export`.

use std::path::PathBuf;
use std::process::Command;

use crate::support::{files_under, json};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A new empty folder `name` under the system's temporary folder, which is outside the checkout.
fn empty_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gearcm-installed-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let dir = dir.canonicalize().unwrap();
    assert!(
        !dir.starts_with(root().canonicalize().unwrap()),
        "{} is inside the checkout: set TMPDIR elsewhere",
        dir.display()
    );
    dir
}

/// `gearcm demo` run by an installed binary from an empty directory outside the checkout
/// writes the report, and tells the bundled sweeps' classes apart.
///
/// The installed binary is a copy of the one cargo built for the tests, placed in an empty
/// folder of its own: that is what `cargo install --path .` does (build, then copy the
/// executable into `~/.cargo/bin`). A real `cargo install` would cost a whole release build of
/// gearcm and its dependencies in CI, so the test copies instead; nothing of the checkout is
/// reachable from either folder.
#[test]
fn demo_runs_from_an_empty_directory_with_an_installed_binary() {
    let bin = empty_dir("bin").join("gearcm");
    std::fs::copy(env!("CARGO_BIN_EXE_gearcm"), &bin).unwrap();
    let cwd = empty_dir("cwd");
    let o = Command::new(&bin)
        .current_dir(&cwd)
        .args(["demo", "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j = json(&o);
    // The default output folder, relative to the working directory.
    let report = cwd.join(j["report"].as_str().unwrap());
    assert_eq!(report, cwd.join("gearcm-demo/report.html"));
    let html = std::fs::read_to_string(&report).unwrap();
    assert!(
        html.contains("demo-fleet.toml"),
        "the report names the fleet sweep"
    );
    // The truth is in the bundled sweeps: demo-faults.toml is [none, crack 2 mm, crack 3.5 mm,
    // spall, broken tooth]; demo-mods.toml is pinion shift [0, 0.3] x relief [0, 20 um], the
    // first being the as-designed pair.
    let expect = [
        ("check-faults/log-0000.mcap", "healthy"),
        ("check-faults/log-0001.mcap", "root_crack"),
        ("check-faults/log-0002.mcap", "root_crack"),
        ("check-faults/log-0003.mcap", "spall"),
        ("check-faults/log-0004.mcap", "broken_tooth"),
        ("check-mods/log-0000.mcap", "healthy"),
        ("check-mods/log-0001.mcap", "modification_deviation"),
        ("check-mods/log-0002.mcap", "modification_deviation"),
        ("check-mods/log-0003.mcap", "modification_deviation"),
    ];
    let logs = j["logs"].as_array().unwrap();
    assert_eq!(logs.len(), expect.len());
    for (file, finding) in expect {
        let l = logs
            .iter()
            .find(|l| l["file"].as_str().unwrap().ends_with(file))
            .unwrap_or_else(|| panic!("{file} missing"));
        assert_eq!(l["finding"], finding, "{file}: {l}");
        assert_eq!(l["status"] == "ok", finding == "healthy", "{file}: {l}");
    }
    assert_eq!(j["analysis_logs"].as_array().unwrap().len(), expect.len());
    std::fs::remove_dir_all(bin.parent().unwrap()).unwrap();
    std::fs::remove_dir_all(&cwd).unwrap();
}

/// `gearcm datasets export DIR` writes exactly the files of `datasets/`, byte for byte, refuses
/// to overwrite them without `--force`, and the exported scenarios find their gear files.
#[test]
fn datasets_export_writes_the_datasets_folder() {
    let gearcm = || Command::new(env!("CARGO_BIN_EXE_gearcm"));
    let cwd = empty_dir("export");
    let o = gearcm()
        .current_dir(&cwd)
        .args(["datasets", "export", "mine", "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let datasets = root().join("datasets");
    let names = files_under(&datasets);
    assert_eq!(files_under(&cwd.join("mine")), names);
    for name in &names {
        assert_eq!(
            std::fs::read(cwd.join("mine").join(name)).unwrap(),
            std::fs::read(datasets.join(name)).unwrap(),
            "{name}"
        );
    }
    let listed: Vec<String> = json(&o)["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap().to_string())
        .collect();
    let expected: Vec<String> = names.iter().map(|n| format!("mine/{n}")).collect();
    assert_eq!(listed, expected);

    // Again: every file exists, so nothing is written and the error names one and --force.
    let mine = cwd.join("mine/sweeps/small.toml");
    std::fs::write(&mine, "# my own sweep\n").unwrap();
    let o = gearcm()
        .current_dir(&cwd)
        .args(["datasets", "export", "mine"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("mine/gears/fzg-c-16-24.toml"), "{stderr}");
    assert!(stderr.contains("--force"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&mine).unwrap(), "# my own sweep\n");
    let o = gearcm()
        .current_dir(&cwd)
        .args(["datasets", "export", "mine", "--force"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read(&mine).unwrap(),
        std::fs::read(datasets.join("sweeps/small.toml")).unwrap()
    );

    // The exported scenario names its gear file by "../gears/...": it resolves in the copy.
    let o = gearcm()
        .current_dir(&cwd)
        .args([
            "simulate",
            "--scenario",
            "mine/scenarios/seed000-healthy.toml",
            "--duration-s",
            "0.2",
            "--out",
            "healthy.mcap",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(cwd.join("healthy.mcap").is_file());
    std::fs::remove_dir_all(&cwd).unwrap();
}

#[test]
fn the_bundle_is_exactly_the_datasets_folder() {
    // The reference is the source tree itself: a file added to or removed from datasets/
    // without the list in io/bundled.rs changing fails here.
    let dir = root().join("datasets");
    let names: Vec<&str> = gearcm::io::bundled::FILES.iter().map(|(n, _)| *n).collect();
    assert_eq!(names, files_under(&dir));
    for (name, text) in gearcm::io::bundled::FILES {
        assert_eq!(
            *text,
            std::fs::read_to_string(dir.join(name)).unwrap(),
            "{name}"
        );
    }
}
