//! The damped solver (`damped_frequencies`, `damped_frequencies_with_error`) against closed
//! forms: the rigid-body oscillator (under- and overdamped), the undamped limit, a cantilever
//! with a lossy tip spring (the exact frequency equation with a complex spring stiffness),
//! first-order perturbation of a lightly damped beam, the observed `h⁴` order, and on random
//! passive models stability and the residual of the quadratic.

mod common;

use common::{assert_rel, bisect};
use mstmm_fem::{
    assemble, damped_frequencies, damped_frequencies_with_error, frequencies, frequencies_with_error, Complex, FeBeam,
    FeBoundary, FeDampedOptions, FeModel, FeOptions, FeSegment, Mesh,
};
use nalgebra::DMatrix;

type C64 = Complex<f64>;

/// A very stiff, light free–free beam (`L = 1`, `EI`, `m̄ = 10⁻⁴`) carrying the mass `m = 1`
/// at its centre on a ground spring `k` and a ground dashpot `c` there.
fn oscillator(ei: f64, k: f64, c: f64) -> (FeModel, f64) {
    let (l, mb, m) = (1.0, 1e-4, 1.0);
    let mut model = FeModel::new();
    model.add_beam(FeBeam::uniform(
        "bar",
        FeBoundary::Free,
        FeBoundary::Free,
        l,
        ei,
        mb,
        0.0,
    ));
    model.add_mass((0, 0.5 * l), m, 0.0);
    model.add_ground_spring((0, 0.5 * l), k);
    model.add_ground_dashpot((0, 0.5 * l), c);
    (model, m + mb * l)
}

/// The single oscillator `M ẍ + c ẋ + k x = 0`: the roots `ω` of `k + iωc − ω²M = 0` with
/// `Re ω ≥ 0`, imaginary ones ascending.
fn oscillator_roots(m: f64, k: f64, c: f64) -> Vec<C64> {
    let d = k / m - c * c / (4.0 * m * m);
    if d > 0.0 {
        vec![C64::new(d.sqrt(), c / (2.0 * m))]
    } else {
        let r = (c * c - 4.0 * k * m).sqrt();
        vec![C64::new(0.0, (c - r) / (2.0 * m)), C64::new(0.0, (c + r) / (2.0 * m))]
    }
}

/// Rigid-body limit. The beam's flexibility perturbs the oscillator through the beam's own mass
/// `m̄L` only (the spring, the dashpot and the lumped mass act at one point): the relative
/// error of `ω²` is of the order `(m̄L/M)·(ω/ω_f)²` with the lowest flexible frequency
/// `ω_f = 3.52·√(EI/(m̄(L/2)⁴)) ≈ 4.5e3` (each half a cantilever from the mass), i.e.
/// `≤ 1e-4·(3.73/4.5e3)² ≈ 7e-11` for the fastest root here. The stiffness ratio costs digits
/// the other way: `k` is added to diagonal entries `≈ 24·EI/h³` and keeps only
/// `ε·24EI/(kh³) ≈ 2e-9` of its relative precision at `h = 1/32` (with `EI = 10⁴`,
/// `m̄ = 10⁻²` the root was off by 5e-7). The bound asserted is `1e-8` relative. The rotation about the centre is a
/// rigid-body mode that nothing resists: one zero mode.
#[test]
fn rigid_oscillator_under_and_overdamped() {
    let (ei, k) = (10.0, 1.0);
    let mut worst: f64 = 0.0;
    for c in [0.0, 0.05, 0.5, 1.9, 2.5, 4.0 * 1.01f64.sqrt()] {
        let (model, m) = oscillator(ei, k, c);
        let exact = oscillator_roots(m, k, c);
        let est = damped_frequencies_with_error(&model, &FeDampedOptions::lowest(exact.len(), 8)).expect("solves");
        assert_eq!(est.zero_modes, 1, "c = {c}: {est:?}");
        assert_eq!(est.roots.len(), exact.len(), "c = {c}: {:?}", est.omegas());
        for (r, e) in est.roots.iter().zip(&exact) {
            let err = (r.omega - e).norm() / e.norm();
            worst = worst.max(err);
            assert!(err < 1e-8, "c = {c}: {} vs {e}, relative error {err:e}", r.omega);
            assert!(r.error < 1e-3 * e.norm(), "c = {c}: error estimate {}", r.error);
            if e.re == 0.0 {
                assert_eq!(r.omega.re, 0.0, "an overdamped root lies on the imaginary axis");
            } else {
                let zeta = c / (2.0 * (k * m).sqrt());
                assert!(
                    (r.damping_ratio - zeta).abs() < 1e-8,
                    "ζ = {} vs {zeta}",
                    r.damping_ratio
                );
                assert!((r.natural_frequency / (k / m).sqrt() - 1.0).abs() < 1e-8);
            }
        }
    }
    println!("rigid oscillator: worst relative error {worst:e}");
}

/// `g(λ) = λ(1 − cos λ cosh λ) − iγ(sin λ cosh λ − cos λ sinh λ)` with `λ = βL`,
/// `γ = cL/√(EI·m̄)`, and its derivative: the frequency equation of a free–free beam with a
/// dashpot `c` to the ground at `x = 0` (`Y''(0) = 0`, `EI·Y'''(0) = −iωc·Y(0)`, free at
/// `x = L`), `EIβ³(1 − cos cosh) − iωc(sin cosh − cos sinh) = 0` with `ω = λ²√(EI/(m̄L⁴))`,
/// divided by `λ²`. Near `λ = 0` it is `λ⁵/6 − (2/3)iγλ³`: besides the rigid-body zeros the
/// root `λ² ≈ 4iγ`, i.e. `ω ≈ 4ic/(m̄L)` (the effective mass of a free bar at its end is
/// `m̄L/4`).
fn end_dashpot_equation(lam: C64, gamma: f64) -> (C64, C64) {
    let (c, s, ch, sh) = (lam.cos(), lam.sin(), lam.cosh(), lam.sinh());
    let ig = C64::new(0.0, gamma);
    let g = lam * (1.0 - c * ch) - ig * (s * ch - c * sh);
    let dg = (1.0 - c * ch) + lam * (s * ch - c * sh) - ig * 2.0 * s * sh;
    (g, dg)
}

/// A free–free beam with a dashpot to the ground at one end: both rigid-body modes stay at
/// `ω = 0` (`K` annihilates them), the rigid motion that moves the dashpot also decays with an
/// imaginary root near `4ic/(m̄L)`, and the flexible modes are damped. All against the roots of
/// the exact frequency equation (complex Newton from `√(4iγ)` and from the free–free roots
/// 4.730, 7.853).
#[test]
fn free_beam_with_an_end_dashpot() {
    let (l, ei, mb, c): (f64, f64, f64, f64) = (1.0, 100.0, 1.0, 2.0);
    let gamma = c * l / (ei * mb).sqrt();
    let a = (ei / (mb * l.powi(4))).sqrt();
    let mut model = FeModel::new();
    model.add_beam(FeBeam::uniform(
        "bar",
        FeBoundary::Free,
        FeBoundary::Free,
        l,
        ei,
        mb,
        0.0,
    ));
    model.add_ground_dashpot((0, 0.0), c);
    let est = damped_frequencies_with_error(&model, &FeDampedOptions::lowest(3, 24)).expect("solves");
    assert_eq!(est.zero_modes, 2, "{est:#?}");
    let starts = [
        C64::new(0.0, 4.0 * gamma).sqrt(),
        C64::new(4.730, 0.0),
        C64::new(7.853, 0.0),
    ];
    let mut worst: f64 = 0.0;
    for (i, &start) in starts.iter().enumerate() {
        let mut lam = start;
        for _ in 0..100 {
            let (g, dg) = end_dashpot_equation(lam, gamma);
            let step = g / dg;
            lam -= step;
            if step.norm() <= 1e-15 * lam.norm() {
                break;
            }
        }
        let exact = lam * lam * a;
        let exact = if exact.re < 0.0 { -exact.conj() } else { exact };
        let got = est.roots[i];
        let err = (got.omega - exact).norm() / exact.norm();
        worst = worst.max(err);
        println!(
            "end dashpot, root {i}: FE {} exact {exact} rel {err:e} (est {:e})",
            got.omega,
            got.error / exact.norm()
        );
        assert!(err < 1e-8, "root {i}: {} vs {exact}: {err:e}", got.omega);
        assert!(got.omega.im > 0.0);
    }
    // The first is the overdamped rigid-body root, on the imaginary axis, near 4ic/(m̄L).
    assert_eq!(est.roots[0].omega.re, 0.0);
    assert!((est.roots[0].omega.im / (4.0 * c / (mb * l)) - 1.0).abs() < 0.05);
    println!("free beam with an end dashpot: worst relative error {worst:e}");
}

/// Four models solved by both solvers: a free–free beam (two rigid modes), a stepped
/// pinned–free beam under the seed's axial forces (non-symmetric `K`), two beams coupled
/// by springs with an offset mass, and a Timoshenko cantilever (three meshes); with no dashpot and no loss factor the damped solver must give the
/// undamped real frequencies.
#[test]
fn undamped_limit_equals_the_undamped_solver() {
    let mut models = Vec::new();
    models.push(common::one_beam(
        "ff",
        FeBoundary::Free,
        FeBoundary::Free,
        [2.0, 3.0e4, 5.0, 0.0],
    ));
    let mut stepped = FeModel::new();
    stepped.add_beam(FeBeam::new(
        "stepped",
        FeBoundary::Pinned,
        FeBoundary::Free,
        vec![
            FeSegment::new(1.0, 2.0e4, 4.0, -3.0e3),
            FeSegment::new(0.7, 1.0e4, 2.0, 2.0e3),
        ],
    ));
    stepped.add_ground_spring((0, 1.7), 5.0e3);
    models.push(stepped);
    let mut coupled = FeModel::new();
    coupled.add_beam(FeBeam::uniform(
        "a",
        FeBoundary::Clamped,
        FeBoundary::Free,
        1.5,
        1.0e4,
        3.0,
        0.0,
    ));
    coupled.add_beam(FeBeam::uniform(
        "b",
        FeBoundary::Free,
        FeBoundary::Free,
        1.0,
        5.0e3,
        2.0,
        0.0,
    ));
    coupled.add_spring((0, 1.5), (1, 0.2), 4.0e4);
    coupled.add_spring_with_arms((0, 0.9), 0.1, (1, 0.8), -0.05, 2.0e4);
    coupled.add_offset_mass((1, 1.0), 0.1, 0.5, 0.01);
    models.push(coupled);
    // Timoshenko segments: three meshes and two Richardson levels in both solvers.
    let mut timoshenko = FeModel::new();
    timoshenko.add_beam(FeBeam::new(
        "t",
        FeBoundary::Clamped,
        FeBoundary::Free,
        vec![FeSegment::new(1.2, 2.0e4, 4.0, 0.0).with_timoshenko(5.0e6, 0.02)],
    ));
    timoshenko.add_ground_spring((0, 1.2), 1.0e4);
    models.push(timoshenko);
    let mut worst: f64 = 0.0;
    for (i, model) in models.iter().enumerate() {
        let count = 6;
        let und = frequencies_with_error(model, &FeOptions::lowest(count + 3, 8)).expect("undamped");
        let dam = damped_frequencies_with_error(model, &FeDampedOptions::lowest(count, 8)).expect("damped");
        assert_eq!(dam.zero_modes, und.zero_modes, "model {i}");
        let flexible: Vec<f64> = und.omegas().into_iter().skip(und.zero_modes).collect();
        assert_eq!(dam.roots.len(), count);
        for (r, &w) in dam.roots.iter().zip(&flexible) {
            let err = (r.omega - C64::new(w, 0.0)).norm() / w;
            worst = worst.max(err);
            assert!(err < 1e-9, "model {i}: {} vs {w}: {err:e}", r.omega);
        }
    }
    println!("undamped limit: worst relative difference {worst:e}");
}

/// `f(λ) = λ³(1 + cos λ cosh λ) + κ(sin λ cosh λ − cos λ sinh λ)` with `λ = βL` and
/// `κ = kL³/EI`: the frequency equation of a cantilever with a tip spring `k` to the ground
/// (`Y(0) = Y'(0) = 0`, `Y''(L) = 0`, `EI·Y'''(L) = k·Y(L)`), with its derivative.
fn tip_spring_equation(lam: C64, kappa: C64) -> (C64, C64) {
    let (c, s, ch, sh) = (lam.cos(), lam.sin(), lam.cosh(), lam.sinh());
    let f = lam.powi(3) * (1.0 + c * ch) + kappa * (s * ch - c * sh);
    let df = 3.0 * lam.powi(2) * (1.0 + c * ch) + lam.powi(3) * (c * sh - s * ch) + 2.0 * kappa * s * sh;
    (f, df)
}

fn newton(mut lam: C64, kappa: C64) -> C64 {
    for _ in 0..100 {
        let (f, df) = tip_spring_equation(lam, kappa);
        let step = f / df;
        lam -= step;
        if step.norm() <= 1e-15 * lam.norm() {
            break;
        }
    }
    lam
}

/// A cantilever with a lossy tip spring `k(1 + iη)`: the roots of the exact frequency equation,
/// followed from the real roots at `η = 0` (bisection) to `η` by complex Newton in small steps;
/// `ω = √(λ⁴·EI/(m̄L⁴))` with `Re ω > 0` (`Im ω > 0` since `Im ω² > 0`).
#[test]
fn cantilever_with_a_lossy_tip_spring() {
    let (l, ei, mb): (f64, f64, f64) = (2.0, 3.0e4, 5.0);
    let kappa0 = 10.0;
    let k = kappa0 * ei / l.powi(3);
    let mut worst: f64 = 0.0;
    for eta in [0.0, 0.1, 0.5] {
        let mut model = FeModel::new();
        model.add_beam(FeBeam::uniform(
            "c",
            FeBoundary::Clamped,
            FeBoundary::Free,
            l,
            ei,
            mb,
            0.0,
        ));
        model.add_ground_spring_with_loss((0, l), 0.0, k, eta);
        let est = damped_frequencies_with_error(&model, &FeDampedOptions::lowest(3, 32)).expect("solves");
        assert_eq!(est.zero_modes, 0);
        let brackets = [(1.0, 3.0), (3.5, 6.5), (7.0, 9.8)];
        for (i, &(a, b)) in brackets.iter().enumerate() {
            let real = bisect(
                |x| tip_spring_equation(C64::new(x, 0.0), C64::new(kappa0, 0.0)).0.re,
                a,
                b,
            );
            let mut lam = C64::new(real, 0.0);
            for step in 1..=20 {
                let kappa = C64::new(kappa0, kappa0 * eta * step as f64 / 20.0);
                lam = newton(lam, kappa);
            }
            let omega = (lam.powi(4) * ei / (mb * l.powi(4))).sqrt();
            let omega = if omega.re < 0.0 { -omega } else { omega };
            let got = est.roots[i];
            let err = (got.omega - omega).norm() / omega.norm();
            worst = worst.max(err);
            println!(
                "η = {eta}, mode {i}: FE {} exact {omega} rel {err:e} (est {:e})",
                got.omega,
                got.error / omega.norm()
            );
            assert!(err < 1e-8, "η = {eta}, mode {i}: {} vs {omega}: {err:e}", got.omega);
            assert!(
                err <= 2.0 * got.error / omega.norm() + 1e-12,
                "error estimate {:e} too small",
                got.error
            );
            if eta > 0.0 {
                assert!(got.omega.im > 0.0);
            }
        }
    }
    println!("cantilever with lossy tip spring: worst relative error {worst:e}");
}

/// A pinned–pinned beam with a small dashpot `c` to the ground at `x₀`: to first order
/// `Im ω = φᵀCφ/(2φᵀMφ) = c·sin²(nπx₀/L)/(m̄L)` for the mode `φ = sin(nπx/L)`, with an error
/// `O(c³)`, i.e. a relative `O(c²)` (the `c²` term of `ω` is real: `ω(−c) = conj ω(c)`), and
/// `Re ω = (nπ/L)²√(EI/m̄)` up to `O(c²)`.
#[test]
fn light_damping_matches_first_order_perturbation() {
    let (l, ei, mb, x0) = (2.0, 1.0e4, 10.0, 0.6);
    let mut previous = [f64::INFINITY; 3];
    for c in [10.0, 1.0, 0.1] {
        let mut model = FeModel::new();
        model.add_beam(FeBeam::uniform(
            "pp",
            FeBoundary::Pinned,
            FeBoundary::Pinned,
            l,
            ei,
            mb,
            0.0,
        ));
        model.add_ground_dashpot((0, x0), c);
        let est = damped_frequencies_with_error(&model, &FeDampedOptions::lowest(3, 12)).expect("solves");
        for (i, r) in est.roots.iter().enumerate() {
            let n = (i + 1) as f64;
            let arg = n * std::f64::consts::PI * x0 / l;
            let predicted = c * arg.sin().powi(2) / (mb * l);
            let ratio = r.omega.im / predicted;
            let dev = (ratio - 1.0).abs();
            println!("c = {c}, mode {i}: Im ω / first order = {ratio:.15} (|−1| = {dev:e})");
            // The relative deviation falls like c² (until the rounding of the small Im ω).
            assert!(
                dev < 1e-7 || dev < 0.02 * previous[i],
                "c = {c}, mode {i}: {dev:e} after {:e}",
                previous[i]
            );
            previous[i] = dev;
            assert_rel(
                r.omega.re,
                (n * std::f64::consts::PI / l).powi(2) * (ei / mb).sqrt(),
                1e-5,
                "Re ω",
            );
        }
    }
    assert!(previous.iter().all(|&d| d < 1e-7), "{previous:?}");
}

/// The observed order of convergence of complex roots (a dashpot and a lossy spring on a
/// pinned–free beam) on the meshes `h`, `h/2`, `h/4`: `log₂(|ω_h − ω_{h/2}|/|ω_{h/2} − ω_{h/4}|)`
/// is 4, which is what the Richardson extrapolation of `ω` assumes.
#[test]
fn complex_roots_converge_like_h4() {
    let mut model = FeModel::new();
    model.add_beam(FeBeam::uniform(
        "pf",
        FeBoundary::Pinned,
        FeBoundary::Free,
        1.5,
        2.0e4,
        6.0,
        0.0,
    ));
    model.add_ground_dashpot((0, 0.8), 40.0);
    model.add_ground_spring_with_loss((0, 1.5), 0.0, 3.0e4, 0.3);
    let at = |n: usize| {
        damped_frequencies(&model, &FeDampedOptions::lowest(3, n))
            .expect("solves")
            .omegas()
    };
    let (a, b, c) = (at(3), at(6), at(12));
    for i in 0..3 {
        let order = ((a[i] - b[i]).norm() / (b[i] - c[i]).norm()).log2();
        println!("root {i}: {} — observed order {order:.3}", c[i]);
        assert!((order - 4.0).abs() < 0.3, "root {i}: order {order}");
        assert!(c[i].im > 0.0);
    }
}

/// A dashpot and a loss factor are ignored by the undamped solvers.
#[test]
fn undamped_solvers_ignore_damping() {
    let mut plain = common::one_beam("p", FeBoundary::Pinned, FeBoundary::Free, [1.5, 2.0e4, 6.0, 0.0]);
    plain.add_ground_spring((0, 1.5), 3.0e4);
    let mut damped = plain.clone();
    // Springs of zero stiffness where the dashpots attach: the same breakpoints, the same mesh.
    for x in [0.8, 0.2, 1.0] {
        plain.add_ground_spring((0, x), 0.0);
    }
    damped.ground_springs[0] = damped.ground_springs[0].with_loss_factor(0.3);
    damped.add_ground_dashpot((0, 0.8), 40.0);
    damped.add_dashpot((0, 0.2), (0, 1.0), 10.0);
    assert!(damped.is_damped() && !plain.is_damped());
    let a = frequencies(&plain, &FeOptions::lowest(4, 8)).expect("solves");
    let b = frequencies(&damped, &FeOptions::lowest(4, 8)).expect("solves");
    assert_eq!(a.omegas.len(), b.omegas.len());
    for (x, y) in a.omegas.iter().zip(&b.omegas) {
        assert!((x - y).abs() <= 1e-12 * x, "{x} vs {y}");
    }
}

fn to_complex(a: &DMatrix<f64>) -> DMatrix<C64> {
    a.map(|v| C64::new(v, 0.0))
}

/// Seeded random passive models (no axial force): several beams, springs with and without loss
/// factors (some with arms), dashpots between beams and to the ground, masses. Every root
/// reported decays or is undamped (`Im ω ≥ −tol`), and the quadratic `K + iK_η + iωC − ω²M`
/// of the same mesh (from `assemble`, its smallest singular value by nalgebra's SVD) is
/// singular there to rounding.
#[test]
fn random_passive_models_are_stable_and_roots_are_roots() {
    let mut rng = fastrand::Rng::with_seed(0xDA3D);
    let bcs = [
        FeBoundary::Free,
        FeBoundary::Pinned,
        FeBoundary::Clamped,
        FeBoundary::Sliding,
    ];
    let mut worst_res: f64 = 0.0;
    let mut worst_ratio: f64 = 0.0;
    let mut compared = 0;
    let mut worst_im = f64::INFINITY;
    let mut checked = 0;
    for case in 0..10 {
        let mut model = FeModel::new();
        let nb = 1 + rng.usize(..3);
        for b in 0..nb {
            let segs: Vec<FeSegment> = (0..1 + rng.usize(..2))
                .map(|_| FeSegment::new(0.3 + 0.5 * rng.f64(), 50.0 + 100.0 * rng.f64(), 0.5 + rng.f64(), 0.0))
                .collect();
            model.add_beam(FeBeam::new(
                format!("beam {b}"),
                bcs[rng.usize(..4)],
                bcs[rng.usize(..4)],
                segs,
            ));
        }
        let len = |m: &FeModel, b: usize| m.beams[b].length();
        for _ in 0..1 + rng.usize(..3) {
            let (a, b) = (rng.usize(..nb), rng.usize(..nb));
            let (xa, xb) = (len(&model, a) * rng.f64(), len(&model, b) * rng.f64());
            let eta = if rng.bool() { rng.f64() } else { 0.0 };
            model.add_spring_with_loss((a, xa), 0.1 * rng.f64(), (b, xb), 0.0, 100.0 + 1e3 * rng.f64(), eta);
        }
        for _ in 0..1 + rng.usize(..2) {
            let (a, b) = (rng.usize(..nb), rng.usize(..nb));
            let (xa, xb) = (len(&model, a) * rng.f64(), len(&model, b) * rng.f64());
            model.add_dashpot_with_arms((a, xa), 0.0, (b, xb), 0.1 * rng.f64(), 5.0 * rng.f64());
        }
        let b = rng.usize(..nb);
        let x = len(&model, b) * rng.f64();
        model.add_ground_spring_with_loss((b, x), 0.0, 50.0 * rng.f64(), 0.5 * rng.f64());
        model.add_ground_dashpot_with_arm((b, x), 0.05, 2.0 * rng.f64());
        model.add_mass((b, x), 0.5 * rng.f64(), 0.05 * rng.f64());

        let mesh = Mesh::PerPiece(4);
        let spec = damped_frequencies(&model, &FeDampedOptions { mesh, count: 8 }).expect("solves");
        let sys = assemble(&model, mesh).expect("assembles");
        let (k, kh, c, m) = (
            to_complex(&sys.stiffness()),
            to_complex(&sys.loss_stiffness()),
            to_complex(&sys.damping()),
            to_complex(&sys.mass()),
        );
        let kc = &k + &kh * C64::i();
        for r in &spec.roots {
            let w = r.omega;
            let q = &kc + &c * (C64::i() * w) - &m * (w * w);
            let scale = kc.norm() + w.norm() * c.norm() + w.norm_sqr() * m.norm();
            // An upper bound of σ_min(Q): 1/‖Q⁻¹x̂‖ after two steps of inverse iteration
            // (nalgebra's LU), and the same at a point 1e-3|ω| away for comparison where that is
            // above the rounding floor (the lowest roots of a stiff mesh have |ω|²m ≪ ‖K‖).
            let smin = |q: &DMatrix<C64>| {
                let lu = q.clone().lu();
                let mut x = DMatrix::from_fn(q.nrows(), 1, |i, _| C64::new(1.0 + (i % 7) as f64, (i % 3) as f64));
                let mut bound = f64::INFINITY;
                for _ in 0..2 {
                    let n = x.norm();
                    x /= C64::new(n, 0.0);
                    x = lu.solve(&x).expect("not exactly singular");
                    bound = 1.0 / x.norm();
                }
                bound
            };
            let res = smin(&q) / scale;
            let w_off = w * (1.0 + 1e-3);
            let off = smin(&(&kc + &c * (C64::i() * w_off) - &m * (w_off * w_off))) / scale;
            worst_res = worst_res.max(res);
            if off > 1e-15 {
                worst_ratio = worst_ratio.max(res / off);
                compared += 1;
            }
            assert!(res < 1e-13, "case {case}: root {w}: σ_min/scale ≤ {res:e}");
            assert!(
                off <= 1e-15 || res < 1e-2 * off,
                "case {case}: root {w}: {res:e} vs {off:e} off the root"
            );
            worst_im = worst_im.min(w.im / w.norm());
            assert!(
                w.im >= -(4.0 * r.rounding_error + 1e-12 * w.norm()),
                "case {case}: root {w} grows"
            );
            assert!(w.re >= 0.0);
            checked += 1;
        }
    }
    println!(
        "random passive models: {checked} roots, worst σ_min/scale {worst_res:e} (at most {worst_ratio:e} of its \
         value 1e-3|ω| away, {compared} compared), least Im ω/|ω| {worst_im:e}"
    );
    assert!(checked >= 60);
}

/// Dashpots and lossy springs in a run of short elements (assembled in relative DOFs): a
/// ground dashpot at `x₀` and a lossy ground spring and a dashpot to the other beam
/// `d = 10⁻⁶L` from it give the roots of the model with all of them at `x₀` (one node, no short
/// element) up to the physical change `O(d/L)`, ten times larger at ten times `d`; an
/// inconsistent transform of `C` or `K_η` would be off by `O(1)`.
#[test]
fn dampers_in_a_run_of_short_elements() {
    let build = |d: f64| {
        let mut model = FeModel::new();
        model.add_beam(FeBeam::uniform(
            "a",
            FeBoundary::Pinned,
            FeBoundary::Free,
            2.0,
            2.0e4,
            5.0,
            0.0,
        ));
        model.add_beam(FeBeam::uniform(
            "b",
            FeBoundary::Clamped,
            FeBoundary::Free,
            1.0,
            1.0e4,
            3.0,
            0.0,
        ));
        model.add_ground_dashpot((0, 1.3), 30.0);
        model.add_ground_spring_with_loss((0, 1.3 + d), 0.05, 2.0e4, 0.4);
        model.add_dashpot_with_arms((0, 1.3 + 2.0 * d), 0.1, (1, 1.0), 0.0, 20.0);
        model.add_spring((0, 2.0), (1, 0.5), 1.0e4);
        model
    };
    let solve = |d: f64| damped_frequencies_with_error(&build(d), &FeDampedOptions::lowest(5, 12)).expect("solves");
    let (same, near, farther) = (solve(0.0), solve(2.0e-6), solve(2.0e-5));
    let mut worst: f64 = 0.0;
    for ((a, b), f) in near.roots.iter().zip(&same.roots).zip(&farther.roots) {
        let rel = (a.omega - b.omega).norm() / b.omega.norm();
        let rel_far = (f.omega - b.omega).norm() / b.omega.norm();
        worst = worst.max(rel);
        assert!(rel < 1e-5, "{} vs {}: {rel:e}", a.omega, b.omega);
        // The change is physical: ten times the distance, about ten times the change.
        assert!(rel_far > 5.0 * rel && rel_far < 20.0 * rel, "{rel:e} then {rel_far:e}");
        assert!(b.omega.im > 0.0);
    }
    println!("short elements: worst relative change {worst:e}");
}
