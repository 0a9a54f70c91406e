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

/// A beam segment with constant properties: Euler–Bernoulli by default, Timoshenko (shear
/// deformation and rotary inertia, `docs/theory.md` Sect. 2.7) with
/// [`with_timoshenko`](Self::with_timoshenko).
///
/// In a Timoshenko segment the second state entry is the rotation `ψ` of the cross-section
/// (`M = EI·ψ'`), which differs from the slope `Y'` by the shear angle; in an Euler–Bernoulli
/// one `ψ = Θ = Y'`. Every junction, boundary condition and point element acts on that entry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamSegment {
    length: f64,
    ei: f64,
    mass_per_length: f64,
    axial_force: f64,
    shear: ShearEntry,
    /// `κGA` (N); `+∞` for no shear deformation.
    shear_stiffness: f64,
    /// `ρI` (kg·m), the rotary inertia per unit length; 0 for none.
    rotary_inertia: f64,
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
            shear_stiffness: f64::INFINITY,
            rotary_inertia: 0.0,
        })
    }

    /// The same segment as a Timoshenko beam: with the shear stiffness `κGA` (N; `None` for
    /// none, i.e. infinite) and the rotary inertia per unit length `ρI` (kg·m; 0 for none).
    /// `None` and 0 give back the Euler–Bernoulli segment exactly.
    ///
    /// # Errors
    /// [`ElementError`] naming the parameter if `κGA` is not finite and positive or `ρI` not
    /// finite and non-negative, and [`ElementError::ShearBuckling`] if the segment's
    /// compression reaches `κGA` (`κGA + S ≤ 0`).
    pub fn with_timoshenko(&self, shear_stiffness: Option<f64>, rotary_inertia: f64) -> Result<Self, ElementError> {
        const E: &str = "beam segment";
        let g = match shear_stiffness {
            Some(g) => positive(E, "shear_stiffness", g)?,
            None => f64::INFINITY,
        };
        Self {
            shear_stiffness: g,
            rotary_inertia: non_negative(E, "rotary_inertia", rotary_inertia)?,
            ..*self
        }
        .checked()
    }

    /// `self` if its shear stiffness exceeds its compression.
    fn checked(self) -> Result<Self, ElementError> {
        if self.shear_stiffness.is_finite() && self.shear_stiffness + self.axial_force <= 0.0 {
            return Err(ElementError::ShearBuckling {
                shear_stiffness: self.shear_stiffness,
                axial_force: self.axial_force,
            });
        }
        Ok(self)
    }

    /// The shear stiffness `κGA` (N), `None` where the segment does not deform in shear.
    pub fn shear_stiffness(&self) -> Option<f64> {
        self.shear_stiffness.is_finite().then_some(self.shear_stiffness)
    }

    /// The rotary inertia per unit length `ρI` (kg·m), 0 where not modelled.
    pub fn rotary_inertia(&self) -> f64 {
        self.rotary_inertia
    }

    /// Whether the segment is an Euler–Bernoulli beam (no shear deformation, no rotary
    /// inertia).
    pub fn is_euler_bernoulli(&self) -> bool {
        self.shear_stiffness == f64::INFINITY && self.rotary_inertia == 0.0
    }

    /// `(g/d, 1/d)` with `g = κGA`, `d = κGA + S`: `(1, 0)` without shear deformation.
    fn shear_factors(&self) -> (f64, f64) {
        if self.shear_stiffness.is_finite() {
            let inv_d = 1.0 / (self.shear_stiffness + self.axial_force);
            (self.shear_stiffness * inv_d, inv_d)
        } else {
            (1.0, 0.0)
        }
    }

    /// The invariants `(s, k⁴)` of the system matrix at `ω²`: `A⁴ = s·A² + k⁴·I`.
    ///
    /// Euler–Bernoulli: `s = S/EI`, `k⁴ = m̄ω²/EI`. Timoshenko (`docs/theory.md`, Sect. 2.7), with
    /// `g = κGA`, `d = g + S`, `J = ρI`: `s = S·g/(d·EI) − Jω²/EI − m̄ω²/d`,
    /// `k⁴ = m̄ω²·(g − Jω²)/(d·EI)`.
    pub fn invariants<T: Scalar>(&self, omega_sq: T) -> (T, T) {
        let r = T::from_real;
        if self.is_euler_bernoulli() {
            return (
                r(self.axial_force / self.ei),
                omega_sq * r(self.mass_per_length / self.ei),
            );
        }
        let (gd, inv_d) = self.shear_factors();
        let (ei, j, m) = (self.ei, self.rotary_inertia, self.mass_per_length);
        let s = r(self.axial_force * gd / ei) - omega_sq * r(j / ei + m * inv_d);
        // m̄ω²(g − Jω²)/(d·EI) = m̄ω²·(g/d − J·ω²/d)/EI.
        let k4 = omega_sq * r(m / ei) * (r(gd) - omega_sq * r(j * inv_d));
        (s, k4)
    }

    /// The shear angle `γ = Y' − ψ` of a state `z` of this segment (in its own state, `Q` or
    /// `V`): `γ = −Q/(κGA + S)` with `Q = V + S·ψ`; 0 without shear deformation.
    pub fn shear_angle<T: Scalar>(&self, z: &nalgebra::Vector4<T>) -> T {
        let (_, inv_d) = self.shear_factors();
        if inv_d == 0.0 {
            return T::zero();
        }
        let q = match self.shear {
            ShearEntry::Q => z[3],
            ShearEntry::V => z[3] + z[1] * T::from_real(self.axial_force),
        };
        -q * T::from_real(inv_d)
    }

    /// The slope `Y' = ψ + γ` of a state `z` of this segment ([`shear_angle`](Self::shear_angle)).
    pub fn slope<T: Scalar>(&self, z: &nalgebra::Vector4<T>) -> T {
        z[1] + self.shear_angle(z)
    }

    /// A wavenumber (1/m) bounding how fast the segment's states vary at `ω`: the largest
    /// `|√μ|` of its free waves, and at least `√(|S|/EI)`. For an Euler–Bernoulli segment
    /// `max((m̄ω²/EI)^¼, √(|S|/EI))`, the quadrature's and the sampling's step.
    pub fn wavenumber(&self, omega: f64) -> f64 {
        let axial = (self.axial_force.abs() / self.ei).sqrt();
        if self.is_euler_bernoulli() {
            return (self.mass_per_length * omega * omega / self.ei)
                .sqrt()
                .sqrt()
                .max(axial);
        }
        self.wave_roots(omega)
            .iter()
            .map(|mu| mu.norm().sqrt())
            .fold(axial, f64::max)
    }

    /// The two roots `μ` of `μ² − s·μ − k⁴ = 0` at real `ω` (per m², complex where they are):
    /// each root gives the wavenumbers `±√μ` of the segment's free waves.
    pub fn wave_roots(&self, omega: f64) -> [crate::Complex<f64>; 2] {
        let (s, k4) = self.invariants(omega * omega);
        let d = crate::Complex::new(s * s + 4.0 * k4, 0.0).sqrt();
        let s = crate::Complex::new(s, 0.0);
        [(s + d) * 0.5, (s - d) * 0.5]
    }

    /// The growth rate of the segment's transfer matrix at `ω`: the largest real part of its
    /// wavenumbers `√μ` (1/m; `β₁` of the seed's notation for an Euler–Bernoulli beam).
    pub fn growth_rate(&self, omega: f64) -> f64 {
        self.wave_roots(omega).iter().map(|mu| mu.sqrt().re).fold(0.0, f64::max)
    }

    /// A bound of the growth rate (1/m) at every complex `ω²` of modulus `omega_abs²`:
    /// `√|μ|max` with `|μ| ≤ (|s| + √(|s|² + 4|k⁴|))/2` and `|s|`, `|k⁴|` bounded termwise
    /// ([`invariants`](Self::invariants)). Shear deformation and rotary inertia make `s`
    /// grow like `ω²` where `ω²` is negative or complex, so the growth there far exceeds the
    /// one at real `ω`.
    pub fn growth_bound(&self, omega_abs: f64) -> f64 {
        let r = omega_abs * omega_abs;
        let (gd, inv_d) = self.shear_factors();
        let (ei, j, m) = (self.ei, self.rotary_inertia, self.mass_per_length);
        let s = (self.axial_force * gd / ei).abs() + r * (j / ei + m * inv_d);
        let k4 = r * (m / ei) * (gd + r * j * inv_d);
        (0.5 * (s + (s * s + 4.0 * k4).sqrt())).sqrt()
    }

    /// The sum of the oscillatory wavenumbers at `ω` (1/m): `Σ |Im √μ|` over both roots. Over a
    /// length `l` it counts about `l·this/π` roots below `ω` (Weyl); for an Euler–Bernoulli beam
    /// it is `β₂ ≈ (m̄ω²/EI)^¼`.
    pub fn oscillation_rate(&self, omega: f64) -> f64 {
        self.wave_roots(omega).iter().map(|mu| mu.sqrt().im.abs()).sum()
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
        Ok(Self {
            length: Self::new(length, self.ei, self.mass_per_length, self.axial_force)?.length,
            ..*self
        })
    }
    /// The same segment with another axial force.
    ///
    /// # Errors
    /// [`ElementError`] if the force is not finite or (Timoshenko) reaches the shear stiffness.
    pub fn with_axial_force(&self, axial_force: f64) -> Result<Self, ElementError> {
        Self {
            axial_force: Self::new(self.length, self.ei, self.mass_per_length, axial_force)?.axial_force,
            ..*self
        }
        .checked()
    }

    /// The system matrix `A` of `Z' = A·Z` at `ω²` (THEORY-NOTES): in the `Q` state
    /// `A = [[0,1,0,0],[0,0,1/EI,0],[0,0,0,1],[m̄ω²,0,S/EI,0]]`, in the `V` state
    /// `P·A·P⁻¹ = [[0,1,0,0],[0,0,1/EI,0],[0,S,0,1],[m̄ω²,0,0,0]]` (`M' = V + S·Θ`, `V' = m̄ω²Y`).
    ///
    /// A Timoshenko segment (Sect. 2.7, `g = κGA`, `d = g + S`, `J = ρI`) has in the `Q` state
    /// `Y' = ψ − Q/d`, `M' = (g/d)·Q − Jω²·ψ`; in the `V` state `Y' = (g/d)·ψ − V/d`,
    /// `M' = (g/d)·V + (S·g/d − Jω²)·ψ`.
    pub fn system_matrix<T: Scalar>(&self, omega_sq: T) -> Matrix4<T> {
        let mut a = system_matrix(self.ei, self.mass_per_length, self.axial_force, omega_sq);
        let r = T::from_real;
        let timoshenko = !self.is_euler_bernoulli();
        let (gd, inv_d) = self.shear_factors();
        if timoshenko {
            a[(0, 3)] = r(-inv_d);
            a[(2, 3)] = r(gd);
            a[(2, 1)] = -omega_sq * r(self.rotary_inertia);
        }
        if self.shear == ShearEntry::V {
            // P·A·P⁻¹ written out (exactly; `to_v_state` would leave S/EI − S·(1/EI) there).
            a[(3, 2)] = T::zero();
            if timoshenko {
                a[(0, 1)] = r(gd);
                a[(2, 1)] = r(self.axial_force * gd) - omega_sq * r(self.rotary_inertia);
            } else {
                a[(2, 1)] = r(self.axial_force);
            }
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
        let u = if self.is_euler_bernoulli() {
            beam_transfer(self.ei, self.mass_per_length, self.axial_force, dx, omega_sq)
        } else {
            let (s, k4) = self.invariants(omega_sq);
            let a = self.with_shear_entry(ShearEntry::Q).system_matrix(omega_sq);
            exp_by_invariants(a, s, k4, dx)
        };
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
    let a = system_matrix(ei, mass_per_length, axial_force, omega_sq);
    exp_by_invariants(a, r(axial_force / ei), omega_sq * r(mass_per_length / ei), dx)
}

/// `exp(A·dx)` of a system matrix `A` with `A⁴ = s·A² + k⁴·I` (an Euler–Bernoulli or a
/// Timoshenko segment, [`BeamSegment::invariants`]), by the closed form of [`beam_transfer`].
///
/// A real `A` whose roots `μ` are complex (a Timoshenko segment under compression) is
/// evaluated in complex arithmetic; the result is real up to rounding and its real part is
/// returned.
fn exp_by_invariants<T: Scalar>(a: Matrix4<T>, s: T, k4: T, dx: f64) -> Matrix4<T> {
    let r = T::from_real;
    let disc = s * s + k4 * r(4.0);
    if T::REAL && disc.real() < 0.0 {
        let u = exp_by_invariants(a.map(T::to_complex), s.to_complex(), k4.to_complex(), dx);
        return u.map(T::from_complex);
    }
    let sqrt_d = disc.sqrt();
    // μa: the root of larger modulus, (s ± √D)/2 with the sign that adds magnitudes.
    let sigma = if (s.conjugate() * sqrt_d).real() >= 0.0 {
        1.0
    } else {
        -1.0
    };
    let mu_a = (s + sqrt_d * r(sigma)) * r(0.5);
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
    let a2 = a * a;
    let a3 = a2 * a;
    Matrix4::identity() * c0 + a * c1 + a2 * c2 + a3 * c3
}
