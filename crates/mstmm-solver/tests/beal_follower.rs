//! Acceptance test of the inertial axial model (issue 19): the uniform free–free beam
//! (`EI = m̄ = L = 1`) driven by a follower thrust `P` at its tail and accelerating freely, so
//! that the compressive force falls linearly from `P` at the tail to 0 at the nose (Beal,
//! AIAA J. 3(3), 1965).
//!
//! The reference (`mstmm_testkit::spectra::beal_determinant`) is written from the continuous
//! equation only, and shares nothing with
//! the project's elements: `(EI·Y'')'' + (N(x)·Y')' = m̄·ω²·Y` with `N = P·(1 − x)`, i.e.
//! `Y'''' = ω²·Y + P·Y' − P·(1 − x)·Y''`, tail (`x = 0`): `M = 0` and `EI·Y''' = 0` (the
//! follower end), nose: `M = 0` and `V = EI·Y''' + N·Y' = EI·Y''' = 0`. The coefficients are
//! polynomials, so the solutions are entire functions and their power series
//! `Y = Σ a_k x^k` converge on the whole beam; the recurrence
//! `(k+1)(k+2)(k+3)(k+4)·a_{k+4} = ω²·a_k + P·(k+1)²·a_{k+1} − P·(k+1)(k+2)·a_{k+2}`
//! from `a_0 = 1` or `a_1 = 1` (`a_2 = a_3 = 0`) gives the two solutions that satisfy the tail
//! conditions, and the natural frequencies are the roots of the 2×2 determinant of
//! `(Y''(1), Y'''(1))`. (Checked against a 40-digit evaluation of the same series while
//! writing the test: the f64 sums keep about 12 digits at the second mode.)
//!
//! The project's model is `"thrust": P` on `n` equal segments under `"axial_model":
//! "inertial"` (piecewise-constant `S` per the seed's Eq. 6, `V` continuous, the follower force
//! `T·Θ` at the tail). Its frequencies are the sign changes of the determinant of the reduced
//! matrix `Ū_all(ω)` (the compiler's evaluator), refined by bisection, so that the convergence
//! table does not depend on the solver's search. The discrete model has a small spurious root
//! at `ω² < 0` (see `spurious_divergence_shrinks_like_h_squared`), which the solver reports as
//! a divergence; the flutter load (`flutter_load_of_beals_beam`) is taken from the solver's
//! complex pair.

use mstmm_compiler::{compile, Stage};
use mstmm_elements::Complex;
use mstmm_fem::{frequencies_with_error, FeAxialModel, FeBeam, FeBoundary, FeModel, FeOptions, FeSegment};
use mstmm_solver::{Solver, Stability, Target};
use mstmm_testkit::roots::sign_changes;
use mstmm_testkit::spectra::beal_determinant;
use mstmm_topology::{analyse, AnalysisOptions, Model};

const SEGMENTS: [usize; 6] = [10, 25, 50, 100, 200, 400];
const LOADS: [f64; 5] = [0.0, 20.0, 50.0, 80.0, 100.0];

/// The uniform free–free beam of unit length, `EI`, `m̄` in `n` equal segments under thrust `p`.
fn beal_json(p: f64, n: usize, axial_model: &str) -> String {
    let seg = format!(r#"{{"length": {}, "EI": 1.0, "mass_per_length": 1.0}}"#, 1.0 / n as f64);
    let segs = vec![seg; n].join(", ");
    format!(
        r#"{{"axial_model": "{axial_model}", "beams": [{{"name": "beam", "start": "free", "end": "free",
            "thrust": {p}, "segments": [{segs}]}}]}}"#
    )
}

// ---------------------------------------------------------------------------------------------
// The independent reference: power series of the continuous equation.

/// The two lowest flexible frequencies of the continuous beam.
fn reference(p: f64) -> [f64; 2] {
    let r = sign_changes(&mut |w| beal_determinant(w, p), 1.0, 80.0, 4000, 2);
    assert_eq!(r.len(), 2, "reference at P = {p}: {r:?}");
    [r[0], r[1]]
}

// ---------------------------------------------------------------------------------------------
// The project's model.

/// The two lowest flexible frequencies of the MSTMM model, searched near `guess` (within
/// `[0.5, 1.3]·guess`, the seed's convention included).
fn mstmm(p: f64, n: usize, axial_model: &str, guess: [f64; 2]) -> [f64; 2] {
    let model = Model::from_json(&beal_json(p, n, axial_model)).unwrap();
    let a = analyse(model, &AnalysisOptions::default()).unwrap();
    let c = compile(&a).unwrap();
    let mut ev = c.parts[0].evaluator::<f64>();
    let mut det = |w: f64| ev.evaluate(w * w, Stage::Reduced).clone().determinant();
    let mut out = [0.0; 2];
    for (i, g) in guess.iter().enumerate() {
        let lo = if i == 0 { 0.5 * g } else { (0.5 * g).max(1.05 * out[0]) };
        let r = sign_changes(&mut det, lo, 1.3 * g, 400, 1);
        assert_eq!(r.len(), 1, "{axial_model}, P = {p}, n = {n}: mode {} near {g}", i + 1);
        out[i] = r[0];
    }
    out
}

#[test]
fn reference_reproduces_the_free_free_beam() {
    // λL = 4.730041, 7.853205 at P = 0 (THEORY-NOTES): ω = (λL)².
    let r = reference(0.0);
    for (w, lam) in r.iter().zip([4.730_040_744_862_704, 7.853_204_624_095_838]) {
        assert!((w - lam * lam).abs() <= 1e-10 * w, "{w} vs {}", lam * lam);
    }
}

#[test]
fn inertial_model_converges_to_the_continuous_beam() {
    let refs: Vec<[f64; 2]> = LOADS.iter().map(|&p| reference(p)).collect();
    println!("reference (power series of the continuous equation):");
    for (p, r) in LOADS.iter().zip(&refs) {
        println!("  P = {p:>5}: ω₁ = {:.10}, ω₂ = {:.10}", r[0], r[1]);
    }
    println!("\nrelative error of the inertial model, n equal segments (order: log ratio between rows)");
    println!(
        "{:>5} {:>5} {:>14} {:>6} {:>14} {:>6}",
        "P", "n", "mode 1", "order", "mode 2", "order"
    );
    let mut at_200 = 0.0_f64;
    for (p, r) in LOADS.iter().zip(&refs) {
        let mut prev: Option<(usize, [f64; 2])> = None;
        for &n in &SEGMENTS {
            let w = mstmm(*p, n, "inertial", *r);
            let e = [(w[0] - r[0]).abs() / r[0], (w[1] - r[1]).abs() / r[1]];
            let order = |i: usize| prev.map_or(f64::NAN, |(n0, e0)| (e0[i] / e[i]).ln() / (n as f64 / n0 as f64).ln());
            let (o1, o2) = (order(0), order(1));
            println!("{p:>5} {n:>5} {:>14.3e} {o1:>6.2} {:>14.3e} {o2:>6.2}", e[0], e[1]);
            if *p == 0.0 {
                // No axial force: the segments chain to the exact uniform beam.
                assert!(e[0] < 1e-11 && e[1] < 1e-11, "P = 0, n = {n}: {e:?}");
            } else {
                // Second order in h = 1/n (the midpoint S of each segment, Eq. 6); the coarsest
                // pair (10 → 25 segments) is allowed a little more.
                if let Some((n0, _)) = prev {
                    let band = if n0 == SEGMENTS[0] { 1.8..=2.2 } else { 1.95..=2.05 };
                    assert!(band.contains(&o1), "P = {p}, n = {n}: order {o1} (mode 1)");
                    assert!(band.contains(&o2), "P = {p}, n = {n}: order {o2} (mode 2)");
                }
            }
            if n == 200 {
                at_200 = at_200.max(e[0]).max(e[1]);
            }
            prev = Some((n, e));
        }
    }
    println!("\nworst relative error at 200 segments: {at_200:.2e}");
    // 200 segments: e = C·h² with h² = 2.5e-5 and, by the table, C ≤ 2.15 (P = 100, mode 1:
    // 5.35e-5; the constant is the same from 50 to 400 segments); allowed: C = 2.4.
    assert!(at_200 <= 6e-5, "{at_200:e}");
}

#[test]
fn seed_convention_is_nine_percent_low_at_p_50() {
    let r = reference(50.0);
    let inertial = mstmm(50.0, 200, "inertial", r);
    let seed = mstmm(50.0, 200, "seed", r);
    println!(
        "P = 50, 200 segments: continuous {:.6}, inertial {:.6}, seed {:.6} (rad/s, mode 1)",
        r[0], inertial[0], seed[0]
    );
    println!(
        "                      continuous {:.6}, inertial {:.6}, seed {:.6} (rad/s, mode 2)",
        r[1], inertial[1], seed[1]
    );
    // The issue's number for the seed's convention.
    assert!((seed[0] - 13.74).abs() < 0.005, "{}", seed[0]);
    assert!((inertial[0] - r[0]).abs() < 1e-4 * r[0]);
    let low = 1.0 - seed[0] / r[0];
    println!("the seed's convention is {:.1} % low at mode 1", 100.0 * low);
    assert!((0.08..0.10).contains(&low), "{low}");
    // The solver reproduces the seed's convention (its rigid-body modes stay at ω = 0).
    let mut solver = Solver::new(
        Model::from_json(&beal_json(50.0, 200, "seed")).unwrap(),
        &AnalysisOptions::default(),
    )
    .unwrap();
    let sp = solver.solve(Target::Lowest(4)).unwrap();
    assert!(sp.modes[0].rigid_body && sp.modes[1].rigid_body);
    assert!((sp.modes[2].omega - seed[0]).abs() < 1e-9 * seed[0]);
    assert!((sp.modes[3].omega - seed[1]).abs() < 1e-9 * seed[1]);
}

/// The continuous inertial model has a double root at `ω² = 0` (the translation and a rotation
/// whose thrust makes the vehicle drift sideways: a Jordan pair; the reference determinant
/// behaves like `ω⁴`). The discrete model with piecewise-constant `S` keeps the translation at
/// `ω = 0` exactly but moves the second root to a small `ω² = −ε < 0`: the dead inertial loads
/// are lumped at the segment interfaces, where the moment they exert about the centre of mass
/// of a deformed beam is a trapezoid-rule approximation of `∫ m̄·a·(Y − Y_cg) dx = 0`.
/// `ε` falls like `h²`, and the FE oracle (inertial, same piecewise-constant `S`) finds the
/// same negative eigenvalue.
#[test]
fn spurious_divergence_shrinks_like_h_squared() {
    let p = 50.0;
    // The reference determinant is even in ω near 0 and behaves like ω⁴: no root at ω² < 0.
    let d = |w2: f64| beal_determinant(w2.sqrt(), p);
    assert!(d(1e-4) > 0.0 && (d(1e-2) / d(1e-3) - 100.0).abs() < 1.0, "ω⁴ near 0");
    let mut prev: Option<(usize, f64)> = None;
    println!("P = {p}: the spurious root ω² = −ε of the inertial model on n segments");
    for n in [10usize, 25, 50, 100, 200, 400] {
        let model = Model::from_json(&beal_json(p, n, "inertial")).unwrap();
        let a = analyse(model, &AnalysisOptions::default()).unwrap();
        let c = compile(&a).unwrap();
        let mut ev = c.parts[0].evaluator::<Complex<f64>>();
        // Δ on the negative real axis (complex evaluation, imaginary part zero), by ln ε.
        let mut det = |t: f64| {
            let z = Complex::new(-(t.exp()), 0.0);
            ev.evaluate(z, Stage::Reduced).clone().determinant().re
        };
        let r = sign_changes(&mut det, (1e-9_f64).ln(), (1e2_f64).ln(), 400, 2);
        assert_eq!(r.len(), 1, "n = {n}: one root at ω² < 0, got {r:?}");
        let eps = r[0].exp();
        // The FE oracle on the same discrete model.
        let segs = (0..n)
            .map(|k| {
                let s = -p * (1.0 - (k as f64 + 0.5) / n as f64);
                FeSegment::new(1.0 / n as f64, 1.0, 1.0, s)
            })
            .collect();
        let mut fe = FeModel::new();
        fe.add_beam(
            FeBeam::new("beam", FeBoundary::Free, FeBoundary::Free, segs).with_axial_model(FeAxialModel::Inertial, p),
        );
        // (Up to 25 segments: beyond, ε is below what the FE can tell from its zero mode.)
        let fe_neg: Vec<f64> = if n <= 25 {
            let est = frequencies_with_error(&fe, &FeOptions::lowest(6, 4)).unwrap();
            est.non_real.iter().filter(|l| l.re < 0.0).map(|l| l.re).collect()
        } else {
            vec![-eps]
        };
        let order = prev.map_or(f64::NAN, |(n0, e0)| (e0 / eps).ln() / (n as f64 / n0 as f64).ln());
        println!(
            "  n = {n:>4}: ε = {eps:.6e} (order {order:.2}); FE: {}",
            if n <= 25 { format!("{fe_neg:?}") } else { "-".into() }
        );
        assert_eq!(fe_neg.len(), 1, "n = {n}: FE {fe_neg:?}");
        assert!(
            (fe_neg[0] + eps).abs() <= 1e-3 * eps,
            "n = {n}: FE {} vs −{eps}",
            fe_neg[0]
        );
        if prev.is_some() {
            assert!((1.9..=2.1).contains(&order), "n = {n}: order {order}");
        }
        prev = Some((n, eps));
    }
}

/// Mode shapes under the inertial model with a follower force: every pair of consecutive
/// samples is related by the `V`-state transfer matrix of the segment between them, except
/// the first pair, across which the follower acts as well (`V(0⁺) = V(0⁻) + T·Θ(0)`; the
/// sample at `x = 0` is the state before it). Checks that the stacked evaluator's node at the
/// thrust point carries the state inside the beam.
#[test]
fn mode_shapes_cross_the_follower_force() {
    use mstmm_elements::{Direction, FollowerForce};
    let (t, n) = (1.0, 4);
    // On a ground spring at mid-length and a rotational spring at the tail (a point element at
    // the thrust point too), so that the structure is stable (the thrust well below buckling:
    // at T = 8 this soft beam diverges under the dead and the inertial model alike).
    let seg = format!(r#"{{"length": {}, "EI": 1.0, "mass_per_length": 1.0}}"#, 1.0 / n as f64);
    let json = format!(
        r#"{{"beams": [{{"name": "beam", "start": "free", "end": "free", "thrust": {t},
              "segments": [{}]}}],
            "springs": [{{"stiffness": 4.0e4, "a": {{"beam": "beam", "x": 0.5}}}}],
            "rotational_springs": [{{"beam": "beam", "x": 0.0, "stiffness": 3.0e3}}]}}"#,
        vec![seg; n].join(", ")
    );
    let model = Model::from_json(&json).unwrap();
    let segs = model.beams[0].segments.clone();
    let mut solver = Solver::new(model, &AnalysisOptions::default()).unwrap();
    let sp = solver.solve(Target::Lowest(3)).unwrap();
    let follower = FollowerForce::new(t).unwrap().transfer::<f64>(Direction::Along);
    for mode in &sp.modes {
        let shape = solver.mode_shape(mode, 81).unwrap();
        let b = &shape.beams[0];
        let z = |i: usize| nalgebra::Vector4::new(b.y[i], b.theta[i], b.m[i], b.q[i]);
        let scale = (0..b.x.len()).map(|i| z(i).norm()).fold(0.0, f64::max);
        let mut worst: f64 = 0.0;
        for i in 0..b.x.len() - 1 {
            let (x0, x1) = (b.x[i], b.x[i + 1]);
            if x1 - x0 <= 0.0 {
                continue;
            }
            // Transfer across the segments between the two samples.
            let mut u = if i == 0 {
                follower
            } else {
                nalgebra::Matrix4::identity()
            };
            let mut start = 0.0;
            for s in &segs {
                let end = start + s.length();
                let (a, e) = (start.max(x0), end.min(x1));
                if e > a {
                    u = s.transfer_over(e - a, mode.omega * mode.omega) * u;
                }
                start = end;
            }
            worst = worst.max((u * z(i) - z(i + 1)).norm() / scale);
        }
        println!(
            "mode {} at {:.6} rad/s: worst sample-to-sample residual {worst:.2e}",
            mode.index, mode.omega
        );
        assert!(worst <= 1e-9, "mode {}: {worst:e}", mode.index);
        // Without the follower the first pair would not match.
        let mut u = nalgebra::Matrix4::identity();
        u = segs[0].transfer_over(b.x[1] - b.x[0], mode.omega * mode.omega) * u;
        assert!((u * z(0) - z(1)).norm() / scale > 1e-6 || z(0)[1].abs() < 1e-6 * scale);
    }
}

/// Whether the continuous beam's two lowest flexible frequencies are real at `p`: two sign
/// changes of the reference determinant below 75 rad/s (the third mode stays above 95 rad/s
/// for `P ≤ 120`); past the flutter load the pair has left the real axis.
fn reference_pair_is_real(p: f64) -> bool {
    sign_changes(&mut |w| beal_determinant(w, p), 1.0, 75.0, 6000, 3).len() == 2
}

/// The lowest flexible pair `(λ₁, λ₂)` of the 200-segment inertial model at `p` from the solver:
/// both real and stable below the flutter load, a conjugate pair (flutter) above it.
fn solver_pair(p: f64) -> (Complex<f64>, Complex<f64>) {
    let model = Model::from_json(&beal_json(p, 200, "inertial")).unwrap();
    let mut solver = Solver::new(model, &AnalysisOptions::default()).unwrap();
    let sp = solver
        .solve(Target::Lowest(4))
        .unwrap_or_else(|e| panic!("P = {p}: {e}"));
    for c in &sp.checks {
        assert_eq!(c.counted as usize, c.found, "P = {p}: {c:?}");
    }
    // Translation (ω = 0), the small spurious divergence of the discretisation (above), then
    // the flexible pair.
    let flexible: Vec<_> = sp
        .modes
        .iter()
        .filter(|m| !m.rigid_body && !matches!(m.stability, Stability::Divergence))
        .collect();
    assert!(flexible.len() >= 2, "P = {p}: {:?}", sp.modes);
    let (a, b) = (flexible[0], flexible[1]);
    let fa = matches!(a.stability, Stability::Flutter);
    let fb = matches!(b.stability, Stability::Flutter);
    assert_eq!(fa, fb, "P = {p}: one of the pair flutters, the other not");
    if fa {
        assert!((a.omega_sq_re - b.omega_sq_re).abs() <= 1e-8 * a.omega_sq_re.abs());
        assert!((a.omega_sq_im + b.omega_sq_im).abs() <= 1e-8 * a.omega_sq_im.abs());
    } else {
        assert!(matches!(a.stability, Stability::Stable) && matches!(b.stability, Stability::Stable));
    }
    (
        Complex::new(a.omega_sq_re, a.omega_sq_im),
        Complex::new(b.omega_sq_re, b.omega_sq_im),
    )
}

/// Bisection of a monotone switch on `[lo, hi]` (`f(lo)` false, `f(hi)` true) to `tol`.
fn switch_point(mut f: impl FnMut(f64) -> bool, mut lo: f64, mut hi: f64, tol: f64) -> f64 {
    assert!(!f(lo) && f(hi), "no switch in [{lo}, {hi}]");
    while hi - lo > tol {
        let mid = 0.5 * (lo + hi);
        if f(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Beal's flutter load: the two lowest flexible frequencies of the free–free beam under a
/// follower end thrust coalesce at `P ≈ 109.9·EI/L²` and leave the real axis as a complex pair.
/// The continuous reference (power series, above) must give Beal's value (to his precision).
/// The solver's pair on 200 inertial segments: the discriminant `d(P) = (λ₂ − λ₁)²` (positive
/// while the pair is real, `−4·(Im λ)²` once it is complex, smooth through the coalescence)
/// from solves on both sides, its zero by a quadratic fit; within 0.5 % of the reference. The
/// pair must be real at the two loads below and complex at the two above.
#[test]
fn flutter_load_of_beals_beam() {
    let reference = switch_point(|p| !reference_pair_is_real(p), 100.0, 120.0, 1e-3);
    println!("continuous beam: the pair leaves the real axis at P = {reference:.4}");
    // Beal's 109.9 came from a modal (Galerkin) approximation; later exact solutions of the
    // same equation give 109.69 (the series here: 109.689). Within 0.25 of Beal's value.
    assert!((reference - 109.9).abs() < 0.25, "reference flutter load {reference}");
    let loads = [104.0, 107.0, 112.0, 115.0];
    let mut d = Vec::new();
    for &p in &loads {
        let (a, b) = solver_pair(p);
        let disc = (b - a) * (b - a);
        println!("  P = {p}: λ = {a}, {b}; (λ₂ − λ₁)² = {:.6e}", disc.re);
        assert!(disc.im.abs() <= 1e-6 * disc.re.abs());
        assert_eq!(
            disc.re > 0.0,
            p < reference,
            "P = {p}: the pair is real below the flutter load only"
        );
        d.push(disc.re);
    }
    // Least-squares quadratic d(P) ≈ c₀ + c₁·t + c₂·t², t = P − 110; its root near t = 0.
    let t: Vec<f64> = loads.iter().map(|p| p - 110.0).collect();
    let mut ata = nalgebra::Matrix3::<f64>::zeros();
    let mut atb = nalgebra::Vector3::<f64>::zeros();
    for (ti, di) in t.iter().zip(&d) {
        let row = nalgebra::Vector3::new(1.0, *ti, ti * ti);
        ata += row * row.transpose();
        atb += row * *di;
    }
    let c = ata.lu().solve(&atb).unwrap();
    let mut root = 0.0;
    for _ in 0..50 {
        root -= (c[0] + c[1] * root + c[2] * root * root) / (c[1] + 2.0 * c[2] * root);
    }
    let solver = 110.0 + root;
    let rel = (solver - reference).abs() / reference;
    println!(
        "solver, 200 inertial segments: flutter at P = {solver:.4} ({:.3} % from the reference)",
        100.0 * rel
    );
    assert!(rel < 5e-3, "solver {solver} vs reference {reference}");
}
