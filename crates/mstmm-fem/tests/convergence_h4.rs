//! `ω²` converges like `h⁴`: successive differences shrink ~16× per halving of the mesh,
//! and the two-mesh error estimate of `frequencies_with_error` is consistent (it bounds the
//! error of the extrapolated value and matches the actual error of the fine mesh).

mod common;

use std::f64::consts::PI;

use common::one_beam;
use mstmm_fem::{frequencies, frequencies_with_error, FeBeam, FeBoundary, FeModel, FeOptions, FeSegment, Mesh, Modes};

fn stepped_cantilever() -> FeModel {
    let mut model = FeModel::new();
    model.add_beam(FeBeam::new(
        "stepped",
        FeBoundary::Clamped,
        FeBoundary::Free,
        vec![
            FeSegment::new(0.4, 300.0, 2.0, 150.0),
            FeSegment::new(0.5, 120.0, 1.2, 80.0),
            FeSegment::new(0.3, 40.0, 0.6, -30.0),
        ],
    ));
    model.add_spring((0, 0.7), (0, 1.2), 500.0);
    model.add_mass((0, 1.2), 0.3, 0.01);
    model
}

#[test]
fn differences_shrink_sixteen_fold_per_halving() {
    let model = stepped_cantilever();
    let w: Vec<Vec<f64>> = [2, 4, 8, 16]
        .iter()
        .map(|&n| {
            frequencies(&model, &FeOptions::lowest(4, n))
                .expect("solves")
                .omegas
                .iter()
                .map(|w| w * w)
                .collect()
        })
        .collect();
    for mode in 0..4 {
        for j in 0..2 {
            let d1 = w[j][mode] - w[j + 1][mode];
            let d2 = w[j + 1][mode] - w[j + 2][mode];
            let ratio = d1 / d2;
            eprintln!("mode {mode}, meshes {}-{}-{}: ratio {ratio:.3}", 2 << j, 4 << j, 8 << j);
            // Exact h⁴ gives 16; the higher-order terms matter on the coarsest meshes.
            let lo = if j == 0 { 10.0 } else { 14.5 };
            assert!(ratio > lo && ratio < 18.5, "mode {mode}: ratio {ratio}");
        }
    }
}

#[test]
fn error_estimate_is_consistent_with_the_actual_error() {
    // Pinned–pinned in tension: exact ω_n known.
    let (l, ei, m, s): (f64, f64, f64, f64) = (1.5, 200.0, 1.1, 400.0);
    let exact = |n: f64| (n * PI / l).powi(2) * (ei / m).sqrt() * (1.0 + s * l * l / (n * n * PI * PI * ei)).sqrt();
    let model = one_beam("pp", FeBoundary::Pinned, FeBoundary::Pinned, [l, ei, m, s]);
    for per_piece in [6, 12] {
        let est = frequencies_with_error(
            &model,
            &FeOptions {
                mesh: Mesh::PerPiece(per_piece),
                modes: Modes::Lowest(4),
            },
        )
        .expect("solves");
        for (i, mode) in est.modes.iter().enumerate() {
            let w = exact(i as f64 + 1.0);
            let err_r = (mode.omega - w).abs();
            let err_fine = (mode.fine - w).abs();
            eprintln!(
                "{per_piece}/piece mode {i}: extrapolated error {err_r:.2e}, fine {err_fine:.2e}, estimate {:.2e}",
                mode.error
            );
            assert!(
                err_r <= mode.error,
                "the estimate bounds the extrapolated value's error"
            );
            assert!(err_r < 0.2 * err_fine, "extrapolation gains accuracy");
            let ratio = mode.error / err_fine;
            assert!(ratio > 0.8 && ratio < 1.3, "estimate ≈ the fine mesh's error: {ratio}");
        }
    }
}
