//! Clamped–free (cantilever) beam: `λL = 1.8751041, 4.6940911, 7.8547574`, and its mirror
//! image (free–clamped) gives the same frequencies.

mod common;

use common::one_beam;
use common::{assert_rel, lambda_l};
use mstmm_fem::{frequencies_with_error, FeBoundary, FeOptions};

const LAMBDA_L: [f64; 3] = [1.875_104_069, 4.694_091_133, 7.854_757_438];

#[test]
fn cantilever_matches_classical_values() {
    let mut rng = fastrand::Rng::with_seed(0xCF);
    let mut worst: f64 = 0.0;
    for case in 0..4 {
        let (l, ei, m) = (
            0.3 + 4.0 * rng.f64(),
            10f64.powf(5.0 * rng.f64()),
            0.2 + 50.0 * rng.f64(),
        );
        for (start, end) in [
            (FeBoundary::Clamped, FeBoundary::Free),
            (FeBoundary::Free, FeBoundary::Clamped),
        ] {
            let model = one_beam("cf", start, end, [l, ei, m, 0.0]);
            let est = frequencies_with_error(&model, &FeOptions::lowest(3, 24)).expect("solves");
            assert_eq!(est.zero_modes, 0);
            for (i, want) in LAMBDA_L.iter().enumerate() {
                let mode = est.modes[i];
                assert_rel(
                    lambda_l(mode.omega, l, ei, m),
                    *want,
                    1e-8,
                    &format!("case {case} {start:?}-{end:?} mode {i}"),
                );
                let exact = (want / l).powi(2) * (ei / m).sqrt();
                assert!((mode.omega - exact).abs() <= mode.error, "{mode:?} vs {exact}");
                worst = worst.max((lambda_l(mode.omega, l, ei, m) / want - 1.0).abs());
            }
        }
    }
    eprintln!("clamped-free worst relative error in λL: {worst:e}");
}
