//! How far up the spectrum the booster's (examples/models/triple_beam_booster.json) natural
//! frequencies keep their precision in double precision. The reference is the same boundary
//! value problem in double-double (`mstmm_testkit::reference`: every element's transfer equation,
//! short sub-pieces `κh ≤ ½` by a Taylor series, banded LU with partial pivoting), bracketed
//! from the FE oracle's frequencies — so neither the brackets nor the reference come from the
//! code under test. For each of the lowest 50 modes it measures the root of the solver's
//! characteristic functions closest to the reference (the condensed `Ū_all` of the seed, the
//! stacked sub-divided matrix, and the default hybrid that switches between them), the
//! solver's own error estimate (`PartSolver::root_error`), and the FE oracle's error and
//! estimate. It checks: the reference within the FE's error estimate at every mode, and
//! unchanged (two ulps) when its sub-pieces are made √2 shorter; the hybrid within 1e-12 of the
//! reference up to mode 50, both for the root a search finds from a wide
//! bracket and for the band of sign noise about it, and the condensed within 1e-8 up to mode 19
//! (margins below the measured losses); the solver's error estimate honest
//! (actual error ≤ 3 × estimate + 1e-12·ω) wherever the search uses that function; and the
//! lowest 20 modes of `Solver::solve` against the reference. It prints the table that
//! docs/theory.md, "Precision at high frequency (measured)", records. A second test shows where
//! the stacked determinant's former noise came from (the order of its equilibration), and a
//! third solves the lowest 40 and 50 modes with the completeness check.

mod common;

use common::assert_within;
use mstmm_fem::Mesh;
use mstmm_solver::{DetWorkspace, PartSolver, Solver, Target};
use mstmm_testkit::mass::{mass_product, segment_masses};
use mstmm_testkit::reference::Reference;
use mstmm_testkit::roots::illinois;
use mstmm_topology::{AnalysisOptions, ComponentKind, Model, ValidModel};
use std::time::Instant;

/// Modes in the table (rigid-body modes 1 and 2 included).
const MODES: usize = 50;

fn booster() -> ValidModel {
    Model::from_json(include_str!("../../../examples/models/triple_beam_booster.json")).unwrap()
}

/// The sign change of `f` nearest `w`: brackets `w(1 ± δ)` widened tenfold from `1e-9` up to
/// `limit` (relative).
fn root_near(mut f: impl FnMut(f64) -> f64, w: f64, limit: f64) -> Option<f64> {
    let mut d = 1e-9;
    while d <= limit {
        if let Some(r) = illinois(&mut f, w * (1.0 - d), w * (1.0 + d)) {
            return Some(r);
        }
        d *= 10.0;
    }
    None
}

/// Largest `Σ β₁l` over the part's transfer paths at `ω`: the condensed products hold
/// entries of order `cosh Σβl`.
fn path_growth(p: &PartSolver, omega: f64) -> f64 {
    let c = &p.compiled;
    c.equations
        .paths
        .iter()
        .map(|path| {
            path.iter()
                .map(|f| match &c.part.components[f.component].kind {
                    ComponentKind::Piece { segments, .. } => segments
                        .iter()
                        .map(|s| {
                            let sa = s.axial_force() / s.ei();
                            let k4 = s.mass_per_length() * omega * omega / s.ei();
                            (0.5 * (sa + (sa * sa + 4.0 * k4).sqrt())).sqrt() * s.length()
                        })
                        .sum::<f64>(),
                    _ => 0.0,
                })
                .sum::<f64>()
        })
        .fold(0.0, f64::max)
}

/// The sign noise of `f` about the root `w`: the largest `d` of the grid `10^{−14}, 10^{−13.5},
/// …, limit` at which the sign of `f(w(1 ± d))` differs from its sign at `w(1 ± limit)` on the
/// same side (`0` if none): every sign change of `f` within `w(1 ± d)` is as good a root as any.
fn noise_radius(mut f: impl FnMut(f64) -> f64, w: f64, limit: f64) -> f64 {
    let mut worst = 0.0_f64;
    for side in [-1.0, 1.0] {
        let far = f(w * (1.0 + side * limit)).signum();
        let mut d = 1e-14;
        while d < limit {
            if f(w * (1.0 + side * d)).signum() != far {
                worst = worst.max(d);
            }
            d *= 10f64.sqrt();
        }
    }
    worst
}

/// The reference roots of modes 3 to `n`, each bracketed from `guesses` (independent
/// estimates: the FE oracle's), polished to adjacent floats; and the determinant evaluations.
fn reference_roots(model: &ValidModel, guesses: &[f64], n: usize) -> (Vec<f64>, usize) {
    let mut out = vec![0.0; n];
    let mut evaluations = 0;
    for k in 2..n {
        let w = guesses[k];
        let mut r = Reference::new(model, 1.02 * w);
        out[k] = root_near(
            |x| {
                let d = r.det(x);
                d.sign * d.mantissa.to_f64()
            },
            w,
            1e-5,
        )
        .and_then(|x| r.root_in(x * (1.0 - 1e-12), x * (1.0 + 1e-12)))
        .unwrap_or_else(|| panic!("mode {}: no sign change of the reference near {w}", k + 1));
        evaluations += r.evaluations;
    }
    (out, evaluations)
}

struct Row {
    mode: usize,
    reference: f64,
    growth: f64,
    stacked_used: bool,
    condensed: Option<f64>,
    stacked: Option<f64>,
    noise_condensed: f64,
    noise_stacked: f64,
    estimate_condensed: f64,
    estimate_stacked: f64,
    fe: f64,
    fe_error: f64,
}

#[test]
fn booster_high_modes_against_double_double() {
    let model = booster();
    // FE oracle: 0.25 m elements and their halves, Richardson.
    let t = Instant::now();
    let fe = common::fe_reference("booster", &model, MODES + 2, Mesh::MaxElementLength(0.25)).0;
    let t_fe = t.elapsed().as_secs_f64();
    assert_eq!(fe.zero_modes, 2);
    // Reference roots, bracketed from the FE frequencies.
    let t = Instant::now();
    let fe_omegas: Vec<f64> = fe.modes.iter().map(|m| m.omega).collect();
    let (reference, evaluations) = reference_roots(&model, &fe_omegas, MODES);
    let t_ref = t.elapsed().as_secs_f64();
    // The reference does not depend on its sub-piece design: twice the design frequency
    // (sub-pieces √2 shorter) moves modes 40 and 50 by at most two ulps.
    for k in [39, 49] {
        let w = reference[k];
        let mut finer = Reference::new(&model, 2.0 * w);
        let again = finer
            .root_in(w * (1.0 - 1e-13), w * (1.0 + 1e-13))
            .expect("a sign change");
        assert!(
            (again - w).abs() <= 4.0 * f64::EPSILON * w,
            "mode {}: {again} vs {w}",
            k + 1
        );
    }
    for k in 2..MODES {
        assert!(reference[k] > reference[k - 1], "reference roots ascend");
        let diff = (fe.modes[k].omega - reference[k]).abs();
        assert!(
            diff <= 3.0 * fe.modes[k].error,
            "mode {}: FE {} ± {} vs reference {}",
            k + 1,
            fe.modes[k].omega,
            fe.modes[k].error,
            reference[k]
        );
    }
    // The solver's characteristic functions.
    let t = Instant::now();
    let mut solver = Solver::new(model.clone(), &AnalysisOptions::default()).unwrap();
    let p = &mut solver.parts[0];
    p.design_for(1.05 * reference[MODES - 1]);
    let mut rows = Vec::new();
    for k in 2..MODES {
        let w = reference[k];
        // What a search finds from a wide bracket (a third of the gap to the neighbours each
        // side), and how wide the band of sign noise about the root is.
        let gap = (w - reference[k - 1]).min(if k + 1 < MODES {
            reference[k + 1] - w
        } else {
            w - reference[k - 1]
        });
        let g = (0.3 * gap / w).min(1e-3);
        let condensed = illinois(|x| p.det_condensed(x).value(), w * (1.0 - g), w * (1.0 + g));
        let stacked = illinois(|x| p.det_stacked(x).value(), w * (1.0 - g), w * (1.0 + g));
        let noise_condensed = noise_radius(|x| p.det_condensed(x).phase, w, g);
        let noise_stacked = noise_radius(|x| p.det_stacked(x).phase, w, g);
        // root_error evaluates the hybrid Δ: below the switch it is the condensed one.
        let stacked_used = p.uses_stacked(w);
        let estimate = |p: &mut PartSolver, x: Option<f64>| x.map(|x| p.root_error(x, 1)).unwrap_or(f64::NAN);
        let (estimate_condensed, estimate_stacked) = if stacked_used {
            (f64::NAN, estimate(p, stacked))
        } else {
            (estimate(p, condensed), f64::NAN)
        };
        rows.push(Row {
            mode: k + 1,
            reference: w,
            growth: path_growth(p, w),
            stacked_used,
            condensed,
            stacked,
            noise_condensed,
            noise_stacked,
            estimate_condensed,
            estimate_stacked,
            fe: fe.modes[k].omega,
            fe_error: fe.modes[k].error,
        });
    }
    let t_tmm = t.elapsed().as_secs_f64();
    // The search itself, lowest 20.
    let t = Instant::now();
    let sp = solver.solve(Target::Lowest(20)).unwrap();
    let t_solve = t.elapsed().as_secs_f64();
    println!(
        "FE {t_fe:.2} s, reference {t_ref:.2} s ({evaluations} double-double determinants), \
         f64 characteristic functions {t_tmm:.2} s, solve(Lowest(20)) {t_solve:.2} s"
    );
    let rel = |x: Option<f64>, w: f64| {
        x.map(|x| format!("{:8.1e}", (x - w).abs() / w))
            .unwrap_or("    lost".into())
    };
    let est = |e: f64, w: f64| {
        if e.is_nan() {
            "       -".to_string()
        } else {
            format!("{:8.1e}", e / w)
        }
    };
    println!(
        "| mode | ω reference (rad/s) | Σβl | hybrid uses | condensed: root | noise | est. | stacked: root | noise | est. | FE | FE est. |"
    );
    println!("|---:|---:|---:|:---|---:|---:|---:|---:|---:|---:|---:|---:|");
    for r in &rows {
        let hybrid = if r.stacked_used { r.stacked } else { r.condensed };
        let _ = hybrid;
        println!(
            "| {} | {:.10} | {:.1} | {} | {} | {:8.1e} | {} | {} | {:8.1e} | {} | {:8.1e} | {:8.1e} |",
            r.mode,
            r.reference,
            r.growth,
            if r.stacked_used { "stacked" } else { "condensed" },
            rel(r.condensed, r.reference),
            r.noise_condensed,
            est(r.estimate_condensed, r.reference),
            rel(r.stacked, r.reference),
            r.noise_stacked,
            est(r.estimate_stacked, r.reference),
            (r.fe - r.reference).abs() / r.reference,
            r.fe_error / r.reference,
        );
    }
    let err = |x: Option<f64>, w: f64| x.map(|x| (x - w).abs() / w).unwrap_or(f64::INFINITY);
    let first_above = |f: &dyn Fn(&Row) -> f64| rows.iter().find(|r| f(r) > 1e-8).map(|r| r.mode);
    let hybrid_err = |r: &Row| err(if r.stacked_used { r.stacked } else { r.condensed }, r.reference);
    println!(
        "first mode above 1e-8: hybrid {:?}, condensed {:?}, stacked {:?}",
        first_above(&hybrid_err),
        first_above(&|r: &Row| err(r.condensed, r.reference)),
        first_above(&|r: &Row| err(r.stacked, r.reference)),
    );
    for r in &rows {
        // The hybrid: what a search finds, and the band of sign noise, within 1e-12 up to mode
        // 50 (measured: ≤ 2e-14 up to mode 6 (condensed), ≤ 7e-16 from 7 to 50 (stacked)).
        let bound = 1e-12;
        let noise = if r.stacked_used {
            r.noise_stacked
        } else {
            r.noise_condensed
        };
        assert!(
            hybrid_err(r) <= bound,
            "mode {}: hybrid error {:e}",
            r.mode,
            hybrid_err(r)
        );
        assert!(noise <= bound, "mode {}: hybrid noise {noise:e}", r.mode);
        // The condensed Ū_all alone: 1e-8 up to mode 19 (measured: up to 22).
        if r.mode <= 19 {
            let e = err(r.condensed, r.reference).max(r.noise_condensed);
            assert!(e <= 1e-8, "mode {}: condensed error {e:e}", r.mode);
        }
        // The estimate of the function the search uses must cover its actual error.
        let (x, e) = if r.stacked_used {
            (r.stacked, r.estimate_stacked)
        } else {
            (r.condensed, r.estimate_condensed)
        };
        if let Some(x) = x {
            let actual = (x - r.reference).abs();
            assert!(
                actual <= 3.0 * e + 1e-12 * r.reference,
                "mode {}: actual error {actual:e} but estimate {e:e}",
                r.mode
            );
        }
    }
    for m in sp.modes.iter().filter(|m| !m.rigid_body) {
        let w = reference[m.index - 1];
        assert_within("solve", m, w, 1e-12);
        assert!(
            (m.omega - w).abs() <= 1e-9 * w,
            "solve: mode {} error above 1e-9",
            m.index
        );
    }
}

/// LU with partial pivoting in `f64` on nonzeros only; the sign of the determinant.
fn lu_sign(mut a: nalgebra::DMatrix<f64>) -> f64 {
    let n = a.nrows();
    let mut sign = 1.0;
    let mut cols = Vec::new();
    for k in 0..n {
        let mut p = k;
        for i in k + 1..n {
            if a[(i, k)].abs() > a[(p, k)].abs() {
                p = i;
            }
        }
        if a[(p, k)] == 0.0 {
            return 0.0;
        }
        if p != k {
            a.swap_rows(p, k);
            sign = -sign;
        }
        let pivot = a[(k, k)];
        if pivot < 0.0 {
            sign = -sign;
        }
        cols.clear();
        cols.extend((k + 1..n).filter(|&j| a[(k, j)] != 0.0));
        for i in k + 1..n {
            let l = a[(i, k)] / pivot;
            if l != 0.0 {
                for &j in &cols {
                    let v = a[(k, j)];
                    a[(i, j)] -= l * v;
                }
            }
        }
    }
    sign
}

/// Every row divided by its 2-norm (`rows`), or every column (`!rows`).
fn unit_norms(a: &mut nalgebra::DMatrix<f64>, rows: bool) {
    let n = if rows { a.nrows() } else { a.ncols() };
    for k in 0..n {
        let s = if rows { a.row(k).norm() } else { a.column(k).norm() };
        if s > 0.0 {
            if rows {
                a.row_mut(k).unscale_mut(s);
            } else {
                a.column_mut(k).unscale_mut(s);
            }
        }
    }
}

/// Columns, then rows, divided by their 2-norms (the solver's former order).
fn columns_then_rows(u: &nalgebra::DMatrix<f64>) -> nalgebra::DMatrix<f64> {
    let mut a = u.clone();
    unit_norms(&mut a, false);
    unit_norms(&mut a, true);
    a
}

/// Rows, then columns, divided by their 2-norms.
fn rows_then_columns(u: &nalgebra::DMatrix<f64>) -> nalgebra::DMatrix<f64> {
    let mut a = u.clone();
    unit_norms(&mut a, true);
    unit_norms(&mut a, false);
    a
}

/// Where the stacked determinant's noise came from. At the booster's modes 40 and 50 the
/// stacked matrix as assembled in `f64` has its root where the reference has it (the same
/// matrix factorised in double-double was checked to agree to 1e-10 while writing this test),
/// and its LU shows no element growth; what cost the digits was the order of equilibration.
/// Columns divided by their 2-norms first, then the rows (the solver's former order): the sign
/// of `Δ` is noise within ~1e-9 to 1e-8 of the root. Rows first, then columns, with the same
/// partial-pivoting LU: no sign error down to 1e-13. The solver's `DetWorkspace` now uses the
/// second order; this test checks both the solver and the independent implementation here.
#[test]
fn stacked_noise_comes_from_the_equilibration_order() {
    let model = booster();
    let fe = common::fe_reference("booster", &model, MODES + 2, Mesh::MaxElementLength(0.25)).0;
    let guesses: Vec<f64> = fe.modes.iter().map(|m| m.omega).collect();
    let (reference, _) = reference_roots(&model, &guesses, MODES);
    let mut solver = Solver::new(model, &AnalysisOptions::default()).unwrap();
    let p = &mut solver.parts[0];
    p.design_for(1.05 * reference[MODES - 1]);
    for mode in [40, 50] {
        let w = reference[mode - 1];
        let far = 3e-6;
        let mut worst = [0.0_f64; 3];
        for side in [-1.0, 1.0] {
            let signs = |p: &mut PartSolver, x: f64| {
                let u = p.stacked_matrix(x);
                let mut ws = DetWorkspace::new(u.nrows());
                let solver_order = lu_sign(ws.equilibrate(&u).clone());
                [
                    solver_order,
                    lu_sign(rows_then_columns(&u)),
                    lu_sign(columns_then_rows(&u)),
                ]
            };
            let reference_signs = signs(p, w * (1.0 + side * far));
            let mut d = 1e-13;
            while d < far {
                let s = signs(p, w * (1.0 + side * d));
                for k in 0..3 {
                    if s[k] != reference_signs[k] {
                        worst[k] = worst[k].max(d);
                    }
                }
                d *= 10.0;
            }
        }
        println!(
            "mode {mode}: sign noise about the root: the solver {:.0e}, rows then columns {:.0e}, columns then rows {:.0e}",
            worst[0], worst[1], worst[2]
        );
        for (k, order) in [(0, "the solver"), (1, "rows then columns")] {
            assert!(worst[k] <= 1e-12, "mode {mode}: {order}: noise {:e}", worst[k]);
        }
    }
}

/// The booster's lowest 50 modes (`Target::Lowest(50)`, up to 2606 rad/s, Σβl ≈ 58) and its
/// frequencies up to 1620 rad/s (`Target::UpTo`: the lowest 40) against the double-double
/// reference, each within three times its own error estimate and within 1e-11 relative, with
/// the completeness check. Formerly refused with `ContourUnresolved { at: 2.61e6 }` (ω² of
/// mode 40): the sign-noise band of the former equilibration order (above) gave Brent
/// different points of it in different scans, kept as distinct roots, and the counting box's
/// edge between two of them ran through the band.
#[test]
fn booster_lowest_fifty_modes() {
    let model = booster();
    let fe = common::fe_reference("booster", &model, 52, Mesh::MaxElementLength(0.25)).0;
    let guesses: Vec<f64> = fe.modes.iter().map(|m| m.omega).collect();
    let (reference, _) = reference_roots(&model, &guesses, 50);
    // m̄(x) of every beam, for the mass integrals of the mode shapes.
    let mass_per_length = segment_masses(&model);
    for (target, n) in [(Target::Lowest(50), 50), (Target::UpTo(1620.0), 40)] {
        let mut solver = Solver::new(model.clone(), &AnalysisOptions::default()).unwrap();
        let t = Instant::now();
        let sp = solver.solve(target).unwrap();
        println!("{target:?}: solved in {:.2} s", t.elapsed().as_secs_f64());
        assert_eq!(sp.modes.len(), n);
        assert_eq!(sp.checks[0].counted as usize, sp.checks[0].found);
        assert!(sp.modes[0].rigid_body && sp.modes[1].rigid_body);
        for m in sp.modes.iter().filter(|m| !m.rigid_body) {
            let w = reference[m.index - 1];
            assert!(
                (m.omega - w).abs() <= 3.0 * m.error + 1e-12 * w && (m.omega - w).abs() <= 1e-11 * w,
                "{target:?}: mode {}: {} ± {:e} vs {w}",
                m.index,
                m.omega,
                m.error
            );
        }
        if n < 50 {
            continue;
        }
        // The shapes of modes 41 to 50 (two close pairs among them, 2.3e-5 and 8.6e-6 apart):
        // null vectors with small residuals, free ends (M = Q = 0), unit generalised mass and
        // mutually mass-orthogonal (trapezoid rule on 3000 samples per beam).
        let shapes: Vec<_> = sp.modes[40..50]
            .iter()
            .map(|m| solver.mode_shape(m, 3000).unwrap())
            .collect();
        let inner = |a: &mstmm_solver::ModeShape, b: &mstmm_solver::ModeShape| {
            let beams = a
                .beams
                .iter()
                .zip(&b.beams)
                .map(|(p, q)| (&p.x[..], &p.y[..], &q.y[..]));
            mass_product(&mass_per_length, beams)
        };
        for (i, a) in shapes.iter().enumerate() {
            let index = 41 + i;
            assert!(a.residual < 1e-10, "mode {index}: residual {:e}", a.residual);
            let scale = |f: fn(&mstmm_solver::BeamShape) -> &Vec<f64>| {
                a.beams.iter().flat_map(f).fold(0.0_f64, |m, v| m.max(v.abs()))
            };
            let (sm, sq) = (scale(|b| &b.m), scale(|b| &b.q));
            for b in &a.beams {
                for k in [0, b.x.len() - 1] {
                    assert!(
                        b.m[k].abs() < 1e-7 * sm && b.q[k].abs() < 1e-7 * sq,
                        "mode {index}: free end of {}",
                        b.beam
                    );
                }
            }
            for (j, b) in shapes.iter().enumerate() {
                let g = inner(a, b);
                let expected = if i == j { 1.0 } else { 0.0 };
                assert!(
                    (g - expected).abs() < 2e-3,
                    "modes {index}, {}: mass product {g}",
                    41 + j
                );
            }
        }
    }
}
