//! Structural invariants of the beam transfer matrix `U(x) = exp(A·x)`, on seeded random
//! segments (`λ = (m̄ω²l⁴/EI)^{1/4}` up to 30, `a = S·l²/EI` from −0.9π² to 900, both
//! transfer directions):
//!
//! - `det U = 1`. A determinant by LU of a matrix whose entries grow like `e^{λ}` while its
//!   determinant stays 1 is only meaningful while `u·κ(U)` is small, so the direct check is
//!   restricted to `λ, √|a| ≤ 6` and its tolerance scales with `κ(U) = ‖U‖·‖U⁻¹‖`. Over the
//!   whole range the stable equivalent is checked instead: `U` preserves the bilinear form
//!   `J` of the beam equation (`Uᵀ·J·U = J`, with the residual measured against `‖U‖²`),
//!   which forces `det U = ±1`, and `+1` by continuity from `U(0) = I`.
//! - `U(l₁ + l₂) = U(l₂)·U(l₁)` for lengths of either sign; `U(−l)·U(l) = I`.
//! - `transfer_in(Along/Against)` is `transfer`/`reverse_transfer`; the seed's local frame
//!   `x̄ = −x` gives the same reverse matrix (`T·U(l)·T = U(−l)`); a zero-length transfer is
//!   exactly the identity.
//! - At `ω = 0`, `S = 0` the matrix is the static cubic
//!   `Y = Y₀ + Θ₀x + M₀x²/(2EI) + Q₀x³/(6EI)`.
//! - A pinned–pinned beam under tension or compression has its natural frequencies
//!   `ωₙ = (nπ/L)²·√(EI/m̄)·√(1 + S·L²/(n²π²EI))` exactly where the 2×2 minor of `U` that maps
//!   `(Θ(0), Q(0))` to `(Y(L), M(L))` vanishes (and changes sign).
//!
//! All comparisons are norm-wise in the non-dimensional similarity form `D⁻¹·U·D`,
//! `D = diag(1, 1/l, EI/l², EI/l³)`.

mod common;

use common::{assert_mat_close, nondim, random_segment, Segment};
use mstmm_elements::{BeamSegment, Complex, Direction};
use nalgebra::Matrix4;
use std::f64::consts::PI;

const CASES: usize = 400;

fn beam(seg: &Segment) -> BeamSegment {
    BeamSegment::new(seg.l, seg.ei, seg.m, seg.s).expect("valid segment")
}

/// `D⁻¹·U(x)·D` with the scales of the segment's own length.
fn scaled_transfer(seg: &Segment, x: f64) -> Matrix4<f64> {
    nondim(&beam(seg).transfer_over(x, seg.omega_sq), seg.l, seg.ei)
}

/// The bilinear form conserved by `Z' = A·Z` in scaled coordinates:
/// `Ẑ₁ᵀĴẐ₂ = (Y₁Q₂ − Q₁Y₂ − Θ₁M₂ + M₁Θ₂ − S·(Y₁Θ₂ − Θ₁Y₂))·l³/EI`.
fn bilinear_form(a: f64) -> Matrix4<f64> {
    #[rustfmt::skip]
    let j = Matrix4::new(
        0.0, -a, 0.0, 1.0,
        a, 0.0, -1.0, 0.0,
        0.0, 1.0, 0.0, 0.0,
        -1.0, 0.0, 0.0, 0.0,
    );
    j
}

#[test]
fn determinant_is_one_where_lu_is_meaningful() {
    let mut rng = fastrand::Rng::with_seed(0xde7_0001);
    let mut worst: f64 = 0.0;
    for _ in 0..CASES {
        let seg = random_segment(&mut rng, 6.0, 36.0);
        for sign in [1.0, -1.0] {
            let u = scaled_transfer(&seg, sign * seg.l);
            let inv = scaled_transfer(&seg, -sign * seg.l);
            let kappa = u.norm() * inv.norm();
            let det = u.determinant();
            let err = (det - 1.0).abs() / (kappa * f64::EPSILON);
            worst = worst.max(err);
            assert!(
                err <= 100.0,
                "det U = {det} (κ = {kappa:.3e}) for {seg:?}, dx = {sign}·l"
            );
        }
    }
    println!("det U − 1: worst {worst:.2} · u·κ(U)");
}

#[test]
fn transfer_preserves_the_bilinear_form_so_det_is_one_everywhere() {
    let mut rng = fastrand::Rng::with_seed(0xde7_0002);
    let mut worst: f64 = 0.0;
    for _ in 0..CASES {
        let seg = random_segment(&mut rng, 30.0, 900.0);
        let j = bilinear_form(seg.a());
        for sign in [1.0, -1.0] {
            let u = scaled_transfer(&seg, sign * seg.l);
            let residual = (u.transpose() * j * u - j).norm() / (u.norm_squared() * j.norm());
            worst = worst.max(residual);
            assert!(residual <= 1e-14, "UᵀJU − J: {residual:e} for {seg:?}, dx = {sign}·l");
        }
    }
    println!("UᵀJU − J relative to ‖U‖²‖J‖: worst {worst:.2e}");
}

#[test]
fn lengths_add_in_either_direction() {
    let mut rng = fastrand::Rng::with_seed(0xde7_0003);
    let mut worst: f64 = 0.0;
    for _ in 0..CASES {
        let seg = random_segment(&mut rng, 30.0, 900.0);
        // Two pieces of either sign whose sum stays within ±1.5·l (λ ≲ 45 for the sum).
        let l1 = seg.l * (1.5 * rng.f64() - 0.5);
        let l2 = seg.l * (1.5 * rng.f64() - 0.5) * if rng.bool() { 1.0 } else { -1.0 };
        let (u1, u2) = (scaled_transfer(&seg, l1), scaled_transfer(&seg, l2));
        let u12 = scaled_transfer(&seg, l1 + l2);
        let err = (u12 - u2 * u1).norm() / (u2.norm() * u1.norm());
        worst = worst.max(err);
        assert!(
            err <= 1e-13,
            "U(l₁+l₂) vs U(l₂)U(l₁): {err:e}, l₁ = {l1}, l₂ = {l2}, {seg:?}"
        );
        // The pieces commute.
        let err = (u1 * u2 - u2 * u1).norm() / (u2.norm() * u1.norm());
        assert!(err <= 1e-13, "U(l₁)U(l₂) vs U(l₂)U(l₁): {err:e}, {seg:?}");
    }
    println!("U(l₁+l₂) − U(l₂)U(l₁): worst {worst:.2e} relative to ‖U(l₂)‖‖U(l₁)‖");
}

#[test]
fn reverse_transfer_is_the_inverse() {
    let mut rng = fastrand::Rng::with_seed(0xde7_0004);
    let mut worst: f64 = 0.0;
    for _ in 0..CASES {
        let seg = random_segment(&mut rng, 30.0, 900.0);
        let b = beam(&seg);
        let forward = nondim(&b.transfer(seg.omega_sq), seg.l, seg.ei);
        let reverse = nondim(&b.reverse_transfer(seg.omega_sq), seg.l, seg.ei);
        let scale = forward.norm() * reverse.norm();
        for product in [reverse * forward, forward * reverse] {
            let err = (product - Matrix4::identity()).norm() / scale;
            worst = worst.max(err);
            assert!(err <= 1e-14, "U(−l)U(l) − I: {err:e} for {seg:?}");
        }
        // Where the inverse is well conditioned, compare with a computed inverse too.
        if scale < 1e4 {
            let inv = forward.try_inverse().expect("invertible");
            assert_mat_close(&reverse, &inv, 1e-12, "U(−l) vs U(l)⁻¹");
        }
    }
    println!("U(−l)U(l) − I: worst {worst:.2e} relative to ‖U(−l)‖‖U(l)‖");
}

#[test]
fn transfer_in_matches_the_direction() {
    let mut rng = fastrand::Rng::with_seed(0xde7_0005);
    for _ in 0..CASES {
        let seg = random_segment(&mut rng, 30.0, 900.0);
        let b = beam(&seg);
        let w2 = seg.omega_sq;
        assert_eq!(b.transfer_in(Direction::Along, w2), b.transfer(w2));
        assert_eq!(b.transfer_in(Direction::Against, w2), b.reverse_transfer(w2));
        assert_eq!(b.transfer(w2), b.transfer_over(seg.l, w2));
        assert_eq!(b.reverse_transfer(w2), b.transfer_over(-seg.l, w2));
        let wc = Complex::new(w2, 0.3 * w2);
        assert_eq!(b.transfer_in(Direction::Along, wc), b.transfer_over(seg.l, wc));
        assert_eq!(b.transfer_in(Direction::Against, wc), b.transfer_over(-seg.l, wc));
        assert_eq!(Direction::Along.sign(), 1.0);
        assert_eq!(Direction::Against.sign(), -1.0);
    }
}

/// The seed transfers elements that run against the global axis in a local frame `x̄ = −x`
/// and transforms back (its appendix Eq. 21). With `T = diag(1, −1, 1, −1)` (the entries odd in
/// `x` change sign) `T·A·T = −A`, so `T·U(l)·T = U(−l)`: the reverse transfer in global
/// coordinates is the same matrix, and the local frame is not needed.
#[test]
fn seed_local_frame_gives_the_reverse_transfer() {
    let mut rng = fastrand::Rng::with_seed(0xde7_000a);
    let t = Matrix4::from_diagonal(&nalgebra::Vector4::new(1.0, -1.0, 1.0, -1.0));
    for _ in 0..CASES {
        let seg = random_segment(&mut rng, 30.0, 900.0);
        let b = beam(&seg);
        let a = b.system_matrix(seg.omega_sq);
        assert_eq!(t * a * t, -a);
        let local = nondim(&(t * b.transfer(seg.omega_sq) * t), seg.l, seg.ei);
        let reverse = nondim(&b.reverse_transfer(seg.omega_sq), seg.l, seg.ei);
        assert_mat_close(&local, &reverse, 1e-15, "T·U(l)·T vs U(−l)");
    }
}

#[test]
fn zero_length_transfer_is_exactly_the_identity() {
    let mut rng = fastrand::Rng::with_seed(0xde7_0006);
    for _ in 0..CASES {
        let seg = random_segment(&mut rng, 30.0, 900.0);
        let b = beam(&seg);
        for w2 in [0.0, seg.omega_sq, 1e8] {
            assert_eq!(b.transfer_over(0.0, w2), Matrix4::identity(), "{seg:?}, ω² = {w2}");
            assert_eq!(b.transfer_over(-0.0, w2), Matrix4::identity(), "{seg:?}, ω² = {w2}");
        }
        let wc = Complex::new(seg.omega_sq, -seg.omega_sq);
        assert_eq!(b.transfer_over(0.0, wc), Matrix4::identity());
    }
}

#[test]
fn static_unloaded_beam_is_the_cubic() {
    let mut rng = fastrand::Rng::with_seed(0xde7_0007);
    for _ in 0..CASES {
        let mut seg = random_segment(&mut rng, 0.0, 0.0);
        seg.omega_sq = 0.0;
        seg.s = 0.0;
        let x = seg.l * (2.0 * rng.f64() - 1.0);
        let ei = seg.ei;
        // Columns: the state at x produced by a unit Y₀, Θ₀, M₀, Q₀.
        #[rustfmt::skip]
        let cubic = Matrix4::new(
            1.0, x, x * x / (2.0 * ei), x * x * x / (6.0 * ei),
            0.0, 1.0, x / ei, x * x / (2.0 * ei),
            0.0, 0.0, 1.0, x,
            0.0, 0.0, 0.0, 1.0,
        );
        let u = beam(&seg).transfer_over(x, 0.0);
        assert_mat_close(
            &nondim(&u, seg.l, ei),
            &nondim(&cubic, seg.l, ei),
            1e-15,
            "static cubic",
        );
        // And on one state: Y(x) = Y₀ + Θ₀x + M₀x²/(2EI) + Q₀x³/(6EI).
        let z0 = nalgebra::Vector4::new(0.01, -0.002, 3.0 * ei / seg.l.powi(2), -1.5 * ei / seg.l.powi(3));
        let y = z0[0] + z0[1] * x + z0[2] * x * x / (2.0 * ei) + z0[3] * x.powi(3) / (6.0 * ei);
        common::assert_close((u * z0)[0], y, 1e-14, z0[0].abs() + 1.0, "Y(x)");
    }
}

/// The minor of `U(L)` whose vanishing is the pinned–pinned frequency equation, scaled:
/// `Û₀₁Û₂₃ − Û₀₃Û₂₁`, and the sum of the magnitudes of its two products.
fn pinned_pinned_minor(beams: &[BeamSegment], l: f64, ei: f64, omega: f64) -> (f64, f64) {
    let u = beams
        .iter()
        .fold(Matrix4::identity(), |acc, b| b.transfer(omega * omega) * acc);
    let u = nondim(&u, l, ei);
    let (p, q) = (u[(0, 1)] * u[(2, 3)], u[(0, 3)] * u[(2, 1)]);
    (p - q, p.abs() + q.abs())
}

#[test]
fn pinned_pinned_frequencies_under_axial_force() {
    let mut rng = fastrand::Rng::with_seed(0xde7_0008);
    let mut worst: f64 = 0.0;
    for _ in 0..200 {
        let l = common::log_uniform(&mut rng, 0.5, 20.0);
        let ei = common::log_uniform(&mut rng, 1e2, 1e8);
        let m = common::log_uniform(&mut rng, 0.5, 1e3);
        // From 0.9 of the Euler load in compression to strong tension.
        let a = common::uniform(&mut rng, -0.9 * PI * PI, 200.0);
        let s = a * ei / (l * l);
        // The beam in 1 to 4 equal pieces (all with the same S).
        let pieces = rng.usize(1..=4);
        let piece = BeamSegment::new(l / pieces as f64, ei, m, s).unwrap();
        let beams = vec![piece; pieces];
        for n in 1..=5 {
            let nn = n as f64;
            let omega_n = (nn * PI / l).powi(2) * (ei / m).sqrt() * (1.0 + s * l * l / (nn * nn * PI * PI * ei)).sqrt();
            let (at, scale) = pinned_pinned_minor(&beams, l, ei, omega_n);
            let (below, _) = pinned_pinned_minor(&beams, l, ei, omega_n * (1.0 - 1e-6));
            let (above, _) = pinned_pinned_minor(&beams, l, ei, omega_n * (1.0 + 1e-6));
            // The minor changes sign across ωₙ, and at ωₙ it is zero to the rounding of its two
            // products (which can be ~10¹⁴ at n = 5 under tension).
            assert!(
                below * above < 0.0,
                "no sign change at ω_{n} = {omega_n} (a = {a}, {pieces} pieces): {below:e}, {above:e}"
            );
            worst = worst.max(at.abs() / scale);
            assert!(at.abs() <= 1e-13 * scale, "ω_{n}: minor {at:e} vs scale {scale:e}");
        }
    }
    println!("pinned–pinned minor at ωₙ: worst {worst:.2e} relative to its terms");
}

#[test]
fn determinant_identity_also_holds_for_complex_omega_sq() {
    let mut rng = fastrand::Rng::with_seed(0xde7_0009);
    for _ in 0..CASES {
        let seg = random_segment(&mut rng, 6.0, 36.0);
        let w2 = Complex::from_polar(seg.omega_sq, common::uniform(&mut rng, -PI, PI));
        let b = beam(&seg);
        let d = common::scales(seg.l, seg.ei);
        let scale = |u: Matrix4<Complex<f64>>| Matrix4::from_fn(|i, j| u[(i, j)] * (d[j] / d[i]));
        let u = scale(b.transfer(w2));
        let inv = scale(b.reverse_transfer(w2));
        let kappa = u.norm() * inv.norm();
        let det = u.determinant();
        assert!(
            (det - Complex::new(1.0, 0.0)).norm() <= 100.0 * kappa * f64::EPSILON,
            "complex det U = {det} (κ = {kappa:e}) for {seg:?}, ω² = {w2}"
        );
        let err = (inv * u - Matrix4::identity()).norm() / kappa;
        assert!(err <= 1e-14, "complex U(−l)U(l) − I: {err:e}");
    }
}

/// Across a jump of the axial force, the bilinear form `J(S)` (the beam equation's
/// self-adjointness) is carried on by the interface relation `V = EI·Y''' − S·Y'` continuous
/// (`Q⁺ = Q⁻ + (S⁺ − S⁻)·Θ`), but not by the seed's `Q = EI·Y'''` continuous: the seed's
/// convention makes the axial force a follower-type, non-conservative load (`docs/theory.md`).
#[test]
fn axial_force_jump_conserves_the_form_only_with_transverse_force_continuity() {
    let mut rng = fastrand::Rng::with_seed(0xde7_000b);
    // Dimensional J(S): Z₁ᵀJZ₂ = Y₁Q₂ − Q₁Y₂ − Θ₁M₂ + M₁Θ₂ − S·(Y₁Θ₂ − Θ₁Y₂).
    let j = bilinear_form;
    for _ in 0..100 {
        let (ei, m) = (1.0, 1.0);
        let (l1, l2) = (common::uniform(&mut rng, 0.2, 1.0), common::uniform(&mut rng, 0.2, 1.0));
        let (s1, s2) = (
            common::uniform(&mut rng, -2.0, 10.0),
            common::uniform(&mut rng, -2.0, 10.0),
        );
        let w2 = common::uniform(&mut rng, 1.0, 500.0);
        let u1 = BeamSegment::new(l1, ei, m, s1).unwrap().transfer(w2);
        let u2 = BeamSegment::new(l2, ei, m, s2).unwrap().transfer(w2);
        let mut interface = Matrix4::identity();
        interface[(3, 1)] = s2 - s1;
        let conservative = u2 * interface * u1;
        let follower = u2 * u1;
        let residual = |u: Matrix4<f64>| (u.transpose() * j(s2) * u - j(s1)).norm() / (u.norm_squared() * j(s1).norm());
        assert!(
            residual(conservative) <= 1e-14,
            "V continuous: {:e}",
            residual(conservative)
        );
        // The defect of the Q-continuous product is U₁ᵀ·(J(S₂) − J(S₁))·U₁ = −ΔS·U₁ᵀKU₁ with
        // ‖K‖ = √2, hence at least |ΔS|·√2/‖U₁⁻¹‖²: it does not vanish.
        let defect = (follower.transpose() * j(s2) * follower - j(s1)).norm();
        let u1_inv = BeamSegment::new(l1, ei, m, s1).unwrap().reverse_transfer(w2);
        let lower = (s2 - s1).abs() * 2f64.sqrt() / u1_inv.norm_squared();
        assert!(
            defect >= 0.99 * lower,
            "Q continuous: defect {defect:e} < {lower:e}, ΔS = {}",
            s2 - s1
        );
    }
}
