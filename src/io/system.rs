//! System files: a planetary or star gear train (`datasets/systems/*.toml`), parsed once into
//! the SI [`TrainSpec`] of [`crate::dynamics::train`] (constant meshes) or into the two gear
//! pairs and the members' bearings (gear files).
//!
//! ```toml
//! name = "seed 001 star train"
//! arrangement = "star"              # or "planetary"
//! planets = 5                       # equally spaced unless planet_angles_deg = [...]
//! # planet_angles_deg = [0, 72, 144, 216, 288]   # from planet 1, in the sun's sense of rotation
//! sun_planet_gear_file = "../gears/seed001-sun-planet.toml"     # sun = pinion
//! planet_ring_gear_file = "../gears/seed001-planet-ring.toml"   # ring = internal gear
//!
//! # or constant meshes for modal studies, instead of the gear files:
//! # [mesh]
//! # sun_planet_stiffness_n_per_m = 1.0e9   # normal, both helices of a herringbone together
//! # planet_ring_stiffness_n_per_m = 1.1e9
//! # transverse_pressure_angle_deg = 29.4   # operating, both meshes
//! # base_helix_angle_deg = 29.5
//! # herringbone = true
//! # sun_planet_damping_n_s_per_m = 0.0     # optional
//! # planet_ring_damping_n_s_per_m = 0.0    # optional
//!
//! [sun]                             # likewise [ring], [planet], and [carrier] (planetary only)
//! base_radius_mm = 34.076           # with constant meshes only ([carrier]: planet_radius_mm)
//! mass_kg = 1.5                     # optional with gear files (derived from them)
//! inertia_kg_m2 = 1.2e-3            # likewise
//! radial_stiffness_n_per_m = 5e8    # each of x and y; planets: to the carrier or the ground
//! axial_stiffness_n_per_m = 5e8
//! torsional_stiffness_n_m_per_rad = 0.0
//! radial_damping_n_s_per_m = 1e3    # optional, default 0
//! axial_damping_n_s_per_m = 1e3     # optional, default 0
//! torsional_damping_n_m_s_per_rad = 0.0   # optional, default 0
//! ```
//!
//! Paths are relative to the system file. Unknown keys are refused; every error is one line
//! naming the file, the key and the value.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::config::{ConfigError, LoadedGear, load_gear_file_from};
use super::source::{Source, relative_to};
use crate::dynamics::system::MeshStiffness;
use crate::dynamics::train::{Arrangement, MemberParams, TrainMesh, TrainSpec};
use crate::geometry::planetary::{self, MeshPhasing, PlanetaryError};
use crate::geometry::{GearGeometry, PairGeometry};
use crate::units::{m_from_mm, rad_from_deg};

/// `[sun]`, `[ring]`, `[planet]`, `[carrier]` of a system file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MemberConfig {
    /// Base radius (mm), constant meshes only.
    pub base_radius_mm: Option<f64>,
    /// Radius of the planet centres (mm), `[carrier]` only.
    pub planet_radius_mm: Option<f64>,
    /// Mass (kg).
    pub mass_kg: Option<f64>,
    /// Polar inertia (kg m^2).
    pub inertia_kg_m2: Option<f64>,
    /// Bearing stiffness in each of x and y (N/m).
    pub radial_stiffness_n_per_m: f64,
    /// Bearing stiffness in z (N/m).
    pub axial_stiffness_n_per_m: f64,
    /// Torsional stiffness (N m/rad).
    pub torsional_stiffness_n_m_per_rad: f64,
    /// Bearing damping in x and y (N s/m).
    #[serde(default)]
    pub radial_damping_n_s_per_m: f64,
    /// Bearing damping in z (N s/m).
    #[serde(default)]
    pub axial_damping_n_s_per_m: f64,
    /// Torsional damping (N m s/rad).
    #[serde(default)]
    pub torsional_damping_n_m_s_per_rad: f64,
}

/// `[mesh]`: constant meshes.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshConfig {
    /// Normal stiffness of each sun-planet mesh, both helices (N/m).
    pub sun_planet_stiffness_n_per_m: f64,
    /// Normal stiffness of each planet-ring mesh, both helices (N/m).
    pub planet_ring_stiffness_n_per_m: f64,
    /// Transverse operating pressure angle of both meshes (deg).
    pub transverse_pressure_angle_deg: f64,
    /// Base helix angle (deg); 0 is a spur train.
    pub base_helix_angle_deg: f64,
    /// Two opposite helices per mesh.
    pub herringbone: bool,
    /// Damping of each sun-planet mesh (N s/m).
    #[serde(default)]
    pub sun_planet_damping_n_s_per_m: f64,
    /// Damping of each planet-ring mesh (N s/m).
    #[serde(default)]
    pub planet_ring_damping_n_s_per_m: f64,
}

/// A whole system file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemFile {
    /// Name of the train.
    pub name: String,
    /// `star` or `planetary`.
    pub arrangement: String,
    /// Number of planets, 2 to 12.
    pub planets: i64,
    /// Planet angles from planet 1 (deg), instead of equal spacing.
    pub planet_angles_deg: Option<Vec<f64>>,
    /// The sun-planet gear file (sun = pinion).
    pub sun_planet_gear_file: Option<String>,
    /// The planet-ring gear file (ring = internal gear).
    pub planet_ring_gear_file: Option<String>,
    /// Constant meshes.
    pub mesh: Option<MeshConfig>,
    /// The sun.
    pub sun: MemberConfig,
    /// The ring.
    pub ring: MemberConfig,
    /// Each planet.
    pub planet: MemberConfig,
    /// The carrier (planetary only).
    pub carrier: Option<MemberConfig>,
}

/// The two gear pairs of a system built from gear files.
#[derive(Debug, Clone)]
pub struct TrainGears {
    /// The sun-planet file.
    pub sun_planet_file: LoadedGear,
    /// The planet-ring file.
    pub planet_ring_file: LoadedGear,
    /// The sun-planet pair (sun = pinion).
    pub sun_planet: PairGeometry,
    /// The planet-ring pair (planet = pinion, ring internal).
    pub planet_ring: PairGeometry,
    /// The mesh phasing of the planets.
    pub phasing: MeshPhasing,
    /// Smallest clearance between adjacent planets' tip circles (m).
    pub adjacency_clearance_m: f64,
    /// The sun: base radius, mass and inertia from the sun-planet file (unless the system
    /// file gives mass or inertia), bearings from the system file.
    pub sun: MemberParams,
    /// The ring, from the planet-ring file likewise.
    pub ring: MemberParams,
    /// Each planet, from the sun-planet file likewise.
    pub planet: MemberParams,
}

/// A system file read from disk.
#[derive(Debug, Clone)]
pub struct LoadedSystem {
    /// The file path.
    pub path: PathBuf,
    /// The file's text.
    pub text: String,
    /// Name.
    pub name: String,
    /// Star or planetary.
    pub arrangement: Arrangement,
    /// Planet angles from planet 1 (rad).
    pub planet_angles_rad: Vec<f64>,
    /// The train with constant meshes; `None` when the meshes come from gear files.
    pub constant: Option<TrainSpec>,
    /// The gear pairs, when given.
    pub gears: Option<TrainGears>,
}

/// Reads and checks a system file.
pub fn load_system_file(path: &Path) -> Result<LoadedSystem, ConfigError> {
    load_system_file_from(Source::Files, path)
}

/// Reads and checks a system file of `source`.
pub fn load_system_file_from(source: Source, path: &Path) -> Result<LoadedSystem, ConfigError> {
    let text = source.read_to_string(path).map_err(|e| ConfigError::Read {
        path: path.to_path_buf(),
        source: e,
    })?;
    let file: SystemFile = toml::from_str(&text).map_err(|e| ConfigError::Parse {
        path: path.to_path_buf(),
        message: e.to_string().trim_end().replace('\n', " "),
    })?;
    file.into_loaded(source, path, text)
}

struct Ctx<'a> {
    path: &'a Path,
}

impl Ctx<'_> {
    fn err(&self, key: &str, value: impl ToString, expected: impl Into<String>) -> ConfigError {
        ConfigError::Value {
            path: self.path.to_path_buf(),
            key: key.to_string(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }

    fn positive(&self, key: &str, v: f64) -> Result<f64, ConfigError> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(key, v, "must be finite and positive"))
        }
    }

    fn non_negative(&self, key: &str, v: f64) -> Result<f64, ConfigError> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(key, v, "must be finite and not negative"))
        }
    }

    fn planetary(&self, key: &str, value: impl ToString, e: PlanetaryError) -> ConfigError {
        self.err(key, value, e.to_string())
    }
}

impl SystemFile {
    fn into_loaded(
        self,
        source: Source,
        path: &Path,
        text: String,
    ) -> Result<LoadedSystem, ConfigError> {
        let cx = Ctx { path };
        let arrangement = match self.arrangement.as_str() {
            "star" => Arrangement::Star,
            "planetary" => Arrangement::Planetary,
            other => {
                return Err(cx.err(
                    "arrangement",
                    format!("\"{other}\""),
                    "expected \"star\" or \"planetary\"",
                ));
            }
        };
        if !(2..=12).contains(&self.planets) {
            return Err(cx.err("planets", self.planets, "a train has 2 to 12 planets"));
        }
        let planets = self.planets as usize;
        match (arrangement, &self.carrier) {
            (Arrangement::Star, Some(_)) => {
                return Err(cx.err(
                    "carrier",
                    "(a table)",
                    "a star train's carrier is fixed: remove [carrier] or set arrangement = \"planetary\"",
                ));
            }
            (Arrangement::Planetary, None) => {
                return Err(cx.err(
                    "carrier",
                    "(missing)",
                    "a planetary train needs [carrier] with planet_radius_mm, mass, inertia and bearings",
                ));
            }
            _ => {}
        }
        let angles = match &self.planet_angles_deg {
            None => None,
            Some(a) => {
                if a.len() != planets {
                    return Err(cx.err(
                        "planet_angles_deg",
                        format!("{a:?}"),
                        format!("expected {planets} angles, one per planet"),
                    ));
                }
                if a[0] != 0.0 {
                    return Err(cx.err(
                        "planet_angles_deg",
                        format!("{a:?}"),
                        "angles are from planet 1: the first must be 0",
                    ));
                }
                if a.windows(2).any(|w| !(w[1] > w[0])) || a[planets - 1] >= 360.0 {
                    return Err(cx.err(
                        "planet_angles_deg",
                        format!("{a:?}"),
                        "angles must rise from 0 and stay below 360",
                    ));
                }
                Some(a.iter().map(|&d| rad_from_deg(d)).collect::<Vec<f64>>())
            }
        };
        let gear_files = (&self.sun_planet_gear_file, &self.planet_ring_gear_file);
        match (gear_files, &self.mesh) {
            ((Some(_), _) | (_, Some(_)), Some(_)) => {
                return Err(cx.err(
                    "mesh",
                    "(a table)",
                    "constant meshes ([mesh]) and gear files exclude each other: give one or the other",
                ));
            }
            ((None, None), None) => {
                return Err(cx.err(
                    "sun_planet_gear_file",
                    "(missing)",
                    "give the two gear files (sun_planet_gear_file, planet_ring_gear_file) or constant meshes ([mesh])",
                ));
            }
            ((Some(_), None), None) => {
                return Err(cx.err(
                    "planet_ring_gear_file",
                    "(missing)",
                    "a train with gear files needs both",
                ));
            }
            ((None, Some(_)), None) => {
                return Err(cx.err(
                    "sun_planet_gear_file",
                    "(missing)",
                    "a train with gear files needs both",
                ));
            }
            _ => {}
        }
        if let Some(mesh) = &self.mesh {
            let planet_angles_rad = angles.unwrap_or_else(|| {
                (0..planets)
                    .map(|i| 2.0 * std::f64::consts::PI * i as f64 / planets as f64)
                    .collect()
            });
            let spec = self.constant_spec(&cx, arrangement, mesh, planet_angles_rad.clone())?;
            return Ok(LoadedSystem {
                path: path.to_path_buf(),
                text,
                name: self.name,
                arrangement,
                planet_angles_rad,
                constant: Some(spec),
                gears: None,
            });
        }
        for (key, m) in [
            ("sun", &self.sun),
            ("ring", &self.ring),
            ("planet", &self.planet),
        ] {
            if let Some(r) = m.base_radius_mm {
                return Err(cx.err(
                    &format!("{key}.base_radius_mm"),
                    r,
                    "the gear files give the base radii: remove the key",
                ));
            }
        }
        let gears = self.gears(&cx, source, planets, angles)?;
        Ok(LoadedSystem {
            path: path.to_path_buf(),
            text,
            name: self.name,
            arrangement,
            planet_angles_rad: gears.phasing.planet_angles_rad.clone(),
            constant: None,
            gears: Some(gears),
        })
    }

    fn constant_spec(
        &self,
        cx: &Ctx,
        arrangement: Arrangement,
        mesh: &MeshConfig,
        planet_angles_rad: Vec<f64>,
    ) -> Result<TrainSpec, ConfigError> {
        let k_sp = cx.positive(
            "mesh.sun_planet_stiffness_n_per_m",
            mesh.sun_planet_stiffness_n_per_m,
        )?;
        let k_pr = cx.positive(
            "mesh.planet_ring_stiffness_n_per_m",
            mesh.planet_ring_stiffness_n_per_m,
        )?;
        let alpha = mesh.transverse_pressure_angle_deg;
        if !(alpha.is_finite() && alpha > 0.0 && alpha < 60.0) {
            return Err(cx.err(
                "mesh.transverse_pressure_angle_deg",
                alpha,
                "expected above 0 and below 60 deg",
            ));
        }
        let beta = mesh.base_helix_angle_deg;
        if !(beta.is_finite() && (0.0..60.0).contains(&beta)) {
            return Err(cx.err(
                "mesh.base_helix_angle_deg",
                beta,
                "expected 0 (spur) up to below 60 deg",
            ));
        }
        if mesh.herringbone && beta == 0.0 {
            return Err(cx.err(
                "mesh.herringbone",
                true,
                "a herringbone has helices: set base_helix_angle_deg above 0",
            ));
        }
        let c_sp = cx.non_negative(
            "mesh.sun_planet_damping_n_s_per_m",
            mesh.sun_planet_damping_n_s_per_m,
        )?;
        let c_pr = cx.non_negative(
            "mesh.planet_ring_damping_n_s_per_m",
            mesh.planet_ring_damping_n_s_per_m,
        )?;
        let radius = |key: &str, m: &MemberConfig, planet_radius: bool| {
            let (name, value) = if planet_radius {
                ("planet_radius_mm", m.planet_radius_mm)
            } else {
                ("base_radius_mm", m.base_radius_mm)
            };
            match value {
                Some(r) => cx.positive(&format!("{key}.{name}"), r).map(m_from_mm),
                None => Err(cx.err(
                    &format!("{key}.{name}"),
                    "(missing)",
                    "constant meshes need the radius",
                )),
            }
        };
        let sun = member(
            cx,
            "sun",
            &self.sun,
            Some(radius("sun", &self.sun, false)?),
            None,
        )?;
        let ring = member(
            cx,
            "ring",
            &self.ring,
            Some(radius("ring", &self.ring, false)?),
            None,
        )?;
        let planet = member(
            cx,
            "planet",
            &self.planet,
            Some(radius("planet", &self.planet, false)?),
            None,
        )?;
        let carrier = match &self.carrier {
            Some(c) => {
                if let Some(r) = c.base_radius_mm {
                    return Err(cx.err(
                        "carrier.base_radius_mm",
                        r,
                        "a carrier has no teeth: give planet_radius_mm",
                    ));
                }
                Some(member(
                    cx,
                    "carrier",
                    c,
                    Some(radius("carrier", c, true)?),
                    None,
                )?)
            }
            None => None,
        };
        let alpha = rad_from_deg(alpha);
        Ok(TrainSpec {
            name: self.name.clone(),
            arrangement,
            planet_angles_rad,
            base_helix_angle_rad: rad_from_deg(beta),
            herringbone: mesh.herringbone,
            sun_planet: TrainMesh {
                stiffness: MeshStiffness::Constant(k_sp),
                pressure_angle_rad: alpha,
                damping_n_s_per_m: c_sp,
            },
            planet_ring: TrainMesh {
                stiffness: MeshStiffness::Constant(k_pr),
                pressure_angle_rad: alpha,
                damping_n_s_per_m: c_pr,
            },
            sun,
            ring,
            planet,
            carrier,
        })
    }

    fn gears(
        &self,
        cx: &Ctx,
        source: Source,
        planets: usize,
        angles: Option<Vec<f64>>,
    ) -> Result<TrainGears, ConfigError> {
        let load = |key: &str, file: &str| -> Result<(LoadedGear, PairGeometry), ConfigError> {
            let gear_path = relative_to(cx.path, file);
            let wrap = |message: String| cx.err(key, format!("\"{file}\""), message);
            let loaded =
                load_gear_file_from(source, &gear_path).map_err(|e| wrap(e.to_string()))?;
            let (pair, _warnings) = PairGeometry::new(loaded.spec.clone())
                .map_err(|e| wrap(format!("{}: {e}", gear_path.display())))?;
            Ok((loaded, pair))
        };
        let sp_file = self.sun_planet_gear_file.as_deref().expect("checked");
        let pr_file = self.planet_ring_gear_file.as_deref().expect("checked");
        let (sp_loaded, sp) = load("sun_planet_gear_file", sp_file)?;
        let (pr_loaded, pr) = load("planet_ring_gear_file", pr_file)?;
        let pr_key = "planet_ring_gear_file";
        let disagree = |what: &str, a: String, b: String| {
            cx.err(
                pr_key,
                format!("\"{pr_file}\""),
                format!("its {what} ({b}) differs from the sun-planet file's ({a})"),
            )
        };
        if sp.gear.internal || sp.pinion.internal {
            return Err(cx.err(
                "sun_planet_gear_file",
                format!("\"{sp_file}\""),
                "the sun-planet pair is external (sun = pinion, planet = gear)",
            ));
        }
        if !pr.gear.internal {
            return Err(cx.err(
                pr_key,
                format!("\"{pr_file}\""),
                "the planet-ring pair's gear is the ring: set internal = true in its [gear]",
            ));
        }
        let (a, b) = (&sp.spec, &pr.spec);
        if a.module_m != b.module_m {
            return Err(disagree(
                "module",
                format!("{} m", a.module_m),
                format!("{} m", b.module_m),
            ));
        }
        if a.pressure_angle_rad != b.pressure_angle_rad {
            return Err(disagree(
                "pressure angle",
                format!("{} rad", a.pressure_angle_rad),
                format!("{} rad", b.pressure_angle_rad),
            ));
        }
        let helix = |s: &crate::geometry::PairSpec| s.helix.as_ref().map(|h| h.helix_angle_rad);
        if helix(a) != helix(b) {
            return Err(disagree(
                "helix angle",
                format!("{:?}", helix(a)),
                format!("{:?}", helix(b)),
            ));
        }
        let hb =
            |s: &crate::geometry::PairSpec| s.helix.as_ref().and_then(|h| h.herringbone).is_some();
        if hb(a) != hb(b) {
            return Err(disagree(
                "herringbone",
                hb(a).to_string(),
                hb(b).to_string(),
            ));
        }
        let (p1, p2) = (&a.gear, &b.pinion);
        if p1.teeth != p2.teeth || p1.shift_coeff != p2.shift_coeff {
            return Err(disagree(
                "planet (teeth, shift)",
                format!("{}, {}", p1.teeth, p1.shift_coeff),
                format!("{}, {}", p2.teeth, p2.shift_coeff),
            ));
        }
        let (z_s, z_r) = (sp.pinion.teeth, pr.gear.teeth);
        let angles = match angles {
            None => planetary::equally_spaced(z_s, z_r, planets)
                .map_err(|e| cx.planetary("planets", planets, e))?,
            Some(a) => {
                planetary::check_assembly(z_s, z_r, &a).map_err(|e| {
                    cx.planetary(
                        "planet_angles_deg",
                        format!("{:?}", a.iter().map(|r| r.to_degrees()).collect::<Vec<_>>()),
                        e,
                    )
                })?;
                a
            }
        };
        planetary::check_concentric(sp.centre_distance_m, pr.centre_distance_m)
            .map_err(|e| cx.planetary(pr_key, format!("\"{pr_file}\""), e))?;
        let clearance =
            planetary::adjacency_clearance_m(sp.centre_distance_m, sp.gear.tip_radius_m, &angles)
                .map_err(|e| cx.planetary("planets", planets, e))?;
        let phasing = MeshPhasing::new(&sp, &pr, &angles);
        Ok(TrainGears {
            sun_planet_file: sp_loaded,
            planet_ring_file: pr_loaded,
            phasing,
            adjacency_clearance_m: clearance,
            sun: member(cx, "sun", &self.sun, None, Some(&sp.pinion))?,
            planet: member(cx, "planet", &self.planet, None, Some(&sp.gear))?,
            ring: member(cx, "ring", &self.ring, None, Some(&pr.gear))?,
            sun_planet: sp,
            planet_ring: pr,
        })
    }
}

/// A member's parameters; `radius_m` and `gear` (the mass and inertia derived from a gear
/// file when the system file gives none) as available.
fn member(
    cx: &Ctx,
    key: &str,
    m: &MemberConfig,
    radius_m: Option<f64>,
    gear: Option<&GearGeometry>,
) -> Result<MemberParams, ConfigError> {
    if key != "carrier"
        && let Some(r) = m.planet_radius_mm
    {
        return Err(cx.err(
            &format!("{key}.planet_radius_mm"),
            r,
            "belongs to [carrier] only",
        ));
    }
    let mass = match (m.mass_kg, gear) {
        (Some(v), _) => cx.positive(&format!("{key}.mass_kg"), v)?,
        (None, Some(g)) => g.mass_kg,
        (None, None) => {
            return Err(cx.err(
                &format!("{key}.mass_kg"),
                "(missing)",
                "constant meshes need the mass",
            ));
        }
    };
    let inertia = match (m.inertia_kg_m2, gear) {
        (Some(v), _) => cx.positive(&format!("{key}.inertia_kg_m2"), v)?,
        (None, Some(g)) => g.inertia_kg_m2,
        (None, None) => {
            return Err(cx.err(
                &format!("{key}.inertia_kg_m2"),
                "(missing)",
                "constant meshes need the inertia",
            ));
        }
    };
    Ok(MemberParams {
        radius_m: radius_m
            .or(gear.map(|g| g.base_radius_m))
            .unwrap_or_default(),
        mass_kg: mass,
        inertia_kg_m2: inertia,
        radial_stiffness_n_per_m: cx.positive(
            &format!("{key}.radial_stiffness_n_per_m"),
            m.radial_stiffness_n_per_m,
        )?,
        axial_stiffness_n_per_m: cx.positive(
            &format!("{key}.axial_stiffness_n_per_m"),
            m.axial_stiffness_n_per_m,
        )?,
        torsional_stiffness_n_m_per_rad: cx.non_negative(
            &format!("{key}.torsional_stiffness_n_m_per_rad"),
            m.torsional_stiffness_n_m_per_rad,
        )?,
        radial_damping_n_s_per_m: cx.non_negative(
            &format!("{key}.radial_damping_n_s_per_m"),
            m.radial_damping_n_s_per_m,
        )?,
        axial_damping_n_s_per_m: cx.non_negative(
            &format!("{key}.axial_damping_n_s_per_m"),
            m.axial_damping_n_s_per_m,
        )?,
        torsional_damping_n_m_s_per_rad: cx.non_negative(
            &format!("{key}.torsional_damping_n_m_s_per_rad"),
            m.torsional_damping_n_m_s_per_rad,
        )?,
    })
}
