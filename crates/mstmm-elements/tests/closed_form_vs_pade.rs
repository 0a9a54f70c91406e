//! The closed-form beam transfer matrix `U = exp(A·l)` ([`beam_transfer`]) against nalgebra's
//! Padé scaling-and-squaring `Matrix4::exp()`, over a seeded grid of 10,000 segments plus
//! hand-picked corners, in both directions (`dx = +l` and the reverse transfer `dx = −l`).
//!
//! The grid covers `ω ∈ [0, 10⁴] rad/s` (with `ω = 0` exactly and tiny `ω` down to 10⁻⁹),
//! `λ = (m̄ω²l⁴/EI)^{1/4}` (the `β₁l` of an unloaded segment) from 0 to 30, and `a = S·l²/EI`
//! equal to 0 exactly, tensile up to 900 and compressive up to 0.9 of the segment's
//! pinned–pinned Euler load `π²EI/l²`.
//!
//! The comparison is made in the non-dimensional similarity form `D⁻¹·U·D` with
//! `D = diag(1, 1/l, EI/l², EI/l³)`, norm-wise (Frobenius): the raw matrix mixes metres,
//! radians, N·m and N, its entries span some 20 orders of magnitude and a raw norm-wise error
//! would only see the largest ones, so the scaled form is the stricter test. The Padé reference
//! is the exponential of the scaled matrix `D⁻¹·(A·l)·D = [[0,1,0,0],[0,0,1,0],[0,0,0,1],
//! [λ⁴,0,a,0]]`, which equals `D⁻¹·exp(A·l)·D` exactly (exp commutes with similarity); applied
//! to the raw, badly scaled `A·l`, scaling-and-squaring loses up to ~5·10⁻⁷ in the scaled norm
//! and would be the least accurate party. Both are arbitrated by a double-double Taylor/squaring exponential
//! (`mstmm_testkit::dd::expm`): the Padé result is the less accurate of the two (≈ 6·10⁻¹⁴ against the
//! closed form's ≈ 7·10⁻¹⁵ at `λ ≈ 28`).
//!
//! The worst cases are printed (`cargo test --test closed_form_vs_pade -- --nocapture`).
//!
//! Also here: the regression test for close roots at negative/complex `ω²` (the former
//! midpoint-derivative branch lost up to 9·10⁻⁹ just outside its `10⁻⁷` threshold) and a
//! complex-`ω²` comparison with the complex Padé exponential.

mod common;

use common::{dd, log_uniform, nondim, nondim_system_matrix, rel_err, uniform};
use mstmm_elements::{beam_transfer, Complex};
use nalgebra::Matrix4;
use std::f64::consts::PI;

/// Closed form against Padé, norm-wise relative, in the scaled form.
const TOL_PADE: f64 = 1e-12;
/// Closed form against the double-double reference.
const TOL_DD: f64 = 1e-13;

#[derive(Debug, Clone, Copy)]
struct Case {
    l: f64,
    ei: f64,
    m: f64,
    omega: f64,
    s: f64,
}

impl Case {
    fn lambda(&self) -> f64 {
        (self.m * self.omega * self.omega * self.l.powi(4) / self.ei).powf(0.25)
    }
    fn a(&self) -> f64 {
        self.s * self.l * self.l / self.ei
    }
}

impl std::fmt::Display for Case {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "l = {:.6e} m, EI = {:.6e} N·m², m̄ = {:.6e} kg/m, ω = {:.6e} rad/s, S = {:.6e} N \
             (λ = (m̄ω²l⁴/EI)^¼ = {:.6}, a = S·l²/EI = {:.6e}, S/(π²EI/l²) = {:.4})",
            self.l,
            self.ei,
            self.m,
            self.omega,
            self.s,
            self.lambda(),
            self.a(),
            self.a() / (PI * PI)
        )
    }
}

/// A dimensionless axial force `a = S·l²/EI`: zero, compressive up to `0.9·π²`, tensile up
/// to 900, uniform or log-uniform.
fn sample_a(rng: &mut fastrand::Rng) -> f64 {
    let buckling = PI * PI;
    match rng.usize(0..6) {
        0 => 0.0,
        1 => -0.9 * buckling * rng.f64(),
        2 => -0.9 * buckling * log_uniform(rng, 1e-10, 1.0),
        3 => uniform(rng, 0.0, 900.0),
        _ => log_uniform(rng, 1e-10, 900.0),
    }
}

/// A random segment with `ω ≤ 10⁴`, `λ ≤ 30`.
fn sample_case(rng: &mut fastrand::Rng) -> Case {
    loop {
        let l = log_uniform(rng, 0.05, 20.0);
        let m = log_uniform(rng, 0.1, 1e4);
        let omega = match rng.usize(0..10) {
            0 => 0.0,
            1 => log_uniform(rng, 1e-9, 1e-3),
            2..=5 => log_uniform(rng, 1e-3, 1e4),
            _ => uniform(rng, 0.0, 1e4),
        };
        // Either a realistic EI, or the EI that gives a target λ (to fill λ ∈ [0, 30] evenly).
        let ei = if omega == 0.0 || rng.bool() {
            log_uniform(rng, 1.0, 1e9)
        } else {
            let lam = if rng.usize(0..5) == 0 {
                log_uniform(rng, 1e-8, 1.0)
            } else {
                uniform(rng, 1e-3, 30.0)
            };
            m * omega * omega * l.powi(4) / lam.powi(4)
        };
        if !(1e-6..=1e14).contains(&ei) {
            continue;
        }
        let case = Case {
            l,
            ei,
            m,
            omega,
            s: sample_a(rng) * ei / (l * l),
        };
        if case.lambda() <= 30.0 {
            return case;
        }
    }
}

/// Corners: `ω = 0` with and without `S`, the extreme `λ` and `a`, tiny `ω`.
fn corner_cases() -> Vec<Case> {
    let (l, ei, m): (f64, f64, f64) = (1.3, 2.0e3, 7.5);
    let omega_for = |lam: f64| lam * lam / (l * l) * (ei / m).sqrt();
    let s_for = |a: f64| a * ei / (l * l);
    let mut cases = Vec::new();
    for lam in [0.0, 1e-12, 1e-6, 1e-3, 0.5, 1.0, 4.730041, 10.0, 29.999, 30.0] {
        for a in [0.0, -0.9 * PI * PI, -1e-9, 1e-9, 2.0, 100.0, 900.0] {
            cases.push(Case {
                l,
                ei,
                m,
                omega: omega_for(lam),
                s: s_for(a),
            });
        }
    }
    // ω at the top of the range, and the smallest ω, on realistic segments.
    cases.push(Case {
        l: 0.05,
        ei: 2.0e5,
        m: 20.0,
        omega: 1e4,
        s: -0.9 * PI * PI * 2.0e5 / 0.0025,
    });
    cases.push(Case {
        l: 10.0,
        ei: 1e9,
        m: 1e3,
        omega: 1e-9,
        s: 0.0,
    });
    cases
}

struct Worst {
    err: f64,
    what: String,
}

impl Worst {
    fn new() -> Self {
        Self {
            err: 0.0,
            what: String::from("(none)"),
        }
    }
    fn update(&mut self, err: f64, what: impl FnOnce() -> String) {
        // A NaN error is the worst of all.
        if err.is_nan() || err > self.err {
            self.err = err;
            self.what = what();
        }
    }
}

#[test]
fn closed_form_matches_pade_over_grid() {
    let mut rng = fastrand::Rng::with_seed(0x5eed_0001);
    let mut cases = corner_cases();
    cases.extend((0..10_000).map(|_| sample_case(&mut rng)));

    // The grid covers what it claims to cover.
    let count = |p: &dyn Fn(&Case) -> bool| cases.iter().filter(|c| p(c)).count();
    assert!(count(&|c| c.omega == 0.0) >= 500, "ω = 0 exactly");
    assert!(count(&|c| c.omega > 0.0 && c.omega < 1e-3) >= 500, "tiny ω");
    assert!(count(&|c| c.omega > 5e3) >= 500, "ω up to 10⁴");
    assert!(count(&|c| c.s == 0.0) >= 1000, "S = 0 exactly");
    assert!(
        count(&|c| c.a() < -0.8 * PI * PI) >= 100,
        "compression near 0.9 of buckling"
    );
    assert!(count(&|c| c.a() > 500.0) >= 500, "strong tension");
    assert!(count(&|c| c.lambda() > 25.0) >= 500, "λ near 30");
    assert!(cases.iter().all(|c| c.omega <= 1e4 && c.lambda() <= 30.0 + 1e-9));
    assert!(cases.iter().all(|c| c.a() >= -0.9 * PI * PI * (1.0 + 1e-12)));

    let mut worst_pade = [Worst::new(), Worst::new()];
    let mut worst_dd = [Worst::new(), Worst::new()];
    let mut worst_pade_vs_dd = Worst::new();
    for case in &cases {
        let ahat = nondim_system_matrix(case.l, case.ei, case.m, case.s, case.omega * case.omega);
        for (k, sign) in [1.0, -1.0].into_iter().enumerate() {
            let closed = nondim(
                &beam_transfer(case.ei, case.m, case.s, sign * case.l, case.omega * case.omega),
                case.l,
                case.ei,
            );
            let pade = (ahat * sign).exp();
            let reference = dd::expm(&(ahat * sign));
            let dir = if sign > 0.0 { "U(l)" } else { "U(−l)" };
            worst_pade[k].update(rel_err(&closed, &pade), || format!("{dir}: {case}"));
            worst_dd[k].update(rel_err(&closed, &reference), || format!("{dir}: {case}"));
            worst_pade_vs_dd.update(rel_err(&pade, &reference), || format!("{dir}: {case}"));
        }
    }

    println!("{} cases, each in both directions", cases.len());
    for (k, dir) in ["forward U(l)", "reverse U(−l)"].iter().enumerate() {
        println!(
            "worst closed form vs Padé, {dir}: {:.3e} at {}",
            worst_pade[k].err, worst_pade[k].what
        );
        println!(
            "worst closed form vs double-double, {dir}: {:.3e} at {}",
            worst_dd[k].err, worst_dd[k].what
        );
    }
    println!(
        "worst Padé vs double-double: {:.3e} at {}",
        worst_pade_vs_dd.err, worst_pade_vs_dd.what
    );
    for k in 0..2 {
        assert!(
            worst_pade[k].err <= TOL_PADE,
            "closed form vs Padé: {:e} > {TOL_PADE:e} at {}",
            worst_pade[k].err,
            worst_pade[k].what
        );
        assert!(
            worst_dd[k].err <= TOL_DD,
            "closed form vs double-double: {:e} > {TOL_DD:e} at {}",
            worst_dd[k].err,
            worst_dd[k].what
        );
    }
}

/// Real negative `ω² ≈ −S²/(4·EI·m̄)` (evaluated through the complex scalar) makes the two
/// roots `μ` of `μ² − sμ − k⁴` coalesce; `U` must stay accurate however close they are.
/// Before the Gauss–Legendre branch, roots just outside the old relative threshold `10⁻⁷`
/// gave relative errors up to `9·10⁻⁹` (the difference quotient cancelled).
#[test]
fn close_roots_at_negative_omega_sq_regression() {
    let mut rng = fastrand::Rng::with_seed(0x5eed_0002);
    let mut worst = Worst::new();
    for _ in 0..4000 {
        let (l, ei, m) = (log_uniform(&mut rng, 0.1, 10.0), log_uniform(&mut rng, 1.0, 1e6), 2.5);
        // a = S·l²/EI < 0 and λ⁴ = −a²/4·(1 + ε): D = a² + 4λ⁴ = −a²ε.
        let a = -log_uniform(&mut rng, 0.1, 2000.0);
        let eps = log_uniform(&mut rng, 1e-17, 1e-1) * if rng.bool() { 1.0 } else { -1.0 };
        let lam4 = -a * a / 4.0 * (1.0 + eps);
        let omega_sq = lam4 * ei / (m * l.powi(4));
        let s = a * ei / (l * l);
        let ahat = nondim_system_matrix(l, ei, m, s, omega_sq);
        for sign in [1.0, -1.0] {
            let u = beam_transfer(ei, m, s, sign * l, Complex::new(omega_sq, 0.0));
            let re = nondim(&u.map(|z| z.re), l, ei);
            let im = nondim(&u.map(|z| z.im), l, ei);
            let reference = dd::expm(&(ahat * sign));
            let err = ((re - reference).norm_squared() + im.norm_squared()).sqrt() / reference.norm();
            worst.update(err, || {
                format!("dx = {sign}·l, a = {a:.6e}, λ⁴ = {lam4:.6e}, ε = {eps:.3e}, l = {l:.4e}, EI = {ei:.4e}")
            });
        }
    }
    println!("close roots: worst {:.3e} at {}", worst.err, worst.what);
    assert!(worst.err <= 1e-12, "close roots: {:e} at {}", worst.err, worst.what);
}

/// Complex `ω²` (the root count's contour) against the complex Padé exponential of the scaled
/// matrix. The complex Padé result is itself only good to a few 10⁻¹³ at `λ ≈ 30`, hence the
/// looser bound.
#[test]
fn complex_omega_sq_matches_complex_pade() {
    type C = Complex<f64>;
    let mut rng = fastrand::Rng::with_seed(0x5eed_0003);
    let mut worst = Worst::new();
    for _ in 0..3000 {
        let (l, ei, m) = (log_uniform(&mut rng, 0.1, 10.0), log_uniform(&mut rng, 1.0, 1e6), 3.0);
        let lam = match rng.usize(0..4) {
            0 => log_uniform(&mut rng, 1e-6, 1.0),
            _ => uniform(&mut rng, 0.0, 30.0),
        };
        let phase = match rng.usize(0..5) {
            0 => 0.0,
            1 => PI,
            _ => uniform(&mut rng, -PI, PI),
        };
        let lam4 = C::from_polar(lam.powi(4), phase);
        let a = sample_a(&mut rng);
        let omega_sq = lam4 * (ei / (m * l.powi(4)));
        let s = a * ei / (l * l);
        let d = common::scales(l, ei);
        let lam4_used = omega_sq * (m * l.powi(4) / ei);
        let (z, o) = (C::new(0.0, 0.0), C::new(1.0, 0.0));
        #[rustfmt::skip]
        let ahat = Matrix4::new(
            z, o, z, z,
            z, z, o, z,
            z, z, z, o,
            lam4_used, z, C::new(s * l * l / ei, 0.0), z,
        );
        for sign in [1.0, -1.0] {
            let u = beam_transfer(ei, m, s, sign * l, omega_sq);
            let scaled = Matrix4::from_fn(|i, j| u[(i, j)] * (d[j] / d[i]));
            let pade = (ahat * C::new(sign, 0.0)).exp();
            let err = (scaled - pade).norm() / pade.norm();
            worst.update(err, || format!("dx = {sign}·l, λ⁴ = {lam4_used:.6e}, a = {a:.6e}"));
        }
    }
    println!("complex ω²: worst {:.3e} at {}", worst.err, worst.what);
    assert!(worst.err <= 1e-11, "complex ω²: {:e} at {}", worst.err, worst.what);
}
