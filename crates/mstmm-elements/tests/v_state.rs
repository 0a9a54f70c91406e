//! The `V` state of the inertial and dead axial models (`docs/theory.md`, Sect. 6): segments
//! whose fourth entry is `V = EI·Y''' − S·Y'` instead of `Q = EI·Y'''`, and the follower force.
//!
//! - the `V`-state transfer matrix is `exp(A_V·l)` with `A_V = P·A·P⁻¹` (against nalgebra's
//!   Padé exponential of the `V`-state system matrix written out here), `det = 1`, zero length
//!   gives exactly `I`, the reverse transfer is the inverse;
//! - chaining `V`-state segments is the `Q`-state chain with the interface jumps
//!   `Q⁺ = Q⁻ + (S⁺ − S⁻)·Θ` (i.e. `V` continuous);
//! - every `V`-state segment preserves the one `S`-independent form `J(0)`, whatever its `S`, so
//!   any chain does (conservative); the follower force does not (non-conservative);
//! - the follower force: `V⁺ = V⁻ + T·Θ` along the axis, its inverse against it; at a free
//!   start it gives `EI·Y'''(0⁺) = 0` when the first segment carries `S = −T`.

mod common;

use mstmm_elements::{to_v_state, BeamSegment, Direction, FollowerForce, ShearEntry};
use nalgebra::Matrix4;

/// `J(0)`: `Z₁ᵀ·J·Z₂ = Y₁F₂ − F₁Y₂ − Θ₁M₂ + M₁Θ₂` (`F` the fourth entry).
fn j0() -> Matrix4<f64> {
    Matrix4::new(
        0.0, 0.0, 0.0, 1.0, //
        0.0, 0.0, -1.0, 0.0, //
        0.0, 1.0, 0.0, 0.0, //
        -1.0, 0.0, 0.0, 0.0,
    )
}

fn v_segment(l: f64, ei: f64, m: f64, s: f64) -> BeamSegment {
    BeamSegment::new(l, ei, m, s).unwrap().with_shear_entry(ShearEntry::V)
}

#[test]
fn v_state_transfer_is_the_exponential_of_the_v_state_system_matrix() {
    let mut rng = fastrand::Rng::with_seed(19);
    let mut worst: f64 = 0.0;
    for _ in 0..500 {
        let (l, ei, m) = (
            common::uniform(&mut rng, 0.1, 3.0),
            common::log_uniform(&mut rng, 1.0, 1e4),
            common::uniform(&mut rng, 0.5, 20.0),
        );
        let lam = common::uniform(&mut rng, 0.0, 12.0);
        let w2 = lam.powi(4) * ei / (m * l.powi(4));
        let s = common::uniform(&mut rng, -0.9, 50.0) * std::f64::consts::PI.powi(2) * ei / (l * l);
        let seg = v_segment(l, ei, m, s);
        // A_V written out: Y' = Θ, Θ' = M/EI, M' = V + S·Θ, V' = m̄ω²·Y.
        let (flex, inertia) = (1.0 / ei, m * w2);
        let a_v = Matrix4::new(
            0.0, 1.0, 0.0, 0.0, //
            0.0, 0.0, flex, 0.0, //
            0.0, s, 0.0, 1.0, //
            inertia, 0.0, 0.0, 0.0,
        );
        assert_eq!(seg.system_matrix(w2), a_v);
        let u = seg.transfer(w2);
        // Non-dimensional comparison (entries span many orders of magnitude).
        let pade = (a_v * l).exp();
        let e = common::rel_err(&common::nondim(&u, l, ei), &common::nondim(&pade, l, ei));
        worst = worst.max(e);
        assert!(e <= 1e-11, "λ = {lam}, S·l²/EI = {}: {e:e}", s * l * l / ei);
        // The same as conjugating the Q-state matrix by P(S).
        let q = BeamSegment::new(l, ei, m, s).unwrap().transfer(w2);
        let mut p = Matrix4::identity();
        p[(3, 1)] = -s;
        let conj = p * q * p.try_inverse().unwrap();
        assert!(common::rel_err(&common::nondim(&u, l, ei), &common::nondim(&conj, l, ei)) <= 1e-14);
        // Reverse transfer is the inverse; zero length is exactly the identity.
        let back = seg.reverse_transfer(w2) * u;
        let growth = common::nondim(&u, l, ei).norm().powi(2).max(1.0);
        let e_back = common::rel_err(&common::nondim(&back, l, ei), &Matrix4::identity());
        assert!(
            e_back <= 1e-14 * growth,
            "U(−l)·U(l) − I: {e_back:e} (growth {growth:e})"
        );
        assert_eq!(seg.transfer_over(0.0, w2), Matrix4::identity());
    }
    println!("V state against Padé: worst {worst:e}");
    // S = 0: the two states coincide.
    let q = BeamSegment::new(1.0, 2.0, 3.0, 0.0).unwrap();
    assert_eq!(q.with_shear_entry(ShearEntry::V).transfer(40.0), q.transfer(40.0));
    assert_eq!(to_v_state(q.transfer(40.0_f64), 0.0), q.transfer(40.0));
}

#[test]
fn chained_v_segments_keep_v_continuous() {
    let mut rng = fastrand::Rng::with_seed(20);
    for _ in 0..200 {
        let (l1, l2) = (common::uniform(&mut rng, 0.2, 1.0), common::uniform(&mut rng, 0.2, 1.0));
        let (s1, s2) = (
            common::uniform(&mut rng, -2.0, 10.0),
            common::uniform(&mut rng, -2.0, 10.0),
        );
        let w2 = common::uniform(&mut rng, 0.0, 500.0);
        let v_chain = v_segment(l2, 1.0, 1.0, s2).transfer(w2) * v_segment(l1, 1.0, 1.0, s1).transfer(w2);
        // In Q terms: Q⁺ = Q⁻ + (S₂ − S₁)·Θ at the interface, and V = Q − S·Θ at both ends.
        let q1 = BeamSegment::new(l1, 1.0, 1.0, s1).unwrap().transfer(w2);
        let q2 = BeamSegment::new(l2, 1.0, 1.0, s2).unwrap().transfer(w2);
        let mut jump = Matrix4::identity();
        jump[(3, 1)] = s2 - s1;
        let (mut p1, mut p2) = (Matrix4::identity(), Matrix4::identity());
        p1[(3, 1)] = -s1;
        p2[(3, 1)] = -s2;
        let expected = p2 * q2 * jump * q1 * p1.try_inverse().unwrap();
        let e = (v_chain - expected).norm() / expected.norm();
        assert!(e <= 1e-13, "{e:e}");
    }
}

#[test]
fn v_state_segments_preserve_one_form_and_the_follower_does_not() {
    let mut rng = fastrand::Rng::with_seed(21);
    let j = j0();
    for _ in 0..200 {
        let mut u = Matrix4::identity();
        // A chain of segments with different axial forces: one form for all of them.
        for _ in 0..4 {
            let s = common::uniform(&mut rng, -3.0, 10.0);
            let seg = v_segment(common::uniform(&mut rng, 0.1, 0.5), 1.0, 1.0, s);
            u = seg.transfer(common::uniform(&mut rng, 0.0, 200.0_f64).min(100.0)) * u;
            let r = (u.transpose() * j * u - j).norm() / u.norm_squared();
            assert!(r <= 1e-13, "{r:e}");
        }
        let t = common::uniform(&mut rng, 0.5, 10.0);
        let f = FollowerForce::new(t).unwrap().transfer::<f64>(Direction::Along);
        let defect = (f.transpose() * j * f - j).norm();
        assert!(defect >= t, "the follower force is not conservative: {defect}");
    }
}

#[test]
fn follower_force_element() {
    let t = 7.5;
    let f = FollowerForce::new(t).unwrap();
    assert_eq!(f.thrust(), t);
    let along = f.transfer::<f64>(Direction::Along);
    let against = f.transfer::<f64>(Direction::Against);
    let mut expected = Matrix4::identity();
    expected[(3, 1)] = t;
    assert_eq!(along, expected);
    assert_eq!(against * along, Matrix4::identity());
    // A free start (M = V = 0 before it), first segment at S = −T: EI·Y'''(0⁺) = Q = V + S·Θ = 0.
    let z = nalgebra::Vector4::new(0.3, -0.7, 0.0, 0.0);
    let after = along * z;
    assert_eq!(after[3], t * z[1]);
    assert_eq!(after[3] + (-t) * after[1], 0.0);
    // Non-finite thrust is an error naming the parameter.
    let e = FollowerForce::new(f64::NAN).unwrap_err();
    assert!(e.to_string().contains("thrust"), "{e}");
}
