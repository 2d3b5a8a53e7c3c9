//! verdicts -> flag table: one row per (file, channel, window) with the score, the levels and
//! the `z` of every monitored feature; a log that could not be judged gets one row.

use crate::flags::{CompareOptions, LogVerdict};
use crate::io::table::{Column, Table};

/// The flag table: one row per (file, channel, window) with the score, levels and the `z` of
/// every monitored feature.
pub fn flag_table(verdicts: &[LogVerdict], options: &CompareOptions) -> Table {
    let mut file = Vec::new();
    let mut channel = Vec::new();
    let mut start = Vec::new();
    let mut score = Vec::new();
    let mut level = Vec::new();
    let mut persistent = Vec::new();
    let mut pscore = Vec::new();
    let mut status = Vec::new();
    let mut finding = Vec::new();
    let mut z: Vec<Vec<f64>> = vec![Vec::new(); options.monitored.len()];
    for v in verdicts {
        for c in &v.channels {
            for w in &c.windows {
                file.push(v.file.clone());
                channel.push(c.channel.clone());
                start.push(w.window_start_s);
                score.push(w.score);
                level.push(w.level.map_or("n/a", |l| l.name()).to_string());
                persistent.push(w.persistent_level.name().to_string());
                pscore.push(w.persistent_score);
                status.push(c.status.name().to_string());
                finding.push(c.diagnosis.finding.name().to_string());
                for (k, name) in options.monitored.iter().enumerate() {
                    z[k].push(
                        w.deviations
                            .iter()
                            .find(|d| &d.name == name)
                            .and_then(|d| d.z)
                            .unwrap_or(f64::NAN),
                    );
                }
            }
        }
        if v.channels.is_empty() {
            file.push(v.file.clone());
            channel.push(String::new());
            start.push(f64::NAN);
            score.push(f64::NAN);
            level.push("n/a".into());
            persistent.push(v.status.name().into());
            pscore.push(f64::NAN);
            status.push(v.status.name().into());
            finding.push(v.diagnosis.finding.name().into());
            for col in &mut z {
                col.push(f64::NAN);
            }
        }
    }
    let mut t = Table::default();
    t.push("file", Column::Str(file));
    t.push("channel", Column::Str(channel));
    t.push("window_start_s", Column::F64(start));
    t.push("score", Column::F64(score));
    t.push("level", Column::Str(level));
    t.push("persistent_score", Column::F64(pscore));
    t.push("persistent_level", Column::Str(persistent));
    t.push("channel_status", Column::Str(status));
    t.push("finding", Column::Str(finding));
    for (name, col) in options.monitored.iter().zip(z) {
        t.push(format!("z_{name}"), Column::F64(col));
    }
    t
}
