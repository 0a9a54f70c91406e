//! The count with the known roots divided out (docs/theory.md §9.4): on the booster and on
//! seeded random models, it is 0 with every root of the solve known, `m` with a root of
//! multiplicity `m` left out, `−1` with a false root added inside the box, 0 with one added
//! outside, and it agrees with the staircase's sub-box counts less the known roots.

use mstmm_elements::Complex;
use mstmm_solver::{PartSolver, Solver, Spectrum, Target};
use mstmm_testkit::models::{random_model, Options, BOOSTER_JSON};
use mstmm_topology::{AnalysisOptions, Model, ValidModel};

/// The distinct roots of `sp` as `(λ, multiplicity)`, the rigid-body root at 0 included.
fn known_roots(sp: &Spectrum) -> Vec<(Complex<f64>, usize)> {
    let mut out: Vec<(Complex<f64>, usize)> = Vec::new();
    for m in &sp.modes {
        let l = Complex::new(m.omega_sq_re, m.omega_sq_im);
        if !out.iter().any(|(k, _)| *k == l) {
            out.push((l, m.multiplicity));
        }
    }
    out
}

/// The box of the solve's check, split at the midpoints between its roots.
fn breakpoints(sp: &Spectrum, known: &[(Complex<f64>, usize)]) -> (Vec<f64>, f64) {
    let c = &sp.checks[0];
    let mut xs = vec![c.z_left];
    let mut re: Vec<f64> = known.iter().map(|k| k.0.re).collect();
    re.sort_by(f64::total_cmp);
    xs.extend(
        re.windows(2)
            .map(|w| 0.5 * (w[0] + w[1]))
            .filter(|&x| x > c.z_left && x < c.z_right),
    );
    xs.push(c.z_right);
    (xs, c.height)
}

fn solved(model: &ValidModel, n: usize) -> Option<(Solver, Spectrum)> {
    let mut solver = Solver::new(model.clone(), &AnalysisOptions::default()).ok()?;
    let sp = solver.solve(Target::Lowest(n)).ok()?;
    // Real, stable roots in one part only: the checks below build their box from them.
    (solver.parts.len() == 1 && sp.modes.iter().all(|m| m.omega_sq_im == 0.0 && m.omega_sq_re >= 0.0))
        .then_some((solver, sp))
}

#[track_caller]
fn near(w: f64, expected: f64, what: &str) {
    assert!((w - expected).abs() < 0.25, "{what}: winding {w}, expected {expected}");
}

/// The checks on one solved part.
fn check(part: &mut PartSolver, sp: &Spectrum, rng: &mut fastrand::Rng, what: &str) -> f64 {
    let known = known_roots(sp);
    let (xs, h) = breakpoints(sp, &known);
    let mut worst = 0.0_f64;
    let all = part.count_unknown(&xs, h, &known).expect("counts");
    near(all, 0.0, &format!("{what}: every root known"));
    worst = worst.max(all.abs());
    // One root left out (a random flexible one, and the rigid-body root).
    let k = rng.usize(0..known.len());
    let mut fewer = known.clone();
    let (_, m) = fewer.remove(k);
    near(
        part.count_unknown(&xs, h, &fewer).expect("counts"),
        m as f64,
        &format!("{what}: root {k} left out"),
    );
    // A false root inside the box, midway between two roots; one far outside.
    let mut false_inside = known.clone();
    false_inside.push((Complex::new(0.5 * (xs[1] + xs[2]) + 1e-3 * (xs[2] - xs[1]), 0.0), 1));
    near(
        part.count_unknown(&xs, h, &false_inside).expect("counts"),
        -1.0,
        &format!("{what}: a false root inside"),
    );
    let mut outside = known.clone();
    outside.push((Complex::new(2.0 * xs[xs.len() - 1] + 1.0, 0.0), 1));
    near(
        part.count_unknown(&xs, h, &outside).expect("counts"),
        0.0,
        &format!("{what}: a root outside"),
    );
    // The staircase: its sub-box counts add up to the roots inside.
    let staircase: f64 = part.count_boxes(&xs, h).expect("counts").iter().sum();
    let inside: usize = known
        .iter()
        .filter(|(l, _)| l.re > xs[0] && l.re < xs[xs.len() - 1])
        .map(|(_, m)| m)
        .sum();
    near(staircase - inside as f64, 0.0, &format!("{what}: staircase"));
    worst
}

#[test]
fn booster_count_with_known_roots_divided_out() {
    let model = Model::from_json(BOOSTER_JSON).expect("valid booster");
    let mut rng = fastrand::Rng::with_seed(0xdef1_a7ed);
    for n in [12, 20, 30] {
        let (mut solver, sp) = solved(&model, n).expect("the booster solves");
        for rep in 0..3 {
            let worst = check(
                &mut solver.parts[0],
                &sp,
                &mut rng,
                &format!("booster lowest {n} #{rep}"),
            );
            assert!(worst < 1e-6, "booster lowest {n}: rounding {worst:e}");
        }
    }
}

#[test]
fn random_models_count_with_known_roots_divided_out() {
    let mut rng = fastrand::Rng::with_seed(0xdef1_0002);
    let mut checked = 0;
    for i in 0..40 {
        let axial = ["seed", "inertial", "dead"][i % 3];
        let model = random_model(&mut rng, &Options::oracle(axial));
        let Ok(valid) = model.validate() else { continue };
        let Some((mut solver, sp)) = solved(&valid, 6) else {
            continue;
        };
        check(
            &mut solver.parts[0],
            &sp,
            &mut rng,
            &format!("random model {i} ({axial})"),
        );
        checked += 1;
    }
    assert!(checked >= 15, "enough random models solved: {checked}");
}
