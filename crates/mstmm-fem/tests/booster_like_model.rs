//! A booster-like model of the size the oracle is meant for: a core of 20 segments and two
//! identical boosters of 10 segments, all free–free under thrust-like compression, coupled by
//! two springs per booster. It keeps its two rigid-body modes, and its booster-antisymmetric
//! modes (boosters in opposite phase, core at rest, so the springs act as ground springs on
//! each booster) equal the modes of one booster on ground springs.

use mstmm_fem::{frequencies, FeBeam, FeBoundary, FeModel, FeOptions, FeSegment};

fn segments(n: usize, l: f64, ei: f64, m: f64, thrust: f64) -> Vec<FeSegment> {
    (0..n)
        .map(|k| {
            let f = k as f64 / n as f64;
            FeSegment::new(
                l / n as f64,
                ei * (1.0 + 0.5 * (7.0 * f).sin()),
                m * (1.0 + 0.3 * (5.0 * f).cos()),
                -thrust * (1.0 - (k as f64 + 0.5) / n as f64),
            )
        })
        .collect()
}

const K: f64 = 1e7;
const SPRINGS: [(f64, f64); 2] = [(2.3, 0.7), (13.1, 14.2)];

fn booster() -> FeBeam {
    FeBeam::new(
        "booster",
        FeBoundary::Free,
        FeBoundary::Free,
        segments(10, 15.0, 1e8, 400.0, 8e5),
    )
}

#[test]
fn booster_like_model_solves_and_has_its_symmetries() {
    let mut model = FeModel::new();
    let core = model.add_beam(FeBeam::new(
        "core",
        FeBoundary::Free,
        FeBoundary::Free,
        segments(20, 30.0, 5e8, 800.0, 2e6),
    ));
    for _ in 0..2 {
        let b = model.add_beam(booster());
        for (xc, xb) in SPRINGS {
            model.add_spring((core, xc), (b, xb), K);
        }
    }
    let options = FeOptions::lowest(16, 8);
    let s = frequencies(&model, &options).expect("solves");
    assert!(s.dofs > 700, "{} dofs", s.dofs);
    assert_eq!(s.zero_modes, 2);
    assert!(s.non_real.is_empty(), "{:?}", s.non_real);

    let mut single = FeModel::new();
    let b = single.add_beam(booster());
    for (_, xb) in SPRINGS {
        single.add_ground_spring((b, xb), K);
    }
    let one = frequencies(&single, &FeOptions::lowest(4, 8)).expect("solves");
    assert_eq!(one.zero_modes, 0);
    let mut matched = 0;
    for (i, &w) in one.omegas.iter().enumerate() {
        if w > *s.omegas.last().expect("modes") {
            break;
        }
        matched += 1;
        let j = (0..s.omegas.len()).min_by(|&p, &q| (s.omegas[p] - w).abs().total_cmp(&(s.omegas[q] - w).abs()));
        let j = j.expect("non-empty");
        let allowed = 2.0 * (one.rounding_errors[i] + s.rounding_errors[j]);
        assert!(
            (s.omegas[j] - w).abs() <= allowed,
            "booster mode {w} vs {} (±{allowed})",
            s.omegas[j]
        );
        eprintln!(
            "booster mode {w}: |Δ| = {:.1e} (allowed {allowed:.1e})",
            (s.omegas[j] - w).abs()
        );
    }
    assert!(
        matched >= 2,
        "only {matched} booster modes below ω = {}",
        s.omegas.last().expect("modes")
    );
}
