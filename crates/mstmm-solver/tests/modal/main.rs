//! Modal quantities (`mstmm_solver::modal`) against independent references: the closed-form
//! cantilever (effective masses `4σ²/(βL)²·mL` and `12/(βL)⁴·mL³/3`, the shape and its
//! derivatives at a station, the tails of the sum rules), the rigid-body pair of a free
//! structure, and the FE oracle's own eigenvectors (crate `mstmm-fem`, dense generalised
//! eigenproblem of its assembled `K`, `M`) on the booster with its core clamped and on seeded
//! random models.
//!
//! The sum rules and the FE eigenvectors are those of self-adjoint problems: no thrust or the
//! dead axial model. Under the seed's or the inertial model with thrust the problem is not
//! self-adjoint (`K ≠ Kᵀ`): the modes are not mass-orthogonal, the effective masses need not
//! sum to the total, and elastic modes may take part in rigid motions; only
//! `generalized_stiffness = ω²·generalized_mass` (the weak form tested with the mode itself)
//! holds there, and that is what is tested under every model.

use mstmm_fem::{assemble, DofKind, Mesh};
use mstmm_solver::modal::{self, ModalAnalysis, Reference};
use mstmm_solver::{Solver, Target};
use mstmm_testkit::fe::fe_model;
use mstmm_testkit::models::{random_model, uniform_beam, Options};
use mstmm_testkit::spectra::{cantilever_beta, cantilever_sigma};
use mstmm_topology::model::StationSpec;
use mstmm_topology::{AnalysisOptions, BoundaryCondition, Model, ValidModel};
use nalgebra::{DMatrix, DVector};
use serde_json::{json, Value};
use std::f64::consts::PI;

mod fe;

fn solve(model: &ValidModel, n: usize, reference: &Reference, points: usize) -> (Solver, ModalAnalysis, Vec<f64>) {
    let mut solver = Solver::new(model.clone(), &AnalysisOptions::default()).unwrap();
    let spectrum = solver.solve(Target::Lowest(n)).unwrap();
    let modal = modal::analyse_modes(&mut solver, &spectrum.modes, reference, points).unwrap();
    let omegas = spectrum.modes.iter().map(|m| m.omega).collect();
    (solver, modal, omegas)
}

fn booster_json() -> Value {
    let path = format!(
        "{}/../../examples/models/triple_beam_booster.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The booster without thrust, its core's start clamped or not, with stations at FE nodes
/// (segment boundaries) and between them.
fn booster(clamped: bool, axial: Option<&str>) -> ValidModel {
    let mut v = booster_json();
    for b in v["beams"].as_array_mut().unwrap() {
        if axial.is_none() {
            b.as_object_mut().unwrap().remove("thrust");
        }
    }
    if let Some(a) = axial {
        v["axial_model"] = json!(a);
    }
    if clamped {
        v["beams"][0]["start"] = json!("clamped");
    }
    v["stations"] = json!([
        {"name": "core_10", "beam": "core", "x": 10.0},
        {"name": "booster_a_8", "beam": "booster_a", "x": 8.0},
        {"name": "core_tip", "beam": "core", "x": 40.0},
        {"name": "imu", "beam": "core", "x": 31.37}
    ]);
    Model::from_json(&v.to_string()).unwrap()
}

// ---------------------------------------------------------------------------------------------
// The closed-form cantilever.

/// The mass-normalised cantilever mode `n` and its derivatives at `x`: `[φ, φ', EIφ'', EIφ''']`.
fn cantilever_state(n: usize, l: f64, ei: f64, m: f64, x: f64) -> [f64; 4] {
    let bl = cantilever_beta(n);
    let (b, s) = (bl / l, cantilever_sigma(bl));
    let a = 1.0 / (m * l).sqrt();
    let bx = b * x;
    let (ch, c, sh, sn) = (bx.cosh(), bx.cos(), bx.sinh(), bx.sin());
    [
        a * (ch - c - s * (sh - sn)),
        a * b * (sh + sn - s * (ch - c)),
        ei * a * b * b * (ch + c - s * (sh + sn)),
        ei * a * b.powi(3) * (sh - sn - s * (ch + c)),
    ]
}

#[test]
fn cantilever_effective_masses_stations_and_sum_rules_match_the_closed_form() {
    let (l, ei, m) = (2.0, 3.0e4, 5.0);
    let n_modes = 40;
    // Three equal segments (segment boundaries inside), stations between samples.
    let mut model = uniform_beam(
        "cantilever",
        BoundaryCondition::Clamped,
        BoundaryCondition::Free,
        [l, ei, m],
        None,
        3,
    );
    model.stations = vec![
        StationSpec {
            name: "s1".into(),
            beam: "b".into(),
            x: 0.377 * l,
        },
        StationSpec {
            name: "tip".into(),
            beam: "b".into(),
            x: l,
        },
    ];
    let model = model.validate().unwrap();
    let reference = Reference::Point("b".into(), 0.0);
    let (_, modal, omegas) = solve(&model, n_modes, &reference, 300);
    let g = &modal.geometry;
    assert!((g.total_mass - m * l).abs() < 1e-12 * m * l);
    assert!((g.centre_of_mass - l / 2.0).abs() < 1e-12);
    assert!((g.inertia - m * l.powi(3) / 3.0).abs() < 1e-12 * m * l.powi(3));
    let (mut worst_t, mut worst_r, mut worst_st, mut worst_k) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    for (i, p) in modal.modes.iter().enumerate() {
        let p = p.as_ref().unwrap();
        let n = i + 1;
        let bl = cantilever_beta(n);
        // The frequency first: the closed form's.
        let w = bl * bl / (l * l) * (ei / m).sqrt();
        assert!((omegas[i] - w).abs() < 1e-8 * w, "mode {n}: {} vs {w}", omegas[i]);
        assert!(
            (p.generalized_mass - 1.0).abs() < 1e-9,
            "mode {n}: {}",
            p.generalized_mass
        );
        worst_k = worst_k.max((p.generalized_stiffness - omegas[i].powi(2)).abs() / omegas[i].powi(2));
        let s = cantilever_sigma(bl);
        let eff_t = 4.0 * s * s / (bl * bl) * m * l;
        let eff_r = 12.0 / bl.powi(4) * m * l.powi(3) / 3.0;
        worst_t = worst_t.max((p.effective_mass.translation - eff_t).abs() / (m * l));
        worst_r = worst_r.max((p.effective_mass.rotation - eff_r).abs() / (m * l.powi(3) / 3.0));
        // Energies: one beam, no spring.
        assert_eq!(p.energy.kinetic.len(), 1);
        assert!((p.energy.kinetic["b"] - 1.0).abs() < 1e-15 && (p.energy.strain["b"] - 1.0).abs() < 1e-15);
        // Stations: the closed-form shape and its derivatives, for the modes where the
        // closed form itself keeps its digits (cosh − sinh cancels for large βx).
        if n <= 6 {
            for (name, x) in [("s1", 0.377 * l), ("tip", l)] {
                let c = cantilever_state(n, l, ei, m, x);
                let st = p.stations[name];
                let sign = if (st.y > 0.0) == (c[0] > 0.0) { 1.0 } else { -1.0 };
                let got = [st.y, st.theta, st.m, st.q];
                let scale = [1.0, bl / l, ei * (bl / l).powi(2), ei * (bl / l).powi(3)];
                for k in 0..4 {
                    let e = (sign * got[k] - c[k]).abs() / (scale[k] / (m * l).sqrt());
                    worst_st = worst_st.max(e);
                }
            }
        }
    }
    println!(
        "cantilever, {n_modes} modes: effective mass error {worst_t:.2e} (of mL), rotational {worst_r:.2e} (of mL³/3), \
         stations {worst_st:.2e}, |K_gen/ω² − 1| {worst_k:.2e}"
    );
    assert!(worst_t < 1e-9 && worst_r < 1e-9, "{worst_t:e} {worst_r:e}");
    assert!(worst_st < 1e-8, "{worst_st:e}");
    assert!(worst_k < 1e-8, "{worst_k:e}");
    // Sum rules: the cumulative fractions plus the closed-form tails (β_n = (2n − 1)π/2 to
    // e^{−β} for n > 40) give 1.
    let last = modal.modes[n_modes - 1].as_ref().unwrap().cumulative;
    let odd = |p: i32| (1..=n_modes).map(|n| 1.0 / ((2 * n - 1) as f64).powi(p)).sum::<f64>();
    let tail_t = 16.0 / (PI * PI) * (PI * PI / 8.0 - odd(2));
    let tail_r = 192.0 / PI.powi(4) * (PI.powi(4) / 96.0 - odd(4));
    println!(
        "cumulative after {n_modes}: translation {:.9} (+ tail {tail_t:.3e} = {:.12}), rotation {:.12} (+ {tail_r:.3e} = {:.12})",
        last.translation,
        last.translation + tail_t,
        last.rotation,
        last.rotation + tail_r
    );
    assert!((last.translation + tail_t - 1.0).abs() < 1e-8);
    assert!((last.rotation + tail_r - 1.0).abs() < 1e-10);
    // Monotone convergence.
    let cum: Vec<f64> = modal
        .modes
        .iter()
        .map(|p| p.as_ref().unwrap().cumulative.translation)
        .collect();
    assert!(cum.windows(2).all(|w| w[1] > w[0]));
}

// ---------------------------------------------------------------------------------------------
// A free structure: the rigid pair.

#[test]
fn free_booster_rigid_pair_carries_every_rigid_body_quantity() {
    let model = booster(false, None);
    let (_, modal, omegas) = solve(&model, 12, &Reference::CentreOfMass, 200);
    let g = &modal.geometry;
    assert!(g.consistent);
    assert_eq!(g.offsets, vec![0.0, 0.0, 0.0]);
    // Total mass and inertia from the segments: sums written out here.
    let core = [
        (10.0, 3000.0),
        (10.0, 2800.0),
        (10.0, 2000.0),
        (6.0, 1200.0),
        (4.0, 400.0),
    ];
    let boost = [(8.0, 2200.0), (12.0, 2000.0), (4.0, 300.0)];
    let segs: Vec<(f64, f64, f64)> = {
        let mut v = Vec::new();
        for (list, copies) in [(&core[..], 1), (&boost[..], 2)] {
            for _ in 0..copies {
                let mut x = 0.0;
                for &(l, m) in list {
                    v.push((x, x + l, m));
                    x += l;
                }
            }
        }
        v
    };
    let mass: f64 = segs.iter().map(|(a, b, m)| m * (b - a)).sum();
    let cg: f64 = segs.iter().map(|(a, b, m)| m * (b * b - a * a) / 2.0).sum::<f64>() / mass;
    let inertia: f64 = segs
        .iter()
        .map(|(a, b, m)| m * ((b - cg).powi(3) - (a - cg).powi(3)) / 3.0)
        .sum();
    assert!((g.total_mass - mass).abs() < 1e-12 * mass);
    assert!((g.centre_of_mass - cg).abs() < 1e-12 * 40.0);
    assert!((g.inertia - inertia).abs() < 1e-12 * inertia);
    assert_eq!((omegas[0], omegas[1]), (0.0, 0.0));
    let p: Vec<_> = modal.modes.iter().map(|p| p.as_ref().unwrap()).collect();
    // The translation, then the rotation about the centre of mass.
    assert!((p[0].effective_mass.translation / mass - 1.0).abs() < 1e-10);
    assert!(p[0].effective_mass.rotation / inertia < 1e-10);
    assert!(p[1].effective_mass.translation / mass < 1e-10);
    assert!((p[1].effective_mass.rotation / inertia - 1.0).abs() < 1e-10);
    assert!((p[1].cumulative.translation - 1.0).abs() < 1e-10 && (p[1].cumulative.rotation - 1.0).abs() < 1e-10);
    let mut worst = 0.0_f64;
    for q in &p[2..] {
        worst = worst
            .max(q.effective_mass.translation / mass)
            .max(q.effective_mass.rotation / inertia);
    }
    println!("free booster: largest elastic effective-mass fraction {worst:.2e}");
    assert!(worst < 1e-10, "{worst:e}");
    // Rigid modes: no strain energy, no strain fractions; kinetic fractions are the mass
    // shares of the beams for the translation (Y = const).
    assert!(p[0].energy.strain.is_empty() && p[1].energy.strain.is_empty());
    let core_mass: f64 = core.iter().map(|(l, m)| l * m).sum();
    assert!((p[0].energy.kinetic["core"] - core_mass / mass).abs() < 1e-10);
    // About another point the translation takes part in the rotation: Γ_r = √M·d (parallel
    // axes), and the pair still sums to the inertia about that point.
    let d = 40.0 - cg;
    let (_, tip, _) = solve(&model, 4, &Reference::Point("core".into(), 40.0), 200);
    let t = tip.modes[0].as_ref().unwrap();
    assert!((tip.geometry.inertia - (inertia + mass * d * d)).abs() < 1e-12 * tip.geometry.inertia);
    assert!((t.effective_mass.rotation - mass * d * d).abs() < 1e-10 * tip.geometry.inertia);
    assert!((tip.modes[1].as_ref().unwrap().cumulative.rotation - 1.0).abs() < 1e-10);
}

// ---------------------------------------------------------------------------------------------
// generalized_stiffness = ω²·generalized_mass under every axial model.

#[test]
fn generalized_stiffness_is_omega_squared_under_every_axial_model() {
    // The booster as given (seed's model, thrust, free): the follower steps enter.
    let cases: Vec<(&str, ValidModel)> = vec![
        (
            "seed, free, thrust",
            Model::from_json(&booster_json().to_string()).unwrap(),
        ),
        ("seed, clamped, thrust", {
            let mut v = booster_json();
            v["beams"][0]["start"] = json!("clamped");
            Model::from_json(&v.to_string()).unwrap()
        }),
        ("inertial, clamped, thrust", {
            let mut v = booster_json();
            v["beams"][0]["start"] = json!("clamped");
            v["axial_model"] = json!("inertial");
            Model::from_json(&v.to_string()).unwrap()
        }),
        ("dead, clamped, thrust", {
            let mut v = booster_json();
            v["beams"][0]["start"] = json!("clamped");
            v["axial_model"] = json!("dead");
            Model::from_json(&v.to_string()).unwrap()
        }),
    ];
    for (label, model) in cases {
        let (_, modal, omegas) = solve(&model, 12, &Reference::CentreOfMass, 200);
        let mut worst = 0.0_f64;
        let mut follower = 0.0_f64;
        for (p, w) in modal.modes.iter().zip(&omegas) {
            let Some(p) = p else { continue };
            assert!(
                (p.generalized_mass - 1.0).abs() < 1e-9,
                "{label}: {}",
                p.generalized_mass
            );
            if *w > 0.0 {
                worst = worst.max((p.generalized_stiffness - w * w * p.generalized_mass).abs() / (w * w));
                follower = follower.max(p.stiffness_terms.follower.abs() / (w * w));
            } else {
                assert!(
                    p.generalized_stiffness.abs() < 1e-6,
                    "{label}: {}",
                    p.generalized_stiffness
                );
            }
        }
        println!("{label}: |K_gen − ω²·m_gen|/ω² ≤ {worst:.2e}; follower term up to {follower:.2e} of ω²");
        assert!(worst < 1e-8, "{label}: {worst:e}");
        if label.starts_with("dead") {
            assert_eq!(follower, 0.0);
        } else {
            // The non-conservative work is not negligible: without it the check would fail.
            assert!(follower > 1e-6, "{label}: {follower:e}");
        }
    }
}

/// The booster with every segment a Timoshenko segment: a thin-walled shell of radius of
/// gyration `r = 1.2 m` (`κGA = EI/(2r²)`, `ρI = m̄·r²`).
fn timoshenko_booster(v: &mut Value) {
    let r: f64 = 1.2;
    for b in v["beams"].as_array_mut().unwrap() {
        for s in b["segments"].as_array_mut().unwrap() {
            let (ei, m) = (s["EI"].as_f64().unwrap(), s["mass_per_length"].as_f64().unwrap());
            s["shear_stiffness"] = json!(0.5 * ei / (r * r));
            s["rotary_inertia"] = json!(m * r * r);
        }
    }
}

#[test]
fn generalized_stiffness_is_omega_squared_with_timoshenko_segments() {
    // K_gen holds the shear energy κGA·γ² and S·Y'² with the slope Y' = ψ + γ, m_gen the
    // rotary inertia ρI·ψ²: without either, K_gen = ω²·m_gen fails (checked by the ratio of
    // the shear energy below).
    for axial in ["seed", "inertial", "dead"] {
        let mut v = booster_json();
        v["beams"][0]["start"] = json!("clamped");
        v["axial_model"] = json!(axial);
        timoshenko_booster(&mut v);
        let model = Model::from_json(&v.to_string()).unwrap();
        let (_, modal, omegas) = solve(&model, 12, &Reference::CentreOfMass, 200);
        let mut worst = 0.0_f64;
        for (p, w) in modal.modes.iter().zip(&omegas) {
            let Some(p) = p else { continue };
            assert!(
                (p.generalized_mass - 1.0).abs() < 1e-9,
                "{axial}: {}",
                p.generalized_mass
            );
            worst = worst.max((p.generalized_stiffness - w * w * p.generalized_mass).abs() / (w * w));
        }
        println!("timoshenko booster ({axial}): |K_gen − ω²·m_gen|/ω² ≤ {worst:.2e}");
        assert!(worst < 1e-8, "{axial}: {worst:e}");
    }
    // The shear deformation matters here: the lowest flexible frequencies move by more than
    // 1e-4 from the Euler–Bernoulli booster's.
    let mut v = booster_json();
    v["beams"][0]["start"] = json!("clamped");
    let eb = solve(
        &Model::from_json(&v.to_string()).unwrap(),
        6,
        &Reference::CentreOfMass,
        20,
    )
    .2;
    timoshenko_booster(&mut v);
    let t = solve(
        &Model::from_json(&v.to_string()).unwrap(),
        6,
        &Reference::CentreOfMass,
        20,
    )
    .2;
    assert!(eb.iter().zip(&t).all(|(e, t)| t < e), "{eb:?} {t:?}");
    assert!((eb[5] - t[5]) / eb[5] > 1e-4, "{eb:?} {t:?}");
}

// ---------------------------------------------------------------------------------------------
// Mode signs.

/// The largest difference between two computations of each mode's shape, of its peak.
fn sign_mismatch(model: &ValidModel, a: usize, b: usize) -> Vec<f64> {
    let shapes = |n: usize| {
        let mut solver = Solver::new(model.clone(), &AnalysisOptions::default()).unwrap();
        let spectrum = solver.solve(Target::Lowest(n)).unwrap();
        spectrum
            .modes
            .iter()
            .map(|m| solver.mode_shape(m, 101).unwrap())
            .collect::<Vec<_>>()
    };
    let (sa, sb) = (shapes(a), shapes(b));
    // The rule itself: the first sample within 10⁻⁶ of the largest |Y| is positive.
    for sh in sa.iter().chain(&sb) {
        let ys: Vec<f64> = sh.beams.iter().flat_map(|b| b.y.iter().copied()).collect();
        let peak = ys.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let lead = ys.iter().find(|y| y.abs() >= (1.0 - 1e-6) * peak).unwrap();
        assert!(*lead > 0.0);
    }
    sa.iter()
        .zip(&sb)
        .map(|(x, y)| {
            let ya: Vec<f64> = x.beams.iter().flat_map(|b| b.y.iter().copied()).collect();
            let yb: Vec<f64> = y.beams.iter().flat_map(|b| b.y.iter().copied()).collect();
            let peak = ya.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            ya.iter().zip(&yb).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max) / peak
        })
        .collect()
}

#[test]
fn mode_signs_do_not_depend_on_how_many_modes_are_asked() {
    // The booster's antisymmetric modes have two equal peaks (one per booster): the largest
    // displacement alone decides the sign by rounding.
    let model = Model::from_json(&booster_json().to_string()).unwrap();
    let d = sign_mismatch(&model, 20, 24);
    println!("booster, 20 vs 24 modes: shape differences {d:?}");
    assert!(d.iter().all(|&x| x < 1e-6), "{d:?}");
}
