//! The workers: each takes a job from the queue, reads and judges the log
//! ([`crate::pipeline::judge::judge_file`]), writes its rows into the lake and marks it done in
//! the checkpoint, then updates the per-asset state and the metrics.

use std::sync::Arc;
use std::time::Instant;

use super::Shared;
use super::checkpoint::{InputRecord, InputState};
use super::metrics::reason_label;
use super::sink::write_input;
use super::source::{Job, JobQueue};
use super::state::{InputProblem, VerdictEntry};
use crate::pipeline::judge::judge_file;
use crate::pipeline::one_line;

/// Runs one worker until the service stops or the queue closes.
pub fn run(shared: Arc<Shared>, queue: JobQueue) {
    loop {
        if shared.stopping() {
            return;
        }
        let job = {
            let rx = queue.lock().unwrap_or_else(|e| e.into_inner());
            rx.recv_timeout(std::time::Duration::from_millis(100))
        };
        match job {
            Ok(job) => {
                // A reader that panics on a malformed log fails that log, not the worker.
                let done = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    process(&shared, &job)
                }));
                if done.is_err() {
                    fail(
                        &shared,
                        &job,
                        "failed",
                        "the reader panicked on this log".into(),
                    );
                }
                shared.release_in_flight(&job.content);
                shared.metrics.backlog_files.dec();
            }
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {}
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => return,
        }
    }
}

fn fail(shared: &Shared, job: &Job, kind: &str, reason: String) {
    tracing::warn!("{}: {reason}", job.name);
    shared.metrics.files_failed.inc();
    shared.note_problem(InputProblem {
        file: job.name.clone(),
        kind: kind.to_string(),
        reason,
    });
}

/// Analyses one input and commits it.
fn process(shared: &Shared, job: &Job) {
    let t0 = Instant::now();
    let Some(loaded) = shared.baselines().for_asset(&job.asset).cloned() else {
        shared
            .metrics
            .files_dropped
            .get_or_create(&reason_label("no_baseline"))
            .inc();
        return;
    };
    let settings = shared.config.settings;
    let options = shared.config.options.clone();
    let judged = match judge_file(
        &job.path,
        &job.name,
        &job.asset,
        &settings,
        &loaded.baseline,
        &options,
    ) {
        Ok(j) => j,
        Err(e) => return fail(shared, job, "failed", one_line(&e)),
    };
    shared
        .metrics
        .windows_received
        .inc_by(judged.rows.len() as u64);
    shared
        .metrics
        .windows_dropped
        .get_or_create(&reason_label("partial"))
        .inc_by(judged.dropped_windows);
    let claim = InputRecord {
        content: job.content.clone(),
        file: job.name.clone(),
        asset: job.asset.clone(),
        state: InputState::Claimed,
        feature_rows: 0,
        flag_rows: 0,
        parts: Vec::new(),
        verdict: None,
    };
    if let Err(e) = shared.checkpoint.put(claim) {
        return fail(shared, job, "failed", e.to_string());
    }
    let written = match write_input(
        &shared.config.lake,
        &job.content,
        &job.asset,
        &judged.rows,
        &judged.verdict,
        &options,
    ) {
        Ok(w) => w,
        Err(e) => return fail(shared, job, "failed", one_line(&e)),
    };
    let starts: Vec<i64> = judged
        .rows
        .iter()
        .filter_map(|r| r.window_start_utc_us)
        .collect();
    let entry = VerdictEntry::new(
        &judged.verdict,
        &job.asset,
        &job.content,
        &starts,
        written.flag_rows,
    );
    let done = InputRecord {
        state: InputState::Done,
        feature_rows: written.feature_rows,
        flag_rows: written.flag_rows,
        parts: written.parts.clone(),
        verdict: serde_json::to_value(&entry).ok(),
        content: job.content.clone(),
        file: job.name.clone(),
        asset: job.asset.clone(),
    };
    if let Err(e) = shared.checkpoint.put(done) {
        return fail(shared, job, "failed", e.to_string());
    }
    let seconds = t0.elapsed().as_secs_f64();
    let windows = written.flag_rows.max(1);
    for _ in 0..written.flag_rows {
        shared
            .metrics
            .window_processing
            .observe(seconds / windows as f64);
    }
    shared.metrics.files_analysed.inc();
    shared.metrics.windows_analysed.inc_by(written.flag_rows);
    if let Some(last) = entry.last_window_utc_s {
        let g = &shared.metrics.last_committed_window;
        if last > g.get() {
            g.set(last);
        }
    }
    let mut state = shared.state();
    state.problems.remove(&job.name);
    state.last_checkpoint_utc_s = Some(super::now_utc_s());
    state.add(entry);
}
