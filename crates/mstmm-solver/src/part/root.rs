//! What a part's search returns: its roots and its completeness check.

use mstmm_elements::Complex;

/// A root of one part: `λ = ω²` with its multiplicity.
///
/// A stable root has real `λ ≥ 0` and `ω = √λ`; a root at real `λ < 0` is a divergence (a static
/// instability: the motion grows like `e^{√−λ·t}`), a complex `λ` a flutter (its conjugate is a
/// root too, listed separately). For unstable roots `omega` is `Re √λ` (`0` for a divergence).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// Angular frequency `Re √λ`, rad/s.
    pub omega: f64,
    /// `λ = ω²`, rad²/s².
    pub lambda: Complex<f64>,
    /// Multiplicity (null-space dimension; 1 for a simple root).
    pub multiplicity: usize,
    /// Whether this is the rigid-body root at `ω = 0`.
    pub rigid_body: bool,
    /// Estimated error of `omega` (rad/s) from the rounding noise of `Δ` near the root (see
    /// [`PartSolver::root_error`](super::PartSolver::root_error)); `0` for rigid-body roots. For an unstable root, the error
    /// of `|√λ|`.
    pub error: f64,
}

impl Root {
    /// A real root at `ω ≥ 0`.
    pub fn real(omega: f64, multiplicity: usize) -> Self {
        Self {
            omega,
            lambda: Complex::new(omega * omega, 0.0),
            multiplicity,
            rigid_body: false,
            error: 0.0,
        }
    }

    /// A root at `λ` (any sign, possibly complex).
    pub fn at_lambda(lambda: Complex<f64>, multiplicity: usize) -> Self {
        Self {
            omega: lambda.sqrt().re.abs(),
            lambda,
            multiplicity,
            rigid_body: false,
            error: 0.0,
        }
    }

    /// Whether `λ` is real and non-negative (an oscillation that neither grows nor decays).
    pub fn is_stable(&self) -> bool {
        self.lambda.im == 0.0 && self.lambda.re >= 0.0
    }
}

/// The argument-principle check of one part.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CompletenessCheck {
    /// 1-based part.
    pub part: usize,
    /// The box: `Re ω² ∈ [z_left, z_right]`, `0 ≤ |Im ω²| ≤ height`.
    pub z_left: f64,
    /// Right edge of the box in `ω²`.
    pub z_right: f64,
    /// Half height of the box.
    pub height: f64,
    /// Zeros of `Δ` counted in the box (rounded winding number).
    pub counted: i64,
    /// Roots found, with multiplicity, rigid-body roots included.
    pub found: usize,
    /// Largest distance of a sub-box winding number from an integer (a quality measure).
    pub worst_rounding: f64,
    /// Complex `Δ` evaluations spent on the count.
    pub evaluations: usize,
    /// For a damped part: the box of the `ω` plane counted (`z_left`, `z_right` and `height`
    /// are then `0`, `W²` and `max|Im ω|²`, for orientation only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damped: Option<super::DampedCheck>,
}
