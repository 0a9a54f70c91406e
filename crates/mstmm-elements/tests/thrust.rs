//! Axial forces from thrust, the seed's Eq. 6, in the tension-positive sign of Eq. 1:
//! `S_m = −T/M₀·[M₀ − Σ_{k<m} m̄_k l_k − ½ m̄_m l_m]`, segments counted from the rear (thrust)
//! end.
//!
//! - Uniform beam of `n` segments: the forces at the segment centres fall linearly from
//!   `−T(1 − 1/(2n))` to `−T/(2n)`.
//! - Any beam: the sum rule `Σ_m m̄_m l_m S_m = −T·M₀/2`, and the step rule
//!   `S_{m+1} − S_m = T·(m̄_m l_m + m̄_{m+1} l_{m+1})/(2M₀)`; the literal Eq. 6 (compressive
//!   sign) is reproduced with the sign flipped.
//! - All negative (compressive) for positive thrust and positive masses, linear in `T`, zero
//!   thrust gives zeros (even for a massless beam), a massless beam under thrust is an error.

use mstmm_elements::{thrust_axial_forces, ElementError};

#[track_caller]
fn assert_rel(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol * b.abs().max(f64::MIN_POSITIVE),
        "{what}: {a:e} vs {b:e}"
    );
}

#[test]
fn uniform_beam_forces_fall_linearly_to_the_front() {
    for n in 1..=40 {
        let thrust = 2.5e6;
        let segments = vec![(1.7, 350.0); n];
        let s = thrust_axial_forces(&segments, thrust).unwrap();
        assert_eq!(s.len(), n);
        let nf = n as f64;
        assert_rel(s[0], -thrust * (1.0 - 1.0 / (2.0 * nf)), 1e-14, "first segment");
        assert_rel(s[n - 1], -thrust / (2.0 * nf), 1e-12, "last segment");
        for (m, sm) in s.iter().enumerate() {
            // Centre of segment m (0-based) at (m + ½)/n of the length.
            assert_rel(*sm, -thrust * (1.0 - (m as f64 + 0.5) / nf), 1e-12, "linear profile");
        }
    }
}

#[test]
fn sum_and_step_rules_hold_for_random_beams() {
    let mut rng = fastrand::Rng::with_seed(0x7e57_0001);
    for _ in 0..500 {
        let n = rng.usize(1..=30);
        let segments: Vec<(f64, f64)> = (0..n).map(|_| (0.1 + 5.0 * rng.f64(), 1.0 + 1e3 * rng.f64())).collect();
        let thrust = 1e3 + 1e7 * rng.f64();
        let s = thrust_axial_forces(&segments, thrust).unwrap();
        let masses: Vec<f64> = segments.iter().map(|(l, m)| l * m).collect();
        let total: f64 = masses.iter().sum();

        // Σ m_m S_m = −T·M₀/2 (each element of mass carries, on average, half the thrust).
        let weighted: f64 = masses.iter().zip(&s).map(|(mass, sm)| mass * sm).sum();
        assert_rel(weighted, -thrust * total / 2.0, 1e-12, "sum rule");
        // Steps between neighbours.
        for m in 0..n.saturating_sub(1) {
            let step = thrust * (masses[m] + masses[m + 1]) / (2.0 * total);
            assert_rel(s[m + 1] - s[m], step, 1e-9, "step rule");
        }
        // The literal Eq. 6 (compressive positive), sign flipped.
        for m in 0..n {
            let before: f64 = masses[..m].iter().sum();
            let eq6 = thrust / total * (total - before - 0.5 * masses[m]);
            assert_rel(s[m], -eq6, 1e-12, "Eq. 6");
        }
        // All compressive, most at the rear; linear in T (a pull gives tension).
        assert!(s.iter().all(|&x| x < 0.0), "{s:?}");
        assert!(s.windows(2).all(|w| w[1] > w[0]), "increasing towards the front: {s:?}");
        let pulled = thrust_axial_forces(&segments, -thrust).unwrap();
        assert!(pulled.iter().zip(&s).all(|(p, q)| *p == -*q));
        let doubled = thrust_axial_forces(&segments, 2.0 * thrust).unwrap();
        assert!(doubled
            .iter()
            .zip(&s)
            .all(|(d, q)| (d - 2.0 * q).abs() <= 1e-12 * q.abs()));
    }
}

#[test]
fn massless_front_segment_carries_no_force() {
    let s = thrust_axial_forces(&[(1.0, 10.0), (1.0, 0.0)], 100.0).unwrap();
    assert_eq!(s[1], 0.0);
    assert_rel(s[0], -50.0, 1e-15, "rear segment");
}

#[test]
fn zero_thrust_gives_zeros() {
    assert_eq!(
        thrust_axial_forces(&[(1.0, 5.0), (2.0, 7.0)], 0.0).unwrap(),
        vec![0.0, 0.0]
    );
    assert_eq!(
        thrust_axial_forces(&[(1.0, 0.0), (2.0, 0.0)], 0.0).unwrap(),
        vec![0.0, 0.0]
    );
    assert_eq!(thrust_axial_forces(&[], 0.0).unwrap(), Vec::<f64>::new());
}

#[test]
fn massless_beam_under_thrust_is_an_error() {
    let err = thrust_axial_forces(&[(1.0, 0.0), (3.0, 0.0)], 1e4).unwrap_err();
    assert!(
        matches!(
            err,
            ElementError::NonPositive {
                parameter: "beam mass",
                ..
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("beam mass"), "{err}");
}
