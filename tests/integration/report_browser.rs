//! Report in a real browser: headless Chromium renders the page of `report::sample_report`,
//! takes a screenshot (kept at `<target>/report-screenshot.png` for CI), dumps the DOM and
//! logs console messages.
//!
//! Chromium is `GEARCM_CHROMIUM`, else `chromium` or `chromium-browser` on `PATH`. Without it
//! the test is skipped outside CI and fails in CI (`.ci/run` installs Debian's `chromium`).
//!
//! Console errors: with `--enable-logging=stderr --v=0`, Chromium 156 (Debian bookworm) writes
//! every console message of the page to stderr as a line like
//! `[pid:tid:time:INFO:CONSOLE:2] "Uncaught ReferenceError: f is not defined", source: file:///... (2)`,
//! at INFO whatever the console level (console.error and uncaught exceptions included), and a
//! failed resource load the same way. The report has no script and loads nothing, so any
//! `:CONSOLE` line is a failure. That this detection works is checked on every run with a
//! control page that does log an error and throw: if Chromium stopped logging console
//! messages this way, the control would fail rather than the check pass silently.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use gearcm::report::render_html;

use super::report::sample_report;

/// Longest a Chromium run may take before it is killed (a hung browser must not hang CI).
const CHROMIUM_TIMEOUT: Duration = Duration::from_secs(60);

/// Window size of the screenshot (px); the PNG must have exactly these dimensions.
const WINDOW_WIDTH_PX: u32 = 1280;
const WINDOW_HEIGHT_PX: u32 = 2000;

/// The Chromium executable, or `None` (skip) outside CI; panics in CI when there is none.
fn chromium() -> Option<PathBuf> {
    if let Some(path) = std::env::var_os("GEARCM_CHROMIUM") {
        return Some(PathBuf::from(path));
    }
    let found = std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .flat_map(|dir| ["chromium", "chromium-browser"].map(|name| dir.join(name)))
            .find(|candidate| candidate.is_file())
    });
    if found.is_none() {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI is set but no chromium was found (GEARCM_CHROMIUM, chromium, chromium-browser): \
             .ci/run must install Debian's chromium"
        );
        eprintln!(
            "skipping report_browser: no chromium (set GEARCM_CHROMIUM or install Debian's \
             chromium; CI does)"
        );
    }
    found
}

/// The cargo target directory: `CARGO_TARGET_DIR`, else the one holding this test binary
/// (`<target>/<profile>/deps/<binary>`), else `<crate>/target`.
fn target_dir() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    if let Some(dir) = std::env::var_os("CARGO_TARGET_DIR") {
        return manifest.join(dir);
    }
    let exe = std::env::current_exe().ok();
    exe.as_deref()
        .and_then(Path::parent)
        .filter(|deps| deps.file_name() == Some("deps".as_ref()))
        .and_then(Path::parent)
        .and_then(Path::parent)
        .map(Path::to_path_buf)
        .unwrap_or_else(|| manifest.join("target"))
}

/// What one Chromium run printed.
struct Run {
    stdout: String,
    stderr: String,
}

/// Runs headless Chromium on `page` with `extra` arguments, killing it after
/// [`CHROMIUM_TIMEOUT`]; panics if it fails or times out.
fn run_chromium(chromium: &Path, work: &Path, name: &str, page: &Path, extra: &[String]) -> Run {
    let stdout_path = work.join(format!("{name}.stdout"));
    let stderr_path = work.join(format!("{name}.stderr"));
    // Each run has a fresh profile, so parallel runs do not share a profile lock.
    let profile = work.join(format!("profile-{name}"));
    let _ = std::fs::remove_dir_all(&profile);
    let mut child = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--no-default-browser-check",
            "--disable-extensions",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(format!("file://{}", page.display()))
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&stdout_path).unwrap())
        .stderr(std::fs::File::create(&stderr_path).unwrap())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {}: {e}", chromium.display()));
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > CHROMIUM_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "chromium ({name}) did not finish within {CHROMIUM_TIMEOUT:?}; stderr in {}",
                stderr_path.display()
            );
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let _ = std::fs::remove_dir_all(&profile);
    let run = Run {
        stdout: std::fs::read_to_string(&stdout_path).unwrap(),
        stderr: std::fs::read_to_string(&stderr_path).unwrap(),
    };
    assert!(
        status.success(),
        "chromium ({name}) exited with {status}: {}",
        run.stderr
    );
    run
}

/// The console lines of a Chromium stderr log.
fn console_lines(stderr: &str) -> Vec<&str> {
    stderr.lines().filter(|l| l.contains(":CONSOLE")).collect()
}

#[test]
fn report_renders_in_headless_chromium_without_console_errors() {
    let Some(chromium) = chromium() else {
        return;
    };
    let target = target_dir();
    let work = target.join("report-browser");
    std::fs::create_dir_all(&work).unwrap();
    let page = work.join("report.html");
    std::fs::write(&page, render_html(&sample_report())).unwrap();
    let page = page.canonicalize().unwrap();

    // Control: a page that logs an error and throws must show up as console lines.
    let control = work.join("control.html");
    std::fs::write(
        &control,
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>control</title></head>\
         <body><p>control</p><script>console.error(\"gearcm-control-error\");\
         gearcmUndefinedFunction();</script></body></html>",
    )
    .unwrap();
    let control = control.canonicalize().unwrap();
    let run = run_chromium(
        &chromium,
        &work,
        "control",
        &control,
        &["--dump-dom".into()],
    );
    let lines = console_lines(&run.stderr);
    assert!(
        lines.iter().any(|l| l.contains("gearcm-control-error")),
        "the control page's console.error was not logged as a CONSOLE line: the console \
         check would be blind. stderr:\n{}",
        run.stderr
    );
    assert!(
        lines.iter().any(|l| l.contains("Uncaught ReferenceError")),
        "the control page's exception was not logged as a CONSOLE line. stderr:\n{}",
        run.stderr
    );

    // Screenshot, kept where CI collects it.
    let screenshot = target.join("report-screenshot.png");
    let _ = std::fs::remove_file(&screenshot);
    let run = run_chromium(
        &chromium,
        &work,
        "screenshot",
        &page,
        &[
            format!("--screenshot={}", screenshot.display()),
            format!("--window-size={WINDOW_WIDTH_PX},{WINDOW_HEIGHT_PX}"),
        ],
    );
    assert!(
        console_lines(&run.stderr).is_empty(),
        "console messages while rendering the report: {:?}",
        console_lines(&run.stderr)
    );
    let png = std::fs::read(&screenshot).expect("chromium wrote no screenshot");
    // PNG signature (PNG spec, section 5.2) and the IHDR chunk's width and height (big-endian
    // u32 at bytes 16..20 and 20..24), which must be the requested window size.
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "not a PNG");
    assert_eq!(&png[12..16], b"IHDR");
    let width = u32::from_be_bytes(png[16..20].try_into().unwrap());
    let height = u32::from_be_bytes(png[20..24].try_into().unwrap());
    assert_eq!((width, height), (WINDOW_WIDTH_PX, WINDOW_HEIGHT_PX));
    // A blank page of this size compresses to a few kB; text, tables and plots make it larger.
    assert!(png.len() > 20_000, "screenshot is only {} bytes", png.len());

    // The DOM as the browser built it: the sections and plots of the input survived parsing
    // (3 logs, 2 channels and 7 plots in sample_report, as counted in report.rs).
    let run = run_chromium(&chromium, &work, "dom", &page, &["--dump-dom".into()]);
    assert!(
        console_lines(&run.stderr).is_empty(),
        "{:?}",
        console_lines(&run.stderr)
    );
    let dom = run.stdout;
    assert_eq!(dom.matches("id=\"summary\"").count(), 1, "summary section");
    assert_eq!(
        dom.matches("<section class=\"log\"").count(),
        3,
        "log sections"
    );
    assert_eq!(
        dom.matches("<section class=\"channel\"").count(),
        2,
        "channel sections"
    );
    assert_eq!(dom.matches("<svg").count(), 7, "plots");
    assert_eq!(dom.matches("</svg>").count(), 7, "plots closed");
    assert!(dom.contains("class=\"not-analysed\""));
    assert!(
        !dom.contains("<script"),
        "the escaped strings must not become a script"
    );
    // The hostile string reached the DOM three times as text (report.rs places it in an
    // evidence item, a feature cell and a legend): the HTML serialisation of a text node
    // (HTML Living Standard, "escaping a string", attribute mode off) writes & < > as
    // references and leaves the quotes alone.
    let as_text = "&lt;script&gt;alert(\"x\")&lt;/script&gt; &amp; 'q'";
    assert_eq!(
        dom.matches(as_text).count(),
        3,
        "hostile string as text in the DOM"
    );
}
