//! MSTMM against the independent finite-element oracle (crates/mstmm-fem: Hermite cubics,
//! consistent mass and geometric stiffness, the Q = EI·Y''' end terms, Richardson
//! extrapolation of two meshes) on seeded random models: chains, trees and loops; mixed
//! boundary conditions; springs between beams (also on one beam) and to ground; lumped masses
//! with rotary inertia; rotational springs to ground; uniform tension or compression and
//! thrust distributions (Eq. 6). The first ten natural frequencies must agree within the FE's
//! own error estimate, with the same number of rigid-body modes and no missed or extra root.
//! The test prints the worst relative difference. The booster is compared the same way.

use mstmm_elements::PointElement;
use mstmm_fem::{frequencies_with_error, FeBeam, FeBoundary, FeModel, FeOptions, FePoint, FeSegment};
use mstmm_solver::{Solver, Target};
use mstmm_topology::model::{Attachment, BeamSpec, MassSpec, RotationalSpringSpec, SegmentSpec, SpringSpec};
use mstmm_topology::{AnalysisOptions, BoundaryCondition, Model, ValidModel};

/// The FE model of a validated MSTMM model (built from the same physical data only).
fn fe_model(m: &ValidModel) -> FeModel {
    let bc = |c: BoundaryCondition| match c {
        BoundaryCondition::Free => FeBoundary::Free,
        BoundaryCondition::Pinned => FeBoundary::Pinned,
        BoundaryCondition::Clamped => FeBoundary::Clamped,
        BoundaryCondition::Sliding => FeBoundary::Sliding,
    };
    let mut fe = FeModel::new();
    for b in &m.beams {
        let segs = b
            .segments
            .iter()
            .map(|s| FeSegment::new(s.length(), s.ei(), s.mass_per_length(), s.axial_force()))
            .collect();
        fe.add_beam(FeBeam::new(b.name.clone(), bc(b.start), bc(b.end), segs));
    }
    for s in &m.springs {
        fe.add_spring(
            FePoint::new(s.a.beam, s.a.x),
            FePoint::new(s.b.beam, s.b.x),
            s.element.stiffness(),
        );
    }
    for p in &m.points {
        let at = FePoint::new(p.at.beam, p.at.x);
        match p.element {
            PointElement::GroundSpring { stiffness } => {
                fe.add_ground_spring(at, stiffness);
            }
            PointElement::RotationalGroundSpring { stiffness } => {
                fe.add_rotational_ground_spring(at, stiffness);
            }
            PointElement::LumpedMass { mass, rotary_inertia } => {
                fe.add_mass(at, mass, rotary_inertia);
            }
        }
    }
    fe
}

fn random_model(rng: &mut fastrand::Rng) -> Model {
    let bcs = [
        BoundaryCondition::Free,
        BoundaryCondition::Pinned,
        BoundaryCondition::Clamped,
        BoundaryCondition::Sliding,
    ];
    let n_beams = 1 + rng.usize(0..3);
    let mut beams = Vec::new();
    for b in 0..n_beams {
        let n_seg = 1 + rng.usize(0..4);
        let mut segments = Vec::new();
        for _ in 0..n_seg {
            segments.push(SegmentSpec {
                length: 0.5 + 2.5 * rng.f64(),
                ei: 10f64.powf(3.0 + 2.0 * rng.f64()),
                mass_per_length: 1.0 + 20.0 * rng.f64(),
                axial_force: None,
            });
        }
        let length: f64 = segments.iter().map(|s| s.length).sum();
        let ei_min = segments.iter().map(|s| s.ei).fold(f64::INFINITY, f64::min);
        // Axial load well below buckling and flutter: |S| ≤ 0.3·π²·EI_min/L².
        let s_max = 0.3 * std::f64::consts::PI.powi(2) * ei_min / (length * length);
        let mut thrust = None;
        match rng.usize(0..3) {
            0 => {}
            1 => {
                let s = s_max * (2.0 * rng.f64() - 1.0);
                for seg in segments.iter_mut() {
                    seg.axial_force = Some(s);
                }
            }
            _ => thrust = Some(s_max * rng.f64()),
        }
        beams.push(BeamSpec {
            name: format!("beam{b}"),
            start: bcs[rng.usize(0..4)],
            end: bcs[rng.usize(0..4)],
            segments,
            thrust,
            axial_model: None,
        });
    }
    let lengths: Vec<f64> = beams
        .iter()
        .map(|b| b.segments.iter().map(|s| s.length).sum())
        .collect();
    let point = |rng: &mut fastrand::Rng, b: usize| {
        // Sometimes at an end, sometimes at a segment boundary, mostly anywhere.
        let x = match rng.usize(0..6) {
            0 => 0.0,
            1 => lengths[b],
            _ => lengths[b] * rng.f64(),
        };
        Attachment {
            beam: format!("beam{b}"),
            x,
        }
    };
    let mut springs = Vec::new();
    for i in 0..rng.usize(0..5) {
        let a = rng.usize(0..n_beams);
        let b = rng.usize(0..n_beams);
        let (pa, pb) = (point(rng, a), point(rng, b));
        if a == b && (pa.x - pb.x).abs() < 1e-3 * lengths[a] {
            continue;
        }
        springs.push(SpringSpec {
            name: Some(format!("k{i}")),
            stiffness: 10f64.powf(2.0 + 3.0 * rng.f64()),
            a: pa,
            b: Some(pb),
        });
    }
    for i in 0..rng.usize(0..3) {
        let b = rng.usize(0..n_beams);
        springs.push(SpringSpec {
            name: Some(format!("g{i}")),
            stiffness: 10f64.powf(2.0 + 3.0 * rng.f64()),
            a: point(rng, b),
            b: None,
        });
    }
    let masses = (0..rng.usize(0..3))
        .map(|i| {
            let b = rng.usize(0..n_beams);
            let p = point(rng, b);
            MassSpec {
                name: Some(format!("m{i}")),
                beam: p.beam,
                x: p.x,
                mass: 5.0 + 20.0 * rng.f64(),
                rotary_inertia: if rng.bool() { 2.0 * rng.f64() } else { 0.0 },
            }
        })
        .collect();
    let rotational_springs = (0..rng.usize(0..2))
        .map(|i| {
            let b = rng.usize(0..n_beams);
            let p = point(rng, b);
            RotationalSpringSpec {
                name: Some(format!("r{i}")),
                beam: p.beam,
                x: p.x,
                stiffness: 10f64.powf(2.0 + 2.0 * rng.f64()),
            }
        })
        .collect();
    Model {
        name: "random".into(),
        beams,
        springs,
        masses,
        rotational_springs,
        analysis: None,
        axial_model: None,
    }
}

/// Compares the first `n` frequencies; returns the worst relative difference, or `None` when
/// the FE oracle itself cannot give an estimate (its two meshes disagree on the number of zero
/// modes, or its iteration does not converge): the model is then not counted.
fn compare(model: &ValidModel, n: usize, label: &str) -> Option<(f64, f64)> {
    let mut solver = Solver::new(model.clone(), &AnalysisOptions::default()).unwrap();
    let sp = solver
        .solve(Target::Lowest(n))
        .unwrap_or_else(|e| panic!("{label}: {e}\n{:?}", model.spec));
    for c in &sp.checks {
        assert_eq!(c.counted as usize, c.found, "{label}: completeness");
    }
    let fe = match frequencies_with_error(&fe_model(model), &FeOptions::lowest(n + 2, 12)) {
        Ok(fe) => fe,
        Err(e) => {
            println!("{label}: FE oracle gives no estimate ({e}); not counted");
            return None;
        }
    };
    assert!(fe.non_real.is_empty(), "{label}: FE has complex eigenvalues");
    // Rigid-body modes are compared like the others: the FE reports a zero mode with an
    // error bound from its rounding level, so a very low flexible mode that the FE cannot
    // tell from zero is still consistent, and a mismatch beyond the bounds fails.
    assert_eq!(sp.modes.len(), n, "{label}: number of modes");
    assert!(fe.modes.len() >= n, "{label}: FE modes");
    let mut worst = 0.0_f64;
    let mut worst_ratio = 0.0_f64;
    for (k, (t, f)) in sp.modes.iter().zip(&fe.modes).enumerate() {
        if t.rigid_body && f.omega == 0.0 {
            continue;
        }
        let diff = (t.omega - f.omega).abs();
        // Within the two methods' own error estimates: the FE's (two meshes, Richardson) and
        // MSTMM's (rounding noise of Δ at the root, which grows like ε·cosh Σβl), three times
        // their sum, plus a floor of 1e-9 relative.
        let tol = 3.0 * (f.error + t.error) + 1e-9 * f.omega;
        assert!(
            diff <= tol,
            "{label}: mode {}: MSTMM {} ± {} vs FE {} ± {} (difference {diff:e})",
            k + 1,
            t.omega,
            t.error,
            f.omega,
            f.error
        );
        worst_ratio = worst_ratio.max(diff / tol);
        if f.omega > 0.0 && t.omega > 0.0 {
            worst = worst.max(diff / f.omega);
        }
    }
    Some((worst, worst_ratio))
}

#[test]
fn two_hundred_random_models_agree_with_fe() {
    let mut rng = fastrand::Rng::with_seed(2026);
    let mut worst = (0.0, 0);
    let mut worst_ratio = 0.0_f64;
    let mut median_pool = Vec::new();
    let (mut n_models, mut skipped, mut index) = (0, 0, 0);
    while n_models < 200 {
        let spec = random_model(&mut rng);
        let Ok(model) = spec.validate() else { continue };
        match compare(&model, 10, &format!("random model {index}")) {
            Some((w, r)) => {
                if w > worst.0 {
                    worst = (w, index);
                }
                worst_ratio = worst_ratio.max(r);
                median_pool.push(w);
                n_models += 1;
            }
            None => skipped += 1,
        }
        index += 1;
    }
    assert!(skipped <= 10, "the FE oracle failed on {skipped} models");
    median_pool.sort_by(f64::total_cmp);
    println!(
        "median over models of the worst relative difference: {:e}; largest difference in units of the \
         combined error bound: {worst_ratio:.3}",
        median_pool[median_pool.len() / 2]
    );
    println!(
        "worst relative difference MSTMM vs FE over {n_models} models: {:e} (model {}); \
         {skipped} model(s) without an FE estimate",
        worst.0, worst.1
    );
}

#[test]
fn booster_agrees_with_fe() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/models/triple_beam_booster.json"
    ))
    .unwrap();
    let (w, r) = compare(&Model::from_json(&text).unwrap(), 20, "booster").expect("the FE oracle solves the booster");
    println!("booster, lowest 20: worst relative difference MSTMM vs FE {w:e} ({r:.3} of the combined error bound)");
}
