//! Random numbers for seeded tests.

/// A log-uniform sample in `[lo, hi]` (`0 < lo ≤ hi`).
///
/// ```
/// let mut rng = fastrand::Rng::with_seed(7);
/// let x = mstmm_testkit::random::log_uniform(&mut rng, 1e-3, 1e3);
/// assert!((1e-3..=1e3).contains(&x));
/// ```
pub fn log_uniform(rng: &mut fastrand::Rng, lo: f64, hi: f64) -> f64 {
    (lo.ln() + rng.f64() * (hi.ln() - lo.ln())).exp()
}

/// A uniform sample in `[lo, hi]`.
pub fn uniform(rng: &mut fastrand::Rng, lo: f64, hi: f64) -> f64 {
    lo + rng.f64() * (hi - lo)
}
