//! The argument-principle count: winding numbers of `Δ(ω²)` on boxes of the complex `ω²`
//! plane, the phase tracked by adaptive bisection.

use super::PartSolver;
use crate::error::SolveError;
use mstmm_elements::Complex;
use std::f64::consts::PI;

/// How many times its first step an accepted step of the phase tracking may grow to where the
/// phase is smooth (see [`PartSolver::track`]).
const STEP_GROWTH: f64 = 16.0;

impl PartSolver {
    pub(super) fn phase(&mut self, z: Complex<f64>) -> Result<f64, SolveError> {
        if self.omega_plane {
            return self.phase_at(z);
        }
        if self.complex_evaluations >= self.deflation_budget {
            // Past the budget of a deflated count: no more evaluations (its result is NaN).
            self.deflation_exhausted = true;
            return Ok(0.0);
        }
        let d = self.det_complex(z);
        // With known roots divided out (`count_deflated`): the phase of `g = Δ/Π(z − λ_k)^m_k`.
        let known: f64 = self.deflation.iter().map(|&(l, m)| m * (z - l).arg()).sum();
        let p = d.phase.arg() - known;
        if p.is_finite() {
            Ok(p)
        } else {
            Err(SolveError::ContourUnresolved {
                part: self.index,
                at: z.re,
            })
        }
    }

    /// Phase change of `Δ` along the segment `z0 → z1`, sampled at most `step` apart where the
    /// phase moves and refined until every accepted step changes the phase by at most π/4 *and*
    /// its midpoint confirms it (both halves at most π/4 and adding up), which guards against a
    /// full turn hidden between two samples. Where the phase is smooth (an accepted step that
    /// needed no refinement, each half turning by less than π/32) the next step is twice as long, up
    /// to [`STEP_GROWTH`] × `step` and a quarter of the segment; a refined step halves it
    /// again. (A straight step subtends less than π from each zero of `Δ`, so a hidden full
    /// turn needs several zeros crowding one step, which the midpoint then shows.)
    pub(super) fn track(&mut self, z0: Complex<f64>, z1: Complex<f64>, step: f64) -> Result<f64, SolveError> {
        let len = (z1 - z0).norm();
        let n0 = ((len / step).ceil() as usize).clamp(4, 100_000);
        let first = 1.0 / n0 as f64;
        let longest = (STEP_GROWTH * first).min(0.25).max(first);
        let point = |t: f64| z0 + (z1 - z0) * t;
        let mut total = 0.0;
        let mut ta = 0.0;
        let mut dt = first;
        let mut pa = self.phase(point(0.0))?;
        while ta < 1.0 {
            // The last step reaches the end (no sliver shorter than a quarter step).
            let tb = if ta + 1.25 * dt >= 1.0 { 1.0 } else { ta + dt };
            let pb = self.phase(point(tb))?;
            let mut stack = vec![(ta, pa, tb, pb, 0u32)];
            let mut refined = false;
            let mut turned = 0.0_f64;
            while let Some((a, p_a, b, p_b, depth)) = stack.pop() {
                let d = wrap(p_b - p_a);
                let m = 0.5 * (a + b);
                let p_m = self.phase(point(m))?;
                let (d1, d2) = (wrap(p_m - p_a), wrap(p_b - p_m));
                if d.abs() <= PI / 4.0 && d1.abs() <= PI / 4.0 && d2.abs() <= PI / 4.0 && (d1 + d2 - d).abs() < 1e-9 {
                    total += d;
                    turned = turned.max(d1.abs()).max(d2.abs());
                    continue;
                }
                if depth >= 48 {
                    return Err(SolveError::ContourUnresolved {
                        part: self.index,
                        at: point(m).re,
                    });
                }
                refined = true;
                stack.push((m, p_m, b, p_b, depth + 1));
                stack.push((a, p_a, m, p_m, depth + 1));
            }
            dt = if refined {
                (0.5 * dt).max(first)
            } else if turned < PI / 32.0 {
                (2.0 * dt).min(longest)
            } else {
                dt
            };
            ta = tb;
            pa = pb;
        }
        Ok(total)
    }

    /// The zeros of `Δ(ω²)` in the union of the strip boxes and caps of a layout (see
    /// [`count_staircase`](Self::count_staircase)) that are not among `known` (roots with
    /// multiplicity, in or outside the region, closed under conjugation), counted at once on
    /// the union's outer boundary: `(1/π)·Δarg g` along its upper half, for
    /// `g(z) = Δ(z)/Π_k (z − λ_k)^{m_k}`. `g` has no zeros at the known roots and keeps
    /// `g(z̄) = conj g(z)`, so its winding is the number of zeros of `Δ` in the region less the
    /// known ones inside (docs/theory.md §9.4). Its phase is smooth where that of `Δ` turns by
    /// `π` across every root, so the outer boundary alone is tracked, and its steps soon grow
    /// to a quarter of a side: the interior sides and tops of the staircase are not needed
    /// where this is `0`. NaN where the tracking needs more than `256 + 32·(sub-boxes + 1)`
    /// evaluations (a phase far from smooth: the caller counts the staircase).
    pub(super) fn count_deflated(
        &mut self,
        xs: &[f64],
        tops: &[f64],
        known: &[(Complex<f64>, f64)],
    ) -> Result<f64, SolveError> {
        let n = xs.len().saturating_sub(1);
        if n == 0 {
            return Ok(0.0);
        }
        let tallest = tops.iter().copied().fold(0.0_f64, f64::max);
        let reach = xs.iter().map(|x| x.abs()).fold(0.0_f64, f64::max);
        self.design_for(Complex::new(reach, tallest).norm().sqrt());
        // The upper outer boundary, from `x_n` on the axis to `x_0` on the axis: up, then left
        // along the tops with the steps between sub-boxes of different heights merged.
        let c = |re: f64, im: f64| Complex::new(re, im);
        let mut path = vec![c(xs[n], 0.0), c(xs[n], tops[n - 1])];
        for i in (0..n).rev() {
            let h = tops[i];
            let next = if i > 0 { tops[i - 1] } else { 0.0 };
            if i == 0 || next != h {
                path.push(c(xs[i], h));
                path.push(c(xs[i], next));
            }
        }
        // The first steps as the staircase's (a 64th of a side, and no longer than a 16th of
        // the mean sub-box width), growing where the phase is smooth (see `track`): an unknown
        // zero turns the phase as fast as it does for the staircase.
        // Near the axis (below eight such steps) the sub-box density; above, a 64th of the
        // side, as the staircase's caps.
        let density = (xs[n] - xs[0]) / (16.0 * xs.len() as f64);
        let low = 8.0 * density;
        let mut pieces: Vec<(Complex<f64>, Complex<f64>, f64)> = Vec::new();
        for w in path.windows(2) {
            let (z0, z1) = (w[0], w[1]);
            let len = (z1 - z0).norm();
            if len == 0.0 {
                continue;
            }
            if z0.re == z1.re && z0.im.min(z1.im) < low && z0.im.max(z1.im) > low {
                // A side through the band near the axis: split where it leaves it.
                let m = c(z0.re, low);
                let (near, far) = if z0.im < z1.im {
                    ((z0, m), (m, z1))
                } else {
                    ((m, z1), (z0, m))
                };
                let far_len = (far.1 - far.0).norm();
                let parts = [(near.0, near.1, density), (far.0, far.1, far_len / 64.0)];
                let ordered = if z0.im < z1.im { parts } else { [parts[1], parts[0]] };
                pieces.extend(ordered);
            } else if z0.im.max(z1.im) <= low {
                pieces.push((z0, z1, (len / 64.0).min(density)));
            } else {
                pieces.push((z0, z1, len / 64.0));
            }
        }
        self.deflation = known.to_vec();
        // A few times what a smooth phase needs; past it, the phase of `Δ` is far from smooth
        // there (a model whose `Δ` has lost its precision): the staircase instead.
        self.deflation_budget = self.complex_evaluations + 256 + 32 * (n + 1);
        self.deflation_exhausted = false;
        let result = (|| {
            let mut total = 0.0;
            for &(z0, z1, step) in &pieces {
                total += self.track(z0, z1, step)?;
            }
            Ok(total / PI)
        })();
        self.deflation.clear();
        self.deflation_budget = usize::MAX;
        if self.deflation_exhausted {
            self.deflation_exhausted = false;
            return Ok(f64::NAN);
        }
        result
    }

    /// The number of zeros of `Δ` in a small square about the real root `r` (half-width a
    /// quarter of the distance in `λ` to the nearest other root of `members`, at most
    /// `10⁻³·λ`), by the deflated count with `r` divided out at its stated multiplicity:
    /// `None` where that count does not resolve (its phase too rough) or lies far from an
    /// integer.
    pub(super) fn zeros_about(
        &mut self,
        r: &super::Root,
        members: &[super::Root],
    ) -> Result<Option<usize>, SolveError> {
        let l = r.lambda.re;
        let gap = members
            .iter()
            .filter(|q| q.omega != r.omega)
            .map(|q| (q.lambda - r.lambda).norm())
            .fold(f64::INFINITY, f64::min);
        let d = (0.25 * gap).min(1e-3 * l.abs());
        if !(d > 0.0 && d.is_finite()) {
            return Ok(None);
        }
        let w = self.count_deflated(&[l - d, l + d], &[d], &[(r.lambda, r.multiplicity as f64)])?;
        let total = r.multiplicity as f64 + w;
        Ok(
            (w.is_finite() && (total - total.round()).abs() < 0.25 && total.round() >= 0.0)
                .then(|| total.round() as usize),
        )
    }

    /// The heights of the union of a layout's strip boxes and caps over each sub-box.
    pub(super) fn union_tops(strips: &[f64], caps: &[(usize, usize, f64)]) -> Vec<f64> {
        let mut tops: Vec<f64> = strips.to_vec();
        for &(a, b, h) in caps {
            for t in &mut tops[a..=b] {
                *t = t.max(h);
            }
        }
        tops
    }

    /// Where the zeros not among `known` lie, given their number `winding` in the union of the
    /// sub-boxes `xs` (full heights `tops`; see [`count_deflated`](Self::count_deflated)): the
    /// range of sub-boxes is halved, each left half counted (the right half holds the rest),
    /// down to single sub-boxes, whose strip `[−s_i, s_i]` is counted apart from the cap above
    /// it. Returns per sub-box the unknown zeros in its strip, the number in the caps and the
    /// largest distance of a winding from an integer; `None`
    /// where a winding is not within `0.25` of an integer or the halving has cost more than
    /// the staircase would (128 evaluations per sub-box): the caller then counts the staircase.
    pub(super) fn locate_deflated(
        &mut self,
        xs: &[f64],
        strips: &[f64],
        tops: &[f64],
        known: &[(Complex<f64>, f64)],
        winding: f64,
    ) -> Result<Option<(Vec<f64>, f64, f64)>, SolveError> {
        let n = xs.len() - 1;
        let mut extra = vec![0.0; n];
        let mut in_caps = 0.0;
        let mut rounding = (winding - winding.round()).abs();
        // No more than the staircase would cost (its sides and tops start from about 64
        // samples each): past that, the staircase.
        let budget = self.complex_evaluations + 128 * (n + 1);
        let mut stack = vec![(0usize, n, winding)];
        let near_integer = |w: f64| (w - w.round()).abs() < 0.25;
        while let Some((a, b, w)) = stack.pop() {
            if !near_integer(w) || self.complex_evaluations > budget {
                return Ok(None);
            }
            if w.round() == 0.0 {
                continue;
            }
            if b - a == 1 {
                let s = if strips[a] < tops[a] {
                    let s = self.count_deflated(&xs[a..=b], &strips[a..b], known)?;
                    if !near_integer(s) {
                        return Ok(None);
                    }
                    rounding = rounding.max((s - s.round()).abs());
                    s.round()
                } else {
                    w.round()
                };
                extra[a] = s;
                in_caps += w.round() - s;
                continue;
            }
            let m = (a + b) / 2;
            let left = self.count_deflated(&xs[a..=m], &tops[a..m], known)?;
            rounding = rounding.max((left - left.round()).abs());
            stack.push((m, b, w.round() - left.round()));
            stack.push((a, m, left));
        }
        Ok(Some((extra, in_caps, rounding)))
    }

    /// The zeros of `Δ(ω²)` in the box `[x_0, x_n] × [−h, h]` (breakpoints `xs`, ascending, in
    /// `ω²`) that are not among `known` (`(λ, multiplicity)`, in or outside the box, closed under
    /// conjugation), by the count the search runs first (`count_deflated`:
    /// the winding of `Δ/Π(z − λ_k)^{m_k}` on the box's upper half, docs/theory.md §9.4; the
    /// breakpoints set the sampling near the axis). An integer up to rounding: `0` where `known`
    /// holds every zero in the box; NaN where the phase needs more samples than the budget.
    pub fn count_unknown(&mut self, xs: &[f64], h: f64, known: &[(Complex<f64>, usize)]) -> Result<f64, SolveError> {
        let tops = vec![h; xs.len().saturating_sub(1)];
        let known: Vec<(Complex<f64>, f64)> = known.iter().map(|&(l, m)| (l, m as f64)).collect();
        self.count_deflated(xs, &tops, &known)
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
    pub(crate) fn count_boxes_near(&mut self, xs: &[f64], h: f64, near: &[f64]) -> Result<Vec<f64>, SolveError> {
        let strips = vec![h; xs.len().saturating_sub(1)];
        Ok(self.count_staircase(xs, &strips, &[], near)?.0)
    }

    /// The counts of the strip boxes `[x_i, x_{i+1}] × [−s_i, s_i]` (each of its own height
    /// `strips[i]`, the phase tracked as in [`count_boxes_near`](Self::count_boxes_near)) and
    /// the zeros in the caps above them, together: each cap `(a, b, c)` is the region over the
    /// strip boxes `a..=b` from their tops up to `c` (at least their tallest `s_i`), and its
    /// mirror image below. `(1/π)·Δarg` along an upper cap's boundary — up its right side, back
    /// along its top, down its left side, and along the strip boxes' tops and the steps between
    /// them — counts the zeros of both (the lower cap holds the conjugates). Caps of heights
    /// growing to the right make a staircase that follows a provable region whose height grows
    /// with `Re λ` (`bounds`): where the roots lie close together near `λ = 0` no side is taller
    /// than the region there needs.
    pub(super) fn count_staircase(
        &mut self,
        xs: &[f64],
        strips: &[f64],
        caps: &[(usize, usize, f64)],
        near: &[f64],
    ) -> Result<(Vec<f64>, f64), SolveError> {
        let n = xs.len().saturating_sub(1);
        if n == 0 {
            return Ok((Vec::new(), 0.0));
        }
        let tallest = caps
            .iter()
            .map(|c| c.2)
            .chain(strips.iter().copied())
            .fold(0.0_f64, f64::max);
        let reach = xs.iter().map(|x| x.abs()).fold(0.0_f64, f64::max);
        self.design_for(Complex::new(reach, tallest).norm().sqrt());
        let c = |re: f64, im: f64| Complex::new(re, im);
        let width = xs[n] - xs[0];
        // The heights each vertical side is needed to: its two strip boxes' and the caps it
        // bounds or steps under.
        let mut marks: Vec<Vec<f64>> = vec![Vec::new(); n + 1];
        for i in 0..n {
            marks[i].push(strips[i]);
            marks[i + 1].push(strips[i]);
        }
        for &(a, b, h) in caps {
            marks[a].push(h);
            marks[b + 1].push(h);
        }
        // The phase change up each side from the real axis to each of its marks.
        let mut up: Vec<Vec<(f64, f64)>> = Vec::with_capacity(n + 1);
        for (j, &x) in xs.iter().enumerate() {
            let mut ys = std::mem::take(&mut marks[j]);
            ys.sort_by(f64::total_cmp);
            ys.dedup();
            let first = ys[0];
            let local = if j < n { strips[j] } else { strips[n - 1] };
            let neighbour = if j > 0 { strips[j - 1] } else { local };
            let step = (0.5 * local.min(neighbour)).min(width / (16.0 * xs.len() as f64));
            let d = near.get(j).copied().unwrap_or(f64::INFINITY);
            let mut total = 0.0;
            if 2.0 * d >= first {
                // The vertical sides need no more than 64 first samples (the tracking refines
                // where the phase moves).
                total += self.track(c(x, 0.0), c(x, first), step.max(first / 64.0))?;
            } else {
                let (mut y0, mut y1) = (0.0, 0.5 * d);
                while y0 < first {
                    let y = y1.min(first);
                    total += self.track(c(x, y0), c(x, y), (y - y0) / 4.0)?;
                    y0 = y;
                    y1 = 4.0 * y;
                }
            }
            let mut at = vec![(first, total)];
            for w in ys.windows(2) {
                total += self.track(c(x, w[0]), c(x, w[1]), ((w[1] - w[0]) / 64.0).max(step))?;
                at.push((w[1], total));
            }
            up.push(at);
        }
        let up_to = |j: usize, y: f64| -> f64 {
            up[j]
                .iter()
                .find(|(h, _)| *h == y)
                .map(|p| p.1)
                .expect("every height a side is needed to is tracked")
        };
        let mut counts = Vec::with_capacity(n);
        let mut tops = Vec::with_capacity(n);
        for i in 0..n {
            // A sub-box far wider than it is tall (a negative part reaching the provable floor)
            // starts from 256 samples on its top, not from the density of the others.
            let w = xs[i + 1] - xs[i];
            let step = (0.5 * strips[i]).min(width / (16.0 * xs.len() as f64));
            let top = self.track(c(xs[i + 1], strips[i]), c(xs[i], strips[i]), step.max(w / 256.0))?;
            tops.push(top);
            counts.push((up_to(i + 1, strips[i]) + top - up_to(i, strips[i])) / PI);
        }
        let mut in_caps = 0.0;
        for &(a, b, h) in caps {
            let (x0, x1) = (xs[a], xs[b + 1]);
            let first = ((h - strips[b]) / 64.0).max((x1 - x0) / 256.0);
            let right = up_to(b + 1, h) - up_to(b + 1, strips[b]);
            let top = self.track(c(x1, h), c(x0, h), ((x1 - x0) / 64.0).max(first))?;
            let left = up_to(a, strips[a]) - up_to(a, h);
            // Along the strip tops left to right, with the steps between them.
            let mut bottom = 0.0;
            for i in a..=b {
                bottom -= tops[i];
                if i < b {
                    bottom += up_to(i + 1, strips[i + 1]) - up_to(i + 1, strips[i]);
                }
            }
            in_caps += (right + top + left + bottom) / PI;
        }
        Ok((counts, in_caps))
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

#[cfg(test)]
mod tests {
    use crate::part::Root;
    use crate::Solver;
    use mstmm_topology::{AnalysisOptions, Model};
    use std::f64::consts::PI;

    /// Two identical pinned–pinned beams (`L`, `EI`, `m̄`) joined at mid-span by a spring: the
    /// in-phase modes `ω_n = (nπ/L)²·√(EI/m̄)` leave the spring unstretched, and for even `n`
    /// the out-of-phase mode has a node at mid-span, so `ω_n` is an exact double root there;
    /// for odd `n` it is simple.
    #[test]
    fn the_count_about_a_root_gives_its_multiplicity_whatever_is_stated() {
        // A stiff spring (`K·L³/EI = 100`): the odd out-of-phase modes lie percents above the
        // in-phase ones, outside the boxes (at most `10⁻³·λ` wide).
        let (l, ei, m) = (1.3_f64, 250.0_f64, 0.7_f64);
        let k = 100.0 * ei / l.powi(3);
        let beam = |name: &str| {
            format!(
                r#"{{"name": "{name}", "start": "pinned", "end": "pinned",
                     "segments": [{{"length": {l:e}, "EI": {ei:e}, "mass_per_length": {m:e}}}]}}"#
            )
        };
        let json = format!(
            r#"{{"name": "two pinned beams", "beams": [{}, {}],
                 "springs": [{{"name": "k", "stiffness": {k:e},
                               "a": {{"beam": "a", "x": {h:e}}}, "b": {{"beam": "b", "x": {h:e}}}}}]}}"#,
            beam("a"),
            beam("b"),
            h = 0.5 * l
        );
        let model = Model::from_json(&json).expect("the model reads");
        let mut solver = Solver::new(model, &AnalysisOptions::default()).expect("the solver builds");
        let part = &mut solver.parts[0];
        let omega = |n: f64| (n * PI / l).powi(2) * (ei / m).sqrt();
        // Roots 1 (simple), 2 (double) and 3 (simple) of the in-phase family, and the
        // neighbours that bound the boxes.
        for (n, truth) in [(1.0, 1), (2.0, 2), (3.0, 1), (4.0, 2)] {
            let members: Vec<Root> = [n - 1.0, n + 1.0]
                .iter()
                .filter(|&&q| q > 0.0)
                .map(|&q| Root::real(omega(q), 1))
                .collect();
            for stated in 1..=4 {
                let r = Root::real(omega(n), stated);
                let zeros = part.zeros_about(&r, &members).expect("the count runs");
                assert_eq!(zeros, Some(truth), "n = {n}, stated multiplicity {stated}");
            }
        }
    }
}
