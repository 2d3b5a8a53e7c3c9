//! The inbox source: a folder that data loggers drop MCAP or CSV logs into, watched with
//! `notify` and scanned every `poll_interval_s` as well (the fallback for network file systems,
//! where change events do not arrive). The first scan at start-up finds what arrived while the
//! service was down.
//!
//! A file is read only once it is complete:
//! - a `*.part` name is a file still being written (the producer renames it when done);
//! - otherwise its modification time must be at least `settle_s` old (its size stable that
//!   long), and an MCAP log must begin and end with the MCAP magic (a truncated log has no
//!   footer: it is listed and counted as `truncated_mcap` and looked at again if it changes).
//!
//! Hidden files (`.name`) are skipped; logs are `.mcap`, `.csv` and `.csv.gz` (CSV logs need
//! `sample_rate_hz`, as `gearcm features` does).
//!
//! The asset of a file is the first folder of its path under the inbox (`inbox/gb-17/run.mcap`
//! is asset `gb-17`); a file directly in the inbox is the asset of its name up to the first dot
//! (`inbox/gb-17.mcap`).

use std::collections::BTreeMap;
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::{Duration, SystemTime};

use notify::Watcher;

use crate::io::csv_log::is_csv_path;

use super::checkpoint::InputState;
use super::metrics::reason_label;
use super::source::{Intake, Job, Source, content_id};
use super::state::InputProblem;

/// The MCAP magic, at the start and the end of a complete log (MCAP specification, "Magic").
const MCAP_MAGIC: &[u8; 8] = b"\x89MCAP0\r\n";

/// What the inbox made of a file, for the size and time it had.
#[derive(Debug, Clone, PartialEq)]
enum Seen {
    /// Offered to the workers, done, failed, a duplicate or truncated: nothing more to do
    /// until it changes.
    Handled,
    /// Its asset had no baseline: looked at again after a reload.
    NoBaseline,
}

/// The inbox source.
pub struct Inbox {
    root: PathBuf,
    poll: Duration,
    settle: Duration,
    events: Receiver<()>,
    _watcher: Option<notify::RecommendedWatcher>,
    watching: String,
    seen: BTreeMap<String, (u64, SystemTime, Seen)>,
}

impl std::fmt::Debug for Inbox {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Inbox")
            .field("root", &self.root)
            .field("watching", &self.watching)
            .finish()
    }
}

/// The asset of the file `rel` (relative to the inbox, `/`-separated).
///
/// ```
/// use gearcm::serve::inbox::asset_of;
/// assert_eq!(asset_of("gb-17/2024/run.mcap"), "gb-17");
/// assert_eq!(asset_of("gb-17.run-3.mcap"), "gb-17");
/// ```
pub fn asset_of(rel: &str) -> String {
    match rel.split_once('/') {
        Some((first, _)) => first.to_string(),
        None => rel.split('.').next().unwrap_or(rel).to_string(),
    }
}

/// Whether `path` is a log the inbox reads.
fn is_log(path: &Path) -> bool {
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    name.ends_with(".mcap") || is_csv_path(path)
}

/// Whether the file begins and ends with the MCAP magic.
pub fn has_mcap_footer(path: &Path) -> bool {
    let check = || -> std::io::Result<bool> {
        let mut f = std::fs::File::open(path)?;
        let len = f.metadata()?.len();
        if len < 2 * MCAP_MAGIC.len() as u64 {
            return Ok(false);
        }
        let mut head = [0u8; 8];
        f.read_exact(&mut head)?;
        f.seek(SeekFrom::End(-8))?;
        let mut tail = [0u8; 8];
        f.read_exact(&mut tail)?;
        Ok(&head == MCAP_MAGIC && &tail == MCAP_MAGIC)
    };
    check().unwrap_or(false)
}

impl Inbox {
    /// The inbox of `root`, watched with `notify` where it can be (else polled only).
    pub fn new(root: &Path, poll: Duration, settle: Duration) -> Self {
        let (tx, events) = channel();
        let watcher = notify::recommended_watcher(move |_event: notify::Result<notify::Event>| {
            let _ = tx.send(());
        })
        .and_then(|mut w| w.watch(root, notify::RecursiveMode::Recursive).map(|()| w));
        let (watcher, watching) = match watcher {
            Ok(w) => (Some(w), "notify and polling".to_string()),
            Err(e) => (None, format!("polling only (notify: {e})")),
        };
        Self {
            root: root.to_path_buf(),
            poll,
            settle,
            events,
            _watcher: watcher,
            watching,
            seen: BTreeMap::new(),
        }
    }

    /// How the folder is watched.
    pub fn watching(&self) -> &str {
        &self.watching
    }

    /// The files under the inbox, relative, `/`-separated, sorted; hidden names skipped.
    fn files(&self) -> Vec<(String, PathBuf)> {
        let mut out = Vec::new();
        let mut stack = vec![(String::new(), self.root.clone())];
        while let Some((rel, dir)) = stack.pop() {
            let Ok(entries) = std::fs::read_dir(&dir) else {
                continue;
            };
            for entry in entries.flatten() {
                let name = entry.file_name().to_string_lossy().into_owned();
                if name.starts_with('.') {
                    continue;
                }
                let child = if rel.is_empty() {
                    name
                } else {
                    format!("{rel}/{name}")
                };
                match entry.file_type() {
                    Ok(t) if t.is_dir() => stack.push((child, entry.path())),
                    Ok(t) if t.is_file() => out.push((child, entry.path())),
                    _ => {}
                }
            }
        }
        out.sort();
        out
    }

    /// One scan: offers every complete file not handled yet.
    fn scan(&mut self, intake: &Intake) {
        let shared = intake.shared().clone();
        if shared.take_rescan() {
            self.seen.retain(|_, (_, _, s)| *s != Seen::NoBaseline);
        }
        let files = self.files();
        let mut pending: BTreeMap<String, InputProblem> = BTreeMap::new();
        let now = SystemTime::now();
        for (rel, path) in &files {
            if shared.stopping() {
                return;
            }
            if rel.ends_with(".part") {
                pending.insert(
                    rel.clone(),
                    problem(rel, "part", "being written (a .part file)"),
                );
                continue;
            }
            if !is_log(path) {
                continue;
            }
            let Ok(meta) = std::fs::metadata(path) else {
                continue;
            };
            let (size, mtime) = (meta.len(), meta.modified().unwrap_or(now));
            if let Some((s, t, _)) = self.seen.get(rel)
                && (*s, *t) == (size, mtime)
            {
                continue;
            }
            let age = now.duration_since(mtime).unwrap_or(Duration::ZERO);
            if age < self.settle {
                pending.insert(
                    rel.clone(),
                    problem(
                        rel,
                        "growing",
                        "changed less than settle_s ago: still being written?",
                    ),
                );
                continue;
            }
            let seen = self.take(rel, path, size, mtime, intake);
            if let Some(seen) = seen {
                self.seen.insert(rel.clone(), (size, mtime, seen));
            }
        }
        let present: std::collections::BTreeSet<&String> = files.iter().map(|(r, _)| r).collect();
        self.seen.retain(|r, _| present.contains(r));
        for reason in ["part", "growing"] {
            let n = pending.values().filter(|p| p.kind == reason).count();
            shared
                .metrics
                .inputs_pending
                .get_or_create(&reason_label(reason))
                .set(n as i64);
        }
        let mut state = shared.state();
        state.problems.retain(|f, _| present.contains(f));
        state.pending = pending;
        state.scanned = true;
    }

    /// Looks at a complete file: what it is now (None: look again at the next scan).
    fn take(
        &self,
        rel: &str,
        path: &Path,
        size: u64,
        mtime: SystemTime,
        intake: &Intake,
    ) -> Option<Seen> {
        let shared = intake.shared();
        let is_mcap = !is_csv_path(path);
        if is_mcap && !has_mcap_footer(path) {
            shared
                .metrics
                .files_dropped
                .get_or_create(&reason_label("truncated_mcap"))
                .inc();
            shared.note_problem(problem(
                rel,
                "truncated_mcap",
                "no MCAP footer (the file does not end with the MCAP magic): truncated or still being written",
            ));
            return Some(Seen::Handled);
        }
        let content = match content_id(path) {
            Ok(c) => c,
            Err(_) => return None,
        };
        // The file may have changed while it was hashed.
        match std::fs::metadata(path) {
            Ok(m) if m.len() == size && m.modified().ok() == Some(mtime) => {}
            _ => return None,
        }
        let asset = asset_of(rel);
        let mut name = rel.to_string();
        let mut asset_claimed = asset.clone();
        if let Some(r) = shared.checkpoint.get(&content) {
            match r.state {
                InputState::Done => {
                    if r.file != rel {
                        shared
                            .metrics
                            .files_dropped
                            .get_or_create(&reason_label("duplicate"))
                            .inc();
                        shared.note_problem(problem(
                            rel,
                            "duplicate",
                            &format!("the same content as {}, already analysed", r.file),
                        ));
                    }
                    return Some(Seen::Handled);
                }
                InputState::Claimed => {
                    // A run killed while writing it: the replay keeps its name.
                    name = r.file.clone();
                    asset_claimed = r.asset.clone();
                }
            }
        }
        if !shared.claim_in_flight(&content) {
            shared
                .metrics
                .files_dropped
                .get_or_create(&reason_label("duplicate"))
                .inc();
            shared.note_problem(problem(
                rel,
                "duplicate",
                "the same content as a file being analysed",
            ));
            return Some(Seen::Handled);
        }
        if shared.baselines().for_asset(&asset_claimed).is_none() {
            shared.release_in_flight(&content);
            shared
                .metrics
                .files_dropped
                .get_or_create(&reason_label("no_baseline"))
                .inc();
            shared.note_problem(problem(
                rel,
                "no_baseline",
                &format!("asset `{asset_claimed}` has no baseline: name one under [baselines] or give --baseline, then reload"),
            ));
            return Some(Seen::NoBaseline);
        }
        shared.metrics.files_received.inc();
        let job = Job {
            path: path.to_path_buf(),
            name,
            asset: asset_claimed,
            content: content.clone(),
        };
        if intake.offer(job) {
            Some(Seen::Handled)
        } else {
            shared.release_in_flight(&content);
            None
        }
    }
}

/// A problem of `file`.
fn problem(file: &str, kind: &str, reason: &str) -> InputProblem {
    InputProblem {
        file: file.to_string(),
        kind: kind.to_string(),
        reason: reason.to_string(),
    }
}

impl Source for Inbox {
    fn kind(&self) -> &'static str {
        "inbox"
    }

    fn run(&mut self, intake: &Intake) {
        let shared = intake.shared().clone();
        while !shared.stopping() {
            self.scan(intake);
            match self.events.recv_timeout(self.poll) {
                Ok(()) => {
                    // A burst of events is one wake-up; let a writer finish its burst.
                    std::thread::sleep(Duration::from_millis(50));
                    while self.events.try_recv().is_ok() {}
                }
                Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => std::thread::sleep(self.poll),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::has_mcap_footer;

    #[test]
    fn a_log_without_its_closing_magic_is_not_complete() {
        // The MCAP specification's magic: 0x89 "MCAP" 0x30 "\r\n", first and last 8 bytes.
        let dir = std::env::temp_dir().join(format!("gearcm-footer-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let magic = b"\x89MCAP0\r\n";
        let whole = [&magic[..], b"records", &magic[..]].concat();
        std::fs::write(dir.join("whole.mcap"), &whole).unwrap();
        std::fs::write(dir.join("cut.mcap"), &whole[..whole.len() - 3]).unwrap();
        assert!(has_mcap_footer(&dir.join("whole.mcap")));
        assert!(!has_mcap_footer(&dir.join("cut.mcap")));
        assert!(!has_mcap_footer(&dir.join("missing.mcap")));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
