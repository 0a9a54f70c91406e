//! Springs and point elements.
//!
//! - Translational spring between two parts, state `[Y, Q]`, `U = [[1, −1/K], [0, 1]]`: the
//!   spring force `Q` is the same at both ends, `Y_O − Y_I = −Q/K` (the force on the output-end
//!   part is `Q = −K·(Y_O − Y_I)`, a restoring force); `K = ∞` is exactly the identity.
//! - Point elements on a beam (spring and rotational spring to ground, lumped mass with rotary
//!   inertia): the along- and against-axis transfers are exact inverses, and the jumps across
//!   the element equal the point force / couple from virtual work: `Q⁺ − Q⁻ = F` with
//!   `F = −K·Y` (ground spring) or `F = m·ω²·Y` (inertia of the mass), `M⁺ − M⁻ = −C` with
//!   `C = −k·Θ` (rotational spring) or `C = J·ω²·Θ` (rotary inertia); `Y` and `Θ` are
//!   continuous. `⁺`/`⁻` are the sides at larger/smaller `x`.
//! - A lumped mass (with `J = 0`) on a beam is the limit of a short heavy beam segment of
//!   length `ε` and mass per length `m/ε`: the segment alone differs from the point element by
//!   `O(ε)`; centred in the host beam (replacing `[x₀ − ε/2, x₀ + ε/2]`) the error falls by at
//!   least a decade per decade of `ε`, typically two (`O(ε²)`).

mod common;

use common::{log_uniform, nondim, uniform};
use mstmm_elements::state::{M, Q, THETA, Y};
use mstmm_elements::{BeamSegment, Complex, Direction, PointElement, SpringState, TranslationalSpring};
use nalgebra::{Matrix2, Matrix4, Vector4};

#[test]
fn spring_force_is_the_same_at_both_ends_and_obeys_hookes_law() {
    let mut rng = fastrand::Rng::with_seed(0x5921_0001);
    for _ in 0..500 {
        let k = log_uniform(&mut rng, 1e-2, 1e10);
        let spring = TranslationalSpring::new(k).unwrap();
        assert_eq!(spring.stiffness(), k);
        let input = SpringState::new(uniform(&mut rng, -1.0, 1.0), uniform(&mut rng, -1e6, 1e6));
        let output = spring.transfer_state(&input);
        assert_eq!(output.0, spring.transfer::<f64>() * input.0);
        // The same force at both ends (massless spring).
        assert_eq!(output.q(), input.q());
        // Y_O − Y_I = −Q/K, i.e. the force on the output-end part is −K·(elongation).
        let elongation = output.y() - input.y();
        common::assert_close(
            elongation,
            -input.q() / k,
            1e-15,
            input.y().abs() + (input.q() / k).abs(),
            "Y_O − Y_I",
        );
        common::assert_close(
            -k * elongation,
            input.q(),
            1e-15 * (1.0 + k * input.y().abs() / input.q().abs()),
            input.q().abs(),
            "Q = −K·(Y_O − Y_I)",
        );
        // The same matrix for the complex scalar.
        let uc = spring.transfer::<Complex<f64>>();
        assert_eq!(uc.map(|z| z.re), spring.transfer::<f64>());
        assert!(uc.iter().all(|z| z.im == 0.0));
    }
}

#[test]
fn rigid_spring_is_exactly_the_identity() {
    let spring = TranslationalSpring::new(f64::INFINITY).unwrap();
    assert_eq!(spring.transfer::<f64>(), Matrix2::identity());
    let z = SpringState::new(0.3, -7.0);
    assert_eq!(spring.transfer_state(&z), z);
}

/// A random point element: ground spring, rotational ground spring, or mass with inertia.
fn random_point(rng: &mut fastrand::Rng) -> PointElement {
    match rng.usize(0..6) {
        0 => PointElement::ground_spring(log_uniform(rng, 1.0, 1e9)).unwrap(),
        1 => PointElement::rotational_ground_spring(log_uniform(rng, 1.0, 1e9)).unwrap(),
        2 => PointElement::lumped_mass(log_uniform(rng, 0.01, 1e4), 0.0).unwrap(),
        3 => PointElement::lumped_mass(log_uniform(rng, 0.01, 1e4), log_uniform(rng, 1e-4, 1e3)).unwrap(),
        // A rigid body's inertia with its centre of mass off the mount point, and a ground
        // spring at a body point's arm.
        4 => PointElement::offset_mass(
            log_uniform(rng, 0.01, 1e4),
            log_uniform(rng, 1e-4, 1e3),
            uniform(rng, -3.0, 3.0),
        )
        .unwrap(),
        _ => PointElement::ground_spring_with_arm(log_uniform(rng, 1.0, 1e9), uniform(rng, -3.0, 3.0)).unwrap(),
    }
}

#[test]
fn point_element_along_and_against_are_exact_inverses() {
    let mut rng = fastrand::Rng::with_seed(0x5921_0002);
    for _ in 0..500 {
        let p = random_point(&mut rng);
        let w2 = log_uniform(&mut rng, 1e-3, 1e8);
        let along = p.transfer(Direction::Along, w2);
        let against = p.transfer(Direction::Against, w2);
        assert_eq!(along * against, Matrix4::identity(), "{p:?}");
        assert_eq!(against * along, Matrix4::identity(), "{p:?}");
        let wc = Complex::new(w2, -0.5 * w2);
        let (a, b) = (p.transfer(Direction::Along, wc), p.transfer(Direction::Against, wc));
        assert_eq!(a * b, Matrix4::identity(), "{p:?}");
        // At ω = 0 the masses are invisible.
        if let PointElement::LumpedMass { .. } = p {
            assert_eq!(p.transfer(Direction::Along, 0.0), Matrix4::identity());
        }
    }
}

#[test]
fn point_element_jumps_are_the_point_force_and_couple() {
    let mut rng = fastrand::Rng::with_seed(0x5921_0003);
    for _ in 0..500 {
        let p = random_point(&mut rng);
        let w2 = log_uniform(&mut rng, 1e-3, 1e8);
        let minus = Vector4::from_fn(|_, _| uniform(&mut rng, -1.0, 1.0));
        // Along the axis the element maps the state at x₀⁻ to the one at x₀⁺ ...
        let plus = p.transfer(Direction::Along, w2) * minus;
        // ... and against it the state at x₀⁺ back to x₀⁻.
        let back = p.transfer(Direction::Against, w2) * plus;
        assert!(
            (back - minus).norm() <= 1e-15 * plus.norm(),
            "against ∘ along: {back} vs {minus}"
        );
        assert_eq!(plus[Y], minus[Y], "Y continuous");
        assert_eq!(plus[THETA], minus[THETA], "Θ continuous");
        // The force F on the beam and the couple C about the beam point: a force f acting at
        // the arm a gives the couple a·f; the body's inertia force m·ω²·(Y + c·Θ) acts at its
        // centre of mass c, its inertia couple J·ω²·Θ about it.
        let (force, couple) = match p {
            PointElement::GroundSpring { stiffness, arm } => {
                let f = -stiffness * (minus[Y] + arm * minus[THETA]);
                (f, arm * f)
            }
            PointElement::RotationalGroundSpring { stiffness } => (0.0, -stiffness * minus[THETA]),
            PointElement::DampedGroundSpring { .. } => unreachable!("`random_point` makes no damped spring"),
            PointElement::LumpedMass {
                mass,
                rotary_inertia,
                offset,
            } => {
                let f = mass * w2 * (minus[Y] + offset * minus[THETA]);
                (f, offset * f + rotary_inertia * w2 * minus[THETA])
            }
        };
        // Q⁺ − Q⁻ = F and M⁺ − M⁻ = −C.
        common::assert_close(
            plus[Q] - minus[Q],
            force,
            1e-12,
            force.abs() + minus[Q].abs(),
            "Q⁺ − Q⁻",
        );
        common::assert_close(
            plus[M] - minus[M],
            -couple,
            1e-12,
            couple.abs() + minus[M].abs(),
            "M⁺ − M⁻",
        );
    }
}

#[test]
fn point_mass_is_the_limit_of_a_short_heavy_segment() {
    let mut rng = fastrand::Rng::with_seed(0x5921_0004);
    for _ in 0..100 {
        // A host beam of length L and a mass m on it, m comparable to the beam's own mass.
        let l = log_uniform(&mut rng, 0.5, 10.0);
        let ei = log_uniform(&mut rng, 1e2, 1e8);
        let mbar = log_uniform(&mut rng, 0.5, 1e3);
        let a = uniform(&mut rng, -0.9 * std::f64::consts::PI.powi(2), 50.0);
        let s = a * ei / (l * l);
        let mass = mbar * l * log_uniform(&mut rng, 0.01, 10.0);
        let lam = uniform(&mut rng, 0.5, 12.0);
        let w2 = lam.powi(4) * ei / (mbar * l.powi(4));
        let x0 = l * uniform(&mut rng, 0.2, 0.8);
        let point = PointElement::lumped_mass(mass, 0.0).unwrap();
        let host = BeamSegment::new(l, ei, mbar, s).unwrap();
        let with_point =
            host.transfer_over(l - x0, w2) * point.transfer(Direction::Along, w2) * host.transfer_over(x0, w2);
        let with_point = nondim(&with_point, l, ei);
        let mut errors = Vec::new();
        for eps in [1e-3 * l, 1e-4 * l, 1e-5 * l] {
            // The short segment replaces [x0 − ε/2, x0 + ε/2] of the host, carrying the host's
            // own mass too; EI and S are the host's.
            let heavy = BeamSegment::new(eps, ei, mbar + mass / eps, s).unwrap();
            let u = host.transfer_over(l - x0 - eps / 2.0, w2)
                * heavy.transfer(w2)
                * host.transfer_over(x0 - eps / 2.0, w2);
            errors.push(common::rel_err(&nondim(&u, l, ei), &with_point));
            // The segment alone tends to the point element.
            let alone = nondim(&heavy.transfer(w2), l, ei);
            let point_alone = nondim(&point.transfer(Direction::Along, w2), l, ei);
            let bound = 10.0 * eps / l * (1.0 + a.abs() + mass * w2 * l.powi(3) / ei);
            assert!(
                common::rel_err(&alone, &point_alone) <= bound,
                "segment alone, ε = {eps}"
            );
        }
        // The centred replacement converges like ε² (each decade of ε gains about two digits;
        // where the leading coefficient nearly cancels, at least one).
        for pair in errors.windows(2) {
            let ratio = pair[0] / pair[1];
            assert!(ratio >= 8.0, "convergence ratio {ratio} per decade of ε ({errors:?})");
        }
        assert!(errors[2] <= 1e-9, "ε = 1e-5·L: {errors:?}");
    }
}
