//! Uniform free–free beam: two rigid-body modes at exactly zero, then the classical
//! `λL = 4.730041, 7.853205, 10.995608, 14.137165` (`λ⁴ = m̄ω²L⁴/EI`), for seeded random
//! `L`, `EI`, `m̄`.

mod common;

use common::one_beam;
use common::{assert_rel, lambda_l};
use mstmm_fem::{frequencies_with_error, FeBoundary, FeOptions};

const LAMBDA_L: [f64; 4] = [4.730_040_745, 7.853_204_624, 10.995_607_838, 14.137_165_491];

#[test]
fn free_free_beam_matches_classical_values() {
    let mut rng = fastrand::Rng::with_seed(0xF1EE);
    let mut worst: f64 = 0.0;
    for case in 0..5 {
        let (l, ei, m) = if case == 0 {
            (1.0, 1.0, 1.0)
        } else {
            (
                0.5 + 5.0 * rng.f64(),
                10f64.powf(6.0 * rng.f64()),
                0.1 + 100.0 * rng.f64(),
            )
        };
        let model = one_beam("ff", FeBoundary::Free, FeBoundary::Free, [l, ei, m, 0.0]);
        let est = frequencies_with_error(&model, &FeOptions::lowest(6, 40)).expect("solves");
        assert_eq!(est.zero_modes, 2, "case {case}: two rigid-body modes");
        assert_eq!(est.modes[0].omega, 0.0);
        assert_eq!(est.modes[1].omega, 0.0);
        assert!(est.non_real.is_empty());
        for (i, want) in LAMBDA_L.iter().enumerate() {
            let mode = est.modes[2 + i];
            let got = lambda_l(mode.omega, l, ei, m);
            assert_rel(got, *want, 1e-8, &format!("case {case}, mode {i}"));
            worst = worst.max((got / want - 1.0).abs());
            // The error estimate covers the actual error.
            let exact_omega = (want / l).powi(2) * (ei / m).sqrt();
            assert!(
                (mode.omega - exact_omega).abs() <= mode.error,
                "case {case} mode {i}: {mode:?} vs {exact_omega}"
            );
        }
    }
    eprintln!("free-free worst relative error in λL: {worst:e}");
}
