//! # mstmm-elements
//!
//! State-vector layouts and element transfer matrices of the transfer matrix method of linear
//! multibody systems (MSTMM), evaluated at one angular frequency `ω`.
//!
//! - [`BeamSegment`]: Euler–Bernoulli beam with constant axial force, `U = exp(A·l)` in closed
//!   form (the seed's Eq. 3, without the ill-conditioned `B(0)⁻¹`), and its reverse transfer;
//!   with [`BeamSegment::with_timoshenko`] a Timoshenko segment (shear stiffness `κGA`, rotary
//!   inertia `ρI`) by the same closed form of its invariants ([`BeamSegment::invariants`]).
//! - [`thrust_axial_forces`]: per-segment axial force from a thrust at the rear end (Eq. 6).
//!   The state's fourth entry is `Q = EI·Y'''` (the seed's) or `V = EI·Y''' − S·Y'`
//!   ([`ShearEntry`], [`to_v_state`]).
//! - [`TranslationalSpring`]: `U = [[1, −1/K], [0, 1]]` (Eq. 5); [`PointElement`]: spring and
//!   rotational spring to ground, lumped mass with rotary inertia — with the centre-of-mass
//!   offset of a rigid body mounted at the point, and a ground spring at a body point's arm;
//!   [`FollowerForce`]: a thrust along the beam's tangent (`V⁺ = V⁻ + T·Θ`).
//! - [`DummyBody`]: the massless junction with its transfer `U_{j,Ik}`, geometric `H_{j,Ik}` and
//!   supplementary `E_{j,Ik}` blocks; [`CUT_C`]: the relation `Z_body = C·Z_spring` across a
//!   virtual cut between a body and a spring (Eq. 11).
//!
//! States are `[Y, Θ, M, Q]` at a beam point and `[Y, Q]` at a spring end, in the global frame
//! of the beam, with `M = EI·Y''` and `Q = EI·Y'''` (positive-face convention). The sign
//! convention and every derivation are in `docs/theory.md`.
//!
//! ```
//! use mstmm_elements::{BeamSegment, DummyBody, Port, Side};
//!
//! // A pinned–pinned beam: its first natural frequency makes the entry of U that maps Θ(0)
//! // to Y(l) vanish when Y(0) = M(0) = 0.
//! let (l, ei, m) = (2.0, 1.0e4, 10.0);
//! let beam = BeamSegment::new(l, ei, m, 0.0)?;
//! let omega1 = (std::f64::consts::PI / l).powi(2) * (ei / m).sqrt();
//! let u = beam.transfer(omega1 * omega1);
//! // Y(l) = U[0][1]·Θ(0) + U[0][3]·Q(0) and M(l) = U[2][1]·Θ(0) + U[2][3]·Q(0) must have a
//! // non-trivial solution: the 2×2 determinant vanishes.
//! let det = u[(0, 1)] * u[(2, 3)] - u[(0, 3)] * u[(2, 1)];
//! assert!(det.abs() < 1e-10 * (u[(0, 1)] * u[(2, 3)]).abs());
//! // A Timoshenko segment very stiff in shear, without rotary inertia, is close to it.
//! let thick = beam.with_timoshenko(Some(1e6 * ei / (l * l)), 0.0)?;
//! let ut = thick.transfer(omega1 * omega1);
//! assert!((ut - u).norm() < 1e-4 * u.norm());
//! // The reverse transfer is the inverse.
//! let back = beam.reverse_transfer(omega1 * omega1) * u;
//! assert!((back - nalgebra::Matrix4::identity()).norm() < 1e-9);
//!
//! // A body on a beam with a spring attached: the beam runs through, the spring's force
//! // enters the shear.
//! let body = DummyBody::new(Port::Beam(Side::After), vec![Port::Beam(Side::Before), Port::Spring])?;
//! assert_eq!(body.transfer_block(1).get(3, 1), 1.0);
//! assert_eq!(body.geometric_equations().len(), 1); // Y of the spring = Y of the beam
//! # Ok::<(), mstmm_elements::ElementError>(())
//! ```

mod beam;
mod body;
mod cut;
mod error;
mod scalar;
mod spring;
pub mod state;
mod thrust;

pub use beam::{beam_transfer, system_matrix, to_v_state, BeamSegment, ShearEntry};
pub use body::{Block, DummyBody, GeometricEquation, Port, Side, SupplementaryEquation};
pub use cut::CUT_C;
pub use error::{compact, ElementError};
pub use scalar::Scalar;
pub use spring::{Damping, FollowerForce, PointElement, TranslationalSpring};
pub use state::{BeamState, Direction, SpringState};
pub use thrust::thrust_axial_forces;

/// Complex numbers, re-exported from nalgebra for complex-`ω²` evaluation.
pub use nalgebra::Complex;
