//! Planetary gear trains built on the general [`System`]: the `star`
//! arrangement (carrier fixed, planets on fixed pins: seed 001's train, 4 (N + 2) DOF) and the
//! `planetary` one (the carrier a body and the planets' bearings on it: Lin and Parker 1999,
//! 3 (N + 3) planar DOF).
//!
//! # Coordinates and meshes
//!
//! Every member (sun, ring, carrier, each planet) has x, y, z and a rotation θ, all rotations
//! anticlockwise seen from +z (the convention of Lin and Parker 1999, who write `u = r θ`).
//! Planet n sits at angle ψ_n from the x axis. With α_s, α_r the transverse operating pressure
//! angles of the sun-planet and planet-ring meshes and β_b the base helix angle, the mesh
//! deflections are (each helix of a herringbone separately, with its own axial sense s):
//!
//! ```text
//! δ_sn = cos β_b [t_sn · (u_s - u_n) + r_bs θ_s + r_bp θ_n] + s sin β_b (z_s - z_n),
//!        t_sn = (-sin(ψ_n - α_s), cos(ψ_n - α_s))
//! δ_rn = cos β_b [t_rn · (u_r - u_n) + r_br θ_r - r_bp θ_n] - s sin β_b (z_r - z_n),
//!        t_rn = (-sin(ψ_n + α_r), cos(ψ_n + α_r))
//! ```
//!
//! which are Lin and Parker's `δ_sn`, `δ_rn` with their planet coordinates ζ_n, η_n (radial,
//! tangential) resolved into x and y, and a base helix added. The transverse unit vectors are
//! those of the lines of action tangent to the base circles on the loaded flanks: the sun pushes
//! a planet outwards and forwards, the ring pushes it inwards and forwards. The ring mesh has
//! the opposite axial sense so that a single-helical planet carries no net thrust (the two
//! meshes' axial forces on a planet cancel); on a herringbone each helix carries half the mesh
//! stiffness and the halves have opposite senses, so with symmetric halves the axial motion
//! decouples from the transverse.
//!
//! Bearings are isotropic springs in x and y (radial), z (axial) and θ (torsional): sun, ring
//! and (planetary) carrier to the ground; planets to the ground (star) or to the carrier's pin
//! at radius r_c and angle ψ_n (planetary), which moves by `r_c θ_c (-sin ψ_n, cos ψ_n)`.

mod modes;

pub use modes::{ModeGroup, ModeKind, TrainModes};

use super::system::{
    Attachment, Body, BodyId, Direction, MeshCoupling, MeshEnd, MeshStiffness, Support, System,
    SystemError,
};

/// Which member is held and which carry bearings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Arrangement {
    /// Carrier fixed, planets on fixed pins (sun in, ring out).
    Star,
    /// The carrier is a body; the planets' bearings sit on it.
    Planetary,
}

impl std::fmt::Display for Arrangement {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Arrangement::Star => "star",
            Arrangement::Planetary => "planetary",
        })
    }
}

/// Inertia and bearings of one member, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MemberParams {
    /// Base radius (m); for the carrier, the radius of the planet centres.
    pub radius_m: f64,
    /// Mass (kg).
    pub mass_kg: f64,
    /// Polar inertia (kg m^2).
    pub inertia_kg_m2: f64,
    /// Bearing stiffness in x and in y (N/m).
    pub radial_stiffness_n_per_m: f64,
    /// Bearing stiffness in z (N/m).
    pub axial_stiffness_n_per_m: f64,
    /// Torsional stiffness (N m/rad); 0 leaves the rotation to the meshes.
    pub torsional_stiffness_n_m_per_rad: f64,
    /// Bearing damping in x and y (N s/m).
    pub radial_damping_n_s_per_m: f64,
    /// Bearing damping in z (N s/m).
    pub axial_damping_n_s_per_m: f64,
    /// Torsional damping (N m s/rad).
    pub torsional_damping_n_m_s_per_rad: f64,
}

/// One mesh type (sun-planet or planet-ring), the same for every planet.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainMesh {
    /// Normal stiffness of the whole mesh, both helices of a herringbone together.
    pub stiffness: MeshStiffness,
    /// Transverse operating pressure angle (rad).
    pub pressure_angle_rad: f64,
    /// Damping along the line of action of the whole mesh (N s/m).
    pub damping_n_s_per_m: f64,
}

/// A validated train description in SI (what `io` makes of a system file).
#[derive(Debug, Clone, PartialEq)]
pub struct TrainSpec {
    /// Name.
    pub name: String,
    /// Star or planetary.
    pub arrangement: Arrangement,
    /// Planet angles ψ_n from the x axis, anticlockwise (rad).
    pub planet_angles_rad: Vec<f64>,
    /// Base helix angle β_b (rad); 0 is a spur train.
    pub base_helix_angle_rad: f64,
    /// Two opposite helices per mesh.
    pub herringbone: bool,
    /// The sun-planet meshes.
    pub sun_planet: TrainMesh,
    /// The planet-ring meshes.
    pub planet_ring: TrainMesh,
    /// The sun.
    pub sun: MemberParams,
    /// The ring.
    pub ring: MemberParams,
    /// Each planet.
    pub planet: MemberParams,
    /// The carrier (planetary only).
    pub carrier: Option<MemberParams>,
}

/// A train built on the general system, with the bodies named.
#[derive(Debug, Clone, PartialEq)]
pub struct Train {
    /// The system.
    pub system: System,
    /// The spec it was built from.
    pub spec: TrainSpec,
    /// The sun.
    pub sun: BodyId,
    /// The ring.
    pub ring: BodyId,
    /// The carrier (planetary only).
    pub carrier: Option<BodyId>,
    /// The planets, in the order of `spec.planet_angles_rad`.
    pub planets: Vec<BodyId>,
}

impl Train {
    /// Builds the system of `spec`.
    pub fn build(spec: &TrainSpec) -> Result<Self, SystemError> {
        let mut system = System::new();
        let body = |system: &mut System, name: &str, p: &MemberParams| {
            system.add_body(Body::new(name, p.mass_kg, p.inertia_kg_m2))
        };
        let sun = body(&mut system, "sun", &spec.sun)?;
        let ring = body(&mut system, "ring", &spec.ring)?;
        let carrier = match (&spec.arrangement, &spec.carrier) {
            (Arrangement::Planetary, Some(c)) => Some(body(&mut system, "carrier", c)?),
            _ => None,
        };
        let mut planets = Vec::with_capacity(spec.planet_angles_rad.len());
        for i in 0..spec.planet_angles_rad.len() {
            planets.push(body(
                &mut system,
                &format!("planet_{}", i + 1),
                &spec.planet,
            )?);
        }
        for (name, id, p) in [("sun", sun, &spec.sun), ("ring", ring, &spec.ring)]
            .into_iter()
            .chain(carrier.map(|c| ("carrier", c, spec.carrier.as_ref().expect("built"))))
        {
            add_bearings(&mut system, name, Attachment::centre(id), None, p)?;
        }
        for (i, (&planet, &psi)) in planets.iter().zip(&spec.planet_angles_rad).enumerate() {
            let name = format!("planet_{}", i + 1);
            let pin = match (carrier, &spec.carrier) {
                (Some(c), Some(cp)) => Some(Attachment {
                    body: c,
                    offset_m: [cp.radius_m * psi.cos(), cp.radius_m * psi.sin()],
                }),
                _ => None,
            };
            add_bearings(
                &mut system,
                &name,
                Attachment::centre(planet),
                pin,
                &spec.planet,
            )?;
            add_mesh(
                &mut system,
                spec,
                &format!("sun_planet_{}", i + 1),
                (sun, spec.sun.radius_m),
                (planet, spec.planet.radius_m),
                psi - spec.sun_planet.pressure_angle_rad,
                1.0,
                &spec.sun_planet,
            )?;
            add_mesh(
                &mut system,
                spec,
                &format!("planet_ring_{}", i + 1),
                (ring, spec.ring.radius_m),
                (planet, -spec.planet.radius_m),
                psi + spec.planet_ring.pressure_angle_rad,
                -1.0,
                &spec.planet_ring,
            )?;
        }
        Ok(Self {
            system,
            spec: spec.clone(),
            sun,
            ring,
            carrier,
            planets,
        })
    }

    /// The central members: sun, ring and (planetary) carrier.
    pub fn central(&self) -> Vec<BodyId> {
        let mut c = vec![self.sun, self.ring];
        c.extend(self.carrier);
        c
    }
}

/// Radial (x and y), axial and torsional bearings of `at` to `pin` (the ground when `None`).
fn add_bearings(
    system: &mut System,
    name: &str,
    at: Attachment,
    pin: Option<Attachment>,
    p: &MemberParams,
) -> Result<(), SystemError> {
    let parts = [
        (
            "x",
            Direction::X,
            p.radial_stiffness_n_per_m,
            p.radial_damping_n_s_per_m,
        ),
        (
            "y",
            Direction::Y,
            p.radial_stiffness_n_per_m,
            p.radial_damping_n_s_per_m,
        ),
        (
            "z",
            Direction::Z,
            p.axial_stiffness_n_per_m,
            p.axial_damping_n_s_per_m,
        ),
        (
            "torsion",
            Direction::Rotation,
            p.torsional_stiffness_n_m_per_rad,
            p.torsional_damping_n_m_s_per_rad,
        ),
    ];
    for (what, direction, stiffness, damping) in parts {
        if stiffness == 0.0 && damping == 0.0 {
            continue;
        }
        system.add_support(Support {
            name: format!("{name} bearing {what}"),
            body: at,
            other: pin,
            direction,
            stiffness,
            damping,
        })?;
    }
    Ok(())
}

/// One mesh (two helices on a herringbone, half the stiffness and damping each).
#[allow(clippy::too_many_arguments)]
fn add_mesh(
    system: &mut System,
    spec: &TrainSpec,
    name: &str,
    first: (BodyId, f64),
    second: (BodyId, f64),
    direction_angle_rad: f64,
    axial_sense: f64,
    mesh: &TrainMesh,
) -> Result<(), SystemError> {
    // The transverse direction t = (-sin a, cos a) is the angle a + pi/2 from x.
    let transverse_direction_rad = direction_angle_rad + std::f64::consts::FRAC_PI_2;
    let ends = [
        MeshEnd {
            body: first.0,
            lever_arm_m: first.1,
        },
        MeshEnd {
            body: second.0,
            lever_arm_m: second.1,
        },
    ];
    let halves: &[(&str, f64, f64)] = if spec.herringbone {
        &[("_a", 0.5, 1.0), ("_b", 0.5, -1.0)]
    } else {
        &[("", 1.0, 1.0)]
    };
    for &(suffix, share, sense) in halves {
        let stiffness = match &mesh.stiffness {
            MeshStiffness::Constant(k) => MeshStiffness::Constant(share * k),
        };
        system.add_mesh(MeshCoupling {
            name: format!("{name}{suffix}"),
            ends,
            transverse_direction_rad,
            base_helix_angle_rad: spec.base_helix_angle_rad,
            axial_sense: axial_sense * sense,
            stiffness,
            phase: 0.0,
            damping_n_s_per_m: share * mesh.damping_n_s_per_m,
        })?;
    }
    Ok(())
}
