//! The roots of a sub-box from the contour-integral eigenvalues of the characteristic matrix
//! (module `contour`): first pass on the sub-box's circle, refinement of each group on a circle
//! of its own, multiplicities, Brent polish of simple real roots.

use super::{PartSolver, Root, STACKED_GROWTH};
use crate::brent::brent_root;
use crate::contour::{self, Ellipse};
use crate::det::ScaledDet;
use mstmm_compiler::Stage;
use mstmm_elements::Complex;
use nalgebra::DMatrix;

impl PartSolver {
    /// The roots in the box `Re λ ∈ (lo, hi)`, `|Im λ| ≤ height` from the contour-integral
    /// eigenvalues of the characteristic matrix (module `contour`) on the ellipse through `lo`
    /// and `hi` (a circle, or taller to reach `height`), `count` being the argument
    /// principle's count there and `rigid` the rigid-body roots at `λ = 0` among them (dropped
    /// from the result). Each group of close eigenvalues is refined on a small circle of its
    /// own; a group narrower than `10⁻¹⁰·|λ|` is one root of that multiplicity, and every member
    /// keeps as its error the change of the refinement. `None` where the contour failed or did
    /// not see the rigid-body roots.
    ///
    /// Where the sub-box's circle sees fewer than the count (a root just outside it spoils the
    /// quadrature), circles about each root `known` in the sub-box are tried instead (radius
    /// 0.4 of the distance to the nearest other root, `known` or `outside`, and to the edges):
    /// the missing copies of a multiple root, or the members of a cluster, lie next to the one
    /// the scan found.
    pub(super) fn contour_roots(
        &mut self,
        lo: f64,
        hi: f64,
        height: f64,
        count: usize,
        rigid: usize,
        known: &[Complex<f64>],
        outside: &[f64],
    ) -> Option<Vec<Root>> {
        let a = 0.5 * (hi - lo);
        let centre = 0.5 * (hi + lo);
        let inside = |v: Vec<Complex<f64>>| -> Vec<Complex<f64>> {
            v.into_iter()
                .filter(|z| z.re > lo && z.re < hi && z.im.abs() <= height)
                .collect()
        };
        // First the circle on [lo, hi] (the real roots; a flat ellipse converges slowly for
        // them), then, if it holds fewer than the count, the ellipse reaching `height`, then
        // circles about the known roots. A circle that fails (its moments without a clear
        // rank: a root just outside it spoils the quadrature) sees nothing; then the circles
        // about the known roots come before the tall ellipse (which resolves real roots far
        // less well than a circle).
        let circle = self.contour_eigenvalues(&Ellipse { centre, a, b: a }, count);
        let mut failed = circle.is_none();
        let mut vals = inside(circle.unwrap_or_default());
        let mut local_tried = false;
        if failed && !known.is_empty() {
            local_tried = true;
            let local = self.local_roots(lo, hi, count, known, outside)?;
            if local.len() + rigid >= count {
                vals = local;
                failed = false;
            }
        }
        if vals.len() < count && height > a {
            let tall = self.contour_eigenvalues(&Ellipse { centre, a, b: height }, count);
            failed = tall.is_none();
            vals = inside(tall.unwrap_or_default());
        }
        if !local_tried && vals.len() + rigid < count && !known.is_empty() {
            let local = self.local_roots(lo, hi, count, known, outside)?;
            if local.len() + rigid >= count {
                vals = local;
                failed = false;
            }
        }
        if failed {
            return None;
        }
        if rigid > 0 {
            vals.sort_by(|p, q| p.norm().total_cmp(&q.norm()));
            let at_zero = vals.iter().take_while(|v| v.norm() <= 1e-6 * a).count();
            if at_zero >= rigid {
                vals.drain(..rigid);
            } else if at_zero == 0 && vals.len() + rigid == count {
                // The moments show every root but the rigid-body ones, which the count holds at
                // λ = 0 (a divergence root next to them, far closer to 0 than the box is wide,
                // takes the numerical rank they would have): the values are the other roots.
            } else {
                return None;
            }
        }
        vals.sort_by(|p, q| p.re.total_cmp(&q.re));
        // Groups of values within 1e-4 of the ellipse's size of each other.
        let near = 1e-4 * a;
        let mut groups: Vec<Vec<Complex<f64>>> = Vec::new();
        for z in vals {
            match groups.last_mut() {
                Some(g) if g.iter().any(|w| (w - z).norm() <= near) => g.push(z),
                _ => groups.push(vec![z]),
            }
        }
        let centres: Vec<Complex<f64>> = groups
            .iter()
            .map(|g| g.iter().sum::<Complex<f64>>() / g.len() as f64)
            .collect();
        let mut out = Vec::new();
        for (gi, g) in groups.iter().enumerate() {
            let c = centres[gi];
            let spread = g.iter().map(|z| (z - c).norm()).fold(0.0, f64::max);
            // A circle about the group, well inside the box and away from the other groups.
            let others = centres
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != gi)
                .map(|(_, w)| (w - c).norm())
                .chain([c.re - lo, hi - c.re])
                .fold(f64::INFINITY, f64::min);
            let radius = (8.0 * spread).max(1e-6 * c.norm().max(a)).min(0.3 * others);
            let refined: Vec<Complex<f64>> = if c.im.abs() > 2.0 * radius {
                // Off the real axis (flutter): a circle about the group alone.
                self.contour_circle(c, radius.min(0.3 * c.im.abs()), g.len())
                    .unwrap_or_default()
            } else {
                let small = Ellipse {
                    centre: c.re,
                    a: radius,
                    b: radius.max(c.im.abs() + radius),
                };
                self.contour_eigenvalues(&small, g.len())
                    .map(|v| v.into_iter().filter(|z| small.contains(*z, 0.0)).collect())
                    .unwrap_or_default()
            };
            let (values, change) = if refined.len() == g.len() {
                // The change of each member, matched in order of real part.
                let mut r = refined.clone();
                r.sort_by(|p, q| p.re.total_cmp(&q.re).then(p.im.total_cmp(&q.im)));
                let mut f = g.clone();
                f.sort_by(|p, q| p.re.total_cmp(&q.re).then(p.im.total_cmp(&q.im)));
                let change = r.iter().zip(&f).map(|(p, q)| (p - q).norm()).fold(0.0, f64::max);
                (r, change)
            } else {
                // The refinement does not confirm the group: the first pass was not accurate
                // enough to trust here.
                return None;
            };
            // Real where the imaginary part is below what the refinement resolves.
            let snap = |z: Complex<f64>| {
                if z.im.abs() <= 10.0 * change + 1e-12 * z.norm() {
                    Complex::new(z.re, 0.0)
                } else {
                    z
                }
            };
            let values: Vec<Complex<f64>> = values.into_iter().map(snap).collect();
            let mean = values.iter().sum::<Complex<f64>>() / values.len() as f64;
            let width = values.iter().map(|z| (z - mean).norm()).fold(0.0, f64::max);
            let merge = width <= 1e-10 * mean.norm().max(1e-300);
            let members: Vec<(Complex<f64>, usize)> = if merge {
                vec![(mean, values.len())]
            } else {
                values.iter().map(|&z| (z, 1)).collect()
            };
            for (z, m) in members {
                // The error of ω = √λ (of |√λ| off the positive axis) from the change of λ.
                let dl = change.max(width);
                let w = z.norm().sqrt();
                let error = if w > 0.0 { dl / (2.0 * w) } else { dl.sqrt() };
                // A simple real root is polished by Brent on the sign change of Δ about it
                // (then its error is the noise estimate of the certified result).
                let polished = if m == 1 && z.im == 0.0 && z.re != 0.0 {
                    self.polish_real(z.re, dl.max(1e-12 * z.re.abs()))
                } else {
                    None
                };
                let r = match polished {
                    Some(l) => Root {
                        error: if l > 0.0 {
                            0.0
                        } else {
                            4.0 * f64::EPSILON * l.abs().sqrt()
                        },
                        ..Root::at_lambda(Complex::new(l, 0.0), 1)
                    },
                    None => Root {
                        error,
                        ..Root::at_lambda(z, m)
                    },
                };
                out.push(r);
            }
        }
        Some(out)
    }

    /// The contour eigenvalues on circles about each root `known` in the sub-box `(lo, hi)`
    /// (radius 0.4 of the distance to the nearest other root, `known` or `outside`, and to the
    /// edges); `None` where a circle fails.
    fn local_roots(
        &mut self,
        lo: f64,
        hi: f64,
        count: usize,
        known: &[Complex<f64>],
        outside: &[f64],
    ) -> Option<Vec<Complex<f64>>> {
        let mut local = Vec::new();
        for (i, &k) in known.iter().enumerate() {
            let near = known
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, q)| (q - k).norm())
                .chain(outside.iter().map(|&o| (o - k.re).abs()))
                .chain([k.re - lo, hi - k.re])
                .fold(f64::INFINITY, f64::min);
            let radius = 0.4 * near;
            if radius.is_nan() || radius <= 0.0 {
                return None;
            }
            let found = if k.im.abs() > 2.0 * radius {
                self.contour_circle(k, radius, count)?
            } else {
                let circle = Ellipse {
                    centre: k.re,
                    a: radius,
                    b: radius.max(k.im.abs() + radius),
                };
                self.contour_eigenvalues(&circle, count)?
                    .into_iter()
                    .filter(|z| circle.contains(*z, 0.0))
                    .collect()
            };
            local.extend(found);
        }
        Some(local)
    }

    /// A simple real root near `lambda` (within `8·delta`), refined by Brent on a sign change
    /// of `Δ` (the real `Δ(ω)` for `λ > 0`, the complex evaluator at real `λ` below); `None`
    /// without a sign change.
    pub(super) fn polish_real(&mut self, lambda: f64, delta: f64) -> Option<f64> {
        let positive = lambda > 0.0;
        let mut sample = |l: f64| -> ScaledDet<f64> {
            if positive {
                self.det(l.max(0.0).sqrt())
            } else {
                let d = self.det_complex(Complex::new(l, 0.0));
                ScaledDet {
                    phase: d.phase.re.signum(),
                    log_abs: d.log_abs,
                }
            }
        };
        // Brackets from 1e-11·|λ| up to 8·delta: the smallest with a sign change (a wide one
        // could hold a close neighbour, and no sign change).
        let mut d = 1e-11 * lambda.abs();
        while d <= 8.0 * delta {
            d *= 8.0;
            let (a, b) = if positive {
                ((lambda - d).max(0.25 * lambda), lambda + d)
            } else {
                (lambda - d, (lambda + d).min(0.25 * lambda))
            };
            let (da, db) = (sample(a), sample(b));
            if !(da.phase != db.phase && da.phase != 0.0 && db.phase != 0.0) {
                continue;
            }
            let reference = da.log_abs.max(db.log_abs);
            let value = |d: ScaledDet<f64>| d.relative_to(reference);
            let (fa, fb) = (value(da), value(db));
            let tol = 1e-14 * lambda.abs();
            return brent_root(|l| value(sample(l)), a, b, fa, fb, tol).ok().map(|r| r.0);
        }
        None
    }

    /// The contour-integral eigenvalues of the characteristic matrix inside `ellipse` (module
    /// `contour`): the condensed `Ū_all` where its growth on the ellipse is below
    /// [`STACKED_GROWTH`], the stacked matrix above; rows and columns scaled by factors fixed
    /// on the contour (from `|T|` at its centre), so the function stays analytic.
    pub(super) fn contour_eigenvalues(&mut self, ellipse: &Ellipse, expected: usize) -> Option<Vec<Complex<f64>>> {
        let reach = ellipse.centre.abs() + ellipse.a.max(ellipse.b);
        let centre = Complex::new(ellipse.centre, 0.0);
        let nodes = 96;
        self.with_contour_solver(reach, centre, |solve, n| {
            contour::eigenvalues_inside(solve, n, ellipse, expected, nodes)
        })
    }

    /// The contour-integral eigenvalues inside the circle `|z − centre| < radius` (any complex
    /// centre), with the matrix and scaling of [`contour_eigenvalues`](Self::contour_eigenvalues).
    pub(super) fn contour_circle(
        &mut self,
        centre: Complex<f64>,
        radius: f64,
        expected: usize,
    ) -> Option<Vec<Complex<f64>>> {
        let reach = centre.norm() + radius;
        self.with_contour_solver(reach, Complex::new(centre.re, 0.0), |solve, n| {
            contour::eigenvalues_in_circle(solve, n, centre, radius, expected, 64)
        })
    }

    /// Runs `f` with the solver `z, V ↦ T(z)⁻¹·V` of the characteristic matrix on a contour
    /// reaching `|z| ≤ reach` (its size `n` as the second argument): the condensed `Ū_all`
    /// where its growth there is below [`STACKED_GROWTH`], the stacked matrix above; rows and
    /// columns scaled by factors fixed on the contour (from `|T|` at `scale_at`), so the
    /// function stays analytic and the moments' rows (displacements and forces of beams of
    /// very different stiffness) are of one size. The condensed matrix is small and dense
    /// (nalgebra's LU); the stacked one goes to the sparse LU.
    pub(super) fn with_contour_solver<R>(
        &mut self,
        reach: f64,
        scale_at: Complex<f64>,
        f: impl FnOnce(&mut dyn FnMut(Complex<f64>, &DMatrix<f64>) -> Option<DMatrix<Complex<f64>>>, usize) -> Option<R>,
    ) -> Option<R> {
        let reach = reach.sqrt();
        let stacked = self.growth_at(reach) > STACKED_GROWTH;
        if stacked {
            self.design_for(reach);
            self.ensure_stacked_complex();
        }
        let n = if stacked {
            self.stacked_complex.size()
        } else {
            self.complex.columns(Stage::Reduced)
        };
        let (row_scale, col_scale) = if stacked {
            let t = self.stacked_complex.evaluate_triplets(scale_at);
            triplet_scales(n, t)
        } else {
            fixed_scales(self.complex.evaluate(scale_at, Stage::Reduced))
        };
        let mut scaled: Vec<(usize, usize, Complex<f64>)> = Vec::new();
        let mut solve = |z: Complex<f64>, v: &DMatrix<f64>| -> Option<DMatrix<Complex<f64>>> {
            self.complex_evaluations += 1;
            let rhs = v.map(|x| Complex::new(x, 0.0));
            let y = if stacked {
                scaled.clear();
                scaled.extend(
                    self.stacked_complex
                        .evaluate_triplets(z)
                        .iter()
                        .map(|&(i, j, v)| (i, j, v * (row_scale[i] * col_scale[j]))),
                );
                self.sparse_complex.solve(n, &scaled, &rhs)?
            } else {
                let t = self.complex.evaluate(z, Stage::Reduced);
                let t = DMatrix::from_fn(n, n, |i, j| t[(i, j)] * (row_scale[i] * col_scale[j]));
                t.lu().solve(&rhs)?
            };
            Some(DMatrix::from_fn(n, y.ncols(), |i, j| y[(i, j)] * col_scale[i]))
        };
        f(&mut solve, n)
    }
}

/// Row and column scale factors of `t` (each row divided by its 2-norm, then each column of the
/// result), fixed for all points of a contour.
fn fixed_scales(t: &DMatrix<Complex<f64>>) -> (Vec<f64>, Vec<f64>) {
    let (r, c) = t.shape();
    let rows: Vec<f64> = (0..r)
        .map(|i| {
            let n = (0..c).map(|j| t[(i, j)].norm_sqr()).sum::<f64>().sqrt();
            if n > 0.0 && n.is_finite() {
                1.0 / n
            } else {
                1.0
            }
        })
        .collect();
    let cols: Vec<f64> = (0..c)
        .map(|j| {
            let n = (0..r).map(|i| (t[(i, j)] * rows[i]).norm_sqr()).sum::<f64>().sqrt();
            if n > 0.0 && n.is_finite() {
                1.0 / n
            } else {
                1.0
            }
        })
        .collect();
    (rows, cols)
}

/// [`fixed_scales`] of the matrix given as `(row, column, value)` contributions.
fn triplet_scales(n: usize, t: &[(usize, usize, Complex<f64>)]) -> (Vec<f64>, Vec<f64>) {
    let mut a = DMatrix::<Complex<f64>>::zeros(n, n);
    for &(i, j, v) in t {
        a[(i, j)] += v;
    }
    fixed_scales(&a)
}
