//! The Euler–Bernoulli beam segment under constant axial force: `U = exp(A·l)`.

use crate::error::{finite, non_negative, positive, ElementError};
use crate::scalar::Scalar;
use crate::state::{BeamState, Direction};
use nalgebra::Matrix4;

/// Which transverse force the fourth entry of a beam state `[Y, Θ, M, ·]` is.
///
/// Within a segment of constant axial force `S` the two are related by `V = Q − S·Θ`, so the
/// transfer matrix of the `V` state is `P(S)·U_Q·P(S)⁻¹` with `P(S)` the identity except
/// `P[3][1] = −S` (`docs/theory.md`, Sect. 6). What differs is what is *continuous* where two
/// elements meet: chaining `Q`-state segments keeps `Q` continuous, chaining `V`-state
/// segments keeps `V` continuous (`P(S_k)⁻¹·P(S_{k−1})` at each interface).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ShearEntry {
    /// `Q = EI·Y'''` (the seed's Eq. 2 state): continuous across segment interfaces, so a step
    /// `ΔS` of the axial force acts as a follower point force `ΔS·Θ` there.
    #[default]
    Q,
    /// `V = EI·Y''' − S·Y'`, the transverse component of the section force in the deformed
    /// configuration: continuous across segment interfaces (the axial forces are dead loads).
    V,
}

impl ShearEntry {
    /// `"Q"` or `"V"`.
    pub fn name(self) -> &'static str {
        match self {
            ShearEntry::Q => "Q",
            ShearEntry::V => "V",
        }
    }
}

/// A beam segment with constant properties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamSegment {
    length: f64,
    ei: f64,
    mass_per_length: f64,
    axial_force: f64,
    shear: ShearEntry,
}

impl BeamSegment {
    /// A segment of `length` (m), bending stiffness `ei` (N·m²), `mass_per_length` (kg/m) and
    /// constant `axial_force` `S` (N, tension positive).
    ///
    /// # Errors
    /// [`ElementError`] naming the parameter if a value is non-finite, `length ≤ 0`, `EI ≤ 0`
    /// or `mass_per_length < 0`.
    pub fn new(length: f64, ei: f64, mass_per_length: f64, axial_force: f64) -> Result<Self, ElementError> {
        const E: &str = "beam segment";
        Ok(Self {
            length: positive(E, "length", length)?,
            ei: positive(E, "EI", ei)?,
            mass_per_length: non_negative(E, "mass_per_length", mass_per_length)?,
            axial_force: finite(E, "axial_force", axial_force)?,
            shear: ShearEntry::Q,
        })
    }

    /// The same segment with its state's fourth entry `shear` (`Q` by default): every transfer
    /// matrix and the system matrix of the segment then act on `[Y, Θ, M, shear]`.
    pub fn with_shear_entry(&self, shear: ShearEntry) -> Self {
        Self { shear, ..*self }
    }

    /// The fourth entry of the state this segment's matrices act on.
    pub fn shear_entry(&self) -> ShearEntry {
        self.shear
    }

    /// Length `l` in m.
    pub fn length(&self) -> f64 {
        self.length
    }
    /// Bending stiffness `EI` in N·m².
    pub fn ei(&self) -> f64 {
        self.ei
    }
    /// Mass per unit length `m̄` in kg/m.
    pub fn mass_per_length(&self) -> f64 {
        self.mass_per_length
    }
    /// Axial force `S` in N, tension positive.
    pub fn axial_force(&self) -> f64 {
        self.axial_force
    }
    /// The same segment with another length (used where an attachment point splits it; both
    /// pieces keep the segment's axial force).
    pub fn with_length(&self, length: f64) -> Result<Self, ElementError> {
        Ok(Self::new(length, self.ei, self.mass_per_length, self.axial_force)?.with_shear_entry(self.shear))
    }
    /// The same segment with another axial force.
    pub fn with_axial_force(&self, axial_force: f64) -> Result<Self, ElementError> {
        Ok(Self::new(self.length, self.ei, self.mass_per_length, axial_force)?.with_shear_entry(self.shear))
    }

    /// The system matrix `A` of `Z' = A·Z` at `ω²` (THEORY-NOTES): in the `Q` state
    /// `A = [[0,1,0,0],[0,0,1/EI,0],[0,0,0,1],[m̄ω²,0,S/EI,0]]`, in the `V` state
    /// `P·A·P⁻¹ = [[0,1,0,0],[0,0,1/EI,0],[0,S,0,1],[m̄ω²,0,0,0]]` (`M' = V + S·Θ`, `V' = m̄ω²Y`).
    pub fn system_matrix<T: Scalar>(&self, omega_sq: T) -> Matrix4<T> {
        let mut a = system_matrix(self.ei, self.mass_per_length, self.axial_force, omega_sq);
        if self.shear == ShearEntry::V {
            // P·A·P⁻¹ written out (exactly; `to_v_state` would leave S/EI − S·(1/EI) there).
            a[(3, 2)] = T::zero();
            a[(2, 1)] = T::from_real(self.axial_force);
        }
        a
    }

    /// Transfer matrix from the segment's start to its end, `U = exp(A·l)` (the seed's Eq. 3).
    pub fn transfer<T: Scalar>(&self, omega_sq: T) -> Matrix4<T> {
        self.transfer_over(self.length, omega_sq)
    }

    /// Transfer matrix against the beam axis (end to start), `U(−l) = U(l)⁻¹`.
    pub fn reverse_transfer<T: Scalar>(&self, omega_sq: T) -> Matrix4<T> {
        self.transfer_over(-self.length, omega_sq)
    }

    /// Transfer matrix in `direction`.
    pub fn transfer_in<T: Scalar>(&self, direction: Direction, omega_sq: T) -> Matrix4<T> {
        self.transfer_over(direction.sign() * self.length, omega_sq)
    }

    /// Transfer matrix over a signed distance `dx` inside the segment (any `dx`, also
    /// negative or zero): `exp(A·dx)`. Used to sample mode shapes.
    pub fn transfer_over<T: Scalar>(&self, dx: f64, omega_sq: T) -> Matrix4<T> {
        let u = beam_transfer(self.ei, self.mass_per_length, self.axial_force, dx, omega_sq);
        match self.shear {
            ShearEntry::Q => u,
            ShearEntry::V => to_v_state(u, self.axial_force),
        }
    }

    /// Applies [`transfer`](Self::transfer) to a beam state at real `ω`.
    pub fn transfer_state(&self, omega: f64, state: &BeamState) -> BeamState {
        BeamState(self.transfer(omega * omega) * state.0)
    }
}

/// `P(S)·X·P(S)⁻¹` with `P(S)` the identity except `P[3][1] = −S`: a matrix `X` acting on
/// the `Q` state `[Y, Θ, M, Q]` (a transfer matrix or the system matrix of a segment with
/// axial force `S`) turned into the same map on the `V` state `[Y, Θ, M, V]`, `V = Q − S·Θ`.
///
/// Two exact row/column operations: column `Θ` gains `S`·column `Q` (`X·P⁻¹`), then row `V`
/// loses `S`·row `Θ` (`P·…`). No inverse is formed and the closed form of `X` is kept.
pub fn to_v_state<T: Scalar>(x: Matrix4<T>, axial_force: f64) -> Matrix4<T> {
    if axial_force == 0.0 {
        return x;
    }
    let s = T::from_real(axial_force);
    let mut y = x;
    for i in 0..4 {
        y[(i, 1)] += s * x[(i, 3)];
    }
    for j in 0..4 {
        let t = y[(1, j)];
        y[(3, j)] -= s * t;
    }
    y
}

/// `A` of `Z' = A·Z` for a segment with `EI`, `m̄`, `S` at `ω²`.
pub fn system_matrix<T: Scalar>(ei: f64, mass_per_length: f64, axial_force: f64, omega_sq: T) -> Matrix4<T> {
    let z = T::zero();
    let o = T::one();
    let r = T::from_real;
    Matrix4::new(
        z,
        o,
        z,
        z, //
        z,
        z,
        r(1.0 / ei),
        z, //
        z,
        z,
        z,
        o, //
        omega_sq * r(mass_per_length),
        z,
        r(axial_force / ei),
        z,
    )
}

/// 4-point Gauss–Legendre rule on `[0, 1]`: `(node, weight)`.
const GAUSS_LEGENDRE_4: [(f64, f64); 4] = [
    (0.069_431_844_202_973_71, 0.173_927_422_568_726_9),
    (0.330_009_478_207_571_87, 0.326_072_577_431_273_07),
    (0.669_990_521_792_428_1, 0.326_072_577_431_273_07),
    (0.930_568_155_797_026_3, 0.173_927_422_568_726_9),
];

/// Closed form of `exp(A·dx)` for a segment with `EI`, `m̄`, `S` at `ω²` (any sign of `dx`).
///
/// Cayley–Hamilton: `A⁴ = s·A² + k⁴·I` with `s = S/EI`, `k⁴ = m̄ω²/EI`, so
/// `exp(A·l) = c₀I + c₁A + c₂A² + c₃A³`, where, with `μ₁,₂` the roots of `μ² − sμ − k⁴ = 0`
/// (`μ₁ = β₁²`, `μ₂ = −β₂²` in the seed's notation, per metre squared) and the entire
/// functions `C(μ) = cosh(√μ·l)`, `S(μ) = sinh(√μ·l)/√μ`:
/// `c₂ = C[μ₁,μ₂]`, `c₃ = S[μ₁,μ₂]` (divided differences), `c₀ = C(μ₂) − μ₂c₂`,
/// `c₁ = S(μ₂) − μ₂c₃`. The small root is formed as `−k⁴/μ₁` (no cancellation), the divided
/// differences use `C − 1` and `S/l − 1` (which have opposite signs at the two real roots, so
/// the difference never cancels), a power series takes over when both `|μ|·l² ≤ 1`, and close
/// roots (possible only for complex or negative `ω²`) use a Gauss–Legendre integral of the
/// derivative, `f[wa, wb] = ∫₀¹ f'(wb + t·(wa − wb)) dt`. The
/// result is accurate at `ω = 0`, `S = 0`, either sign of `S` and large `β·l`, and no inverse of
/// the seed's `B(0)` is formed.
///
/// For real scalars `ω²` must be `≥ 0`.
pub fn beam_transfer<T: Scalar>(ei: f64, mass_per_length: f64, axial_force: f64, dx: f64, omega_sq: T) -> Matrix4<T> {
    let r = T::from_real;
    let s = axial_force / ei;
    let k4 = omega_sq * r(mass_per_length / ei);
    let sqrt_d = (r(s * s) + k4 * r(4.0)).sqrt();
    // μa: the root of larger modulus, (s ± √D)/2 with the sign that adds magnitudes.
    let sigma = if s * sqrt_d.real() >= 0.0 { 1.0 } else { -1.0 };
    let mu_a = (r(s) + sqrt_d * r(sigma)) * r(0.5);
    let mu_b = if mu_a.modulus() == 0.0 { T::zero() } else { -k4 / mu_a };
    let l2 = dx * dx;
    let (wa, wb) = (mu_a * r(l2), mu_b * r(l2));
    let wmax = wa.modulus().max(wb.modulus());
    // Divided differences with respect to w = μ l² of C(w) = cosh √w and Sh(w) = sinh √w / √w.
    let (dc, ds) = if wmax <= 1.0 {
        // Σ_{n≥1} h_{n−1} / (2n)!, h the complete homogeneous sums of (wa, wb).
        let mut h = T::one();
        let mut wb_pow = T::one();
        let (mut fact_c, mut fact_s) = (1.0, 1.0);
        let (mut dc, mut ds) = (T::zero(), T::zero());
        for n in 1..=18usize {
            fact_c *= ((2 * n - 1) * (2 * n)) as f64;
            fact_s *= ((2 * n) * (2 * n + 1)) as f64;
            dc += h * r(1.0 / fact_c);
            ds += h * r(1.0 / fact_s);
            wb_pow *= wb;
            h = wa * h + wb_pow;
        }
        (dc, ds)
    } else if (wa - wb).modulus() < 0.1 * wmax.sqrt() {
        // Close or coalescing roots (only for complex or negative ω²; real roots of opposite
        // sign are never this close): the difference quotient would cancel, so integrate the
        // derivative, f[wa, wb] = ∫₀¹ f'(wb + t·(wa − wb)) dt, by 4-point Gauss–Legendre with
        // C' = Sh/2 and Sh' = (C − Sh)/(2w). Each derivative in w scales like 1/(2√w), so the
        // rule's error is ~0.05⁸/1.8·10⁹ and the quotient's cancellation beyond the threshold
        // is ~2u/0.1.
        let dw = wa - wb;
        let (mut dc, mut ds) = (T::zero(), T::zero());
        for (t, weight) in GAUSS_LEGENDRE_4 {
            let w = wb + dw * r(t);
            let (cm1, sm1) = (T::cosh_sqrt_m1(w), T::shc_sqrt_m1(w));
            dc += (sm1 + T::one()) * r(0.5 * weight);
            ds += (cm1 - sm1) / (w * r(2.0)) * r(weight);
        }
        (dc, ds)
    } else {
        let dw = wa - wb;
        (
            (T::cosh_sqrt_m1(wa) - T::cosh_sqrt_m1(wb)) / dw,
            (T::shc_sqrt_m1(wa) - T::shc_sqrt_m1(wb)) / dw,
        )
    };
    let c2 = dc * r(l2);
    let c3 = ds * r(l2 * dx);
    let c0 = T::one() + T::cosh_sqrt_m1(wb) - wb * dc;
    let c1 = (T::one() + T::shc_sqrt_m1(wb) - wb * ds) * r(dx);
    let a = system_matrix(ei, mass_per_length, axial_force, omega_sq);
    let a2 = a * a;
    let a3 = a2 * a;
    Matrix4::identity() * c0 + a * c1 + a2 * c2 + a3 * c3
}
