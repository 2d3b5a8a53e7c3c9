//! `gearcm study shift`: seed 000's profile-shift study beside its Tables 3 and 4 and ISO 6336.

use std::path::PathBuf;

use serde_json::json;

use crate::geometry::{PairGeometry, nominal_contact_ratio};
use crate::io::config::load_gear_file;
use crate::stiffness::{MeshModel, Quadrature, iso6336};

use super::CliResult;
use super::print_json;
use super::stiffness::DEFAULT_LINE_LOAD_N_PER_M;

/// Arguments of `gearcm study`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  gearcm study shift --gear datasets/gears/spur-22-133.toml\n  gearcm study iso"
)]
pub struct Args {
    /// Which study.
    #[arg(value_enum)]
    pub study: Study,
    /// Gear pair file (seed 000 Table 1 pair for the published comparison).
    #[arg(long, default_value = "datasets/gears/spur-22-133.toml")]
    pub gear: PathBuf,
    /// Positions per mesh period.
    #[arg(long, default_value_t = 1000)]
    pub positions: usize,
}

/// Available studies.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Study {
    /// Pinion shift -0.5..0.5 and the compound groups of seed 000 Table 4.
    Shift,
    /// The ISO 6336-1 Method B cross-check panel (mean and single-pair maximum).
    Iso,
}

/// One case of the study and seed 000's published values (mean x1e9 N/m, std x1e8 N/m).
struct Case {
    label: &'static str,
    pinion_shift: f64,
    gear_shift: f64,
    seed: Option<(f64, f64)>,
}

/// Seed 000 Table 3 (pinion shift 0 to -0.5) and Table 4 (groups 1-6); positive single
/// shifts have no published stiffness table (only the DTE statistics of Table 2).
const CASES: &[Case] = &[
    Case {
        label: "x1 -0.5",
        pinion_shift: -0.5,
        gear_shift: 0.0,
        seed: Some((1.665, 2.15)),
    },
    Case {
        label: "x1 -0.4",
        pinion_shift: -0.4,
        gear_shift: 0.0,
        seed: Some((1.660, 2.20)),
    },
    Case {
        label: "x1 -0.3",
        pinion_shift: -0.3,
        gear_shift: 0.0,
        seed: Some((1.655, 2.25)),
    },
    Case {
        label: "x1 -0.2",
        pinion_shift: -0.2,
        gear_shift: 0.0,
        seed: Some((1.650, 2.30)),
    },
    Case {
        label: "x1 -0.1",
        pinion_shift: -0.1,
        gear_shift: 0.0,
        seed: Some((1.645, 2.35)),
    },
    Case {
        label: "x1 0.0",
        pinion_shift: 0.0,
        gear_shift: 0.0,
        seed: Some((1.640, 2.40)),
    },
    Case {
        label: "x1 0.1",
        pinion_shift: 0.1,
        gear_shift: 0.0,
        seed: None,
    },
    Case {
        label: "x1 0.2",
        pinion_shift: 0.2,
        gear_shift: 0.0,
        seed: None,
    },
    Case {
        label: "x1 0.3",
        pinion_shift: 0.3,
        gear_shift: 0.0,
        seed: None,
    },
    Case {
        label: "x1 0.4",
        pinion_shift: 0.4,
        gear_shift: 0.0,
        seed: None,
    },
    Case {
        label: "x1 0.5",
        pinion_shift: 0.5,
        gear_shift: 0.0,
        seed: None,
    },
    Case {
        label: "group 1",
        pinion_shift: 0.4,
        gear_shift: 0.1,
        seed: Some((1.50, 3.0)),
    },
    Case {
        label: "group 2",
        pinion_shift: 0.2,
        gear_shift: 0.1,
        seed: Some((1.55, 2.8)),
    },
    Case {
        label: "group 3",
        pinion_shift: 0.1,
        gear_shift: -0.6,
        seed: Some((1.65, 2.0)),
    },
    Case {
        label: "group 4",
        pinion_shift: 0.1,
        gear_shift: -0.4,
        seed: Some((1.63, 2.2)),
    },
    Case {
        label: "group 5",
        pinion_shift: 0.1,
        gear_shift: -0.1,
        seed: Some((1.60, 2.5)),
    },
    Case {
        label: "group 6",
        pinion_shift: 0.0,
        gear_shift: 0.0,
        seed: Some((1.58, 2.6)),
    },
];

pub(crate) fn run(args: &Args, json_out: bool) -> CliResult<i32> {
    if let Study::Iso = args.study {
        return iso_panel(args, json_out);
    }
    let base = load_gear_file(&args.gear)?.spec;
    let mut rows = Vec::new();
    for case in CASES {
        let spec = base.with_shifts(Some(case.pinion_shift), Some(case.gear_shift));
        let e_formula = nominal_contact_ratio(&spec);
        let iso = iso6336::method_b_for(&spec, e_formula);
        let row = match PairGeometry::new(spec.clone()) {
            Ok((pair, warnings)) => {
                let load = DEFAULT_LINE_LOAD_N_PER_M * pair.spec.face_width_m;
                let model = MeshModel::new(pair, Quadrature::default());
                let s = model.mesh_cycle(args.positions, load)?.summary();
                json!({
                    "case": case.label, "pinion_shift": case.pinion_shift,
                    "gear_shift": case.gear_shift, "status": "ok",
                    "contact_ratio": e_formula,
                    "mean_n_per_m": s.mean_n_per_m, "std_n_per_m": s.std_n_per_m,
                    "iso6336_mesh_n_per_m": iso.mesh_n_per_m,
                    "seed_mean_n_per_m": case.seed.map(|v| v.0 * 1e9),
                    "seed_std_n_per_m": case.seed.map(|v| v.1 * 1e8),
                    "warnings": warnings.iter().map(|w| w.code).collect::<Vec<_>>(),
                })
            }
            Err(e) => json!({
                "case": case.label, "pinion_shift": case.pinion_shift,
                "gear_shift": case.gear_shift, "status": e.to_string(),
                "contact_ratio": e_formula,
                "mean_n_per_m": null, "std_n_per_m": null,
                "iso6336_mesh_n_per_m": iso.mesh_n_per_m,
                "seed_mean_n_per_m": case.seed.map(|v| v.0 * 1e9),
                "seed_std_n_per_m": case.seed.map(|v| v.1 * 1e8),
                "warnings": [],
            }),
        };
        rows.push(row);
    }
    if json_out {
        print_json(&json!({ "gear_file": args.gear.display().to_string(), "rows": rows }));
        return Ok(0);
    }
    println!(
        "Seed 000 shift study for {} (load 200 N/mm, {} positions per mesh period)",
        args.gear.display(),
        args.positions
    );
    println!();
    println!(
        "| case | x1 | x2 | e_a | mean (1e9 N/m) | std (1e8 N/m) | seed mean | seed std | mean vs seed | ISO c_ga b (1e9 N/m) | mean vs ISO |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let f = |v: &serde_json::Value, scale: f64| {
        v.as_f64()
            .map_or("-".to_string(), |x| format!("{:.3}", x / scale))
    };
    for r in &rows {
        let mean = r["mean_n_per_m"].as_f64();
        let seed = r["seed_mean_n_per_m"].as_f64();
        let iso = r["iso6336_mesh_n_per_m"].as_f64().unwrap_or(f64::NAN);
        let pct = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(a), Some(b)) => format!("{:+.1} %", 100.0 * (a / b - 1.0)),
            _ => "-".into(),
        };
        let status = r["status"].as_str().unwrap_or("");
        println!(
            "| {} | {} | {} | {:.4} | {} | {} | {} | {} | {} | {:.3} | {} |",
            r["case"].as_str().unwrap_or(""),
            r["pinion_shift"],
            r["gear_shift"],
            r["contact_ratio"].as_f64().unwrap_or(f64::NAN),
            if status == "ok" {
                f(&r["mean_n_per_m"], 1e9)
            } else {
                "infeasible".into()
            },
            f(&r["std_n_per_m"], 1e8),
            f(&r["seed_mean_n_per_m"], 1e9),
            f(&r["seed_std_n_per_m"], 1e8),
            pct(mean, seed),
            iso / 1e9,
            pct(mean, Some(iso)),
        );
    }
    for r in &rows {
        let status = r["status"].as_str().unwrap_or("");
        if status != "ok" {
            println!("\n{}: {}", r["case"].as_str().unwrap_or(""), status);
        }
    }
    Ok(0)
}

fn iso_panel(args: &Args, json_out: bool) -> CliResult<i32> {
    let mut rows = Vec::new();
    for spec in crate::geometry::examples::iso_panel() {
        let (pair, _) = PairGeometry::new(spec.clone())?;
        let iso = iso6336::method_b(&pair);
        let e = pair.contact_ratio;
        let model = MeshModel::new(pair, Quadrature::default());
        let mean = model
            .mesh_cycle(
                args.positions,
                DEFAULT_LINE_LOAD_N_PER_M * spec.face_width_m,
            )?
            .summary()
            .mean_n_per_m;
        let single = model
            .single_pair_curve(401)
            .iter()
            .map(|p| p.stiffness_n_per_m)
            .fold(0.0, f64::max);
        rows.push(json!({
            "pair": spec.name, "contact_ratio": e,
            "mean_n_per_m": mean, "iso6336_mesh_n_per_m": iso.mesh_n_per_m,
            "single_max_n_per_m": single, "iso6336_single_n_per_m": iso.single_n_per_m,
        }));
    }
    if json_out {
        print_json(&json!({ "rows": rows }));
        return Ok(0);
    }
    println!(
        "| pair | e_a | mean (1e9 N/m) | ISO c_ga b | mean/ISO | single max (1e9 N/m) | ISO c' b | single/ISO |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for r in &rows {
        let g = |k: &str| r[k].as_f64().unwrap_or(f64::NAN);
        println!(
            "| {} | {:.3} | {:.4} | {:.4} | {:.3} | {:.4} | {:.4} | {:.3} |",
            r["pair"].as_str().unwrap_or(""),
            g("contact_ratio"),
            g("mean_n_per_m") / 1e9,
            g("iso6336_mesh_n_per_m") / 1e9,
            g("mean_n_per_m") / g("iso6336_mesh_n_per_m"),
            g("single_max_n_per_m") / 1e9,
            g("iso6336_single_n_per_m") / 1e9,
            g("single_max_n_per_m") / g("iso6336_single_n_per_m"),
        );
    }
    Ok(0)
}
