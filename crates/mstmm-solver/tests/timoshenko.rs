//! Timoshenko segments (shear stiffness `κGA` and rotary inertia `ρI`) through the whole
//! solver, against independent references:
//!
//! - the uniform pinned–pinned beam's closed-form frequency equation, both branches of its
//!   spectrum (the second one above the cut-off `√(κGA/ρI)`), under tension, none and
//!   compression, on seeded random thick beams, every root found and certified;
//! - the same beams in the FE oracle's interdependent Timoshenko element (an independent
//!   discretisation of the same physics: it converges to the closed form too);
//! - (random models with Timoshenko segments against the FE oracle under each axial-load
//!   model are in `fe_oracle.rs`);
//! - the Euler–Bernoulli limit (`κGA → ∞`, `ρI → 0`).

use mstmm_fem::{frequencies_with_error, FeOptions};
use mstmm_solver::{Solver, Spectrum, Target};
use mstmm_testkit::fe::{fe_model, within};
use mstmm_testkit::random::{log_uniform, uniform};
use mstmm_testkit::spectra::timoshenko_pinned_pinned;
use mstmm_topology::{AnalysisOptions, Model, ValidModel};

/// A model of one beam from JSON pieces: `segments` is the JSON array's contents.
fn beam_model(start: &str, end: &str, segments: &str, extra: &str) -> ValidModel {
    Model::from_json(&format!(
        r#"{{"beams": [{{"name": "b", "start": "{start}", "end": "{end}", "segments": [{segments}]{extra}}}]}}"#
    ))
    .unwrap_or_else(|e| panic!("{e}: {segments}"))
}

/// A uniform pinned–pinned Timoshenko beam of one segment.
fn pinned_pinned(l: f64, ei: f64, m: f64, s: f64, g: f64, j: f64) -> ValidModel {
    beam_model(
        "pinned",
        "pinned",
        &format!(
            r#"{{"length": {l}, "EI": {ei}, "mass_per_length": {m}, "axial_force": {s},
                "shear_stiffness": {g}, "rotary_inertia": {j}}}"#
        ),
        "",
    )
}

fn solve(model: &ValidModel, target: Target) -> Spectrum {
    let mut solver = Solver::new(model.clone(), &AnalysisOptions::default()).unwrap();
    let sp = solver.solve(target).unwrap();
    for c in &sp.checks {
        assert_eq!(c.counted as usize, c.found, "completeness check");
    }
    sp
}

/// A random thick beam: `(l, EI, m̄, κGA, ρI)` of a solid section with slenderness
/// `l/r` from 8 to 60 (`r` the radius of gyration; `κGA ≈ 0.33·EI/r²`, `ρI = m̄·r²`).
fn random_thick_beam(rng: &mut fastrand::Rng) -> (f64, f64, f64, f64, f64) {
    let l = log_uniform(rng, 0.5, 20.0);
    let ei = log_uniform(rng, 1e4, 1e10);
    let m = log_uniform(rng, 1.0, 2e3);
    let r = l / uniform(rng, 8.0, 60.0);
    (l, ei, m, uniform(rng, 0.2, 0.5) * ei / (r * r), m * r * r)
}

/// The lowest `count` roots of the closed form, both branches and the shear mode merged.
fn closed_form(l: f64, ei: f64, m: f64, g: f64, j: f64, s: f64, count: usize) -> Vec<f64> {
    let mut all: Vec<f64> = (0..=count)
        .flat_map(|n| timoshenko_pinned_pinned(n, l, ei, m, g, j, s))
        .collect();
    all.sort_by(f64::total_cmp);
    all.truncate(count);
    all
}

#[test]
fn pinned_pinned_thick_beams_match_both_branches_of_the_closed_form() {
    let mut rng = fastrand::Rng::with_seed(0x71a0);
    let (mut worst, mut second_branch) = (0.0_f64, 0);
    for case in 0..24 {
        let (l, ei, m, g, j) = random_thick_beam(&mut rng);
        let euler = std::f64::consts::PI.powi(2) * ei / (l * l);
        // The first mode's buckling load of the Timoshenko beam: P = P_E/(1 + P_E/κGA).
        let buckling = euler / (1.0 + euler / g);
        let s = match case % 3 {
            0 => 0.0,
            1 => uniform(&mut rng, 0.0, 5.0) * euler,
            // (Within the certified region's reach: |S| ≤ 0.85·κGA·27/70.)
            _ => -uniform(&mut rng, 0.0, 0.8) * buckling.min(0.3 * g),
        };
        let model = pinned_pinned(l, ei, m, s, g, j);
        let want = closed_form(l, ei, m, g, j, s, 12);
        let cutoff = (g / j).sqrt();
        second_branch += want.iter().filter(|&&w| w > cutoff).count();
        let sp = solve(&model, Target::Lowest(12));
        let got: Vec<f64> = sp.modes.iter().map(|m| m.omega).collect();
        assert_eq!(got.len(), 12, "case {case}");
        for (k, (g, w)) in got.iter().zip(&want).enumerate() {
            let rel = (g - w).abs() / w;
            worst = worst.max(rel);
            assert!(rel < 1e-9, "case {case} (S = {s}) mode {}: {g} vs {w} ({rel:e})", k + 1);
        }
    }
    eprintln!("pinned–pinned Timoshenko: worst relative error {worst:e}; {second_branch} roots above the cut-off");
    assert!(second_branch >= 10, "the cases reach the second branch");
}

#[test]
fn fe_oracle_timoshenko_element_converges_to_the_closed_form() {
    // The FE oracle's element is an independent discretisation: it must reach the closed
    // form within its own (Richardson) error estimate, so that it can judge the models below.
    let mut rng = fastrand::Rng::with_seed(0x71a1);
    for case in 0..6 {
        let (l, ei, m, g, j) = random_thick_beam(&mut rng);
        let s = if case % 2 == 0 { 0.0 } else { 2.0 * ei / (l * l) };
        let model = pinned_pinned(l, ei, m, s, g, j);
        let fe = frequencies_with_error(&fe_model(&model), &FeOptions::lowest(8, 48)).unwrap();
        let want = closed_form(l, ei, m, g, j, s, 8);
        for (k, (f, w)) in fe.modes.iter().zip(&want).enumerate() {
            assert!(
                within(f.omega, f.error, *w, 0.0),
                "case {case} mode {}: FE {} ± {} vs {w}",
                k + 1,
                f.omega,
                f.error
            );
        }
    }
}

#[test]
fn stiff_shear_and_small_rotary_inertia_approach_euler_bernoulli() {
    // A cantilever: the Timoshenko frequencies converge to the Euler–Bernoulli ones
    // (β_n² √(EI/m̄l⁴), the closed form) as κGA → ∞ and ρI → 0, the gap falling in proportion.
    let (l, ei, m): (f64, f64, f64) = (4.0, 2.0e6, 30.0);
    let eb = |n: usize| {
        let b = mstmm_testkit::spectra::cantilever_beta(n);
        b * b * (ei / (m * l.powi(4))).sqrt()
    };
    let mut gaps = Vec::new();
    for f in [1e2, 1e3, 1e4] {
        let (g, j) = (f * ei / (l * l), m * l * l / (f * 100.0));
        let model = beam_model(
            "clamped",
            "free",
            &format!(
                r#"{{"length": {l}, "EI": {ei}, "mass_per_length": {m}, "shear_stiffness": {g}, "rotary_inertia": {j}}}"#
            ),
            "",
        );
        let sp = solve(&model, Target::Lowest(4));
        let gap = (1..=4)
            .map(|n| (eb(n) - sp.modes[n - 1].omega) / eb(n))
            .fold(0.0_f64, f64::max);
        // Shear and rotary inertia only soften: every Timoshenko frequency is below its
        // Euler–Bernoulli value.
        assert!(gap > 0.0, "{gap}");
        gaps.push(gap);
    }
    assert!(gaps[1] < 0.25 * gaps[0] && gaps[2] < 0.15 * gaps[1], "{gaps:?}");
}
