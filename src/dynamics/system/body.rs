//! Bodies and their degrees of freedom.

use super::{SystemError, check_positive};

/// One degree of freedom of a body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Dof {
    /// Translation along x (m).
    X,
    /// Translation along y (m).
    Y,
    /// Translation along z, the axial direction (m).
    Z,
    /// Rotation about z, anticlockwise seen from +z (rad).
    Rotation,
}

impl Dof {
    /// The four degrees of freedom in their order within a body.
    pub const ALL: [Dof; 4] = [Dof::X, Dof::Y, Dof::Z, Dof::Rotation];

    /// Position in [`Dof::ALL`].
    #[inline]
    pub fn slot(self) -> usize {
        match self {
            Dof::X => 0,
            Dof::Y => 1,
            Dof::Z => 2,
            Dof::Rotation => 3,
        }
    }

    /// Short name (`x`, `y`, `z`, `rotation`).
    pub fn name(self) -> &'static str {
        match self {
            Dof::X => "x",
            Dof::Y => "y",
            Dof::Z => "z",
            Dof::Rotation => "rotation",
        }
    }
}

/// Which of x, y, z and rotation a body has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DofSet([bool; 4]);

impl DofSet {
    /// x, y, z and rotation.
    pub const ALL: DofSet = DofSet([true; 4]);
    /// x, y and rotation (a planar body).
    pub const PLANAR: DofSet = DofSet([true, true, false, true]);
    /// Rotation only (a torsional model).
    pub const ROTATION: DofSet = DofSet([false, false, false, true]);

    /// A set from the listed degrees of freedom.
    pub fn of(dofs: &[Dof]) -> Self {
        let mut set = [false; 4];
        for d in dofs {
            set[d.slot()] = true;
        }
        DofSet(set)
    }

    /// Whether `dof` is in the set.
    #[inline]
    pub fn contains(self, dof: Dof) -> bool {
        self.0[dof.slot()]
    }

    /// Number of degrees of freedom in the set.
    pub fn len(self) -> usize {
        self.0.iter().filter(|&&b| b).count()
    }

    /// Whether the set is empty.
    pub fn is_empty(self) -> bool {
        self.len() == 0
    }

    /// Whether it has a translation.
    pub fn has_translation(self) -> bool {
        self.0[0] || self.0[1] || self.0[2]
    }
}

/// A rigid body: mass, polar inertia about its z axis and its degrees of freedom.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Name used in messages and outputs.
    pub name: String,
    /// Mass (kg); must be positive if the body translates.
    pub mass_kg: f64,
    /// Polar moment of inertia about z (kg m^2); must be positive if the body rotates.
    pub inertia_kg_m2: f64,
    /// Its degrees of freedom.
    pub dofs: DofSet,
}

impl Body {
    /// A body with all four degrees of freedom.
    pub fn new(name: impl Into<String>, mass_kg: f64, inertia_kg_m2: f64) -> Self {
        Self {
            name: name.into(),
            mass_kg,
            inertia_kg_m2,
            dofs: DofSet::ALL,
        }
    }

    /// The same body with only the degrees of freedom in `dofs`.
    pub fn with_dofs(self, dofs: DofSet) -> Self {
        Self { dofs, ..self }
    }

    /// Checks the mass and inertia its degrees of freedom need.
    pub(super) fn validate(&self) -> Result<(), SystemError> {
        if self.dofs.has_translation() {
            check_positive(&self.name, "mass (kg)", self.mass_kg)?;
        }
        if self.dofs.contains(Dof::Rotation) {
            check_positive(&self.name, "inertia (kg m^2)", self.inertia_kg_m2)?;
        }
        Ok(())
    }

    /// Its entry of the mass matrix for `dof`.
    pub(super) fn inertia_of(&self, dof: Dof) -> f64 {
        match dof {
            Dof::Rotation => self.inertia_kg_m2,
            _ => self.mass_kg,
        }
    }
}

/// Index of a body in its [`super::System`] (returned by [`super::System::add_body`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct BodyId(pub usize);
