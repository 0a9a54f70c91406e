//! Natural frequencies and mode shapes of single beams against closed-form solutions, to
//! 1e-10 relative: the uniform free–free beam (`cosh λL cos λL = 1`), the clamped–free beam
//! (`cosh λL cos λL = −1`), and the pinned–pinned beam under tension and compression
//! (`ω_n = (nπ/L)²·√(EI/m̄)·√(1 + S L²/(n²π² EI))`), on seeded random beams, some split into
//! several identical segments.
//!
//! Every mode is checked to 1e-10, up to λL ≈ 30: the condensed transfer matrix would lose
//! precision like `ε·cosh(λL)` there (its 2×2 minors cancel down to `O(cosh λL)`), and the
//! solver switches to the stacked formulation, whose short sub-pieces keep full precision
//! (docs/theory.md, section 9.2).

use mstmm_solver::{Solver, Target};
use mstmm_testkit::models::uniform_beam;
use mstmm_topology::{AnalysisOptions, BoundaryCondition, Model};
use std::f64::consts::PI;

/// Roots of `cosh x cos x = sign`, by Newton from `(k + ½)π`.
fn beam_roots(sign: f64, count: usize) -> Vec<f64> {
    let mut out = Vec::new();
    let mut k = if sign > 0.0 { 1 } else { 0 };
    while out.len() < count {
        let mut x = (k as f64 + 0.5) * PI;
        for _ in 0..100 {
            // g(x) = cos x − sign/cosh x, well scaled for large x.
            let g = x.cos() - sign / x.cosh();
            let dg = -x.sin() + sign * x.sinh() / x.cosh().powi(2);
            let dx = g / dg;
            x -= dx;
            if dx.abs() < 1e-15 * x {
                break;
            }
        }
        out.push(x);
        k += 1;
    }
    out
}

fn beam(start: BoundaryCondition, end: BoundaryCondition, l: f64, ei: f64, m: f64, s: f64, pieces: usize) -> Model {
    uniform_beam("single beam", start, end, [l, ei, m], Some(s), pieces)
}

/// The tolerance of every mode.
const TOL: f64 = 1e-10;

#[track_caller]
fn assert_rel(got: f64, want: f64, tol: f64, what: &str) {
    let rel = (got - want).abs() / want.abs();
    assert!(rel <= tol, "{what}: got {got}, want {want}, relative error {rel:e}");
}

fn solve(model: Model, target: Target) -> (Vec<f64>, Vec<bool>) {
    let mut solver = Solver::new(model.validate().unwrap(), &AnalysisOptions::default()).unwrap();
    let sp = solver.solve(target).unwrap();
    for c in &sp.checks {
        assert_eq!(c.counted as usize, c.found, "completeness check");
    }
    (
        sp.modes.iter().map(|m| m.omega).collect(),
        sp.modes.iter().map(|m| m.rigid_body).collect(),
    )
}

/// A random uniform beam: length 0.5 to 20.5 m, `EI` 10² to 10¹⁰ N·m², `m̄` 1 to 2001 kg/m.
fn random_beam(rng: &mut fastrand::Rng) -> (f64, f64, f64) {
    (
        rng.f64() * 20.0 + 0.5,
        10f64.powf(rng.f64() * 8.0 + 2.0),
        rng.f64() * 2000.0 + 1.0,
    )
}

#[test]
fn free_free_uniform_beam() {
    let roots = beam_roots(1.0, 9);
    // The rounded values.
    for (r, want) in roots.iter().zip([4.730041, 7.853205, 10.995608, 14.137165]) {
        assert!((r - want).abs() < 1e-6);
    }
    let mut rng = fastrand::Rng::with_seed(11);
    for case in 0..12 {
        let (l, ei, m) = random_beam(&mut rng);
        let pieces = 1 + case % 4;
        let (w, rigid) = solve(
            beam(BoundaryCondition::Free, BoundaryCondition::Free, l, ei, m, 0.0, pieces),
            Target::Lowest(11),
        );
        assert!(rigid[0] && rigid[1] && !rigid[2], "two rigid-body modes first");
        for (k, r) in roots.iter().enumerate() {
            let want = (r / l).powi(2) * (ei / m).sqrt();
            assert_rel(w[2 + k], want, TOL, &format!("free-free case {case} mode {}", k + 1));
        }
    }
}

#[test]
fn clamped_free_uniform_beam() {
    let roots = beam_roots(-1.0, 9);
    for (r, want) in roots.iter().zip([1.8751041, 4.6940911, 7.8547574]) {
        assert!((r - want).abs() < 1e-6);
    }
    let mut rng = fastrand::Rng::with_seed(12);
    for case in 0..12 {
        let (l, ei, m) = random_beam(&mut rng);
        let (start, end) = if case % 2 == 0 {
            (BoundaryCondition::Clamped, BoundaryCondition::Free)
        } else {
            (BoundaryCondition::Free, BoundaryCondition::Clamped)
        };
        let (w, rigid) = solve(beam(start, end, l, ei, m, 0.0, 1 + case % 3), Target::Lowest(9));
        assert!(rigid.iter().all(|r| !r));
        for (k, r) in roots.iter().enumerate() {
            assert_rel(
                w[k],
                (r / l).powi(2) * (ei / m).sqrt(),
                TOL,
                &format!("clamped-free case {case}"),
            );
        }
    }
}

#[test]
fn pinned_pinned_beam_in_tension_and_compression() {
    let mut rng = fastrand::Rng::with_seed(13);
    for case in 0..24 {
        let (l, ei, m) = random_beam(&mut rng);
        let euler = PI * PI * ei / (l * l);
        // From 0.9 of the Euler load in compression to 3 times it in tension; S = 0 exactly once.
        let s = if case == 0 {
            0.0
        } else {
            euler * (rng.f64() * 3.9 - 0.9)
        };
        let (w, _) = solve(
            beam(
                BoundaryCondition::Pinned,
                BoundaryCondition::Pinned,
                l,
                ei,
                m,
                s,
                1 + case % 4,
            ),
            Target::Lowest(6),
        );
        for n in 1..=6 {
            let nf = n as f64;
            let want = (nf * PI / l).powi(2) * (ei / m).sqrt() * (1.0 + s * l * l / (nf * nf * PI * PI * ei)).sqrt();
            assert_rel(
                w[n - 1],
                want,
                TOL,
                &format!("pinned-pinned case {case}, S = {s}, mode {n}"),
            );
        }
    }
}

#[test]
fn up_to_omega_max_finds_the_same_roots() {
    let (l, ei, m, s) = (3.0, 2.0e5, 7.0, -1.0e5);
    let (w, _) = solve(
        beam(BoundaryCondition::Pinned, BoundaryCondition::Pinned, l, ei, m, s, 2),
        Target::UpTo(2000.0),
    );
    let want: Vec<f64> = (1..)
        .map(|n| {
            let nf = n as f64;
            (nf * PI / l).powi(2) * (ei / m).sqrt() * (1.0 + s * l * l / (nf * nf * PI * PI * ei)).sqrt()
        })
        .take_while(|&x| x <= 2000.0)
        .collect();
    assert_eq!(w.len(), want.len());
    for (g, e) in w.iter().zip(&want) {
        assert_rel(*g, *e, TOL, "UpTo");
    }
}

#[test]
fn pinned_pinned_mode_shapes_are_mass_normalised_sines() {
    let (l, ei, m, s) = (2.5, 3.0e4, 4.0, 2.0e4);
    let model = beam(BoundaryCondition::Pinned, BoundaryCondition::Pinned, l, ei, m, s, 3);
    let mut solver = Solver::new(model.validate().unwrap(), &AnalysisOptions::default()).unwrap();
    let sp = solver.solve(Target::Lowest(3)).unwrap();
    for (n, mode) in sp.modes.iter().enumerate() {
        let shape = solver.mode_shape(mode, 41).unwrap();
        let b = &shape.beams[0];
        let k = (n + 1) as f64 * PI / l;
        let amp = (2.0 / (m * l)).sqrt();
        // The sign rule: the first sample within 1e-6 of the largest |Y| is positive (mode 2's
        // two peaks tie: the one at L/4 comes first).
        let peak = b.y.iter().fold(0.0_f64, |a, y| a.max(y.abs()));
        let i = b.y.iter().position(|y| y.abs() >= (1.0 - 1e-6) * peak).unwrap();
        assert!(b.y[i] > 0.0);
        let peak_sign = (k * b.x[i]).sin().signum();
        for (x, y) in b.x.iter().zip(&b.y) {
            let want = peak_sign * amp * (k * x).sin();
            assert!(
                (y - want).abs() < 1e-7 * amp,
                "mode {} at x = {x}: {y} vs {want}",
                n + 1
            );
        }
        // Θ = Y', M = EI Y''.
        for ((x, th), mm) in b.x.iter().zip(&b.theta).zip(&b.m) {
            assert!((th - peak_sign * amp * k * (k * x).cos()).abs() < 1e-7 * amp * k);
            assert!((mm + peak_sign * ei * amp * k * k * (k * x).sin()).abs() < 1e-7 * ei * amp * k * k);
        }
    }
}
