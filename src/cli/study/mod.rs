//! `gearcm study`: seed 000's profile-shift study beside its Tables 3 and 4 and ISO 6336, the
//! ISO panel, seed 000's Table 2 (DTE), the detection study, the manufacturing classes and seed
//! 001's herringbone stiffness tables.

mod detection;
mod herringbone;
mod manufacturing;

use std::path::PathBuf;

use anyhow::{Context, bail};
use serde_json::json;

use crate::geometry::{PairGeometry, nominal_contact_ratio};
use crate::io::config::{LoadedGear, load_gear_file};
use crate::io::scenario::{
    DynamicsConfig, IntegratorSettings, OperatingConfig, RunRequest, ScenarioFile, SignalConfig,
};
use crate::pipeline::detection::{LoadSpread, UnitSpread};
use crate::pipeline::simulate::build_simulator;
use crate::stiffness::{MeshModel, Quadrature, iso6336};

use super::common::{Condition, DEFAULT_LINE_LOAD_N_PER_M};
use super::{CliResult, print_json};

/// Arguments of `gearcm study`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  gearcm study shift --gear datasets/gears/spur-22-133.toml\n  gearcm study iso\n  gearcm study detection --scale 0.5 --json\n  gearcm study detection --load-pct 20 100 --condition load\n  gearcm study detection --accuracy-grade 7 --scale 0.5\n  gearcm study manufacturing\n  gearcm study herringbone --positions 200 --slices 50\n  gearcm study herringbone --json"
)]
pub struct Args {
    /// Which study.
    #[arg(value_enum)]
    pub study: Study,
    /// Gear pair file (seed 000 Table 1 pair for the published comparison; `herringbone`
    /// takes seed 001's sun-planet pair, `datasets/gears/seed001-sun-planet-unmodified.toml`,
    /// unless another herringbone file is given).
    #[arg(long, default_value = DEFAULT_GEAR)]
    pub gear: PathBuf,
    /// `herringbone`: slices per helix (2..10000).
    #[arg(long, default_value_t = 100)]
    pub slices: usize,
    /// `herringbone`: sun torque (N m) of the rows that do not set one (Table 4.1: 510).
    #[arg(long, default_value_t = crate::pipeline::herringbone::STUDY_TORQUE_NM)]
    pub torque_nm: f64,
    /// Positions per mesh period.
    #[arg(long, default_value_t = 1000)]
    pub positions: usize,
    /// `detection`, `manufacturing`: the scenario of the as-designed pair.
    #[arg(long, default_value = "datasets/scenarios/seed000-healthy.toml")]
    pub scenario: PathBuf,
    /// Ignored: the detection study keeps its runs in memory and writes nothing (accepted so
    /// that older scripts still run).
    #[arg(long, hide = true)]
    pub out: Option<PathBuf>,
    /// `detection`: factor on the number of test logs (1: 100 healthy, 40 deep cracks, ...).
    #[arg(long, default_value_t = 1.0)]
    pub scale: f64,
    /// `detection`: healthy logs the baseline is built from.
    #[arg(long, default_value_t = 32)]
    pub fleet_logs: u32,
    /// `detection`: draw the fleet's pinion torques over LO..HI percent of the scenario's (and
    /// the test logs' over the range the fleet covers) instead of 400..600 N m.
    #[arg(long, num_args = 2, value_names = ["LO", "HI"])]
    pub load_pct: Option<Vec<f64>>,
    /// `detection`: the baseline's `--condition` (with --load-pct).
    #[arg(long, value_enum, default_value_t = Condition::None, requires = "load_pct")]
    pub condition: Condition,
    /// `detection`: every run a unit of its own with both gears drawn within this ISO 1328-1:2013
    /// tolerance class (1 to 11); adds a crack ladder and the smallest crack depth flagged in at
    /// least 95 % of its logs at no more than 2 % healthy false alarms.
    #[arg(long, value_name = "Q")]
    pub accuracy_grade: Option<i64>,
}

/// Available studies.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Study {
    /// Pinion shift -0.5..0.5 and the compound groups of seed 000 Table 4.
    Shift,
    /// The ISO 6336-1 Method B cross-check panel (mean and single-pair maximum).
    Iso,
    /// Seed 000 Table 2: DTE statistics for pinion shift 0..0.5 at damping ratios 0.07..0.10.
    Dynamics,
    /// Detection rates and the diagnosis confusion table on generated logs.
    Detection,
    /// ISO 1328-1:2013 tolerances by class and the sidebands units of classes 5 to 9 add.
    Manufacturing,
    /// Seed 001 Tables 4.2-4.9: groove, relief, lead and torque against the sliced mesh.
    Herringbone,
}

/// `--gear` when not given.
const DEFAULT_GEAR: &str = "datasets/gears/spur-22-133.toml";

/// The herringbone study's pair when `--gear` is not given.
const HERRINGBONE_GEAR: &str = "datasets/gears/seed001-sun-planet-unmodified.toml";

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
    match args.study {
        Study::Iso => return iso_panel(args, json_out),
        Study::Manufacturing => return manufacturing::run(&args.scenario, json_out),
        Study::Herringbone => {
            let gear = if args.gear == std::path::Path::new(DEFAULT_GEAR) {
                std::path::Path::new(HERRINGBONE_GEAR)
            } else {
                args.gear.as_path()
            };
            let options = crate::pipeline::herringbone::HerringboneOptions {
                slices_per_helix: args.slices,
                positions: args.positions,
                torque_nm: args.torque_nm,
            };
            return herringbone::run(gear, options, json_out);
        }
        Study::Dynamics => return dynamics_table(args, json_out),
        Study::Detection => {
            let loads = match args.load_pct.as_deref() {
                None => None,
                Some(&[lo, hi]) if lo.is_finite() && lo > 0.0 && hi > lo && hi <= 200.0 => {
                    Some(LoadSpread {
                        torque_pct: [lo, hi],
                        condition_on_load: args.condition == Condition::Load,
                    })
                }
                Some(v) => bail!(
                    "--load-pct {v:?}: give LO HI with 0 < LO < HI <= 200 (percent of the scenario's torque)"
                ),
            };
            let units = args
                .accuracy_grade
                .map(|accuracy_grade| UnitSpread { accuracy_grade });
            return detection::run(
                &args.scenario,
                args.scale,
                args.fleet_logs,
                loads,
                units,
                json_out,
            );
        }
        Study::Shift => {}
    }
    let base = load_gear_file(&args.gear)?.spec;
    require_spur_file(&args.gear, &base, "gearcm study shift")?;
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
    outln!(
        "Seed 000 shift study for {} (load 200 N/mm, {} positions per mesh period)",
        args.gear.display(),
        args.positions
    );
    outln!();
    outln!(
        "| case | x1 | x2 | e_a | mean (1e9 N/m) | std (1e8 N/m) | seed mean | seed std | mean vs seed | ISO c_ga b (1e9 N/m) | mean vs ISO |"
    );
    outln!("|---|---|---|---|---|---|---|---|---|---|---|");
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
        outln!(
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
            outln!("\n{}: {}", r["case"].as_str().unwrap_or(""), status);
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
    outln!(
        "| pair | e_a | mean (1e9 N/m) | ISO c_ga b | mean/ISO | single max (1e9 N/m) | ISO c' b | single/ISO |"
    );
    outln!("|---|---|---|---|---|---|---|---|");
    for r in &rows {
        let g = |k: &str| r[k].as_f64().unwrap_or(f64::NAN);
        outln!(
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

/// Seed 000 Table 2: relative change (%) of RMS, SRA, PPV and KV of the DTE against the
/// unshifted pair, for pinion shift 0.1..0.5 (rows) at damping ratio 0.07, 0.08, 0.09, 0.10.
const SEED_TABLE_2: [[[f64; 4]; 5]; 4] = [
    [
        [5.2, 4.8, 3.5, -1.2],
        [10.1, 9.3, 7.8, -0.5],
        [15.3, 14.1, 12.4, 0.8],
        [20.6, 19.0, 17.5, 2.1],
        [25.9, 23.8, 22.9, 3.5],
    ],
    [
        [4.9, 4.5, 3.2, -1.0],
        [9.8, 9.0, 7.5, -0.3],
        [14.9, 13.7, 12.0, 1.0],
        [20.1, 18.5, 17.1, 2.3],
        [25.4, 23.4, 22.5, 3.7],
    ],
    [
        [4.7, 4.3, 3.0, -0.8],
        [9.5, 8.7, 7.2, -0.1],
        [14.5, 13.4, 11.7, 1.2],
        [19.7, 18.1, 16.7, 2.5],
        [24.9, 22.9, 22.1, 3.9],
    ],
    [
        [4.5, 4.1, 2.8, -0.6],
        [9.2, 8.4, 6.9, 0.1],
        [14.1, 13.0, 11.4, 1.4],
        [19.3, 17.7, 16.3, 2.7],
        [24.4, 22.5, 21.7, 4.1],
    ],
];

/// DTE samples of the seed pair (file `args.gear`) at pinion shift `x1` and damping ratio
/// `zeta`: 1000 rpm, 3000 N m on the gear, no friction, bearings 1e10 N/m and 1e3 N s/m,
/// 20 kHz, 0.1..0.3 s (after the start-up transient). The run is built by the simulator builder
/// of `gearcm simulate` ([`build_simulator`]).
fn dte_samples(gear: &LoadedGear, x1: f64, zeta: f64) -> CliResult<Vec<f64>> {
    let spec = gear.spec.with_shifts(Some(x1), None);
    let (z1, z2) = (f64::from(spec.pinion.teeth), f64::from(spec.gear.teeth));
    let fs = 20_000.0;
    let duration_s = 0.3;
    let scenario = ScenarioFile {
        label: "study dynamics".into(),
        gear_file: gear.path.display().to_string(),
        operating: OperatingConfig {
            speed_rpm: 1000.0,
            speed_end_rpm: None,
            // 3000 N m on the gear: the pinion carries z1/z2 of it.
            torque_nm: 3000.0 * z1 / z2,
            fluctuation_nm: 0.0,
            fluctuation_hz: 0.0,
        },
        dynamics: DynamicsConfig {
            damping_ratio: zeta,
            friction_coeff: 0.0,
            bearing_stiffness_n_per_m: 1e10,
            bearing_damping_n_s_per_m: 1e3,
            transient_s: 0.1,
        },
        signal: SignalConfig {
            duration_s,
            sample_rate_hz: fs,
            noise_m_per_s2: 0.0,
            seed: 0,
            sensor: "housing".into(),
            sensor_angle_deg: 0.0,
            resonance: Vec::new(),
        },
        manufacturing: None,
    };
    let request = RunRequest {
        source: gear.path.clone(),
        scenario_text: String::new(),
        scenario,
        gear_text: gear.text.clone(),
        spec,
        label: "study dynamics".into(),
        overrides: serde_json::Value::Null,
        integrator: IntegratorSettings::default(),
    };
    let mut sim = build_simulator(&request, fs)?.simulator;
    let mut out = Vec::with_capacity((0.2 * fs) as usize);
    for i in 0..(duration_s * fs) as usize {
        let s = sim.step();
        if i as f64 >= 0.1 * fs {
            out.push(s.dte_m);
        }
    }
    Ok(out)
}

fn dynamics_table(args: &Args, json_out: bool) -> CliResult<i32> {
    use crate::features::time_stats;
    let base = load_gear_file(&args.gear)?;
    require_spur_file(&args.gear, &base.spec, "gearcm study dynamics")?;
    let dampings = [0.07, 0.08, 0.09, 0.10];
    let stats = |x: &[f64]| {
        let t = time_stats(x);
        [t.rms, t.sra, t.ppv, t.kurtosis]
    };
    let mut rows = Vec::new();
    for (j, &zeta) in dampings.iter().enumerate() {
        let d0 = dte_samples(&base, 0.0, zeta)?;
        let fluct = |d: &[f64]| {
            let m = d.iter().sum::<f64>() / d.len() as f64;
            d.iter().map(|v| v - m).collect::<Vec<f64>>()
        };
        let (s0, f0) = (stats(&d0), stats(&fluct(&d0)));
        for i in 1..=5 {
            let x1 = i as f64 / 10.0;
            let d = dte_samples(&base, x1, zeta)?;
            let (s, f) = (stats(&d), stats(&fluct(&d)));
            let pct = |a: [f64; 4], b: [f64; 4]| {
                (0..4)
                    .map(|k| 100.0 * (a[k] / b[k] - 1.0))
                    .collect::<Vec<f64>>()
            };
            rows.push(json!({
                "pinion_shift": x1, "damping_ratio": zeta,
                "dte_pct": pct(s, s0), "fluctuation_pct": pct(f, f0),
                "seed_pct": SEED_TABLE_2[j][i - 1],
                "dte_rms_m": s[0], "dte_kurtosis": s[3], "fluctuation_rms_m": f[0], "fluctuation_kurtosis": f[3],
            }));
        }
    }
    if json_out {
        print_json(&json!({ "rows": rows, "order": ["rms", "sra", "ppv", "kurtosis"] }));
        return Ok(0);
    }
    outln!(
        "Seed 000 Table 2: relative change (%) against x1 = 0 of RMS / SRA / PPV / KV of the DTE"
    );
    outln!("(1000 rpm, 3000 N m on the gear, no friction, 20 kHz, 0.1-0.3 s)");
    outln!();
    outln!(
        "| x1 | zeta | DTE incl. mean: RMS SRA PPV KV | fluctuation: RMS SRA PPV KV | seed: RMS SRA PPV KV |"
    );
    outln!("|---|---|---|---|---|");
    let f = |v: &serde_json::Value| {
        v.as_array().map_or(String::new(), |a| {
            a.iter()
                .map(|x| format!("{:+.1}", x.as_f64().unwrap_or(f64::NAN)))
                .collect::<Vec<_>>()
                .join(" ")
        })
    };
    for r in &rows {
        outln!(
            "| {} | {} | {} | {} | {} |",
            r["pinion_shift"],
            r["damping_ratio"],
            f(&r["dte_pct"]),
            f(&r["fluctuation_pct"]),
            f(&r["seed_pct"])
        );
    }
    Ok(0)
}

/// Refuses a helical or internal gear file for a study built on the spur mesh model.
fn require_spur_file(
    path: &std::path::Path,
    spec: &crate::geometry::PairSpec,
    study: &str,
) -> CliResult<()> {
    if spec.helix.is_some() || spec.gear.internal {
        let (pair, _) =
            PairGeometry::new(spec.clone()).with_context(|| format!("{}", path.display()))?;
        pair.require_external_spur(study)
            .with_context(|| format!("{}", path.display()))?;
    }
    Ok(())
}
