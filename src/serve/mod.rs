//! `gearcm serve`: the condition-monitoring service. Logs dropped into an inbox folder are
//! read once complete, judged against their asset's baseline and written into the partitioned
//! Parquet lake; an HTTP API and Prometheus metrics tell which gearboxes need attention.
//!
//! ```text
//! sources (inbox; MQTT next)   source::Source, inbox::Inbox        complete inputs
//!   -> bounded queue           source::Intake                      backpressure
//!   -> workers                 worker::run                         pipeline::judge::judge_file
//!   -> lake + checkpoint       sink::write_input, checkpoint       claimed, parts, done
//!   -> state, metrics          state::ServiceState, metrics        per asset, Prometheus
//! http (axum)                  http::router                        /healthz ... /api/v1/...
//! signals                      shutdown                            SIGTERM/SIGINT drain, SIGHUP reload
//! ```
//!
//! Delivery is at least once and the outputs are idempotent: a part's name and bytes depend on
//! its input's content only, and the checkpoint ([`checkpoint`]) marks an input done after its
//! last part is renamed into place, so a crash at any moment loses nothing, and a restart
//! neither doubles a row nor counts an input twice.

pub mod baselines;
pub mod checkpoint;
pub mod config;
pub mod http;
pub mod inbox;
pub mod metrics;
pub mod report;
pub mod shutdown;
pub mod sink;
pub mod source;
pub mod state;
pub mod worker;

use std::collections::BTreeSet;
use std::net::TcpListener;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, RwLock, RwLockReadGuard};
use std::time::{Duration, Instant, SystemTime};

use baselines::Baselines;
use checkpoint::{Checkpoint, InputState};
use config::ServeConfig;
use metrics::{Metrics, Outcome};
use source::Source;
use state::{InputProblem, ServiceState, VerdictEntry};

/// Why the service cannot start (exit 2): the message names the file, key or address.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    /// The configuration.
    #[error(transparent)]
    Config(#[from] config::ConfigError),
    /// A baseline.
    #[error("{0}")]
    Baseline(String),
    /// The lake is not writable.
    #[error("--lake {path}: the lake is not writable: {message}")]
    Lake {
        /// The lake.
        path: String,
        /// Why.
        message: String,
    },
    /// The inbox is not a folder.
    #[error("--inbox {path}: {message}")]
    Inbox {
        /// The inbox.
        path: String,
        /// Why.
        message: String,
    },
    /// The address cannot be bound.
    #[error("--listen {addr}: cannot listen: {source}")]
    Listen {
        /// The address.
        addr: String,
        /// Why.
        source: std::io::Error,
    },
    /// A thread or the runtime cannot start.
    #[error("cannot start the service: {0}")]
    Start(String),
}

/// Seconds since the epoch, now (UTC).
pub fn now_utc_s() -> f64 {
    SystemTime::now()
        .duration_since(SystemTime::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// What the sources, workers, HTTP handlers and signal handler share.
#[derive(Debug)]
pub struct Shared {
    /// The configuration.
    pub config: ServeConfig,
    /// The metrics.
    pub metrics: Metrics,
    /// The checkpoint.
    pub checkpoint: Checkpoint,
    /// When the service started.
    pub started: Instant,
    /// How the sources watch (for the status).
    pub sources: Mutex<Vec<serde_json::Value>>,
    state: Mutex<ServiceState>,
    baselines: RwLock<Baselines>,
    in_flight: Mutex<BTreeSet<String>>,
    stopping: AtomicBool,
    rescan: AtomicBool,
}

impl Shared {
    /// The state, locked.
    pub fn state(&self) -> MutexGuard<'_, ServiceState> {
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The baselines in use.
    pub fn baselines(&self) -> RwLockReadGuard<'_, Baselines> {
        self.baselines.read().unwrap_or_else(|e| e.into_inner())
    }

    /// Whether the service is stopping.
    pub fn stopping(&self) -> bool {
        self.stopping.load(Ordering::SeqCst)
    }

    /// Stops intake and the workers.
    pub fn stop(&self) {
        self.stopping.store(true, Ordering::SeqCst);
    }

    /// Marks content `id` as being analysed; false when it already is.
    pub fn claim_in_flight(&self, id: &str) -> bool {
        self.in_flight
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .insert(id.to_string())
    }

    /// Content `id` is no longer being analysed.
    pub fn release_in_flight(&self, id: &str) {
        self.in_flight
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .remove(id);
    }

    /// Whether the sources should look again at inputs they set aside for want of a baseline
    /// (once per reload).
    pub fn take_rescan(&self) -> bool {
        self.rescan.swap(false, Ordering::SeqCst)
    }

    /// Lists an input that was not analysed.
    pub fn note_problem(&self, p: InputProblem) {
        self.state().problems.insert(p.file.clone(), p);
    }

    /// Reads the baselines again; on failure the ones in use stay.
    pub fn reload_baselines(&self) -> Result<serde_json::Value, String> {
        let loaded = Baselines::load(self.config.baseline.as_ref(), &self.config.baselines);
        let outcome = |o: &str| Outcome {
            outcome: o.to_string(),
        };
        match loaded {
            Ok(b) => {
                let json = b.json();
                *self.baselines.write().unwrap_or_else(|e| e.into_inner()) = b;
                self.state().problems.retain(|_, p| p.kind != "no_baseline");
                self.rescan.store(true, Ordering::SeqCst);
                self.metrics
                    .baseline_reloads
                    .get_or_create(&outcome("ok"))
                    .inc();
                tracing::info!("baselines reloaded");
                Ok(json)
            }
            Err(e) => {
                self.metrics
                    .baseline_reloads
                    .get_or_create(&outcome("failed"))
                    .inc();
                tracing::warn!("baseline reload failed, the baselines in use stay: {e}");
                Err(e)
            }
        }
    }

    /// Why the service is not ready (empty: ready).
    pub fn not_ready(&self) -> Vec<String> {
        let mut reasons = Vec::new();
        let none = {
            let b = self.baselines();
            b.default.is_none() && b.per_asset.is_empty()
        };
        if none {
            reasons.push("no baseline loaded".to_string());
        }
        if !self.state().scanned {
            reasons.push("the inbox's first scan has not ended".to_string());
        }
        if self.stopping() {
            reasons.push("shutting down".to_string());
        }
        reasons
    }
}

/// Checks that `lake` is a folder gearcm can write into (making it).
fn check_lake(lake: &std::path::Path) -> Result<(), ServeError> {
    let err = |message: String| ServeError::Lake {
        path: lake.display().to_string(),
        message,
    };
    std::fs::create_dir_all(lake.join("_serve")).map_err(|e| err(e.to_string()))?;
    let probe = lake.join("_serve").join("writable");
    crate::io::atomic::write_bytes(&probe, b"gearcm serve writes here\n")
        .map_err(|e| err(e.to_string()))?;
    Ok(())
}

/// Starts the service and runs it until SIGTERM or SIGINT; `announce` is called once with the
/// bound address (the CLI prints it). Returns when it has drained (or the shutdown timeout
/// passed): the exit code.
pub fn run(
    config: ServeConfig,
    announce: impl FnOnce(std::net::SocketAddr),
) -> Result<i32, ServeError> {
    if !config.inbox.is_dir() {
        return Err(ServeError::Inbox {
            path: config.inbox.display().to_string(),
            message: "not a folder".into(),
        });
    }
    let baselines = Baselines::load(config.baseline.as_ref(), &config.baselines)
        .map_err(ServeError::Baseline)?;
    check_lake(&config.lake)?;
    let stale = sink::remove_stale_temporaries(&config.lake);
    if stale > 0 {
        tracing::info!("removed {stale} temporary file(s) of a killed run from the lake");
    }
    let checkpoint = Checkpoint::open(&config.lake).map_err(|e| ServeError::Lake {
        path: config.lake.display().to_string(),
        message: e.to_string(),
    })?;
    let listener = TcpListener::bind(config.listen).map_err(|source| ServeError::Listen {
        addr: config.listen.to_string(),
        source,
    })?;
    let addr = listener.local_addr().map_err(|source| ServeError::Listen {
        addr: config.listen.to_string(),
        source,
    })?;
    let claimed = checkpoint
        .records()
        .iter()
        .filter(|r| r.state == InputState::Claimed)
        .count();
    if claimed > 0 {
        tracing::info!(
            "{claimed} input(s) claimed by a run that stopped before finishing them: analysed again under their names"
        );
    }
    let (files, _, flag_rows) = checkpoint.totals();
    let metrics = Metrics::new(files, flag_rows);
    let mut state = ServiceState::default();
    for r in checkpoint.records() {
        if r.state != InputState::Done {
            continue;
        }
        if let Some(e) = r
            .verdict
            .and_then(|v| serde_json::from_value::<VerdictEntry>(v).ok())
        {
            if let Some(t) = e.last_window_utc_s
                && t > metrics.last_committed_window.get()
            {
                metrics.last_committed_window.set(t);
            }
            state.add(e);
        }
    }
    let shared = Arc::new(Shared {
        config: config.clone(),
        metrics,
        checkpoint,
        started: Instant::now(),
        sources: Mutex::new(Vec::new()),
        state: Mutex::new(state),
        baselines: RwLock::new(baselines),
        in_flight: Mutex::new(BTreeSet::new()),
        stopping: AtomicBool::new(false),
        rescan: AtomicBool::new(false),
    });
    let start = |e: std::io::Error| ServeError::Start(e.to_string());
    let server = http::spawn(listener, shared.clone()).map_err(start)?;
    shutdown::install(shared.clone()).map_err(start)?;
    announce(addr);

    let (intake, queue) = source::queue(config.queue_files, shared.clone());
    let mut workers = Vec::new();
    for i in 0..config.workers {
        let (s, q) = (shared.clone(), queue.clone());
        workers.push(
            std::thread::Builder::new()
                .name(format!("gearcm-serve-worker-{i}"))
                .spawn(move || worker::run(s, q))
                .map_err(start)?,
        );
    }
    let mut inbox = inbox::Inbox::new(&config.inbox, config.poll_interval, config.settle);
    shared
        .sources
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .push(serde_json::json!({
            "kind": inbox.kind(),
            "path": config.inbox.display().to_string(),
            "watching": inbox.watching(),
        }));
    let source_thread = std::thread::Builder::new()
        .name("gearcm-serve-inbox".into())
        .spawn(move || inbox.run(&intake))
        .map_err(start)?;

    // Until the first SIGTERM or SIGINT.
    while !shared.stopping() {
        std::thread::sleep(Duration::from_millis(50));
    }
    let deadline = Instant::now() + config.shutdown_timeout;
    tracing::info!("stopping: intake stopped, draining the workers");
    let all = std::iter::once(source_thread).chain(workers);
    for handle in all {
        while !handle.is_finished() && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(20));
        }
    }
    server.stop();
    // A worker still writing at the deadline leaves its temporaries registered: remove them. Its
    // input is claimed, not done, so the next start analyses it again.
    let removed = crate::io::cleanup::interrupt();
    if !removed.is_empty() {
        tracing::warn!(
            "shutdown timeout: {} temporary file(s) of unfinished work removed",
            removed.len()
        );
    }
    Ok(0)
}
