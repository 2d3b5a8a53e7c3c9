//! Natural frequencies of a train, grouped by multiplicity and classified in the families of
//! Lin and Parker (1999): rotational, translational and planet modes, plus axial and rigid.

use super::Train;
use crate::dynamics::system::{Dof, Modes, StiffnessLevel, SystemError};

/// The family of a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModeKind {
    /// A rigid-body motion (frequency below 1e-6 of the highest).
    Rigid,
    /// Central members only rotate (Lin and Parker's rotational modes, single).
    Rotational,
    /// Central members only translate (translational modes, in pairs).
    Translational,
    /// Central members at rest, only planets move (planet modes, N - 3 times).
    Planet,
    /// Mostly axial (z) motion: more than half the kinetic energy in z.
    Axial,
}

impl ModeKind {
    /// Its name in outputs.
    pub fn name(self) -> &'static str {
        match self {
            ModeKind::Rigid => "rigid",
            ModeKind::Rotational => "rotational",
            ModeKind::Translational => "translational",
            ModeKind::Planet => "planet",
            ModeKind::Axial => "axial",
        }
    }
}

/// Modes of one natural frequency: its multiplicity and family.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ModeGroup {
    /// Natural frequency (Hz): the mean of the group's members.
    pub frequency_hz: f64,
    /// Family.
    pub kind: ModeKind,
    /// Number of modes at this frequency.
    pub multiplicity: usize,
    /// Their columns in [`TrainModes::modes`].
    #[serde(skip)]
    pub columns: Vec<usize>,
}

/// Modes of a train.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainModes {
    /// All natural frequencies (Hz, ascending); with base helix angle 0 the axial ones (which
    /// then decouple exactly) are left out and listed in `axial_frequencies_hz` only.
    pub frequencies_hz: Vec<f64>,
    /// Frequencies of the axial modes (Hz, ascending).
    pub axial_frequencies_hz: Vec<f64>,
    /// The frequencies grouped by multiplicity, ascending.
    pub groups: Vec<ModeGroup>,
    /// Frequencies and mass-normalised shapes of the whole system.
    pub modes: Modes,
}

/// Frequencies closer than this fraction of the highest are one multiple frequency. Rounding
/// puts an eigenvalue λ within about `1e-15 λ_max`, so a frequency within `1e-15 f_max²/f`: a
/// few nanohertz for gear trains, far below this 1e-7 f_max (1.4 mHz at 14 kHz).
const MULTIPLICITY_TOLERANCE: f64 = 1e-7;

/// A frequency below this fraction of the highest is a rigid-body mode (the rounding of a zero
/// eigenvalue is about `sqrt(1e-15) f_max`, 3e-8 f_max).
const RIGID_TOLERANCE: f64 = 1e-6;

/// Central members carrying less than this fraction of a group's kinetic energy are at rest.
const AT_REST: f64 = 1e-9;

impl Train {
    /// Natural frequencies and mode families with every mesh at its mean or largest stiffness.
    ///
    /// A group's family comes from its kinetic energy `Σ M_ii φ_i²` summed over its modes
    /// (which does not depend on the basis a solver picks in a multiple eigenspace): axial if
    /// more than half is in z; rigid below 1e-6 of the highest frequency; planet if the
    /// central members carry less than 1e-9 of it; else rotational if the central members'
    /// rotation carries more than their translation, translational otherwise. For identical,
    /// equally spaced planets these are exactly Lin and Parker's families (their central
    /// members' translation or rotation is then exactly zero); for other trains the family is
    /// the dominant one.
    pub fn modes(&self, level: StiffnessLevel) -> Result<TrainModes, SystemError> {
        let modes = self.system.modes(level)?;
        let coords = self.system.coordinates();
        let mass = self.system.mass_matrix();
        let central = self.central();
        let f_max = modes.frequencies_hz.last().copied().unwrap_or(0.0);
        let mut groups: Vec<ModeGroup> = Vec::new();
        let mut start = 0;
        let n = modes.frequencies_hz.len();
        while start < n {
            let mut end = start + 1;
            while end < n
                && modes.frequencies_hz[end] - modes.frequencies_hz[start]
                    <= MULTIPLICITY_TOLERANCE * f_max
            {
                end += 1;
            }
            let columns: Vec<usize> = (start..end).collect();
            let (mut axial, mut rot, mut trans, mut total) = (0.0, 0.0, 0.0, 0.0);
            for &c in &columns {
                for (i, &(body, dof)) in coords.iter().enumerate() {
                    let e = mass[(i, i)] * modes.shapes[(i, c)].powi(2);
                    total += e;
                    if dof == Dof::Z {
                        axial += e;
                    } else if central.contains(&body) {
                        if dof == Dof::Rotation {
                            rot += e;
                        } else {
                            trans += e;
                        }
                    }
                }
            }
            let frequency_hz = columns
                .iter()
                .map(|&c| modes.frequencies_hz[c])
                .sum::<f64>()
                / columns.len() as f64;
            let kind = if frequency_hz < RIGID_TOLERANCE * f_max {
                ModeKind::Rigid
            } else if axial > 0.5 * total {
                ModeKind::Axial
            } else if rot + trans < AT_REST * total {
                ModeKind::Planet
            } else if rot >= trans {
                ModeKind::Rotational
            } else {
                ModeKind::Translational
            };
            groups.push(ModeGroup {
                frequency_hz,
                kind,
                multiplicity: columns.len(),
                columns,
            });
            start = end;
        }
        let mut frequencies_hz = Vec::with_capacity(n);
        let mut axial_frequencies_hz = Vec::new();
        let spur = self.spec.base_helix_angle_rad == 0.0;
        for g in &groups {
            for &c in &g.columns {
                let f = modes.frequencies_hz[c];
                if g.kind == ModeKind::Axial {
                    axial_frequencies_hz.push(f);
                    if spur {
                        continue;
                    }
                }
                frequencies_hz.push(f);
            }
        }
        Ok(TrainModes {
            frequencies_hz,
            axial_frequencies_hz,
            groups,
            modes,
        })
    }
}
