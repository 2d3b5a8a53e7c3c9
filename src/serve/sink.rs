//! The lake sink: one input's feature and flag rows into the partitioned Parquet lake of
//! [`crate::io::lake`],
//!
//! ```text
//! LAKE/features/asset_id=<asset>/date=<yyyy-mm-dd>/part-serve-<content id>-<k>.parquet
//! LAKE/flags/asset_id=<asset>/date=<yyyy-mm-dd>/part-serve-<content id>-<k>.parquet
//! ```
//!
//! Feature parts are the lake's feature table (layout [`crate::io::lake::LAKE_SCHEMA_VERSION`]:
//! the feature columns with `file` and `window_start_s`, counts as Int64, the asset in the
//! path). Flag parts are `gearcm compare`'s flag table (one row per judged window: `file`,
//! `channel`, `window_start_s`, scores, levels, `z_*`) with `window_start_utc_us`, partitioned
//! the same way. The names depend on the input's content only, each file is written under a
//! temporary name and renamed, so a replay after a crash writes the same bytes under the same
//! names.

use std::collections::BTreeMap;
use std::path::Path;

use crate::features::FeatureRow;
use crate::flags::{CompareOptions, LogVerdict};
use crate::io::lake::{
    FEATURES, ROWS_PER_PART, date_partition, feature_part_table, partition_value,
};
use crate::io::table::{Column, Table, TableError};
use crate::pipeline::flag_table::flag_table;

/// The flag rows' folder in a lake.
pub const FLAGS: &str = "flags";

/// What one input put into the lake.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// Its part files, relative to the lake.
    pub parts: Vec<String>,
    /// Feature rows.
    pub feature_rows: u64,
    /// Flag rows (windows analysed).
    pub flag_rows: u64,
}

/// Why an input's rows could not be written.
#[derive(Debug, thiserror::Error)]
pub enum SinkError {
    /// A folder could not be made.
    #[error("{path}: {source}")]
    Io {
        /// The folder.
        path: std::path::PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A part could not be written.
    #[error(transparent)]
    Table(#[from] TableError),
}

/// The rows `rows` of `table` (in that order).
fn select(table: &Table, rows: &[usize]) -> Table {
    let mut t = Table::default();
    for (name, c) in &table.columns {
        let c = match c {
            Column::F64(v) => Column::F64(rows.iter().map(|&i| v[i]).collect()),
            Column::U64(v) => Column::U64(rows.iter().map(|&i| v[i]).collect()),
            Column::I64(v) => Column::I64(rows.iter().map(|&i| v[i]).collect()),
            Column::OptI64(v) => Column::OptI64(rows.iter().map(|&i| v[i]).collect()),
            Column::Str(v) => Column::Str(rows.iter().map(|&i| v[i].clone()).collect()),
        };
        t.push(name.clone(), c);
    }
    t
}

/// The part name of chunk `k` of content `content`.
fn part_name(content: &str, k: usize) -> String {
    format!("part-serve-{content}-{k:05}.parquet")
}

/// Writes the rows of one input (content id `content`, asset `asset`): its feature rows and the
/// flag rows of its verdict. Returns the parts written.
pub fn write_input(
    lake: &Path,
    content: &str,
    asset: &str,
    rows: &[FeatureRow],
    verdict: &LogVerdict,
    options: &CompareOptions,
) -> Result<Written, SinkError> {
    let asset_dir = format!("asset_id={}", partition_value(asset));
    let mut parts = Vec::new();
    // Features, by date.
    let mut by_date: BTreeMap<String, Vec<&FeatureRow>> = BTreeMap::new();
    for r in rows {
        by_date
            .entry(date_partition(r.window_start_utc_us))
            .or_default()
            .push(r);
    }
    for (date, rs) in &by_date {
        let owned: Vec<FeatureRow> = rs.iter().map(|r| (*r).clone()).collect();
        for (k, chunk) in owned.chunks(ROWS_PER_PART).enumerate() {
            let rel = format!(
                "{FEATURES}/{asset_dir}/date={date}/{}",
                part_name(content, k)
            );
            write_dirs(lake, &rel)?;
            feature_part_table(chunk).write(&lake.join(&rel))?;
            parts.push(rel);
        }
    }
    // Flags: the judged windows, with the UTC start of their feature row.
    let mut utc: BTreeMap<(String, u64), Option<i64>> = BTreeMap::new();
    for r in rows {
        utc.insert(
            (r.channel.clone(), r.window_start_s.to_bits()),
            r.window_start_utc_us,
        );
    }
    let mut table = flag_table(std::slice::from_ref(verdict), options);
    let (Some(Column::Str(channel)), Some(Column::F64(start))) = (
        table.column("channel"),
        table.column(FeatureRow::NAMES.window_start_s),
    ) else {
        unreachable!("the flag table has channel and window_start_s columns");
    };
    let starts: Vec<Option<i64>> = channel
        .iter()
        .zip(start)
        .map(|(c, s)| utc.get(&(c.clone(), s.to_bits())).copied().flatten())
        .collect();
    // A log with no channel gets one row without a window in the flag table: not a window.
    let windows: Vec<usize> = (0..start.len()).filter(|&i| !start[i].is_nan()).collect();
    table.push(
        FeatureRow::NAMES.window_start_utc_us,
        Column::OptI64(starts.clone()),
    );
    let mut by_date: BTreeMap<String, Vec<usize>> = BTreeMap::new();
    for &i in &windows {
        by_date
            .entry(date_partition(starts[i]))
            .or_default()
            .push(i);
    }
    for (date, idx) in &by_date {
        for (k, chunk) in idx.chunks(ROWS_PER_PART).enumerate() {
            let rel = format!("{FLAGS}/{asset_dir}/date={date}/{}", part_name(content, k));
            write_dirs(lake, &rel)?;
            select(&table, chunk).write(&lake.join(&rel))?;
            parts.push(rel);
        }
    }
    Ok(Written {
        parts,
        feature_rows: rows.len() as u64,
        flag_rows: windows.len() as u64,
    })
}

fn write_dirs(lake: &Path, rel: &str) -> Result<(), SinkError> {
    let path = lake.join(rel);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(|source| SinkError::Io {
            path: parent.to_path_buf(),
            source,
        })?;
    }
    Ok(())
}

/// Removes the temporaries (hidden `.*.tmp` files) a killed run left under the lake's feature,
/// flag and checkpoint folders; returns how many.
pub fn remove_stale_temporaries(lake: &Path) -> usize {
    let mut removed = 0;
    let mut stack = vec![lake.join(FEATURES), lake.join(FLAGS), lake.join("_serve")];
    while let Some(dir) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            let name = entry.file_name().to_string_lossy().into_owned();
            if path.is_dir() {
                stack.push(path);
            } else if name.starts_with('.')
                && name.ends_with(".tmp")
                && std::fs::remove_file(&path).is_ok()
            {
                removed += 1;
            }
        }
    }
    removed
}
