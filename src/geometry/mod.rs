//! Involute gear geometry with profile shift, rack-generated fillets and tooth modifications:
//! spur pairs, helical and herringbone pairs (computed in their transverse section, see
//! [`helix`]) and internal gears (rings).
//!
//! Symbols (SI): module `m` (m), pressure angle `alpha` (rad), tooth counts `z1, z2`, shift
//! coefficients `x1, x2` (dimensionless, the shift is `x m`), addendum coefficient `h_a*`,
//! clearance coefficient `c*`.
//!
//! * `inv a = tan a - a`; the operating pressure angle solves
//!   `inv a_w = inv a + 2 tan a (x1 + x2) / (z1 + z2)`.
//! * Centre distance `a_w = a cos a / cos a_w` with `a = m (z1 + z2) / 2`; centre-distance
//!   modification `y = (a_w - a) / m`; tip shortening `k = (x1 + x2) - y`.
//! * Radii: reference `r = m z / 2`, base `r_b = r cos a`, tip `r_a = r + m (h_a* + x - k)`
//!   (`k` only with [`PairSpec::tip_shortening`], default off as in the mesh-stiffness papers),
//!   root `r_f = r - m (h_a* + c* - x)`.
//! * Base pitch `p_b = pi m cos a`; transverse contact ratio
//!   `e_a = [sqrt(r_a1^2 - r_b1^2) + sqrt(r_a2^2 - r_b2^2) - a_w sin a_w] / p_b`.
//!
//! The tooth below the involute is the fillet cut by the rounded tip of the generating rack
//! (see [`profile`]); the contact point moves linearly in roll distance along the line of action.

pub mod deviations;
mod error;
pub mod examples;
pub mod helix;
mod internal;
mod involute;
pub mod iso1328;
pub mod modification;
mod pair;
pub mod planetary;
pub mod profile;
mod spec;
mod validation;

pub use crate::units::{deg_from_rad, rad_from_deg};
pub use error::{GeometryError, Warning};
pub use helix::{Hand, Helix, HelixGeometry, HelixSpec, Herringbone, TransverseAngles};
pub use internal::InternalClearance;
pub use involute::{involute, involute_inverse};
pub use modification::{Fault, FaultKind, LeadCrowning, LeadEnds, Member, Relief};
pub use pair::{GearGeometry, PairGeometry, nominal_contact_ratio};
pub use profile::{RootModel, ToothProfile};
pub use spec::{GearSpec, Material, PairSpec};
