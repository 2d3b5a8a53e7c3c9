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
