//! Attachment points much closer together than the mesh (runs of short elements, see
//! `SHORT_ELEMENT`): the `EI/h³` entries of a 1e-5 m element must not leak rounding into the
//! physical stiffness. Expected values from independent sources: the rigid-body system of a
//! very stiff beam (closed form), and for random model 23 of seed 2027 (fe_oracle.rs) the
//! double-double transfer-matrix reference of `mstmm-fuzz` (`reference.rs`), confirmed by an
//! 80-digit Hermite Ritz computation (8.28123, 40.11947 rad/s at 8 elements per piece).

mod common;

use common::assert_rel;
use common::{eig2, one_beam};
use mstmm_fem::{
    assemble, frequencies, frequencies_with_error, DofKind, FeBeam, FeBoundary, FeModel, FeOptions, FeSegment, Mesh,
    Modes,
};

/// Random model 23 of seed 2027: one beam, sliding start, free end; spring `k0` from the free
/// end to x = 0.343801…, ground spring `g0` at x = 0.343818… (1.7e-5 m from it), spring `k1`,
/// rotational spring `r0`.
fn model_23() -> FeModel {
    let mut fe = FeModel::new();
    let segs = vec![
        FeSegment::new(0.8369246221787714, 38268.97341592101, 1.0515369367873046, 0.0),
        FeSegment::new(1.9962315866210134, 46984.714352898896, 8.661781139880205, 0.0),
        FeSegment::new(1.8790320718747733, 16161.183823213138, 10.065483667702967, 0.0),
    ];
    fe.add_beam(FeBeam::new("beam0", FeBoundary::Sliding, FeBoundary::Free, segs));
    fe.add_spring((0, 4.7121882806745585), (0, 0.343801327520507), 1857.08138317242)
        .add_spring((0, 2.6104967656751437), (0, 0.0), 87740.07762560275)
        .add_ground_spring((0, 0.3438184216226674), 2660.999682493115)
        .add_rotational_ground_spring((0, 2.526814551463935), 993.0187286963577);
    fe
}

#[test]
fn model_23_matches_the_double_double_reference() {
    // Roots of the double-double determinant (sign changes scanned on [0.5, 60] rad/s in
    // steps of 0.1: these two and no other).
    let reference = [8.281230206152523, 40.11941521984525];
    let e = frequencies_with_error(&model_23(), &FeOptions::lowest(4, 12)).expect("solves");
    for (k, want) in reference.iter().enumerate() {
        let f = &e.modes[k];
        assert!(
            (f.omega - want).abs() <= 3.0 * f.error + 1e-9 * want && f.error <= 1e-5 * want,
            "mode {}: FE {} ± {} vs reference {want}",
            k + 1,
            f.omega,
            f.error
        );
    }
    // Before the relative DOFs: a spurious mode at 29.2528 ± 0.0067 rad/s.
    assert!(e.modes[2].omega > 60.0, "third mode {}", e.modes[2].omega);
}

/// A free–free beam so stiff that it moves as a rigid body, on three ground springs, two of
/// them `δ` apart, meshed with many elements per piece (the short piece too): the two low
/// frequencies are those of the rigid system, `K = Σ kᵢ (1, xᵢ)ᵀ(1, xᵢ)`, `M` of the uniform
/// bar (flexibility changes them by about `0.2·k L³/EI`, 1e-6 here, measured 1e-7). One
/// element per piece: finer meshes of so stiff a beam lose digits to the ordinary rounding
/// `ε·EI/(m̄h⁴)/λ` whether or not points are close. In physical DOFs the short element's
/// rounding, `ε·EI/h³ ≈ 2e6` N/m for `h = δ = 1e-5` m, swamped the springs (20 to 50 N/m).
#[test]
fn rigid_beam_on_springs_a_tiny_distance_apart() {
    let (l, ei, mbar) = (1.5, 1e7, 2.0);
    let (ka, kb, kc) = (20.0, 35.0, 50.0);
    for (xa, delta) in [(0.3, 1e-5), (0.3, 1e-7), (0.15, 3e-6), (0.7, 1e-3)] {
        let xb = xa + delta;
        let xc = 1.1;
        let mut model = one_beam("rigid", FeBoundary::Free, FeBoundary::Free, [l, ei, mbar, 0.0]);
        model
            .add_ground_spring((0, xa), ka)
            .add_ground_spring((0, xb), kb)
            .add_ground_spring((0, xc), kc);
        let s = frequencies(
            &model,
            &FeOptions {
                mesh: Mesh::PerPiece(1),
                modes: Modes::Lowest(3),
            },
        )
        .expect("solves");
        let kk = [
            [ka + kb + kc, ka * xa + kb * xb + kc * xc],
            [ka * xa + kb * xb + kc * xc, ka * xa * xa + kb * xb * xb + kc * xc * xc],
        ];
        let mm = [
            [mbar * l, mbar * l * l / 2.0],
            [mbar * l * l / 2.0, mbar * l.powi(3) / 3.0],
        ];
        let want = eig2(kk, mm);
        for i in 0..2 {
            assert_rel(
                s.omegas[i].powi(2),
                want[i],
                1e-6,
                &format!("x_a = {xa}, δ = {delta}: rigid mode {i}"),
            );
        }
    }
}

/// The relative DOFs change the basis only: a rigid motion of the whole beam still has zero
/// stiffness, and its physical DOFs are still found by `dof_index` at the run's anchor.
#[test]
fn relative_dofs_keep_the_rigid_modes_of_a_free_beam() {
    let mut model = one_beam("b", FeBoundary::Free, FeBoundary::Free, [2.0, 1e4, 3.0, 0.0]);
    model.add_mass((0, 0.7), 1.0, 0.0).add_mass((0, 0.7 + 1e-5), 1.0, 0.1);
    let sys = assemble(&model, Mesh::PerPiece(4)).expect("assembles");
    let relative = sys.dofs().iter().filter(|d| d.relative).count();
    assert_eq!(relative, 2 * 4, "the 4 nodes of the run after its anchor");
    let k = sys.stiffness();
    // Translation and rotation about x = 0: physical (1, 0) and (x, 1) at anchors and normal
    // nodes, zero in every relative DOF.
    for rot in [false, true] {
        let u: Vec<f64> = sys
            .dofs()
            .iter()
            .map(|d| match (d.relative, d.kind, rot) {
                (true, _, _) => 0.0,
                (false, DofKind::Deflection, false) => 1.0,
                (false, DofKind::Rotation, false) => 0.0,
                (false, DofKind::Deflection, true) => d.x,
                (false, DofKind::Rotation, true) => 1.0,
            })
            .collect();
        let u = nalgebra::DVector::from_vec(u);
        let r = (&k * &u).amax();
        assert!(r <= 1e-9 * k.amax(), "rigid motion (rotation: {rot}): |K·u| = {r:e}");
    }
    assert!(sys.dof_index(0, 0.7, DofKind::Deflection).is_some());
    let e = frequencies(
        &model,
        &FeOptions {
            mesh: Mesh::PerPiece(4),
            modes: Modes::Lowest(3),
        },
    )
    .expect("solves");
    assert_eq!(e.zero_modes, 2);
}
