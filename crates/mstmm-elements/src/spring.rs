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
    /// Translational spring from the beam point to ground: `Q⁺ = Q⁻ − K·Y`. With an `arm`
    /// `a` (the spring sits at a point of a rigid body mounted at the beam point, `a` along the
    /// beam's `+x` from the mount) it stretches by `Y + a·Θ`: `Q⁺ = Q⁻ − K·(Y + a·Θ)`,
    /// `M⁺ = M⁻ + a·K·(Y + a·Θ)`.
    GroundSpring {
        /// Stiffness `K`, N/m.
        stiffness: f64,
        /// Arm `a`, m (0: at the beam point itself).
        arm: f64,
    },
    /// Rotational spring from the beam point to ground: `M⁺ = M⁻ + k·Θ`.
    RotationalGroundSpring {
        /// Stiffness `k`, N·m/rad.
        stiffness: f64,
    },
    /// Lumped mass with rotary inertia: `Q⁺ = Q⁻ + m·ω²·Y`, `M⁺ = M⁻ − J·ω²·Θ`. With an
    /// `offset` `c` of its centre of mass from the beam point (a rigid body mounted there, `c`
    /// along the beam's `+x`, `J` about the centre of mass): `Q⁺ = Q⁻ + m·ω²·(Y + c·Θ)`,
    /// `M⁺ = M⁻ − m·c·ω²·Y − (J + m·c²)·ω²·Θ`.
    LumpedMass {
        /// Mass `m`, kg.
        mass: f64,
        /// Rotary inertia `J` about the centre of mass, kg·m².
        rotary_inertia: f64,
        /// Offset `c` of the centre of mass from the beam point, m (0: at the point).
        offset: f64,
    },
}

impl PointElement {
    /// A spring to ground. Errors if `K` is not finite and positive.
    pub fn ground_spring(stiffness: f64) -> Result<Self, ElementError> {
        Self::ground_spring_with_arm(stiffness, 0.0)
    }
    /// A spring to ground at the arm `a` of a rigid body mounted at the beam point. Errors if
    /// `K` is not finite and positive or `a` is not finite.
    pub fn ground_spring_with_arm(stiffness: f64, arm: f64) -> Result<Self, ElementError> {
        Ok(Self::GroundSpring {
            stiffness: positive("ground spring", "stiffness", stiffness)?,
            arm: crate::error::finite("ground spring", "arm", arm)?,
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
        Self::offset_mass(mass, rotary_inertia, 0.0)
    }
    /// The inertia of a rigid body mounted at the beam point: mass `m`, rotary inertia `J`
    /// about its centre of mass, centre of mass at `offset` `c` from the point (along `+x`).
    /// Errors if `m` or `J` is not finite and non-negative or `c` is not finite.
    pub fn offset_mass(mass: f64, rotary_inertia: f64, offset: f64) -> Result<Self, ElementError> {
        Ok(Self::LumpedMass {
            mass: non_negative("lumped mass", "mass", mass)?,
            rotary_inertia: non_negative("lumped mass", "rotary_inertia", rotary_inertia)?,
            offset: crate::error::finite("lumped mass", "offset", offset)?,
        })
    }

    /// The jumps along the axis, `[[ΔM/Y, ΔM/Θ], [ΔQ/Y, ΔQ/Θ]]`: `ΔM = n[0][0]·Y + n[0][1]·Θ`,
    /// `ΔQ = n[1][0]·Y + n[1][1]·Θ`. Entries that vanish for a zero arm or offset are exact
    /// zeros (not `−0`), so that those elements are bit for bit the plain ones.
    fn jumps<T: Scalar>(&self, omega_sq: T) -> [[T; 2]; 2] {
        let r = T::from_real;
        let z = T::zero();
        match *self {
            PointElement::GroundSpring { stiffness, arm } => {
                if arm == 0.0 {
                    [[z, z], [r(-stiffness), z]]
                } else {
                    let ka = stiffness * arm;
                    [[r(ka), r(ka * arm)], [r(-stiffness), r(-ka)]]
                }
            }
            PointElement::RotationalGroundSpring { stiffness } => [[z, r(stiffness)], [z, z]],
            PointElement::LumpedMass {
                mass,
                rotary_inertia,
                offset,
            } => {
                if offset == 0.0 {
                    [[z, -omega_sq * r(rotary_inertia)], [omega_sq * r(mass), z]]
                } else {
                    let mc = mass * offset;
                    [
                        [-omega_sq * r(mc), -omega_sq * r(rotary_inertia + mc * offset)],
                        [omega_sq * r(mass), omega_sq * r(mc)],
                    ]
                }
            }
        }
    }

    /// Transfer matrix in `direction`: along the axis `I + N`, against it the inverse `I − N`,
    /// where `N` holds the jumps of `M` (row 3) and `Q` (row 4) in the columns of `Y` and `Θ`
    /// (so `N² = 0`). The jump conditions follow from virtual work: `Q⁺ − Q⁻ = F` and
    /// `M⁺ − M⁻ = −C` for a point force `F` and couple `C` on the beam.
    pub fn transfer<T: Scalar>(&self, direction: Direction, omega_sq: T) -> Matrix4<T> {
        let n = self.jumps(omega_sq);
        let sign = T::from_real(direction.sign());
        let mut u = Matrix4::identity();
        u[(3, 0)] = n[1][0] * sign;
        u[(2, 1)] = n[0][1] * sign;
        if self.arm() != 0.0 {
            u[(2, 0)] = n[0][0] * sign;
            u[(3, 1)] = n[1][1] * sign;
        }
        u
    }

    /// The arm of a ground spring or the centre-of-mass offset of a mass (0 for the others):
    /// the lever that couples the element's `Y` and `Θ` terms.
    pub fn arm(&self) -> f64 {
        match *self {
            PointElement::GroundSpring { arm, .. } => arm,
            PointElement::LumpedMass { offset, .. } => offset,
            PointElement::RotationalGroundSpring { .. } => 0.0,
        }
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
