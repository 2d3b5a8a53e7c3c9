//! system file -> train -> modes, and system file -> mesh phasing: what `gearcm modes` and
//! `gearcm phasing` compute and print.

use serde_json::{Value, json};

use crate::dynamics::system::{StiffnessLevel, SystemError};
use crate::dynamics::train::{Train, TrainModes};
use crate::geometry::planetary::PHASING_CONVENTION;
use crate::io::system::LoadedSystem;
use crate::units::mm_from_m;

/// Why a system file gives no modes or no phasing.
#[derive(Debug, thiserror::Error)]
pub enum TrainStageError {
    /// Modes of a system with gear files need its mesh tables.
    #[error(
        "{path}: sun_planet_gear_file = \"{gear_file}\": the modes of a system with gear files need its mesh-stiffness tables, which gearcm does not build for trains yet; give constant meshes ([mesh], see datasets/systems/seed001-star-modal.toml) for a modal study"
    )]
    ModesNeedConstantMeshes {
        /// The system file.
        path: String,
        /// Its sun-planet gear file.
        gear_file: String,
    },
    /// Phasing needs tooth counts.
    #[error(
        "{path}: mesh = (a table): phasing needs the teeth of the gears: give sun_planet_gear_file and planet_ring_gear_file instead of constant meshes"
    )]
    PhasingNeedsGearFiles {
        /// The system file.
        path: String,
    },
    /// The system cannot be built.
    #[error("{path}: {source}")]
    System {
        /// The system file.
        path: String,
        /// Why.
        #[source]
        source: SystemError,
    },
}

/// The train of a system file with constant meshes and its modes at `level`.
pub fn train_modes(
    system: &LoadedSystem,
    level: StiffnessLevel,
) -> Result<(Train, TrainModes), TrainStageError> {
    let path = system.path.display().to_string();
    let Some(spec) = &system.constant else {
        let gear_file = system
            .gears
            .as_ref()
            .map(|g| g.sun_planet_file.path.display().to_string())
            .unwrap_or_default();
        return Err(TrainStageError::ModesNeedConstantMeshes { path, gear_file });
    };
    let wrap = |source| TrainStageError::System {
        path: path.clone(),
        source,
    };
    let train = Train::build(spec).map_err(wrap)?;
    let modes = train.modes(level).map_err(wrap)?;
    Ok((train, modes))
}

/// The JSON of `gearcm modes --json`.
pub fn modes_json(system: &LoadedSystem, train: &Train, modes: &TrainModes, level: &str) -> Value {
    json!({
        "system": system.path.display().to_string(),
        "name": system.name,
        "arrangement": system.arrangement,
        "planets": system.planet_angles_rad.len(),
        "dof": train.system.dof_count(),
        "mesh_stiffness": level,
        "frequencies_hz": modes.frequencies_hz,
        "axial_frequencies_hz": modes.axial_frequencies_hz,
        "modes": modes.groups.iter().map(|g| json!({
            "frequency_hz": g.frequency_hz,
            "kind": g.kind.name(),
            "multiplicity": g.multiplicity,
        })).collect::<Vec<_>>(),
    })
}

/// The JSON of `gearcm phasing --json`.
pub fn phasing_json(system: &LoadedSystem) -> Result<Value, TrainStageError> {
    let Some(g) = &system.gears else {
        return Err(TrainStageError::PhasingNeedsGearFiles {
            path: system.path.display().to_string(),
        });
    };
    let p = &g.phasing;
    let i = &p.ring_to_sun_inputs;
    Ok(json!({
        "system": system.path.display().to_string(),
        "name": system.name,
        "planet_angles_deg": p.planet_angles_rad.iter().map(|a| a.to_degrees()).collect::<Vec<_>>(),
        "sun_planet": p.sun_planet,
        "planet_ring": p.planet_ring,
        "ring_to_sun": p.ring_to_sun,
        "sun_planet_stagger": p.sun_planet_stagger,
        "planet_ring_stagger": p.planet_ring_stagger,
        "convention": PHASING_CONVENTION,
        "ring_to_sun_inputs": {
            "planet_teeth": i.planet_teeth,
            "sun_mesh_half_angle_rad": i.sun_mesh_half_angle_rad,
            "ring_mesh_half_angle_rad": i.ring_mesh_half_angle_rad,
            "sun_mesh_approach_mm": mm_from_m(i.sun_mesh_approach_m),
            "ring_mesh_approach_mm": mm_from_m(i.ring_mesh_approach_m),
            "base_pitch_mm": mm_from_m(i.base_pitch_m),
        },
        "members": {
            "sun": member_json(&g.sun),
            "planet": member_json(&g.planet),
            "ring": member_json(&g.ring),
        },
        "assembly": {
            "tooth_sum": g.sun_planet.pinion.teeth + g.planet_ring.gear.teeth,
            "sun_planet_centre_distance_mm": mm_from_m(g.sun_planet.centre_distance_m),
            "planet_ring_centre_distance_mm": mm_from_m(g.planet_ring.centre_distance_m),
            "planet_tip_diameter_mm": mm_from_m(2.0 * g.sun_planet.gear.tip_radius_m),
            "adjacency_clearance_mm": mm_from_m(g.adjacency_clearance_m),
        },
    }))
}

fn member_json(m: &crate::dynamics::train::MemberParams) -> Value {
    json!({
        "base_radius_mm": mm_from_m(m.radius_m),
        "mass_kg": m.mass_kg,
        "inertia_kg_m2": m.inertia_kg_m2,
    })
}
