//! The seed's Sect. 3 case (examples/models/two_beam_three_springs.json): an unloaded
//! free–free beam and a pinned–pinned beam in tension (S = 666.68 N, a = SL²/EI = 4), joined
//! by three springs K = 100·EI/L³ at ξ₁, 0.5 and 1 − ξ₁. The reference values of
//! ω̄ = (m̄ω²L⁴/EI)^{1/4} come from an independent finite-element model (the issue's
//! acceptance list), not from this code; they must agree within 2e-6.

use mstmm_solver::{Solver, Target};
use mstmm_topology::{AnalysisOptions, Model};

const EI: f64 = 166.67;
const M: f64 = 0.78;

fn model(xi1: f64) -> Model {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/models/two_beam_three_springs.json"
    ))
    .expect("example model");
    let mut spec = Model::from_json(&text).expect("valid").spec;
    for (s, x) in spec.springs.iter_mut().zip([xi1, 0.5, 1.0 - xi1]) {
        s.a.x = Some(x);
        s.b.as_mut().expect("two-beam spring").x = Some(x);
    }
    spec
}

fn omega_bar(omega: f64) -> f64 {
    (M * omega * omega / EI).powf(0.25)
}

fn check(xi1: f64, rigid: usize, want: &[f64]) {
    let mut solver = Solver::new(model(xi1).validate().unwrap(), &AnalysisOptions::default()).unwrap();
    let sp = solver.solve(Target::Lowest(rigid + want.len())).unwrap();
    assert!(sp.checks.iter().all(|c| c.counted as usize == c.found));
    let rigid_found = sp.modes.iter().filter(|m| m.rigid_body).count();
    assert_eq!(rigid_found, rigid, "rigid-body modes at ξ₁ = {xi1}");
    for (m, w) in sp.modes[rigid..].iter().zip(want) {
        let got = omega_bar(m.omega);
        assert!((got - w).abs() <= 2e-6, "ξ₁ = {xi1}: ω̄ = {got}, FE reference {w}");
    }
}

#[test]
fn xi_0_2_first_eight() {
    check(
        0.2,
        0,
        &[
            2.849384, 3.601030, 4.748817, 5.380846, 6.755855, 7.933210, 9.675992, 11.103553,
        ],
    );
}

/// At ξ₁ = 0.5 the three springs coincide at mid-span. The reference values
/// (2.355882, 4.100352, 5.234587, 6.436627) are those of ONE spring K there: they are
/// reproduced below with a single spring. Three springs at one point act in parallel (3K),
/// which gives higher symmetric frequencies; that the three coincident springs equal one
/// spring of 3K is checked separately. In both cases the free–free beam keeps one rigid-body
/// mode (rotation about the spring point) and the antisymmetric modes, which do not move the
/// mid-span point, stay at the single-beam values (pinned–pinned n = 2 with a = 4: 6.436627).
#[test]
fn xi_0_5_one_spring_rigid_body_mode_then_four() {
    let mut spec = model(0.5);
    spec.springs.truncate(1);
    let mut solver = Solver::new(spec.validate().unwrap(), &AnalysisOptions::default()).unwrap();
    let sp = solver.solve(Target::Lowest(5)).unwrap();
    assert!(sp.checks.iter().all(|c| c.counted as usize == c.found));
    assert!(sp.modes[0].rigid_body && !sp.modes[1].rigid_body);
    for (m, w) in sp.modes[1..].iter().zip([2.355882, 4.100352, 5.234587, 6.436627]) {
        let got = omega_bar(m.omega);
        assert!(
            (got - w).abs() <= 2e-6,
            "ξ₁ = 0.5, one spring: ω̄ = {got}, FE reference {w}"
        );
    }
}

#[test]
fn xi_0_5_three_coincident_springs_act_as_one_of_3k() {
    let three = model(0.5);
    let mut one = three.clone();
    one.springs.truncate(1);
    one.springs[0].stiffness *= 3.0;
    let solve = |m: Model| {
        let mut s = Solver::new(m.validate().unwrap(), &AnalysisOptions::default()).unwrap();
        s.solve(Target::Lowest(7)).unwrap().modes
    };
    let (a, b) = (solve(three), solve(one));
    assert!(a[0].rigid_body && b[0].rigid_body && !a[1].rigid_body);
    for (x, y) in a.iter().zip(&b).skip(1) {
        assert!(
            (x.omega - y.omega).abs() <= 1e-9 * y.omega,
            "{} vs {}",
            x.omega,
            y.omega
        );
    }
    // The antisymmetric modes do not see the springs: pinned–pinned n = 2 with a = 4, and the
    // second free–free mode λL = 7.853205.
    let bars: Vec<f64> = a.iter().map(|m| omega_bar(m.omega)).collect();
    assert!(bars.iter().any(|w| (w - 6.436627).abs() < 2e-6), "{bars:?}");
    assert!(bars.iter().any(|w| (w - 7.853205).abs() < 2e-6), "{bars:?}");
}

#[test]
fn xi_0_springs_at_the_ends() {
    check(0.0, 0, &[3.135539, 4.565601, 4.663785, 6.196942]);
}

#[test]
fn the_model_file_is_the_xi_0_2_case_and_reduces_to_12x12() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/models/two_beam_three_springs.json"
    ))
    .unwrap();
    let solver = Solver::new(Model::from_json(&text).unwrap(), &AnalysisOptions::default()).unwrap();
    assert_eq!(solver.parts[0].compiled.sizes.unknowns, 12);
    assert_eq!(solver.parts[0].compiled.sizes.rows, 12);
    assert_eq!(Model::from_json(&text).unwrap().spec, model(0.2));
}

#[test]
fn fmin1d_finds_the_same_roots_among_its_minima() {
    // The seed's fMin1D: N_x0 = 1000 samples, ε = 1e-6 (relative here), on ω̄ ∈ [1, 11.5].
    let mut solver = Solver::new(model(0.2).validate().unwrap(), &AnalysisOptions::default()).unwrap();
    let to_omega = |wb: f64| (wb.powi(4) * EI / M).sqrt();
    let minima = solver.fmin1d(1, to_omega(1.0), to_omega(11.5), 1000, 1e-10);
    let roots: Vec<f64> = minima
        .iter()
        .filter(|m| m.is_root)
        .map(|m| omega_bar(m.omega))
        .collect();
    let want = [
        2.849384, 3.601030, 4.748817, 5.380846, 6.755855, 7.933210, 9.675992, 11.103553,
    ];
    assert_eq!(roots.len(), want.len(), "roots among the minima: {roots:?}");
    for (g, w) in roots.iter().zip(want) {
        assert!((g - w).abs() <= 2e-6, "fMin1D ω̄ = {g}, FE reference {w}");
    }
}
