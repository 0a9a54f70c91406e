//! Benchmark (not a test): the booster's lowest 20 modes by MSTMM — wall time, and `Δ`
//! evaluations per converged root, real (search) and complex (completeness count) separately —
//! against the in-repo FE oracle (`mstmm-fem`) on the same booster, with the mesh refined until
//! its first 20 frequencies agree with MSTMM to 1e-8 relative, or as far as its rounding allows,
//! all measured in the same run. Reports the speed ratio at equal accuracy; asserts nothing
//! about speed.
//!
//! Run (release profile): `cargo bench -p mstmm-solver --bench booster_vs_fe`.

use mstmm_fem::{frequencies, frequencies_with_error, FeModel, FeOptions, Mesh, Modes};
use mstmm_solver::{Solver, Spectrum, Target};
use mstmm_testkit::bench::{median, time};
use mstmm_testkit::fe::fe_model;
use mstmm_testkit::models::BOOSTER_JSON;
use mstmm_topology::{AnalysisOptions, Model};
use std::time::{Duration, Instant};

const MODES: usize = 20;
const GOAL: f64 = 1e-8;

/// Worst relative difference of the flexible modes, and whether the rigid-body count agrees.
fn worst(reference: &Spectrum, omegas: &[f64], zero_modes: usize) -> (f64, bool) {
    let rigid = reference.modes.iter().filter(|m| m.rigid_body).count();
    let w = reference
        .modes
        .iter()
        .zip(omegas)
        .filter(|(t, _)| !t.rigid_body)
        .map(|(t, f)| (t.omega - f).abs() / t.omega)
        .fold(0.0_f64, f64::max);
    let complete = omegas.len() >= reference.modes.len() && zero_modes == rigid;
    (if complete { w } else { f64::INFINITY }, zero_modes == rigid)
}

struct FeRow {
    method: &'static str,
    h: f64,
    dofs: usize,
    time: f64,
    reps: usize,
    worst: f64,
    own_error: f64,
}

fn main() {
    let text = BOOSTER_JSON;
    let model = Model::from_json(text).expect("valid booster");

    // --- MSTMM -----------------------------------------------------------------------------
    let (t_build, _, _) = time(20, Duration::from_millis(500), || {
        Solver::new(model.clone(), &AnalysisOptions::default()).expect("compiles")
    });
    let mut solve_times = Vec::new();
    let mut spectrum = None;
    let start = Instant::now();
    while solve_times.len() < 20 || (start.elapsed().as_secs_f64() < 2.0 && solve_times.len() < 51) {
        let mut solver = Solver::new(model.clone(), &AnalysisOptions::default()).expect("compiles");
        let t = Instant::now();
        let sp = solver.solve(Target::Lowest(MODES)).expect("solves");
        solve_times.push(t.elapsed().as_secs_f64());
        spectrum = Some(sp);
    }
    let reps = solve_times.len();
    let t_solve = median(solve_times);
    let t_mstmm = t_build + t_solve;
    let spectrum = spectrum.expect("solved");
    let rigid = spectrum.modes.iter().filter(|m| m.rigid_body).count();
    let flexible = spectrum.modes.len() - rigid;
    let flexible_roots = spectrum.modes.iter().filter(|m| !m.rigid_body && m.copy == 0).count();
    let check = &spectrum.checks[0];
    // The share of the per-root error estimate (PartSolver::root_error) in the real count.
    let mut solver = Solver::new(model.clone(), &AnalysisOptions::default()).expect("compiles");
    let part = &mut solver.parts[0];
    let before = part.real_evaluations;
    let _ = part.root_error(spectrum.modes[rigid].omega, 1);
    let per_root_error = part.real_evaluations - before;
    // Where the precise real Δ switches from the condensed to the stacked matrix.
    let (mut lo, mut hi) = (0.0_f64, 1e5_f64);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if part.uses_stacked(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let omega_stacked = hi;
    let above = spectrum
        .modes
        .iter()
        .filter(|m| !m.rigid_body && m.omega > omega_stacked)
        .count();
    let worst_mstmm_err = spectrum
        .modes
        .iter()
        .filter(|m| !m.rigid_body)
        .map(|m| m.error / m.omega)
        .fold(0.0_f64, f64::max);

    println!("booster, lowest {MODES} modes by MSTMM ({rigid} rigid-body + {flexible} flexible, {flexible_roots} distinct flexible roots)");
    println!("| quantity | value |");
    println!("|---|---|");
    println!(
        "| analysis + compile (`Solver::new`), median of 20+ | {:.3} ms |",
        t_build * 1e3
    );
    println!(
        "| `solve(Target::Lowest(20))` (search + completeness check + error estimates), median of {reps} | {:.3} ms |",
        t_solve * 1e3
    );
    println!("| total | {:.3} ms |", t_mstmm * 1e3);
    println!(
        "| real Δ evaluations | {} ({:.1} per flexible root, {:.1} per mode; of these {} per root are the error estimate) |",
        spectrum.real_evaluations,
        spectrum.real_evaluations as f64 / flexible_roots as f64,
        spectrum.real_evaluations as f64 / MODES as f64,
        per_root_error
    );
    println!(
        "| complex Δ evaluations (argument-principle count, box Re ω² ∈ [{:.3e}, {:.3e}]) | {} ({:.1} per flexible root) |",
        check.z_left,
        check.z_right,
        spectrum.complex_evaluations,
        spectrum.complex_evaluations as f64 / flexible_roots as f64
    );
    println!(
        "| count: zeros counted / roots found, worst rounding | {} / {}, {:.2e} |",
        check.counted, check.found, check.worst_rounding
    );
    println!("| largest estimated relative error of a flexible ω | {worst_mstmm_err:.1e} |");
    println!(
        "| precise real Δ from the stacked matrix above | {omega_stacked:.1} rad/s ({above} of the {flexible} flexible roots) |"
    );
    println!(
        "| ω₃ … ω₂₀ (rad/s) | {:.6} … {:.6} |",
        spectrum.modes[rigid].omega,
        spectrum.modes.last().expect("modes").omega
    );

    // --- FE oracle --------------------------------------------------------------------------
    let rows = fe_sweep(&fe_model(&model), &spectrum);
    report(
        "FE oracle on the same booster (K non-symmetric: block Arnoldi)",
        &rows,
        t_mstmm,
    );

    // --- The symmetric case: the booster without thrust (block Lanczos) ---------------------
    let mut json: serde_json::Value = serde_json::from_str(text).expect("booster JSON");
    for beam in json["beams"].as_array_mut().expect("beams") {
        beam.as_object_mut().expect("beam").remove("thrust");
    }
    let unloaded = Model::from_json(&json.to_string()).expect("valid booster without thrust");
    let (t_unloaded, _, spectrum) = time(5, Duration::from_secs(1), || {
        let mut solver = Solver::new(unloaded.clone(), &AnalysisOptions::default()).expect("compiles");
        solver.solve(Target::Lowest(MODES)).expect("solves")
    });
    println!();
    println!(
        "booster without thrust (K symmetric), lowest {MODES} modes by MSTMM: {:.3} ms (analysis, compile, solve)",
        t_unloaded * 1e3
    );
    let rows = fe_sweep(&fe_model(&unloaded), &spectrum);
    report(
        "FE oracle on the booster without thrust (K symmetric: block Lanczos)",
        &rows,
        t_unloaded,
    );
}

/// The FE mesh sweep on `fe` against the MSTMM `spectrum`: for the single mesh and the
/// Richardson pair, `h` halved until the agreement stops improving (rounding) or the goal is
/// met twice in a row.
fn fe_sweep(fe: &FeModel, spectrum: &Spectrum) -> Vec<FeRow> {
    let mut rows: Vec<FeRow> = Vec::new();
    // Single mesh: h halved until the agreement stops improving (rounding) or the goal is met
    // twice in a row.
    let budget = Duration::from_secs(3);
    for (method, richardson) in [("single mesh", false), ("Richardson pair h, h/2", true)] {
        let mut best = f64::INFINITY;
        let mut worse = 0;
        let mut met = 0;
        let mut h = 4.0;
        while h > 1e-3 {
            let opts = FeOptions {
                mesh: Mesh::MaxElementLength(h),
                modes: Modes::Lowest(MODES),
            };
            let row = if richardson {
                let (t, n, est) = time(3, budget, || frequencies_with_error(fe, &opts).expect("FE solves"));
                let (w, _) = worst(spectrum, &est.omegas(), est.zero_modes);
                let own = est
                    .modes
                    .iter()
                    .skip(est.zero_modes)
                    .map(|m| m.error / m.omega)
                    .fold(0.0_f64, f64::max);
                FeRow {
                    method,
                    h,
                    dofs: est.fine.dofs,
                    time: t,
                    reps: n,
                    worst: w,
                    own_error: own,
                }
            } else {
                let (t, n, sp) = time(3, budget, || frequencies(fe, &opts).expect("FE solves"));
                let (w, _) = worst(spectrum, &sp.omegas, sp.zero_modes);
                let own = sp
                    .omegas
                    .iter()
                    .zip(&sp.rounding_errors)
                    .skip(sp.zero_modes)
                    .map(|(w, e)| e / w)
                    .fold(0.0_f64, f64::max);
                FeRow {
                    method,
                    h,
                    dofs: sp.dofs,
                    time: t,
                    reps: n,
                    worst: w,
                    own_error: own,
                }
            };
            eprintln!(
                "  FE {method}, h = {h}: {} DOFs, {:.3} ms, worst {:.2e}",
                row.dofs,
                row.time * 1e3,
                row.worst
            );
            let w = row.worst;
            rows.push(row);
            if w <= GOAL {
                met += 1;
            }
            if w < best {
                best = w;
                worse = 0;
            } else {
                worse += 1;
            }
            if met >= 2 || worse >= 2 {
                break;
            }
            h /= 2.0;
        }
    }

    rows
}

/// The sweep's table and, per method, the cheapest mesh within the goal.
fn report(title: &str, rows: &[FeRow], t_mstmm: f64) {
    println!();
    println!("{title}, lowest {MODES} modes (`Mesh::MaxElementLength(h)`, `Modes::Lowest(20)`)");
    println!("| method | h (m) | DOFs (finest mesh) | time (median) | reps | worst rel. diff. vs MSTMM (18 flexible) | FE's own rounding / error estimate (rel.) | t_FE / t_MSTMM |");
    println!("|---|---|---|---|---|---|---|---|");
    for r in rows {
        println!(
            "| {} | {} | {} | {:.3} ms | {} | {:.2e} | {:.1e} | {:.1} |",
            r.method,
            r.h,
            r.dofs,
            r.time * 1e3,
            r.reps,
            r.worst,
            r.own_error,
            r.time / t_mstmm
        );
    }
    println!();
    for method in ["single mesh", "Richardson pair h, h/2"] {
        let candidates: Vec<&FeRow> = rows.iter().filter(|r| r.method == method).collect();
        let reached: Vec<&&FeRow> = candidates.iter().filter(|r| r.worst <= GOAL).collect();
        match reached.iter().min_by(|a, b| a.time.total_cmp(&b.time)) {
            Some(r) => println!(
                "{method}: cheapest mesh within {GOAL:.0e}: h = {} ({} DOFs), {:.3} ms against MSTMM {:.3} ms; speed MSTMM : FE = t_FE / t_MSTMM = {:.2}",
                r.h,
                r.dofs,
                r.time * 1e3,
                t_mstmm * 1e3,
                r.time / t_mstmm
            ),
            None => {
                let r = candidates
                    .iter()
                    .min_by(|a, b| a.worst.total_cmp(&b.worst))
                    .expect("at least one mesh");
                println!(
                    "{method}: {GOAL:.0e} not reached; best agreement {:.2e} at h = {} ({} DOFs), {:.3} ms; speed MSTMM : FE at that accuracy = t_FE / t_MSTMM = {:.2}",
                    r.worst,
                    r.h,
                    r.dofs,
                    r.time * 1e3,
                    r.time / t_mstmm
                );
            }
        }
    }
}
