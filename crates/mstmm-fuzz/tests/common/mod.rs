//! Helpers of the robustness tests: solve with timing, and the two independent checks of a
//! spectrum (the FE oracle within both error estimates; a sign change of the double-double
//! reference determinant within each mode's tolerance).

#![allow(dead_code)]

pub mod matched_fe;
pub mod shapes;

use mstmm_fem::{frequencies_with_error, FeEstimate, FeOptions, Mesh, Modes};
use mstmm_solver::{Mode, SolveError, Solver, Spectrum, Target};
use mstmm_testkit::fe::{fe_model, within};
use mstmm_testkit::reference::Reference;
use mstmm_topology::{AnalysisOptions, Model, ValidModel};
use std::time::Instant;

/// Reads a model that must be valid.
#[track_caller]
pub fn model(json: &str) -> ValidModel {
    Model::from_json(json).unwrap_or_else(|e| panic!("invalid test model: {e}\n{json}"))
}

/// Solves the lowest `n` modes; returns the result and the wall time in seconds.
pub fn solve(model: &ValidModel, n: usize) -> (Result<Spectrum, SolveError>, f64) {
    let t = Instant::now();
    let r = Solver::new(model.clone(), &AnalysisOptions::default()).and_then(|mut s| s.solve(Target::Lowest(n)));
    (r, t.elapsed().as_secs_f64())
}

/// Solves and unwraps, checking the completeness count.
#[track_caller]
pub fn solved(label: &str, model: &ValidModel, n: usize) -> (Spectrum, f64) {
    let (r, t) = solve(model, n);
    let sp = r.unwrap_or_else(|e| panic!("{label}: {e}"));
    assert_eq!(sp.modes.len(), n, "{label}: number of modes");
    for c in &sp.checks {
        assert_eq!(c.counted as usize, c.found, "{label}: completeness check");
    }
    (sp, t)
}

/// `|ω − exact| ≤ 3·e + rel·exact` for a mode with the solver's error estimate `e`.
#[track_caller]
pub fn assert_within(label: &str, mode: &Mode, exact: f64, rel: f64) {
    assert!(
        (mode.omega - exact).abs() <= 3.0 * mode.error + rel * exact,
        "{label}: mode {}: {} ± {:e} vs {exact}",
        mode.index,
        mode.omega,
        mode.error
    );
}

/// [`solved`], every root a sign change of the reference ([`roots_of_reference`]) and the
/// spectrum against the FE oracle on `mesh` ([`agrees_with_fe`]); prints the time and the worst
/// relative difference to FE.
#[track_caller]
pub fn checked(label: &str, model: &ValidModel, n: usize, mesh: Mesh) -> Spectrum {
    let (sp, t) = solved(label, model, n);
    roots_of_reference(label, model, &sp);
    let w = agrees_with_fe(label, model, &sp, mesh);
    println!("{label}: solved in {t:.3} s, worst relative difference to FE {w:.1e}");
    sp
}

/// The FE oracle's lowest `n` modes of `model` on `mesh` and its halves (Richardson, with
/// its error estimates), and the wall time in seconds.
#[track_caller]
pub fn fe_reference(label: &str, model: &ValidModel, n: usize, mesh: Mesh) -> (FeEstimate, f64) {
    let t = Instant::now();
    let fe = frequencies_with_error(
        &fe_model(model),
        &FeOptions {
            mesh,
            modes: Modes::Lowest(n),
        },
    )
    .unwrap_or_else(|e| panic!("{label}: the FE oracle gives no estimate: {e}"));
    (fe, t.elapsed().as_secs_f64())
}

/// The spectrum against the FE oracle on `mesh` (and its halves): every mode within
/// `3·(e_fe + e_tmm) + 1e-9·ω`, rigid-body modes against FE zero modes. Returns the worst
/// relative difference of the flexible modes.
#[track_caller]
pub fn agrees_with_fe(label: &str, model: &ValidModel, sp: &Spectrum, mesh: Mesh) -> f64 {
    let (fe, _) = fe_reference(label, model, sp.modes.len() + 2, mesh);
    agrees_with(label, sp, &fe)
}

/// [`agrees_with_fe`] against a computed FE estimate.
#[track_caller]
pub fn agrees_with(label: &str, sp: &Spectrum, fe: &FeEstimate) -> f64 {
    assert!(fe.non_real.is_empty(), "{label}: FE has complex eigenvalues");
    let mut worst = 0.0_f64;
    for (k, (t, f)) in sp.modes.iter().zip(&fe.modes).enumerate() {
        if t.rigid_body && f.omega == 0.0 {
            continue;
        }
        assert!(
            within(t.omega, t.error, f.omega, f.error),
            "{label}: mode {}: MSTMM {} ± {:e} vs FE {} ± {:e}",
            k + 1,
            t.omega,
            t.error,
            f.omega,
            f.error
        );
        worst = worst.max((t.omega - f.omega).abs() / f.omega);
    }
    worst
}

/// Every flexible simple mode is a root of the double-double reference: its determinant
/// changes sign between `ω ∓ (3·e_tmm + 1e-9·ω)`. Rigid-body and multiple roots are skipped.
#[track_caller]
pub fn roots_of_reference(label: &str, model: &ValidModel, sp: &Spectrum) {
    let top = sp.modes.iter().map(|m| m.omega).fold(0.0, f64::max);
    let mut r = Reference::new(model, 1.05 * top);
    for m in sp.modes.iter().filter(|m| !m.rigid_body && m.multiplicity == 1) {
        let tol = 3.0 * m.error + 1e-9 * m.omega;
        r.rescale(m.omega);
        let (a, b) = (r.det(m.omega - tol), r.det(m.omega + tol));
        assert!(
            a.sign != b.sign || a.sign == 0.0,
            "{label}: mode {} at {} ± {tol:e}: no sign change of the reference determinant",
            m.index,
            m.omega
        );
    }
}

/// Sign changes of the double-double reference determinant on a uniform grid of `points`
/// over `(0, omega_max]`: a lower bound of the number of natural frequencies there, exact
/// when no two roots share a grid interval (a completeness count independent of the solver).
/// The power-of-two scales are positive, so one set serves the whole grid.
pub fn reference_sign_changes(model: &ValidModel, omega_max: f64, points: usize) -> usize {
    let mut r = Reference::new(model, 1.05 * omega_max);
    let signs: Vec<f64> = (1..=points)
        .map(|i| r.det(omega_max * i as f64 / points as f64).sign)
        .filter(|s| *s != 0.0)
        .collect();
    signs.windows(2).filter(|w| w[0] != w[1]).count()
}
