//! The error estimate of a root from the rounding noise of `Δ` near it.

use super::PartSolver;
use crate::det::ScaledDet;

impl PartSolver {
    /// Estimated error of a root at `omega` from the rounding noise of `Δ`: the spread of
    /// `Δ_scaled` over five points `1e-9·ω` apart about the root, around the parabola of slope
    /// `Δ'` and curvature `½Δ''` (taken from `ω ± 1e-5·ω`), divided by that slope (for a multiple
    /// root, the square root of the spread over the curvature). Its floor is `4ε·ω`.
    pub fn root_error(&mut self, omega: f64, multiplicity: usize) -> f64 {
        self.root_error_with_gap(omega, multiplicity, f64::INFINITY)
    }

    /// [`root_error`](Self::root_error) for a root whose nearest other root is `gap` away: the
    /// slope is taken from `ω ± min(1e-5·ω, gap/4)`, so that it does not straddle the neighbour
    /// of a close pair (which made the estimate 10⁴ times too large there).
    pub(crate) fn root_error_with_gap(&mut self, omega: f64, multiplicity: usize, gap: f64) -> f64 {
        let h = (1e-5 * omega).min(0.25 * gap);
        let (dp, d0, dm) = (self.det(omega + h), self.det(omega), self.det(omega - h));
        // Values rescaled by the larger of the ±h ends, so that nothing underflows.
        let reference = dp.log_abs.max(dm.log_abs);
        let value = |d: ScaledDet<f64>| d.relative_to(reference);
        let (fp, f0, fm) = (value(dp), value(d0), value(dm));
        let slope = (fp - fm) / (2.0 * h);
        let curvature = (fp + fm - 2.0 * f0) / (2.0 * h * h);
        // The noise: five points 1e-9·ω apart (the middle one is `Δ(ω)` itself).
        let pts: Vec<(f64, f64)> = (-2..=2)
            .map(|k| {
                if k == 0 {
                    return (0.0, f0);
                }
                let w = omega * (1.0 + k as f64 * 1e-9);
                (w - omega, value(self.det(w)))
            })
            .collect();
        let floor = 4.0 * f64::EPSILON * omega;
        if multiplicity == 1 && slope != 0.0 {
            // Around the parabola `f(ω) + Δ'·d + ½Δ''·d²` (the curvature matters next to the
            // other root of a close pair, where it would otherwise pass for noise).
            let smooth = |d: f64| slope * d + curvature * d * d;
            let intercept = pts.iter().map(|(d, f)| f - smooth(*d)).sum::<f64>() / pts.len() as f64;
            let spread = pts
                .iter()
                .map(|(d, f)| (f - intercept - smooth(*d)).abs())
                .fold(0.0, f64::max);
            ((spread + intercept.abs()) / slope.abs()).max(floor)
        } else {
            let spread = pts.iter().map(|(_, f)| f.abs()).fold(0.0, f64::max);
            (spread / curvature.abs().max(1e-300)).sqrt().max(floor)
        }
    }
}
