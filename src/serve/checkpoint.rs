//! The checkpoint: one small JSON record per input content, `LAKE/_serve/inputs/<id>.json`,
//! written atomically (temporary name + rename). The `_` folder is one every lake reader skips.
//!
//! An input is *claimed* (its content id and the name it is analysed under) before anything of
//! it goes into the lake, and *done* (with its row counts and verdict) after its last part is
//! renamed into place. A restart analyses again what is claimed but not done, under the
//! claimed name, so the replay writes the same rows under the same part names; what is done
//! is never analysed or counted again, whatever name its content arrives under.
//!
//! Records carry no time and no host: the same inputs give the same checkpoint.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use crate::io::atomic::write_bytes;

/// The checkpoint's folder inside the lake.
pub const CHECKPOINT_DIR: &str = "_serve/inputs";

/// Where an input stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InputState {
    /// Being analysed: nothing or part of it may be in the lake.
    Claimed,
    /// Its rows are all in the lake.
    Done,
}

/// One input's record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputRecord {
    /// Its content id ([`super::source::content_id`]).
    pub content: String,
    /// The name it is analysed under (its path relative to the inbox).
    pub file: String,
    /// Its asset.
    pub asset: String,
    /// Claimed or done.
    pub state: InputState,
    /// Feature rows written (done only).
    #[serde(default)]
    pub feature_rows: u64,
    /// Flag rows written: the windows analysed (done only).
    #[serde(default)]
    pub flag_rows: u64,
    /// Its part files, relative to the lake (done only).
    #[serde(default)]
    pub parts: Vec<String>,
    /// Its verdict (done only), as [`super::state::VerdictEntry`].
    #[serde(default)]
    pub verdict: Option<serde_json::Value>,
}

/// Why the checkpoint cannot be read or written.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// A file operation failed.
    #[error("{path}: {message}")]
    Io {
        /// The path.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// The checkpoint of a lake, held in memory and written through.
#[derive(Debug)]
pub struct Checkpoint {
    dir: PathBuf,
    records: Mutex<BTreeMap<String, InputRecord>>,
}

impl Checkpoint {
    /// Opens (making) the checkpoint of the lake `lake` and reads its records.
    pub fn open(lake: &Path) -> Result<Self, CheckpointError> {
        let dir = lake.join(CHECKPOINT_DIR);
        let io = |path: &Path, e: &dyn std::fmt::Display| CheckpointError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        std::fs::create_dir_all(&dir).map_err(|e| io(&dir, &e))?;
        let mut records = BTreeMap::new();
        for entry in std::fs::read_dir(&dir).map_err(|e| io(&dir, &e))? {
            let path = entry.map_err(|e| io(&dir, &e))?.path();
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
            if name.starts_with('.') {
                // A temporary of a write killed before its rename.
                let _ = std::fs::remove_file(&path);
                continue;
            }
            if !name.ends_with(".json") {
                continue;
            }
            let text = std::fs::read_to_string(&path).map_err(|e| io(&path, &e))?;
            let r: InputRecord = serde_json::from_str(&text).map_err(|e| io(&path, &e))?;
            records.insert(r.content.clone(), r);
        }
        Ok(Self {
            dir,
            records: Mutex::new(records),
        })
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, BTreeMap<String, InputRecord>> {
        self.records.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The record of content `id`.
    pub fn get(&self, id: &str) -> Option<InputRecord> {
        self.lock().get(id).cloned()
    }

    /// Every record, by content id.
    pub fn records(&self) -> Vec<InputRecord> {
        self.lock().values().cloned().collect()
    }

    /// Writes `record` (replacing the record of its content).
    pub fn put(&self, record: InputRecord) -> Result<(), CheckpointError> {
        let path = self.dir.join(format!("{}.json", record.content));
        let mut text = serde_json::to_string_pretty(&record).unwrap_or_default();
        text.push('\n');
        write_bytes(&path, text.as_bytes()).map_err(|e| CheckpointError::Io {
            path: path.clone(),
            message: e.to_string(),
        })?;
        self.lock().insert(record.content.clone(), record);
        Ok(())
    }

    /// The done inputs: how many, their feature rows and their flag rows.
    pub fn totals(&self) -> (u64, u64, u64) {
        let r = self.lock();
        let done = r.values().filter(|r| r.state == InputState::Done);
        done.fold((0, 0, 0), |(f, rows, flags), r| {
            (f + 1, rows + r.feature_rows, flags + r.flag_rows)
        })
    }
}
