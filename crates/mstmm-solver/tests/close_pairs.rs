//! Close pairs and double roots against a closed-form solution: two identical pinned–pinned
//! beams joined at mid-span by a soft spring `K`.
//!
//! In the in-phase modes the spring is not stretched: `β_n L = nπ`, `ω = β_n²·√(EI/m̄)`. In the
//! out-of-phase modes of even `n` mid-span is a node: the same frequency again (a double root,
//! exact). In those of odd `n` each beam feels `2K` at mid-span; by symmetry a half beam
//! `0 ≤ x ≤ a = L/2`, pinned at `0`, with `w'(a) = 0` and `EI·w'''(a) = K·w(a)` (half of `2K`
//! on each half), has `w = A sin βx + B sinh βx` and
//!
//! `tan βa − tanh βa = −2·EI·β³ / K`,
//!
//! whose root just above `βa = nπ/2` is `βa = nπ/2 + t` with `cot t = 2EIβ³/K − tanh βa`
//! (solved for `t` by fixed-point steps, to full relative precision however small `t` is).
//! The split `Δλ/λ ≈ 4KL³/(n⁴π⁴EI)` spans `10⁻¹⁰` to `10⁻³` over the seeded springs: pairs
//! that the sign of `Δ` separates, pairs closer than its rounding (the resolvent's projection
//! or the contour resolves them), and pairs merged as one double root within its error.

use mstmm_solver::{Solver, Target};
use mstmm_topology::{AnalysisOptions, Model, ValidModel};
use std::f64::consts::PI;

fn model(l: f64, ei: f64, m: f64, k: f64) -> ValidModel {
    let beam = |name: &str| {
        format!(
            r#"{{"name": "{name}", "start": "pinned", "end": "pinned",
                 "segments": [{{"length": {l:e}, "EI": {ei:e}, "mass_per_length": {m:e}}}]}}"#
        )
    };
    let json = format!(
        r#"{{"name": "two pinned beams, soft mid-span spring",
             "beams": [{}, {}],
             "springs": [{{"name": "k", "stiffness": {k:e},
                           "a": {{"beam": "a", "x": {h:e}}}, "b": {{"beam": "b", "x": {h:e}}}}}]}}"#,
        beam("a"),
        beam("b"),
        h = 0.5 * l
    );
    Model::from_json(&json).expect("the model reads")
}

/// The lowest `count` natural frequencies (rad/s, ascending, with multiplicity).
fn reference(l: f64, ei: f64, m: f64, k: f64, count: usize) -> Vec<f64> {
    let c = (ei / m).sqrt();
    let mut out = Vec::new();
    for n in 1..=count {
        let in_phase = (n as f64 * PI / l).powi(2) * c;
        out.push(in_phase);
        if n % 2 == 0 {
            out.push(in_phase);
        } else {
            let a = 0.5 * l;
            let x0 = n as f64 * PI / 2.0;
            let mut t = 0.0_f64;
            for _ in 0..60 {
                let x = x0 + t;
                let beta = x / a;
                t = (1.0 / (2.0 * ei * beta.powi(3) / k - x.tanh())).atan();
            }
            out.push(((x0 + t) / a).powi(2) * c);
        }
    }
    out.sort_by(f64::total_cmp);
    out.truncate(count);
    out
}

#[test]
fn close_pairs_and_double_roots_of_two_beams_on_a_soft_spring() {
    let mut rng = fastrand::Rng::with_seed(20261222);
    for case in 0..12 {
        let l = 0.5 + rng.f64() * 2.0;
        let ei = 10f64.powf(1.0 + 4.0 * rng.f64());
        let m = 10f64.powf(-1.0 + 2.0 * rng.f64());
        // K·L³/EI from 1e-8 to 1e-1: splits of mode 1 from 4e-10 to 4e-3.
        let kappa = 10f64.powf(-8.0 + 7.0 * rng.f64());
        let k = kappa * ei / l.powi(3);
        let count = 10;
        let expected = reference(l, ei, m, k, count);
        let valid = model(l, ei, m, k);
        let mut solver = Solver::new(valid, &AnalysisOptions::default()).expect("the solver builds");
        let spectrum = solver.solve(Target::Lowest(count)).expect("the solve succeeds");
        let check = &spectrum.checks[0];
        assert_eq!(check.counted as usize, check.found, "case {case}: the count agrees");
        let got: Vec<(f64, f64)> = spectrum.modes.iter().map(|m| (m.omega, m.error)).take(count).collect();
        assert_eq!(got.len(), count, "case {case}");
        for (i, (&(w, e), &r)) in got.iter().zip(&expected).enumerate() {
            // Within the error estimate (and the rounding of ω): the estimate must not
            // understate the error, also for members of a pair merged into a double root.
            let tolerance = 2.0 * e + 4e-14 * r;
            assert!(
                (w - r).abs() <= tolerance,
                "case {case} (K L³/EI = {kappa:.1e}), mode {i}: {w:.15e} against {r:.15e} \
                 (difference {:.1e}, error estimate {e:.1e})",
                (w - r).abs()
            );
            assert!(
                e <= 1e-10 * r,
                "case {case} (L {l}, EI {ei}, m̄ {m}, K {k}), mode {i} at {w}: error estimate {e:.1e} above 1e-10"
            );
        }
    }
}
