//! Springs and point elements: the translational spring between two beams (a 2-state element)
//! and the point elements that sit on one beam (4-state): a spring to ground, a rotational
//! spring to ground and a lumped mass with rotary inertia. Translational springs may carry
//! [`Damping`] (a loss factor, a viscous dashpot in parallel); a dashpot alone is a spring of
//! zero stiffness with damping.

use crate::error::{non_negative, positive, ElementError};
use crate::scalar::Scalar;
use crate::state::{Direction, SpringState};
use nalgebra::{Complex, Matrix2, Matrix4};

/// The damping of a translational spring, for the time dependence `e^{iωt}`: a loss factor
/// `η` (hysteretic, frequency independent: the stiffness becomes `K·(1 + iη·sgn Re ω)`) and a
/// viscous dashpot `c` in parallel (force `c·ẏ`, i.e. `iωc·y`). Together the dynamic
/// stiffness `K(ω) = K·(1 + iη·sgn Re ω) + iωc` (`docs/theory.md`, dampers).
///
/// `sgn Re ω` keeps the loss causal: `K(−ω̄) = conj K(ω)`, so the roots come in pairs `ω`,
/// `−ω̄` as for viscous damping (on the imaginary axis the sign is taken as `+`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Damping {
    /// Loss factor `η ≥ 0`.
    pub loss_factor: f64,
    /// Viscous coefficient `c ≥ 0`, N·s/m.
    pub coefficient: f64,
}

impl Damping {
    /// A loss factor `η` and a dashpot `c`. Errors if either is not finite and non-negative.
    pub fn new(loss_factor: f64, coefficient: f64) -> Result<Self, ElementError> {
        Ok(Self {
            loss_factor: non_negative("spring", "loss_factor", loss_factor)?,
            coefficient: non_negative("damper", "coefficient", coefficient)?,
        })
    }
    /// Whether there is no damping (`η = c = 0`).
    pub fn is_none(&self) -> bool {
        self.loss_factor == 0.0 && self.coefficient == 0.0
    }
    /// The dynamic stiffness `K(ω) = K·(1 + iη·sgn Re ω) + iωc` of a spring of stiffness `K`
    /// with this damping, at complex `ω`.
    pub fn dynamic_stiffness(&self, stiffness: f64, omega: Complex<f64>) -> Complex<f64> {
        let sign = if omega.re < 0.0 { -1.0 } else { 1.0 };
        Complex::new(stiffness, stiffness * self.loss_factor * sign) + Complex::new(0.0, self.coefficient) * omega
    }
}

/// A massless linear translational spring between two beam points (the seed's Fig. 5b), with
/// optional [`Damping`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TranslationalSpring {
    stiffness: f64,
    damping: Damping,
}

impl TranslationalSpring {
    /// A spring of `stiffness` `K` in N/m. `K = +∞` is a rigid link.
    ///
    /// # Errors
    /// [`ElementError`] if `K` is NaN or `K ≤ 0`.
    pub fn new(stiffness: f64) -> Result<Self, ElementError> {
        if stiffness == f64::INFINITY {
            return Ok(Self {
                stiffness,
                damping: Damping::default(),
            });
        }
        Ok(Self {
            stiffness: positive("spring", "stiffness", stiffness)?,
            damping: Damping::default(),
        })
    }
    /// The spring with `damping` in parallel. Errors if the spring is rigid (`K = +∞`: a rigid
    /// link cannot dissipate) and the damping is not none.
    pub fn with_damping(self, damping: Damping) -> Result<Self, ElementError> {
        if self.stiffness == f64::INFINITY && !damping.is_none() {
            return Err(ElementError::NonFinite {
                element: "spring",
                parameter: "stiffness (a damped spring)",
                value: self.stiffness,
            });
        }
        Ok(Self { damping, ..self })
    }
    /// A viscous dashpot alone: stiffness 0, coefficient `c` (N·s/m). Errors if `c` is not
    /// finite and positive.
    pub fn dashpot(coefficient: f64) -> Result<Self, ElementError> {
        Ok(Self {
            stiffness: 0.0,
            damping: Damping {
                loss_factor: 0.0,
                coefficient: positive("damper", "coefficient", coefficient)?,
            },
        })
    }
    /// Stiffness `K` in N/m (`0` for a dashpot alone).
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }
    /// The damping (none for an elastic spring).
    pub fn damping(&self) -> Damping {
        self.damping
    }
    /// Whether the spring dissipates (a loss factor or a dashpot).
    pub fn is_damped(&self) -> bool {
        !self.damping.is_none()
    }
    /// The dynamic stiffness `K(ω)` at complex `ω` ([`Damping::dynamic_stiffness`]).
    pub fn dynamic_stiffness(&self, omega: Complex<f64>) -> Complex<f64> {
        if self.is_damped() {
            self.damping.dynamic_stiffness(self.stiffness, omega)
        } else {
            Complex::new(self.stiffness, 0.0)
        }
    }
    /// `U = [[1, −1/K], [0, 1]]` (the seed's Eq. 5): `Y_O = Y_I − Q/K`, `Q_O = Q_I`. The
    /// elastic spring's; a damped one needs `ω` ([`transfer_at`](Self::transfer_at)).
    pub fn transfer<T: Scalar>(&self) -> Matrix2<T> {
        Matrix2::new(T::one(), T::from_real(-1.0 / self.stiffness), T::zero(), T::one())
    }
    /// `U = [[1, −1/K(ω)], [0, 1]]` with the dynamic stiffness at `ω` (Eq. 5 with `K(ω)`). In
    /// the real field only the elastic spring is exact (a damped one needs complex `ω`).
    pub fn transfer_at<T: Scalar>(&self, omega: T) -> Matrix2<T> {
        if !self.is_damped() {
            return self.transfer();
        }
        let k = self.dynamic_stiffness(omega.to_complex());
        Matrix2::new(T::one(), T::from_complex(-k.inv()), T::zero(), T::one())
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
    /// A translational spring to ground with [`Damping`] (or a dashpot alone, `K = 0`): the
    /// [`GroundSpring`](Self::GroundSpring) with `K` replaced by the dynamic stiffness
    /// `K(ω) = K·(1 + iη·sgn Re ω) + iωc`.
    DampedGroundSpring {
        /// Stiffness `K`, N/m (≥ 0).
        stiffness: f64,
        /// Its damping.
        damping: Damping,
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
    /// A spring to ground of stiffness `K ≥ 0` with `damping` at the arm `a` (an elastic one if
    /// the damping is none). Errors if `K` is not finite and non-negative, `a` not finite, or
    /// there is neither stiffness nor damping.
    pub fn damped_ground_spring(stiffness: f64, damping: Damping, arm: f64) -> Result<Self, ElementError> {
        if damping.is_none() {
            return Self::ground_spring_with_arm(stiffness, arm);
        }
        if damping.coefficient == 0.0 {
            positive("ground spring", "stiffness (with a loss factor)", stiffness)?;
        }
        Ok(Self::DampedGroundSpring {
            stiffness: non_negative("ground spring", "stiffness", stiffness)?,
            damping,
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
    fn jumps<T: Scalar>(&self, omega_sq: T, omega: T) -> [[T; 2]; 2] {
        let r = T::from_real;
        let z = T::zero();
        match *self {
            PointElement::DampedGroundSpring {
                stiffness,
                damping,
                arm,
            } => {
                let k = T::from_complex(damping.dynamic_stiffness(stiffness, omega.to_complex()));
                let a = r(arm);
                [[k * a, k * a * a], [-k, -(k * a)]]
            }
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
        self.transfer_at(direction, omega_sq, omega_sq.sqrt())
    }

    /// [`transfer`](Self::transfer) at `ω²` with `ω` given (its branch matters to a damped
    /// ground spring, whose `K(ω)` is linear in `ω`; the other elements ignore it). In the
    /// real field a damped spring keeps only the real part of `K(ω)`.
    pub fn transfer_at<T: Scalar>(&self, direction: Direction, omega_sq: T, omega: T) -> Matrix4<T> {
        let n = self.jumps(omega_sq, omega);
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

    /// Whether the element dissipates (a [`DampedGroundSpring`](Self::DampedGroundSpring)).
    pub fn is_damped(&self) -> bool {
        matches!(self, PointElement::DampedGroundSpring { .. })
    }

    /// The arm of a ground spring or the centre-of-mass offset of a mass (0 for the others):
    /// the lever that couples the element's `Y` and `Θ` terms.
    pub fn arm(&self) -> f64 {
        match *self {
            PointElement::GroundSpring { arm, .. } | PointElement::DampedGroundSpring { arm, .. } => arm,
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
