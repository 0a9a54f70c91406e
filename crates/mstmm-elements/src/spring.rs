//! Springs and point elements: the translational spring between two beams (a 2-state element)
//! and the point elements that sit on one beam (4-state): a spring to ground, a rotational
//! spring to ground and a lumped mass with rotary inertia.

use crate::error::{non_negative, positive, ElementError};
use crate::scalar::Scalar;
use crate::state::{Direction, SpringState};
use nalgebra::{Matrix2, Matrix4};

/// A massless linear translational spring between two beam points (the seed's Fig. 5b).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TranslationalSpring {
    stiffness: f64,
}

impl TranslationalSpring {
    /// A spring of `stiffness` `K` in N/m. `K = +∞` is a rigid link.
    ///
    /// # Errors
    /// [`ElementError`] if `K` is NaN or `K ≤ 0`.
    pub fn new(stiffness: f64) -> Result<Self, ElementError> {
        if stiffness == f64::INFINITY {
            return Ok(Self { stiffness });
        }
        Ok(Self {
            stiffness: positive("spring", "stiffness", stiffness)?,
        })
    }
    /// Stiffness `K` in N/m.
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }
    /// `U = [[1, −1/K], [0, 1]]` (the seed's Eq. 5): `Y_O = Y_I − Q/K`, `Q_O = Q_I`.
    pub fn transfer<T: Scalar>(&self) -> Matrix2<T> {
        Matrix2::new(T::one(), T::from_real(-1.0 / self.stiffness), T::zero(), T::one())
    }
    /// Applies [`transfer`](Self::transfer) to a spring state.
    pub fn transfer_state(&self, state: &SpringState) -> SpringState {
        SpringState(self.transfer::<f64>() * state.0)
    }
}

/// An element of zero length on one beam; its transfer matrix maps the section state just
/// before it (in the transfer direction) to the one just after.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PointElement {
    /// Translational spring from the beam point to ground: `Q⁺ = Q⁻ − K·Y`.
    GroundSpring {
        /// Stiffness `K`, N/m.
        stiffness: f64,
    },
    /// Rotational spring from the beam point to ground: `M⁺ = M⁻ + k·Θ`.
    RotationalGroundSpring {
        /// Stiffness `k`, N·m/rad.
        stiffness: f64,
    },
    /// Lumped mass with rotary inertia: `Q⁺ = Q⁻ + m·ω²·Y`, `M⁺ = M⁻ − J·ω²·Θ`.
    LumpedMass {
        /// Mass `m`, kg.
        mass: f64,
        /// Rotary inertia `J`, kg·m².
        rotary_inertia: f64,
    },
}

impl PointElement {
    /// A spring to ground. Errors if `K` is not finite and positive.
    pub fn ground_spring(stiffness: f64) -> Result<Self, ElementError> {
        Ok(Self::GroundSpring {
            stiffness: positive("ground spring", "stiffness", stiffness)?,
        })
    }
    /// A rotational spring to ground. Errors if `k` is not finite and positive.
    pub fn rotational_ground_spring(stiffness: f64) -> Result<Self, ElementError> {
        Ok(Self::RotationalGroundSpring {
            stiffness: positive("rotational spring", "stiffness", stiffness)?,
        })
    }
    /// A lumped mass. Errors if `m` or `J` is not finite and non-negative.
    pub fn lumped_mass(mass: f64, rotary_inertia: f64) -> Result<Self, ElementError> {
        Ok(Self::LumpedMass {
            mass: non_negative("lumped mass", "mass", mass)?,
            rotary_inertia: non_negative("lumped mass", "rotary_inertia", rotary_inertia)?,
        })
    }

    /// `(f, c)` with the jumps along the axis `ΔQ = f·Y`, `ΔM = c·Θ`.
    fn jumps<T: Scalar>(&self, omega_sq: T) -> (T, T) {
        let r = T::from_real;
        match *self {
            PointElement::GroundSpring { stiffness } => (r(-stiffness), T::zero()),
            PointElement::RotationalGroundSpring { stiffness } => (T::zero(), r(stiffness)),
            PointElement::LumpedMass { mass, rotary_inertia } => (omega_sq * r(mass), -omega_sq * r(rotary_inertia)),
        }
    }

    /// Transfer matrix in `direction`: along the axis `I + f·e₄e₁ᵀ + c·e₃e₂ᵀ`, against it the
    /// inverse `I − f·e₄e₁ᵀ − c·e₃e₂ᵀ`. The jump conditions follow from virtual work:
    /// `Q⁺ − Q⁻ = F` and `M⁺ − M⁻ = −C` for a point force `F` and couple `C` on the beam.
    pub fn transfer<T: Scalar>(&self, direction: Direction, omega_sq: T) -> Matrix4<T> {
        let (f, c) = self.jumps(omega_sq);
        let sign = T::from_real(direction.sign());
        let mut u = Matrix4::identity();
        u[(3, 0)] = f * sign;
        u[(2, 1)] = c * sign;
        u
    }
}

/// A follower point force: the thrust `T` (N, compressive, pushing towards `+x`) applied at a
/// beam point along the beam's tangent there (an engine fixed to the structure).
///
/// Its transverse component `T·Θ` is a point force on the beam, so in the `V` state
/// (`docs/theory.md`, Sect. 6) `V⁺ = V⁻ + T·Θ`: along the axis the transfer matrix is
/// `I + T·e₄e₂ᵀ`, against it the inverse `I − T·e₄e₂ᵀ`. At a free start with `V = 0` before
/// it this gives `V(0⁺) = T·Θ(0)`, i.e. `EI·Y'''(0) = 0` where the axial force is `−T`: the
/// end condition of a follower-loaded free end (Beck, Beal).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FollowerForce {
    thrust: f64,
}

impl FollowerForce {
    /// A follower force of `thrust` `T` (N, compressive positive). Errors if `T` is not finite.
    pub fn new(thrust: f64) -> Result<Self, ElementError> {
        Ok(Self {
            thrust: crate::error::finite("follower force", "thrust", thrust)?,
        })
    }
    /// The thrust `T`, N.
    pub fn thrust(&self) -> f64 {
        self.thrust
    }
    /// Transfer matrix in `direction` on the `V` state: `I ± T·e₄e₂ᵀ`.
    pub fn transfer<T: Scalar>(&self, direction: Direction) -> Matrix4<T> {
        let mut u = Matrix4::identity();
        u[(3, 1)] = T::from_real(self.thrust * direction.sign());
        u
    }
}
