//! Free–free beam under a thrust-like, piecewise-constant compression (`S` stepping down
//! from the thrust end): with the `Q = EI·Y'''` convention and the non-symmetric end terms,
//! `K` annihilates rigid translation and rotation exactly, the two rigid-body modes stay at
//! `ω = 0`, and the flexible frequencies equal the roots of the ODE's characteristic
//! determinant (transfer matrices from nalgebra's Padé `exp`, free ends `M = Q = 0`).

mod common;

use common::{assert_rel, bisect, free_free_determinant};
use mstmm_fem::{
    assemble, frequencies_with_error, DofKind, FeBeam, FeBoundary, FeModel, FeOptions, FeSegment, Mesh, Modes,
};
use nalgebra::DVector;

/// Segments with varying EI and m̄; the compression of segment k is the thrust `T` times the
/// fraction of the mass ahead of its middle (Eq. 6 of the seed), counted from the start.
fn thrust_beam(rng: &mut fastrand::Rng, thrust: f64) -> Vec<FeSegment> {
    let n = 6;
    let mut segs: Vec<FeSegment> = (0..n)
        .map(|_| FeSegment::new(0.1 + 0.4 * rng.f64(), 50.0 + 100.0 * rng.f64(), 0.5 + rng.f64(), 0.0))
        .collect();
    let total: f64 = segs.iter().map(|s| s.mass_per_length * s.length).sum();
    let mut behind = 0.0;
    for s in segs.iter_mut() {
        let mid = behind + 0.5 * s.mass_per_length * s.length;
        s.axial_force = -thrust * (1.0 - mid / total);
        behind += s.mass_per_length * s.length;
    }
    segs
}

#[test]
fn stiffness_annihilates_rigid_body_motion_exactly() {
    let mut rng = fastrand::Rng::with_seed(0x7475);
    let segs = thrust_beam(&mut rng, 300.0);
    let mut model = FeModel::new();
    model.add_beam(FeBeam::new("core", FeBoundary::Free, FeBoundary::Free, segs));
    let sys = assemble(&model, Mesh::PerPiece(3)).expect("assembles");
    let k = sys.stiffness();
    let n = sys.len();
    let translation = DVector::from_iterator(
        n,
        sys.dofs().iter().map(|d| (d.kind == DofKind::Deflection) as u8 as f64),
    );
    let rotation = DVector::from_iterator(
        n,
        sys.dofs()
            .iter()
            .map(|d| if d.kind == DofKind::Deflection { d.x } else { 1.0 }),
    );
    let scale = k.abs().max();
    assert!(
        (&k * &translation).amax() <= 1e-12 * scale,
        "K·1 = {}",
        (&k * &translation).amax()
    );
    assert!(
        (&k * &rotation).amax() <= 1e-12 * scale,
        "K·x = {}",
        (&k * &rotation).amax()
    );
    // The end terms are what makes K·x vanish: without them the residual is of the order of S.
    let mut k_sym = k.clone();
    let mut x0 = 0.0;
    for s in &model.beams[0].segments {
        for (x, sign) in [(x0, 1.0), (x0 + s.length, -1.0)] {
            let v = sys.dof_index(0, x, DofKind::Deflection).expect("free node");
            let t = sys.dof_index(0, x, DofKind::Rotation).expect("free node");
            k_sym[(v, t)] -= sign * s.axial_force;
        }
        x0 += s.length;
    }
    assert!(
        (&k_sym * &rotation).amax() > 1.0,
        "without end terms K·x = {}",
        (&k_sym * &rotation).amax()
    );
}

#[test]
fn thrust_keeps_two_rigid_body_modes_and_matches_the_ode() {
    let mut rng = fastrand::Rng::with_seed(0x5eed);
    for case in 0..3 {
        let thrust = [150.0, 400.0, 800.0][case];
        let segs = thrust_beam(&mut rng, thrust);
        let mut model = FeModel::new();
        model.add_beam(FeBeam::new("core", FeBoundary::Free, FeBoundary::Free, segs.clone()));
        let options = FeOptions {
            mesh: Mesh::MaxElementLength(0.02),
            modes: Modes::Lowest(5),
        };
        let est = frequencies_with_error(&model, &options).expect("solves");
        assert!(est.non_real.is_empty(), "case {case}: {:?}", est.non_real);
        assert_eq!(est.zero_modes, 2, "case {case}: {:?}", est.modes);
        let first = est.modes[2].omega;
        for m in &est.modes[..2] {
            assert_eq!(m.omega, 0.0);
            // The uncertainty of a zero mode is √δλ; compare in λ = ω².
            assert!(
                m.error.powi(2) < 1e-4 * first.powi(2),
                "case {case}: rigid-mode uncertainty {} vs ω₁ {first}",
                m.error
            );
        }
        // The computed rigid-body eigenvalues themselves, before rounding to zero.
        for lam in &est.fine.zero_mode_lambdas {
            assert!(
                lam.norm() < 1e-6 * first.powi(2),
                "case {case}: rigid λ = {lam} vs ω₁² = {}",
                first.powi(2)
            );
        }
        eprintln!(
            "case {case}: rigid λ (fine mesh) {:?}, ω₁² = {:e}, rounding level {:e}",
            est.fine.zero_mode_lambdas,
            first.powi(2),
            est.fine.lambda_rounding
        );
        for (i, mode) in est.modes[2..].iter().enumerate() {
            let w2 = mode.omega * mode.omega;
            let root = bisect(
                |x| free_free_determinant(&segs, x),
                w2 * (1.0 - 1e-5),
                w2 * (1.0 + 1e-5),
            );
            assert_rel(
                mode.omega,
                root.sqrt(),
                1e-8,
                &format!("case {case} (T = {thrust}), flexible mode {i}"),
            );
            assert!(
                (mode.omega - root.sqrt()).abs() <= mode.error.max(1e-9 * mode.omega),
                "{mode:?} vs {}",
                root.sqrt()
            );
        }
    }
}

#[test]
fn uniform_tension_on_free_ends_matches_the_ode() {
    // Constant S on a free–free beam: the end terms act at the two free ends only.
    for s in [-200.0, 500.0] {
        let segs = vec![FeSegment::new(1.3, 80.0, 1.2, s)];
        let mut model = FeModel::new();
        model.add_beam(FeBeam::new("b", FeBoundary::Free, FeBoundary::Free, segs.clone()));
        let est = frequencies_with_error(&model, &FeOptions::lowest(5, 32)).expect("solves");
        assert_eq!(est.zero_modes, 2);
        for mode in &est.modes[2..] {
            let w2 = mode.omega * mode.omega;
            let root = bisect(
                |x| free_free_determinant(&segs, x),
                w2 * (1.0 - 1e-5),
                w2 * (1.0 + 1e-5),
            );
            assert_rel(mode.omega, root.sqrt(), 1e-8, &format!("S = {s}"));
        }
    }
}
