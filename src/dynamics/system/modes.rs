//! Natural frequencies and mode shapes: the generalised symmetric eigenproblem `K φ = ω² M φ`.

use nalgebra::{Cholesky, DMatrix, SymmetricEigen};

use super::SystemError;
use crate::units::hz_from_rad_per_s;

/// Undamped natural frequencies (ascending) and their mass-normalised mode shapes.
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// Natural frequencies (Hz), ascending. An eigenvalue that rounding puts below zero (a
    /// rigid-body mode) is returned as 0.
    pub frequencies_hz: Vec<f64>,
    /// Mode shapes, one column per frequency, `φᵀ M φ = 1`.
    pub shapes: DMatrix<f64>,
}

/// Solves `K φ = ω² M φ` for symmetric K and symmetric positive definite M: with `M = L Lᵀ`,
/// `A = L⁻¹ K L⁻ᵀ` is symmetric, `A v = ω² v`, and `φ = L⁻ᵀ v`.
pub(super) fn solve(mass: &DMatrix<f64>, stiffness: &DMatrix<f64>) -> Result<Modes, SystemError> {
    let chol = Cholesky::new(mass.clone()).ok_or(SystemError::SingularMass)?;
    let l = chol.l();
    let left = l
        .solve_lower_triangular(stiffness)
        .ok_or(SystemError::SingularMass)?;
    let a = l
        .solve_lower_triangular(&left.transpose())
        .ok_or(SystemError::SingularMass)?;
    let a = (&a + a.transpose()) * 0.5;
    let eigen = SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..eigen.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eigen.eigenvalues[i].total_cmp(&eigen.eigenvalues[j]));
    let lt = l.transpose();
    let n = mass.nrows();
    let mut shapes = DMatrix::zeros(n, n);
    let mut frequencies_hz = Vec::with_capacity(n);
    for (col, &i) in order.iter().enumerate() {
        frequencies_hz.push(hz_from_rad_per_s(eigen.eigenvalues[i].max(0.0).sqrt()));
        let v = eigen.eigenvectors.column(i).into_owned();
        let phi = lt
            .solve_upper_triangular(&v)
            .ok_or(SystemError::SingularMass)?;
        shapes.set_column(col, &phi);
    }
    Ok(Modes {
        frequencies_hz,
        shapes,
    })
}
