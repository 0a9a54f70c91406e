//! `mstmm det`: `|Δ(ω)|` on a grid as CSV (checked against the library's scaled determinant)
//! and as an SVG figure (valid SVG, one marker line per root found in the range, the seed's
//! Fig. 8a), on both example models; `--part`.

mod common;

use common::{library_spectrum, model, ok, scratch, svg_count, svg_texts, MODELS};
use mstmm::solver::Target;

/// `ω` (rad/s) of the two-beam model's `ω̄`.
fn omega_of(bar: f64) -> f64 {
    bar * bar * (166.67_f64 / 0.78).sqrt()
}

#[test]
fn csv_is_the_scaled_determinant() {
    for (name, lo, hi) in [
        ("two_beam_three_springs", 20.0, 2000.0),
        ("triple_beam_booster", 1.0, 160.0),
    ] {
        let dir = scratch(&format!("det_csv_{name}"));
        let file = dir.join("det.csv");
        let out = ok(&[
            "det",
            &model(name),
            "--omega-min",
            &lo.to_string(),
            "--omega-max",
            &hi.to_string(),
            "--points",
            "50",
            "--out",
            file.to_str().unwrap(),
        ]);
        assert!(out.contains("det.csv"), "{out}");
        let csv = std::fs::read_to_string(&file).unwrap();
        let mut lines = csv.lines();
        assert_eq!(lines.next(), Some("part,omega,abs_det,log10_abs_det,sign"));
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), 50);
        let (mut solver, _) = library_spectrum(name, Target::Lowest(1));
        for r in &rows {
            assert_eq!(r[0], 1.0);
            // The magnitude of the scaled determinant depends on the formulation in use (the
            // stacked matrix's sub-pieces are sized for the highest frequency the solver has
            // reached), its sign does not: compare signs, and the magnitude bound.
            let d = solver.parts[0].det(r[1]);
            assert_eq!(r[4], d.phase, "{name} at ω = {}", r[1]);
            assert!((r[3] - r[2].log10()).abs() < 1e-9);
            assert!(r[2] > 0.0 && r[2] <= 1.0, "|Δ_scaled| ≤ 1 by Hadamard");
        }
        assert_eq!(rows.first().unwrap()[1], lo);
        assert_eq!(rows.last().unwrap()[1], hi);
    }
}

#[test]
fn fig_8a_marks_every_root() {
    let dir = scratch("det_svg_two_beam");
    let file = dir.join("fig8a.svg");
    let (lo, hi) = (omega_of(1.0), omega_of(12.0));
    let out = ok(&[
        "det",
        &model("two_beam_three_springs"),
        "--omega-min",
        &lo.to_string(),
        "--omega-max",
        &hi.to_string(),
        "--points",
        "300",
        "--out",
        file.to_str().unwrap(),
    ]);
    let (_, lib) = library_spectrum("two_beam_three_springs", Target::UpTo(hi));
    assert_eq!(lib.modes.len(), 8, "the seed's Fig. 8a shows eight roots for ω̄ < 12");
    for m in &lib.modes {
        assert!(out.contains(&mstmm::output::fmt_sig(m.omega, 8)), "{out}");
    }
    let svg = std::fs::read_to_string(&file).unwrap();
    let _ = svg_texts(&svg, "figure-title");
    assert_eq!(svg_count(&svg, "root-line"), 8);
    let labels = svg_texts(&svg, "root-label");
    assert_eq!(labels, (1..=8).map(|i| i.to_string()).collect::<Vec<_>>());
}

#[test]
fn both_models_every_part() {
    for name in MODELS {
        let dir = scratch(&format!("det_all_{name}"));
        let file = dir.join("det.svg");
        ok(&[
            "det",
            &model(name),
            "--omega-min",
            "0",
            "--omega-max",
            "150",
            "--points",
            "60",
            "--part",
            "all",
            "--out",
            file.to_str().unwrap(),
        ]);
        let svg = std::fs::read_to_string(&file).unwrap();
        assert_eq!(
            svg_texts(&svg, "figure-title"),
            vec!["Scaled characteristic determinant |Δ(ω)|".to_string()]
        );
        let (_, lib) = library_spectrum(name, Target::UpTo(150.0));
        // One line per distinct root (a multiple root once), ω = 0 included.
        let distinct = lib.modes.iter().filter(|m| m.copy == 0).count();
        assert_eq!(svg_count(&svg, "root-line"), distinct, "{name}");
    }
}
