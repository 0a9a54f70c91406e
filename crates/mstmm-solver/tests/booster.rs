//! The seed's booster (examples/models/triple_beam_booster.json): its lowest 20 modes with
//! two rigid-body modes first and the argument-principle completeness check passing, close
//! pairs resolved, and its mode shapes: null vectors with small residuals, unit generalised
//! mass, rigid-body shapes that are straight lines common to all three beams (the springs
//! carry no force), and flexible shapes that satisfy the free-end conditions M = Q = 0.

use mstmm_solver::{Solver, Target};
use mstmm_testkit::fixtures::example;
use mstmm_testkit::mass::{mass_product, segment_masses};
use mstmm_topology::{seed_booster_options, AnalysisOptions, ValidModel};

fn booster() -> ValidModel {
    example("triple_beam_booster")
}

#[test]
fn lowest_twenty_modes_with_completeness_check() {
    let mut solver = Solver::new(booster(), &AnalysisOptions::default()).unwrap();
    let sp = solver.solve(Target::Lowest(20)).unwrap();
    assert_eq!(sp.modes.len(), 20);
    assert!(sp.modes[0].rigid_body && sp.modes[1].rigid_body && !sp.modes[2].rigid_body);
    assert_eq!(sp.checks.len(), 1);
    assert_eq!(sp.checks[0].counted, 20);
    assert_eq!(sp.checks[0].found, 20);
    for w in sp.modes.windows(2) {
        assert!(w[1].omega >= w[0].omega);
    }
    // A close pair (about 0.2 % apart) is resolved as two roots.
    let close = sp
        .modes
        .windows(2)
        .filter(|w| !w[0].rigid_body && (w[1].omega - w[0].omega) < 0.003 * w[0].omega)
        .count();
    assert!(close >= 1, "no close pair found");
}

#[test]
fn seed_numbering_gives_the_same_spectrum() {
    let model = booster();
    let options = seed_booster_options(&model).unwrap();
    let mut a = Solver::new(model.clone(), &options).unwrap();
    let mut b = Solver::new(model, &AnalysisOptions::default()).unwrap();
    let (sa, sb) = (
        a.solve(Target::Lowest(20)).unwrap(),
        b.solve(Target::Lowest(20)).unwrap(),
    );
    for (x, y) in sa.modes.iter().zip(&sb.modes) {
        assert_eq!(x.rigid_body, y.rigid_body);
        // Two formulations round differently; their agreement measures the precision of Δ,
        // which falls off with frequency (docs/theory.md): 1e-10 up to mode 17, 1e-7 above.
        let tol = if x.index <= 17 { 1e-10 } else { 1e-7 };
        assert!(
            (x.omega - y.omega).abs() <= tol * y.omega.max(1.0),
            "mode {}: {} vs {}",
            x.index,
            x.omega,
            y.omega
        );
    }
}

#[test]
fn mode_shapes() {
    let mut solver = Solver::new(booster(), &AnalysisOptions::default()).unwrap();
    let sp = solver.solve(Target::Lowest(8)).unwrap();
    let masses = segment_masses(&solver.analysis.model);
    for mode in &sp.modes {
        let shape = solver.mode_shape(mode, 400).unwrap();
        assert!(shape.residual < 1e-10, "residual {}", shape.residual);
        // Unit generalised mass, integrated independently (trapezoid on the samples).
        let mass = mass_product(&masses, shape.beams.iter().map(|b| (&b.x[..], &b.y[..], &b.y[..])));
        assert!(
            (mass - 1.0).abs() < 2e-3,
            "mode {}: generalised mass {mass}",
            mode.index
        );
        // Free ends: M = Q = 0 at both ends of every beam (relative to the largest M and Q of
        // the mode: in some modes the core stands still and the boosters move).
        let peak = |f: fn(&mstmm_solver::BeamShape) -> &Vec<f64>| {
            shape
                .beams
                .iter()
                .flat_map(f)
                .fold(0.0_f64, |a, v| a.max(v.abs()))
                .max(1e-300)
        };
        let (scale_m, scale_q) = (peak(|b| &b.m), peak(|b| &b.q));
        for b in &shape.beams {
            for i in [0, b.x.len() - 1] {
                if !mode.rigid_body {
                    assert!(
                        b.m[i].abs() < 1e-7 * scale_m,
                        "mode {} M at an end of {}: {} (max {scale_m})",
                        mode.index,
                        b.beam,
                        b.m[i]
                    );
                    assert!(b.q[i].abs() < 1e-7 * scale_q, "Q at an end of {}: {}", b.beam, b.q[i]);
                }
            }
        }
        if mode.rigid_body {
            // Y = a + b x with the same a, b on every beam (beams share x = 0 at their rear).
            let b0 = &shape.beams[0];
            let slope = (b0.y[b0.y.len() - 1] - b0.y[0]) / (b0.x[b0.x.len() - 1] - b0.x[0]);
            let offset = b0.y[0];
            let amp = b0.y.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
            for b in &shape.beams {
                for (x, y) in b.x.iter().zip(&b.y) {
                    assert!(
                        (y - (offset + slope * x)).abs() < 1e-7 * amp,
                        "rigid mode not a line on {}",
                        b.beam
                    );
                }
            }
        }
    }
}
