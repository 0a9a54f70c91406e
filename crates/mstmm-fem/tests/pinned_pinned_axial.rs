//! Pinned–pinned beam under constant tension and compression:
//! `ω_n = (nπ/L)²·√(EI/m̄)·√(1 + S L²/(n²π² EI))`, to 1e-8 after Richardson extrapolation.
//! The non-symmetric end terms act only on pinned (removed) deflections here.

mod common;

use std::f64::consts::PI;

use common::assert_rel;
use common::one_beam;
use mstmm_fem::{frequencies_with_error, FeBoundary, FeOptions};

fn exact(n: usize, l: f64, ei: f64, m: f64, s: f64) -> f64 {
    let nn = n as f64;
    (nn * PI / l).powi(2) * (ei / m).sqrt() * (1.0 + s * l * l / (nn * nn * PI * PI * ei)).sqrt()
}

#[test]
fn pinned_pinned_beam_in_tension_and_compression() {
    let mut rng = fastrand::Rng::with_seed(0x9199);
    let mut worst: f64 = 0.0;
    for case in 0..8 {
        let (l, ei, m) = (
            0.5 + 3.0 * rng.f64(),
            10f64.powf(1.0 + 4.0 * rng.f64()),
            0.5 + 20.0 * rng.f64(),
        );
        let euler = PI * PI * ei / (l * l);
        // Compression up to 90 % of the Euler load, tension up to 20 times it.
        let s = if case % 2 == 0 {
            -0.9 * euler * rng.f64()
        } else {
            20.0 * euler * rng.f64()
        };
        let model = one_beam("pp", FeBoundary::Pinned, FeBoundary::Pinned, [l, ei, m, s]);
        let est = frequencies_with_error(&model, &FeOptions::lowest(4, 40)).expect("solves");
        assert_eq!(est.zero_modes, 0);
        assert!(est.non_real.is_empty(), "{:?}", est.non_real);
        for n in 1..=4 {
            let mode = est.modes[n - 1];
            let want = exact(n, l, ei, m, s);
            assert_rel(mode.omega, want, 1e-8, &format!("case {case} (S = {s}), mode {n}"));
            assert!(
                (mode.omega - want).abs() <= mode.error,
                "case {case} mode {n}: {mode:?} vs {want}"
            );
            worst = worst.max((mode.omega / want - 1.0).abs());
        }
    }
    eprintln!("pinned-pinned worst relative error {worst:e}");
}

#[test]
fn compression_beyond_euler_load_is_reported_as_divergence() {
    // S = −1.5·π²EI/L²: the first mode has λ = ω² < 0; it must not be silently dropped.
    let (l, ei, m) = (1.0, 100.0, 1.0);
    let s = -1.5 * PI * PI * ei / (l * l);
    let model = one_beam("pp", FeBoundary::Pinned, FeBoundary::Pinned, [l, ei, m, s]);
    let est = frequencies_with_error(&model, &FeOptions::lowest(3, 16)).expect("solves");
    assert_eq!(est.non_real.len(), 1, "{:?}", est.non_real);
    let lam = est.non_real[0];
    let want = exact(1, l, ei, m, s).powi(2); // formula continues to negative ω²
    let want = if want.is_nan() {
        -(PI / l).powi(4) * ei / m * 0.5
    } else {
        want
    };
    assert!(lam.im == 0.0 || lam.im.abs() < 1e-9 * lam.norm());
    assert_rel(lam.re, want, 1e-6, "negative eigenvalue");
    assert_rel(est.modes[0].omega, exact(2, l, ei, m, s), 1e-8, "second mode");
}
