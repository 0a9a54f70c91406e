//! The root search of one connected part: scan, bracket and refine with Brent, then prove
//! completeness with an argument-principle count of the zeros of `Δ(ω²)` in a box around the
//! searched interval, refining wherever the count and the roots found disagree.

use crate::brent::{brent_min, brent_root};
use crate::det::{DetWorkspace, ScaledDet};
use crate::error::SolveError;
use mstmm_compiler::{CompiledPart, Evaluator, Stage};
use mstmm_elements::Complex;
use mstmm_topology::ComponentKind;
use nalgebra::DMatrix;
use std::f64::consts::PI;

/// Relative singular-value threshold for the null-space dimension of the equilibrated `Ū`.
pub const NULLITY_TOLERANCE: f64 = 1e-9;

/// A root of one part: `ω` with its multiplicity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// Angular frequency, rad/s.
    pub omega: f64,
    /// Multiplicity (null-space dimension; 1 for a simple root).
    pub multiplicity: usize,
    /// Whether this is the rigid-body root at `ω = 0`.
    pub rigid_body: bool,
}

/// The argument-principle check of one part.
#[derive(Debug, Clone, PartialEq)]
pub struct CompletenessCheck {
    /// 1-based part.
    pub part: usize,
    /// The box: `Re ω² ∈ [z_left, z_right]`, `0 ≤ |Im ω²| ≤ height`.
    pub z_left: f64,
    /// Right edge of the box in `ω²`.
    pub z_right: f64,
    /// Half height of the box.
    pub height: f64,
    /// Zeros of `Δ` counted in the box (rounded winding number).
    pub counted: i64,
    /// Roots found, with multiplicity, rigid-body roots included.
    pub found: usize,
    /// Largest distance of a sub-box winding number from an integer (a quality measure).
    pub worst_rounding: f64,
    /// Complex `Δ` evaluations spent on the count.
    pub evaluations: usize,
}

/// Search state of one part.
pub struct PartSolver {
    /// 1-based index of the part.
    pub index: usize,
    /// The compiled part.
    pub compiled: CompiledPart,
    real: Evaluator<f64>,
    complex: Evaluator<Complex<f64>>,
    det_real: DetWorkspace<f64>,
    det_complex: DetWorkspace<Complex<f64>>,
    /// Real `Δ` evaluations so far.
    pub real_evaluations: usize,
    /// Complex `Δ` evaluations so far.
    pub complex_evaluations: usize,
    /// A frequency scale of the part (rad/s): the first free-free frequency of its softest
    /// beam, used only to size the first scan.
    pub omega_scale: f64,
}

impl std::fmt::Debug for PartSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PartSolver")
            .field("index", &self.index)
            .finish_non_exhaustive()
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

impl PartSolver {
    /// Prepares the search of `compiled` (part `index`, 1-based).
    pub fn new(index: usize, compiled: CompiledPart) -> Self {
        let real = compiled.evaluator::<f64>();
        let complex = compiled.evaluator::<Complex<f64>>();
        let n = real.columns(Stage::Reduced);
        // Frequency scale: 22.37·sqrt(EI/(m L⁴)) of each piece's beam, smallest over beams.
        let mut scale = f64::INFINITY;
        let mut lengths: std::collections::BTreeMap<usize, (f64, f64, f64)> = Default::default();
        for c in &compiled.part.components {
            if let ComponentKind::Piece { beam, x1, segments, .. } = &c.kind {
                let e = lengths.entry(*beam).or_insert((0.0, f64::INFINITY, 0.0));
                e.0 = e.0.max(*x1);
                for s in segments {
                    e.1 = e.1.min(s.ei());
                    e.2 = e.2.max(s.mass_per_length());
                }
            }
        }
        for (_, (l, ei, m)) in lengths {
            if l > 0.0 && m > 0.0 {
                scale = scale.min(22.37 * (ei / (m * l.powi(4))).sqrt());
            }
        }
        if !scale.is_finite() {
            scale = 1.0;
        }
        Self {
            index,
            compiled,
            real,
            complex,
            det_real: DetWorkspace::new(n),
            det_complex: DetWorkspace::new(n),
            real_evaluations: 0,
            complex_evaluations: 0,
            omega_scale: scale,
        }
    }

    /// The scaled characteristic determinant at real `ω`.
    pub fn det(&mut self, omega: f64) -> ScaledDet<f64> {
        self.real_evaluations += 1;
        let u = self.real.evaluate(omega * omega, Stage::Reduced);
        self.det_real.scaled_det(u)
    }

    /// `Δ_scaled(ω) ∈ [−1, 1]`.
    pub fn f(&mut self, omega: f64) -> f64 {
        self.det(omega).value()
    }

    /// [`f`](Self::f), with an error where `Δ` is not a finite number (overflow of the
    /// transfer matrices far beyond the useful range).
    fn f_checked(&mut self, omega: f64) -> Result<f64, SolveError> {
        let v = self.f(omega);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(SolveError::NotFinite {
                part: self.index,
                omega,
            })
        }
    }

    /// The scaled determinant at complex `ω²`.
    pub fn det_complex(&mut self, z: Complex<f64>) -> ScaledDet<Complex<f64>> {
        self.complex_evaluations += 1;
        let u = self.complex.evaluate(z, Stage::Reduced);
        self.det_complex.scaled_det(u)
    }

    /// The reduced matrix `Ū_all` at real `ω` (a copy).
    pub fn reduced_matrix(&mut self, omega: f64) -> DMatrix<f64> {
        self.real.evaluate(omega * omega, Stage::Reduced).clone()
    }

    /// The real evaluator (for mode-shape recovery after an evaluation).
    pub fn evaluator(&mut self) -> &mut Evaluator<f64> {
        &mut self.real
    }

    /// Singular values (descending) of the equilibrated `Ū(ω)`.
    pub fn singular_values(&mut self, omega: f64) -> Vec<f64> {
        self.real_evaluations += 1;
        let u = self.real.evaluate(omega * omega, Stage::Reduced).clone();
        let eq = self.det_real.equilibrate(&u).clone();
        let mut s: Vec<f64> = eq.singular_values().iter().copied().collect();
        s.sort_by(|a, b| b.total_cmp(a));
        s
    }

    /// Null-space dimension of `Ū(ω)`: singular values below [`NULLITY_TOLERANCE`] × the largest.
    pub fn nullity(&mut self, omega: f64) -> usize {
        let s = self.singular_values(omega);
        let max = s.first().copied().unwrap_or(0.0);
        s.iter().filter(|&&v| v <= NULLITY_TOLERANCE * max).count()
    }

    fn phase(&mut self, z: Complex<f64>) -> Result<f64, SolveError> {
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
    fn track(&mut self, z0: Complex<f64>, z1: Complex<f64>, step: f64) -> Result<f64, SolveError> {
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
        let c = |re: f64, im: f64| Complex::new(re, im);
        let width = xs.last().copied().unwrap_or(0.0) - xs.first().copied().unwrap_or(0.0);
        let step = (0.5 * h).min(width / (16.0 * xs.len() as f64));
        let mut up = Vec::with_capacity(xs.len());
        for &x in xs {
            up.push(self.track(c(x, 0.0), c(x, h), step)?);
        }
        let mut counts = Vec::with_capacity(xs.len().saturating_sub(1));
        for i in 0..xs.len() - 1 {
            let top = self.track(c(xs[i + 1], h), c(xs[i], h), step)?;
            counts.push((up[i + 1] + top - up[i]) / PI);
        }
        Ok(counts)
    }

    /// Roots with a sign change of `Δ` on a uniform grid of `n` intervals over `[lo, hi]`
    /// (`lo > 0`), refined by Brent to a relative `1e-13`.
    fn scan(&mut self, lo: f64, hi: f64, n: usize, roots: &mut Vec<Root>) -> Result<(), SolveError> {
        let mut xa = lo;
        let mut fa = self.f_checked(xa)?;
        for i in 1..=n {
            let xb = lo + (hi - lo) * i as f64 / n as f64;
            let fb = self.f_checked(xb)?;
            if fa == 0.0 {
                push_root(
                    roots,
                    Root {
                        omega: xa,
                        multiplicity: 1,
                        rigid_body: false,
                    },
                );
            } else if fa.signum() != fb.signum() && fb != 0.0 {
                let tol = 1e-13 * xb;
                let (r, _) = brent_root(|w| self.f(w), xa, xb, fa, fb, tol)?;
                push_root(
                    roots,
                    Root {
                        omega: r,
                        multiplicity: 1,
                        rigid_body: false,
                    },
                );
            }
            xa = xb;
            fa = fb;
        }
        Ok(())
    }

    /// Searches local minima of `|Δ|` in `[lo, hi]` that are roots of even multiplicity
    /// (no sign change): a minimum is accepted when `Ū` is singular there (null space of
    /// dimension ≥ 1), with that dimension as multiplicity.
    fn even_roots(&mut self, lo: f64, hi: f64, n: usize, roots: &mut Vec<Root>) {
        let xs: Vec<f64> = (0..=n).map(|i| lo + (hi - lo) * i as f64 / n as f64).collect();
        let vals: Vec<f64> = xs.iter().map(|&x| self.det(x).log_abs).collect();
        for i in 1..n {
            if vals[i] <= vals[i - 1] && vals[i] <= vals[i + 1] {
                let (x, _, _) = brent_min(|w| self.det(w).log_abs, xs[i - 1], xs[i + 1], 1e-14 * xs[i + 1]);
                let m = self.nullity(x);
                if m >= 1 && !roots.iter().any(|r| (r.omega - x).abs() <= 1e-9 * x) {
                    push_root(
                        roots,
                        Root {
                            omega: x,
                            multiplicity: m,
                            rigid_body: false,
                        },
                    );
                }
            }
        }
    }

    /// The natural frequencies of this part in `[0, omega_max]`, or its lowest `n` (rigid-body
    /// roots included), with the argument-principle check.
    /// `omega_limit` bounds the search for [`Target::Lowest`](crate::Target::Lowest)
    /// (default `10⁸` × the part's frequency scale).
    pub fn solve(
        &mut self,
        target: crate::Target,
        omega_limit: Option<f64>,
    ) -> Result<(Vec<Root>, CompletenessCheck), SolveError> {
        let rigid = self.nullity(0.0);
        let mut roots: Vec<Root> = Vec::new();
        let base = 64;
        let limit = omega_limit.unwrap_or(1e8 * self.omega_scale);
        let (mut hi, wanted) = match target {
            crate::Target::UpTo(w) => (w, None),
            crate::Target::Lowest(n) => ((4.0 * self.omega_scale).min(limit), Some(n)),
        };
        let lo = hi / (4.0 * base as f64);
        // First scan; for Lowest(n) extend until n + 1 roots (rigid included) are known, or up
        // to the limit, which then becomes the right edge of the counting box.
        self.scan(lo, hi, base, &mut roots)?;
        let mut edge_at_limit = false;
        if let Some(n) = wanted {
            while rigid + total(&roots) < n + 1 {
                if hi >= limit {
                    if rigid + total(&roots) < n {
                        return Err(SolveError::TooFewRoots {
                            part: self.index,
                            found: rigid + total(&roots),
                            wanted: n,
                            omega_limit: limit,
                        });
                    }
                    edge_at_limit = true;
                    break;
                }
                let next = (2.0 * hi).min(limit);
                self.scan(hi, next, base, &mut roots)?;
                hi = next;
            }
        }
        let target = if edge_at_limit {
            crate::Target::UpTo(limit)
        } else {
            target
        };
        // Completeness loop.
        let mut refinement = 1usize;
        loop {
            roots.sort_by(|a, b| a.omega.total_cmp(&b.omega));
            let (z_right, included) = self.right_edge(target, rigid, &roots, hi);
            let inc: Vec<Root> = roots[..included].to_vec();
            let first = inc.first().map(|r| r.omega).or(roots.first().map(|r| r.omega));
            let z_left = -0.25 * first.map(|w| w * w).unwrap_or(z_right);
            let mut xs = vec![z_left];
            for w in inc.windows(2) {
                xs.push(0.5 * (w[0].omega * w[0].omega + w[1].omega * w[1].omega));
            }
            xs.push(z_right);
            let height = 0.1 * (z_right - z_left) / (inc.len() as f64 + 1.0);
            let before = self.complex_evaluations;
            let counts = self.count_boxes(&xs, height)?;
            let evaluations = self.complex_evaluations - before;
            let mut worst = 0.0_f64;
            let mut bad = Vec::new();
            for (i, c) in counts.iter().enumerate() {
                let expected = inc.get(i).map(|r| r.multiplicity).unwrap_or(0) + if i == 0 { rigid } else { 0 };
                worst = worst.max((c - c.round()).abs());
                if c.round() as i64 != expected as i64 {
                    bad.push((i, c.round() as i64, expected));
                }
            }
            let counted: i64 = counts.iter().map(|c| c.round() as i64).sum();
            let found = rigid + total(&inc);
            if bad.is_empty() && worst < 0.25 {
                let check = CompletenessCheck {
                    part: self.index,
                    z_left,
                    z_right,
                    height,
                    counted,
                    found,
                    worst_rounding: worst,
                    evaluations,
                };
                let mut out = Vec::new();
                if rigid > 0 {
                    out.push(Root {
                        omega: 0.0,
                        multiplicity: rigid,
                        rigid_body: true,
                    });
                }
                out.extend(inc);
                return Ok((out, check));
            }
            if refinement > 6 {
                let (i, c, _) = bad.first().copied().unwrap_or((0, counted, found));
                let lo_w = xs[i].max(0.0).sqrt();
                let hi_w = xs[i + 1].max(0.0).sqrt();
                let hint = if xs[i] < 0.0 && c > 0 {
                    " (a root may lie at ω² < 0: static instability under the axial forces?)".to_string()
                } else {
                    " (complex roots, or roots closer than the precision of Δ)".to_string()
                };
                return Err(SolveError::Incomplete {
                    part: self.index,
                    omega_lo: lo_w,
                    omega_hi: hi_w,
                    counted: c,
                    found: inc.get(i).map(|r| r.multiplicity).unwrap_or(0) + if i == 0 { rigid } else { 0 },
                    hint,
                });
            }
            // Refine every box whose count exceeds the roots found in it.
            for &(i, c, expected) in &bad {
                if c <= expected as i64 {
                    continue;
                }
                let a = xs[i].max(0.0).sqrt().max(1e-9 * hi);
                let b = xs[i + 1].max(0.0).sqrt();
                let n = 16 << refinement.min(6);
                self.scan(a, b, n, &mut roots)?;
                if refinement >= 2 {
                    self.even_roots(a, b, n, &mut roots);
                }
            }
            refinement += 1;
        }
    }

    /// The right edge of the counting box (in `ω²`) and how many of `roots` lie inside.
    fn right_edge(&mut self, target: crate::Target, rigid: usize, roots: &[Root], hi: f64) -> (f64, usize) {
        match target {
            crate::Target::UpTo(w) => {
                let mut edge = w;
                // Keep the edge away from a root.
                if roots.iter().any(|r| (r.omega - w).abs() <= 1e-6 * w) {
                    edge = w * (1.0 + 1e-5);
                }
                let inc = roots.iter().filter(|r| r.omega <= edge).count();
                (edge * edge, inc)
            }
            crate::Target::Lowest(n) => {
                let mut acc = rigid;
                let mut k = 0;
                while k < roots.len() && acc < n {
                    acc += roots[k].multiplicity;
                    k += 1;
                }
                let z = match (k.checked_sub(1).map(|i| roots[i].omega), roots.get(k).map(|r| r.omega)) {
                    (Some(a), Some(b)) => 0.5 * (a * a + b * b),
                    (None, Some(b)) => 0.25 * b * b,
                    (Some(a), None) => a * a * 1.01,
                    (None, None) => hi * hi,
                };
                (z, k)
            }
        }
    }
}

fn total(roots: &[Root]) -> usize {
    roots.iter().map(|r| r.multiplicity).sum()
}

fn push_root(roots: &mut Vec<Root>, r: Root) {
    if !roots
        .iter()
        .any(|x| (x.omega - r.omega).abs() <= 1e-10 * r.omega.abs().max(1e-300))
    {
        roots.push(r);
    }
}
