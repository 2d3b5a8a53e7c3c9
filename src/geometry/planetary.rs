//! Planet assembly and mesh phasing of a planetary or star train: pure geometry.
//!
//! # Assembly
//!
//! * Equal spacing of N planets needs `(z_s + z_r) / N` integral (seed 001: 170/5 = 34).
//! * Planets at given angles ψ_i (from planet 1) need `(z_s + z_r) ψ_i / 2π` integral; the
//!   residue (that value minus its nearest integer, in tooth pitches) must be within
//!   [`ASSEMBLY_TOLERANCE`].
//! * The sun-planet and planet-ring centre distances must agree within
//!   [`CONCENTRICITY_TOLERANCE_M`] (0.01 mm).
//! * Adjacent planets' tip circles must clear: `2 a_w sin(Δψ/2) > 2 r_ap` (equally spaced:
//!   `2 a_w sin(π/N)`; seed 001: 88.8 > 76.1 mm).
//!
//! # Mesh phasing (Parker and Lin 2004)
//!
//! Convention: ψ_i is measured from planet 1 in the sense in which the sun turns; a mesh's
//! phase is its delay behind the reference mesh in mesh periods, in [0, 1), so that
//! `k_i(t) = k_1(t - γ_i T_m)`; a mesh's cycle starts when a tooth pair enters contact at the
//! start of its path of contact (the origin of gearcm's mesh-stiffness tables).
//!
//! * Sun-planet i behind sun-planet 1: `γ_si = frac(z_s ψ_i / 2π)`. Mesh i sees the sun's
//!   teeth that mesh 1 saw ψ_i of sun rotation earlier.
//! * Planet-ring i behind planet-ring 1: `γ_ri = frac(-z_r ψ_i / 2π)`: relative to the
//!   carrier the ring turns the other way from the sun, so the sign flips.
//! * Planet i's ring mesh behind its sun mesh, from the planet's geometry:
//!   `γ_rs = frac(z_p/2 - z_p (h_s + h_r) / 2π + (g_s - g_r) / p_bt)`.
//!   The two pitch points lie on the line of centres, diametrically across the planet; the sun
//!   drives the planet's trailing flanks and the planet drives the ring with its leading ones,
//!   so a flank reaches the ring's pitch point `z_p (π - h_s - h_r) / 2π` tooth pitches after
//!   one reached the sun's (with `h = s_w / 2 r_w` the half tooth angle of the planet on the
//!   operating pitch circle of each mesh, `h = π/2z + 2 x tan α_n / z + inv α_t - inv α_wt`).
//!   A pair passes the pitch point `g / p_bt` periods after it entered contact (g the
//!   approach length of the mesh, p_bt the transverse base pitch), hence the last term. With
//!   z_p odd and thin-tooth corrections small, γ_rs is near 0; with z_p even near 1/2.
//! * Herringbone: the second helix of each mesh is `stagger` mesh periods behind the first
//!   (the gear file's `stagger_mesh_periods`).
//!
//! Seed 001 Table 5.1 prints sun-planet phases 0, 0.527, 0.211, 0.739, 0.423 and planet-ring
//! phases 0.248 above each. They follow neither the rule above (0, 0.8, 0.6, 0.4, 0.2 for
//! z_s = 44, N = 5) nor the seed's own printed formula, whose term
//! `2 (i - 1) r_bs (2π/5) / p_bt = 2 (i - 1) z_s / 5` has a factor 2 too many and gives
//! 0, 0.6, 0.2, 0.8, 0.4 (`tests` keep all three beside gearcm's).

use std::f64::consts::PI;

use super::{PairGeometry, involute};

/// Largest residue of `(z_s + z_r) ψ_i / 2π` from an integer accepted as assembling (tooth
/// pitches): a thousandth of a pitch, 0.002 deg of planet angle on seed 001's train, far below
/// an angle anyone writes in a file, far above rounding.
pub const ASSEMBLY_TOLERANCE: f64 = 1e-3;

/// Largest difference between the sun-planet and planet-ring centre distances (m): 0.01 mm.
pub const CONCENTRICITY_TOLERANCE_M: f64 = 1e-5;

/// Why planets do not assemble or fit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanetaryError {
    /// Outside 2 to 12 planets.
    #[error("{planets} planets: a train has 2 to 12")]
    PlanetCount {
        /// The count given.
        planets: usize,
    },
    /// `(z_s + z_r) / N` is not an integer.
    #[error(
        "{planets} equally spaced planets do not assemble: (z_s + z_r)/N = {tooth_sum}/{planets} = {ratio:.4} is not an integer; equally spaced counts that assemble: {feasible:?}"
    )]
    EqualSpacing {
        /// N.
        planets: usize,
        /// z_s + z_r.
        tooth_sum: u32,
        /// (z_s + z_r)/N.
        ratio: f64,
        /// Counts in 2..=12 that divide z_s + z_r.
        feasible: Vec<usize>,
    },
    /// A given angle is off the assembly condition.
    #[error(
        "planet {planet} at {angle_deg} deg does not assemble: (z_s + z_r) psi/2pi = {value:.4}, residue {residue:.4} tooth pitches (nearest angle that assembles: {nearest_deg:.4} deg)"
    )]
    Assembly {
        /// Planet number (1-based).
        planet: usize,
        /// Its angle from planet 1 (deg).
        angle_deg: f64,
        /// (z_s + z_r) ψ/2π.
        value: f64,
        /// Its residue from the nearest integer.
        residue: f64,
        /// The nearest angle that assembles (deg).
        nearest_deg: f64,
    },
    /// The two centre distances differ.
    #[error(
        "the sun-planet centre distance {sun_planet_mm:.4} mm and the planet-ring one {planet_ring_mm:.4} mm differ by more than 0.01 mm: the ring is not concentric with the sun"
    )]
    Concentricity {
        /// Sun-planet centre distance (mm).
        sun_planet_mm: f64,
        /// Planet-ring centre distance (mm).
        planet_ring_mm: f64,
    },
    /// Adjacent planets' tip circles overlap.
    #[error(
        "planets {first} and {second} overlap: their centres are {spacing_mm:.3} mm apart, their tip circles need more than {needed_mm:.3} mm (clearance {clearance_mm:.3} mm)"
    )]
    Overlap {
        /// First planet (1-based).
        first: usize,
        /// The next one.
        second: usize,
        /// Distance between their centres (mm).
        spacing_mm: f64,
        /// Planet tip diameter (mm).
        needed_mm: f64,
        /// Spacing minus tip diameter (mm), not positive.
        clearance_mm: f64,
    },
}

/// Planet counts in 2..=12 that can be equally spaced: those dividing `z_s + z_r`.
pub fn equally_spaced_counts(sun_teeth: u32, ring_teeth: u32) -> Vec<usize> {
    let sum = sun_teeth + ring_teeth;
    (2..=12).filter(|&n| sum.is_multiple_of(n as u32)).collect()
}

/// Checks that `planets` equally spaced planets assemble and returns their angles from planet
/// 1 (rad), `2π (i - 1)/N`.
pub fn equally_spaced(
    sun_teeth: u32,
    ring_teeth: u32,
    planets: usize,
) -> Result<Vec<f64>, PlanetaryError> {
    check_count(planets)?;
    let sum = sun_teeth + ring_teeth;
    if !sum.is_multiple_of(planets as u32) {
        return Err(PlanetaryError::EqualSpacing {
            planets,
            tooth_sum: sum,
            ratio: sum as f64 / planets as f64,
            feasible: equally_spaced_counts(sun_teeth, ring_teeth),
        });
    }
    Ok((0..planets)
        .map(|i| 2.0 * PI * i as f64 / planets as f64)
        .collect())
}

fn check_count(planets: usize) -> Result<(), PlanetaryError> {
    if (2..=12).contains(&planets) {
        Ok(())
    } else {
        Err(PlanetaryError::PlanetCount { planets })
    }
}

/// Residue of `(z_s + z_r) ψ / 2π` from its nearest integer (tooth pitches).
pub fn assembly_residue(sun_teeth: u32, ring_teeth: u32, angle_rad: f64) -> f64 {
    let v = (sun_teeth + ring_teeth) as f64 * angle_rad / (2.0 * PI);
    v - v.round()
}

/// Checks planets at given angles from planet 1 (rad; the first must be 0) against the
/// assembly condition.
pub fn check_assembly(
    sun_teeth: u32,
    ring_teeth: u32,
    angles_rad: &[f64],
) -> Result<(), PlanetaryError> {
    check_count(angles_rad.len())?;
    let sum = (sun_teeth + ring_teeth) as f64;
    for (i, &psi) in angles_rad.iter().enumerate() {
        let residue = assembly_residue(sun_teeth, ring_teeth, psi);
        if residue.abs() > ASSEMBLY_TOLERANCE {
            let value = sum * psi / (2.0 * PI);
            return Err(PlanetaryError::Assembly {
                planet: i + 1,
                angle_deg: psi.to_degrees(),
                value,
                residue,
                nearest_deg: value.round() * 360.0 / sum,
            });
        }
    }
    Ok(())
}

/// Checks that the two centre distances agree within 0.01 mm.
pub fn check_concentric(sun_planet_m: f64, planet_ring_m: f64) -> Result<(), PlanetaryError> {
    if (sun_planet_m - planet_ring_m).abs() <= CONCENTRICITY_TOLERANCE_M {
        Ok(())
    } else {
        Err(PlanetaryError::Concentricity {
            sun_planet_mm: sun_planet_m * 1e3,
            planet_ring_mm: planet_ring_m * 1e3,
        })
    }
}

/// Smallest clearance between adjacent planets' tip circles (m): `2 a_w sin(Δψ/2) - 2 r_ap`
/// over neighbouring pairs (angles ascending, the last pair closing the circle), with the
/// first pair where it is not positive as an error.
pub fn adjacency_clearance_m(
    centre_distance_m: f64,
    planet_tip_radius_m: f64,
    angles_rad: &[f64],
) -> Result<f64, PlanetaryError> {
    let n = angles_rad.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| angles_rad[a].total_cmp(&angles_rad[b]));
    let mut smallest = f64::INFINITY;
    for k in 0..n {
        let (i, j) = (order[k], order[(k + 1) % n]);
        let mut gap = angles_rad[j] - angles_rad[i];
        if k + 1 == n {
            gap += 2.0 * PI;
        }
        let spacing = 2.0 * centre_distance_m * (gap / 2.0).sin();
        let clearance = spacing - 2.0 * planet_tip_radius_m;
        if clearance <= 0.0 {
            return Err(PlanetaryError::Overlap {
                first: i + 1,
                second: j + 1,
                spacing_mm: spacing * 1e3,
                needed_mm: 2.0 * planet_tip_radius_m * 1e3,
                clearance_mm: clearance * 1e3,
            });
        }
        smallest = smallest.min(clearance);
    }
    Ok(smallest)
}

/// `x - floor(x)`, in [0, 1), with values within 1e-9 of 1 folded to 0 (so that 34.000000001
/// and 33.999999999 turns both read 0).
pub fn frac(x: f64) -> f64 {
    let f = x - x.floor();
    if f > 1.0 - 1e-9 { 0.0 } else { f }
}

/// Sun-planet phases `frac(z_s ψ_i / 2π)` (mesh periods).
pub fn sun_planet_phases(sun_teeth: u32, angles_rad: &[f64]) -> Vec<f64> {
    angles_rad
        .iter()
        .map(|&psi| frac(sun_teeth as f64 * psi / (2.0 * PI)))
        .collect()
}

/// Planet-ring phases `frac(-z_r ψ_i / 2π)` (mesh periods).
pub fn planet_ring_phases(ring_teeth: u32, angles_rad: &[f64]) -> Vec<f64> {
    angles_rad
        .iter()
        .map(|&psi| frac(-(ring_teeth as f64) * psi / (2.0 * PI)))
        .collect()
}

/// What the ring-to-sun phase of a planet depends on.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RingToSunInputs {
    /// Planet teeth z_p.
    pub planet_teeth: u32,
    /// Half tooth angle of the planet on the sun mesh's operating pitch circle h_s (rad).
    pub sun_mesh_half_angle_rad: f64,
    /// Half tooth angle of the planet on the ring mesh's operating pitch circle h_r (rad).
    pub ring_mesh_half_angle_rad: f64,
    /// Approach length of the sun-planet mesh g_s: contact start to pitch point (m).
    pub sun_mesh_approach_m: f64,
    /// Approach length of the planet-ring mesh g_r (m).
    pub ring_mesh_approach_m: f64,
    /// Transverse base pitch p_bt (m).
    pub base_pitch_m: f64,
}

impl RingToSunInputs {
    /// From the sun-planet pair (the sun its pinion) and the planet-ring pair (the planet its
    /// pinion, the ring its internal gear).
    pub fn from_pairs(sun_planet: &PairGeometry, planet_ring: &PairGeometry) -> Self {
        let half = |pair: &PairGeometry, planet: &super::GearGeometry| {
            planet.half_base_angle_rad - involute(pair.operating_pressure_angle_rad)
        };
        Self {
            planet_teeth: planet_ring.pinion.teeth,
            sun_mesh_half_angle_rad: half(sun_planet, &sun_planet.gear),
            ring_mesh_half_angle_rad: half(planet_ring, &planet_ring.pinion),
            sun_mesh_approach_m: sun_planet.pitch_point_m - sun_planet.contact_start_m,
            ring_mesh_approach_m: planet_ring.pitch_point_m - planet_ring.contact_start_m,
            base_pitch_m: sun_planet.base_pitch_m,
        }
    }

    /// `γ_rs = frac(z_p/2 - z_p (h_s + h_r)/2π + (g_s - g_r)/p_bt)` (mesh periods).
    pub fn ring_to_sun(&self) -> f64 {
        let z = self.planet_teeth as f64;
        frac(
            z / 2.0
                - z * (self.sun_mesh_half_angle_rad + self.ring_mesh_half_angle_rad) / (2.0 * PI)
                + (self.sun_mesh_approach_m - self.ring_mesh_approach_m) / self.base_pitch_m,
        )
    }
}

/// The phases of every mesh of a train.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MeshPhasing {
    /// Planet angles from planet 1 (rad).
    pub planet_angles_rad: Vec<f64>,
    /// Sun-planet i behind sun-planet 1 (mesh periods).
    pub sun_planet: Vec<f64>,
    /// Planet-ring i behind planet-ring 1 (mesh periods).
    pub planet_ring: Vec<f64>,
    /// Each planet's ring mesh behind its sun mesh (mesh periods; the same for every planet).
    pub ring_to_sun: f64,
    /// What `ring_to_sun` was computed from.
    pub ring_to_sun_inputs: RingToSunInputs,
    /// Second helix behind the first, sun-planet meshes (mesh periods; 0 when not herringbone).
    pub sun_planet_stagger: f64,
    /// Second helix behind the first, planet-ring meshes (mesh periods).
    pub planet_ring_stagger: f64,
}

impl MeshPhasing {
    /// The phasing of planets at `angles_rad` between the two pairs.
    pub fn new(sun_planet: &PairGeometry, planet_ring: &PairGeometry, angles_rad: &[f64]) -> Self {
        let inputs = RingToSunInputs::from_pairs(sun_planet, planet_ring);
        let stagger = |p: &PairGeometry| p.helix().map_or(0.0, |h| h.stagger_mesh_periods);
        Self {
            planet_angles_rad: angles_rad.to_vec(),
            sun_planet: sun_planet_phases(sun_planet.pinion.teeth, angles_rad),
            planet_ring: planet_ring_phases(planet_ring.gear.teeth, angles_rad),
            ring_to_sun: inputs.ring_to_sun(),
            ring_to_sun_inputs: inputs,
            sun_planet_stagger: stagger(sun_planet),
            planet_ring_stagger: stagger(planet_ring),
        }
    }
}

/// Sign convention of [`MeshPhasing`], as printed by `gearcm phasing`.
pub const PHASING_CONVENTION: &str = "phases are delays behind the reference mesh in mesh periods in [0, 1), k_i(t) = k_1(t - gamma_i T_m); planet angles psi_i from planet 1 in the sun's sense of rotation; a mesh cycle starts when a tooth pair enters contact; sun_planet = frac(z_s psi_i/2pi), planet_ring = frac(-z_r psi_i/2pi), ring_to_sun = frac(z_p/2 - z_p (h_s + h_r)/2pi + (g_s - g_r)/p_bt) for every planet";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_train_spaces_five_planets_equally() {
        // Seed 001: z_s 44, z_r 126, 170/5 = 34.
        let angles = equally_spaced(44, 126, 5).unwrap();
        assert_eq!(angles.len(), 5);
        assert!((angles[1] - 72f64.to_radians()).abs() < 1e-15);
        // 170 = 2 * 5 * 17: counts 2, 5 and 10 divide it; 3 and 4 do not.
        assert_eq!(equally_spaced_counts(44, 126), vec![2, 5, 10]);
        let err = equally_spaced(44, 126, 4).unwrap_err();
        assert!(err.to_string().contains("170/4 = 42.5000"), "{err}");
        assert!(matches!(
            equally_spaced(44, 126, 13),
            Err(PlanetaryError::PlanetCount { .. })
        ));
    }

    #[test]
    fn given_angles_need_whole_tooth_sums() {
        // 170 * 72/360 = 34 and 170 * 144/360 = 68 assemble.
        let ok = [0.0, 72f64.to_radians(), 144f64.to_radians()];
        assert!(check_assembly(44, 126, &ok).is_ok());
        let bad = [
            0.0,
            72f64.to_radians(),
            70f64.to_radians() + 72f64.to_radians(),
        ];
        match check_assembly(44, 126, &bad).unwrap_err() {
            PlanetaryError::Assembly {
                planet,
                residue,
                nearest_deg,
                ..
            } => {
                assert_eq!(planet, 3);
                // 170 * 142/360 = 67.0556: residue 0.0556, nearest 67 * 360/170 = 141.882.
                assert!((residue - 0.05556).abs() < 1e-4, "{residue}");
                assert!((nearest_deg - 141.882).abs() < 1e-3, "{nearest_deg}");
            }
            e => panic!("{e}"),
        }
    }

    #[test]
    fn centre_distances_agree_within_a_hundredth_of_a_millimetre() {
        // Seed 001's gear files: 75.501 and 75.499 mm (0.002 mm apart) pass; 0.011 mm fails.
        assert!(check_concentric(75.501e-3, 75.499e-3).is_ok());
        let err = check_concentric(75.510e-3, 75.499e-3).unwrap_err();
        assert!(err.to_string().contains("75.5100 mm"), "{err}");
    }

    #[test]
    fn five_planets_of_seed_001_clear_each_other() {
        // 2 a_w sin(pi/5) = 2 * 75.5 * 0.587785 = 88.755 mm between centres; planet tip
        // diameter 2 r_ap = 76.1 mm (r_ap = 38.05 mm): clearance 12.655 mm.
        let angles = equally_spaced(44, 126, 5).unwrap();
        let c = adjacency_clearance_m(75.5e-3, 38.05e-3, &angles).unwrap();
        assert!((c - 12.655e-3).abs() < 1e-6, "{c}");
        // Ten such planets (170/10 = 17) are 2 * 75.5 * sin(18 deg) = 46.662 mm apart: overlap.
        let ten = equally_spaced(44, 126, 10).unwrap();
        let err = adjacency_clearance_m(75.5e-3, 38.05e-3, &ten).unwrap_err();
        assert!(err.to_string().contains("46.662 mm apart"), "{err}");
    }

    #[test]
    fn sun_and_ring_phases_of_five_equally_spaced_planets() {
        // z_s psi_i/2pi = 44 (i - 1)/5 = 8.8 (i - 1): fractions 0, 0.8, 0.6, 0.4, 0.2;
        // -z_r psi_i/2pi = -25.2 (i - 1): fractions 0, 0.8, 0.6, 0.4, 0.2.
        let angles = equally_spaced(44, 126, 5).unwrap();
        let expected = [0.0, 0.8, 0.6, 0.4, 0.2];
        for (got, want) in sun_planet_phases(44, &angles).iter().zip(expected) {
            assert!((got - want).abs() < 1e-9, "{got} {want}");
        }
        for (got, want) in planet_ring_phases(126, &angles).iter().zip(expected) {
            assert!((got - want).abs() < 1e-9, "{got} {want}");
        }
    }

    #[test]
    fn ring_to_sun_phase_of_standard_teeth_is_a_half_or_zero() {
        // Teeth of half a pitch on both pitch circles (h = pi/2z) and equal approaches:
        // gamma_rs = frac(z/2 - 1/2): 0 for odd z, 1/2 for even z (Parker and Lin 2004).
        let inputs = |z: u32| RingToSunInputs {
            planet_teeth: z,
            sun_mesh_half_angle_rad: PI / (2.0 * z as f64),
            ring_mesh_half_angle_rad: PI / (2.0 * z as f64),
            sun_mesh_approach_m: 3e-3,
            ring_mesh_approach_m: 3e-3,
            base_pitch_m: 5e-3,
        };
        assert!(inputs(41).ring_to_sun().abs() < 1e-9);
        assert!((inputs(40).ring_to_sun() - 0.5).abs() < 1e-9);
        // An approach 1 mm longer on the sun mesh delays the ring mesh by 1/5 period.
        let longer = RingToSunInputs {
            sun_mesh_approach_m: 4e-3,
            ..inputs(41)
        };
        assert!((longer.ring_to_sun() - 0.2).abs() < 1e-9);
    }
}
