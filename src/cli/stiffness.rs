//! `gearcm stiffness`: mesh stiffness over one mesh period or one revolution.

use std::path::PathBuf;

use anyhow::Context;
use serde_json::json;

use crate::geometry::deg_from_rad;
use crate::io::config::load_gear_file;
use crate::pipeline::stiffness::{StiffnessOptions, mesh_stiffness};

mod sliced;

use super::common::{MemberArg, refuse_out_among};
use super::{CliResult, print_json};
use crate::units::mm_from_m;

/// Arguments of `gearcm stiffness`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  gearcm stiffness --gear datasets/gears/spur-22-133.toml\n  \
gearcm stiffness --gear datasets/gears/spur-22-133.toml --pinion-shift -0.2 --revolution --out k.parquet\n  \
gearcm stiffness --gear datasets/gears/spur-22-133-relief.toml --torque-nm 500 --json\n  \
gearcm stiffness --gear datasets/gears/seed001-sun-planet.toml --torque-nm 510 --slices 200 --json\n  \
gearcm stiffness --gear datasets/gears/seed001-sun-planet.toml --torque-nm 510 --positions 200 --load-map loads.parquet"
)]
pub struct Args {
    /// Gear pair file (TOML).
    #[arg(long)]
    pub gear: PathBuf,
    /// Override the pinion shift coefficient.
    #[arg(long, allow_hyphen_values = true)]
    pub pinion_shift: Option<f64>,
    /// Override the gear shift coefficient.
    #[arg(long, allow_hyphen_values = true)]
    pub gear_shift: Option<f64>,
    /// Pinion torque (N m); sets the load on relieved or crowned teeth. Default: a line load of
    /// 200 N/mm of face width.
    #[arg(long)]
    pub torque_nm: Option<f64>,
    /// Positions per mesh period.
    #[arg(long, default_value_t = 1000)]
    pub positions: usize,
    /// One full revolution of the pinion (or of `--member`), so that a faulty tooth shows.
    #[arg(long)]
    pub revolution: bool,
    /// Which gear's revolution `--revolution` covers.
    #[arg(long, value_enum, default_value_t = MemberArg::Pinion)]
    pub member: MemberArg,
    /// Write the curve to a .csv or .parquet file.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Slices per helix of a helical or herringbone pair (2..10000; default: the gear file's
    /// `slices_per_helix`, else 100).
    #[arg(long)]
    pub slices: Option<usize>,
    /// Write the load on every loaded slice at every position of one mesh period (helical and
    /// herringbone pairs) to a .csv or .parquet file: position, pair, slice, axial_mm,
    /// roll_mm, contact radii, normal_load_n, friction_force_n (mu 0.05), friction torque and
    /// peak Hertzian pressure.
    #[arg(long)]
    pub load_map: Option<PathBuf>,
}

pub(crate) fn run(args: &Args, json_out: bool) -> CliResult<i32> {
    if let Some(out) = &args.out {
        refuse_out_among(out, &[&args.gear])?;
    }
    if let Some(map) = &args.load_map {
        refuse_out_among(map, &[&args.gear])?;
    }
    let loaded = load_gear_file(&args.gear)?;
    if loaded.spec.helix.is_some() {
        let spec = loaded.spec.with_shifts(args.pinion_shift, args.gear_shift);
        let (pair, warnings) = crate::geometry::PairGeometry::new(spec)
            .with_context(|| format!("{}", args.gear.display()))?;
        for w in &warnings {
            tracing::warn!(code = w.code, "{}: {}", args.gear.display(), w.message);
        }
        let _span = tracing::info_span!("stiffness", gear = %args.gear.display()).entered();
        return sliced::run(args, pair, warnings, json_out);
    }
    if args.slices.is_some() || args.load_map.is_some() {
        anyhow::bail!(
            "{}: --slices and --load-map need a helical or herringbone pair (pair.helix_angle_deg); a spur pair has one slice, or 21 with lead crowning",
            args.gear.display()
        );
    }
    let options = StiffnessOptions {
        pinion_shift: args.pinion_shift,
        gear_shift: args.gear_shift,
        torque_nm: args.torque_nm,
        positions: args.positions,
        revolution: args.revolution.then_some(args.member.into()),
    };
    let _span = tracing::info_span!("stiffness", gear = %args.gear.display()).entered();
    let report = mesh_stiffness(loaded.spec, &args.gear, &options)?;
    for w in &report.warnings {
        tracing::warn!(code = w.code, "{}: {}", args.gear.display(), w.message);
    }
    if let Some(out) = &args.out {
        report
            .curve_table()
            .write(out)
            .with_context(|| format!("writing {}", out.display()))?;
    }
    let mut out = report.json(&args.gear.display().to_string());
    out["out"] = json!(args.out.as_ref().map(|p| p.display().to_string()));
    if json_out {
        print_json(&out);
    } else {
        let geo = report.model.geometry();
        let (curve, summary, iso) = (&report.curve, &report.summary, &report.iso);
        outln!("{}  ({})", geo.spec.name, args.gear.display());
        outln!(
            "  contact ratio {:.4}, operating pressure angle {:.4} deg, centre distance {:.4} mm",
            geo.contact_ratio,
            deg_from_rad(geo.operating_pressure_angle_rad),
            mm_from_m(geo.centre_distance_m)
        );
        outln!(
            "  mesh stiffness over {} positions ({} mesh period(s)), load {:.1} N ({}):",
            curve.points.len(),
            curve.mesh_periods,
            report.load_n,
            report.load_source
        );
        outln!(
            "    mean {:.4e}  std {:.4e}  min {:.4e}  max {:.4e} N/m",
            summary.mean_n_per_m,
            summary.std_n_per_m,
            summary.min_n_per_m,
            summary.max_n_per_m
        );
        outln!(
            "    single-pair maximum {:.4e} N/m; ISO 6336-1 Method B: c_ga b {:.4e}, c' b {:.4e} N/m",
            report.single_pair_max_n_per_m,
            iso.mesh_n_per_m,
            iso.single_n_per_m
        );
        if let Some(p) = &args.out {
            outln!("  curve written to {}", p.display());
        }
    }
    Ok(0)
}
