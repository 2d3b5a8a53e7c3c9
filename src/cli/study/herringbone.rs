//! `gearcm study herringbone`: seed 001's Tables 4.2-4.9 beside gearcm's sliced mesh
//! ([`crate::pipeline::herringbone`]).

use std::path::Path;

use anyhow::Context;
use serde_json::json;

use crate::io::config::load_gear_file;
use crate::pipeline::herringbone::{HerringboneOptions, herringbone_study, reason, row_count};

use super::super::common::progress_bar;
use super::super::{CliResult, print_json};

pub(crate) fn run(gear: &Path, options: HerringboneOptions, json_out: bool) -> CliResult<i32> {
    let loaded = load_gear_file(gear)?;
    let bar = progress_bar(row_count(), "{pos}/{len} rows {elapsed}", json_out);
    let result = herringbone_study(&loaded.spec, options, &|| bar.inc(1));
    bar.finish_and_clear();
    let (rows, warnings) = result.with_context(|| format!("{}", gear.display()))?;
    for w in &warnings {
        tracing::warn!(code = w.code, "{}: {}", gear.display(), w.message);
    }
    if json_out {
        print_json(&json!({
            "gear_file": gear.display().to_string(),
            "slices_per_helix": options.slices_per_helix,
            "positions": options.positions,
            "torque_nm": options.torque_nm,
            "rows": rows,
        }));
        return Ok(0);
    }
    outln!(
        "Seed 001 Tables 4.2-4.9 beside gearcm: {} (modifications replaced per row), {} slices per helix, {} positions per mesh period, {} N m unless the row sets it",
        gear.display(),
        options.slices_per_helix,
        options.positions,
        options.torque_nm
    );
    outln!(
        "Stiffness normal to the flank, both helices, 1e8 N/m; fluctuation = max - min; delta = gearcm's largest loaded approach (um)."
    );
    outln!();
    outln!(
        "| table | parameter | value | e'_a seed | gearcm | diff | e'_b seed | gearcm | diff | mean seed | gearcm | diff | fluct. seed | gearcm | diff | delta |"
    );
    outln!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in &rows {
        let (s, g, d) = (&r.seed, &r.gearcm, &r.difference);
        outln!(
            "| {} | {} | {} | {:.3} | {:.3} | {:+.3} | {:.3} | {:.3} | {:+.3} | {:.3} | {:.3} | {:+.1} % | {:.3} | {:.3} | {:+.1} % | {:.1} |",
            r.table,
            r.parameter,
            r.value,
            s.loaded_transverse_contact_ratio,
            g.loaded_transverse_contact_ratio,
            d.loaded_transverse_contact_ratio,
            s.loaded_overlap_ratio,
            g.loaded_overlap_ratio,
            d.loaded_overlap_ratio,
            s.mean_n_per_m / 1e8,
            g.mean_n_per_m / 1e8,
            d.mean_pct,
            s.fluctuation_n_per_m / 1e8,
            g.fluctuation_n_per_m / 1e8,
            d.fluctuation_pct,
            crate::units::um_from_m(g.max_loaded_te_m),
        );
    }
    outln!();
    // Each reason once, with the tables it explains.
    let mut reasons: Vec<(&str, Vec<&str>)> = Vec::new();
    for r in &rows {
        let why = reason(r.table);
        match reasons.iter_mut().find(|(w, _)| *w == why) {
            Some((_, tables)) if tables.contains(&r.table) => {}
            Some((_, tables)) => tables.push(r.table),
            None => reasons.push((why, vec![r.table])),
        }
    }
    for (why, tables) in reasons {
        outln!("- Tables {}: {why}", tables.join(", "));
    }
    Ok(0)
}
