//! The seed's Sect. 3 example: an unloaded free–free beam and a pinned–pinned beam in tension
//! (`S = 666.68 N`, `a = S L²/EI = 4`) coupled by three springs `K = 100·EI/L³` at equal `x`
//! on both beams, `ξ = ξ₁, 0.5, 1 − ξ₁`. Reference `ω̄ = (m̄ω²L⁴/EI)^{1/4}` from an independent
//! FE model, reproduced to 2e-6.

mod common;

use common::assert_rel;
use mstmm_fem::{frequencies_with_error, FeBeam, FeBoundary, FeEstimate, FeModel, FeOptions, Mesh, Modes};

const L: f64 = 1.0;
const EI: f64 = 166.67;
const M: f64 = 0.78;

fn two_beams(springs: &[f64]) -> FeModel {
    let mut model = FeModel::new();
    let upper = model.add_beam(FeBeam::uniform(
        "upper",
        FeBoundary::Free,
        FeBoundary::Free,
        L,
        EI,
        M,
        0.0,
    ));
    let lower = model.add_beam(FeBeam::uniform(
        "lower",
        FeBoundary::Pinned,
        FeBoundary::Pinned,
        L,
        EI,
        M,
        666.68,
    ));
    for &xi in springs {
        model.add_spring((upper, xi * L), (lower, xi * L), 100.0 * EI / L.powi(3));
    }
    model
}

fn omega_bar(omega: f64) -> f64 {
    (M * omega * omega * L.powi(4) / EI).powf(0.25)
}

fn solve(model: &FeModel, k: usize) -> FeEstimate {
    let options = FeOptions {
        mesh: Mesh::MaxElementLength(L / 32.0),
        modes: Modes::Lowest(k),
    };
    frequencies_with_error(model, &options).expect("solves")
}

#[track_caller]
fn check(est: &FeEstimate, skip: usize, want: &[f64], label: &str) {
    let got: Vec<f64> = est.modes[skip..skip + want.len()]
        .iter()
        .map(|m| omega_bar(m.omega))
        .collect();
    eprintln!("{label}: ω̄ = {got:.8?}");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert_rel(*g, *w, 2e-6, &format!("{label}, mode {}", i + 1));
        // The FE's own error estimate is far below the tolerance.
        let m = est.modes[skip + i];
        assert!(m.error < 1e-6 * m.omega, "{label} mode {i}: {m:?}");
    }
}

#[test]
fn springs_at_0_2_0_5_0_8() {
    let est = solve(&two_beams(&[0.2, 0.5, 0.8]), 8);
    assert_eq!(est.zero_modes, 0);
    assert!(est.non_real.is_empty());
    let want = [
        2.849384, 3.601030, 4.748817, 5.380846, 6.755855, 7.933210, 9.675992, 11.103553,
    ];
    check(&est, 0, &want, "ξ₁ = 0.2");
}

#[test]
fn one_spring_at_midspan() {
    // ξ₁ = 0.5: the three positions coincide. The reference values are those of ONE spring of
    // stiffness K there (three coincident springs are one spring of 3K, checked below); the
    // upper beam can rotate rigidly about the attachment point.
    let est = solve(&two_beams(&[0.5]), 5);
    assert_eq!(est.zero_modes, 1, "{:?}", est.modes);
    check(
        &est,
        1,
        &[2.355882, 4.100352, 5.234587, 6.436627],
        "ξ₁ = 0.5 (one spring K)",
    );
}

#[test]
fn coincident_springs_add_up() {
    let three = solve(&two_beams(&[0.5, 0.5, 0.5]), 5);
    let mut single = two_beams(&[0.5]);
    single.springs[0].stiffness *= 3.0;
    let single = solve(&single, 5);
    assert_eq!(three.zero_modes, 1);
    for (a, b) in three.modes.iter().zip(&single.modes).skip(1) {
        assert_rel(a.omega, b.omega, 1e-12, "three springs K vs one spring 3K");
    }
    // And they differ from the single-K reference: ω̄₁ = 2.4666674 with 3K.
    assert_rel(
        omega_bar(three.modes[1].omega),
        2.4666674,
        2e-7,
        "ξ₁ = 0.5, three springs",
    );
}

#[test]
fn springs_at_ends_and_midspan() {
    // Springs at x = 0 and 1 act on pinned points of the lower beam.
    let est = solve(&two_beams(&[0.0, 0.5, 1.0]), 4);
    assert_eq!(est.zero_modes, 0);
    check(&est, 0, &[3.135539, 4.565601, 4.663785, 6.196942], "ξ₁ = 0");
}
