//! Default tolerances of the test suite, in one place. A looser one says why on its line.

/// Floating-point identities evaluated in a few operations (relative or absolute in rad).
pub const EXACT: f64 = 1e-12;

/// Closed-form lengths computed by the code and by hand in double precision (m): 1 nm.
pub const GEOMETRY_M: f64 = 1e-9;

/// Relative agreement of two evaluations of the same closed form.
pub const RELATIVE: f64 = 1e-12;
