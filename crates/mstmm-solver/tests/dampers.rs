//! Dampers and loss factors: the damped roots `ω` (complex, `e^{iωt}`) against closed forms,
//! the FE oracle's state-space quadratic eigenproblem, and the first-order modal approximation
//! `Im ω ≈ φᵀCφ/2` of light damping.

use mstmm_elements::Complex;
use mstmm_fem::{damped_frequencies_with_error, DampedRootEstimate, FeDampedOptions};
use mstmm_solver::{modal, Mode, Solver, Stability, Target};
use mstmm_testkit::fe::{allowance, fe_model};
use mstmm_testkit::models::{random_model, Options};
use mstmm_topology::model::Attachment;
use mstmm_topology::{AnalysisOptions, BodyPointSpec, DamperSpec, Model, RigidBodySpec, SpringAttachment, ValidModel};

fn solver(json: &str) -> Solver {
    Solver::new(Model::from_json(json).unwrap(), &AnalysisOptions::default()).unwrap()
}

fn root(m: &Mode) -> Complex<f64> {
    // ω = |ω|·(√(1 − ζ²) + iζ) with Re ω ≥ 0.
    Complex::new(
        (m.omega * m.omega - m.decay_rate * m.decay_rate).max(0.0).sqrt(),
        m.decay_rate,
    )
}

/// A stiff light beam carrying a mass at its middle on a ground spring and a ground dashpot:
/// the translation is the oscillator `−ω²M + iωc + k(1 + iη) = 0` (`M` the mass plus the
/// beam's); the free rotation about the middle is the rigid-body mode.
fn oscillator(mass: f64, k: f64, c: f64, eta: f64) -> String {
    let damper = if c > 0.0 {
        format!(r#", "dampers": [{{"name": "d", "coefficient": {c}, "a": {{"beam": "b", "x": 0.5}}}}]"#)
    } else {
        String::new()
    };
    format!(
        r#"{{"beams": [{{"name": "b", "start": "free", "end": "free",
          "segments": [{{"length": 1.0, "EI": 1.0e11, "mass_per_length": 1.0}}]}}],
          "masses": [{{"beam": "b", "x": 0.5, "mass": {}}}],
          "springs": [{{"name": "k", "stiffness": {k}, "loss_factor": {eta}, "a": {{"beam": "b", "x": 0.5}}}}]{damper}}}"#,
        mass - 1.0
    )
}

/// The roots with `Re ω ≥ 0` of `−ω²M + iωc + k(1 + iη) = 0`.
fn oscillator_roots(mass: f64, k: f64, c: f64, eta: f64) -> Vec<Complex<f64>> {
    let kc = Complex::new(k, k * eta);
    let b = Complex::new(0.0, c / (2.0 * mass));
    let disc = (kc / mass + b * b).sqrt();
    let mut r: Vec<Complex<f64>> = [b + disc, b - disc]
        .into_iter()
        .filter(|z| z.re >= -1e-12 * z.norm())
        .map(|z| Complex::new(z.re.max(0.0), z.im))
        .collect();
    r.dedup_by(|a, b| (*a - *b).norm() <= 1e-12 * a.norm());
    r
}

#[test]
fn a_damped_oscillator_matches_its_closed_form() {
    // The beam's first flexible mode is 4.5e6 rad/s and its mass 1 % of the total: the
    // oscillator is exact to about (|ω|/4.5e6)²·1e-2 ≈ 5e-14 at |ω| = 10.
    let (mass, k): (f64, f64) = (100.0, 1.0e4);
    let critical = 2.0 * (k * mass).sqrt();
    let mut worst = 0.0_f64;
    for (c, eta) in [
        (1.0, 0.0),
        (50.0, 0.0),
        (0.9 * critical, 0.0),
        (1.1 * critical, 0.0),
        (1.5 * critical, 0.0),
        (5.0 * critical, 0.0),
        (0.0, 0.05),
        (0.0, 0.5),
        (30.0, 0.2),
    ] {
        let expected = oscillator_roots(mass, k, c, eta);
        let mut s = solver(&oscillator(mass, k, c, eta));
        let spectrum = s.solve(Target::Lowest(1 + expected.len())).unwrap();
        let label = format!("c = {c}, η = {eta}");
        assert!(spectrum.modes[0].rigid_body, "{label}: the free rotation first");
        let mut found: Vec<Complex<f64>> = spectrum.modes[1..].iter().map(root).collect();
        found.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        let mut exp = expected.clone();
        exp.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        for (f, e) in found.iter().zip(&exp) {
            let rel = (f - e).norm() / e.norm();
            worst = worst.max(rel);
            assert!(rel < 1e-9, "{label}: {f} vs the closed form {e}");
        }
        for m in &spectrum.modes[1..] {
            assert_eq!(m.stability, Stability::Stable, "{label}: a passive oscillator decays");
            assert!(m.error <= 1e-9 * m.omega, "{label}: error estimate {}", m.error);
            // ζ = c/(2√(kM)) for a viscous underdamped root, 1 on the axis.
            if eta == 0.0 && c < critical {
                assert!(
                    (m.damping_ratio - c / critical).abs() < 1e-9,
                    "{label}: ζ = {}",
                    m.damping_ratio
                );
            }
            if c > critical {
                assert!((m.damping_ratio - 1.0).abs() < 1e-12, "{label}: overdamped, ζ = 1");
            }
        }
        for check in &spectrum.checks {
            assert_eq!(check.counted as usize, check.found, "{label}: completeness");
            assert!(check.damped.is_some(), "{label}: counted in the ω plane");
        }
    }
    println!("damped oscillator: worst relative difference to the closed form {worst:e}");
}

#[test]
fn random_oscillators_match_their_closed_form() {
    let mut rng = fastrand::Rng::with_seed(4101);
    let mut worst = 0.0_f64;
    for case in 0..16 {
        let mass = 10f64.powf(1.0 + 2.0 * rng.f64());
        let k = 10f64.powf(2.0 + 3.0 * rng.f64());
        let critical = 2.0 * (k * mass).sqrt();
        let c = critical * 10f64.powf(-3.0 + 3.5 * rng.f64());
        let eta = if rng.bool() { 0.3 * rng.f64() } else { 0.0 };
        let expected = oscillator_roots(mass, k, c, eta);
        let spectrum = solver(&oscillator(mass, k, c, eta))
            .solve(Target::Lowest(1 + expected.len()))
            .unwrap();
        for (m, e) in spectrum.modes[1..].iter().zip(&expected) {
            let f = root(m);
            // The nearest expected root (both lists are short).
            let d = expected.iter().map(|e| (f - e).norm()).fold(f64::INFINITY, f64::min);
            worst = worst.max(d / e.norm());
            assert!(
                d < 1e-9 * e.norm(),
                "case {case}: {f} not in {expected:?} (M {mass}, k {k}, c {c}, η {eta})"
            );
        }
    }
    println!("random oscillators: worst relative difference {worst:e}");
}

/// Compares the lowest `n` damped roots of `model` with the FE oracle's; returns the worst
/// relative difference, or `None` where the FE gives no estimate.
fn compare_with_fe(model: &ValidModel, n: usize, elements: usize, label: &str) -> Option<f64> {
    let mut s = Solver::new(model.clone(), &AnalysisOptions::default()).unwrap();
    let spectrum = s
        .solve(Target::Lowest(n))
        .unwrap_or_else(|e| panic!("{label}: {e}\n{}", serde_json::to_string(&model.spec).unwrap()));
    for c in &spectrum.checks {
        assert_eq!(c.counted as usize, c.found, "{label}: completeness");
    }
    let rigid = spectrum.modes.iter().filter(|m| m.rigid_body).count();
    let fe = match damped_frequencies_with_error(&fe_model(model), &FeDampedOptions::lowest(n + 4, elements)) {
        Ok(fe) => fe,
        Err(e) => {
            println!("{label}: no FE estimate ({e})");
            return None;
        }
    };
    let tmm: Vec<(Complex<f64>, f64)> = spectrum
        .modes
        .iter()
        .filter(|m| !m.rigid_body)
        .map(|m| (root(m), m.error))
        .collect();
    // The FE's zero test is a rounding threshold: a rigid-body root it leaves at a tiny |ω|
    // (1e-10 of the spectrum's scale in ω²) is a zero mode too.
    let first = tmm.iter().map(|t| t.0.norm()).fold(f64::INFINITY, f64::min);
    let (zero, roots): (Vec<&DampedRootEstimate>, Vec<&DampedRootEstimate>) =
        fe.roots.iter().partition(|r| r.omega.norm() < 1e-3 * first);
    assert_eq!(
        rigid,
        fe.zero_modes + zero.len(),
        "{label}: rigid-body modes; FE roots {:?}\n{}",
        fe.omegas(),
        serde_json::to_string(&model.spec).unwrap()
    );
    let mut worst = 0.0_f64;
    for &(w, e) in &tmm {
        let nearest = roots
            .iter()
            .min_by(|a, b| (a.omega - w).norm().total_cmp(&(b.omega - w).norm()))
            .unwrap_or_else(|| panic!("{label}: FE has no roots"));
        let d = (nearest.omega - w).norm();
        let allowed = allowance(e, nearest.error, w.norm());
        assert!(
            d <= allowed,
            "{label}: MSTMM {w} vs FE {} (error {:e}): {d:e} > {allowed:e}",
            nearest.omega,
            nearest.error
        );
        worst = worst.max(d / w.norm());
    }
    // Nothing missed: every FE root well below the highest root listed is among them.
    let top = tmm.iter().map(|t| t.0.norm()).fold(0.0, f64::max);
    for r in roots.iter().filter(|r| r.omega.norm() < 0.95 * top) {
        let d = tmm.iter().map(|t| (t.0 - r.omega).norm()).fold(f64::INFINITY, f64::min);
        assert!(
            d <= allowance(0.0, r.error, r.omega.norm()),
            "{label}: the FE root {} is missing from the solver's {:?}",
            r.omega,
            tmm
        );
    }
    Some(worst)
}

#[test]
fn two_beams_with_dashpots_agree_with_the_fe_quadratic_eigenproblem() {
    // A free–free beam hung from a pinned–pinned one by a spring with a loss factor and a
    // dashpot, a ground dashpot at the free beam's end: under each axial model, with thrust.
    for axial in ["seed", "inertial", "dead"] {
        for c in [20.0, 400.0, 5000.0] {
            let json = format!(
                r#"{{"axial_model": "{axial}",
                "beams": [
                  {{"name": "a", "start": "pinned", "end": "pinned",
                    "segments": [{{"length": 2.0, "EI": 2.0e4, "mass_per_length": 5.0}},
                                 {{"length": 1.0, "EI": 1.0e4, "mass_per_length": 3.0}}]}},
                  {{"name": "b", "start": "free", "end": "free", "thrust": 300.0,
                    "segments": [{{"length": 2.5, "EI": 8.0e3, "mass_per_length": 4.0}}]}}],
                "springs": [{{"name": "k1", "stiffness": 3.0e4, "loss_factor": 0.05,
                              "a": {{"beam": "a", "x": 1.0}}, "b": {{"beam": "b", "x": 0.5}}}},
                            {{"name": "k2", "stiffness": 1.0e4,
                              "a": {{"beam": "a", "x": 2.6}}, "b": {{"beam": "b", "x": 2.2}}}}],
                "dampers": [{{"name": "d1", "coefficient": {c}, "a": {{"beam": "a", "x": 1.7}}, "b": {{"beam": "b", "x": 1.3}}}},
                            {{"name": "d2", "coefficient": {}, "a": {{"beam": "b", "x": 2.5}}}}]}}"#,
                0.3 * c
            );
            let model = Model::from_json(&json).unwrap();
            let worst = compare_with_fe(&model, 8, 16, &format!("{axial}, c = {c}")).expect("an FE estimate");
            println!("two beams, {axial}, c = {c}: worst relative difference to the FE {worst:e}");
        }
    }
}

#[test]
fn light_damping_matches_the_modal_approximation() {
    // Im ω = c·(φ_a − φ_b)²/2 to first order in c, φ the mass-normalised undamped mode.
    let spec = |c: f64| {
        format!(
            r#"{{"beams": [
              {{"name": "a", "start": "clamped", "end": "free",
                "segments": [{{"length": 3.0, "EI": 5.0e4, "mass_per_length": 6.0}}]}},
              {{"name": "b", "start": "pinned", "end": "free",
                "segments": [{{"length": 2.0, "EI": 2.0e4, "mass_per_length": 4.0}}]}}],
            "springs": [{{"name": "k", "stiffness": 2.0e4, "a": {{"beam": "a", "x": 3.0}}, "b": {{"beam": "b", "x": 2.0}}}}]
            {}}}"#,
            if c > 0.0 {
                format!(
                    r#", "dampers": [{{"name": "d", "coefficient": {c}, "a": {{"beam": "a", "x": 2.0}}, "b": {{"beam": "b", "x": 1.0}}}}]"#
                )
            } else {
                String::new()
            }
        )
    };
    let mut undamped = solver(&spec(0.0));
    let modes = undamped.solve(Target::Lowest(4)).unwrap().modes;
    let model = Model::from_json(&spec(0.0)).unwrap();
    let (ia, ib) = (model.beam_index("a").unwrap(), model.beam_index("b").unwrap());
    let mut previous = f64::INFINITY;
    for c in [10.0, 1.0, 0.1] {
        let damped = solver(&spec(c)).solve(Target::Lowest(4)).unwrap().modes;
        let mut worst = 0.0_f64;
        for (m, d) in modes.iter().zip(&damped) {
            let shape = undamped.mode_shape(m, 201).unwrap();
            let ya = modal::state_at(&model, &shape, ia, 2.0).unwrap()[0];
            let yb = modal::state_at(&model, &shape, ib, 1.0).unwrap()[0];
            let approx = 0.5 * c * (ya - yb).powi(2);
            let deviation = (d.decay_rate - approx).abs() / approx;
            worst = worst.max(deviation);
        }
        println!("light damping c = {c}: worst relative deviation from φᵀCφ/2 {worst:e}");
        assert!(worst < 0.05 * c, "c = {c}: deviation {worst:e}");
        assert!(worst < previous, "the deviation falls with c");
        previous = worst;
    }
}

/// Loss factors on some springs and one or two dashpots on Euler–Bernoulli beams.
fn with_damping(spec: &mut Model, rng: &mut fastrand::Rng, dashpots: bool) {
    for s in spec.springs.iter_mut() {
        if rng.bool() {
            s.loss_factor = Some(0.2 * rng.f64());
        }
    }
    if !dashpots {
        return;
    }
    let lengths: Vec<f64> = spec
        .beams
        .iter()
        .map(|b| b.segments.iter().map(|s| s.length).sum())
        .collect();
    for i in 0..1 + rng.usize(0..2) {
        let a = rng.usize(0..spec.beams.len());
        let b = rng.usize(0..spec.beams.len());
        let seg = &spec.beams[a].segments[0];
        // c on the scale √(EI·m̄)/L: ζ of order 0.01 to 1 on the lowest modes.
        let c = (seg.ei * seg.mass_per_length).sqrt() / lengths[a] * 10f64.powf(-2.0 + 2.0 * rng.f64());
        let at = |beam: usize, f: f64| SpringAttachment {
            beam: Some(spec.beams[beam].name.clone()),
            x: Some(f * lengths[beam]),
            ..SpringAttachment::default()
        };
        let (fa, fb) = (rng.f64(), rng.f64());
        let to_ground = rng.usize(0..3) == 0 || (a == b && (fa - fb).abs() < 0.05);
        spec.dampers.push(DamperSpec {
            name: Some(format!("d{i}")),
            coefficient: c,
            a: at(a, fa),
            b: if to_ground { None } else { Some(at(b, fb)) },
        });
    }
}

/// Whether `model` without its dampers solves with its lowest 8 modes stable (statically
/// unstable models are the undamped tests' business).
fn undamped_is_stable(model: &ValidModel) -> bool {
    let mut undamped = model.spec.clone();
    undamped.dampers.clear();
    Solver::new(undamped.validate().unwrap(), &AnalysisOptions::default())
        .and_then(|mut s| s.solve(Target::Lowest(8)))
        .is_ok_and(|sp| sp.modes.iter().all(|m| m.stability == Stability::Stable))
}

#[test]
fn random_damped_models_agree_with_the_fe() {
    let mut rng = fastrand::Rng::with_seed(4102);
    let mut damping_rng = fastrand::Rng::with_seed(4103);
    let (mut compared, mut skipped, mut index) = (0, 0, 0);
    let mut worst = 0.0_f64;
    while compared < 24 {
        let axial = ["seed", "inertial", "dead"][index % 3];
        index += 1;
        let mut spec = random_model(&mut rng, &Options::oracle(axial));
        // No compression near buckling: the damped region needs the undamped one bounded.
        with_damping(&mut spec, &mut damping_rng, true);
        if spec.dampers.is_empty() && spec.springs.iter().all(|s| s.loss_factor.is_none()) {
            continue;
        }
        let Ok(model) = spec.validate() else { continue };
        let label = format!("damped ({axial}): random model {index}");
        if !undamped_is_stable(&model) {
            continue;
        }
        match compare_with_fe(&model, 6, 12, &label) {
            Some(w) => {
                worst = worst.max(w);
                compared += 1;
            }
            None => skipped += 1,
        }
    }
    println!("random damped models: worst relative difference to the FE over {compared}: {worst:e}; {skipped} skipped");
    assert!(skipped <= 4);
}

/// Timoshenko segments (κGA of 30 to 300 `EI/l²`, `ρI = m̄·(0.05 l)²` to `m̄·(0.2 l)²`) on some
/// beams, and a rigid body at a beam point with a dashpot from its point to ground.
fn with_timoshenko_and_a_body(spec: &mut Model, rng: &mut fastrand::Rng) {
    for b in spec.beams.iter_mut() {
        if rng.bool() {
            for seg in b.segments.iter_mut() {
                let l = seg.length;
                seg.shear_stiffness = Some(seg.ei / (l * l) * 10f64.powf(1.5 + rng.f64()));
                seg.rotary_inertia = Some(seg.mass_per_length * (l * (0.05 + 0.15 * rng.f64())).powi(2));
            }
        }
    }
    let beam = rng.usize(0..spec.beams.len());
    let length: f64 = spec.beams[beam].segments.iter().map(|s| s.length).sum();
    let seg = &spec.beams[beam].segments[0];
    let c = (seg.ei * seg.mass_per_length).sqrt() / length * 10f64.powf(-1.5 + 1.5 * rng.f64());
    spec.rigid_bodies.push(RigidBodySpec {
        name: "body".into(),
        mass: 2.0 + 10.0 * rng.f64(),
        inertia: rng.f64(),
        mount: Attachment {
            beam: spec.beams[beam].name.clone(),
            x: length * rng.f64(),
        },
        mount_offset: 0.3 * (rng.f64() - 0.5),
        points: vec![BodyPointSpec {
            name: "p".into(),
            offset: 0.5 * (rng.f64() - 0.5),
        }],
    });
    spec.dampers.push(DamperSpec {
        name: Some("body_damper".into()),
        coefficient: c,
        a: SpringAttachment::body_point("body", "p"),
        b: None,
    });
}

#[test]
fn random_models_with_timoshenko_segments_rigid_bodies_and_dampers_agree_with_the_fe() {
    let mut rng = fastrand::Rng::with_seed(4104);
    let mut extra = fastrand::Rng::with_seed(4105);
    let (mut compared, mut index) = (0, 0);
    let mut worst = 0.0_f64;
    while compared < 12 {
        let axial = ["dead", "inertial"][index % 2];
        index += 1;
        let mut spec = random_model(&mut rng, &Options::oracle(axial));
        with_damping(&mut spec, &mut extra, true);
        with_timoshenko_and_a_body(&mut spec, &mut extra);
        let Ok(model) = spec.validate() else { continue };
        if !undamped_is_stable(&model) {
            continue;
        }
        let label = format!("every element ({axial}): random model {index}");
        if let Some(w) = compare_with_fe(&model, 5, 8, &label) {
            worst = worst.max(w);
            compared += 1;
        }
    }
    println!("random models with Timoshenko segments, rigid bodies and dampers: worst relative difference {worst:e}");
}

#[test]
fn damper_errors_name_the_item() {
    let base = |dampers: &str, springs: &str| {
        format!(
            r#"{{"beams": [{{"name": "b", "start": "free", "end": "free",
              "segments": [{{"length": 1.0, "EI": 1.0e4, "mass_per_length": 1.0}}]}},
              {{"name": "t", "start": "clamped", "end": "free",
              "segments": [{{"length": 1.0, "EI": 1.0e4, "mass_per_length": 1.0, "shear_stiffness": 1.0e6}}]}}],
              "rigid_bodies": [{{"name": "e", "mass": 2.0, "inertia": 0.1, "mount": {{"beam": "b", "x": 0.0}},
                                "points": [{{"name": "p", "offset": -0.5}}]}}],
              "springs": [{springs}],
              "dampers": [{dampers}]}}"#
        )
    };
    let cases = [
        (
            r#"{"name": "d", "coefficient": 0.0, "a": {"beam": "b", "x": 0.5}}"#,
            "",
            vec!["damper `d`", "coefficient"],
        ),
        (
            r#"{"name": "d", "coefficient": -3.0, "a": {"beam": "b", "x": 0.5}, "b": {"beam": "t", "x": 1.0}}"#,
            "",
            vec!["damper `d`", "coefficient"],
        ),
        (
            r#"{"name": "d", "coefficient": 3.0, "a": {"body": "e", "point": "nope"}}"#,
            "",
            vec!["damper `d`", "end `a`", "nope"],
        ),
        (
            r#"{"name": "d", "coefficient": 3.0, "a": {"body": "e", "point": "p"}, "b": {"beam": "t", "x": 0.5}}"#,
            "",
            vec![],
        ),
        (
            r#"{"name": "d", "coefficient": 3.0, "a": {"beam": "b", "x": 0.5}, "b": {"beam": "b", "x": 0.5}}"#,
            "",
            vec!["d"],
        ),
        (
            r#"{"name": "d", "coefficient": 3.0, "a": {"beam": "nope", "x": 0.5}}"#,
            "",
            vec!["damper `d`", "nope"],
        ),
        (
            r#"{"name": "d", "coefficient": 3.0, "a": {"beam": "b", "x": 0.2}}"#,
            r#"{"name": "k", "stiffness": 10.0, "loss_factor": -0.1, "a": {"beam": "b", "x": 0.5}}"#,
            vec!["spring `k`", "loss_factor"],
        ),
        (
            r#"{"name": "d", "coefficient": 3.0, "a": {"beam": "b", "x": 0.2}}"#,
            r#"{"name": "k", "stiffness": 10.0, "loss_factor": 0.1, "a": {"beam": "b", "x": 0.5}, "b": {"beam": "t", "x": 1.0}}"#,
            vec![],
        ),
    ];
    for (dampers, springs, words) in cases {
        let json = base(dampers, springs);
        match Model::from_json(&json) {
            Err(e) => {
                assert!(!words.is_empty(), "refused a valid model: {e}");
                let text = e.to_string();
                for w in &words {
                    assert!(text.contains(w), "{text:?} does not name {w:?}");
                }
            }
            Ok(model) => {
                assert!(words.is_empty(), "accepted {dampers} / {springs}");
                assert!(model.is_damped());
            }
        }
    }
    // Mode shapes of a damped model are complex: refused, not computed from the real Δ.
    let mut s = solver(&oscillator(100.0, 1e4, 50.0, 0.0));
    let spectrum = s.solve(Target::Lowest(2)).unwrap();
    let e = s.mode_shape(&spectrum.modes[1], 11).unwrap_err();
    assert!(e.to_string().contains("damped"), "{e}");
}
