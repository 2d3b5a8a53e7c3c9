//! `gearcm design`: the design calculators of seed 001 (specific sliding and heat flux,
//! modification amounts) on a gear file.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use serde_json::json;

use crate::design::relief::{BodyTemperatures, MeshDeflections, relief_length_m, thermal_lead_m};
use crate::design::slip::{SlipConditions, slip_profile};
use crate::geometry::{Member, PairGeometry, deg_from_rad};
use crate::io::config::load_gear_file;
use crate::units::{m_from_um, mm_from_m, rad_from_deg, um_from_m};

use super::common::MemberArg;
use super::{CliResult, print_json};

/// Arguments of `gearcm design`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  gearcm design slip --gear datasets/gears/seed001-sun-planet.toml\n  \
gearcm design slip --gear datasets/gears/seed001-planet-ring.toml --torque-nm 510 --json\n  \
gearcm design relief --gear datasets/gears/seed001-sun-planet.toml --deflections-um 36.81 27.38 37.54 28.39"
)]
pub struct Args {
    /// Which calculator.
    #[command(subcommand)]
    pub command: DesignCommand,
}

/// The calculators.
#[derive(Debug, clap::Subcommand)]
pub enum DesignCommand {
    /// Specific sliding of both flanks along the path of contact, sliding velocity, Hertzian
    /// pressure, frictional heat flux and its partition (seed 001 §2.1, §2.3).
    #[command(
        after_help = "Examples:\n  gearcm design slip --gear datasets/gears/seed001-sun-planet.toml\n  \
gearcm design slip --gear datasets/gears/seed001-planet-ring.toml --json\n  \
gearcm design slip --gear datasets/gears/seed001-sun-planet.toml --torque-nm 300 --speed-rpm 5000 --points 21"
    )]
    Slip(SlipArgs),
    /// Relief length h = p_bt (e_a - 1)/2, relief amounts from deflections at mesh-in and
    /// mesh-out, and the thermal lead modification from four body temperatures (seed 001 §3.1).
    #[command(
        after_help = "Examples:\n  gearcm design relief --gear datasets/gears/seed001-sun-planet.toml\n  \
gearcm design relief --gear datasets/gears/seed001-sun-planet.toml --deflections-um 36.81 27.38 37.54 28.39\n  \
gearcm design relief --gear datasets/gears/seed001-sun-planet.toml --temperatures-c 115 95 70 60 --member pinion --json"
    )]
    Relief(ReliefArgs),
}

/// Arguments of `gearcm design slip`.
#[derive(Debug, clap::Args)]
pub struct SlipArgs {
    /// Gear pair file (TOML).
    #[arg(long)]
    pub gear: PathBuf,
    /// Pinion torque (N m); default seed 001 Table 4.1's 510.
    #[arg(long, default_value_t = 510.0)]
    pub torque_nm: f64,
    /// Pinion speed (rpm); default seed 001's 7500.
    #[arg(long, default_value_t = 7500.0)]
    pub speed_rpm: f64,
    /// Friction coefficient; default 0.05 (seed 001 §5.1).
    #[arg(long, default_value_t = 0.05)]
    pub friction_coeff: f64,
    /// Fraction of the friction work turned into heat; default 0.9 (seed 001 §2.3).
    #[arg(long, default_value_t = 0.9)]
    pub heat_fraction: f64,
    /// Thermal conductivity of the gears (W/(m K)); default 46, a case-hardening steel.
    #[arg(long, default_value_t = 46.0)]
    pub conductivity_w_per_m_k: f64,
    /// Specific heat of the gears (J/(kg K)); default 460, a steel.
    #[arg(long, default_value_t = 460.0)]
    pub specific_heat_j_per_kg_k: f64,
    /// Points along the path of contact (2..100000).
    #[arg(long, default_value_t = 101)]
    pub points: usize,
}

/// Arguments of `gearcm design relief`.
#[derive(Debug, clap::Args)]
pub struct ReliefArgs {
    /// Gear pair file (TOML).
    #[arg(long)]
    pub gear: PathBuf,
    /// Displacements along the line of action (um): mesh-in point, adjacent pair at mesh-in,
    /// mesh-out point, adjacent pair at mesh-out.
    #[arg(long, num_args = 4, value_names = ["D_EI", "D_C", "D_EI_OUT", "D_C_OUT"])]
    pub deflections_um: Option<Vec<f64>>,
    /// Angles of those four displacements to the line of action (deg); default 0.
    #[arg(long, num_args = 4, allow_hyphen_values = true)]
    pub deflection_angles_deg: Option<Vec<f64>>,
    /// Body temperatures (deg C): largest outer surface, largest bore, smallest outer surface,
    /// smallest bore.
    #[arg(long, num_args = 4, allow_hyphen_values = true, value_names = ["T_SH", "T_CH", "T_S1", "T_C1"])]
    pub temperatures_c: Option<Vec<f64>>,
    /// The member whose body the temperatures are of.
    #[arg(long, value_enum, default_value_t = MemberArg::Pinion)]
    pub member: MemberArg,
    /// Linear expansion coefficient (1/K); default 11.5e-6, a steel (the seed gives none).
    #[arg(long, default_value_t = 11.5e-6)]
    pub expansion_per_k: f64,
    /// Thermal deformation correction factor; default 0.75 (seed 001 §3.1).
    #[arg(long, default_value_t = 0.75)]
    pub correction: f64,
}

fn load(path: &Path) -> CliResult<PairGeometry> {
    let loaded = load_gear_file(path)?;
    let (pair, warnings) =
        PairGeometry::new(loaded.spec).with_context(|| format!("{}", path.display()))?;
    for w in &warnings {
        tracing::warn!(code = w.code, "{}: {}", path.display(), w.message);
    }
    Ok(pair)
}

fn positive(flag: &str, v: f64) -> CliResult<()> {
    if !(v > 0.0 && v.is_finite()) {
        bail!("{flag} is {v}: expected a positive finite number");
    }
    Ok(())
}

pub(crate) fn run(args: &Args, json_out: bool) -> CliResult<i32> {
    match &args.command {
        DesignCommand::Slip(a) => slip(a, json_out),
        DesignCommand::Relief(a) => relief(a, json_out),
    }
}

fn slip(args: &SlipArgs, json_out: bool) -> CliResult<i32> {
    positive("--torque-nm", args.torque_nm)?;
    positive("--speed-rpm", args.speed_rpm)?;
    positive("--conductivity-w-per-m-k", args.conductivity_w_per_m_k)?;
    positive("--specific-heat-j-per-kg-k", args.specific_heat_j_per_kg_k)?;
    if !(0.0..=1.0).contains(&args.friction_coeff) {
        bail!("--friction-coeff is {}: expected 0..1", args.friction_coeff);
    }
    if !(0.0..=1.0).contains(&args.heat_fraction) {
        bail!("--heat-fraction is {}: expected 0..1", args.heat_fraction);
    }
    if !(2..=100_000).contains(&args.points) {
        bail!("--points is {}: expected 2..100000", args.points);
    }
    let pair = load(&args.gear)?;
    let conditions = SlipConditions {
        pinion_torque_nm: args.torque_nm,
        pinion_speed_rpm: args.speed_rpm,
        friction_coeff: args.friction_coeff,
        heat_fraction: args.heat_fraction,
        conductivity_w_per_m_k: args.conductivity_w_per_m_k,
        specific_heat_j_per_kg_k: args.specific_heat_j_per_kg_k,
    };
    let profile = slip_profile(&pair, &conditions, args.points);
    let points: Vec<_> = profile
        .points
        .iter()
        .map(|p| {
            json!({
                "roll_mm": mm_from_m(p.roll_m),
                "pinion_radius_mm": mm_from_m(p.pinion_radius_m),
                "gear_radius_mm": mm_from_m(p.gear_radius_m),
                "pinion_specific_sliding": p.pinion_specific_sliding,
                "gear_specific_sliding": p.gear_specific_sliding,
                "sliding_velocity_m_per_s": p.sliding_velocity_m_per_s,
                "hertz_pressure_mpa": p.hertz_pressure_pa * 1e-6,
                "heat_flux_w_per_mm2": p.heat_flux_w_per_m2 * 1e-6,
                "pinion_heat_partition": p.pinion_heat_partition,
            })
        })
        .collect();
    let out = json!({
        "gear_file": args.gear.display().to_string(),
        "name": pair.spec.name,
        "internal": pair.is_internal(),
        "contact_ratio": pair.contact_ratio,
        "contact_start_mm": mm_from_m(pair.contact_start_m),
        "contact_end_mm": mm_from_m(pair.contact_end_m),
        "pitch_point_mm": mm_from_m(pair.pitch_point_m),
        "torque_nm": args.torque_nm,
        "speed_rpm": args.speed_rpm,
        "line_load_n_per_mm": profile.line_load_n_per_m * 1e-3,
        "max_pinion_specific_sliding": profile.max_pinion_specific_sliding,
        "max_gear_specific_sliding": profile.max_gear_specific_sliding,
        "max_sliding_velocity_m_per_s": profile.max_sliding_velocity_m_per_s,
        "max_heat_flux_w_per_mm2": profile.max_heat_flux_w_per_m2 * 1e-6,
        "points": points,
    });
    if json_out {
        print_json(&out);
        return Ok(0);
    }
    outln!("{}  ({})", pair.spec.name, args.gear.display());
    outln!(
        "  path of contact {:.4}..{:.4} mm from the pinion's base tangent point (pitch point {:.4} mm), contact ratio {:.4}",
        mm_from_m(pair.contact_start_m),
        mm_from_m(pair.contact_end_m),
        mm_from_m(pair.pitch_point_m),
        pair.contact_ratio
    );
    outln!(
        "  largest specific sliding: pinion {:.4} (start of contact), gear {:.4} (end of contact)",
        profile.max_pinion_specific_sliding,
        profile.max_gear_specific_sliding
    );
    outln!(
        "  at {} N m, {} rpm: line load {:.1} N/mm, largest sliding velocity {:.3} m/s, largest heat flux {:.3} W/mm^2",
        args.torque_nm,
        args.speed_rpm,
        profile.line_load_n_per_m * 1e-3,
        profile.max_sliding_velocity_m_per_s,
        profile.max_heat_flux_w_per_m2 * 1e-6
    );
    outln!(
        "  {:>9} {:>9} {:>9} {:>9} {:>9} {:>8} {:>8} {:>9} {:>6}",
        "roll_mm",
        "r1_mm",
        "r2_mm",
        "zeta1",
        "zeta2",
        "vs_m/s",
        "p_MPa",
        "q_W/mm2",
        "xi1"
    );
    let step = (profile.points.len() - 1).div_ceil(10).max(1);
    let last = profile.points.len() - 1;
    for (i, p) in profile.points.iter().enumerate() {
        if i % step != 0 && i != last {
            continue;
        }
        outln!(
            "  {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>8.3} {:>8.1} {:>9.4} {:>6.3}",
            mm_from_m(p.roll_m),
            mm_from_m(p.pinion_radius_m),
            mm_from_m(p.gear_radius_m),
            p.pinion_specific_sliding,
            p.gear_specific_sliding,
            p.sliding_velocity_m_per_s,
            p.hertz_pressure_pa * 1e-6,
            p.heat_flux_w_per_m2 * 1e-6,
            p.pinion_heat_partition
        );
    }
    Ok(0)
}

fn relief(args: &ReliefArgs, json_out: bool) -> CliResult<i32> {
    positive("--expansion-per-k", args.expansion_per_k)?;
    positive("--correction", args.correction)?;
    let pair = load(&args.gear)?;
    let length = relief_length_m(&pair);
    let amounts = match &args.deflections_um {
        Some(d) => {
            for v in d {
                if !v.is_finite() || *v < 0.0 {
                    bail!("--deflections-um has {v}: expected non-negative displacements in um");
                }
            }
            let angles = args
                .deflection_angles_deg
                .clone()
                .unwrap_or_else(|| vec![0.0; 4]);
            for a in &angles {
                if !(a.abs() < 90.0) {
                    bail!("--deflection-angles-deg has {a}: expected angles within -90..90 deg");
                }
            }
            Some(
                MeshDeflections {
                    mesh_in_m: m_from_um(d[0]),
                    adjacent_in_m: m_from_um(d[1]),
                    mesh_out_m: m_from_um(d[2]),
                    adjacent_out_m: m_from_um(d[3]),
                    angles_rad: [0, 1, 2, 3].map(|i| rad_from_deg(angles[i])),
                }
                .amounts(),
            )
        }
        None => {
            if args.deflection_angles_deg.is_some() {
                bail!("--deflection-angles-deg needs --deflections-um");
            }
            None
        }
    };
    let member = Member::from(args.member);
    let thermal = match &args.temperatures_c {
        Some(t) => {
            for v in t {
                if !(v.is_finite() && *v > -273.15 && *v < 1000.0) {
                    bail!("--temperatures-c has {v}: expected -273.15..1000 deg C");
                }
            }
            let temps = BodyTemperatures {
                surface_max_c: t[0],
                bore_max_c: t[1],
                surface_min_c: t[2],
                bore_min_c: t[3],
            };
            Some(thermal_lead_m(
                &pair,
                member,
                &temps,
                args.expansion_per_k,
                args.correction,
            ))
        }
        None => None,
    };
    let out = json!({
        "gear_file": args.gear.display().to_string(),
        "name": pair.spec.name,
        "contact_ratio": pair.contact_ratio,
        "transverse_base_pitch_mm": mm_from_m(pair.base_pitch_m),
        "relief_length_mm": mm_from_m(length),
        "relief_amount_mesh_in_um": amounts.map(|a| um_from_m(a.mesh_in_m)),
        "relief_amount_mesh_out_um": amounts.map(|a| um_from_m(a.mesh_out_m)),
        "backlash_change_um": amounts.map(|a| um_from_m(a.backlash_change_m)),
        "thermal_lead_member": thermal.map(|_| member.to_string()),
        "thermal_lead_um": thermal.map(um_from_m),
        "pitch_radius_mm": thermal.map(|_| mm_from_m(pair.member(member).pitch_radius_m)),
        "transverse_pressure_angle_deg": deg_from_rad(pair.transverse_pressure_angle_rad),
    });
    if json_out {
        print_json(&out);
        return Ok(0);
    }
    outln!("{}  ({})", pair.spec.name, args.gear.display());
    outln!(
        "  relief length h = p_bt (e_a - 1)/2 = {:.4} mm (p_bt {:.4} mm, e_a {:.4})",
        mm_from_m(length),
        mm_from_m(pair.base_pitch_m),
        pair.contact_ratio
    );
    if let Some(a) = amounts {
        outln!(
            "  relief amounts from the deflections: mesh-in {:.3} um, mesh-out {:.3} um (backlash change {:.3} um)",
            um_from_m(a.mesh_in_m),
            um_from_m(a.mesh_out_m),
            um_from_m(a.backlash_change_m)
        );
    }
    if let Some(t) = thermal {
        outln!(
            "  thermal lead modification of the {member}: {:.3} um (pitch radius {:.3} mm, a_t {:.3} deg)",
            um_from_m(t),
            mm_from_m(pair.member(member).pitch_radius_m),
            deg_from_rad(pair.transverse_pressure_angle_rad)
        );
    }
    Ok(0)
}
