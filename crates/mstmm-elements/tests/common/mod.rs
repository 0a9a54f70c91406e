//! Helpers shared by the integration tests: the non-dimensional similarity transform, norm-wise
//! relative errors, seeded parameter sampling and a double-double matrix exponential.

#![allow(dead_code)]

#[allow(unused_imports)]
pub use mstmm_testkit::dd;
pub use mstmm_testkit::random::{log_uniform, uniform};

use nalgebra::Matrix4;

/// `D = diag(1, 1/l, EI/l², EI/l³)`: the scales of `[Y, Θ, M, Q]` for a segment of length `l`.
pub fn scales(l: f64, ei: f64) -> [f64; 4] {
    [1.0, 1.0 / l, ei / (l * l), ei / (l * l * l)]
}

/// The non-dimensional similarity form `D⁻¹·U·D` of a beam transfer matrix.
pub fn nondim(u: &Matrix4<f64>, l: f64, ei: f64) -> Matrix4<f64> {
    let d = scales(l, ei);
    Matrix4::from_fn(|i, j| u[(i, j)] * d[j] / d[i])
}

/// `D⁻¹·(A·l)·D` written out: `[[0,1,0,0],[0,0,1,0],[0,0,0,1],[λ⁴,0,a,0]]` with
/// `λ⁴ = m̄ω²l⁴/EI` and `a = S·l²/EI`, evaluated from the dimensional parameters.
pub fn nondim_system_matrix(l: f64, ei: f64, m: f64, s: f64, omega_sq: f64) -> Matrix4<f64> {
    let lam4 = m * omega_sq * l.powi(4) / ei;
    let a = s * l * l / ei;
    #[rustfmt::skip]
    let ahat = Matrix4::new(
        0.0, 1.0, 0.0, 0.0,
        0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
        lam4, 0.0, a, 0.0,
    );
    ahat
}

/// Norm-wise (Frobenius) relative error of `a` with respect to the reference `b`.
pub fn rel_err(a: &Matrix4<f64>, b: &Matrix4<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

/// A beam segment and a frequency: `l`, `EI`, `m̄`, `S`, `ω²`.
#[derive(Debug, Clone, Copy)]
pub struct Segment {
    /// Length `l`, m.
    pub l: f64,
    /// Bending stiffness `EI`, N·m².
    pub ei: f64,
    /// Mass per length `m̄`, kg/m.
    pub m: f64,
    /// Axial force `S`, N, tension positive.
    pub s: f64,
    /// `ω²`, rad²/s².
    pub omega_sq: f64,
}

impl Segment {
    /// `λ = (m̄ω²l⁴/EI)^{1/4}`.
    pub fn lambda(&self) -> f64 {
        (self.m * self.omega_sq * self.l.powi(4) / self.ei).powf(0.25)
    }
    /// `a = S·l²/EI`.
    pub fn a(&self) -> f64 {
        self.s * self.l * self.l / self.ei
    }
}

/// A random segment with `λ ∈ [0, lam_max]` (`λ = 0` exactly one time in eight) and
/// `a = S·l²/EI` zero, compressive up to `0.9·π²` or tensile up to `a_max`.
pub fn random_segment(rng: &mut fastrand::Rng, lam_max: f64, a_max: f64) -> Segment {
    let l = log_uniform(rng, 0.1, 10.0);
    let ei = log_uniform(rng, 1.0, 1e8);
    let m = log_uniform(rng, 0.1, 1e3);
    let lam = if rng.usize(0..8) == 0 {
        0.0
    } else {
        uniform(rng, 0.0, lam_max)
    };
    let a = match rng.usize(0..4) {
        0 => 0.0,
        1 => -0.9 * std::f64::consts::PI.powi(2) * rng.f64(),
        _ => uniform(rng, 0.0, a_max),
    };
    Segment {
        l,
        ei,
        m,
        s: a * ei / (l * l),
        omega_sq: lam.powi(4) * ei / (m * l.powi(4)),
    }
}

/// Asserts `|a − b| ≤ tol·scale` with a message naming both values.
#[track_caller]
pub fn assert_close(a: f64, b: f64, tol: f64, scale: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol * scale,
        "{what}: {a:e} vs {b:e} (|diff| = {:e} > {tol:e}·{scale:e})",
        (a - b).abs()
    );
}

/// Asserts the norm-wise relative error of `a` against `b` is at most `tol`.
#[track_caller]
pub fn assert_mat_close(a: &Matrix4<f64>, b: &Matrix4<f64>, tol: f64, what: &str) {
    let e = rel_err(a, b);
    assert!(e <= tol, "{what}: relative error {e:e} > {tol:e}\n got {a}\n want {b}");
}
