//! `GET /api/v1/assets/{asset}/report`: the HTML report of `gearcm report` over an asset's
//! latest logs ([`RECENT_LOGS`] at most), judged again from the inbox with the asset's baseline
//! in use (the report draws each channel's last window, which the lake does not keep).

use crate::pipeline::compare::Compared;
use crate::pipeline::judge::judge_file;
use crate::pipeline::one_line;
use crate::pipeline::report::report_data;
use crate::report::render_html;

use super::Shared;

/// How many of an asset's latest logs the report covers.
pub const RECENT_LOGS: usize = 5;

/// Why there is no report.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum NoReport {
    /// No analysed log of that asset.
    UnknownAsset(String),
    /// The asset has no baseline now, or none of its logs can be read from the inbox.
    Unavailable(String),
}

/// The HTML report of `asset`'s latest logs.
pub fn asset_report(shared: &Shared, asset: &str) -> Result<String, NoReport> {
    let files: Vec<String> = {
        let state = shared.state();
        let Some(entries) = state.assets.get(asset) else {
            return Err(NoReport::UnknownAsset(format!("no asset `{asset}`")));
        };
        let skip = entries.len().saturating_sub(RECENT_LOGS);
        entries.iter().skip(skip).map(|e| e.file.clone()).collect()
    };
    let Some(loaded) = shared.baselines().for_asset(asset).cloned() else {
        return Err(NoReport::Unavailable(format!(
            "asset `{asset}` has no baseline"
        )));
    };
    let options = shared.config.options.clone();
    let mut compared = Compared {
        verdicts: Vec::new(),
        options: options.clone(),
        plots: Vec::new(),
        notes: Vec::new(),
    };
    for file in &files {
        let path = shared.config.inbox.join(file);
        match judge_file(
            &path,
            file,
            asset,
            &shared.config.settings,
            &loaded.baseline,
            &options,
        ) {
            Ok(j) => {
                compared.verdicts.push(j.verdict);
                compared.plots.extend(j.plots);
            }
            Err(e) => compared.notes.push(format!("{file}: {}", one_line(&e))),
        }
    }
    if compared.verdicts.is_empty() {
        return Err(NoReport::Unavailable(format!(
            "none of asset `{asset}`'s latest logs can be read from the inbox: {}",
            compared.notes.join("; ")
        )));
    }
    let note = format!(
        "The latest {} log(s) of asset {asset} in {}, compared with {}.{}",
        compared.verdicts.len(),
        shared.config.inbox.display(),
        loaded.path.display(),
        if compared.notes.is_empty() {
            String::new()
        } else {
            format!(" Not readable: {}.", compared.notes.join("; "))
        }
    );
    let title = format!("gearcm condition report: {asset}");
    let data = report_data(&title, &note, &loaded.baseline, &loaded.path, &compared);
    Ok(render_html(&data))
}
