//! Supports (spring-dampers to ground or between two bodies) and line-of-action couplings.

use super::{BodyId, SystemError, check_finite, check_non_negative, check_positive};

/// A point of a body: its offset from the body's centre in the x-y plane (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attachment {
    /// The body.
    pub body: BodyId,
    /// Offset of the point from the body's centre, x and y (m).
    pub offset_m: [f64; 2],
}

impl Attachment {
    /// The body's centre.
    pub fn centre(body: BodyId) -> Self {
        Self {
            body,
            offset_m: [0.0, 0.0],
        }
    }
}

/// Direction a support acts in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Direction {
    /// A translation along a unit vector (x, y, z); stiffness in N/m, damping in N s/m.
    Translation([f64; 3]),
    /// A rotation about z; stiffness in N m/rad, damping in N m s/rad.
    Rotation,
}

impl Direction {
    /// Along x.
    pub const X: Direction = Direction::Translation([1.0, 0.0, 0.0]);
    /// Along y.
    pub const Y: Direction = Direction::Translation([0.0, 1.0, 0.0]);
    /// Along z.
    pub const Z: Direction = Direction::Translation([0.0, 0.0, 1.0]);
}

/// A linear spring-damper from a point of a body to the ground (`other` is `None`) or to a
/// point of another body, along one direction. Its deflection is the motion of `body`'s point
/// along the direction minus that of `other`'s.
#[derive(Debug, Clone, PartialEq)]
pub struct Support {
    /// Name used in messages.
    pub name: String,
    /// The first end.
    pub body: Attachment,
    /// The second end; `None` is the ground.
    pub other: Option<Attachment>,
    /// The direction.
    pub direction: Direction,
    /// Stiffness (N/m, or N m/rad for a rotation); zero is allowed (a free direction).
    pub stiffness: f64,
    /// Damping (N s/m, or N m s/rad for a rotation).
    pub damping: f64,
}

impl Support {
    /// A support of `body`'s centre to the ground.
    pub fn to_ground(
        name: impl Into<String>,
        body: BodyId,
        direction: Direction,
        stiffness: f64,
        damping: f64,
    ) -> Self {
        Self {
            name: name.into(),
            body: Attachment::centre(body),
            other: None,
            direction,
            stiffness,
            damping,
        }
    }

    pub(super) fn validate(&self) -> Result<(), SystemError> {
        check_non_negative(&self.name, "stiffness", self.stiffness)?;
        check_non_negative(&self.name, "damping", self.damping)?;
        for o in self
            .other
            .iter()
            .chain(std::iter::once(&self.body))
            .flat_map(|a| a.offset_m)
        {
            check_finite(&self.name, "attachment offset (m)", o)?;
        }
        if let Direction::Translation(n) = self.direction {
            let norm = n.iter().map(|c| c * c).sum::<f64>().sqrt();
            if !norm.is_finite() || (norm - 1.0).abs() > 1e-9 {
                return Err(SystemError::Value {
                    element: self.name.clone(),
                    quantity: "length of the direction vector",
                    value: norm,
                    expected: "1 (a unit vector)",
                });
            }
        }
        Ok(())
    }
}

/// The stiffness of a coupling along its line of action.
///
/// Today a constant; a coupling's phase ([`MeshCoupling::phase`]) is already carried so that a
/// stiffness tabulated over one period can be read at `phase + time / period`.
#[derive(Debug, Clone, PartialEq)]
pub enum MeshStiffness {
    /// The same stiffness at every phase (N/m).
    Constant(f64),
}

impl MeshStiffness {
    /// Stiffness at `phase` (periods; N/m).
    pub fn at(&self, _phase: f64) -> f64 {
        match self {
            MeshStiffness::Constant(k) => *k,
        }
    }

    /// Mean over one period (N/m).
    pub fn mean(&self) -> f64 {
        match self {
            MeshStiffness::Constant(k) => *k,
        }
    }

    /// Largest value over one period (N/m).
    pub fn max(&self) -> f64 {
        match self {
            MeshStiffness::Constant(k) => *k,
        }
    }
}

/// One end of a coupling: a body and the signed lever arm of its rotation (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshEnd {
    /// The body.
    pub body: BodyId,
    /// Lever arm `a` in the transverse plane: a rotation θ moves the end by `a θ` along the
    /// transverse direction (m, signed).
    pub lever_arm_m: f64,
}

/// A spring-damper along a line of action inclined by `base_helix_angle_rad` to the x-y plane:
/// `δ = cos β_b [t · (u_1 - u_2) + a_1 θ_1 + a_2 θ_2] + s sin β_b (z_1 - z_2)`, see the module
/// documentation.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshCoupling {
    /// Name used in messages and outputs.
    pub name: String,
    /// The two ends; the deflection is positive when end 1 moves towards end 2 along the line.
    pub ends: [MeshEnd; 2],
    /// Angle φ of the transverse direction `t = (cos φ, sin φ)` from the x axis (rad).
    pub transverse_direction_rad: f64,
    /// Inclination β_b of the line of action to the x-y plane (rad), in [0, π/2).
    pub base_helix_angle_rad: f64,
    /// Sense s of the axial part: +1 or -1.
    pub axial_sense: f64,
    /// Stiffness along the line of action.
    pub stiffness: MeshStiffness,
    /// Phase at time zero (periods), where the stiffness is read.
    pub phase: f64,
    /// Damping along the line of action (N s/m).
    pub damping_n_s_per_m: f64,
}

impl MeshCoupling {
    pub(super) fn validate(&self) -> Result<(), SystemError> {
        let k = &self.stiffness;
        check_positive(&self.name, "mean stiffness (N/m)", k.mean())?;
        check_positive(&self.name, "largest stiffness (N/m)", k.max())?;
        check_non_negative(&self.name, "damping (N s/m)", self.damping_n_s_per_m)?;
        check_finite(
            &self.name,
            "transverse direction (rad)",
            self.transverse_direction_rad,
        )?;
        check_finite(&self.name, "phase (periods)", self.phase)?;
        for e in &self.ends {
            check_finite(&self.name, "lever arm (m)", e.lever_arm_m)?;
        }
        let beta = self.base_helix_angle_rad;
        if !(beta.is_finite() && (0.0..std::f64::consts::FRAC_PI_2).contains(&beta)) {
            return Err(SystemError::Value {
                element: self.name.clone(),
                quantity: "base helix angle (rad)",
                value: beta,
                expected: "in [0, pi/2)",
            });
        }
        if self.axial_sense.abs() != 1.0 {
            return Err(SystemError::Value {
                element: self.name.clone(),
                quantity: "axial sense",
                value: self.axial_sense,
                expected: "+1 or -1",
            });
        }
        Ok(())
    }
}
