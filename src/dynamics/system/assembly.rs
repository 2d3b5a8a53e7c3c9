//! The system: its bodies and elements, the coordinate index and the assembled matrices.

use nalgebra::{DMatrix, DVector};

use super::{
    Body, BodyId, Direction, Dof, MeshCoupling, Modes, Support, SystemError, modes::solve,
};

/// Which stiffness of each coupling a linearisation uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StiffnessLevel {
    /// The mean over one period.
    Mean,
    /// The largest value over one period.
    Max,
}

/// A lumped-parameter system (see the module documentation for coordinates and elements).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct System {
    bodies: Vec<Body>,
    /// Per body, the index in `q` of each of x, y, z, rotation (None when absent).
    slots: Vec<[Option<usize>; 4]>,
    supports: Vec<Support>,
    meshes: Vec<MeshCoupling>,
    dof_count: usize,
}

impl System {
    /// An empty system.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a body after checking its mass and inertia.
    pub fn add_body(&mut self, body: Body) -> Result<BodyId, SystemError> {
        body.validate()?;
        let mut slots = [None; 4];
        for dof in Dof::ALL {
            if body.dofs.contains(dof) {
                slots[dof.slot()] = Some(self.dof_count);
                self.dof_count += 1;
            }
        }
        self.slots.push(slots);
        self.bodies.push(body);
        Ok(BodyId(self.bodies.len() - 1))
    }

    /// Adds a support after checking it; it must act on at least one present DOF.
    pub fn add_support(&mut self, support: Support) -> Result<(), SystemError> {
        support.validate()?;
        self.check_body(&support.name, support.body.body)?;
        if let Some(o) = &support.other {
            self.check_body(&support.name, o.body)?;
        }
        if self
            .support_gradient(&support)
            .iter()
            .all(|&(_, g)| g == 0.0)
        {
            return Err(SystemError::Inert {
                element: support.name,
            });
        }
        self.supports.push(support);
        Ok(())
    }

    /// Adds a coupling after checking it; returns its index.
    pub fn add_mesh(&mut self, mesh: MeshCoupling) -> Result<usize, SystemError> {
        mesh.validate()?;
        for e in &mesh.ends {
            self.check_body(&mesh.name, e.body)?;
        }
        if self.mesh_gradient(&mesh).iter().all(|&(_, g)| g == 0.0) {
            return Err(SystemError::Inert { element: mesh.name });
        }
        self.meshes.push(mesh);
        Ok(self.meshes.len() - 1)
    }

    fn check_body(&self, element: &str, id: BodyId) -> Result<(), SystemError> {
        if id.0 < self.bodies.len() {
            Ok(())
        } else {
            Err(SystemError::NoSuchBody {
                element: element.to_string(),
                index: id.0,
                bodies: self.bodies.len(),
            })
        }
    }

    /// Number of degrees of freedom.
    #[inline]
    pub fn dof_count(&self) -> usize {
        self.dof_count
    }

    /// The bodies, in the order added.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The supports, in the order added.
    pub fn supports(&self) -> &[Support] {
        &self.supports
    }

    /// The couplings, in the order added.
    pub fn meshes(&self) -> &[MeshCoupling] {
        &self.meshes
    }

    /// Index in `q` of `dof` of `body`, if the body has it.
    pub fn index(&self, body: BodyId, dof: Dof) -> Option<usize> {
        self.slots.get(body.0).and_then(|s| s[dof.slot()])
    }

    /// The body and degree of freedom of each entry of `q`.
    pub fn coordinates(&self) -> Vec<(BodyId, Dof)> {
        let mut out = vec![(BodyId(0), Dof::X); self.dof_count];
        for (b, slots) in self.slots.iter().enumerate() {
            for dof in Dof::ALL {
                if let Some(i) = slots[dof.slot()] {
                    out[i] = (BodyId(b), dof);
                }
            }
        }
        out
    }

    /// Pushes `(index, coefficient)` for the motion of a point of `a` along `direction`.
    fn point_terms(
        &self,
        a: &super::Attachment,
        direction: Direction,
        sign: f64,
    ) -> Vec<(usize, f64)> {
        let mut out = Vec::with_capacity(4);
        let mut push = |dof: Dof, c: f64| {
            if let Some(i) = self.index(a.body, dof)
                && c != 0.0
            {
                out.push((i, sign * c));
            }
        };
        match direction {
            Direction::Translation(n) => {
                push(Dof::X, n[0]);
                push(Dof::Y, n[1]);
                push(Dof::Z, n[2]);
                // A rotation θ moves the point at offset o by θ (-o_y, o_x).
                push(Dof::Rotation, a.offset_m[0] * n[1] - a.offset_m[1] * n[0]);
            }
            Direction::Rotation => push(Dof::Rotation, 1.0),
        }
        out
    }

    /// Sparse gradient of a support's deflection over `q`.
    fn support_gradient(&self, s: &Support) -> Vec<(usize, f64)> {
        let mut g = self.point_terms(&s.body, s.direction, 1.0);
        if let Some(o) = &s.other {
            g.extend(self.point_terms(o, s.direction, -1.0));
        }
        g
    }

    /// Sparse gradient of a coupling's deflection over `q`.
    fn mesh_gradient(&self, m: &MeshCoupling) -> Vec<(usize, f64)> {
        let (sin_b, cos_b) = m.base_helix_angle_rad.sin_cos();
        let (t_y, t_x) = m.transverse_direction_rad.sin_cos();
        let mut g = Vec::with_capacity(8);
        for (end, sign) in m.ends.iter().zip([1.0, -1.0]) {
            let body = end.body;
            let mut push = |dof: Dof, c: f64| {
                if let Some(i) = self.index(body, dof)
                    && c != 0.0
                {
                    g.push((i, c));
                }
            };
            push(Dof::X, sign * cos_b * t_x);
            push(Dof::Y, sign * cos_b * t_y);
            push(Dof::Z, sign * m.axial_sense * sin_b);
            push(Dof::Rotation, cos_b * end.lever_arm_m);
        }
        g
    }

    /// Dense gradient of coupling `index`'s deflection: `δ = g · q` (the static transmission
    /// error, when a caller adds one, is subtracted from it).
    pub fn mesh_projection(&self, index: usize) -> DVector<f64> {
        let mut g = DVector::zeros(self.dof_count);
        for (i, c) in self.mesh_gradient(&self.meshes[index]) {
            g[i] += c;
        }
        g
    }

    /// Diagonal mass matrix (kg for translations, kg m^2 for rotations).
    pub fn mass_matrix(&self) -> DMatrix<f64> {
        let mut m = DMatrix::zeros(self.dof_count, self.dof_count);
        for (i, (body, dof)) in self.coordinates().into_iter().enumerate() {
            m[(i, i)] = self.bodies[body.0].inertia_of(dof);
        }
        m
    }

    fn add_rank_one(matrix: &mut DMatrix<f64>, g: &[(usize, f64)], scale: f64) {
        if scale == 0.0 {
            return;
        }
        for &(i, gi) in g {
            for &(j, gj) in g {
                matrix[(i, j)] += scale * gi * gj;
            }
        }
    }

    /// Stiffness of the supports only.
    pub fn support_stiffness_matrix(&self) -> DMatrix<f64> {
        let mut k = DMatrix::zeros(self.dof_count, self.dof_count);
        for s in &self.supports {
            Self::add_rank_one(&mut k, &self.support_gradient(s), s.stiffness);
        }
        k
    }

    /// Stiffness matrix with each coupling's stiffness given by `mesh_stiffness` (N/m).
    pub fn stiffness_matrix_with(
        &self,
        mesh_stiffness: impl Fn(&MeshCoupling) -> f64,
    ) -> DMatrix<f64> {
        let mut k = self.support_stiffness_matrix();
        for m in &self.meshes {
            Self::add_rank_one(&mut k, &self.mesh_gradient(m), mesh_stiffness(m));
        }
        k
    }

    /// Stiffness matrix with every coupling at its mean or largest stiffness.
    pub fn stiffness_matrix(&self, level: StiffnessLevel) -> DMatrix<f64> {
        self.stiffness_matrix_with(|m| match level {
            StiffnessLevel::Mean => m.stiffness.mean(),
            StiffnessLevel::Max => m.stiffness.max(),
        })
    }

    /// Damping matrix of the supports and couplings.
    pub fn damping_matrix(&self) -> DMatrix<f64> {
        let mut c = DMatrix::zeros(self.dof_count, self.dof_count);
        for s in &self.supports {
            Self::add_rank_one(&mut c, &self.support_gradient(s), s.damping);
        }
        for m in &self.meshes {
            Self::add_rank_one(&mut c, &self.mesh_gradient(m), m.damping_n_s_per_m);
        }
        c
    }

    /// Undamped natural frequencies and mass-normalised mode shapes with the couplings at
    /// `level`.
    pub fn modes(&self, level: StiffnessLevel) -> Result<Modes, SystemError> {
        if self.dof_count == 0 {
            return Err(SystemError::Empty);
        }
        solve(&self.mass_matrix(), &self.stiffness_matrix(level))
    }
}
