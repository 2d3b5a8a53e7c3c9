//! `gearcm phasing`: the mesh phases of a train's planets (Parker and Lin 2004).

use std::path::PathBuf;

use crate::io::system::load_system_file;
use crate::pipeline::train::phasing_json;

use super::{CliResult, print_json};

/// Arguments of `gearcm phasing`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Phases are delays behind the reference mesh in mesh periods, in [0, 1): sun_planet = frac(z_s psi_i/2pi), planet_ring = frac(-z_r psi_i/2pi), ring_to_sun from the planet's geometry (see --json's convention).\n\nExamples:\n  gearcm phasing --system datasets/systems/seed001-star.toml\n  gearcm phasing --system datasets/systems/seed001-star.toml --json"
)]
pub struct Args {
    /// System file (TOML) with gear files.
    #[arg(long)]
    pub system: PathBuf,
}

pub(crate) fn run(args: &Args, json_out: bool) -> CliResult<i32> {
    let system = load_system_file(&args.system)?;
    let value = phasing_json(&system)?;
    if json_out {
        print_json(&value);
        return Ok(0);
    }
    outln!("{}: {}", args.system.display(), system.name);
    outln!();
    outln!("| planet | angle (deg) | sun-planet | planet-ring | ring-to-sun |");
    outln!("|---|---|---|---|---|");
    let list = |key: &str| -> Vec<f64> {
        value[key]
            .as_array()
            .map(|a| a.iter().filter_map(|v| v.as_f64()).collect())
            .unwrap_or_default()
    };
    let (angles, sp, pr) = (
        list("planet_angles_deg"),
        list("sun_planet"),
        list("planet_ring"),
    );
    let rs = value["ring_to_sun"].as_f64().unwrap_or(f64::NAN);
    for i in 0..angles.len() {
        outln!(
            "| {} | {:.3} | {:.4} | {:.4} | {rs:.4} |",
            i + 1,
            angles[i],
            sp[i],
            pr[i]
        );
    }
    outln!();
    outln!(
        "Phases in mesh periods behind planet 1's mesh (ring-to-sun: each planet's ring mesh behind its sun mesh); second helix behind the first: sun-planet {}, planet-ring {}.",
        value["sun_planet_stagger"],
        value["planet_ring_stagger"]
    );
    Ok(0)
}
