//! Baselines conditioned on load: the healthy centre and spread of each feature as functions of
//! the load, so that a window is judged against what a healthy machine gives at its own load.
//!
//! Within one channel and speed bin the healthy windows are grouped into load *nodes*: each
//! distinct load is a node, and consecutive loads are merged until every node holds at least
//! [`NODE_MIN_WINDOWS`] windows (the node's load is then the median of its windows' loads).
//! With fewer than two nodes there is nothing to condition on and the bin keeps its pooled
//! statistics (a single operating point gives today's verdicts).
//!
//! For every feature:
//!
//! * the **centre** `c(L)` is the piecewise-linear interpolant of the node medians `c_k` in the
//!   load (constant beyond the outer nodes, up to the outermost healthy load);
//! * the **within-node scatter** is the [`RobustStats`] of the residuals `x_i - c(L_i)` of all
//!   windows (median, MAD, 5 and 95 % quantiles), pooled over the nodes;
//! * the **between-node** standard deviation `sigma_b` is a method-of-moments variance
//!   component (as in one-way random-effects analysis of variance; Searle, Casella and
//!   McCulloch, *Variance Components*, Wiley 1992, ch. 3): each interior node's median is
//!   predicted by interpolating its two neighbours, `e_k = c_k - (w c_{k-1} + (1 - w) c_{k+1})`,
//!   and the part of `mean(e_k^2)` that the within-node scatter does not explain,
//!   `sigma_b^2 = max(0, mean(e_k^2 - (pi/2) sigma_w^2 (1/n_k + w^2/n_{k-1} + (1-w)^2/n_{k+1})))`
//!   (the variance of a median of `n` Gaussian values is `pi sigma^2 / (2 n)`), is the scatter
//!   of healthy files about the curve that a new file at an interpolated load also has. With
//!   two nodes it cannot be estimated and is 0.
//!
//! At a load `L` inside the covered range the feature's statistics are then
//! [`LoadCurve::stats_at`]: median `c(L) + median(r)`, MAD `sqrt(MAD_r^2 + (sigma_b/1.4826)^2)`
//! and the quantile distances combined with `1.645 sigma_b` the same way, so the flag stage's
//! robust deviation (`flags::Thresholds::deviation`) applies unchanged. A feature exactly
//! linear in load with Gaussian scatter gives residuals of that Gaussian, and z-scores of unit
//! spread (tested). Outside the covered range no centre is extrapolated: the window's verdict is
//! `outside_baseline_range`.
//!
//! Local polynomial smoothing of this kind (Cleveland 1979, "Robust locally weighted regression
//! and smoothing scatterplots", JASA 74) and operating-state ("power-bin") baselines of wind
//! turbine condition monitoring are the background; the piecewise-linear interpolant is the
//! simplest member that follows a load trend through every healthy operating point.

use std::collections::BTreeMap;

use super::stats::{MAD_TO_SIGMA, RobustStats, Z95};

/// Fewest windows of a load node: the median of fewer than five values has a standard error
/// above half the scatter (`1.25 sigma / sqrt(n)`), which the curve would carry.
pub const NODE_MIN_WINDOWS: usize = 5;

/// The load model of one channel and speed bin.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LoadModel {
    /// The conditioning variable (`load`).
    pub variable: String,
    /// Unit of the load (as the feature tables give it).
    pub unit: String,
    /// Lowest and highest healthy load: the covered range.
    pub range: [f64; 2],
    /// Load of each node, ascending.
    pub nodes: Vec<f64>,
    /// Windows behind each node.
    pub node_windows: Vec<u64>,
    /// Files behind each node.
    pub node_files: Vec<u64>,
    /// The curve of each feature.
    pub features: BTreeMap<String, LoadCurve>,
}

/// One feature against load.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LoadCurve {
    /// Node loads with a finite centre, ascending.
    pub loads: Vec<f64>,
    /// The median of the node's windows at each of `loads`.
    pub centres: Vec<f64>,
    /// Robust statistics of the residuals `x - c(L)` of every healthy window.
    pub residual: RobustStats,
    /// Between-node standard deviation (feature units).
    pub between_sigma: f64,
}

/// The load nodes of a set of windows ([`LoadModel::nodes`]).
#[derive(Debug, Clone, PartialEq)]
pub struct LoadNodes {
    /// The node of each window.
    pub of: Vec<usize>,
    /// Load of each node (the median of its windows' loads), ascending.
    pub loads: Vec<f64>,
    /// Windows behind each node.
    pub windows: Vec<u64>,
    /// Files behind each node.
    pub files: Vec<u64>,
}

/// Why a window cannot be judged against a load model.
#[derive(Debug, Clone, PartialEq)]
pub enum OutsideRange {
    /// The window has no load.
    NoLoad,
    /// The window's load is in another unit.
    Unit(String),
    /// The load is outside the covered range.
    Outside(f64),
}

/// Linear interpolation of `ys` at `x` over ascending `xs`, constant beyond the ends.
fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let k = xs.partition_point(|v| *v <= x).clamp(1, n - 1);
    let (x0, x1) = (xs[k - 1], xs[k]);
    let w = (x - x0) / (x1 - x0);
    ys[k - 1] + w * (ys[k] - ys[k - 1])
}

impl LoadCurve {
    /// The healthy centre `c(L)`.
    pub fn centre(&self, load: f64) -> f64 {
        interpolate(&self.loads, &self.centres, load)
    }

    /// The feature's statistics at load `load` (see the module documentation).
    pub fn stats_at(&self, load: f64) -> RobustStats {
        let r = &self.residual;
        let b = self.between_sigma;
        let c = self.centre(load);
        let median = c + r.median;
        let up = (r.q95 - r.median).hypot(Z95 * b);
        let down = (r.median - r.q05).hypot(Z95 * b);
        RobustStats {
            count: r.count,
            nonfinite: r.nonfinite,
            median,
            mad: r.mad.hypot(b / MAD_TO_SIGMA),
            q05: median - down,
            q95: median + up,
            min: c + r.min,
            max: c + r.max,
        }
    }
}

impl LoadModel {
    /// Groups windows by load into nodes: `loads[i]` and `files[i]` of window `i`; `None` with
    /// fewer than two nodes.
    pub fn nodes(loads: &[f64], files: &[&str]) -> Option<LoadNodes> {
        let mut order: Vec<usize> = (0..loads.len()).collect();
        order.sort_by(|&a, &b| loads[a].total_cmp(&loads[b]));
        // Groups of equal loads, in ascending order.
        let mut groups: Vec<Vec<usize>> = Vec::new();
        for &i in &order {
            match groups.last_mut() {
                Some(g) if loads[g[0]] == loads[i] => g.push(i),
                _ => groups.push(vec![i]),
            }
        }
        // Merge consecutive groups until each holds NODE_MIN_WINDOWS; a short last one joins
        // the one before.
        let mut nodes: Vec<Vec<usize>> = Vec::new();
        let mut open: Vec<usize> = Vec::new();
        for g in groups {
            open.extend(g);
            if open.len() >= NODE_MIN_WINDOWS {
                nodes.push(std::mem::take(&mut open));
            }
        }
        if !open.is_empty() {
            match nodes.last_mut() {
                Some(last) => last.extend(open),
                None => nodes.push(open),
            }
        }
        if nodes.len() < 2 {
            return None;
        }
        let mut of = vec![0; loads.len()];
        let mut at = Vec::new();
        let mut windows = Vec::new();
        let mut nfiles = Vec::new();
        for (k, idx) in nodes.iter().enumerate() {
            for &i in idx {
                of[i] = k;
            }
            let l: Vec<f64> = idx.iter().map(|&i| loads[i]).collect();
            at.push(RobustStats::from_values(&l).map_or(f64::NAN, |s| s.median));
            windows.push(idx.len() as u64);
            let mut f: Vec<&str> = idx.iter().map(|&i| files[i]).collect();
            f.sort_unstable();
            f.dedup();
            nfiles.push(f.len() as u64);
        }
        Some(LoadNodes {
            of,
            loads: at,
            windows,
            files: nfiles,
        })
    }

    /// The curve of one feature from its healthy values `values[i]` at `loads[i]`, window `i`
    /// in node `node_of[i]` of the model's `nodes`; `None` when fewer than two nodes have a
    /// finite value.
    pub fn curve(
        values: &[f64],
        loads: &[f64],
        node_of: &[usize],
        nodes: &[f64],
    ) -> Option<LoadCurve> {
        let mut per_node: Vec<Vec<f64>> = vec![Vec::new(); nodes.len()];
        for (i, v) in values.iter().enumerate() {
            if v.is_finite() {
                per_node[node_of[i]].push(*v);
            }
        }
        let mut xs = Vec::new();
        let mut cs = Vec::new();
        let mut ns = Vec::new();
        for (k, vals) in per_node.iter().enumerate() {
            if let Ok(s) = RobustStats::from_values(vals) {
                xs.push(nodes[k]);
                cs.push(s.median);
                ns.push(vals.len() as f64);
            }
        }
        if xs.len() < 2 {
            return None;
        }
        let residuals: Vec<f64> = values
            .iter()
            .zip(loads)
            .map(|(v, l)| v - interpolate(&xs, &cs, *l))
            .collect();
        let residual = RobustStats::from_values(&residuals).ok()?;
        let sigma_w = MAD_TO_SIGMA * residual.mad;
        let mut excess = Vec::new();
        for k in 1..xs.len().saturating_sub(1) {
            let w = (xs[k + 1] - xs[k]) / (xs[k + 1] - xs[k - 1]);
            let e = cs[k] - (w * cs[k - 1] + (1.0 - w) * cs[k + 1]);
            let expected = std::f64::consts::FRAC_PI_2
                * sigma_w
                * sigma_w
                * (1.0 / ns[k] + w * w / ns[k - 1] + (1.0 - w) * (1.0 - w) / ns[k + 1]);
            excess.push(e * e - expected);
        }
        let between_sigma = if excess.is_empty() {
            0.0
        } else {
            (excess.iter().sum::<f64>() / excess.len() as f64)
                .max(0.0)
                .sqrt()
        };
        Some(LoadCurve {
            loads: xs,
            centres: cs,
            residual,
            between_sigma,
        })
    }

    /// Whether a window of load `load` in `unit` lies in the covered range: its load, or why
    /// it cannot be judged.
    pub fn check(&self, load: Option<f64>, unit: &str) -> Result<f64, OutsideRange> {
        let l = load.ok_or(OutsideRange::NoLoad)?;
        if unit != self.unit {
            return Err(OutsideRange::Unit(unit.to_string()));
        }
        let [lo, hi] = self.range;
        let slack = 1e-9 * (hi - lo).abs().max(lo.abs()).max(hi.abs());
        if l < lo - slack || l > hi + slack {
            return Err(OutsideRange::Outside(l));
        }
        Ok(l)
    }

    /// The reason of [`LoadModel::check`] in words, with the range.
    pub fn describe(&self, why: &OutsideRange) -> String {
        let [lo, hi] = self.range;
        let u = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        match why {
            OutsideRange::NoLoad => format!(
                "the window has no load, and the baseline follows the load ({lo}{u} to {hi}{u}): give --load or --manifest"
            ),
            OutsideRange::Unit(v) => format!(
                "the window's load is in `{v}`, the baseline's in `{}` ({lo}{u} to {hi}{u})",
                self.unit
            ),
            OutsideRange::Outside(l) => {
                format!("load {l}{u} is outside the baseline's range {lo}{u} to {hi}{u}")
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_linear_between_nodes_and_flat_beyond() {
        let xs = [0.0, 10.0, 30.0];
        let ys = [1.0, 3.0, 2.0];
        assert_eq!(interpolate(&xs, &ys, 5.0), 2.0);
        assert_eq!(interpolate(&xs, &ys, 20.0), 2.5);
        assert_eq!(interpolate(&xs, &ys, 10.0), 3.0);
        assert_eq!(interpolate(&xs, &ys, -1.0), 1.0);
        assert_eq!(interpolate(&xs, &ys, 31.0), 2.0);
    }

    #[test]
    fn short_load_groups_merge_into_nodes_of_five_windows() {
        // Loads 1 (3 windows), 2 (3), 3 (6), 4 (2): 1+2 make a node of 6, 3 one of 6, and the
        // two windows at 4 join it.
        let loads = [
            1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 4.0, 4.0,
        ];
        let files = ["a"; 14];
        let nodes = LoadModel::nodes(&loads, &files).unwrap();
        assert_eq!(nodes.windows, vec![6, 8]);
        assert_eq!(nodes.loads, vec![1.5, 3.0]);
        assert_eq!(nodes.of[0], 0);
        assert_eq!(nodes.of[13], 1);
        assert!(LoadModel::nodes(&[5.0; 20], &["a"; 20]).is_none());
    }
}
