//! `gearcm modes`: natural frequencies and mode families of a gear train's system file.

use std::path::PathBuf;

use crate::dynamics::system::StiffnessLevel;
use crate::io::system::load_system_file;
use crate::pipeline::train::{modes_json, train_modes};

use super::{CliResult, print_json};

/// Which mesh stiffness the linearisation uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MeshLevel {
    /// The mean over one mesh period.
    Mean,
    /// The largest value over one mesh period.
    Max,
}

/// Arguments of `gearcm modes`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Kinds: rotational (central members only rotate), translational (only translate, in pairs), planet (central members at rest, N - 3 times), axial, rigid (Lin and Parker 1999).\n\nExamples:\n  gearcm modes --system datasets/systems/seed001-star-modal.toml\n  gearcm modes --system datasets/systems/lin-parker-1999.toml --json\n  gearcm modes --system datasets/systems/seed001-star-modal.toml --mesh-stiffness max --json"
)]
pub struct Args {
    /// System file (TOML) with constant meshes.
    #[arg(long)]
    pub system: PathBuf,
    /// Mesh stiffness of the linearisation.
    #[arg(long, value_enum, default_value_t = MeshLevel::Mean)]
    pub mesh_stiffness: MeshLevel,
}

pub(crate) fn run(args: &Args, json_out: bool) -> CliResult<i32> {
    let system = load_system_file(&args.system)?;
    let (level, name) = match args.mesh_stiffness {
        MeshLevel::Mean => (StiffnessLevel::Mean, "mean"),
        MeshLevel::Max => (StiffnessLevel::Max, "max"),
    };
    let (train, modes) = train_modes(&system, level)?;
    if json_out {
        print_json(&modes_json(&system, &train, &modes, name));
        return Ok(0);
    }
    outln!(
        "{}: {} ({} planets, {} DOF), {name} mesh stiffness",
        args.system.display(),
        system.name,
        system.planet_angles_rad.len(),
        train.system.dof_count()
    );
    outln!();
    outln!("| frequency (Hz) | kind | multiplicity |");
    outln!("|---|---|---|");
    for g in &modes.groups {
        outln!(
            "| {:.1} | {} | {} |",
            g.frequency_hz,
            g.kind.name(),
            g.multiplicity
        );
    }
    Ok(0)
}
