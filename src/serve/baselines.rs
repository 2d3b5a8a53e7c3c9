//! The baselines the service judges with: one per asset named in the configuration's
//! `[baselines]`, the default (`--baseline`) for the others. `SIGHUP` and
//! `POST /api/v1/baselines/reload` read them again; a reload that fails keeps the ones in use.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;

use crate::baseline::Baseline;
use crate::io::baseline_file::read_baseline;
use crate::pipeline::one_line;

/// A loaded baseline and its file.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The file.
    pub path: PathBuf,
    /// The baseline.
    pub baseline: Arc<Baseline>,
}

/// The baselines in use.
#[derive(Debug, Clone, Default)]
pub struct Baselines {
    /// The default.
    pub default: Option<Loaded>,
    /// Per asset.
    pub per_asset: BTreeMap<String, Loaded>,
}

impl Baselines {
    /// Reads the default `default` and the per-asset `per_asset`; the error names the file.
    pub fn load(
        default: Option<&PathBuf>,
        per_asset: &BTreeMap<String, PathBuf>,
    ) -> Result<Self, String> {
        let read = |path: &PathBuf| -> Result<Loaded, String> {
            let baseline = read_baseline(path).map_err(|e| one_line(&e))?;
            Ok(Loaded {
                path: path.clone(),
                baseline: Arc::new(baseline),
            })
        };
        let default = default.map(read).transpose()?;
        let per_asset = per_asset
            .iter()
            .map(|(a, p)| Ok((a.clone(), read(p)?)))
            .collect::<Result<_, String>>()?;
        Ok(Self { default, per_asset })
    }

    /// The baseline of `asset`.
    pub fn for_asset(&self, asset: &str) -> Option<&Loaded> {
        self.per_asset.get(asset).or(self.default.as_ref())
    }

    /// The files in use, as `/api/v1/status` lists them.
    pub fn json(&self) -> serde_json::Value {
        serde_json::json!({
            "default": self.default.as_ref().map(|l| l.path.display().to_string()),
            "per_asset": self.per_asset.iter()
                .map(|(a, l)| (a.clone(), serde_json::Value::from(l.path.display().to_string())))
                .collect::<serde_json::Map<_, _>>(),
        })
    }
}
