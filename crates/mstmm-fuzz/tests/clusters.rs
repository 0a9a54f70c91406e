//! Repeated roots and tight clusters (issue 11): a core with `N` = 3, 4, 6, 8, 16 identical
//! copies of the seed's booster (examples/models/triple_beam_booster.json; each on two springs
//! of 2e8 N/m at booster x = 3 and 21 m to the core at the file's core stations, built by
//! `mstmm_testkit::boosters`), with and without the file's thrusts, and with booster `i`'s mass per
//! length × (1 + i·ε) for ε = 1e-3, 1e-6, 1e-9, 1e-12 (N = 4 and 8). `Lowest(24)` must complete
//! (counted = found in every part), and:
//!
//! - **Frequencies against the FE oracle** (mstmm-fem through `mstmm_testkit::fe`), rank by rank,
//!   by the robustness tests' rule `|ω − ω_fe| ≤ 3·(e + e_fe) + 1e-9·ω` and in any case within
//!   1e-8·ω. The FE values are Richardson extrapolations on 0.25 m elements and their halves;
//!   their error `e_fe` is the difference to the extrapolation on 0.5 m elements and their halves
//!   plus both meshes' rounding levels ("matched accuracy": the oracle's own error estimate,
//!   `|ω_R − ω_{h/2}|`, is the error of the fine mesh, not of the extrapolation; finer meshes
//!   lose to rounding). That estimate stays above 3e-9·ω at the lower modes (3 to 13 at N = 3:
//!   up to 4e-7, the FE's rounding level, which grows like h⁻⁴), so there the 1e-8 bound, not
//!   the estimate, decides; it is honest by measurement: the FE's booster-only frequencies at
//!   N = 8 and 16 lie within 1.7e-10 of the single booster's (MSTMM, which the double-double
//!   tests put within 1e-11), and today's solver agrees with the FE to 1.4e-9 at N = 3 and
//!   4e-10 at N = 4, ε = 1e-3 (the cases it solves). Each case prints the modes where the
//!   estimate is above 3e-9.
//! - **Multiplicity N − 1 where the boosters move alone** (ε = 0). In those modes the core is
//!   at rest and the boosters' motions sum to zero at every station, so each booster vibrates
//!   as on two springs to ground: the expected frequencies are those of ONE booster on two
//!   ground springs (`booster_on_ground_springs`, a different and smaller model, itself checked
//!   against the FE oracle), and each must appear exactly N − 1 times within 1e-9 relative
//!   (as one root of multiplicity N − 1 or as N − 1 roots), fewer only where the 24th mode cuts
//!   a cluster. No other flexible root may be repeated.
//! - **Clusters** (ε > 0). Scaling a beam's mass by `1 + iε` (springs and EI fixed, Eq. 6's
//!   axial forces unchanged) scales that booster's frequencies on ground springs by exactly
//!   `1/√(1 + iε)`, and to first order the N − 1 booster-only roots interlace those N values:
//!   each cluster lies in `[ω_b/√(1 + (N−1)ε), ω_b]`. The test's window widens that by a
//!   quarter of its width plus 1e-9·ω_b; the FE oracle must find N − 1 roots in every window
//!   widened by three times each FE estimate (a check of the window itself), and the solver the same number (separate close roots, or
//!   roots with multiplicity, each listed once per multiplicity), never fewer.
//! - **Mode shapes** in every cluster and of the rigid pair (`Solver::mode_shape`): the null
//!   vector's residual < 1e-10 (`ModeShape::residual`, as booster.rs and high_modes.rs use it),
//!   free ends `M = Q = 0` (1e-7 of the mode's largest, as there), unit generalised mass and
//!   mass cross-products within each cluster below 1e-10. The mass products are integrated from
//!   the shapes' exact piecewise form (`common::shapes`: each quadrature point's state
//!   transferred from the nearest sample by the segment's transfer matrix, 8-point Gauss on
//!   chunks with κh ≤ ¼), not by the trapezoid rule on samples (2e-3 in the older tests).
//!   At ε = 0 the core is at rest in the cluster's shapes (1e-6 of the largest |Y|: a null
//!   vector with residual 1e-10 and a relative gap of 1e-3 to the nearest other root can carry
//!   1e-7 of a neighbouring mode; today's solver gives 2e-8 to 3e-8 at N = 3). The rigid
//!   pair of the free structure: one a pure translation (`|Θ|·L ≤ 1e-10·max|Y|`, Y constant
//!   to 1e-10), the other a pure rotation about the centre of mass of all beams (Θ constant and
//!   `Y = Θ·(x − x_cm)` to 1e-10 of the largest |Y|; every beam's x runs from its rear, which the
//!   booster file makes a common axis), mass cross-product < 1e-10.
//!
//!   With thrust the seed's follower convention makes the problem non-self-adjoint, and right
//!   eigenvectors of distinct roots need not be mass-orthogonal; in a booster-only cluster the
//!   cross-products still vanish to first order in ε (the perturbation is symmetric within the
//!   cluster, and the core-coupled modes, in which every booster moves alike, are orthogonal to
//!   motions that sum to zero), but not at second order, and at ε = 1e-3 with thrust they are
//!   physical and large. Measured with the FE oracle's own matrices (`mstmm_fem::assemble`, 4
//!   and 8 elements per piece, right eigenvectors by inverse iteration at the FE eigenvalues,
//!   while writing this test), largest cross-product within a cluster: N = 4: 1.1e-8 (22.5
//!   rad/s), 5.0e-6 and 5.4e-6 (82.8 rad/s, the cluster nearest a core-coupled mode, 82.4),
//!   5e-9 and 8e-9 (103.7, 174.3); N = 8: 1.4e-8, 4.7e-6, 2.3e-8, 6.8e-6. The solver's
//!   Rayleigh–Ritz shapes (which keep the antisymmetric part of the weak form where it is above
//!   its rounding) give 5.4e-6 at N = 4 and 5.1e-6 at N = 8, 82.8 rad/s. At 82.8 rad/s the value falls from 5.0e-6 (ε = 1e-3) to
//!   4.2e-8 (ε = 1e-4): second order in ε, so about 5e-12 at ε = 1e-6; below ~2e-8 the FE's
//!   inverse iteration is at its own noise floor with thrust (1e-10 to 4e-10 without thrust,
//!   where the exact value is 0). So at ε = 1e-3 with thrust the cross-products are allowed up
//!   to `THRUST_CROSS_1E3` = 3e-5 (4 × the largest measured); at ε ≤ 1e-6, and everywhere
//!   without thrust, 1e-10. (At ε ≤ 1e-6 the asymmetry within a cluster is below the rounding
//!   of the weak form, and the solver returns mass-orthogonal members there: within that
//!   rounding of the exact ones, whose cross-products are O(ε²).)
//!
//! Every case prints its run time (solve, FE, shapes). `cargo test -p mstmm-fuzz --test
//! clusters -- --nocapture --test-threads=1` gives times not shared with other cases.

mod common;

use common::matched_fe::{agrees_with_matched_fe, fe_matched};
use common::shapes::{centre_of_mass, peak, MassQuadrature};
use common::{model, solved};
use mstmm_solver::{Mode, ModeShape, Solver, Spectrum, Target};
use mstmm_testkit::boosters::{booster_on_ground_springs, core_with_boosters};
use mstmm_topology::{AnalysisOptions, ValidModel};
use std::time::Instant;

/// Modes asked of every model.
const MODES: usize = 24;
/// Modes of the single booster on ground springs: up to 1039 rad/s, above the 24th mode of
/// every model here (at most 349 rad/s).
const SINGLE: usize = 10;
/// Samples per beam of the mode shapes.
const POINTS: usize = 200;
/// Mass cross-products allowed within a cluster at ε = 1e-3 with thrust: physical (the
/// follower thrust makes the problem non-self-adjoint), up to 6.8e-6 measured by FE (see the
/// header).
const THRUST_CROSS_1E3: f64 = 3e-5;

/// The single booster's flexible frequencies on ground springs, checked against the FE oracle.
fn single_booster(thrust: bool) -> Vec<f64> {
    let label = format!("one booster on ground springs, thrust {thrust}");
    let single = model(&booster_on_ground_springs(thrust));
    let (alone, _) = solved(&label, &single, SINGLE);
    let (fe, _) = fe_matched(&label, &single, SINGLE);
    assert_eq!(fe.zero, 0, "{label}: FE zero modes");
    agrees_with_matched_fe(&label, &alone, &fe);
    assert!(alone.modes.iter().all(|m| !m.rigid_body && m.multiplicity == 1));
    alone.modes.iter().map(|m| m.omega).collect()
}

/// The members of a cluster in `[lo, hi]`: indices into `sp.modes` (each root listed once per
/// multiplicity, as `Solver::solve` does).
fn members(sp: &Spectrum, lo: f64, hi: f64) -> Vec<usize> {
    (0..sp.modes.len())
        .filter(|&k| !sp.modes[k].rigid_body && sp.modes[k].omega >= lo && sp.modes[k].omega <= hi)
        .collect()
}

/// Every root in the listed members is listed once per multiplicity (all copies present, one
/// of each), except a root cut by the end of the list.
#[track_caller]
fn copies_complete(label: &str, sp: &Spectrum, idx: &[usize]) {
    for &k in idx {
        let m = &sp.modes[k];
        let same: Vec<&Mode> = sp
            .modes
            .iter()
            .filter(|o| o.omega == m.omega && o.part == m.part)
            .collect();
        let cut = sp.modes.last().is_some_and(|l| l.omega == m.omega);
        assert!(
            same.len() == m.multiplicity || (cut && same.len() < m.multiplicity),
            "{label}: root {} of multiplicity {} listed {} times",
            m.omega,
            m.multiplicity,
            same.len()
        );
        let mut copies: Vec<usize> = same.iter().map(|o| o.copy).collect();
        copies.sort_unstable();
        assert!(
            copies.iter().enumerate().all(|(i, &c)| i == c),
            "{label}: copies {copies:?}"
        );
    }
}

/// The booster-only window of ω_b at spread ε (see the header).
fn window(omega_b: f64, n: usize, eps: f64) -> (f64, f64) {
    let lo = omega_b / (1.0 + (n - 1) as f64 * eps).sqrt();
    let margin = 0.25 * (omega_b - lo) + 1e-9 * omega_b;
    (lo - margin, omega_b + margin)
}

/// The cluster of each single-booster frequency below the top of the list: its window and the
/// indices of its members.
fn clusters(sp: &Spectrum, singles: &[f64], n: usize, eps: f64) -> Vec<(f64, (f64, f64), Vec<usize>)> {
    let top = sp.modes.last().expect("modes").omega;
    singles
        .iter()
        .filter(|&&w| window(w, n, eps).0 <= top)
        .map(|&w| {
            let win = window(w, n, eps);
            (w, win, members(sp, win.0, win.1))
        })
        .collect()
}

/// Solves and checks the completeness of every part.
#[track_caller]
fn solve_complete(label: &str, m: &ValidModel) -> (Solver, Spectrum, f64) {
    let t = Instant::now();
    let mut solver = Solver::new(m.clone(), &AnalysisOptions::default()).unwrap_or_else(|e| panic!("{label}: {e}"));
    let sp = solver
        .solve(Target::Lowest(MODES))
        .unwrap_or_else(|e| panic!("{label}: {e}"));
    let t = t.elapsed().as_secs_f64();
    assert_eq!(sp.modes.len(), MODES, "{label}: number of modes");
    for c in &sp.checks {
        assert_eq!(c.counted as usize, c.found, "{label}: completeness check {c:?}");
    }
    (solver, sp, t)
}

/// Prints a case's wall time when dropped, also when the case fails.
struct Timer(String, Instant);

impl Drop for Timer {
    fn drop(&mut self) {
        println!(
            "{}: {:.2} s{}",
            self.0,
            self.1.elapsed().as_secs_f64(),
            if std::thread::panicking() { " (failed)" } else { "" }
        );
    }
}

fn label(n: usize, thrust: bool, eps: f64) -> String {
    format!(
        "{n} boosters, {}, ε = {eps:e}",
        if thrust { "with thrust" } else { "no thrust" }
    )
}

/// Frequencies: completeness, the booster-only multiplicity (ε = 0) or cluster counts (ε > 0),
/// and the FE oracle.
fn frequencies_case(n: usize, thrust: bool, eps: f64) {
    let label = label(n, thrust, eps);
    let t0 = Instant::now();
    let m = model(&core_with_boosters(n, thrust, eps));
    let singles = single_booster(thrust);
    let (_, sp, t_solve) = solve_complete(&label, &m);
    let (fe, t_fe) = fe_matched(&label, &m, MODES + n);
    assert_eq!(fe.zero, 2, "{label}: FE zero modes");
    let rigid = sp.modes.iter().filter(|m| m.rigid_body).count();
    assert_eq!(rigid, 2, "{label}: rigid-body modes");

    let found = clusters(&sp, &singles, n, eps);
    assert!(
        !found.is_empty(),
        "{label}: no booster-only frequency below the 24th mode"
    );
    for (w, (lo, hi), idx) in &found {
        // The reference's count in the window: the cluster's size, and how many of it fall
        // within the lowest 24.
        let fe_in: Vec<usize> = (fe.zero..fe.omega.len())
            .filter(|&k| fe.omega[k] >= lo - 3.0 * fe.error[k] && fe.omega[k] <= hi + 3.0 * fe.error[k])
            .collect();
        assert_eq!(
            fe_in.len(),
            n - 1,
            "{label}: the FE oracle has {} roots in the window [{lo}, {hi}] of {w}: the window is wrong",
            fe_in.len()
        );
        let expected = fe_in.iter().filter(|&&k| k < MODES).count();
        let got: Vec<(f64, usize)> = idx
            .iter()
            .map(|&k| (sp.modes[k].omega, sp.modes[k].multiplicity))
            .collect();
        assert_eq!(
            idx.len(),
            expected,
            "{label}: {} roots (counted with multiplicity) near the booster-only frequency {w}, expected {expected} \
             (N − 1 = {}): {got:?}",
            idx.len(),
            n - 1
        );
        copies_complete(&label, &sp, idx);
        if eps == 0.0 {
            for &k in idx {
                let d = (sp.modes[k].omega - w).abs();
                assert!(
                    d <= 1e-9 * w,
                    "{label}: mode {}: {} is {:.1e} from the single booster's {w}",
                    k + 1,
                    sp.modes[k].omega,
                    d / w
                );
            }
        }
    }
    if eps == 0.0 {
        // Nothing else is repeated: every flexible multiple root is a booster-only one.
        for mm in sp.modes.iter().filter(|m| !m.rigid_body && m.multiplicity > 1) {
            assert!(
                found.iter().any(|(w, _, _)| (mm.omega - w).abs() <= 1e-9 * w),
                "{label}: mode {} at {} has multiplicity {} but is no booster-only frequency",
                mm.index,
                mm.omega,
                mm.multiplicity
            );
        }
    }
    let (worst, worst_fe, loose) = agrees_with_matched_fe(&label, &sp, &fe);
    println!(
        "{label}: solve {t_solve:.2} s, FE {t_fe:.2} s, total {:.2} s; clusters {:?}; worst relative \
         difference to FE {worst:.1e} (FE estimate up to {worst_fe:.1e}, above 3e-9 at modes {loose:?})",
        t0.elapsed().as_secs_f64(),
        found.iter().map(|(w, _, i)| (*w, i.len())).collect::<Vec<_>>()
    );
}

/// The mass cross-product allowed between two members of a cluster.
fn cross_tolerance(thrust: bool, eps: f64) -> f64 {
    if thrust && eps >= 1e-3 {
        THRUST_CROSS_1E3
    } else {
        1e-10
    }
}

/// Residual, free ends and unit generalised mass of one shape.
#[track_caller]
fn single_shape_checks(label: &str, mode: &Mode, shape: &ModeShape, q: &MassQuadrature, m: &ValidModel) -> Vec<f64> {
    assert!(
        shape.residual < 1e-10,
        "{label}: mode {} ({} rad/s): residual {:e}",
        mode.index,
        mode.omega,
        shape.residual
    );
    if !mode.rigid_body {
        let (sm, sq) = (peak(shape, |b| &b.m), peak(shape, |b| &b.q));
        for b in &shape.beams {
            for k in [0, b.x.len() - 1] {
                assert!(
                    b.m[k].abs() <= 1e-7 * sm && b.q[k].abs() <= 1e-7 * sq,
                    "{label}: mode {}: free end of {}: M {:e} (max {sm:e}), Q {:e} (max {sq:e})",
                    mode.index,
                    b.beam,
                    b.m[k],
                    b.q[k]
                );
            }
        }
    }
    let v = q.values(m, shape);
    let g = q.product(&v, &v);
    assert!(
        (g - 1.0).abs() < 1e-10,
        "{label}: mode {} ({} rad/s): generalised mass {g} (1 − g = {:e})",
        mode.index,
        mode.omega,
        1.0 - g
    );
    v
}

/// Mode shapes in every cluster and of the rigid pair.
fn shapes_case(n: usize, thrust: bool, eps: f64) {
    let label = label(n, thrust, eps);
    let t0 = Instant::now();
    let m = model(&core_with_boosters(n, thrust, eps));
    let singles = single_booster(thrust);
    let (mut solver, sp, t_solve) = solve_complete(&label, &m);
    let t1 = Instant::now();
    let top = sp.modes.last().expect("modes").omega;
    let shape = |solver: &mut Solver, mode: &Mode| {
        solver
            .mode_shape(mode, POINTS)
            .unwrap_or_else(|e| panic!("{label}: mode {}: {e}", mode.index))
    };
    let template = shape(&mut solver, &sp.modes[0]);
    let q = MassQuadrature::new(&m, &template, top);
    // The shapes of modes, each checked, and their values at the quadrature points.
    let shapes_and_values = |solver: &mut Solver, modes: &[Mode]| -> (Vec<ModeShape>, Vec<Vec<f64>>) {
        let shapes: Vec<ModeShape> = modes.iter().map(|mm| shape(solver, mm)).collect();
        let values = modes
            .iter()
            .zip(&shapes)
            .map(|(mm, s)| single_shape_checks(&label, mm, s, &q, &m))
            .collect();
        (shapes, values)
    };
    let tol = cross_tolerance(thrust, eps);
    let mut worst = 0.0_f64;

    // Every cluster.
    let found = clusters(&sp, &singles, n, eps);
    assert!(
        !found.is_empty(),
        "{label}: no booster-only frequency below the 24th mode"
    );
    let mut sizes = Vec::new();
    for (w, _, idx) in &found {
        sizes.push(idx.len());
        let modes: Vec<Mode> = idx.iter().map(|&k| sp.modes[k]).collect();
        let (shapes, values) = shapes_and_values(&mut solver, &modes);
        if eps == 0.0 {
            for (mm, s) in modes.iter().zip(&shapes) {
                let core = s.beams[0].y.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
                assert!(
                    core <= 1e-6 * peak(s, |b| &b.y),
                    "{label}: mode {} at {w}: the core moves ({core:e}) in a booster-only mode",
                    mm.index
                );
            }
        }
        for i in 0..modes.len() {
            for j in 0..i {
                let c = q.product(&values[i], &values[j]);
                worst = worst.max(c.abs());
                assert!(
                    c.abs() < tol,
                    "{label}: cluster at {w}: modes {} ({}) and {} ({}): mass cross-product {c:e}",
                    modes[i].index,
                    modes[i].omega,
                    modes[j].index,
                    modes[j].omega
                );
            }
        }
    }
    // The rigid pair.
    let rigid: Vec<Mode> = sp.modes.iter().filter(|m| m.rigid_body).copied().collect();
    assert_eq!(rigid.len(), 2, "{label}: rigid-body modes");
    let (rs, rv) = shapes_and_values(&mut solver, &rigid);
    let c = q.product(&rv[0], &rv[1]);
    assert!(c.abs() < 1e-10, "{label}: rigid pair: mass cross-product {c:e}");
    worst = worst.max(c.abs());
    let length = m.beams.iter().map(|b| b.length).fold(0.0, f64::max);
    let theta_peak: Vec<f64> = rs.iter().map(|s| peak(s, |b| &b.theta)).collect();
    let (t, r) = if theta_peak[0] <= theta_peak[1] { (0, 1) } else { (1, 0) };
    let (tr, ro) = (&rs[t], &rs[r]);
    let ty = peak(tr, |b| &b.y);
    assert!(
        theta_peak[t] * length <= 1e-10 * ty,
        "{label}: no pure translation in the rigid pair: |Θ|·L = {:e} of max |Y| {ty:e} (the other {:e})",
        theta_peak[t] * length,
        theta_peak[r] * length
    );
    let y0 = tr.beams[0].y[0];
    for b in &tr.beams {
        for y in &b.y {
            assert!(
                (y - y0).abs() <= 1e-10 * ty,
                "{label}: translation not constant on {}: {y} vs {y0}",
                b.beam
            );
        }
    }
    let x_cm = centre_of_mass(&m);
    let theta = ro.beams[0].theta[0];
    let ry = peak(ro, |b| &b.y);
    for b in &ro.beams {
        for ((x, y), th) in b.x.iter().zip(&b.y).zip(&b.theta) {
            assert!(
                (th - theta).abs() <= 1e-10 * theta.abs(),
                "{label}: rotation: Θ not constant on {}: {th} vs {theta}",
                b.beam
            );
            assert!(
                (y - theta * (x - x_cm)).abs() <= 1e-10 * ry,
                "{label}: rotation not about the centre of mass x = {x_cm} on {} at x = {x}: Y = {y}, Θ·(x − x_cm) = {}",
                b.beam,
                theta * (x - x_cm)
            );
        }
    }

    println!(
        "{label}: shapes: solve {t_solve:.2} s, shapes {:.2} s, total {:.2} s; cluster sizes {sizes:?}; \
         worst mass cross-product {worst:.1e}",
        t1.elapsed().as_secs_f64(),
        t0.elapsed().as_secs_f64()
    );
}

macro_rules! cases {
    ($($(#[$fa:meta])* $freq:ident, $(#[$sa:meta])* $shape:ident: $n:expr, $thrust:expr, $eps:expr;)*) => {
        $(
            #[test]
            $(#[$fa])*
            fn $freq() {
                let _t = Timer(format!("{}: wall time", stringify!($freq)), Instant::now());
                frequencies_case($n, $thrust, $eps);
            }
            #[test]
            $(#[$sa])*
            fn $shape() {
                let _t = Timer(format!("{}: wall time", stringify!($shape)), Instant::now());
                shapes_case($n, $thrust, $eps);
            }
        )*
    };
}

cases! {
    identical_03_no_thrust, shapes_identical_03_no_thrust: 3, false, 0.0;
    identical_03_thrust, shapes_identical_03_thrust: 3, true, 0.0;
    identical_04_no_thrust, shapes_identical_04_no_thrust: 4, false, 0.0;
    identical_04_thrust, shapes_identical_04_thrust: 4, true, 0.0;
    identical_06_no_thrust, shapes_identical_06_no_thrust: 6, false, 0.0;
    identical_06_thrust, shapes_identical_06_thrust: 6, true, 0.0;
    identical_08_no_thrust, shapes_identical_08_no_thrust: 8, false, 0.0;
    identical_08_thrust, shapes_identical_08_thrust: 8, true, 0.0;
    identical_16_no_thrust, shapes_identical_16_no_thrust: 16, false, 0.0;
    identical_16_thrust, shapes_identical_16_thrust: 16, true, 0.0;
    spread_04_no_thrust_1e03, shapes_spread_04_no_thrust_1e03: 4, false, 1e-3;
    spread_04_no_thrust_1e06, shapes_spread_04_no_thrust_1e06: 4, false, 1e-6;
    spread_04_no_thrust_1e09, shapes_spread_04_no_thrust_1e09: 4, false, 1e-9;
    spread_04_no_thrust_1e12, shapes_spread_04_no_thrust_1e12: 4, false, 1e-12;
    spread_04_thrust_1e03, shapes_spread_04_thrust_1e03: 4, true, 1e-3;
    spread_04_thrust_1e06, shapes_spread_04_thrust_1e06: 4, true, 1e-6;
    spread_04_thrust_1e09, shapes_spread_04_thrust_1e09: 4, true, 1e-9;
    spread_04_thrust_1e12, shapes_spread_04_thrust_1e12: 4, true, 1e-12;
    spread_08_no_thrust_1e03, shapes_spread_08_no_thrust_1e03: 8, false, 1e-3;
    spread_08_no_thrust_1e06, shapes_spread_08_no_thrust_1e06: 8, false, 1e-6;
    spread_08_no_thrust_1e09, shapes_spread_08_no_thrust_1e09: 8, false, 1e-9;
    spread_08_no_thrust_1e12, shapes_spread_08_no_thrust_1e12: 8, false, 1e-12;
    spread_08_thrust_1e03, shapes_spread_08_thrust_1e03: 8, true, 1e-3;
    spread_08_thrust_1e06, shapes_spread_08_thrust_1e06: 8, true, 1e-6;
    spread_08_thrust_1e09, shapes_spread_08_thrust_1e09: 8, true, 1e-9;
    spread_08_thrust_1e12, shapes_spread_08_thrust_1e12: 8, true, 1e-12;
}

/// Cluster shapes in the `V` state (the inertial and dead axial models, and the seed's
/// convention beside them): the core with four
/// boosters under thrust, masses spread by 1e-6, the core clamped at its start (a free core
/// under these models has a divergence or a spurious near-rigid root, not a rigid pair). Every
/// group of roots within 1e-4 of each other is a booster cluster; its members' shapes are
/// mass-orthogonal to 1e-10 under `dead` (self-adjoint) and the seed's convention (at this
/// spread its asymmetry within a cluster is below its rounding); under `inertial` the boosters'
/// follower thrusts make the problem non-self-adjoint with a resolved asymmetry, so only the
/// residual (below 1e-10) and the unit generalised mass are asserted there.
/// Without the `V`-state weak form (no segment-end terms, the follower's `−T·Θ·Y` at the
/// start) the Rayleigh quotients miss their roots (by 2e-2 under `inertial`) and the members
/// fall back to one-by-one null vectors.
#[test]
fn shapes_in_the_v_state() {
    let eps = 1e-6;
    for axial in ["seed", "dead", "inertial"] {
        let mut v: serde_json::Value = serde_json::from_str(&core_with_boosters(4, true, eps)).unwrap();
        v["axial_model"] = serde_json::json!(axial);
        v["beams"][0]["start"] = serde_json::json!("clamped");
        let label = format!("4 boosters, thrust, {axial}, core clamped, spread {eps:e}");
        let m = model(&v.to_string());
        let (mut solver, sp, _) = solve_complete(&label, &m);
        let top = sp.modes.last().expect("modes").omega;
        let mut shape = |mode: &Mode| {
            solver
                .mode_shape(mode, POINTS)
                .unwrap_or_else(|e| panic!("{label}: mode {}: {e}", mode.index))
        };
        let template = shape(&sp.modes[0]);
        let q = MassQuadrature::new(&m, &template, top);
        // Groups of roots within 1e-4 (relative) of their neighbour.
        let mut groups: Vec<Vec<usize>> = Vec::new();
        for (k, mode) in sp.modes.iter().enumerate() {
            match groups.last_mut() {
                Some(g) if (mode.omega - sp.modes[g[g.len() - 1]].omega).abs() <= 1e-4 * mode.omega => g.push(k),
                _ => groups.push(vec![k]),
            }
        }
        // (A group that reaches the last mode listed may be cut by the list's end.)
        let last = sp.modes.len() - 1;
        let clusters: Vec<&Vec<usize>> = groups.iter().filter(|g| g.len() > 1 && !g.contains(&last)).collect();
        assert!(!clusters.is_empty(), "{label}: no cluster among the lowest modes");
        let mut worst = 0.0_f64;
        for g in &clusters {
            assert_eq!(g.len(), 3, "{label}: a booster cluster has N - 1 = 3 members: {g:?}");
            let values: Vec<Vec<f64>> = g
                .iter()
                .map(|&k| {
                    // (Not `single_shape_checks`: its free-end check does not hold at the
                    // clamped start.)
                    let s = shape(&sp.modes[k]);
                    assert!(s.residual < 1e-10, "{label}: mode {k}: residual {:e}", s.residual);
                    let v = q.values(&m, &s);
                    let g = q.product(&v, &v);
                    // (Under `inertial` the Ritz vectors mix null vectors of roots 1e-6 apart
                    // with resolved weights: 1.3e-10 measured, an open point of issue 11.)
                    let tol = if axial == "inertial" { 1e-9 } else { 1e-10 };
                    assert!((g - 1.0).abs() < tol, "{label}: mode {k}: generalised mass {g}");
                    v
                })
                .collect();
            for i in 0..values.len() {
                for j in 0..i {
                    let c = q.product(&values[i], &values[j]);
                    worst = worst.max(c.abs());
                    // Under `inertial` the exact modes need not be mass-orthogonal: the
                    // follower thrusts make the problem non-self-adjoint (cross-products up to
                    // 6e-5 at this spread, where neither this solver nor the FE oracle resolves
                    // them: `inertial_cluster_shapes.rs` compares them with the FE's right
                    // eigenvectors where both do, at a spread of 1e-3).
                    assert!(
                        axial == "inertial" || c.abs() < 1e-10,
                        "{label}: cluster at {}: mass cross-product {c:e}",
                        sp.modes[g[0]].omega
                    );
                }
            }
        }
        println!(
            "{label}: {} clusters, worst mass cross-product {worst:.1e}",
            clusters.len()
        );
    }
}
