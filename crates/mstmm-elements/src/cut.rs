//! The virtual cut relation (the MSTMM virtual-cutting analysis of a core with strap-on
//! boosters, Eq. 11).
//!
//! A loop is opened between a dummy body and a spring, at the spring's input end. The two new
//! boundaries are spring states `[Y, Q]`: on the spring side the spring's force `Q`, on the
//! body side the force `q` the spring exerts on the body. The displacement is shared and the
//! body-side force is the reaction of the spring-side one, `q = −Q`:
//! `Z_body = C·Z_spring` with `C = diag(1, −1)`.

/// The diagonal of the cut relation matrix `C = diag(1, −1)` in `Z_body = C·Z_spring`
/// (Eq. 11b), indexed like a spring state ([`state::Y`](crate::state::Y),
/// [`state::SPRING_Q`](crate::state::SPRING_Q)).
///
/// ```
/// use mstmm_elements::{state, CUT_C};
/// assert_eq!(CUT_C[state::Y], 1.0); // the displacement is shared
/// assert_eq!(CUT_C[state::SPRING_Q], -1.0); // the body feels the reaction of the spring force
/// ```
pub const CUT_C: [f64; 2] = [1.0, -1.0];
