//! The argument-principle count: winding numbers of `Δ(ω²)` on boxes of the complex `ω²`
//! plane, the phase tracked by adaptive bisection.

use super::PartSolver;
use crate::error::SolveError;
use mstmm_elements::Complex;
use std::f64::consts::PI;

impl PartSolver {
    pub(super) fn phase(&mut self, z: Complex<f64>) -> Result<f64, SolveError> {
        let d = self.det_complex(z);
        let p = d.phase.arg();
        if p.is_finite() {
            Ok(p)
        } else {
            Err(SolveError::ContourUnresolved {
                part: self.index,
                at: z.re,
            })
        }
    }

    /// Phase change of `Δ` along the segment `z0 → z1`, sampled at most `step` apart and
    /// refined until every accepted step changes the phase by at most π/4 *and* its midpoint
    /// confirms it (both halves at most π/4 and adding up), which guards against a full turn
    /// hidden between two samples.
    pub(super) fn track(&mut self, z0: Complex<f64>, z1: Complex<f64>, step: f64) -> Result<f64, SolveError> {
        let len = (z1 - z0).norm();
        let n0 = ((len / step).ceil() as usize).clamp(4, 100_000);
        let point = |t: f64| z0 + (z1 - z0) * t;
        let mut total = 0.0;
        let mut ta = 0.0;
        let mut pa = self.phase(point(0.0))?;
        for i in 1..=n0 {
            let tb = i as f64 / n0 as f64;
            let pb = self.phase(point(tb))?;
            let mut stack = vec![(ta, pa, tb, pb, 0u32)];
            while let Some((a, p_a, b, p_b, depth)) = stack.pop() {
                let d = wrap(p_b - p_a);
                let m = 0.5 * (a + b);
                let p_m = self.phase(point(m))?;
                let (d1, d2) = (wrap(p_m - p_a), wrap(p_b - p_m));
                if d.abs() <= PI / 4.0 && d1.abs() <= PI / 4.0 && d2.abs() <= PI / 4.0 && (d1 + d2 - d).abs() < 1e-9 {
                    total += d;
                    continue;
                }
                if depth >= 48 {
                    return Err(SolveError::ContourUnresolved {
                        part: self.index,
                        at: point(m).re,
                    });
                }
                stack.push((m, p_m, b, p_b, depth + 1));
                stack.push((a, p_a, m, p_m, depth + 1));
            }
            ta = tb;
            pa = pb;
        }
        Ok(total)
    }

    /// Winding numbers of `Δ(ω²)` in the boxes `[x_i, x_{i+1}] × [−h, h]` of the real
    /// breakpoints `xs` (ascending, in `ω²`). By the symmetry `Δ(z̄) = conj Δ(z)` only the
    /// upper half of each box is traversed: count = (1/π)·Δarg along `x_{i+1} → x_{i+1} + ih →
    /// x_i + ih → x_i`.
    pub fn count_boxes(&mut self, xs: &[f64], h: f64) -> Result<Vec<f64>, SolveError> {
        self.count_boxes_near(xs, h, &[])
    }

    /// [`count_boxes`](Self::count_boxes) with, per breakpoint, the distance `near[i]` to the
    /// nearest known root (missing entries: none known). A vertical side that passes closer to
    /// a root than the box is tall starts from geometric steps `near/2, 2·near, 8·near, …` up
    /// to `h` (four first samples each): next to a root of multiplicity `m` the phase turns by
    /// `m·π/2` within a few `near` of the axis, which uniform first steps of `h/64` could alias
    /// by whole turns; on `[y, 4y]` it turns by at most `m·0.64` rad.
    pub fn count_boxes_near(&mut self, xs: &[f64], h: f64, near: &[f64]) -> Result<Vec<f64>, SolveError> {
        Ok(self.count_strip_and_cap(xs, h, h, near)?.0)
    }

    /// The counts of the strip boxes `[x_i, x_{i+1}] × [−h, h]` (as
    /// [`count_boxes_near`](Self::count_boxes_near)) and, where `cap > h`, the zeros in the
    /// two caps `[x_0, x_n] × ±[h, cap]` together: `(1/π)·Δarg` along the upper cap's boundary,
    /// whose bottom is the strip boxes' tops traversed back and whose sides are the outer
    /// vertical lines continued up to `cap` (the lower cap holds the conjugates). The union is
    /// the box of height `cap`, at the cost of its two outer sides and its top: the vertical
    /// sides between the strip boxes stay short where the phase turns fast, near the roots.
    pub(super) fn count_strip_and_cap(
        &mut self,
        xs: &[f64],
        h: f64,
        cap: f64,
        near: &[f64],
    ) -> Result<(Vec<f64>, f64), SolveError> {
        let reach = xs.iter().map(|x| x.abs()).fold(0.0_f64, f64::max);
        self.design_for(Complex::new(reach, cap.max(h)).norm().sqrt());
        let c = |re: f64, im: f64| Complex::new(re, im);
        let width = xs.last().copied().unwrap_or(0.0) - xs.first().copied().unwrap_or(0.0);
        let step = (0.5 * h).min(width / (16.0 * xs.len() as f64));
        // The vertical sides need no more than 64 first samples (the tracking refines where the
        // phase moves): a box much narrower than it is tall would otherwise sample them at the
        // top's density (10⁵ points each).
        let step_up = step.max(h / 64.0);
        let mut up = Vec::with_capacity(xs.len());
        for (i, &x) in xs.iter().enumerate() {
            let d = near.get(i).copied().unwrap_or(f64::INFINITY);
            if 2.0 * d >= h {
                up.push(self.track(c(x, 0.0), c(x, h), step_up)?);
                continue;
            }
            let mut total = 0.0;
            let (mut y0, mut y1) = (0.0, 0.5 * d);
            while y0 < h {
                let y = y1.min(h);
                total += self.track(c(x, y0), c(x, y), (y - y0) / 4.0)?;
                y0 = y;
                y1 = 4.0 * y;
            }
            up.push(total);
        }
        let mut counts = Vec::with_capacity(xs.len().saturating_sub(1));
        let mut tops = 0.0;
        for i in 0..xs.len() - 1 {
            // A sub-box far wider than the box is tall (a negative part reaching the provable
            // floor) starts from 256 samples on its top, not from the density of the others.
            let w = xs[i + 1] - xs[i];
            let top = self.track(c(xs[i + 1], h), c(xs[i], h), step.max(w / 256.0))?;
            tops += top;
            counts.push((up[i + 1] + top - up[i]) / PI);
        }
        let mut caps = 0.0;
        if cap > h && xs.len() >= 2 {
            let (x0, xn) = (xs[0], xs[xs.len() - 1]);
            let first = ((cap - h) / 64.0).max((xn - x0) / 256.0);
            let right = self.track(c(xn, h), c(xn, cap), first)?;
            let top = self.track(c(xn, cap), c(x0, cap), ((xn - x0) / 64.0).max(first))?;
            let left = self.track(c(x0, cap), c(x0, h), first)?;
            caps = (right + top + left - tops) / PI;
        }
        Ok((counts, caps))
    }
}

fn wrap(d: f64) -> f64 {
    let mut d = d % (2.0 * PI);
    if d > PI {
        d -= 2.0 * PI;
    } else if d < -PI {
        d += 2.0 * PI;
    }
    d
}
