//! Wide ranges (issue 18, class 3): the seed's two-beam model up to 10⁶ rad/s, the booster's
//! lowest 200 modes and its roots up to 90,000 rad/s (each checked against the double-double
//! reference and bounded by Weyl's estimate), and searches past the solver's limit of roots per
//! part, refused with the reason.

use crate::common::{model, roots_of_reference};
use mstmm_solver::{SolveError, Solver, Stability, Target};
use mstmm_topology::AnalysisOptions;
use std::f64::consts::PI;

/// A wide range (issue 18, class 3): the seed's two-beam model up to ω = 10⁶ rad/s (once "counts
/// −1 root(s)"). Solved and complete, and the number of roots checked against a bound that
/// shares nothing with the solver: the uncoupled free–free beam has `floor(βL/π − ½) + 2` roots
/// below `ω` (`βL ≈ (n + ½)π`, plus the rigid pair), the pinned–pinned one `floor(βL/π)`
/// (`βL = nπ`; its tension of 666.68 N moves `βL` by 10⁻⁴ at these frequencies), `β⁴ = m̄ω²/EI`;
/// each of the three springs, a positive rank-one stiffness on a self-adjoint problem, lowers
/// the count below `ω` by at most one (interlacing). With `W = Σ βL/π`:
/// `W − 3.5 ≤ N ≤ W + 1.5`. Every simple root is also a sign change of the double-double
/// reference determinant.
#[test]
fn two_beam_model_up_to_a_million_rad_per_s() {
    let m = model(include_str!("../../../../examples/models/two_beam_three_springs.json"));
    let mut solver = Solver::new(m.clone(), &AnalysisOptions::default()).unwrap();
    let t = std::time::Instant::now();
    let sp = solver
        .solve(Target::UpTo(1e6))
        .unwrap_or_else(|e| panic!("refused: {e}"));
    let dt = t.elapsed().as_secs_f64();
    for c in &sp.checks {
        assert_eq!(c.counted as usize, c.found, "{c:?}");
        assert!(c.counted >= 0);
    }
    let n: usize = sp.modes.len();
    let beta_l = (0.78_f64 * 1e12 / 166.67).powf(0.25);
    let w = 2.0 * beta_l / PI;
    println!("two-beam model up to 1e6 rad/s: {n} modes in {dt:.1} s; Weyl term W = {w:.2}");
    assert!(
        (n as f64) >= w - 3.5 && (n as f64) <= w + 1.5,
        "{n} modes against W = {w}"
    );
    assert!(sp
        .modes
        .iter()
        .all(|m| m.omega <= 1e6 && matches!(m.stability, Stability::Stable)));
    roots_of_reference("two-beam model to 1e6 rad/s", &m, &sp);
}

/// Hundreds of modes (issue 18, class 3): the booster's lowest 200 (once 175 s and "counts 13
/// root(s) in ω ∈ [0, 20.09]", with a false hint of static instability): solved and complete
/// up to 47,631 rad/s (modes 199 and 200 a pair 1.5e-10 apart, 139 and 140 one 2e-13 apart:
/// the two boosters' modes at high frequency), and every simple root not in such a pair a sign
/// change of the double-double reference determinant across its error bar; a pair closer than
/// its error bars has no sign change across both, so its bracket must show the same sign on
/// both sides (two roots, not one, inside).
/// The booster solved for `target`, complete by its count, and each of its flexible roots a
/// sign change of the double-double reference (close pairs: no sign change across the pair).
fn booster_checked(label: &str, target: Target) -> mstmm_solver::Spectrum {
    let m = model(include_str!("../../../../examples/models/triple_beam_booster.json"));
    let mut solver = Solver::new(m.clone(), &AnalysisOptions::default()).unwrap();
    let t = std::time::Instant::now();
    let sp = solver.solve(target).unwrap_or_else(|e| panic!("{label}: refused: {e}"));
    let top = sp.modes.last().map_or(0.0, |m| m.omega);
    println!(
        "booster, {label}: {:.1} s, {} modes up to {top}",
        t.elapsed().as_secs_f64(),
        sp.modes.len()
    );
    for c in &sp.checks {
        assert_eq!(c.counted as usize, c.found, "{c:?}");
    }
    assert!(sp.modes.windows(2).all(|w| w[0].omega <= w[1].omega));
    assert_eq!(sp.modes.iter().filter(|m| m.rigid_body).count(), 2);
    assert!(sp.modes.iter().all(|m| matches!(m.stability, Stability::Stable)));
    let mut r = mstmm_testkit::reference::Reference::new(&m, 1.05 * top);
    let flexible: Vec<_> = sp.modes.iter().filter(|m| !m.rigid_body).collect();
    let tol = |k: usize| 3.0 * flexible[k].error + 1e-9 * flexible[k].omega;
    let (mut isolated, mut pairs) = (0, 0);
    let mut k = 0;
    while k < flexible.len() {
        let w = flexible[k].omega;
        let close = k + 1 < flexible.len() && flexible[k + 1].omega - w <= tol(k) + tol(k + 1);
        let (a, b) = if close {
            (w - tol(k), flexible[k + 1].omega + tol(k + 1))
        } else {
            (w - tol(k), w + tol(k))
        };
        r.rescale(w);
        let (sa, sb) = (r.det(a).sign, r.det(b).sign);
        if close {
            assert_eq!(
                sa,
                sb,
                "{label}: modes {} and {} at {w}: an odd number of reference roots",
                flexible[k].index,
                flexible[k + 1].index
            );
            pairs += 1;
            k += 2;
        } else {
            assert!(
                sa != sb || sa == 0.0,
                "{label}: mode {} at {w} ± {:e}: no sign change of the reference",
                flexible[k].index,
                tol(k)
            );
            isolated += 1;
            k += 1;
        }
    }
    println!("booster, {label}: {isolated} isolated roots, {pairs} close pairs checked against the reference");
    sp
}

/// Issue 18, class 3: the booster's lowest 200 (once 175 s and a false count).
#[test]
fn booster_lowest_two_hundred() {
    let sp = booster_checked("lowest 200", Target::Lowest(200));
    assert_eq!(sp.modes.len(), 200);
}

/// Issue 18, class 3: every root of the booster below 90,000 rad/s (once "counts 19 root(s) in
/// ω ∈ [0, 306.7] but the search found 2": one count box, as tall as the provable region at
/// 90,000 rad/s, over the roots near 0; and a close pair taken for a root of multiplicity 5).
/// Weyl's estimate for its three beams, `Σ l·(m/EI)^¼·√ω/π`, bounds the count as the two-beam
/// test does: within a few roots per beam and spring.
#[test]
fn booster_up_to_ninety_thousand_rad_per_s() {
    let w = 9e4;
    let sp = booster_checked("up to 9e4 rad/s", Target::UpTo(w));
    let m = model(include_str!("../../../../examples/models/triple_beam_booster.json"));
    let length: f64 = m
        .beams
        .iter()
        .flat_map(|b| b.segments.iter())
        .map(|s| s.length() * (s.mass_per_length() / s.ei()).powf(0.25))
        .sum();
    let weyl = length * w.sqrt() / std::f64::consts::PI;
    let n = sp.modes.len() as f64;
    println!("booster up to {w}: {n} roots, Weyl's estimate {weyl:.1}");
    assert!(
        (n - weyl).abs() <= 3.0 * (m.beams.len() + m.springs.len()) as f64,
        "{n} roots, Weyl {weyl}"
    );
}

/// Searches past the solver's limit of roots per part are refused at once, with the reason.
#[test]
fn searches_past_the_solvers_limit_are_refused() {
    let m = model(include_str!("../../../../examples/models/triple_beam_booster.json"));
    let mut solver = Solver::new(m, &AnalysisOptions::default()).unwrap();
    let e = solver.solve(Target::Lowest(1000)).unwrap_err();
    assert!(matches!(e, SolveError::InvalidOption { option: "modes", .. }), "{e}");
    assert!(e.to_string().contains("limit of 500"), "{e}");
    let m = model(include_str!("../../../../examples/models/two_beam_three_springs.json"));
    let mut solver = Solver::new(m, &AnalysisOptions::default()).unwrap();
    let e = solver.solve(Target::UpTo(1e9)).unwrap_err();
    assert!(matches!(e, SolveError::TooManyRoots { part: 1, .. }), "{e}");
    assert!(e.to_string().contains("Weyl"), "{e}");
}
