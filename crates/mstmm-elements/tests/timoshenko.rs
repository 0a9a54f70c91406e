//! The Timoshenko segment (`BeamSegment::with_timoshenko`, `docs/theory.md` Sect. 2.7).
//!
//! - Its system matrix against the Timoshenko equations written out here from the energy
//!   (`½∫EI·ψ'² + ½∫κGA·(Y' − ψ)² + ½∫S·Y'²` strain, `½∫m̄·Ẏ² + ½∫ρI·ψ̇²` kinetic), in both
//!   states, on seeded random segments and states.
//! - Its closed-form transfer matrix against the double-double exponential of that matrix
//!   (non-dimensional form), in both directions, below and above the cut-off frequency
//!   `√(κGA/ρI)` and under tension and compression; the Cayley–Hamilton invariants; the group
//!   property; the Euler–Bernoulli segment recovered exactly without shear stiffness and
//!   rotary inertia, and in the limit of large `κGA` and small `ρI`.

mod common;

use common::{dd, log_uniform, nondim, uniform};
use mstmm_elements::{BeamSegment, Complex, ShearEntry};
use nalgebra::{Matrix4, Vector4};

/// A random Timoshenko segment `(segment, ω²)`: slenderness from stubby (`l/r ≈ 3`) to slender,
/// frequencies up to a few times the cut-off, axial force from tension to half the smaller of
/// the Euler load and `κGA`.
fn random_case(rng: &mut fastrand::Rng) -> (BeamSegment, f64) {
    let l = log_uniform(rng, 0.2, 20.0);
    let ei = log_uniform(rng, 1e3, 1e9);
    let m = log_uniform(rng, 1.0, 1e3);
    // Radius of gyration r: ρI = m̄·r², κGA ~ EI/r² (E/G ≈ 2.6, κ ≈ 0.85).
    let r = l / log_uniform(rng, 3.0, 300.0);
    let g = ei / (r * r) * uniform(rng, 0.2, 0.6);
    let j = m * r * r * uniform(rng, 0.0, 1.0);
    let euler = std::f64::consts::PI.powi(2) * ei / (l * l);
    let s = uniform(rng, -0.5, 1.0) * euler.min(g);
    let seg = BeamSegment::new(l, ei, m, s)
        .unwrap()
        .with_timoshenko(Some(g), j)
        .unwrap();
    let cutoff_sq = if j > 0.0 { g / j } else { g / (m * r * r) };
    let w2 = cutoff_sq * log_uniform(rng, 1e-6, 4.0);
    (seg, w2)
}

/// The derivative of the state `[Y, ψ, M, V]` of a Timoshenko segment, from the equations of
/// motion of the energy above (`g = κGA`, `J = ρI`): `M = EI·ψ'`; the transverse force
/// `V = −g·(Y' − ψ) − S·Y'` (continuous for dead loads) with `V' = m̄ω²·Y`; the moment balance
/// `M' = −g·(Y' − ψ) − Jω²·ψ`.
fn timoshenko_derivative_v(seg: &BeamSegment, w2: f64, z: Vector4<f64>) -> Vector4<f64> {
    let (y, psi, m, v) = (z[0], z[1], z[2], z[3]);
    let g = seg.shear_stiffness().unwrap();
    let s = seg.axial_force();
    // Solve V = −g(Y' − ψ) − S·Y' for Y'.
    let dy = (g * psi - v) / (g + s);
    let gamma = dy - psi;
    Vector4::new(
        dy,
        m / seg.ei(),
        -g * gamma - seg.rotary_inertia() * w2 * psi,
        seg.mass_per_length() * w2 * y,
    )
}

#[test]
fn system_matrix_is_the_timoshenko_equations_in_both_states() {
    let mut rng = fastrand::Rng::with_seed(0x7105);
    for _ in 0..500 {
        let (seg, w2) = random_case(&mut rng);
        let z_v = Vector4::from_fn(|_, _| uniform(&mut rng, -1.0, 1.0));
        let want_v = timoshenko_derivative_v(&seg, w2, z_v);
        let got_v = seg.with_shear_entry(ShearEntry::V).system_matrix(w2) * z_v;
        // Rounding scale: the largest terms of either side (`g·ψ` and `g·Y'` cancel in `g·γ`).
        let g = seg.shear_stiffness().unwrap();
        let scale = want_v.norm() + (seg.system_matrix(w2).norm() + g) * z_v.norm();
        assert!(
            (got_v - want_v).norm() <= 1e-14 * scale,
            "{seg:?} at ω² = {w2}: {got_v} {want_v}"
        );
        // The Q state carries Q = V + S·ψ: Q' = V' + S·ψ'.
        let s = seg.axial_force();
        let z_q = Vector4::new(z_v[0], z_v[1], z_v[2], z_v[3] + s * z_v[1]);
        let d = want_v;
        let want_q = Vector4::new(d[0], d[1], d[2], d[3] + s * d[1]);
        let got_q = seg.system_matrix(w2) * z_q;
        assert!(
            (got_q - want_q).norm() <= 1e-14 * (scale + s.abs() * z_v.norm()),
            "{seg:?}"
        );
    }
}

#[test]
fn invariants_satisfy_cayley_hamilton() {
    let mut rng = fastrand::Rng::with_seed(0x7106);
    for _ in 0..500 {
        let (seg, w2) = random_case(&mut rng);
        // Non-dimensional form D⁻¹·A·l·D: A⁴ = s·A² + k⁴·I becomes Â⁴ = s·l²·Â² + k⁴·l⁴·I.
        let (l, ei) = (seg.length(), seg.ei());
        let a = nondim(&(seg.system_matrix(w2) * l), l, ei);
        let (s, k4) = seg.invariants(w2);
        let a2 = a * a;
        let lhs = a2 * a2;
        let rhs = a2 * (s * l * l) + Matrix4::identity() * (k4 * l.powi(4));
        assert!(
            (lhs - rhs).norm() <= 1e-12 * lhs.norm().max(rhs.norm()).max(1.0),
            "{seg:?}"
        );
    }
}

#[test]
fn transfer_is_the_exponential_of_the_system_matrix() {
    let mut rng = fastrand::Rng::with_seed(0x7107);
    let (mut worst, mut above_cutoff) = (0.0_f64, 0);
    for _ in 0..2000 {
        let (seg, w2) = random_case(&mut rng);
        let (l, ei) = (seg.length(), seg.ei());
        let (_, k4) = seg.invariants(w2);
        above_cutoff += usize::from(k4 < 0.0);
        for shear in [ShearEntry::Q, ShearEntry::V] {
            let seg = seg.with_shear_entry(shear);
            for sign in [1.0, -1.0] {
                let a_hat = nondim(&(seg.system_matrix(w2) * l), l, ei);
                // Growth e^{2|β₁|l} of the entries: the norm-wise error is relative to it.
                let reference = dd::expm(&(a_hat * sign));
                let got = nondim(&seg.transfer_over(sign * l, w2), l, ei);
                let err = (got - reference).norm() / reference.norm();
                worst = worst.max(err);
                assert!(err < 1e-11, "{seg:?} ω² = {w2} dx = {}: {err:e}", sign * l);
            }
        }
    }
    eprintln!("worst norm-wise error {worst:e}; {above_cutoff} cases above the cut-off");
    assert!(above_cutoff > 100, "the grid reaches the second spectrum");
}

#[test]
fn complex_transfer_matches_the_real_one_and_the_series() {
    // At real ω² the complex evaluation equals the real one; at complex ω² it is the
    // exponential (a Taylor series of many small steps, in complex arithmetic).
    let mut rng = fastrand::Rng::with_seed(0x7108);
    let mut compared = 0;
    for _ in 0..400 {
        let (seg, w2) = random_case(&mut rng);
        let (l, ei) = (seg.length(), seg.ei());
        let real = nondim(&seg.transfer(w2), l, ei);
        let complex = seg.transfer(Complex::new(w2, 0.0));
        let re = nondim(&complex.map(|z| z.re), l, ei);
        assert!((re - real).norm() <= 1e-12 * real.norm(), "{seg:?}");
        let z2 = Complex::new(w2, w2 * uniform(&mut rng, -0.5, 0.5));
        // Both in the non-dimensional form (the series of the raw, badly scaled `A·l` would be
        // the least accurate party).
        let d = common::scales(l, ei);
        let scaled = |u: &Matrix4<Complex<f64>>| Matrix4::from_fn(|i, j| u[(i, j)] * (d[j] / d[i]));
        let got = scaled(&seg.transfer(z2));
        let a_hat = scaled(&(seg.system_matrix(z2) * Complex::new(l, 0.0)));
        let want = series_exp(&a_hat);
        let err = (got - want).norm() / want.norm();
        // The series loses about u·e^{2βl} and u·‖Â‖ (measured on Euler–Bernoulli segments,
        // whose closed form is checked elsewhere): compared where both leave it below 1e-11.
        if seg.growth_rate(z2.norm().sqrt()) * l > 8.0 || a_hat.norm() > 1e3 {
            continue;
        }
        compared += 1;
        assert!(err <= 1e-10, "{seg:?} at {z2}: {err:e}");
    }
    assert!(compared > 100, "{compared} compared");
}

/// `exp(X)` by scaling and squaring of a 30-term Taylor series (complex, reference only).
fn series_exp(x: &Matrix4<Complex<f64>>) -> Matrix4<Complex<f64>> {
    let n = x.norm();
    let squarings = if n > 0.5 { (n / 0.5).log2().ceil() as i32 } else { 0 };
    let y = x / Complex::new(2f64.powi(squarings), 0.0);
    let mut term = Matrix4::identity();
    let mut sum = Matrix4::identity();
    for k in 1..30 {
        term = term * y / Complex::new(k as f64, 0.0);
        sum += term;
    }
    for _ in 0..squarings {
        sum = sum * sum;
    }
    sum
}

#[test]
fn transfer_is_a_group_in_the_length() {
    let mut rng = fastrand::Rng::with_seed(0x7109);
    for _ in 0..300 {
        let (seg, w2) = random_case(&mut rng);
        let (l, ei) = (seg.length(), seg.ei());
        let t = uniform(&mut rng, 0.1, 0.9);
        let whole = nondim(&seg.transfer(w2), l, ei);
        let parts = nondim(
            &(seg.transfer_over((1.0 - t) * l, w2) * seg.transfer_over(t * l, w2)),
            l,
            ei,
        );
        assert!((parts - whole).norm() <= 1e-11 * whole.norm(), "{seg:?}");
        let back = seg.reverse_transfer(w2) * seg.transfer(w2);
        let back = nondim(&back, l, ei);
        let growth = whole.norm() * nondim(&seg.reverse_transfer(w2), l, ei).norm();
        assert!((back - Matrix4::identity()).norm() <= 1e-13 * growth, "{seg:?}");
    }
}

#[test]
fn without_shear_and_rotary_inertia_the_segment_is_euler_bernoulli() {
    let mut rng = fastrand::Rng::with_seed(0x710a);
    for _ in 0..200 {
        let (seg, w2) = random_case(&mut rng);
        let eb = BeamSegment::new(seg.length(), seg.ei(), seg.mass_per_length(), seg.axial_force()).unwrap();
        let same = eb.with_timoshenko(None, 0.0).unwrap();
        assert!(same.is_euler_bernoulli());
        for shear in [ShearEntry::Q, ShearEntry::V] {
            let (a, b) = (eb.with_shear_entry(shear), same.with_shear_entry(shear));
            assert_eq!(a.system_matrix(w2), b.system_matrix(w2));
            assert_eq!(a.transfer(w2), b.transfer(w2));
            assert_eq!(
                a.transfer(Complex::new(w2, 0.3 * w2)),
                b.transfer(Complex::new(w2, 0.3 * w2))
            );
        }
        // The limit: κGA → ∞ and ρI → 0 converge to the Euler–Bernoulli matrix, the error
        // falling in proportion to 1/κGA and ρI.
        let (l, ei) = (seg.length(), seg.ei());
        let target = nondim(
            &eb.transfer(w2.min(1e2 * ei / (seg.mass_per_length() * l.powi(4)))),
            l,
            ei,
        );
        let w2 = w2.min(1e2 * ei / (seg.mass_per_length() * l.powi(4)));
        let errs: Vec<f64> = [1e3, 1e4, 1e5]
            .iter()
            .map(|&f| {
                let g = f * ei / (l * l) + seg.axial_force().abs();
                let j = seg.mass_per_length() * l * l / f;
                let t = eb.with_timoshenko(Some(g), j).unwrap();
                (nondim(&t.transfer(w2), l, ei) - target).norm() / target.norm()
            })
            .collect();
        assert!(errs[2] < 1e-3, "{errs:?}");
        assert!(errs[1] < 0.2 * errs[0] && errs[2] < 0.2 * errs[1], "{errs:?}");
    }
}
