//! The service's configuration: a TOML file (`--config serve.toml`) whose keys the command-line
//! flags override. Unknown keys are refused (a misspelt key must not fall back to a default in
//! silence); paths in the file are relative to the file's folder.
//!
//! ```toml
//! inbox = "inbox"                 # the folder the loggers drop files into
//! lake = "lake"                   # the Parquet lake (features, flags, the checkpoint)
//! baseline = "baseline.json"      # the default baseline
//! listen = "127.0.0.1:8080"       # HTTP address (port 0: any free port)
//! poll_interval_s = 1.0           # the polling fallback's period
//! settle_s = 2.0                  # a file is complete once its size is stable this long
//! shutdown_timeout_s = 25.0       # SIGTERM: exit 0 within this time
//! queue_files = 8                 # files waiting for a worker at most (backpressure)
//! workers = 2                     # files analysed at once (default: the CPUs)
//! window_s = 1.0                  # feature window, as `gearcm features --window-s`
//! sample_rate_hz = 20000.0        # CSV logs (they carry none)
//! shaft_hz = 25.0                 # a constant pinion speed instead of the tacho
//! gear = "gear.toml"              # tooth counts instead of the logs' metadata
//! alert_z = 4.0                   # thresholds instead of the baseline's calibrated ones
//! danger_z = 8.0
//! persist_k = 3
//! persist_n = 5
//!
//! [baselines]                     # per-asset baselines (the default for the others)
//! gb-17 = "gb-17.json"
//! ```

use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::time::Duration;

use serde::Deserialize;

use crate::flags::{CompareOptions, Persistence};
use crate::io::config::load_gear_file;
use crate::pipeline::extract::ExtractSettings;
use crate::pipeline::judge::compare_options;

/// The default HTTP address: loopback only.
pub const DEFAULT_LISTEN: &str = "127.0.0.1:8080";

/// The default shutdown timeout (s): under Kubernetes' 30 s grace period.
pub const DEFAULT_SHUTDOWN_TIMEOUT_S: f64 = 25.0;

/// Why the configuration cannot be used (exit 2): the message names the file, the key and the
/// value.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file cannot be read.
    #[error("{path}: cannot read the file: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Malformed TOML, an unknown or a mistyped key.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// What the parser said (it names the key and the line).
        message: String,
    },
    /// A required setting is given neither in the file nor as a flag.
    #[error("{what} is not given: pass {flag} or set `{key}` in --config")]
    Missing {
        /// What it is.
        what: &'static str,
        /// Its flag.
        flag: &'static str,
        /// Its key.
        key: &'static str,
    },
    /// Settings the feature or compare stage refuses (the message names the flag and value).
    #[error("{0}")]
    Settings(String),
    /// A value is out of range.
    #[error("{key} = {value}: {expected}")]
    Value {
        /// The key (and the flag).
        key: String,
        /// The value.
        value: String,
        /// What would be right.
        expected: String,
    },
}

/// The keys of `serve.toml`, all optional (flags override them).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileConfig {
    /// The inbox folder.
    pub inbox: Option<PathBuf>,
    /// The lake folder.
    pub lake: Option<PathBuf>,
    /// The default baseline.
    pub baseline: Option<PathBuf>,
    /// Per-asset baselines.
    #[serde(default)]
    pub baselines: std::collections::BTreeMap<String, PathBuf>,
    /// HTTP address.
    pub listen: Option<String>,
    /// Polling period (s).
    pub poll_interval_s: Option<f64>,
    /// Stable time of a complete file (s).
    pub settle_s: Option<f64>,
    /// Shutdown timeout (s).
    pub shutdown_timeout_s: Option<f64>,
    /// Queue length (files).
    pub queue_files: Option<usize>,
    /// Worker threads.
    pub workers: Option<usize>,
    /// Feature window (s).
    pub window_s: Option<f64>,
    /// Sample rate of CSV logs (Hz).
    pub sample_rate_hz: Option<f64>,
    /// Constant pinion speed (Hz).
    pub shaft_hz: Option<f64>,
    /// Gear file.
    pub gear: Option<PathBuf>,
    /// Alert threshold.
    pub alert_z: Option<f64>,
    /// Danger threshold.
    pub danger_z: Option<f64>,
    /// Persistence k.
    pub persist_k: Option<usize>,
    /// Persistence n.
    pub persist_n: Option<usize>,
}

impl FileConfig {
    /// Reads `path`, its relative paths made relative to its folder.
    pub fn read(path: &Path) -> Result<Self, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        let mut c: FileConfig = toml::from_str(&text).map_err(|e| ConfigError::Parse {
            path: path.to_path_buf(),
            message: e.to_string().replace('\n', " "),
        })?;
        let dir = path.parent().unwrap_or(Path::new(""));
        let rel = |p: &mut PathBuf| {
            if p.is_relative() {
                *p = dir.join(&*p);
            }
        };
        for p in [&mut c.inbox, &mut c.lake, &mut c.baseline, &mut c.gear]
            .into_iter()
            .flatten()
        {
            rel(p);
        }
        for p in c.baselines.values_mut() {
            rel(p);
        }
        Ok(c)
    }

    /// `self` with every key `over` sets replacing this one's (per-asset baselines merged).
    pub fn overridden_by(mut self, over: FileConfig) -> Self {
        macro_rules! take {
            ($($k:ident),*) => { $( if over.$k.is_some() { self.$k = over.$k; } )* };
        }
        take!(
            inbox,
            lake,
            baseline,
            listen,
            poll_interval_s,
            settle_s,
            shutdown_timeout_s,
            queue_files,
            workers,
            window_s,
            sample_rate_hz,
            shaft_hz,
            gear,
            alert_z,
            danger_z,
            persist_k,
            persist_n
        );
        self.baselines.extend(over.baselines);
        self
    }
}

/// The checked configuration the service runs with.
#[derive(Debug, Clone)]
pub struct ServeConfig {
    /// The inbox folder.
    pub inbox: PathBuf,
    /// The lake folder.
    pub lake: PathBuf,
    /// The default baseline (None: only assets of `baselines` are judged).
    pub baseline: Option<PathBuf>,
    /// Per-asset baselines.
    pub baselines: std::collections::BTreeMap<String, PathBuf>,
    /// HTTP address.
    pub listen: SocketAddr,
    /// Polling period.
    pub poll_interval: Duration,
    /// A file is complete once stable this long.
    pub settle: Duration,
    /// SIGTERM: exit within this.
    pub shutdown_timeout: Duration,
    /// Files waiting for a worker at most.
    pub queue_files: usize,
    /// Worker threads.
    pub workers: usize,
    /// How logs are read.
    pub settings: ExtractSettings,
    /// How windows are judged.
    pub options: CompareOptions,
}

/// A positive, finite number of seconds.
fn seconds(key: &str, v: f64, max_s: f64) -> Result<Duration, ConfigError> {
    if !(v.is_finite() && v >= 0.0 && v <= max_s) {
        return Err(ConfigError::Value {
            key: key.to_string(),
            value: v.to_string(),
            expected: format!("a number of seconds from 0 to {max_s}"),
        });
    }
    Ok(Duration::from_secs_f64(v))
}

impl ServeConfig {
    /// The configuration of `file` (the `--config` file's keys overridden by the flags),
    /// checked.
    pub fn from_file(c: FileConfig) -> Result<Self, ConfigError> {
        let inbox = c.inbox.ok_or(ConfigError::Missing {
            what: "the inbox folder",
            flag: "--inbox DIR",
            key: "inbox",
        })?;
        let lake = c.lake.ok_or(ConfigError::Missing {
            what: "the lake folder",
            flag: "--lake DIR",
            key: "lake",
        })?;
        if c.baseline.is_none() && c.baselines.is_empty() {
            return Err(ConfigError::Missing {
                what: "a baseline",
                flag: "--baseline FILE",
                key: "baseline",
            });
        }
        let listen_text = c.listen.unwrap_or_else(|| DEFAULT_LISTEN.to_string());
        let listen: SocketAddr = listen_text.parse().map_err(|_| ConfigError::Value {
            key: "listen".into(),
            value: listen_text.clone(),
            expected: "an address and port such as 127.0.0.1:8080 (port 0: any free port)".into(),
        })?;
        let poll_interval = seconds("poll_interval_s", c.poll_interval_s.unwrap_or(1.0), 3600.0)?;
        if poll_interval.is_zero() {
            return Err(ConfigError::Value {
                key: "poll_interval_s".into(),
                value: "0".into(),
                expected: "a period above 0 s".into(),
            });
        }
        let settle = seconds("settle_s", c.settle_s.unwrap_or(2.0), 3600.0)?;
        let shutdown_timeout = seconds(
            "shutdown_timeout_s",
            c.shutdown_timeout_s.unwrap_or(DEFAULT_SHUTDOWN_TIMEOUT_S),
            3600.0,
        )?;
        let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
        let workers = c.workers.unwrap_or(cpus);
        let queue_files = c.queue_files.unwrap_or(2 * workers.max(1));
        for (key, v) in [("workers", workers), ("queue_files", queue_files)] {
            if !(1..=1024).contains(&v) {
                return Err(ConfigError::Value {
                    key: key.into(),
                    value: v.to_string(),
                    expected: "a count from 1 to 1024".into(),
                });
            }
        }
        let mut settings = ExtractSettings::checked(
            c.window_s.unwrap_or(1.0),
            c.sample_rate_hz,
            None,
            c.shaft_hz,
        )
        .map_err(|e| ConfigError::Settings(e.to_string()))?;
        if let Some(g) = &c.gear {
            let g = load_gear_file(g).map_err(|e| ConfigError::Settings(format!("gear: {e}")))?;
            settings.teeth = Some((g.spec.pinion.teeth, g.spec.gear.teeth));
        }
        let options = compare_options(
            c.alert_z,
            c.danger_z,
            c.persist_k.unwrap_or(Persistence::default().k),
            c.persist_n.unwrap_or(Persistence::default().n),
        )
        .map_err(ConfigError::Settings)?;
        Ok(Self {
            inbox,
            lake,
            baseline: c.baseline,
            baselines: c.baselines,
            listen,
            poll_interval,
            settle,
            shutdown_timeout,
            queue_files,
            workers,
            settings,
            options,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unknown_key_is_refused_by_name() {
        let dir = std::env::temp_dir().join(format!("gearcm-serve-config-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("serve.toml");
        std::fs::write(&path, "inbox = \"in\"\nsetle_s = 3\n").unwrap();
        let e = FileConfig::read(&path).unwrap_err().to_string();
        assert!(e.contains("serve.toml") && e.contains("setle_s"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn flags_override_the_file_and_paths_follow_the_file() {
        let file = FileConfig {
            inbox: Some("a".into()),
            settle_s: Some(5.0),
            ..FileConfig::default()
        };
        let flags = FileConfig {
            settle_s: Some(0.5),
            ..FileConfig::default()
        };
        let c = file.overridden_by(flags);
        assert_eq!(c.settle_s, Some(0.5));
        assert_eq!(c.inbox, Some(PathBuf::from("a")));
    }
}
