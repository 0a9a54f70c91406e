//! Springs to ground, rotational springs and lumped masses with rotary inertia, on a beam so
//! stiff that it moves as a rigid body: the low frequencies must be those of the rigid-body
//! system (the beam's flexibility changes them by about `0.2·K L³/EI`, here below 2e-6).
//! One element per piece: Hermite elements represent rigid motion exactly, and short stiff
//! elements would only add rounding (`ε·EI/(m̄h⁴)/λ`).

mod common;

use common::assert_rel;
use common::{eig2, one_beam};
use mstmm_fem::{frequencies, FeBoundary, FeOptions, Mesh, Modes};

const EI: f64 = 1e7;

fn options() -> FeOptions {
    FeOptions {
        mesh: Mesh::PerPiece(1),
        modes: Modes::Lowest(4),
    }
}

#[test]
fn rigid_beam_on_two_ground_springs_with_an_offset_mass() {
    let mut rng = fastrand::Rng::with_seed(0x90);
    for _ in 0..4 {
        let (l, mbar, k) = (0.5 + rng.f64(), 0.5 + rng.f64(), 5.0 + 20.0 * rng.f64());
        let (m, j, xm) = (2.0 * rng.f64(), 0.3 * rng.f64(), l * rng.f64());
        let mut model = one_beam("rigid", FeBoundary::Free, FeBoundary::Free, [l, EI, mbar, 0.0]);
        model
            .add_ground_spring((0, 0.0), k)
            .add_ground_spring((0, l), k)
            .add_mass((0, xm), m, j);
        let s = frequencies(&model, &options()).expect("solves");
        // Coordinates: deflection of the centre, rotation.
        let d = xm - 0.5 * l;
        let mm = [[mbar * l + m, m * d], [m * d, mbar * l.powi(3) / 12.0 + m * d * d + j]];
        let kk = [[2.0 * k, 0.0], [0.0, k * l * l / 2.0]];
        let want = eig2(kk, mm);
        for i in 0..2 {
            assert_rel(s.omegas[i].powi(2), want[i], 1e-5, &format!("rigid mode {i}"));
        }
    }
}

#[test]
fn pinned_rigid_beam_with_tip_mass_inertia_and_springs() {
    let (l, mbar, m, j, k, kr) = (1.2, 0.8, 2.0, 0.5, 30.0, 7.0);
    let mut model = one_beam("arm", FeBoundary::Pinned, FeBoundary::Free, [l, EI, mbar, 0.0]);
    model
        .add_ground_spring((0, l), k)
        .add_rotational_ground_spring((0, 0.0), kr)
        .add_mass((0, l), m, j);
    let s = frequencies(&model, &options()).expect("solves");
    let want = (k * l * l + kr) / (mbar * l.powi(3) / 3.0 + m * l * l + j);
    assert_rel(s.omegas[0].powi(2), want, 1e-5, "rotation about the pin");
    assert_eq!(s.zero_modes, 0);
}

#[test]
fn springs_on_constrained_points_do_nothing() {
    // A ground spring on a pinned end and a rotational spring on a clamped end act on removed
    // degrees of freedom.
    let base = || one_beam("cp", FeBoundary::Clamped, FeBoundary::Pinned, [1.0, 10.0, 1.0, 0.0]);
    let mut with = base();
    with.add_ground_spring((0, 1.0), 1e3)
        .add_rotational_ground_spring((0, 0.0), 1e3)
        .add_ground_spring((0, 0.0), 5.0);
    let a = frequencies(&base(), &FeOptions::lowest(3, 8)).expect("solves");
    let b = frequencies(&with, &FeOptions::lowest(3, 8)).expect("solves");
    for (x, y) in a.omegas.iter().zip(&b.omegas) {
        assert_rel(*y, *x, 1e-12, "constrained attachments");
    }
}
