//! MSTMM against the independent finite-element oracle (crates/mstmm-fem: Hermite cubics,
//! consistent mass and geometric stiffness, the Q = EI·Y''' end terms, Richardson
//! extrapolation of two meshes) on seeded random models: chains, trees and loops; mixed
//! boundary conditions; springs between beams (also on one beam) and to ground; lumped masses
//! with rotary inertia; rotational springs to ground; uniform tension or compression and
//! thrust distributions (Eq. 6). The first ten natural frequencies must agree within the FE's
//! own error estimate, with the same number of rigid-body modes and no missed or extra root.
//! The test prints the worst relative difference. The booster is compared the same way.

use mstmm_fem::{frequencies_with_error, FeOptions};
use mstmm_solver::{Solver, Target};
use mstmm_topology::{AnalysisOptions, Model, ValidModel};

use mstmm_testkit::fe::{allowance, fe_model};
use mstmm_testkit::models::{model_strategy, random_model, Options};

/// What a comparison found.
enum Outcome {
    /// The frequencies agree: the worst relative difference and the worst ratio to the bound.
    Agree(f64, f64),
    /// They agree, but the FE also finds a root at `ω² < 0` that the solver's counting box
    /// (`Re ω² ≥ −ω₁²/4`) does not reach: the divergence is missed (a known limit of the
    /// current solver).
    AgreeMissedDivergence(f64, f64),
    /// The FE oracle gives no estimate: not counted.
    NoFe,
    /// The solver refuses the model with a root at `ω² < 0`, and the FE finds a negative
    /// eigenvalue too (a static instability: the dead model on a free beam under compression,
    /// or the inertial model's discretisation, see `beal_follower.rs`).
    BothUnstable(f64),
}

/// Compares the first `n` frequencies; returns the worst relative difference, or `None` when
/// the FE oracle itself cannot give an estimate (its two meshes disagree on the number of zero
/// modes, or its iteration does not converge): the model is then not counted.
fn compare(model: &ValidModel, n: usize, label: &str, refusal_allowed: bool) -> Outcome {
    compare_on(model, n, 12, label, refusal_allowed)
}

/// [`compare`] with the FE mesh of `elements` elements per piece (and its halves).
fn compare_on(model: &ValidModel, n: usize, elements: usize, label: &str, refusal_allowed: bool) -> Outcome {
    let mut solver = Solver::new(model.clone(), &AnalysisOptions::default()).unwrap();
    let fe = frequencies_with_error(&fe_model(model), &FeOptions::lowest(n + 2, elements));
    // A static instability: refused by the solver of this branch ("ω² < 0" in the error), or,
    // by a solver that reports such roots, returned as a mode at `ω = 0` that is not a
    // rigid-body mode. Either way the FE must see a negative eigenvalue too.
    let unstable = |what: String| -> Outcome {
        let fe = fe
            .as_ref()
            .unwrap_or_else(|fe_e| panic!("{label}: unstable ({what}) and FE fails ({fe_e})"));
        let negative = fe
            .non_real
            .iter()
            .filter(|l| l.re < 0.0 && l.im.abs() <= 1e-6 * l.norm())
            .map(|l| l.re)
            .fold(f64::INFINITY, f64::min);
        assert!(
            negative < 0.0,
            "{label}: the solver finds a static instability ({what}) but the FE has no negative eigenvalue: {:?}",
            fe.non_real
        );
        Outcome::BothUnstable(negative)
    };
    let sp = match solver.solve(Target::Lowest(n)) {
        Ok(sp) if refusal_allowed && sp.modes.iter().any(|m| m.omega == 0.0 && !m.rigid_body) => {
            return unstable("a reported root at ω² < 0".into());
        }
        Ok(sp) => sp,
        Err(e) if refusal_allowed && e.to_string().contains("ω² < 0") => return unstable(e.to_string()),
        Err(e) => panic!("{label}: {e}\n{:?}", model.spec),
    };
    for c in &sp.checks {
        assert_eq!(c.counted as usize, c.found, "{label}: completeness");
    }
    let fe = match fe {
        Ok(fe) => fe,
        Err(e) => {
            println!("{label}: FE oracle gives no estimate ({e}); not counted");
            return Outcome::NoFe;
        }
    };
    // A negative FE eigenvalue below the solver's counting box (`Re ω² ≥ −ω₁²/4`) is a static
    // instability the current solver does not see: reported, and the real modes compared.
    let missed: Vec<f64> = fe
        .non_real
        .iter()
        .filter(|l| l.im == 0.0 && l.re < 0.0)
        .map(|l| l.re)
        .collect();
    assert!(
        fe.non_real.len() == missed.len() && (missed.is_empty() || refusal_allowed),
        "{label}: FE has complex eigenvalues {:?}; MSTMM {:?}",
        fe.non_real,
        sp.modes.iter().map(|m| m.omega).collect::<Vec<_>>()
    );
    if !missed.is_empty() {
        println!("{label}: FE eigenvalue(s) {missed:?} at ω² < 0 outside the solver's counting box");
    }
    // Rigid-body modes are compared like the others: the FE reports a zero mode with an
    // error bound from its rounding level, so a very low flexible mode that the FE cannot
    // tell from zero is still consistent, and a mismatch beyond the bounds fails.
    assert_eq!(sp.modes.len(), n, "{label}: number of modes");
    assert!(fe.modes.len() >= n, "{label}: FE modes");
    let mut worst = 0.0_f64;
    let mut worst_ratio = 0.0_f64;
    for (k, (t, f)) in sp.modes.iter().zip(&fe.modes).enumerate() {
        if t.rigid_body && f.omega == 0.0 {
            continue;
        }
        let diff = (t.omega - f.omega).abs();
        // Within the two methods' own error estimates: the FE's (two meshes, Richardson) and
        // MSTMM's (rounding noise of Δ at the root, which grows like ε·cosh Σβl), three times
        // their sum, plus a floor of 1e-9 relative, capped at 1e-4 relative (the test kit's
        // rule; the seeded models' worst difference is 7.1e-5, dead model 140).
        let tol = allowance(t.error, f.error, f.omega);
        assert!(
            diff <= tol,
            "{label}: mode {}: MSTMM {} ± {} vs FE {} ± {} (difference {diff:e})\n{:?}",
            k + 1,
            t.omega,
            t.error,
            f.omega,
            f.error,
            model.spec
        );
        worst_ratio = worst_ratio.max(diff / tol);
        if f.omega > 0.0 && t.omega > 0.0 {
            worst = worst.max(diff / f.omega);
        }
    }
    if missed.is_empty() {
        Outcome::Agree(worst, worst_ratio)
    } else {
        Outcome::AgreeMissedDivergence(worst, worst_ratio)
    }
}

/// 200 seeded random models under `axial_model` against the FE oracle under the same model;
/// with `refusal_allowed`, a model the solver refuses as statically unstable counts only if
/// the FE finds a negative eigenvalue too. Returns (compared, refused).
fn random_models_agree_with_fe(axial_model: &str, seed: u64, refusal_allowed: bool) -> (usize, usize) {
    let mut rng = fastrand::Rng::with_seed(seed);
    let mut worst = (0.0, 0);
    let mut worst_ratio = 0.0_f64;
    let mut median_pool = Vec::new();
    let (mut n_models, mut skipped, mut refused, mut missed, mut index) = (0, 0, 0, 0, 0);
    while n_models + refused < 200 {
        let spec = random_model(&mut rng, &Options::oracle(axial_model));
        let Ok(model) = spec.validate() else { continue };
        let label = format!("{axial_model}: random model {index}");
        let outcome = compare(&model, 10, &label, refusal_allowed);
        match outcome {
            Outcome::Agree(w, r) | Outcome::AgreeMissedDivergence(w, r) => {
                if matches!(outcome, Outcome::AgreeMissedDivergence(..)) {
                    missed += 1;
                }
                if w > worst.0 {
                    worst = (w, index);
                }
                worst_ratio = worst_ratio.max(r);
                median_pool.push(w);
                n_models += 1;
            }
            Outcome::NoFe => skipped += 1,
            Outcome::BothUnstable(_) => refused += 1,
        }
        index += 1;
    }
    assert!(skipped <= 10, "{axial_model}: the FE oracle failed on {skipped} models");
    median_pool.sort_by(f64::total_cmp);
    println!(
        "{axial_model}: median over models of the worst relative difference: {:e}; largest difference in units \
         of the combined error bound: {worst_ratio:.3}",
        median_pool[median_pool.len() / 2]
    );
    println!(
        "{axial_model}: worst relative difference MSTMM vs FE over {n_models} models: {:e} (model {}); \
         {skipped} model(s) without an FE estimate; {refused} refused as statically unstable by both; \
         {missed} compared with an FE root at ω² < 0 the solver's box does not reach",
        worst.0, worst.1
    );
    (n_models, refused)
}

/// Makes about two thirds of the segments of `spec` Timoshenko segments: shear stiffness
/// `κGA = f·EI/r²` (`f` 0.2 to 0.5) and rotary inertia `ρI = m̄·r²`, the radius of gyration `r`
/// a tenth to a fortieth of the segment's beam, drawn from `rng` (the models' own draws are
/// unchanged); a few get only one of the two.
fn with_timoshenko_segments(spec: &mut Model, rng: &mut fastrand::Rng) {
    for beam in &mut spec.beams {
        let length: f64 = beam.segments.iter().map(|s| s.length).sum();
        for s in &mut beam.segments {
            let r = length / (10.0 + 30.0 * rng.f64());
            match rng.usize(0..6) {
                0 | 1 => {}
                2 => s.rotary_inertia = Some(s.mass_per_length * r * r),
                3 => s.shear_stiffness = Some((0.2 + 0.3 * rng.f64()) * s.ei / (r * r)),
                _ => {
                    s.shear_stiffness = Some((0.2 + 0.3 * rng.f64()) * s.ei / (r * r));
                    s.rotary_inertia = Some(s.mass_per_length * r * r);
                }
            }
        }
    }
}

/// Seeded random models with Timoshenko segments under every axial model, against the FE
/// oracle's Timoshenko element (three meshes, two-level Richardson).
#[test]
fn random_models_with_timoshenko_segments_agree_with_fe() {
    let mut rng = fastrand::Rng::with_seed(2031);
    let mut shear_rng = fastrand::Rng::with_seed(2032);
    let (mut compared, mut refused, mut skipped, mut index) = (0, 0, 0, 0);
    let mut worst = 0.0_f64;
    while compared + refused < 90 {
        let axial = ["seed", "inertial", "dead"][index % 3];
        let mut spec = random_model(&mut rng, &Options::oracle(axial));
        with_timoshenko_segments(&mut spec, &mut shear_rng);
        index += 1;
        let Ok(model) = spec.validate() else { continue };
        let label = format!("timoshenko ({axial}): random model {index}");
        match compare(&model, 8, &label, axial != "seed") {
            Outcome::Agree(w, _) | Outcome::AgreeMissedDivergence(w, _) => {
                worst = worst.max(w);
                compared += 1;
            }
            Outcome::NoFe => skipped += 1,
            Outcome::BothUnstable(_) => refused += 1,
        }
    }
    println!(
        "timoshenko: worst relative difference MSTMM vs FE over {compared} models: {worst:e}; {refused} refused as \
         statically unstable by both; {skipped} without an FE estimate"
    );
    assert!(compared >= 60 && skipped <= 5, "{compared} compared, {skipped} skipped");
}

#[test]
fn two_hundred_random_models_agree_with_fe() {
    // The seed's convention: the models and numbers of the test before the axial model existed.
    let (compared, refused) = random_models_agree_with_fe("seed", 2026, false);
    assert_eq!((compared, refused), (200, 0));
}

#[test]
fn two_hundred_random_models_agree_with_fe_inertial() {
    let (compared, refused) = random_models_agree_with_fe("inertial", 2029, true);
    assert!(
        compared >= 150,
        "inertial: only {compared} compared ({refused} refused)"
    );
}

#[test]
fn two_hundred_random_models_agree_with_fe_dead() {
    let (compared, refused) = random_models_agree_with_fe("dead", 2028, true);
    assert!(compared >= 100, "dead: only {compared} compared ({refused} refused)");
}

proptest::proptest! {
    // A fixed seed keeps CI reproducible; a failure is shrunk and printed, not persisted.
    #![proptest_config(proptest::test_runner::Config {
        cases: 24,
        rng_seed: proptest::test_runner::RngSeed::Fixed(2026),
        failure_persistence: None,
        ..Default::default()
    })]

    /// The same comparison on models from the test kit's strategy: a disagreement shrinks to
    /// a small model (fewer beams, segments and springs) before it is reported. The FE mesh
    /// is four times finer than the seeded test's: a beam without attachments is one piece,
    /// and 12 elements leave its tenth mode 8e-4 off, past the agreement rule's cap.
    #[test]
    fn shrinkable_random_models_agree_with_fe(spec in model_strategy(Options::oracle("seed"))) {
        if let Ok(model) = spec.validate() {
            let _ = compare_on(&model, 10, 48, "strategy model", false);
        }
    }
}

#[test]
fn booster_agrees_with_fe() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/models/triple_beam_booster.json"
    ))
    .unwrap();
    let Outcome::Agree(w, r) = compare(&Model::from_json(&text).unwrap(), 20, "booster", false) else {
        panic!("the FE oracle solves the booster");
    };
    println!("booster, lowest 20: worst relative difference MSTMM vs FE {w:e} ({r:.3} of the combined error bound)");
}

/// The booster under the inertial and the dead model: free (the solver may refuse it as
/// statically unstable, and then the FE must find the negative eigenvalue too), and with the
/// core's rear end clamped (stable under either model: compared mode by mode).
#[test]
fn booster_agrees_with_fe_under_every_axial_model() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/models/triple_beam_booster.json"
    ))
    .unwrap();
    assert!(text.contains(r#""axial_model": "seed""#));
    for axial in ["inertial", "dead"] {
        let free = text.replace(r#""axial_model": "seed""#, &format!(r#""axial_model": "{axial}""#));
        let label = format!("booster ({axial}, free)");
        match compare(&Model::from_json(&free).unwrap(), 12, &label, true) {
            Outcome::Agree(w, r) | Outcome::AgreeMissedDivergence(w, r) => {
                println!("{label}, lowest 12: worst relative difference {w:e} ({r:.3} of the bound)")
            }
            Outcome::BothUnstable(l) => println!("{label}: refused as statically unstable; FE λ = {l:e} rad²/s²"),
            Outcome::NoFe => panic!("{label}: the FE oracle gives no estimate"),
        }
        let clamped = free.replacen(r#""start": "free""#, r#""start": "clamped""#, 1);
        let label = format!("booster ({axial}, core start clamped)");
        let Outcome::Agree(w, r) = compare(&Model::from_json(&clamped).unwrap(), 12, &label, false) else {
            panic!("{label}: the FE oracle gives no estimate");
        };
        println!("{label}, lowest 12: worst relative difference {w:e} ({r:.3} of the bound)");
    }
}

/// Random model 23 of seed 2027 (found while extending this test to the axial models): no axial
/// force at all; MSTMM gives 8.2812, 40.1194, … rad/s. The FE oracle used to find a spurious
/// mode at 29.2528 ± 0.0067 rad/s between them: spring `k0` and ground spring `g0` attach
/// 1.7e-5 m apart, and the rounding of that element's `EI/h³ ≈ 1e19` entries in physical DOFs
/// was a spurious stiffness of the springs' size. The FE now assembles runs of short elements
/// in relative DOFs (`mstmm_fem::SHORT_ELEMENT`); the double-double reference of `mstmm-fuzz`
/// gives 8.281230206152523 and 40.11941521984525 rad/s (`mstmm-fem/tests/short_elements.rs`).
#[test]
fn random_model_23_of_seed_2027() {
    let j = r#"{"axial_model": "seed", "beams": [{"name": "beam0", "start": "sliding", "end": "free", "segments": [
      {"length": 0.8369246221787714, "EI": 38268.97341592101, "mass_per_length": 1.0515369367873046},
      {"length": 1.9962315866210134, "EI": 46984.714352898896, "mass_per_length": 8.661781139880205},
      {"length": 1.8790320718747733, "EI": 16161.183823213138, "mass_per_length": 10.065483667702967}]}],
      "springs": [{"name": "k0", "stiffness": 1857.08138317242, "a": {"beam": "beam0", "x": 4.7121882806745585}, "b": {"beam": "beam0", "x": 0.343801327520507}},
      {"name": "k1", "stiffness": 87740.07762560275, "a": {"beam": "beam0", "x": 2.6104967656751437}, "b": {"beam": "beam0", "x": 0.0}},
      {"name": "g0", "stiffness": 2660.999682493115, "a": {"beam": "beam0", "x": 0.3438184216226674}}],
      "rotational_springs": [{"name": "r0", "beam": "beam0", "x": 2.526814551463935, "stiffness": 993.0187286963577}]}"#;
    let Outcome::Agree(..) = compare(&Model::from_json(j).unwrap(), 10, "model 23 of seed 2027", false) else {
        panic!("no FE estimate");
    };
}

/// The booster under the inertial model with a 4 t engine mass at the core's start (Eq. 6
/// counts the beams' mass only, so the free vehicle is not quite in equilibrium and diverges
/// slowly): a divergence root at `λ ≈ −0.115` next to the rigid-body root at 0, four orders of
/// magnitude closer to it than the counting box is wide. The contour moments there show the
/// divergence but not the rigid root (which the count holds at 0); the solver had refused the
/// model ("the phase of Δ could not be tracked"). Now the divergence agrees with the FE's
/// negative eigenvalue, and the flexible modes with the FE's.
#[test]
fn divergence_next_to_the_rigid_root_agrees_with_fe() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/models/triple_beam_booster.json"
    ))
    .unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["axial_model"] = serde_json::json!("inertial");
    v["masses"] = serde_json::json!([{"name": "engine", "beam": "core", "x": 0.0, "mass": 4000.0}]);
    let model = Model::from_json(&v.to_string()).unwrap();
    // The FE's eigenvalues next to 0 carry its rounding level there, the error of its
    // rigid-body mode (in ω; `ε_0²` in λ): its divergence moves by 1.4e-3 between 12 and 48
    // elements a piece, within that level.
    let fe = frequencies_with_error(&fe_model(&model), &FeOptions::lowest(8, 12)).unwrap();
    let eps0 = fe.modes.iter().find(|m| m.omega == 0.0).map_or(0.0, |m| m.error);
    let negative: Vec<f64> = fe.non_real.iter().filter(|l| l.re < 0.0).map(|l| l.re).collect();
    assert_eq!(negative.len(), 1, "{:?}", fe.non_real);
    let mut solver = Solver::new(model, &AnalysisOptions::default()).unwrap();
    let sp = solver.solve(Target::Lowest(6)).unwrap();
    for c in &sp.checks {
        assert_eq!(c.counted as usize, c.found, "completeness");
    }
    let divergence: Vec<f64> = sp
        .modes
        .iter()
        .filter(|m| m.stability == mstmm_solver::Stability::Divergence)
        .map(|m| m.omega_sq_re)
        .collect();
    assert_eq!(divergence.len(), 1, "{:?}", sp.modes);
    assert!(
        (divergence[0] - negative[0]).abs() <= 1e-4 * negative[0].abs() + 2.0 * eps0 * eps0,
        "MSTMM {} vs FE {} (FE rounding level {:e} in λ)",
        divergence[0],
        negative[0],
        eps0 * eps0
    );
    let flexible: Vec<f64> = sp
        .modes
        .iter()
        .filter(|m| !m.rigid_body && m.stability != mstmm_solver::Stability::Divergence)
        .map(|m| m.omega)
        .collect();
    let fe_flexible: Vec<(f64, f64)> = fe
        .modes
        .iter()
        .filter(|m| m.omega > 0.0)
        .map(|m| (m.omega, m.error))
        .collect();
    for (k, (t, (f, e))) in flexible.iter().zip(&fe_flexible).enumerate() {
        assert!(
            mstmm_testkit::fe::within(*t, 0.0, *f, *e),
            "flexible mode {}: MSTMM {t} vs FE {f} ± {e}",
            k + 1
        );
    }
    println!(
        "divergence next to the rigid root: MSTMM {} vs FE {} (FE rounding level {:e})",
        divergence[0],
        negative[0],
        eps0 * eps0
    );
}
