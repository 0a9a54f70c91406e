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
use mstmm_testkit::models::{random_model, Options};
use mstmm_topology::model::{BeamSpec, SegmentSpec, StationSpec};
use mstmm_topology::{AnalysisOptions, BoundaryCondition, Model, ValidModel};
use nalgebra::{DMatrix, DVector};
use serde_json::{json, Value};
use std::f64::consts::PI;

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

/// The roots of `1 + cos β·cosh β = 0` (as `cos β + 1/cosh β = 0`), by bisection.
fn cantilever_beta(n: usize) -> f64 {
    let f = |b: f64| b.cos() + 1.0 / b.cosh();
    let c = (2 * n - 1) as f64 * PI / 2.0;
    let (mut lo, mut hi) = (c - 0.6, c + 0.6);
    if n == 1 {
        lo = 1.0;
    }
    assert!(f(lo) * f(hi) < 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(lo) * f(mid) <= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// `σ = (cosh β + cos β)/(sinh β + sin β)` without overflow.
fn cantilever_sigma(b: f64) -> f64 {
    (1.0 + b.cos() / b.cosh()) / (b.tanh() + b.sin() / b.cosh())
}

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
    let model = Model {
        name: "cantilever".into(),
        beams: vec![BeamSpec {
            name: "b".into(),
            start: BoundaryCondition::Clamped,
            end: BoundaryCondition::Free,
            segments: (0..3)
                .map(|_| SegmentSpec {
                    length: l / 3.0,
                    ei,
                    mass_per_length: m,
                    axial_force: None,
                })
                .collect(),
            thrust: None,
            axial_model: None,
        }],
        springs: vec![],
        masses: vec![],
        rotational_springs: vec![],
        analysis: None,
        axial_model: None,
        stations: vec![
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
        ],
    }
    .validate()
    .unwrap();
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

// ---------------------------------------------------------------------------------------------
// The FE oracle's eigenvectors.

/// The FE modes of a self-adjoint model: `K·φ = λ·M·φ` by Cholesky of `M` and the symmetric
/// eigenproblem of `L⁻¹·K·L⁻ᵀ`; `φ` mass-normalised, ascending `λ`.
struct FeModes {
    system: mstmm_fem::FeSystem,
    m: DMatrix<f64>,
    modes: Vec<(f64, DVector<f64>)>,
}

fn fe_modes(model: &ValidModel, mesh: Mesh) -> FeModes {
    let system = assemble(&fe_model(model), mesh).unwrap();
    let k = system.stiffness();
    let m = system.mass();
    let asym = (&k - k.transpose()).norm() / k.norm();
    assert!(asym < 1e-12, "K is not symmetric ({asym:e}): not a self-adjoint model");
    let l = m.clone().cholesky().expect("M positive definite").l();
    let linv = l.try_inverse().unwrap();
    let c = &linv * &k * linv.transpose();
    let c = (&c + c.transpose()) * 0.5;
    let eig = c.symmetric_eigen();
    let mut modes: Vec<(f64, DVector<f64>)> = (0..eig.eigenvalues.len())
        .map(|i| (eig.eigenvalues[i], linv.transpose() * eig.eigenvectors.column(i)))
        .collect();
    modes.sort_by(|a, b| a.0.total_cmp(&b.0));
    FeModes { system, m, modes }
}

/// `(translation, rotation)` rigid vectors over the free DOFs, rotation about `z_ref` with
/// the beams' axial offsets.
fn rigid_vectors(fe: &FeModes, offsets: &[f64], z_ref: f64) -> (DVector<f64>, DVector<f64>) {
    let dofs = fe.system.dofs();
    let t = DVector::from_iterator(
        dofs.len(),
        dofs.iter().map(|d| f64::from(d.kind == DofKind::Deflection)),
    );
    let r = DVector::from_iterator(
        dofs.len(),
        dofs.iter().map(|d| match d.kind {
            DofKind::Deflection => offsets[d.beam] + d.x - z_ref,
            DofKind::Rotation => 1.0,
        }),
    );
    (t, r)
}

/// `M·r` for the rigid translation and rotation `r` of the unconstrained structure, restricted
/// to the free DOFs of `fe`: the participation `Γ = φᵀ·M·r` of a mode that vanishes at the
/// constrained DOFs. (Restricting `r` itself instead would change the rigid motion in the
/// elements next to a support, an `O(h)` error.) The mass matrix does not depend on the
/// supports: it is that of the same mesh with every end free.
fn rigid_loads(
    model: &ValidModel,
    fe: &FeModes,
    mesh: Mesh,
    offsets: &[f64],
    z_ref: f64,
) -> (DVector<f64>, DVector<f64>) {
    let mut free = model.clone();
    for b in free.beams.iter_mut() {
        b.start = BoundaryCondition::Free;
        b.end = BoundaryCondition::Free;
    }
    let full = fe_modes_of(assemble(&fe_model(&free), mesh).unwrap());
    let (rt, rr) = rigid_vectors(&full, offsets, z_ref);
    let (mt, mr) = (&full.m * rt, &full.m * rr);
    let pick = |v: &DVector<f64>| {
        DVector::from_iterator(
            fe.system.len(),
            fe.system
                .dofs()
                .iter()
                .map(|d| v[full.system.dof_index(d.beam, d.x, d.kind).unwrap()]),
        )
    };
    (pick(&mt), pick(&mr))
}

fn fe_modes_of(system: mstmm_fem::FeSystem) -> FeModes {
    FeModes {
        m: system.mass(),
        system,
        modes: vec![],
    }
}

/// Compares the lowest `n` modes of `model` with the FE's: effective masses, cumulative
/// fractions, kinetic energy per beam, spring strain energies, and the shape `Y` at every FE
/// node. Returns the worst differences (effective masses of the total mass / inertia, energy
/// fractions, shape of its largest entry); `None` when the FE does not resolve the model (an
/// elastic `ω²` more than `10⁻⁶` off ours: very short elements cost it digits) or uses
/// relative DOFs.
fn compare_with_fe(model: &ValidModel, n: usize, reference: &Reference, mesh: Mesh, label: &str) -> Option<[f64; 4]> {
    let (mut solver, modal, omegas) = solve(model, n, reference, 200);
    let g = &modal.geometry;
    let fe = fe_modes(model, mesh);
    // Runs of short elements are assembled in relative DOFs (`Dof::relative`): their entries
    // are not the physical deflections and rotations this comparison reads.
    if fe.system.dofs().iter().any(|d| d.relative) {
        println!("{label}: the FE mesh has relative DOFs (short elements): not compared");
        return None;
    }
    let (lt, lr) = rigid_loads(model, &fe, mesh, &g.offsets, g.reference);
    let dofs = fe.system.dofs().to_vec();
    let spectrum = solver.solve(Target::Lowest(n)).unwrap();
    let top = omegas[n - 1].powi(2);
    for i in 0..n {
        let (lam, w2) = (fe.modes[i].0, omegas[i].powi(2));
        if (lam - w2).abs() > 1e-6 * w2 + 1e-6 * top {
            println!(
                "{label}: not resolved by the FE (mode {}: ω² {w2} against {lam})",
                i + 1
            );
            return None;
        }
    }
    let (mut w_eff, mut w_cum, mut w_energy, mut w_shape) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    let mut cum = (0.0, 0.0);
    for i in 0..n {
        let (lam, phi) = &fe.modes[i];
        let (gt, gr) = (lt.dot(phi), lr.dot(phi));
        cum.0 += gt * gt;
        cum.1 += gr * gr;
        let p = modal.modes[i].as_ref().unwrap();
        // Frequencies first: the same mode.
        assert!(
            (lam - omegas[i].powi(2)).abs() <= 2e-4 * omegas[i].powi(2) + 1e-6 * top,
            "{label} mode {}: ω² {} vs FE {lam}",
            i + 1,
            omegas[i].powi(2)
        );
        // Close pairs (sym./antisym. boosters 0.06 % apart are still apart).
        let apart = |j: usize| j >= n || (fe.modes[j].0 - lam).abs() > 1e-4 * lam.abs().max(fe.modes[2].0);
        let distinct = lam.abs() > 1e-6 * fe.modes[2].0 && apart(i + 1) && (i == 0 || apart(i - 1));
        if apart(i + 1) {
            w_cum = w_cum
                .max((p.cumulative.translation - cum.0 / g.total_mass).abs())
                .max((p.cumulative.rotation - cum.1 / g.inertia).abs());
        }
        if !distinct {
            continue;
        }
        w_eff = w_eff
            .max((p.effective_mass.translation - gt * gt).abs() / g.total_mass)
            .max((p.effective_mass.rotation - gr * gr).abs() / g.inertia);
        // Kinetic energy per beam (M couples no two beams) and each spring's strain energy.
        let elastic = p.stiffness_terms.bending + p.stiffness_terms.springs;
        for (b, beam) in model.beams.iter().enumerate() {
            let idx: Vec<usize> = (0..dofs.len()).filter(|&j| dofs[j].beam == b).collect();
            let kin: f64 = idx
                .iter()
                .map(|&r| idx.iter().map(|&c| phi[r] * fe.m[(r, c)] * phi[c]).sum::<f64>())
                .sum();
            w_energy = w_energy.max((p.energy.kinetic[&beam.name] - kin).abs());
        }
        let y_at = |beam: usize, x: f64| {
            fe.system
                .dof_index(beam, x, DofKind::Deflection)
                .map_or(0.0, |j| phi[j])
        };
        for s in &model.springs {
            let e = s.element.stiffness() * (y_at(s.a.beam, s.a.x) - y_at(s.b.beam, s.b.x)).powi(2);
            w_energy = w_energy.max((p.energy.strain[&s.name] * elastic - e).abs() / lam);
        }
        // The shape at every FE node, sign aligned.
        let shape = solver.mode_shape(&spectrum.modes[i], 200).unwrap();
        let ours: Vec<(f64, f64)> = dofs
            .iter()
            .enumerate()
            .filter(|(_, d)| d.kind == DofKind::Deflection)
            .map(|(j, d)| (modal::state_at(model, &shape, d.beam, d.x).unwrap()[0], phi[j]))
            .collect();
        let sign = if ours.iter().map(|(a, b)| a * b).sum::<f64>() >= 0.0 {
            1.0
        } else {
            -1.0
        };
        let peak = ours.iter().map(|(_, b)| b.abs()).fold(0.0, f64::max);
        let mut e_shape = 0.0_f64;
        for (a, b) in &ours {
            e_shape = e_shape.max((a - sign * b).abs() / peak);
        }
        if std::env::var("MODAL_DEBUG").is_ok() {
            println!(
                "  mode {}: ω² {:.9e} FE {lam:.9e} eff_t {:.6e} vs {:.6e}, eff_r {:.6e} vs {:.6e}, shape {e_shape:.2e}",
                i + 1,
                omegas[i].powi(2),
                p.effective_mass.translation,
                gt * gt,
                p.effective_mass.rotation,
                gr * gr
            );
        }
        w_shape = w_shape.max(e_shape);
        // The stations at FE nodes are the shape there. (The properties of this very shape:
        // a mode's sign may differ between two computations of it, see issue 13.)
        let p = &modal::properties(model, g, &shape);
        for st in &model.stations {
            if let Some(j) = fe.system.dof_index(st.at.beam, st.at.x, DofKind::Deflection) {
                let e = (p.stations[&st.name].y - sign * phi[j]).abs() / peak;
                if std::env::var("MODAL_DEBUG").is_ok() && e > 1e-5 {
                    println!(
                        "  station {} Y {} vs FE {}",
                        st.name,
                        p.stations[&st.name].y,
                        sign * phi[j]
                    );
                }
                w_shape = w_shape.max(e);
            }
            if let Some(j) = fe.system.dof_index(st.at.beam, st.at.x, DofKind::Rotation) {
                let tpeak = (0..dofs.len())
                    .filter(|&j| dofs[j].kind == DofKind::Rotation)
                    .map(|j| phi[j].abs())
                    .fold(0.0, f64::max);
                let e = (p.stations[&st.name].theta - sign * phi[j]).abs() / tpeak;
                if std::env::var("MODAL_DEBUG").is_ok() && e > 1e-5 {
                    println!(
                        "  station {} Θ {} vs FE {}",
                        st.name,
                        p.stations[&st.name].theta,
                        sign * phi[j]
                    );
                }
                w_shape = w_shape.max(e);
            }
        }
    }
    println!(
        "{label}: {n} modes against the FE: effective masses {w_eff:.2e}, cumulative {w_cum:.2e}, energies {w_energy:.2e}, shapes {w_shape:.2e}"
    );
    Some([w_eff, w_cum, w_energy, w_shape])
}

#[test]
fn clamped_booster_matches_the_fe_oracle_and_its_sums_converge() {
    for (label, axial) in [
        ("booster, core clamped, no thrust", None),
        ("booster, core clamped, dead thrust", Some("dead")),
    ] {
        let model = booster(true, axial);
        let reference = Reference::Point("core".into(), 0.0);
        let h: f64 = std::env::var("MODAL_H")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(0.25);
        let w = compare_with_fe(&model, 20, &reference, Mesh::MaxElementLength(h), label).expect("resolved");
        // The bounds are the FE's accuracy: at h = 0.25 m the differences to ours were 4.2e-9
        // (4.0e-8 under the dead thrust), 3.5e-9 (4.0e-8), 2.2e-7 and 2.0e-6; the shapes' at
        // h = 0.125 m rose to 9e-7 in the lowest modes (the rounding of the dense FE problem,
        // whose condition grows like h⁻⁴) and fell in the higher ones.
        assert!(
            w[0] < 2e-7 && w[1] < 2e-7 && w[2] < 2e-6 && w[3] < 1e-5,
            "{label}: {w:?}"
        );
    }
    // The sums over many modes: the FE's complete sum is `rᵀMr` over its free DOFs, which
    // tends to the total mass (and inertia about the clamp) as the mesh is refined; ours
    // converge towards it as modes are added.
    let model = booster(true, None);
    let n = 40;
    let (_, modal, _) = solve(&model, n, &Reference::Point("core".into(), 0.0), 200);
    let cum: Vec<_> = modal.modes.iter().map(|p| p.as_ref().unwrap().cumulative).collect();
    let h = 0.25;
    let system = assemble(&fe_model(&model), Mesh::MaxElementLength(h)).unwrap();
    let fe = FeModes {
        m: system.mass(),
        system,
        modes: vec![],
    };
    let (rt, rr) = rigid_vectors(&fe, &modal.geometry.offsets, 0.0);
    let all_t = rt.dot(&(&fe.m * &rt)) / modal.geometry.total_mass;
    let all_r = rr.dot(&(&fe.m * &rr)) / modal.geometry.inertia;
    println!(
        "clamped booster: cumulative after 10, 20, 40 modes: translation {:.6} {:.6} {:.6}, rotation {:.8} {:.8} {:.8}; FE complete sums {all_t:.6} {all_r:.8}",
        cum[9].translation, cum[19].translation, cum[39].translation, cum[9].rotation, cum[19].rotation, cum[39].rotation
    );
    assert!(cum
        .windows(2)
        .all(|w| w[1].translation >= w[0].translation && w[1].rotation >= w[0].rotation));
    assert!(cum[n - 1].translation < all_t && cum[n - 1].rotation < 1.0);
    // The remaining fraction falls like 1/N (the cantilever's tail is 8/(π²N)): measured
    // 0.0367 after 20 modes, 0.0181 after 40.
    let rest = |k: usize| 1.0 - cum[k - 1].translation;
    assert!(
        rest(40) < 0.6 * rest(20) && rest(40) > 0.4 * rest(20),
        "{} {}",
        rest(20),
        rest(40)
    );
    assert!(rest(40) < 0.02 && 1.0 - cum[n - 1].rotation < 1e-4);
    // The FE's complete sum misses exactly the consistent mass of the clamped node's
    // deflection, (156 + 2·54)/420·m̄·h of the core's first element (the rotation misses
    // nothing at first order: its lever arm vanishes at the clamp).
    let missing = 264.0 / 420.0 * 3000.0 * h / modal.geometry.total_mass;
    assert!((1.0 - all_t - missing).abs() < 1e-12, "{} vs {missing}", 1.0 - all_t);
    assert!((all_r - 1.0).abs() < 1e-6);
}

#[test]
fn seeded_random_models_match_the_fe_oracle() {
    let mut rng = fastrand::Rng::with_seed(20_261_216);
    let (mut compared, mut worst) = (0, [0.0_f64; 4]);
    for case in 0..16 {
        let model = random_model(&mut rng, &Options::modal()).validate().unwrap();
        if std::env::var("MODAL_DEBUG").is_ok() {
            println!("{}", serde_json::to_string(&model.spec).unwrap());
        }
        // A model the dead compression makes unstable has no complete set of real modes.
        let mut solver = Solver::new(model.clone(), &AnalysisOptions::default()).unwrap();
        let Ok(spectrum) = solver.solve(Target::Lowest(6)) else {
            continue;
        };
        if spectrum
            .modes
            .iter()
            .any(|m| m.stability != mstmm_solver::Stability::Stable)
        {
            continue;
        }
        let label = format!("random model {case}");
        let Some(w) = compare_with_fe(
            &model,
            6,
            &Reference::CentreOfMass,
            Mesh::MaxElementLength(0.05),
            &label,
        ) else {
            continue;
        };
        for k in 0..4 {
            worst[k] = worst[k].max(w[k]);
        }
        compared += 1;
    }
    println!("{compared} random models: worst {worst:?}");
    assert!(compared >= 8, "{compared}");
    assert!(
        worst[0] < 2e-7 && worst[1] < 2e-7 && worst[2] < 2e-6 && worst[3] < 1e-4,
        "{worst:?}"
    );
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
