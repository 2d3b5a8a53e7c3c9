//! `gearcm generate`: a labelled data set, many simulated logs plus `labels.parquet`.
//!
//! A sweep file names a base scenario and the parameters to vary:
//!
//! ```toml
//! name = "small"
//! base = "../scenarios/seed000-healthy.toml"   # relative to the sweep file
//! seed = 1              # log i (from 0, in sweep order) gets noise seed `seed + i`
//! duration_s = 0.5      # optional: overrides the base scenario's duration
//! relief_length_mm = 4.0  # optional: length of the tip relief set by relief_amount_um
//! relief_order = 2.0      # optional, default 2 (parabolic)
//!
//! [grid]                # every combination of the lists given (each list optional)
//! pinion_shift = [0.0, 0.25, 0.5]
//! gear_shift = [0.0]
//! relief_amount_um = [0.0, 20.0]  # tip relief of both gears (0: none)
//! speed_rpm = [1500.0]
//! torque_nm = [500.0]
//! noise_m_per_s2 = [0.05]
//! damping_ratio = [0.07]
//! replicates = 1        # logs per combination, each with its own seed
//! [[grid.fault]]        # fault options; kind "none" keeps the base gear file's faults
//! kind = "none"
//! [[grid.fault]]
//! kind = "root_crack"   # root_crack | spall | broken_tooth | missing_tooth
//! member = "pinion"
//! tooth = 0
//! depth_mm = 1.0        # as in a gear file's [[fault]]
//!
//! [random]              # optional: `draws` logs per combination, each value drawn uniformly
//! draws = 4             # from [low, high] with ChaCha8Rng seeded by `seed`
//! pinion_shift = [0.0, 0.5]
//! speed_rpm = [1000.0, 2000.0]
//! torque_nm = [300.0, 700.0]
//! noise_m_per_s2 = [0.01, 0.1]
//! relief_amount_um = [0.0, 30.0]
//! fault_kind = ["none", "root_crack", "spall", "broken_tooth"]  # drawn with equal chance
//! crack_depth_mm = [0.5, 3.0]       # severity of each kind, on pinion tooth 0
//! spall_width_mm = [5.0, 30.0]
//! spall_length_mm = [1.0, 3.0]
//! lost_height_mm = [1.0, 5.0]
//! ```
//!
//! Logs run in parallel (rayon, all cores). A point that fails (bad geometry, sample rate too
//! low, unstable dynamics) is reported on stderr and in the JSON `failed` list, gets status
//! `failed` in `labels.parquet`, and the others are still written. Exit 2 when every point
//! fails. The same sweep file gives the same logs, sample for sample.

use std::path::{Path, PathBuf};

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::json;

use crate::geometry::{Fault, FaultKind, Member, Relief};
use crate::io::scenario::{LoadedScenario, load_scenario_from};
use crate::io::source::{Source, relative_to};
use crate::io::table::{Column, Table};

use super::simulate::{RunInput, RunOutcome, execute};
use super::{CliResult, print_json};

/// Arguments of `gearcm generate`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  gearcm generate --sweep datasets/sweeps/small.toml --out data/small\n  \
gearcm generate --sweep datasets/sweeps/seed000-shift.toml --out data/shift --json"
)]
pub struct Args {
    /// Sweep file (TOML).
    #[arg(long)]
    pub sweep: PathBuf,
    /// Output folder: the logs and labels.parquet.
    #[arg(long)]
    pub out: PathBuf,
}

/// A fault option of a sweep, in gear-file keys; kind `none` adds no fault.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFault {
    /// `none`, `root_crack`, `spall`, `broken_tooth` or `missing_tooth`.
    pub kind: String,
    /// The gear carrying it (default the pinion).
    #[serde(default = "default_member")]
    pub member: Member,
    /// Tooth index (default 0).
    #[serde(default)]
    pub tooth: u32,
    /// Root crack depth (mm).
    pub depth_mm: Option<f64>,
    /// Root crack direction from the tooth centreline (deg, default 45).
    pub angle_deg: Option<f64>,
    /// Spall width across the face (mm).
    pub width_mm: Option<f64>,
    /// Spall length along the profile (mm).
    pub length_mm: Option<f64>,
    /// Broken tooth: height lost from the tip (mm).
    pub lost_height_mm: Option<f64>,
}

fn default_member() -> Member {
    Member::Pinion
}

/// `[grid]` of a sweep.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridConfig {
    /// Pinion shift coefficients.
    pub pinion_shift: Option<Vec<f64>>,
    /// Gear shift coefficients.
    pub gear_shift: Option<Vec<f64>>,
    /// Tip relief amounts of both gears (um).
    pub relief_amount_um: Option<Vec<f64>>,
    /// Pinion speeds (rpm).
    pub speed_rpm: Option<Vec<f64>>,
    /// Pinion torques (N m).
    pub torque_nm: Option<Vec<f64>>,
    /// Sensor noise RMS (m/s^2).
    pub noise_m_per_s2: Option<Vec<f64>>,
    /// Mesh damping ratios.
    pub damping_ratio: Option<Vec<f64>>,
    /// Fault options.
    pub fault: Option<Vec<SweepFault>>,
    /// Logs per combination (default 1).
    pub replicates: Option<u32>,
}

/// `[random]` of a sweep: ranges `[low, high]` drawn uniformly.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomConfig {
    /// Draws per grid combination.
    pub draws: u32,
    /// Pinion shift range.
    pub pinion_shift: Option<[f64; 2]>,
    /// Gear shift range.
    pub gear_shift: Option<[f64; 2]>,
    /// Tip relief amount range (um).
    pub relief_amount_um: Option<[f64; 2]>,
    /// Pinion speed range (rpm).
    pub speed_rpm: Option<[f64; 2]>,
    /// Pinion torque range (N m).
    pub torque_nm: Option<[f64; 2]>,
    /// Noise RMS range (m/s^2).
    pub noise_m_per_s2: Option<[f64; 2]>,
    /// Mesh damping ratio range.
    pub damping_ratio: Option<[f64; 2]>,
    /// Fault kinds, drawn with equal chance.
    pub fault_kind: Option<Vec<String>>,
    /// Root crack depth range (mm).
    pub crack_depth_mm: Option<[f64; 2]>,
    /// Spall width range (mm).
    pub spall_width_mm: Option<[f64; 2]>,
    /// Spall length range (mm).
    pub spall_length_mm: Option<[f64; 2]>,
    /// Broken tooth lost height range (mm).
    pub lost_height_mm: Option<[f64; 2]>,
}

/// A whole sweep file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Name of the data set.
    pub name: String,
    /// Base scenario, relative to the sweep file.
    pub base: String,
    /// First noise seed (log i gets `seed + i`) and seed of the random draws.
    pub seed: u64,
    /// Duration of every log (s); default the base scenario's.
    pub duration_s: Option<f64>,
    /// Length of the tip relief set by `relief_amount_um` (mm); default the base gear's.
    pub relief_length_mm: Option<f64>,
    /// Curve order of that relief (default 2).
    pub relief_order: Option<f64>,
    /// The grid.
    #[serde(default)]
    pub grid: GridConfig,
    /// Random draws.
    pub random: Option<RandomConfig>,
}

/// One point of a sweep: the values set on the base scenario (`None`: the base's).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
struct Point {
    pinion_shift: Option<f64>,
    gear_shift: Option<f64>,
    relief_amount_um: Option<f64>,
    speed_rpm: Option<f64>,
    torque_nm: Option<f64>,
    noise_m_per_s2: Option<f64>,
    damping_ratio: Option<f64>,
    fault: Option<SweepFault>,
}

/// Sets `slot` to a uniform draw from `range` `[low, high]` (to `low` when `high <= low`).
fn draw(rng: &mut ChaCha8Rng, range: &Option<[f64; 2]>, slot: &mut Option<f64>) {
    if let Some([lo, hi]) = *range {
        *slot = Some(if hi > lo {
            rng.random_range(lo..hi)
        } else {
            lo
        });
    }
}

/// Cartesian product of the grid lists, then `draws` random points per combination.
fn expand(sweep: &SweepFile) -> Vec<Point> {
    let g = &sweep.grid;
    let mut points = vec![Point::default()];
    let mut axis = |values: &Option<Vec<f64>>, set: fn(&mut Point, f64)| {
        if let Some(values) = values {
            points = points
                .iter()
                .flat_map(|p| {
                    values.iter().map(move |&v| {
                        let mut q = p.clone();
                        set(&mut q, v);
                        q
                    })
                })
                .collect();
        }
    };
    axis(&g.pinion_shift, |p, v| p.pinion_shift = Some(v));
    axis(&g.gear_shift, |p, v| p.gear_shift = Some(v));
    axis(&g.relief_amount_um, |p, v| p.relief_amount_um = Some(v));
    axis(&g.speed_rpm, |p, v| p.speed_rpm = Some(v));
    axis(&g.torque_nm, |p, v| p.torque_nm = Some(v));
    axis(&g.noise_m_per_s2, |p, v| p.noise_m_per_s2 = Some(v));
    axis(&g.damping_ratio, |p, v| p.damping_ratio = Some(v));
    if let Some(faults) = &g.fault {
        points = points
            .iter()
            .flat_map(|p| {
                faults.iter().map(move |f| Point {
                    fault: Some(f.clone()),
                    ..p.clone()
                })
            })
            .collect();
    }
    let replicates = g.replicates.unwrap_or(1) as usize;
    points = points
        .into_iter()
        .flat_map(|p| std::iter::repeat_n(p, replicates))
        .collect();
    if let Some(r) = &sweep.random {
        let mut rng = ChaCha8Rng::seed_from_u64(sweep.seed);
        let mut out = Vec::with_capacity(points.len() * r.draws as usize);
        for p in &points {
            for _ in 0..r.draws {
                let mut q = p.clone();
                draw(&mut rng, &r.pinion_shift, &mut q.pinion_shift);
                draw(&mut rng, &r.gear_shift, &mut q.gear_shift);
                draw(&mut rng, &r.relief_amount_um, &mut q.relief_amount_um);
                draw(&mut rng, &r.speed_rpm, &mut q.speed_rpm);
                draw(&mut rng, &r.torque_nm, &mut q.torque_nm);
                draw(&mut rng, &r.noise_m_per_s2, &mut q.noise_m_per_s2);
                draw(&mut rng, &r.damping_ratio, &mut q.damping_ratio);
                if let Some(kinds) = r.fault_kind.as_ref().filter(|k| !k.is_empty()) {
                    let kind = kinds[rng.random_range(0..kinds.len())].clone();
                    let mut f = SweepFault {
                        kind: kind.clone(),
                        member: Member::Pinion,
                        tooth: 0,
                        depth_mm: None,
                        angle_deg: None,
                        width_mm: None,
                        length_mm: None,
                        lost_height_mm: None,
                    };
                    match kind.as_str() {
                        "root_crack" => draw(&mut rng, &r.crack_depth_mm, &mut f.depth_mm),
                        "spall" => {
                            draw(&mut rng, &r.spall_width_mm, &mut f.width_mm);
                            draw(&mut rng, &r.spall_length_mm, &mut f.length_mm);
                        }
                        "broken_tooth" => draw(&mut rng, &r.lost_height_mm, &mut f.lost_height_mm),
                        _ => {}
                    }
                    q.fault = Some(f);
                }
                out.push(q);
            }
        }
        points = out;
    }
    points
}

/// The fault of a sweep point; `Ok(None)` for kind `none`.
fn to_fault(f: &SweepFault) -> Result<Option<Fault>, String> {
    let need =
        |key: &str, v: Option<f64>| v.ok_or_else(|| format!("fault kind {} needs {key}", f.kind));
    let kind = match f.kind.as_str() {
        "none" => return Ok(None),
        "root_crack" => FaultKind::RootCrack {
            depth_m: need("depth_mm", f.depth_mm)? * 1e-3,
            angle_rad: f.angle_deg.unwrap_or(45.0).to_radians(),
        },
        "spall" => FaultKind::Spall {
            width_m: need("width_mm", f.width_mm)? * 1e-3,
            length_m: need("length_mm", f.length_mm)? * 1e-3,
            centre_radius_m: None,
        },
        "broken_tooth" => FaultKind::BrokenTooth {
            lost_height_m: need("lost_height_mm", f.lost_height_mm)? * 1e-3,
        },
        "missing_tooth" => FaultKind::MissingTooth,
        other => {
            return Err(format!(
                "fault kind \"{other}\": expected none, root_crack, spall, broken_tooth or missing_tooth"
            ));
        }
    };
    Ok(Some(Fault {
        kind,
        member: f.member,
        tooth: f.tooth,
    }))
}

/// The run of one point on the base scenario.
fn point_input(
    sweep: &SweepFile,
    sweep_path: &Path,
    base: &LoadedScenario,
    point: &Point,
    seed: u64,
) -> Result<(RunInput, String), String> {
    let mut file = base.file.clone();
    if let Some(d) = sweep.duration_s {
        file.signal.duration_s = d;
    }
    file.signal.seed = seed;
    if let Some(v) = point.speed_rpm {
        file.operating.speed_rpm = v;
        file.operating.speed_end_rpm = None;
    }
    if let Some(v) = point.torque_nm {
        file.operating.torque_nm = v;
    }
    if let Some(v) = point.noise_m_per_s2 {
        file.signal.noise_m_per_s2 = v;
    }
    if let Some(v) = point.damping_ratio {
        file.dynamics.damping_ratio = v;
    }
    let mut spec = base
        .gear
        .spec
        .with_shifts(point.pinion_shift, point.gear_shift);
    if let Some(amount_um) = point.relief_amount_um {
        for gear in [&mut spec.pinion, &mut spec.gear] {
            gear.tip_relief = if amount_um == 0.0 {
                None
            } else {
                let length_m = match (sweep.relief_length_mm, gear.tip_relief) {
                    (Some(l), _) => l * 1e-3,
                    (None, Some(r)) => r.length_m,
                    (None, None) => {
                        return Err(format!(
                            "relief_amount_um = {amount_um}: the base gear file has no tip relief, so the sweep needs relief_length_mm"
                        ));
                    }
                };
                Some(Relief {
                    amount_m: amount_um * 1e-6,
                    length_m,
                    order: sweep
                        .relief_order
                        .or(gear.tip_relief.map(|r| r.order))
                        .unwrap_or(2.0),
                })
            };
        }
    }
    let mut label = file.label.clone();
    if let Some(f) = &point.fault
        && let Some(fault) = to_fault(f)?
    {
        spec.faults.push(fault);
        label = f.kind.clone();
    }
    let input = RunInput {
        scenario_path: sweep_path.to_path_buf(),
        scenario_text: base.text.clone(),
        file,
        gear_text: base.gear.text.clone(),
        spec,
        overrides: json!({ "sweep": sweep.name, "point": point, "seed": seed }),
        integrator: Default::default(),
    };
    Ok((input, label))
}

/// Result of one point.
struct PointResult {
    file: String,
    label: String,
    seed: u64,
    outcome: Result<RunOutcome, String>,
}

fn labels_table(points: &[Point], results: &[PointResult], inputs: &[Option<RunInput>]) -> Table {
    let f64s = |f: &dyn Fn(usize) -> Option<f64>| {
        Column::F64(
            (0..points.len())
                .map(|i| f(i).unwrap_or(f64::NAN))
                .collect(),
        )
    };
    let input = |i: usize| inputs[i].as_ref();
    let fault = |i: usize| points[i].fault.as_ref().filter(|f| f.kind != "none");
    let mut t = Table::default();
    t.push(
        "file",
        Column::Str(results.iter().map(|r| r.file.clone()).collect()),
    );
    t.push(
        "label",
        Column::Str(results.iter().map(|r| r.label.clone()).collect()),
    );
    t.push(
        "seed",
        Column::U64(results.iter().map(|r| r.seed).collect()),
    );
    t.push(
        "status",
        Column::Str(
            results
                .iter()
                .map(|r| if r.outcome.is_ok() { "ok" } else { "failed" }.to_string())
                .collect(),
        ),
    );
    t.push(
        "error",
        Column::Str(
            results
                .iter()
                .map(|r| r.outcome.as_ref().err().cloned().unwrap_or_default())
                .collect(),
        ),
    );
    t.push(
        "pinion_shift",
        f64s(&|i| input(i).map(|x| x.spec.pinion.shift_coeff)),
    );
    t.push(
        "gear_shift",
        f64s(&|i| input(i).map(|x| x.spec.gear.shift_coeff)),
    );
    t.push(
        "relief_amount_um",
        f64s(&|i| input(i).map(|x| x.spec.pinion.tip_relief.map_or(0.0, |r| r.amount_m * 1e6))),
    );
    t.push(
        "speed_rpm",
        f64s(&|i| input(i).map(|x| x.file.operating.speed_rpm)),
    );
    t.push(
        "torque_nm",
        f64s(&|i| input(i).map(|x| x.file.operating.torque_nm)),
    );
    t.push(
        "noise_m_per_s2",
        f64s(&|i| input(i).map(|x| x.file.signal.noise_m_per_s2)),
    );
    t.push(
        "damping_ratio",
        f64s(&|i| input(i).map(|x| x.file.dynamics.damping_ratio)),
    );
    t.push(
        "duration_s",
        f64s(&|i| input(i).map(|x| x.file.signal.duration_s)),
    );
    t.push(
        "fault_kind",
        Column::Str(
            (0..points.len())
                .map(|i| fault(i).map_or("none".to_string(), |f| f.kind.clone()))
                .collect(),
        ),
    );
    t.push(
        "fault_member",
        Column::Str(
            (0..points.len())
                .map(|i| {
                    fault(i).map_or(String::new(), |f| match f.member {
                        Member::Pinion => "pinion".to_string(),
                        Member::Gear => "gear".to_string(),
                    })
                })
                .collect(),
        ),
    );
    t.push(
        "fault_tooth",
        Column::I64(
            (0..points.len())
                .map(|i| fault(i).map_or(-1, |f| i64::from(f.tooth)))
                .collect(),
        ),
    );
    t.push(
        "crack_depth_mm",
        f64s(&|i| fault(i).and_then(|f| f.depth_mm)),
    );
    t.push(
        "spall_width_mm",
        f64s(&|i| fault(i).and_then(|f| f.width_mm)),
    );
    t.push(
        "spall_length_mm",
        f64s(&|i| fault(i).and_then(|f| f.length_mm)),
    );
    t.push(
        "lost_height_mm",
        f64s(&|i| fault(i).and_then(|f| f.lost_height_mm)),
    );
    let stat = |g: fn(&RunOutcome) -> f64| {
        Column::F64(
            results
                .iter()
                .map(|r| r.outcome.as_ref().map_or(f64::NAN, g))
                .collect(),
        )
    };
    t.push("sample_rate_hz", stat(|o| o.sample_rate_hz));
    t.push("mesh_frequency_hz", stat(|o| o.mesh_frequency_hz));
    t.push("dte_mean_m", stat(|o| o.stats.dte_mean_m));
    t.push("dte_std_m", stat(|o| o.stats.dte_std_m));
    t.push("dte_rms_m", stat(|o| o.stats.dte_rms_m));
    t
}

/// What a sweep gave.
pub(crate) struct Generated {
    /// Name of the data set.
    pub name: String,
    /// Points in the sweep.
    pub points: usize,
    /// Written logs: path, label, seed and samples.
    pub logs: Vec<(PathBuf, String, u64, u64)>,
    /// JSON of the logs (as `--json` prints them).
    pub logs_json: Vec<serde_json::Value>,
    /// Failed points.
    pub failed: Vec<serde_json::Value>,
    /// `labels.parquet`.
    pub labels_path: PathBuf,
}

/// Runs `gearcm generate`.
pub(crate) fn run(args: &Args, json_out: bool) -> CliResult<i32> {
    let g = generate(args, Source::Files, json_out)?;
    let ok = g.logs.len();
    if json_out {
        print_json(&json!({
            "name": g.name,
            "logs": g.logs_json,
            "count": ok,
            "failed": g.failed,
            "points": g.points,
            "labels": g.labels_path.display().to_string(),
            "out": args.out.display().to_string(),
        }));
    } else {
        println!(
            "{}: {ok} of {} logs written to {}, labels in {}",
            g.name,
            g.points,
            args.out.display(),
            g.labels_path.display()
        );
    }
    Ok(0)
}

/// Runs a sweep of `source` (progress bar unless `quiet`); errors when every point fails.
pub(crate) fn generate(args: &Args, source: Source, quiet: bool) -> CliResult<Generated> {
    let json_out = quiet;
    let at = args.sweep.display().to_string();
    let text = source
        .read_to_string(&args.sweep)
        .with_context(|| format!("{at}: cannot read the file"))?;
    let sweep: SweepFile = toml::from_str(&text)
        .map_err(|e| anyhow::anyhow!("{at}: {}", e.to_string().trim_end().replace('\n', " ")))?;
    let base_path = relative_to(&args.sweep, &sweep.base);
    let base = load_scenario_from(source, &base_path)
        .with_context(|| format!("{at}: base = \"{}\"", sweep.base))?;
    let points = expand(&sweep);
    if points.is_empty() {
        anyhow::bail!("{at}: the sweep has no point (an empty list in [grid] or draws = 0)");
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create the output folder {}", args.out.display()))?;
    let inputs: Vec<Result<(RunInput, String), String>> = points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            point_input(
                &sweep,
                &args.sweep,
                &base,
                p,
                sweep.seed.wrapping_add(i as u64),
            )
        })
        .collect();
    let bar = if json_out {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(points.len() as u64)
    };
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} logs {elapsed} (eta {eta})")
    {
        bar.set_style(style);
    }
    let results: Vec<PointResult> = inputs
        .par_iter()
        .enumerate()
        .map(|(i, prepared)| {
            let file = format!("log-{i:04}.mcap");
            let seed = sweep.seed.wrapping_add(i as u64);
            let result = match prepared {
                Err(e) => PointResult {
                    file,
                    label: base.file.label.clone(),
                    seed,
                    outcome: Err(format!("{at}: point {i}: {e}")),
                },
                Ok((input, label)) => {
                    let outcome = execute(input, label, &args.out.join(&file)).map_err(|e| {
                        let chain: Vec<String> = e.chain().map(|c| c.to_string()).collect();
                        format!("point {i}: {}", chain.join(": ").replace('\n', " "))
                    });
                    PointResult {
                        file,
                        label: label.clone(),
                        seed,
                        outcome,
                    }
                }
            };
            bar.inc(1);
            result
        })
        .collect();
    bar.finish_and_clear();
    let run_inputs: Vec<Option<RunInput>> =
        inputs.into_iter().map(|r| r.ok().map(|(i, _)| i)).collect();
    let labels_path = args.out.join("labels.parquet");
    labels_table(&points, &results, &run_inputs)
        .write(&labels_path)
        .with_context(|| format!("writing {}", labels_path.display()))?;
    let mut failed = Vec::new();
    let mut logs = Vec::new();
    let mut logs_json = Vec::new();
    for r in &results {
        match &r.outcome {
            Ok(o) => {
                let path = args.out.join(&r.file);
                logs_json.push(json!({
                    "file": path.display().to_string(),
                    "label": r.label,
                    "seed": r.seed,
                    "samples": o.samples,
                    "dte_rms_m": o.stats.dte_rms_m,
                }));
                logs.push((path, r.label.clone(), r.seed, o.samples));
            }
            Err(e) => {
                eprintln!("error: {}: {e}", r.file);
                failed.push(json!({ "file": r.file, "error": e }));
            }
        }
    }
    if logs.is_empty() {
        anyhow::bail!("{at}: every point of the sweep failed (see the messages above)");
    }
    Ok(Generated {
        name: sweep.name,
        points: points.len(),
        logs,
        logs_json,
        failed,
        labels_path,
    })
}
