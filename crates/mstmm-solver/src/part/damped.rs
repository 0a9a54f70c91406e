//! The roots of a damped part (dampers, loss factors) in the complex `ω` plane: the
//! characteristic function `Δ̃(ω) = Δ(ω)·Π K_s(ω)` (the reduced determinant times the dynamic
//! stiffness of each damped spring between two beams, which makes it entire: `Δ` is affine in
//! each flexibility `1/K_s`), roots refined by Muller's method from the undamped roots, and an
//! argument-principle count on the square `[0, W] × [−W, W]`, which holds every root with
//! `|ω| ≤ W` whatever the damping (no bound of the region is needed), refined by subdivision
//! wherever the count exceeds the roots found.
//!
//! The roots come in pairs `ω`, `−ω̄` (`Δ̃(−ω̄) = conj Δ̃(ω)`, docs/theory.md §10); only those
//! with `Re ω ≥ 0` are kept. For a part with viscous damping only, a box `[0, x₁] × [y₀, y₁]`
//! on the imaginary axis is counted through its mirror image: `(1/π)·Δarg` along its three
//! right sides counts each root off the axis twice and each root on it (overdamped, or the
//! rigid-body root `ω = 0`) once. With loss factors (`K·(1 + iη·sgn Re ω)`, not analytic across
//! the axis) the box is counted on its own, its left side on the axis with a notch around
//! `ω = 0`.

use super::{PartSolver, STACKED_GROWTH};
use crate::det::ScaledDet;
use crate::error::SolveError;
use mstmm_compiler::Stage;
use mstmm_elements::{Complex, PointElement};
use mstmm_topology::ComponentKind;
use std::f64::consts::PI;

/// A root of a damped part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedRoot {
    /// `ω` (rad/s), `Re ω ≥ 0`; `Im ω > 0` decays (`e^{iωt}`).
    pub omega: Complex<f64>,
    /// Multiplicity (from the count of a small box around it).
    pub multiplicity: usize,
    /// Whether this is the rigid-body root `ω = 0`.
    pub rigid_body: bool,
    /// Estimated error of `ω` (rad/s, modulus) from the rounding noise of `Δ̃` near the root.
    pub error: f64,
}

/// The completeness check of a damped part: the square `[0, W] × [im_low, im_high]` of the `ω`
/// plane counted (`im_low ≤ −W`, `im_high ≥ W`), which holds every root with `|ω| ≤ W`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DampedCheck {
    /// Right edge `W` of the box, rad/s: every root with `|ω| ≤ W` is in it.
    pub omega_right: f64,
    /// Lower edge of `Im ω`.
    pub im_low: f64,
    /// Upper edge of `Im ω`.
    pub im_high: f64,
}

/// A box of the `ω` plane.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cell {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

impl Cell {
    fn contains(&self, w: Complex<f64>) -> bool {
        w.re >= self.x0 && w.re < self.x1 && w.im > self.y0 && w.im < self.y1
    }
    fn diameter(&self) -> f64 {
        Complex::new(self.x1 - self.x0, self.y1 - self.y0).norm()
    }
    fn on_axis(&self) -> bool {
        self.x0 == 0.0
    }
}

/// Largest number of boxes counted in one damped search.
const MAX_CELLS: usize = 4000;

impl PartSolver {
    /// Whether the part has dampers or loss factors (its roots are found in the `ω` plane).
    pub fn is_damped(&self) -> bool {
        self.complex.is_damped()
    }

    /// Whether the part's damping is viscous only (no loss factor): `Δ̃(−ω̄) = conj Δ̃(ω)`
    /// holds as an identity of one analytic function.
    fn viscous_only(&self) -> bool {
        self.compiled.part.components.iter().all(|c| match &c.kind {
            ComponentKind::Spring { element, .. } => element.damping().loss_factor == 0.0,
            ComponentKind::Point {
                element: PointElement::DampedGroundSpring { damping, .. },
                ..
            } => damping.loss_factor == 0.0,
            _ => true,
        })
    }

    /// `Δ̃(ω)` at complex `ω`: the scaled determinant of `Ū_all(ω)` (of the stacked matrix above
    /// [`STACKED_GROWTH`](crate::STACKED_GROWTH)) times the dynamic stiffness of every damped
    /// spring between two beams.
    pub fn det_at(&mut self, omega: Complex<f64>) -> ScaledDet<Complex<f64>> {
        self.det_at_scaled(omega).0
    }

    /// [`det_at`](Self::det_at) and the `ln` of its equilibration's scale: `ln|Δ̃|` itself is
    /// `log_abs − scale` (analytic, where the scaled one is not: Muller's method needs it).
    fn det_at_scaled(&mut self, omega: Complex<f64>) -> (ScaledDet<Complex<f64>>, f64) {
        self.complex_evaluations += 1;
        let (mut d, scale) = if self.growth_at(omega.norm()) > STACKED_GROWTH {
            self.ensure_stacked_complex();
            let n = self.stacked_complex.size();
            let t = self.stacked_complex.evaluate_triplets_at(omega);
            self.sparse_complex.track_scale(true);
            let mut d = self.sparse_complex.scaled_det(n, t);
            d.phase *= Complex::new(self.stacked_sign, 0.0);
            (d, self.sparse_complex.log_scale())
        } else {
            let u = self.complex.evaluate_at(omega, Stage::Reduced);
            self.det_complex.track_scale(true);
            let d = self.det_complex.scaled_det(u);
            (d, self.det_complex.log_scale())
        };
        for element in &self.damped_springs {
            let k = element.dynamic_stiffness(omega);
            d.phase *= k / k.norm();
            d.log_abs += k.norm().ln();
        }
        (d, scale)
    }

    /// The roots of the damped part with `|ω| ≤ W` for [`Target::UpTo`](crate::Target::UpTo),
    /// or its lowest `n` by `|ω|` (the `rigid` rigid-body modes first), from the undamped
    /// roots `guesses` (`ω`, any branch). `zero_multiplicity` is that of the root `ω = 0` of
    /// `Δ̃`: `2·rigid − d`, `d` the rank of the dashpots' action on the rigid-body modes (each
    /// rigid-body mode a dashpot moves leaves `ω = 0` once and becomes an overdamped root).
    pub(crate) fn solve_damped(
        &mut self,
        target: crate::Target,
        rigid: usize,
        zero_multiplicity: usize,
        guesses: &[Complex<f64>],
        omega_limit: Option<f64>,
    ) -> Result<(Vec<DampedRoot>, DampedCheck), SolveError> {
        let scale = self.omega_scale.max(1e-300);
        let limit = omega_limit.unwrap_or(1e8 * scale);
        let mut roots: Vec<DampedRoot> = Vec::new();
        let viscous = self.viscous_only();
        let mut start: Vec<Complex<f64>> = guesses
            .iter()
            .map(|g| Complex::new(g.re.abs(), g.im))
            .filter(|g| g.norm() > 1e-12 * scale)
            .collect();
        // Roots with |ω| < ρ₀, far below the part's scale and its lowest undamped root, count
        // as the rigid-body root ω = 0.
        let lowest = start.iter().map(|g| g.norm()).fold(scale, f64::min);
        let rho0 = 1e-5 * lowest;
        start.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        self.damped_guesses = start.clone();
        let mut w = match target {
            crate::Target::UpTo(w) => w,
            crate::Target::Lowest(n) => {
                let k = n.saturating_sub(rigid).max(1);
                let at = start.get(k - 1).map_or(4.0 * scale, |g| g.norm());
                (1.25 * at).max(start.first().map_or(scale, |g| 1.1 * g.norm()))
            }
        };
        let mut polished = 0usize;
        let mut cells = 0usize;
        loop {
            if w > limit {
                let found = rigid + roots.iter().map(|r| r.multiplicity).sum::<usize>();
                return Err(SolveError::TooFewRoots {
                    part: self.index,
                    found,
                    wanted: match target {
                        crate::Target::Lowest(n) => n,
                        crate::Target::UpTo(_) => found,
                    },
                    omega_limit: limit,
                });
            }
            // The square [0, W] × [−W, W] holds every root with |ω| ≤ W: no bound of the
            // region is needed (docs/theory.md §10).
            self.design_for(std::f64::consts::SQRT_2 * w * 1.01);
            // Polish the guesses below the edge (once each).
            while polished < start.len() && start[polished].norm() <= 1.5 * w {
                let g = start[polished];
                polished += 1;
                if let Some(r) = self.muller(g) {
                    self.add_root(&mut roots, r, rho0);
                }
            }
            let m0 = if viscous { zero_multiplicity } else { 0 };
            let edge = self.edge_away(w, &roots);
            let top = Cell {
                x0: 0.0,
                x1: edge,
                y0: -edge * (1.0 + 1.3e-4),
                y1: edge * (1.0 + 1.1e-4),
            };
            self.resolve(top, &mut roots, viscous, m0, rho0, &mut cells)?;
            // Enough below the edge?
            let below: usize = roots
                .iter()
                .filter(|r| r.omega.norm() <= w)
                .map(|r| r.multiplicity)
                .sum();
            let done = match target {
                crate::Target::UpTo(_) => true,
                crate::Target::Lowest(n) => rigid + below >= n,
            };
            if done {
                roots.retain(|r| r.omega.norm() <= w);
                roots.sort_by(|a, b| {
                    a.omega
                        .norm()
                        .total_cmp(&b.omega.norm())
                        .then(a.omega.im.total_cmp(&b.omega.im))
                });
                for r in roots.iter_mut() {
                    r.error = self.damped_root_error(r.omega);
                }
                let mut out = Vec::new();
                if rigid > 0 {
                    out.push(DampedRoot {
                        omega: Complex::new(0.0, 0.0),
                        multiplicity: rigid,
                        rigid_body: true,
                        error: 0.0,
                    });
                }
                out.extend(roots);
                let check = DampedCheck {
                    omega_right: top.x1,
                    im_low: top.y0,
                    im_high: top.y1,
                };
                return Ok((out, check));
            }
            w *= 1.6;
        }
    }

    /// The points the count's sides keep their samples fine near: the roots found, the
    /// guesses and the origin.
    fn known_points(&self, roots: &[DampedRoot]) -> Vec<Complex<f64>> {
        let mut k: Vec<Complex<f64>> = roots.iter().map(|r| r.omega).collect();
        k.extend(self.damped_guesses.iter().copied());
        k.push(Complex::new(0.0, 0.0));
        k
    }

    /// `w`, moved a little where a root sits on an edge of the square `[0, w] × [−w, w]`.
    fn edge_away(&self, w: f64, roots: &[DampedRoot]) -> f64 {
        let mut e = w;
        while roots
            .iter()
            .any(|r| (r.omega.re - e).abs() <= 1e-6 * e || (r.omega.im.abs() - e).abs() <= 1e-6 * e)
        {
            e *= 1.0 + 1.7e-5;
        }
        e
    }

    fn add_root(&self, roots: &mut Vec<DampedRoot>, w: Complex<f64>, rho0: f64) -> bool {
        if w.norm() <= rho0 {
            return false;
        }
        let tol = 1e-8 * w.norm().max(self.omega_scale);
        if roots.iter().any(|r| (r.omega - w).norm() <= tol) {
            return false;
        }
        roots.push(DampedRoot {
            omega: w,
            multiplicity: 1,
            rigid_body: false,
            error: 0.0,
        });
        true
    }

    /// The zeros of `Δ̃` expected in `cell` from the roots known (weights of the mirror count
    /// on the axis; `m0` the multiplicity of `ω = 0` there).
    fn expected(&self, cell: Cell, roots: &[DampedRoot], viscous: bool, m0: usize, rho0: f64) -> usize {
        let mirror = cell.on_axis() && viscous;
        let mut e = 0;
        if mirror && cell.y0 < 0.0 && cell.y1 > 0.0 && cell.x1 > 0.0 {
            e += m0;
        }
        for r in roots {
            if !cell.contains(r.omega) {
                continue;
            }
            if cell.on_axis() && !viscous && r.omega.norm() < 2.0 * rho0 {
                continue;
            }
            e += r.multiplicity * if mirror && r.omega.re > 0.0 { 2 } else { 1 };
        }
        e
    }

    /// Counts every cell from `top` down until each agrees with the roots known, adding roots
    /// (Muller from the cell) and multiplicities where the count exceeds them.
    fn resolve(
        &mut self,
        top: Cell,
        roots: &mut Vec<DampedRoot>,
        viscous: bool,
        m0: usize,
        rho0: f64,
        cells: &mut usize,
    ) -> Result<(), SolveError> {
        let mut stack = vec![(top, None::<usize>, 0usize)];
        while let Some((cell, cached, tries)) = stack.pop() {
            *cells += 1;
            if *cells > MAX_CELLS {
                return Err(self.incomplete(cell, 0, 0, "the subdivision of the ω plane did not settle"));
            }
            let counted = match cached {
                Some(c) => c,
                None => {
                    let known = self.known_points(roots);
                    self.count_cell(cell, viscous, rho0, &known)?
                }
            };
            let expected = self.expected(cell, roots, viscous, m0, rho0);
            if counted == expected {
                continue;
            }
            if counted < expected {
                return Err(self.incomplete(
                    cell,
                    counted,
                    expected,
                    "the count is below the roots found: Δ̃ without precision here?",
                ));
            }
            // Multiplicities: a small box around each known root of the cell.
            let mut changed = false;
            let inside: Vec<usize> = (0..roots.len())
                .filter(|&k| cell.contains(roots[k].omega) && roots[k].multiplicity == 1)
                .collect();
            for k in inside {
                let w = roots[k].omega;
                let others = roots
                    .iter()
                    .filter(|r| r.omega != w)
                    .map(|r| (r.omega - w).norm())
                    .fold(f64::INFINITY, f64::min);
                let h = (1e-7 * w.norm()).min(0.25 * others).max(1e-300);
                if w.re - h <= 0.0 {
                    continue;
                }
                let small = Cell {
                    x0: w.re - h * 0.97,
                    x1: w.re + h * 1.03,
                    y0: w.im - h * 1.01,
                    y1: w.im + h * 0.99,
                };
                let known = self.known_points(roots);
                let c = self.count_cell(small, viscous, rho0, &known)?;
                if c > 1 {
                    roots[k].multiplicity = c;
                    changed = true;
                }
            }
            if changed {
                stack.push((cell, Some(counted), tries));
                continue;
            }
            // New roots: Muller from points of the cell.
            let probes = [(0.5, 0.5), (0.25, 0.25), (0.75, 0.75), (0.25, 0.75), (0.75, 0.25)];
            if tries < 2 {
                let mut added = false;
                for &(a, b) in &probes {
                    let z = Complex::new(cell.x0 + a * (cell.x1 - cell.x0), cell.y0 + b * (cell.y1 - cell.y0));
                    if let Some(r) = self.muller(z) {
                        if self.add_root(roots, r, rho0) && cell.contains(r) {
                            added = true;
                            break;
                        }
                    }
                }
                if added {
                    stack.push((cell, Some(counted), tries + 1));
                    continue;
                }
            }
            if cell.diameter() <= 1e-9 * Complex::new(cell.x1, cell.y1).norm().max(self.omega_scale) {
                return Err(self.incomplete(
                    cell,
                    counted,
                    expected,
                    "roots closer than the precision of Δ̃, or Δ̃ without precision there",
                ));
            }
            // Split in four, the lines off the known roots.
            let xm = self.split_line(cell.x0, cell.x1, roots.iter().map(|r| r.omega.re));
            let ym = self.split_line(cell.y0, cell.y1, roots.iter().map(|r| r.omega.im));
            for (x0, x1) in [(cell.x0, xm), (xm, cell.x1)] {
                for (y0, y1) in [(cell.y0, ym), (ym, cell.y1)] {
                    stack.push((Cell { x0, x1, y0, y1 }, None, 0));
                }
            }
        }
        Ok(())
    }

    /// A split point of `[a, b]` near its middle, away from the coordinates `of` of the roots.
    fn split_line(&self, a: f64, b: f64, of: impl Iterator<Item = f64> + Clone) -> f64 {
        let w = b - a;
        let mut m = a + 0.5 * w * (1.0 + 1.234e-3);
        for k in 0..20 {
            if of.clone().all(|c| (c - m).abs() > 1e-4 * w) {
                break;
            }
            m = a + w * (0.5 + 0.0371 * (k as f64 + 1.0) * if k % 2 == 0 { 1.0 } else { -1.0 });
        }
        m
    }

    fn incomplete(&self, cell: Cell, counted: usize, found: usize, why: &str) -> SolveError {
        SolveError::Incomplete {
            part: self.index,
            omega_lo: cell.x0,
            omega_hi: cell.x1,
            counted: counted as i64,
            found,
            hint: format!(
                " (damped part, Re ω ∈ [{:.6e}, {:.6e}], Im ω ∈ [{:.6e}, {:.6e}]: {why})",
                cell.x0, cell.x1, cell.y0, cell.y1
            ),
        }
    }

    /// The phase of `Δ̃(ω)`.
    pub(super) fn phase_at(&mut self, omega: Complex<f64>) -> Result<f64, SolveError> {
        let d = self.det_at(omega);
        let p = d.phase.arg();
        if p.is_finite() && d.log_abs.is_finite() {
            Ok(p)
        } else {
            Err(SolveError::ContourUnresolved {
                part: self.index,
                at: omega.re,
            })
        }
    }

    /// The zeros of `Δ̃` counted in `cell` (see the module doc for the mirror and the notch).
    fn count_cell(
        &mut self,
        cell: Cell,
        viscous: bool,
        rho0: f64,
        known: &[Complex<f64>],
    ) -> Result<usize, SolveError> {
        let c = |x: f64, y: f64| Complex::new(x, y);
        let (w, h) = (cell.x1 - cell.x0, cell.y1 - cell.y0);
        let step = 0.125 * w.min(h);
        self.omega_plane = true;
        let result = (|| {
            let mut path: Vec<Complex<f64>> = vec![
                c(cell.x0, cell.y0),
                c(cell.x1, cell.y0),
                c(cell.x1, cell.y1),
                c(cell.x0, cell.y1),
            ];
            let mirror = cell.on_axis() && viscous;
            if !mirror {
                if cell.on_axis() && cell.y0 < 0.0 && cell.y1 > 0.0 {
                    // Down the axis with a notch around ω = 0.
                    let r = rho0.min(0.25 * w).min(0.25 * h);
                    path.extend([c(0.0, r), c(r, r), c(r, -r), c(0.0, -r)]);
                }
                path.push(c(cell.x0, cell.y0));
            }
            let mut total = 0.0;
            for seg in path.windows(2) {
                total += self.track_near(seg[0], seg[1], step, known)?;
            }
            let n = if mirror { total / PI } else { total / (2.0 * PI) };
            if (n - n.round()).abs() > 0.2 || n.round() < 0.0 {
                return Err(SolveError::ContourUnresolved {
                    part: self.index,
                    at: cell.x1,
                });
            }
            Ok(n.round() as usize)
        })();
        self.omega_plane = false;
        result
    }

    /// The phase change of `Δ̃` along `z0 → z1` ([`track`](Self::track)), in pieces no longer
    /// than a quarter of their distance to the nearest of `known` (roots found, guesses, the
    /// origin): a side that passes a cluster of roots (overdamped roots near `ω = 0`) closer than
    /// its first step could hide whole turns between samples.
    fn track_near(
        &mut self,
        z0: Complex<f64>,
        z1: Complex<f64>,
        step: f64,
        known: &[Complex<f64>],
    ) -> Result<f64, SolveError> {
        let len = (z1 - z0).norm();
        if len == 0.0 {
            return Ok(0.0);
        }
        let dist = |z: Complex<f64>| known.iter().map(|k| (k - z).norm()).fold(f64::INFINITY, f64::min);
        let mut total = 0.0;
        let mut t = 0.0;
        while t < 1.0 {
            let z = z0 + (z1 - z0) * t;
            let piece = (0.25 * dist(z)).min(0.125 * len).max(len / 4096.0);
            let t1 = (t + piece / len).min(1.0);
            let t1 = if 1.0 - t1 < 0.25 * piece / len { 1.0 } else { t1 };
            let a = z0 + (z1 - z0) * t;
            let b = z0 + (z1 - z0) * t1;
            total += self.track(a, b, step.min(0.25 * (b - a).norm()))?;
            t = t1;
        }
        Ok(total)
    }

    /// `Δ̃` unscaled, as `(phase, ln|Δ̃|)`.
    fn value_at(&mut self, omega: Complex<f64>) -> Option<(Complex<f64>, f64)> {
        let (d, scale) = self.det_at_scaled(omega);
        if d.phase.norm().is_finite() && d.log_abs.is_finite() {
            Some((d.phase, d.log_abs - scale))
        } else if d.log_abs == f64::NEG_INFINITY {
            Some((Complex::new(0.0, 0.0), f64::NEG_INFINITY))
        } else {
            None
        }
    }

    /// A root of `Δ̃` by Muller's method from `z` (`None` if it does not converge).
    pub(crate) fn muller(&mut self, z: Complex<f64>) -> Option<Complex<f64>> {
        let h = 1e-3 * z.norm().max(self.omega_scale * 1e-3);
        let mut x = [z - h, z + h, z];
        let mut f = [self.value_at(x[0])?, self.value_at(x[1])?, self.value_at(x[2])?];
        for _ in 0..80 {
            if f[2].1 == f64::NEG_INFINITY {
                return Some(x[2]);
            }
            let reference = f.iter().map(|v| v.1).fold(f64::NEG_INFINITY, f64::max);
            let v: Vec<Complex<f64>> = f.iter().map(|(p, l)| p * (l - reference).exp()).collect();
            let q = (x[2] - x[1]) / (x[1] - x[0]);
            let a = q * v[2] - q * (q + 1.0) * v[1] + q * q * v[0];
            let b = (q * 2.0 + 1.0) * v[2] - (q + 1.0) * (q + 1.0) * v[1] + q * q * v[0];
            let cc = (q + 1.0) * v[2];
            let disc = (b * b - a * cc * 4.0).sqrt();
            let den = if (b + disc).norm() >= (b - disc).norm() {
                b + disc
            } else {
                b - disc
            };
            let step = if den.norm() > 0.0 {
                (x[2] - x[1]) * cc * 2.0 / den
            } else {
                (x[2] - x[1]) * 0.5
            };
            let next = x[2] - step;
            if !(next.re.is_finite() && next.im.is_finite()) {
                return None;
            }
            let next = Complex::new(next.re.abs(), next.im);
            let fnext = self.value_at(next)?;
            x = [x[1], x[2], next];
            f = [f[1], f[2], fnext];
            if step.norm() <= 1e-14 * next.norm() + 1e-300 {
                // On the axis within rounding: exactly on it.
                let snap = if next.re <= 1e-10 * next.norm() {
                    Complex::new(0.0, next.im)
                } else {
                    next
                };
                return Some(snap);
            }
            if next.norm() > 1e3 * z.norm().max(self.omega_scale) {
                return None;
            }
        }
        None
    }

    /// The error of a damped root: the rounding noise of `Δ̃` at it over its slope.
    fn damped_root_error(&mut self, w: Complex<f64>) -> f64 {
        let h = 1e-6 * w.norm();
        let (Some(f0), Some(f1), Some(f2)) = (self.value_at(w), self.value_at(w + h), self.value_at(w - h)) else {
            return f64::INFINITY;
        };
        let reference = f1.1.max(f2.1);
        let v = |p: (Complex<f64>, f64)| p.0 * (p.1 - reference).exp();
        let slope = (v(f1) - v(f2)).norm() / (2.0 * h);
        if slope == 0.0 {
            return f64::INFINITY;
        }
        (v(f0).norm() / slope).max(4.0 * f64::EPSILON * w.norm())
    }
}
