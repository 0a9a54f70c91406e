//! libFuzzer target: the fuzzer's bytes seed `mstmm_fuzz::generate::structurally_valid`, and
//! the model goes through analyse, compile and `Solver::solve_with(Target::Lowest(3..=6))` with
//! a search limit. A solve must return a typed error or a spectrum whose completeness check
//! holds; a panic, a broken promise (asserted below) or a libFuzzer timeout (`-timeout=20`) is a
//! finding.

#![no_main]

use libfuzzer_sys::fuzz_target;
use mstmm_fuzz::generate::{search_limit, structurally_valid};
use mstmm_solver::{SearchOptions, Solver, Target};
use mstmm_topology::AnalysisOptions;

fuzz_target!(|data: &[u8]| {
    let mut seed = [0u8; 8];
    for (i, b) in data.iter().take(8).enumerate() {
        seed[i] = *b;
    }
    let mut rng = fastrand::Rng::with_seed(u64::from_le_bytes(seed));
    let n = rng.usize(3..=6);
    let Ok(model) = structurally_valid(&mut rng).validate() else {
        return;
    };
    let omega_limit = Some(search_limit(&model));
    let Ok(mut solver) = Solver::new(model, &AnalysisOptions::default()) else {
        return;
    };
    let options = SearchOptions { omega_limit };
    if let Ok(sp) = solver.solve_with(Target::Lowest(n), &options) {
        assert_eq!(sp.modes.len(), n);
        for c in &sp.checks {
            assert_eq!(c.counted as usize, c.found);
        }
        for w in sp.modes.windows(2) {
            assert!(w[1].omega >= w[0].omega);
        }
        assert!(sp.modes.iter().all(|m| m.omega.is_finite() && m.error.is_finite()));
    }
});
