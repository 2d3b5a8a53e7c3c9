//! `gearcm serve` as a real process: the built binary started on 127.0.0.1:0 (its address read
//! from the JSON line it prints), logs dropped into its inbox as a logger drops them
//! (`*.part`, then a rename), answers read over HTTP.
//!
//! The expected values come from elsewhere than the service: the batch commands
//! `gearcm features` and `gearcm compare` over the same logs (the same library stages, run as a
//! different program over all logs at once), a clean run of the service (for the crash test),
//! the logs themselves (their count), DuckDB's read of the lake and prometheus_client's
//! OpenMetrics parser (`tests/python/serve_check.py`, run with `$GEARCM_PYTHON`), and the
//! OpenAPI document checked with `jsonschema` (same script).

use std::collections::{BTreeMap, BTreeSet};
use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use gearcm::io::table::{Column, Table};

use crate::support::{fresh_dir, gearcm, json, reference_python, root, stderr_of};

/// Feature window of these tests (s): two windows per 0.5 s log and channel.
const WINDOW_S: &str = "0.25";

/// The logs and the baseline of every test, made once.
struct Fixture {
    baseline: PathBuf,
    logs: Vec<PathBuf>,
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn run_ok(cwd: &Path, args: &[&str]) -> serde_json::Value {
    let out = gearcm()
        .current_dir(cwd)
        .args(args)
        .arg("--json")
        .output()
        .unwrap();
    assert!(out.status.success(), "gearcm {args:?}: {}", stderr_of(&out));
    json(&out)
}

/// 24 logs of 0.5 s of the seed 000 pair at its design point (healthy, cracks, spalls, broken
/// teeth drawn at random), and a baseline of two healthy 2 s logs of other seeds.
fn fixture() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| {
        let dir = fresh_dir("serve", "fixture");
        let base = root().join("datasets/scenarios/seed000-healthy.toml");
        let sweep = dir.join("sweep.toml");
        std::fs::write(
            &sweep,
            format!(
                "name = \"serve\"\nbase = \"{}\"\nseed = 41\nduration_s = 0.5\n\n[random]\n\
                 draws = 24\nfault_kind = [\"none\", \"root_crack\", \"spall\", \"broken_tooth\"]\n\
                 crack_depth_mm = [0.5, 3.0]\nspall_width_mm = [5.0, 30.0]\nspall_length_mm = [1.0, 3.0]\n\
                 lost_height_mm = [1.0, 5.0]\n",
                base.display()
            ),
        )
        .unwrap();
        let generated = dir.join("generated");
        run_ok(&dir, &["generate", "--sweep", s(&sweep), "--out", s(&generated)]);
        let mut logs: Vec<PathBuf> = crate::support::files_under(&generated)
            .into_iter()
            .filter(|f| f.ends_with(".mcap"))
            .map(|f| generated.join(f))
            .collect();
        logs.sort();
        assert_eq!(logs.len(), 24, "{logs:?}");
        let mut healthy = Vec::new();
        for seed in ["21", "22"] {
            let out = dir.join(format!("healthy-{seed}.mcap"));
            run_ok(
                &root(),
                &[
                    "simulate", "--scenario", s(&base), "--seed", seed, "--duration-s", "2",
                    "--out", s(&out),
                ],
            );
            healthy.push(out);
        }
        let features = dir.join("healthy.parquet");
        run_ok(
            &root(),
            &[
                "features", s(&healthy[0]), s(&healthy[1]), "--window-s", WINDOW_S, "--out",
                s(&features),
            ],
        );
        let baseline = dir.join("baseline.json");
        run_ok(
            &root(),
            &[
                "baseline", s(&features), "--gear", "datasets/gears/spur-22-133.toml", "--out",
                s(&baseline),
            ],
        );
        Fixture { baseline, logs }
    })
}

/// Copies `from` into the inbox as `rel` the way a logger does: `rel.part`, then a rename.
fn drop_log(inbox: &Path, rel: &str, from: &Path) {
    let to = inbox.join(rel);
    std::fs::create_dir_all(to.parent().unwrap()).unwrap();
    let part = inbox.join(format!("{rel}.part"));
    std::fs::copy(from, &part).unwrap();
    std::fs::rename(&part, &to).unwrap();
}

/// The inbox name of log `i`: assets gb-a, gb-b, gb-c in turn.
fn inbox_name(i: usize) -> String {
    format!("gb-{}/log-{i:03}.mcap", ["a", "b", "c"][i % 3])
}

/// A running service.
struct Server {
    child: Child,
    addr: String,
}

impl Server {
    /// Starts `gearcm serve` on 127.0.0.1:0 with `args` and reads its address.
    fn start(dir: &Path, args: &[&str]) -> Server {
        let log = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(dir.join("serve.stderr"))
            .unwrap();
        let settle: &[&str] = if args.contains(&"--settle-s") {
            &[]
        } else {
            &["--settle-s", "0.3"]
        };
        let mut child = gearcm()
            .args([
                "serve",
                "--listen",
                "127.0.0.1:0",
                "--poll-interval-s",
                "0.2",
            ])
            .args(["--window-s", WINDOW_S])
            .args(settle)
            .args(args)
            .env("GEARCM_LOG", "info")
            .stdout(Stdio::piped())
            .stderr(log)
            .spawn()
            .unwrap();
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        let v: serde_json::Value = serde_json::from_str(&line).unwrap_or_else(|e| {
            let _ = child.kill();
            panic!(
                "not the JSON line of the address ({e}): {line:?}; stderr: {}",
                std::fs::read_to_string(dir.join("serve.stderr")).unwrap_or_default()
            )
        });
        let addr = v["listen"].as_str().unwrap().to_string();
        assert!(addr.starts_with("127.0.0.1:"), "{addr}");
        Server { child, addr }
    }

    fn get(&self, path: &str) -> Response {
        http(&self.addr, "GET", path)
    }

    fn status(&self) -> serde_json::Value {
        serde_json::from_str(&self.get("/api/v1/status").body).unwrap()
    }

    /// Waits until `n` inputs are analysed (panics with the status after `timeout`).
    fn wait_analysed(&self, n: u64, timeout: Duration) -> serde_json::Value {
        let t0 = Instant::now();
        loop {
            let st = self.status();
            if st["analysed"]["files"].as_u64() == Some(n) && st["backlog_files"] == 0 {
                return st;
            }
            assert!(
                t0.elapsed() < timeout,
                "not {n} analysed in {timeout:?}: {st:#}"
            );
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    fn signal(&self, sig: &str) {
        let ok = Command::new("kill")
            .args([sig, &self.child.id().to_string()])
            .status()
            .unwrap();
        assert!(ok.success());
    }

    /// SIGTERM, then its exit code and how long it took.
    fn terminate(mut self) -> (Option<i32>, Duration) {
        let t0 = Instant::now();
        self.signal("-TERM");
        let status = self.child.wait().unwrap();
        (status.code(), t0.elapsed())
    }

    fn kill(mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// An HTTP response.
#[derive(Debug, Clone)]
struct Response {
    status: u16,
    content_type: String,
    body: String,
}

/// One HTTP/1.1 request with `Connection: close`.
fn http(addr: &str, method: &str, path: &str) -> Response {
    let mut stream = std::net::TcpStream::connect(addr).unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(30)))
        .unwrap();
    write!(
        stream,
        "{method} {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\nContent-Length: 0\r\n\r\n"
    )
    .unwrap();
    let mut raw = Vec::new();
    stream.read_to_end(&mut raw).unwrap();
    let text = String::from_utf8(raw).unwrap();
    let (head, body) = text.split_once("\r\n\r\n").unwrap();
    let status = head.split(' ').nth(1).unwrap().parse().unwrap();
    let content_type = head
        .lines()
        .find_map(|l| {
            let (k, v) = l.split_once(':')?;
            k.eq_ignore_ascii_case("content-type")
                .then(|| v.trim().to_string())
        })
        .unwrap_or_default();
    Response {
        status,
        content_type,
        body: body.to_string(),
    }
}

/// A lake row's key: asset, file, channel and the bits of the window start.
type Key = (String, String, String, u64);

/// A row: its cells by column name.
type Row = Vec<(String, Cell)>;

/// The rows of every part under `lake/dataset`, keyed by (asset, file, channel, window start
/// bits); panics on a key seen twice.
fn lake_rows(lake: &Path, dataset: &str) -> BTreeMap<Key, Row> {
    let mut out = BTreeMap::new();
    let top = lake.join(dataset);
    if !top.exists() {
        return out;
    }
    for rel in crate::support::files_under(&top) {
        assert!(rel.ends_with(".parquet"), "not a part: {dataset}/{rel}");
        let asset = rel
            .split('/')
            .next()
            .unwrap()
            .trim_start_matches("asset_id=")
            .to_string();
        let t = Table::read(&top.join(&rel)).unwrap();
        for i in 0..t.rows() {
            let row: Vec<(String, Cell)> = t
                .columns
                .iter()
                .map(|(n, c)| (n.clone(), cell(c, i)))
                .collect();
            let text = |k: &str| match &row.iter().find(|(n, _)| n == k).unwrap().1 {
                Cell::Text(s) => s.clone(),
                other => panic!("{k}: {other:?}"),
            };
            let start = match row.iter().find(|(n, _)| n == "window_start_s").unwrap().1 {
                Cell::Num(x) => x.to_bits(),
                ref other => panic!("window_start_s: {other:?}"),
            };
            let key = (asset.clone(), text("file"), text("channel"), start);
            assert!(
                out.insert(key.clone(), row).is_none(),
                "{dataset}: two rows of {key:?}"
            );
        }
    }
    out
}

/// A cell: numbers as f64 (counts are exact below 2^53), text as is, null as None.
#[derive(Debug, Clone, PartialEq)]
enum Cell {
    Num(f64),
    Text(String),
    Null,
}

fn cell(c: &Column, i: usize) -> Cell {
    match c {
        Column::F64(v) if v[i].is_nan() => Cell::Null,
        Column::F64(v) => Cell::Num(v[i]),
        Column::U64(v) => Cell::Num(v[i] as f64),
        Column::I64(v) => Cell::Num(v[i] as f64),
        Column::OptI64(v) => v[i].map_or(Cell::Null, |x| Cell::Num(x as f64)),
        Column::Str(v) => Cell::Text(v[i].clone()),
    }
}

/// Every file under `dir` with its bytes (hidden ones too: a temporary would show).
fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    crate::support::files_under(dir)
        .into_iter()
        .filter(|f| f != "_serve/writable")
        .map(|f| {
            let bytes = std::fs::read(dir.join(&f)).unwrap();
            (f, bytes)
        })
        .collect()
}

/// The service's lake for the first `n` logs, each dropped into a fresh inbox.
fn clean_run(name: &str, n: usize) -> PathBuf {
    let f = fixture();
    let dir = fresh_dir("serve", name);
    let (inbox, lake) = (dir.join("inbox"), dir.join("lake"));
    std::fs::create_dir_all(&inbox).unwrap();
    for (i, log) in f.logs.iter().take(n).enumerate() {
        drop_log(&inbox, &inbox_name(i), log);
    }
    let server = Server::start(
        &dir,
        &[
            "--inbox",
            s(&inbox),
            "--lake",
            s(&lake),
            "--baseline",
            s(&f.baseline),
        ],
    );
    server.wait_analysed(n as u64, Duration::from_secs(120));
    let (code, _) = server.terminate();
    assert_eq!(code, Some(0));
    lake
}

/// Numbers equal to 1e-12 relative (both runs compute the same operations in the same order, so
/// any difference would be a different computation, not rounding), the rest exactly.
fn assert_close(what: &str, a: &Cell, b: &Cell) {
    match (a, b) {
        (Cell::Num(x), Cell::Num(y)) => assert!(
            (x - y).abs() <= 1e-12 * x.abs().max(y.abs()),
            "{what}: {x} vs {y}"
        ),
        _ => assert_eq!(a, b, "{what}"),
    }
}

/// JSON values equal, numbers to 1e-12 relative (as [`assert_close`]).
fn json_close(what: &str, a: &serde_json::Value, b: &serde_json::Value) {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => assert_close(
            what,
            &Cell::Num(x.as_f64().unwrap()),
            &Cell::Num(y.as_f64().unwrap()),
        ),
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{what}");
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                json_close(&format!("{what}[{i}]"), u, v);
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(
                x.keys().collect::<Vec<_>>(),
                y.keys().collect::<Vec<_>>(),
                "{what}"
            );
            for (k, u) in x {
                json_close(&format!("{what}.{k}"), u, &y[k]);
            }
        }
        _ => assert_eq!(a, b, "{what}"),
    }
}

#[test]
fn lake_rows_and_verdicts_equal_batch_features_and_compare() {
    let f = fixture();
    let n = 6;
    let lake = clean_run("batch", n);
    let dir = lake.parent().unwrap().to_path_buf();
    let inbox = dir.join("inbox");
    let names: Vec<String> = (0..n).map(inbox_name).collect();
    let mut args: Vec<&str> = vec!["features"];
    args.extend(names.iter().map(String::as_str));
    let batch_features = dir.join("batch-features.parquet");
    args.extend(["--window-s", WINDOW_S, "--out", s(&batch_features)]);
    run_ok(&inbox, &args);
    let mut args: Vec<&str> = vec!["compare"];
    args.extend(names.iter().map(String::as_str));
    let batch_flags = dir.join("batch-flags.parquet");
    args.extend([
        "--baseline",
        s(&f.baseline),
        "--window-s",
        WINDOW_S,
        "--out",
        s(&batch_flags),
    ]);
    let compared = run_ok(&inbox, &args);

    // Features: every batch row is in the lake under its asset, every lake row is a batch row.
    let served = lake_rows(&lake, "features");
    let batch = Table::read(&batch_features).unwrap();
    assert_eq!(served.len(), batch.rows(), "feature rows");
    let col = |t: &Table, name: &str, i: usize| cell(t.column(name).unwrap(), i);
    for i in 0..batch.rows() {
        let Cell::Text(file) = col(&batch, "file", i) else {
            panic!()
        };
        let Cell::Text(channel) = col(&batch, "channel", i) else {
            panic!()
        };
        let Cell::Num(start) = col(&batch, "window_start_s", i) else {
            panic!()
        };
        let asset = file.split('/').next().unwrap().to_string();
        let key = (asset, file.clone(), channel, start.to_bits());
        let row = served
            .get(&key)
            .unwrap_or_else(|| panic!("no lake row {key:?}"));
        for (name, value) in row {
            if name == "schema_version" {
                // Layout 5 in the lake, the single-file table's 4 in batch (io::lake).
                continue;
            }
            assert_close(&format!("{key:?} {name}"), value, &col(&batch, name, i));
        }
    }

    // Flags: the batch flag table's windows, with the same scores and levels.
    let served = lake_rows(&lake, "flags");
    let batch = Table::read(&batch_flags).unwrap();
    assert_eq!(served.len(), batch.rows(), "flag rows");
    for i in 0..batch.rows() {
        let Cell::Text(file) = col(&batch, "file", i) else {
            panic!()
        };
        let Cell::Text(channel) = col(&batch, "channel", i) else {
            panic!()
        };
        let Cell::Num(start) = col(&batch, "window_start_s", i) else {
            panic!()
        };
        let key = (
            file.split('/').next().unwrap().to_string(),
            file.clone(),
            channel,
            start.to_bits(),
        );
        let row = served
            .get(&key)
            .unwrap_or_else(|| panic!("no flag row {key:?}"));
        for (name, _) in &batch.columns {
            let value = &row.iter().find(|(n, _)| n == name).unwrap().1;
            assert_close(&format!("{key:?} {name}"), value, &col(&batch, name, i));
        }
    }

    // Verdicts: status, score and finding of each log as `compare --json` gives them.
    let server = Server::start(
        &dir,
        &[
            "--inbox",
            s(&inbox),
            "--lake",
            s(&lake),
            "--baseline",
            s(&f.baseline),
        ],
    );
    let mut seen = 0;
    for asset in ["gb-a", "gb-b", "gb-c"] {
        let r = server.get(&format!("/api/v1/assets/{asset}/verdicts"));
        assert_eq!(r.status, 200, "{}", r.body);
        let v: serde_json::Value = serde_json::from_str(&r.body).unwrap();
        for entry in v["verdicts"].as_array().unwrap() {
            let batch = compared["logs"]
                .as_array()
                .unwrap()
                .iter()
                .find(|l| l["file"] == entry["file"])
                .unwrap_or_else(|| panic!("{} not in compare's logs", entry["file"]));
            json_close(&format!("{}", entry["file"]), &entry["verdict"], batch);
            assert_eq!(entry["status"], batch["status"]);
            seen += 1;
        }
    }
    assert_eq!(seen, n);
    let (code, _) = server.terminate();
    assert_eq!(code, Some(0));
}

#[test]
fn sigkill_at_random_moments_loses_no_window_and_doubles_none() {
    let f = fixture();
    let n = f.logs.len();
    let clean = clean_run("kill-clean", n);
    let dir = fresh_dir("serve", "kill");
    let (inbox, lake) = (dir.join("inbox"), dir.join("lake"));
    std::fs::create_dir_all(&inbox).unwrap();
    let args = [
        "--inbox",
        s(&inbox),
        "--lake",
        s(&lake),
        "--baseline",
        s(&f.baseline),
    ];
    // Each round drops a burst of five logs at once after the start and kills the service at a
    // moment drawn from a fixed seed (a reproducible test), 0.05 to 0.6 s later.
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
    let mut next = 0;
    let mut busy_kills = 0;
    for round in 0..5 {
        let server = Server::start(&dir, &args);
        let kill_at = Duration::from_secs_f64(rng.random_range(0.05..0.6));
        let t0 = Instant::now();
        for _ in 0..5 {
            if next < n {
                drop_log(&inbox, &inbox_name(next), &f.logs[next]);
                next += 1;
            }
        }
        std::thread::sleep(kill_at.saturating_sub(t0.elapsed()));
        let st = server.status();
        let backlog = st["backlog_files"].as_u64().unwrap();
        busy_kills += usize::from(backlog > 0);
        server.kill();
        eprintln!(
            "round {round}: killed after {kill_at:?}, {next} logs dropped, {} analysed, {backlog} in the backlog",
            st["analysed"]["files"]
        );
    }
    // At least one kill must hit the service at work, else the test shows nothing.
    assert!(
        busy_kills >= 1,
        "none of the 5 kills found work in progress"
    );
    for (i, log) in f.logs.iter().enumerate().skip(next) {
        drop_log(&inbox, &inbox_name(i), log);
    }
    let server = Server::start(&dir, &args);
    server.wait_analysed(n as u64, Duration::from_secs(120));
    let (code, _) = server.terminate();
    assert_eq!(code, Some(0));
    // Exactly one row per key (lake_rows panics on a second one), and the clean run's bytes.
    assert_eq!(
        lake_rows(&lake, "flags").len(),
        lake_rows(&clean, "flags").len()
    );
    let (a, b) = (snapshot(&lake), snapshot(&clean));
    let temps: Vec<&String> = a.keys().filter(|k| k.ends_with(".tmp")).collect();
    assert!(temps.is_empty(), "temporaries left: {temps:?}");
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "the same files as a clean run"
    );
    for (k, bytes) in &a {
        assert!(bytes == &b[k], "{k} differs from the clean run");
    }
    if let Some(python) = reference_python("serve::sigkill") {
        let out = Command::new(python)
            .args([
                s(&root().join("tests/python/serve_check.py")),
                "lake",
                s(&lake),
            ])
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", stderr_of(&out));
        let j = json(&out);
        for d in ["features", "flags"] {
            assert_eq!(j[d]["rows"], j[d]["distinct"], "DuckDB: {d}: {j}");
        }
    }
}

#[test]
fn a_rerun_or_a_renamed_copy_changes_no_byte_of_the_lake() {
    let f = fixture();
    let lake = clean_run("rerun", 3);
    let dir = lake.parent().unwrap().to_path_buf();
    let inbox = dir.join("inbox");
    let before = snapshot(&lake);
    let server = Server::start(
        &dir,
        &[
            "--inbox",
            s(&inbox),
            "--lake",
            s(&lake),
            "--baseline",
            s(&f.baseline),
        ],
    );
    server.wait_analysed(3, Duration::from_secs(60));
    // The same bytes as log 0 under another name and asset.
    drop_log(&inbox, "gb-z/copy-of-log-000.mcap", &f.logs[0]);
    let t0 = Instant::now();
    loop {
        let st = server.status();
        if st["failed"]
            .as_array()
            .unwrap()
            .iter()
            .any(|p| p["file"] == "gb-z/copy-of-log-000.mcap" && p["kind"] == "duplicate")
        {
            break;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(30),
            "copy not seen: {st:#}"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    let metrics = server.get("/metrics").body;
    assert!(
        metrics.contains("gearcm_serve_files_dropped_total{reason=\"duplicate\"} 1"),
        "{metrics}"
    );
    let (code, _) = server.terminate();
    assert_eq!(code, Some(0));
    let after = snapshot(&lake);
    assert_eq!(
        before.keys().collect::<Vec<_>>(),
        after.keys().collect::<Vec<_>>()
    );
    for (k, b) in &before {
        assert!(b == &after[k], "{k} changed");
    }
}

#[test]
fn incomplete_and_corrupt_inputs_are_never_half_read() {
    let f = fixture();
    let dir = fresh_dir("serve", "incomplete");
    let (inbox, lake) = (dir.join("inbox"), dir.join("lake"));
    std::fs::create_dir_all(inbox.join("gb-a")).unwrap();
    std::fs::create_dir_all(inbox.join("gb-nobase")).unwrap();
    let bytes = std::fs::read(&f.logs[0]).unwrap();
    // A .part file, a truncated MCAP (half a log: no footer), an MCAP whose middle is garbage
    // (magic at both ends), a log of an asset without a baseline, and one good log.
    std::fs::write(inbox.join("gb-a/writing.mcap.part"), &bytes).unwrap();
    std::fs::write(inbox.join("gb-a/truncated.mcap"), &bytes[..bytes.len() / 2]).unwrap();
    let mut corrupt = bytes.clone();
    let mid = corrupt.len() / 2;
    for b in &mut corrupt[64..mid] {
        *b = 0xA5;
    }
    std::fs::write(inbox.join("gb-a/corrupt.mcap"), &corrupt).unwrap();
    drop_log(&inbox, "gb-nobase/log.mcap", &f.logs[1]);
    drop_log(&inbox, "gb-a/good.mcap", &f.logs[2]);
    let config = dir.join("serve.toml");
    std::fs::write(
        &config,
        format!("[baselines]\ngb-a = \"{}\"\n", f.baseline.display()),
    )
    .unwrap();
    let server = Server::start(
        &dir,
        &[
            "--config",
            s(&config),
            "--inbox",
            s(&inbox),
            "--lake",
            s(&lake),
            "--settle-s",
            "1.5",
        ],
    );
    // A file still growing: appended to every 200 ms, for longer than settle_s; it is listed
    // as growing and not read until it is complete.
    let growing = inbox.join("gb-a/growing.mcap");
    let mut listed = false;
    {
        let mut w = std::fs::File::create(&growing).unwrap();
        for chunk in bytes.chunks(bytes.len() / 10 + 1) {
            w.write_all(chunk).unwrap();
            w.flush().unwrap();
            std::thread::sleep(Duration::from_millis(200));
            let st = server.status();
            assert!(st["analysed"]["files"].as_u64().unwrap() <= 1, "{st:#}");
            listed |= st["pending"]
                .as_array()
                .unwrap()
                .iter()
                .any(|p| p["file"] == "gb-a/growing.mcap" && p["kind"] == "growing");
        }
    }
    assert!(listed, "the growing file was never listed as growing");
    let st = server.wait_analysed(2, Duration::from_secs(60));
    let kinds: BTreeMap<String, String> = st["failed"]
        .as_array()
        .unwrap()
        .iter()
        .chain(st["pending"].as_array().unwrap())
        .map(|p| {
            (
                p["file"].as_str().unwrap().to_string(),
                p["kind"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    let expect: BTreeMap<String, String> = [
        ("gb-a/writing.mcap.part", "part"),
        ("gb-a/truncated.mcap", "truncated_mcap"),
        ("gb-a/corrupt.mcap", "failed"),
        ("gb-nobase/log.mcap", "no_baseline"),
    ]
    .into_iter()
    .map(|(a, b)| (a.to_string(), b.to_string()))
    .collect();
    assert_eq!(kinds, expect, "{st:#}");
    let metrics = server.get("/metrics").body;
    for line in [
        "gearcm_serve_files_failed_total 1",
        "gearcm_serve_files_dropped_total{reason=\"truncated_mcap\"} 1",
        "gearcm_serve_files_dropped_total{reason=\"no_baseline\"} 1",
        "gearcm_serve_inputs_pending{reason=\"part\"} 1",
        "gearcm_serve_files_analysed_total 2",
    ] {
        assert!(
            metrics.lines().any(|l| l == line),
            "no `{line}` in\n{metrics}"
        );
    }
    // Only the good and the finished growing log are in the lake.
    let files: BTreeSet<String> = lake_rows(&lake, "features")
        .keys()
        .map(|k| k.1.clone())
        .collect();
    assert_eq!(
        files,
        ["gb-a/good.mcap", "gb-a/growing.mcap"]
            .map(String::from)
            .into()
    );
    assert_eq!(server.get("/healthz").status, 200);
    // A reload reads the named baseline files again (the asset's mapping is the start's): it
    // answers 200 and the log of the asset without a baseline stays listed, not half-read.
    let r = http(&server.addr, "POST", "/api/v1/baselines/reload");
    assert_eq!(r.status, 200, "{}", r.body);
    std::thread::sleep(Duration::from_millis(600));
    let st = server.status();
    assert!(
        st["failed"]
            .as_array()
            .unwrap()
            .iter()
            .any(|p| p["file"] == "gb-nobase/log.mcap" && p["kind"] == "no_baseline"),
        "{st:#}"
    );
    assert_eq!(st["analysed"]["files"], 2);
    let (code, _) = server.terminate();
    assert_eq!(code, Some(0));
}

#[test]
fn sigterm_with_files_queued_exits_0_in_time_and_the_next_start_finishes() {
    let f = fixture();
    let n = 20;
    let dir = fresh_dir("serve", "sigterm");
    let (inbox, lake) = (dir.join("inbox"), dir.join("lake"));
    std::fs::create_dir_all(&inbox).unwrap();
    for (i, log) in f.logs.iter().take(n).enumerate() {
        drop_log(&inbox, &inbox_name(i), log);
    }
    let args = [
        "--inbox",
        s(&inbox),
        "--lake",
        s(&lake),
        "--baseline",
        s(&f.baseline),
        "--workers",
        "1",
        "--queue-files",
        "20",
        "--shutdown-timeout-s",
        "10",
    ];
    let server = Server::start(&dir, &args);
    let t0 = Instant::now();
    loop {
        let st = server.status();
        if st["analysed"]["files"].as_u64().unwrap() >= 1 {
            break;
        }
        assert!(t0.elapsed() < Duration::from_secs(60), "{st:#}");
        std::thread::sleep(Duration::from_millis(50));
    }
    let (code, took) = server.terminate();
    assert_eq!(code, Some(0));
    // The timeout is the service's promise (--shutdown-timeout-s 10), not a speed measurement;
    // 2 s more for the process to end after it.
    assert!(took < Duration::from_secs(12), "{took:?}");
    let server = Server::start(&dir, &args);
    server.wait_analysed(n as u64, Duration::from_secs(120));
    let rows = lake_rows(&lake, "flags");
    let files: BTreeSet<&String> = rows.keys().map(|k| &k.1).collect();
    assert_eq!(files.len(), n);
    let (code, _) = server.terminate();
    assert_eq!(code, Some(0));
}

#[test]
fn metrics_parse_and_windows_analysed_equal_the_flag_rows_and_the_api_matches_openapi() {
    let f = fixture();
    let lake = clean_run("metrics", 4);
    let dir = lake.parent().unwrap().to_path_buf();
    let inbox = dir.join("inbox");
    let server = Server::start(
        &dir,
        &[
            "--inbox",
            s(&inbox),
            "--lake",
            s(&lake),
            "--baseline",
            s(&f.baseline),
        ],
    );
    server.wait_analysed(4, Duration::from_secs(60));
    let flag_rows = lake_rows(&lake, "flags").len() as f64;
    let mut recorded = Vec::new();
    for (method, path) in [
        ("GET", "/healthz"),
        ("GET", "/readyz"),
        ("GET", "/metrics"),
        ("GET", "/api/v1/openapi.yaml"),
        ("GET", "/api/v1/status"),
        ("GET", "/api/v1/assets"),
        ("GET", "/api/v1/assets/gb-a/verdicts"),
        ("GET", "/api/v1/assets/gb-a/verdicts?since=0"),
        ("GET", "/api/v1/assets/gb-a/verdicts?since=x"),
        ("GET", "/api/v1/assets/nope/verdicts"),
        ("GET", "/api/v1/assets/gb-a/report"),
        ("GET", "/api/v1/assets/nope/report"),
        ("POST", "/api/v1/baselines/reload"),
    ] {
        let r = http(&server.addr, method, path);
        if path == "/api/v1/assets/gb-a/report" {
            // The report of gearcm report (pipeline::report) over the asset's logs.
            assert_eq!(r.status, 200, "{}", r.body);
            assert!(
                r.body.contains("<html") && r.body.contains("gb-a/log-000.mcap"),
                "{}",
                r.body
            );
        }
        recorded.push(serde_json::json!({
            "method": method, "path": path, "status": r.status,
            "content_type": r.content_type, "body": r.body,
        }));
    }
    let metrics = server.get("/metrics").body;
    let (code, _) = server.terminate();
    assert_eq!(code, Some(0));
    let Some(python) = reference_python("serve::metrics") else {
        return;
    };
    let script = root().join("tests/python/serve_check.py");
    let text = dir.join("metrics.txt");
    std::fs::write(&text, &metrics).unwrap();
    let out = Command::new(&python)
        .args([s(&script), "metrics", s(&text)])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "the OpenMetrics parser refused /metrics: {}",
        stderr_of(&out)
    );
    let samples = json(&out)["samples"].clone();
    assert_eq!(
        samples["gearcm_serve_windows_analysed_total{}"].as_f64(),
        Some(flag_rows),
        "{samples:#}"
    );
    assert_eq!(
        samples["gearcm_serve_files_analysed_total{}"].as_f64(),
        Some(4.0)
    );
    assert_eq!(
        samples[format!("gearcm_build_info{{version={}}}", env!("CARGO_PKG_VERSION"))].as_f64(),
        Some(1.0)
    );
    let responses = dir.join("responses.json");
    std::fs::write(&responses, serde_json::to_string(&recorded).unwrap()).unwrap();
    let spec = root().join("src/serve/openapi.yaml");
    let out = Command::new(&python)
        .args([s(&script), "openapi", s(&spec), s(&responses)])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    let j = json(&out);
    assert_eq!(j["checked"], recorded.len());
    assert_eq!(j["errors"], serde_json::json!([]), "{j:#}");
}

/// `gearcm serve` with `args`, which must exit 2 at once; its stderr.
fn refused(args: &[&str]) -> String {
    let out = gearcm()
        .arg("serve")
        .args(args)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr_of(&out));
    let e = stderr_of(&out);
    assert_eq!(e.trim().lines().count(), 1, "one line: {e}");
    e
}

#[test]
fn bad_input_is_exit_2_naming_the_file_key_or_address() {
    let f = fixture();
    let dir = fresh_dir("serve", "bad");
    let inbox = dir.join("inbox");
    std::fs::create_dir_all(&inbox).unwrap();
    let lake = dir.join("lake");
    let base = ["--inbox", s(&inbox), "--lake", s(&lake)];
    // An unknown key.
    let config = dir.join("serve.toml");
    std::fs::write(&config, "settle_seconds = 3\n").unwrap();
    let mut a = base.to_vec();
    a.extend(["--baseline", s(&f.baseline), "--config", s(&config)]);
    let e = refused(&a);
    assert!(
        e.contains("serve.toml") && e.contains("settle_seconds"),
        "{e}"
    );
    // An unreadable baseline.
    let missing = dir.join("no-such-baseline.json");
    let mut a = base.to_vec();
    a.extend(["--baseline", s(&missing)]);
    let e = refused(&a);
    assert!(e.contains("no-such-baseline.json"), "{e}");
    // A port in use.
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = taken.local_addr().unwrap().to_string();
    let mut a = base.to_vec();
    a.extend(["--baseline", s(&f.baseline), "--listen", &addr]);
    let e = refused(&a);
    assert!(e.contains(&addr), "{e}");
    // A lake that cannot be made (its parent is a file).
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let bad_lake = file.join("lake");
    let a = [
        "--inbox",
        s(&inbox),
        "--lake",
        s(&bad_lake),
        "--baseline",
        s(&f.baseline),
    ];
    let e = refused(&a);
    assert!(e.contains(s(&bad_lake)), "{e}");
}
