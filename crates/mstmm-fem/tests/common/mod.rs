//! Helpers shared by the integration tests.
#![allow(dead_code)]

use mstmm_fem::{FeBeam, FeBoundary, FeModel, FeSegment};
use nalgebra::{Matrix2, Matrix4};

/// Asserts `|got/want − 1| ≤ tol`.
#[track_caller]
pub fn assert_rel(got: f64, want: f64, tol: f64, what: &str) {
    let rel = (got / want - 1.0).abs();
    assert!(
        rel <= tol,
        "{what}: got {got}, want {want}, relative error {rel:e} > {tol:e}"
    );
}

/// A model of one uniform beam: its name, end conditions and `[length, EI, m̄, axial force]`.
pub fn one_beam(name: &str, start: FeBoundary, end: FeBoundary, [l, ei, m, s]: [f64; 4]) -> FeModel {
    let mut model = FeModel::new();
    model.add_beam(FeBeam::uniform(name, start, end, l, ei, m, s));
    model
}

/// Eigenvalues of the 2×2 pencil `(K, M)`, ascending: the roots of
/// `det(K − λM) = a λ² + b λ + c`.
pub fn eig2(k: [[f64; 2]; 2], m: [[f64; 2]; 2]) -> [f64; 2] {
    let a = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let b = -(k[0][0] * m[1][1] + k[1][1] * m[0][0] - k[0][1] * m[1][0] - k[1][0] * m[0][1]);
    let c = k[0][0] * k[1][1] - k[0][1] * k[1][0];
    let d = (b * b - 4.0 * a * c).sqrt();
    [(-b - d) / (2.0 * a), (-b + d) / (2.0 * a)]
}

/// `λL = (m̄ω²L⁴/EI)^{1/4}`.
pub fn lambda_l(omega: f64, l: f64, ei: f64, m: f64) -> f64 {
    (m * omega * omega * l.powi(4) / ei).powf(0.25)
}

/// Transfer matrix `exp(A l)` of the ODE `Z' = A Z`, `Z = [Y, Θ, M, Q]`, `Q = EI·Y'''`
/// (Padé matrix exponential from nalgebra, independent of the FE code).
pub fn transfer(seg: &FeSegment, omega2: f64) -> Matrix4<f64> {
    let (flex, inertia, load) = (1.0 / seg.ei, seg.mass_per_length * omega2, seg.axial_force / seg.ei);
    let a = Matrix4::new(
        0.0, 1.0, 0.0, 0.0, //
        0.0, 0.0, flex, 0.0, //
        0.0, 0.0, 0.0, 1.0, //
        inertia, 0.0, load, 0.0,
    );
    (a * seg.length).exp()
}

/// Characteristic determinant of a free–free beam: `Z(0) = [Y, Θ, 0, 0]`, `M(L) = Q(L) = 0`.
pub fn free_free_determinant(segments: &[FeSegment], omega2: f64) -> f64 {
    let mut u = Matrix4::identity();
    for s in segments {
        // Subdivide long segments so that exp stays accurate.
        let parts = 4;
        let piece = FeSegment {
            length: s.length / parts as f64,
            ..*s
        };
        let t = transfer(&piece, omega2);
        for _ in 0..parts {
            u = t * u;
        }
    }
    Matrix2::new(u[(2, 0)], u[(2, 1)], u[(3, 0)], u[(3, 1)]).determinant()
}

/// A root of `f` in `[a, b]` by bisection (requires a sign change).
pub fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let mut fa = f(a);
    let fb = f(b);
    assert!(fa * fb <= 0.0, "no sign change in [{a}, {b}]: {fa} {fb}");
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        let fm = f(m);
        if fm == 0.0 {
            return m;
        }
        if (fm < 0.0) == (fa < 0.0) {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
        if (b - a).abs() <= 1e-15 * b.abs() {
            break;
        }
    }
    0.5 * (a + b)
}
