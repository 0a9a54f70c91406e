//! Two identical free–free beams joined by springs at equal `x` on both: in the in-phase
//! motion no spring is stretched, so every frequency of the single beam (meshed identically)
//! is a frequency of the pair, and only the two in-phase rigid-body modes stay at zero.

mod common;

use mstmm_fem::{frequencies, frequencies_with_error, FeBeam, FeBoundary, FeModel, FeOptions, FeSegment, Mesh, Modes};

fn random_beam(rng: &mut fastrand::Rng) -> Vec<FeSegment> {
    (0..3)
        .map(|_| {
            FeSegment::new(
                0.3 + rng.f64(),
                50.0 + 200.0 * rng.f64(),
                0.5 + rng.f64(),
                -20.0 * rng.f64(),
            )
        })
        .collect()
}

#[test]
fn in_phase_modes_equal_the_single_beam() {
    let mut rng = fastrand::Rng::with_seed(0xC0DE);
    for case in 0..4 {
        let segs = random_beam(&mut rng);
        let len: f64 = segs.iter().map(|s| s.length).sum();
        let points: Vec<f64> = (0..2 + case).map(|_| len * rng.f64()).collect();
        let mut pair = FeModel::new();
        let a = pair.add_beam(FeBeam::new("a", FeBoundary::Free, FeBoundary::Free, segs.clone()));
        let b = pair.add_beam(FeBeam::new("b", FeBoundary::Free, FeBoundary::Free, segs.clone()));
        let mut single = FeModel::new();
        let s = single.add_beam(FeBeam::new("a", FeBoundary::Free, FeBoundary::Free, segs.clone()));
        for &x in &points {
            pair.add_spring((a, x), (b, x), 1e3 * (0.1 + rng.f64()));
            // A spring of zero stiffness puts a node at the same place: identical meshes.
            single.add_ground_spring((s, x), 0.0);
        }
        let options = FeOptions {
            mesh: Mesh::PerPiece(6),
            modes: Modes::Lowest(14),
        };
        let single_options = FeOptions {
            modes: Modes::Lowest(6),
            ..options
        };
        let pair_s = frequencies(&pair, &options).expect("pair solves");
        let single_s = frequencies(&single, &single_options).expect("single solves");
        assert_eq!(single_s.zero_modes, 2);
        assert_eq!(
            pair_s.zero_modes, 2,
            "case {case}: only the in-phase rigid-body modes are free: {:?} {:?} {:?} points {points:?} segs {segs:?}",
            pair_s.omegas, pair_s.zero_mode_lambdas, pair_s.lambda_rounding
        );
        for &w in &single_s.omegas[2..] {
            let nearest = pair_s
                .omegas
                .iter()
                .map(|&v| (v - w).abs())
                .fold(f64::INFINITY, f64::min);
            let i = single_s.omegas.iter().position(|&v| v == w).expect("present");
            let allowed =
                2.0 * (single_s.rounding_errors[i] + pair_s.rounding_errors.iter().cloned().fold(0.0, f64::max));
            eprintln!("case {case}: ω = {w:.6}, |Δ| = {nearest:.2e}, allowed {allowed:.2e}");
            assert!(
                nearest <= allowed,
                "case {case}: single-beam ω = {w} missing from the pair: {:?}",
                pair_s.omegas
            );
        }
        // The same holds for the extrapolated values.
        let pair_e = frequencies_with_error(&pair, &options).expect("pair solves");
        let single_e = frequencies_with_error(&single, &single_options).expect("solves");
        for m in &single_e.modes[2..] {
            let nearest = pair_e
                .modes
                .iter()
                .map(|v| (v.omega - m.omega).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(nearest <= 1e-9 * m.omega + m.error, "case {case}: {m:?}");
        }
    }
}
