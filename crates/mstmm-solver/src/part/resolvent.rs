//! Close pairs resolved on the real axis from a projection of the resolvent (docs/theory.md
//! §9.4).
//!
//! Where two roots lie closer than about `10⁻⁷·λ` the sign of `Δ` cannot separate them: next
//! to the pair `Δ ≈ g·((λ − m)² − s²)`, and `g·s²` sinks below the rounding of `Δ`. The
//! linear system does not lose them: by backward stability the solution of `S(λ)·X = B`
//! (the stacked or reduced matrix `S`) is that of a matrix within `ε·‖S‖` of `S`, whose roots
//! lie within about `ε·λ` of the true ones. So the pair is taken from the `p × p` matrix
//! function
//!
//! `Y(λ) = (Cᵀ·S(λ)⁻¹·B)⁻¹`, with `det Y(λ) = ± det S(λ) / det M(λ)`,
//!
//! where `M = [[S, B], [Cᵀ, 0]]` is the bordered matrix (Schur complement): for `B` and `C`
//! that see the pair's left and right null vectors, `M` is regular across the pair and `Y` is
//! analytic there, with the pair among the zeros of its determinant, and its entries are
//! computed to full precision. `C` is the pair's near-null space (the dominant left singular
//! vectors of `S⁻¹·B₀` at the pair's centre) and `B` the matching combination of a fixed probe
//! `B₀`. The zeros of `det Y` are the eigenvalues of the pencil `Y(c) + δ·Y'(c)` (`Y'` by a
//! central difference), refined by Newton steps on the centre and a chord iteration per root.

use super::root::Root;
use super::PartSolver;
use nalgebra::DMatrix;

/// Columns of the probe `B₀` beyond the size of the cluster looked for (the singular values
/// of `S⁻¹·B₀` must show a gap after the cluster's).
const EXTRA_PROBES: usize = 2;

/// Smallest ratio of the cluster's smallest singular value of `S⁻¹·B₀` to the next one: the
/// near-null space is clear.
const NULL_GAP: f64 = 3.0;

/// Newton steps on the centre, and chord steps per root.
const STEPS: usize = 8;

/// A root resolved from the resolvent: `ω` and its error estimate (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Resolved {
    pub omega: f64,
    pub error: f64,
    /// The zeros of the pencil within `10⁻¹⁰·λ` of it.
    pub multiplicity: usize,
}

impl PartSolver {
    /// `S(ω)⁻¹·b` for the matrix whose determinant is `Δ` at `ω` (the stacked one where its
    /// growth asks for it, else the reduced one); one evaluation of `Δ`'s cost.
    fn resolvent_solve(&mut self, omega: f64, stacked: bool, b: &DMatrix<f64>) -> Option<DMatrix<f64>> {
        self.real_evaluations += 1;
        if stacked {
            self.stacked_solve(omega, b)
        } else {
            self.reduced_matrix(omega).lu().solve(b)
        }
    }

    /// The zeros of a cluster about `centre` in `[lo, hi]` (rad/s; the ends are typically
    /// roots found, and a root there is returned too, with the multiplicity its pencil shows),
    /// from the resolvent's projection (module documentation). The cluster's size is taken in
    /// `sizes` at the widest gap (at least [`NULL_GAP`]) of the singular values of `S⁻¹·B₀` at
    /// `centre`. Each zero returned has settled to `10⁻¹²·λ`, or where its chord reached the
    /// rounding of `Y` to `10⁻¹¹·λ`, on a real zero of the pencil (a zero that does not, or
    /// that settles outside the range, is left out). `None` where the near-null space shows no
    /// such gap, where the range straddles the switch between the reduced and the stacked
    /// matrix, or where `Y` or its pencil fails at the centre.
    pub(super) fn resolvent_roots(
        &mut self,
        lo: f64,
        hi: f64,
        centre: f64,
        sizes: std::ops::RangeInclusive<usize>,
    ) -> Option<Vec<Resolved>> {
        if !(0.0 < lo && lo < centre && centre < hi) || *sizes.start() == 0 {
            return None;
        }
        let max_size = *sizes.end();
        if max_size == 0 {
            return None;
        }
        let stacked = self.uses_stacked(lo);
        if stacked != self.uses_stacked(hi) {
            return None;
        }
        let k = max_size + EXTRA_PROBES;
        let NearNull {
            scales,
            probe,
            u,
            v_t,
            order,
            sigma,
        } = self.near_null(centre, stacked, k)?;
        let n = probe.nrows();
        if max_size >= probe.ncols() {
            return None;
        }
        // `Ŝ⁻¹·b = D_c⁻¹·S⁻¹·D_r⁻¹·b`.
        let scaled_solve = |this: &mut Self, omega: f64, b: &DMatrix<f64>| this.scaled_solve(&scales, omega, b);
        // The cluster's size: the widest gap in the singular values within `max_size`.
        let size = sizes
            .filter(|&j| sigma[j] > 0.0 && sigma[j - 1] >= NULL_GAP * sigma[j])
            .max_by(|&i, &j| (sigma[i - 1] / sigma[i]).total_cmp(&(sigma[j - 1] / sigma[j])))?;
        // C: the near-null space; B: the probe combination that maps onto it.
        let c = DMatrix::from_fn(n, size, |r, j| u[(r, order[j])]);
        let b = DMatrix::from_fn(n, size, |r, j| {
            (0..probe.ncols())
                .map(|q| probe[(r, q)] * v_t[(order[j], q)])
                .sum::<f64>()
        });
        let (l_lo, l_hi) = (lo * lo, hi * hi);
        // The iteration may leave the range by half its width (members of the cluster on its
        // ends, the roots found, are zeros too); what it returns lies inside.
        let margin = 0.5 * (l_hi - l_lo);
        let within = |l: f64| l > l_lo - margin && l < l_hi + margin && l > 0.0;
        // `Y` is smooth where `M` is regular, far from the cluster: the step of the central
        // difference a ten-thousandth of the range.
        let h = 1e-4 * 0.5 * (l_hi - l_lo);
        let y_exact = |this: &mut Self, l: f64| -> Option<DMatrix<f64>> {
            let w = l.max(0.0).sqrt();
            let g = c.transpose() * scaled_solve(this, w, &b)?;
            g.try_inverse()
        };
        // `Y` at `l`, or where `S` is singular in floating point there (a point that close to
        // a zero) at `l·(1 ± 10⁻¹²)`, with the point taken.
        let y_near = |this: &mut Self, l: f64| -> Option<(f64, DMatrix<f64>)> {
            [l, l * (1.0 + 1e-12), l * (1.0 - 1e-12)]
                .into_iter()
                .find_map(|p| y_exact(this, p).map(|y| (p, y)))
        };
        // Newton steps on the centre: the pencil's zeros, the centre moved to their mean, until
        // it lies within a twentieth of their spread (close enough for each chord to start in
        // its zero's basin). Only the real parts steer the centre and start the chords: away
        // from a double zero the linear model splits it into a complex pair (the chords, on
        // `Y` itself, check that the zero they settle on is real).
        let (mut l0, mut y0) = y_near(self, centre * centre)?;
        let mut last: Option<(f64, DMatrix<f64>, Vec<f64>)> = None;
        for step in 0..STEPS {
            let (Some(yp), Some(ym)) = (y_exact(self, l0 + h), y_exact(self, l0 - h)) else {
                break;
            };
            let slope = (yp - ym) / (2.0 * h);
            let Some(zeros) = pencil_eigenvalues(&y0, &slope).map(|z| z.iter().map(|v| v.re).collect::<Vec<f64>>())
            else {
                break;
            };
            let mean = zeros.iter().sum::<f64>() / size as f64;
            let spread = zeros.iter().map(|d| (d - mean).abs()).fold(0.0, f64::max);
            last = Some((l0, slope, zeros));
            if mean.abs() <= 0.05 * spread + 1e-13 * l0 || step + 1 == STEPS || !within(l0 + mean) {
                break;
            }
            let Some(next) = y_near(self, l0 + mean) else {
                break;
            };
            (l0, y0) = next;
        }
        let (l0, slope, zeros) = last?;
        // Each zero by chord steps with the centre's slope, from the centre's zeros in the
        // range (a start further outside it than a tenth of its width is a zero beyond it, a
        // neighbour the range excludes, and gets no chord). The pencil where a chord settles
        // shows the other zeros near it: those within `10⁻¹⁰·λ` make it a multiple zero (the
        // contour's rule). Where a chord settles on a zero already found (two starts on the
        // same member of a close pair), the pencil's other zeros there start chords of their
        // own, after the centre's (the other member is then the pencil's second zero).
        let chord = |this: &mut Self, start: f64| -> Option<(f64, f64, Vec<f64>)> {
            let mut l = start;
            let mut last = f64::INFINITY;
            let mut near: Vec<f64> = Vec::new();
            let mut real = false;
            for _ in 0..STEPS {
                if !within(l) {
                    return None;
                }
                let (p, y) = y_near(this, l)?;
                l = p;
                let z = pencil_eigenvalues(&y, &slope)?;
                let nearest = z.iter().copied().min_by(|p, q| p.re.abs().total_cmp(&q.re.abs()))?;
                let step = nearest.re;
                near = z.iter().map(|d| l + d.re).collect();
                // (Real where it settles: the zero a complex root's real part would show is not.)
                let scale = z.iter().map(|v| v.norm()).fold(0.0, f64::max);
                real = nearest.im.abs() <= 1e-6 * scale + 1e-12 * l;
                l += step;
                let stalled = last <= 1e-10 * l && step.abs() > 0.5 * last;
                if stalled {
                    last = last.max(step.abs());
                    return (real && last <= 1e-11 * l).then_some((l, last, near));
                }
                last = step.abs();
                if last <= 1e-13 * l {
                    break;
                }
            }
            (real && last <= 1e-12 * l).then_some((l, last, near))
        };
        let reach = 0.1 * (l_hi - l_lo);
        let mut starts: std::collections::VecDeque<f64> = zeros
            .iter()
            .map(|d| l0 + d)
            .filter(|&l| l > l_lo - reach && l < l_hi + reach)
            .collect();
        let wanted = starts.len();
        let mut settled: Vec<(f64, f64, usize)> = Vec::new();
        let mut chords = 0;
        while let Some(start) = starts.pop_front() {
            if chords >= 3 * size || settled.iter().map(|z| z.2).sum::<usize>() >= wanted {
                break;
            }
            if settled.iter().any(|z| (z.0 - start).abs() <= 1e-10 * z.0) {
                continue;
            }
            chords += 1;
            let Some((mut l, mut last, near)) = chord(self, start) else {
                continue;
            };
            if settled.iter().any(|z| (z.0 - l).abs() <= 1e-10 * l) {
                for &p in &near {
                    if within(p) && settled.iter().all(|z| (z.0 - p).abs() > 1e-10 * p) {
                        starts.push_back(p);
                    }
                }
                continue;
            }
            // A multiple zero at the mean of the pencil's zeros there, its error their spread.
            let members: Vec<f64> = near.iter().copied().filter(|&p| (p - l).abs() <= 1e-10 * l).collect();
            let multiplicity = members.len().max(1);
            if multiplicity > 1 {
                let mean = members.iter().sum::<f64>() / multiplicity as f64;
                let spread = members.iter().map(|p| (p - mean).abs()).fold(0.0, f64::max);
                last = last.max(spread).max((mean - l).abs());
                l = mean;
            }
            settled.push((l, last, multiplicity));
        }
        let mut out: Vec<Resolved> = Vec::with_capacity(size);
        for (l, last, multiplicity) in settled {
            // (The range's ends included: a root found there, of a multiplicity its sign change
            // did not show, is returned with the multiplicity its pencil shows.)
            if !(l >= l_lo * (1.0 - 1e-9) && l <= l_hi * (1.0 + 1e-9)) {
                continue;
            }
            let omega = l.sqrt();
            // The last correction bounds the error of a converging chord step (it is far
            // larger than the next one); never below the rounding of ω.
            let error = (last / (2.0 * omega)).max(4.0 * f64::EPSILON * omega);
            if multiplicity == 1 {
                self.resolved_errors.push((omega, error));
            }
            out.push(Resolved {
                omega,
                error,
                multiplicity,
            });
        }
        out.sort_by(|p, q| p.omega.total_cmp(&q.omega));
        Some(out)
    }
}

impl PartSolver {
    /// `half` narrowed (by fours, at most eight times) until `omega ± half` lie on one side of
    /// the switch between the reduced and the stacked matrix (a projection takes one matrix
    /// for the whole range); the caller checks that they do.
    fn one_regime(&self, omega: f64, mut half: f64) -> f64 {
        for _ in 0..8 {
            if self.uses_stacked(omega - half) == self.uses_stacked(omega + half) {
                break;
            }
            half *= 0.25;
        }
        half
    }

    /// The error of a multiple real root `omega` (rad/s) of multiplicity `multiplicity`, `gap`
    /// from the nearest other root, from the resolvent's projection about it: the zeros it
    /// finds within `10⁻⁹·ω` must number the multiplicity; the error is then the largest of
    /// their distances to `omega` plus their own errors (a cluster the pencil separates gives
    /// its spread). `None` where the projection does not confirm the multiplicity (the caller
    /// keeps the `Δ`-noise estimate, `√(spread/curvature)`, of a defective root).
    pub(super) fn multiple_root_error(&mut self, omega: f64, multiplicity: usize, gap: f64) -> Option<f64> {
        if multiplicity < 2 || !(gap > 0.0 && omega > 0.0) {
            return None;
        }
        let half = self.one_regime(omega, 0.5 * gap.min(omega));
        let found = self.resolvent_roots(
            omega - half,
            omega + half,
            omega + 1e-3 * half,
            multiplicity..=multiplicity,
        )?;
        let near: Vec<&Resolved> = found
            .iter()
            .filter(|f| (f.omega - omega).abs() <= 1e-9 * omega)
            .collect();
        if near.iter().map(|f| f.multiplicity).sum::<usize>() != multiplicity {
            return None;
        }
        Some(
            near.iter()
                .map(|f| (f.omega - omega).abs() + f.error)
                .fold(0.0, f64::max),
        )
    }
}

impl PartSolver {
    /// The clusters about the roots the scan found, from one look at the resolvent beside
    /// each (docs/theory.md §9.11): where two roots lie closer than the grid, or a root of
    /// identical substructures is multiple, the sign of `Δ` shows one of them at most, and the
    /// count would have to locate the rest sub-box by sub-box. Beside a root `q`, at
    /// `c = q + 10⁻⁶·h` (`h` the distance to the nearer neighbour), the singular values of
    /// `Ŝ(c)⁻¹·B₀` are about `1/|λ_j − c²|` for the zeros `λ_j` near `c²`: a cluster of `m`
    /// zeros within [`SCREEN_REACH`]` · h` of `q` shows `m` of them above the level of the
    /// neighbours ([`cluster_size`](Self::cluster_size)). Such a cluster is resolved by
    /// [`resolvent_roots`](Self::resolvent_roots), and its zeros (`q` among them: a copy within
    /// `10⁻⁷·q`, as many zeros as the singular values showed) are added to `roots`; `q` stays
    /// where its copy is simple (the scan's refinement, with its error estimate) and is
    /// replaced where the copy is multiple. One
    /// evaluation of `Δ`'s cost per root, a projection per cluster; the count still checks
    /// the result (a cluster this misses is left to it).
    pub(super) fn screen_clusters(&mut self, roots: &mut Vec<Root>) {
        let mut found: Vec<f64> = roots
            .iter()
            .filter(|r| r.lambda.im == 0.0 && r.omega > 0.0 && !r.rigid_body)
            .map(|r| r.omega)
            .collect();
        found.sort_by(f64::total_cmp);
        // (For the lowest `n`, the roots inside the counting box: `relevant_top`.)
        let top = self.relevant_top(roots).unwrap_or(f64::INFINITY);
        let screened: Vec<f64> = roots
            .iter()
            .filter(|r| r.lambda.im == 0.0 && r.omega > 0.0 && !r.rigid_body && r.multiplicity == 1 && r.is_stable())
            .map(|r| r.omega)
            .filter(|&q| q < top)
            .collect();
        for q in screened {
            let i = found.partition_point(|&p| p < q);
            let below = if i > 0 { q - found[i - 1] } else { 0.5 * q };
            let above = found.get(i + 1).map_or(below, |&p| p - q);
            let half = self.one_regime(q, below.min(above));
            let stacked = self.uses_stacked(q - half);
            if stacked != self.uses_stacked(q + half) || half.is_nan() || half <= 0.0 {
                continue;
            }
            let centre = q + 1e-6 * half;
            let Some(size) = self.cluster_size(centre, stacked) else {
                continue;
            };
            if size < 2 {
                continue;
            }
            let Some(zeros) = self.resolvent_roots(q - half, q + half, centre, size..=size) else {
                continue;
            };
            // The cluster: the zeros inside the range that are not the other roots found (the
            // nearer neighbour is at an end; `q` is among them, where its sign change placed it
            // less precisely than the projection).
            let cluster: Vec<Resolved> = zeros
                .into_iter()
                .filter(|z| (z.omega - q).abs() < (1.0 - 1e-6) * half)
                .filter(|z| found.iter().all(|&p| p == q || (z.omega - p).abs() > 1e-7 * p))
                .collect();
            if cluster.iter().map(|z| z.multiplicity).sum::<usize>() != size
                || !cluster.iter().any(|z| (z.omega - q).abs() <= 1e-7 * q)
            {
                continue;
            }
            // The zero nearest `q` is `q` itself: kept where it is simple (the scan refined it,
            // with its own error estimate), replaced where the projection shows it multiple.
            let own = (0..cluster.len())
                .min_by(|&a, &b| (cluster[a].omega - q).abs().total_cmp(&(cluster[b].omega - q).abs()))
                .filter(|&j| cluster[j].multiplicity == 1);
            if own.is_none() {
                roots.retain(|r| r.omega != q || r.lambda.im != 0.0);
            }
            for (j, z) in cluster.into_iter().enumerate() {
                if Some(j) == own {
                    continue;
                }
                roots.push(Root {
                    error: z.error,
                    ..Root::real(z.omega, z.multiplicity)
                });
            }
        }
    }

    /// The number `m` of zeros near the root beside `centre` (`centre = q + 10⁻⁶·h`,
    /// [`screen_clusters`](Self::screen_clusters)), from the singular values `σ` of
    /// `Ŝ(c)⁻¹·B₀`, largest (the root's own) first: where the `σ` above [`SCREEN_FLOOR`] of the
    /// largest end in a ratio of at least [`SCREEN_SHARP_GAP`] to the next, the number before
    /// that gap (the last such gap); else the number at least `10⁻⁶/SCREEN_REACH` of the
    /// largest (the zeros within [`SCREEN_REACH`] of `h`), with a gap of at least [`NULL_GAP`]
    /// to the next. The probe is widened (from [`SCREEN_PROBES`] columns, doubling) while all
    /// of it is above the floor. `None` where no such gap shows.
    fn cluster_size(&mut self, centre: f64, stacked: bool) -> Option<usize> {
        let mut k = SCREEN_PROBES;
        loop {
            let near = self.near_null(centre, stacked, k)?;
            let sigma = &near.sigma;
            if !(sigma[0] > 0.0 && sigma[0].is_finite()) {
                return None;
            }
            let strong = sigma
                .iter()
                .take_while(|&&v| v >= 1e-6 / SCREEN_REACH * sigma[0])
                .count();
            let weak = sigma.iter().take_while(|&&v| v >= SCREEN_FLOOR * sigma[0]).count();
            if weak == sigma.len() {
                if sigma.len() < k || sigma.len() >= near.probe.nrows() {
                    return None;
                }
                k *= 2;
                continue;
            }
            // A sharp gap below the neighbours' level: a cluster beyond the reach (its
            // members' singular values are not only larger, they stand apart).
            if let Some(j) = (2..=weak).rev().find(|&j| sigma[j - 1] >= SCREEN_SHARP_GAP * sigma[j]) {
                return Some(j);
            }
            return (sigma[strong] * NULL_GAP <= sigma[strong - 1]).then_some(strong);
        }
    }
}

/// How near a root found, as a part of the distance `h` to its nearer neighbour, the screen
/// looks for the other members of a cluster ([`PartSolver::screen_clusters`]).
const SCREEN_REACH: f64 = 1.0 / 30.0;

/// The level (of the largest singular value) above which [`PartSolver::cluster_size`] looks
/// for a sharp gap ([`SCREEN_SHARP_GAP`]): the singular values of zeros up to a third of `h`
/// from the root (the cores' boosters' double roots 0.3 rad/s beside a simple one at 82 rad/s
/// show at `4·10⁻⁶` and `8·10⁻⁶`, the neighbours a whole `h` away below `3·10⁻⁶`).
const SCREEN_FLOOR: f64 = 3e-6;

/// The ratio of consecutive singular values above [`SCREEN_FLOOR`] that marks the end of a
/// cluster in [`PartSolver::cluster_size`] (the neighbours' values fall by at most about 4
/// from one to the next; a cluster's last by 10 to 50 to the neighbours').
const SCREEN_SHARP_GAP: f64 = 8.0;

/// The probe's first width in [`PartSolver::cluster_size`].
const SCREEN_PROBES: usize = 6;

/// The equilibration `Ŝ = D_r·S·D_c` of `S` at a centre, kept for every `λ` of a projection.
struct Equilibration {
    stacked: bool,
    rows: Vec<f64>,
    cols: Vec<f64>,
}

/// The near-null space of `Ŝ` at a centre: the SVD `U·Σ·Vᵀ` of `Ŝ⁻¹·B₀` for the probe `B₀`,
/// the singular values in descending order (`order` indexes `U`'s columns and `Vᵀ`'s rows).
struct NearNull {
    scales: Equilibration,
    probe: DMatrix<f64>,
    u: DMatrix<f64>,
    v_t: DMatrix<f64>,
    order: Vec<usize>,
    sigma: Vec<f64>,
}

impl PartSolver {
    /// `Ŝ(ω)⁻¹·b = D_c⁻¹·S(ω)⁻¹·D_r⁻¹·b`.
    fn scaled_solve(&mut self, scales: &Equilibration, omega: f64, b: &DMatrix<f64>) -> Option<DMatrix<f64>> {
        let rhs = DMatrix::from_fn(b.nrows(), b.ncols(), |r, j| b[(r, j)] / scales.rows[r]);
        let x = self.resolvent_solve(omega, scales.stacked, &rhs)?;
        Some(DMatrix::from_fn(x.nrows(), x.ncols(), |r, j| {
            x[(r, j)] / scales.cols[r]
        }))
    }

    /// The equilibration of `S` at `centre` (rows, then columns, by their 2-norms: `Ŝ`'s
    /// resolvent shows the near-null space rather than the spread of the entries' sizes) and
    /// the SVD of `Ŝ⁻¹·B₀` for a probe of `k` columns (at most the size of `S`). `None` where
    /// `S` is singular at `centre` in floating point or the SVD fails.
    fn near_null(&mut self, centre: f64, stacked: bool, k: usize) -> Option<NearNull> {
        let (rows, cols) = if stacked {
            let n = self.stacked().size();
            equilibration(n, self.stacked_triplets(centre).iter().copied())
        } else {
            let u = self.reduced_matrix(centre);
            let n = u.nrows();
            equilibration(
                n,
                (0..n)
                    .flat_map(|c| (0..n).map(move |r| (r, c)))
                    .map(|(r, c)| (r, c, u[(r, c)])),
            )
        };
        let n = rows.len();
        let k = k.min(n);
        if k == 0 {
            return None;
        }
        let scales = Equilibration { stacked, rows, cols };
        let probe = probe(n, k);
        let z = self.scaled_solve(&scales, centre, &probe)?;
        let svd = z.svd(true, true);
        let (u, v_t) = (svd.u?, svd.v_t?);
        let mut order: Vec<usize> = (0..k).collect();
        order.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
        let sigma: Vec<f64> = order.iter().map(|&i| svd.singular_values[i]).collect();
        Some(NearNull {
            scales,
            probe,
            u,
            v_t,
            order,
            sigma,
        })
    }
}

/// The zeros `δ` of `det(Y₀ + δ·Y₁)` (the eigenvalues of `−Y₁⁻¹·Y₀`); `None` where `Y₁` is
/// singular, an entry is not finite or the Schur iteration does not converge.
fn pencil_eigenvalues(y0: &DMatrix<f64>, y1: &DMatrix<f64>) -> Option<Vec<nalgebra::Complex<f64>>> {
    let m = -(y1.clone().try_inverse()? * y0);
    if !m.iter().all(|v| v.is_finite()) {
        return None;
    }
    // Bounded: nalgebra's `complex_eigenvalues` iterates without limit (for seconds on a
    // pencil next to a root of multiplicity 15, whose `Y` is nearly singular).
    let n = m.nrows().max(1);
    let values = nalgebra::Schur::try_new(m, f64::EPSILON, 100 * n)?.complex_eigenvalues();
    Some(values.iter().copied().collect())
}

/// Row and column scale factors `1/‖·‖₂` of the `n × n` matrix of `entries` (rows first, then
/// the columns of the row-scaled matrix; `1` for a zero line).
fn equilibration(n: usize, entries: impl Iterator<Item = (usize, usize, f64)> + Clone) -> (Vec<f64>, Vec<f64>) {
    let mut rows = vec![0.0; n];
    for (r, _, v) in entries.clone() {
        rows[r] += v * v;
    }
    let rows: Vec<f64> = rows
        .into_iter()
        .map(|s| if s > 0.0 { 1.0 / s.sqrt() } else { 1.0 })
        .collect();
    let mut cols = vec![0.0; n];
    for (r, c, v) in entries {
        cols[c] += (v * rows[r]).powi(2);
    }
    let cols = cols
        .into_iter()
        .map(|s| if s > 0.0 { 1.0 / s.sqrt() } else { 1.0 })
        .collect();
    (rows, cols)
}

/// A fixed `n × k` probe of entries in `[−1, 1)` (xorshift64*: the same on every run).
fn probe(n: usize, k: usize) -> DMatrix<f64> {
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    DMatrix::from_fn(n, k, |_, _| {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        let r = state.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (r >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    })
}
