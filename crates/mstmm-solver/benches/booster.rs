//! Benchmark (not a test): the booster's lowest 20 modes by MSTMM — wall time, Δ evaluations
//! per converged root, and the cost of one Δ(ω) evaluation — against the in-repo FE oracle
//! solving the same booster (two meshes and Richardson extrapolation), measured in the same run.
//!
//! Run: `cargo bench -p mstmm-solver --bench booster` (release profile).

use mstmm_fem::{frequencies_with_error, FeOptions};
use mstmm_solver::{Solver, Target};
use mstmm_testkit::bench::time;
use mstmm_testkit::fe::fe_model;
use mstmm_testkit::models::BOOSTER_JSON;
use mstmm_topology::{AnalysisOptions, Model};
use std::time::Duration;

fn main() {
    let text = BOOSTER_JSON;
    let model = Model::from_json(text).expect("valid booster");
    let reps = 20;

    let once = Duration::ZERO;
    let (t_solve, _, (spectrum, real_evals, complex_evals)) = time(reps, once, || {
        let mut solver = Solver::new(model.clone(), &AnalysisOptions::default()).expect("compiles");
        let sp = solver.solve(Target::Lowest(20)).expect("solves");
        let (r, c) = (sp.real_evaluations, sp.complex_evaluations);
        (sp, r, c)
    });
    let flexible = spectrum.modes.iter().filter(|m| !m.rigid_body).count();

    let mut solver = Solver::new(model.clone(), &AnalysisOptions::default()).expect("compiles");
    let n_eval = 2000;
    let (t_eval, _, _) = time(5, once, || {
        let mut acc = 0.0;
        for i in 0..n_eval {
            acc += solver.parts[0].det(1.0 + i as f64 * 0.17).log_abs;
        }
        acc
    });

    let fe = fe_model(&model);
    let (t_fe, _, est) = time(3, once, || {
        frequencies_with_error(&fe, &FeOptions::lowest(22, 16)).expect("FE solves")
    });
    let worst_fe_vs_tmm = spectrum
        .modes
        .iter()
        .zip(&est.modes)
        .filter(|(t, _)| !t.rigid_body)
        .map(|(t, f)| (t.omega - f.omega).abs() / t.omega)
        .fold(0.0_f64, f64::max);

    println!("booster, lowest 20 modes (2 rigid-body + {flexible} flexible), median of {reps} runs");
    println!(
        "  MSTMM solve (analysis + compile + search + completeness check): {:>10.3} ms",
        t_solve * 1e3
    );
    println!(
        "  Δ evaluations: {real_evals} real ({:.1} per flexible root) + {complex_evals} complex (argument-principle count)",
        real_evals as f64 / flexible as f64
    );
    println!(
        "  one real Δ(ω) evaluation, hybrid `det` over ω = 1 … 341 rad/s (condensed 16x16 below about 68 rad/s, stacked above; see the delta_scaling bench for each alone): {:>10.3} µs",
        t_eval * 1e6 / n_eval as f64
    );
    println!(
        "  FE baseline (16 elements per piece and its halving, Richardson; {} and {} DOFs): {:>10.3} ms",
        est.coarse.dofs,
        est.fine.dofs,
        t_fe * 1e3
    );
    println!("  worst relative difference FE vs MSTMM over the 18 flexible modes: {worst_fe_vs_tmm:.2e}");
    println!("  speed ratio FE : MSTMM = {:.1}", t_fe / t_solve);
}
