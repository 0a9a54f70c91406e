//! The scan of the positive axis: sign changes of `Δ(ω)` bracketed and refined by Brent, dips
//! of `|Δ|` zoomed into (close pairs, roots of even multiplicity); the count's search for the
//! pairs it stepped over (with the resolvent's projection, module `resolvent`).

use super::{push_root, uniform, PartSolver, Root};
use crate::brent::{brent_bracket, brent_min, brent_root};
use crate::det::ScaledDet;
use crate::error::SolveError;
use mstmm_elements::Complex;

/// Intervals of each nested grid of the count's pair search (see [`PartSolver::pair_search`]).
const DIP_GRID: usize = 16;

/// A scan's samples: grid points with their coarse `Δ`, ascending.
type Samples = Vec<(f64, ScaledDet<f64>)>;

/// The zooms of a scan's samples ([`PartSolver::dips`], [`PartSolver::flanked_pairs`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Zoom {
    /// Into a dip of `Δ` itself.
    Dip,
    /// Into a dip of `Δ` with the roots found nearby divided out.
    Flanked,
}

/// Most parabolic steps of a zoom into a dip (see [`PartSolver::zoom_dip`]).
const PARABOLA_STEPS: usize = 24;

/// Where a zoom into a dip ended ([`PartSolver::zoom_dip`]): its last three points span
/// `[a, b]`; `floor` is the smallest (deflated) `log|Δ|` it saw.
struct DipEnd {
    a: f64,
    b: f64,
    floor: f64,
}

/// Intervals each side of a sample whose roots found are divided out of `Δ` there (see
/// [`PartSolver::flanked_pairs`]).
const WINDOW: usize = 3;

/// Relative distance from every other root below which the roots a zoom of
/// [`PartSolver::flanked_pairs`] finds are not kept (ten times the tolerance at which a root
/// found again is taken for the same root).
const PAIR_APART: f64 = 1e-8;

/// How far (in `ln|Δ|`) the detrended value at a sample must lie below the higher of its
/// neighbours for [`PartSolver::trend_dips`] to look for a pair there.
const TREND_DIP: f64 = 1.0;

/// The largest relative error estimate with which a root refined in the narrow bracket beside
/// the coarse root is kept ([`PartSolver::narrowed_root`]; the booster's are below `10⁻¹³`).
const FAST_ESTIMATE: f64 = 1e-13;

impl PartSolver {
    /// Roots with a sign change of `Δ` between the points of `grid` (ascending, positive),
    /// refined by Brent to a relative `1e-13`; then zooms into the dips of `|Δ|` on that grid
    /// ([`dips`](Self::dips)) and into those of `Δ` with the roots found beside them divided
    /// out ([`flanked_pairs`](Self::flanked_pairs)), with the last samples of the scan it
    /// continues (where it starts at that scan's end) in front, so that a dip at the seam of the
    /// two grids is not lost. For the lowest `n`, the grid stops a tenth past the counting
    /// box's edge ([`scan_grid`](Self::scan_grid)), and only dips reaching below the edge are
    /// zoomed into; the point where it stopped is returned (`None`: the whole grid).
    pub(super) fn scan_on(&mut self, grid: &[f64], roots: &mut Vec<Root>) -> Result<Option<f64>, SolveError> {
        let (samples, scales) = self.scan_grid(grid, roots, true)?;
        // Where the scan stopped short of the grid's end (past the box of the lowest `n`).
        let stopped = samples.last().map(|s| s.0).filter(|_| samples.len() < grid.len());
        // The last samples of the scan this one continues (it starts where that one ended), so
        // that a dip at the seam is seen; each with its equilibration's scale.
        let mut joined: Vec<(f64, ScaledDet<f64>, f64)> = Vec::new();
        if let (Some(&(end, _, _)), Some(&(start, _))) = (self.scan_tail.last(), samples.first()) {
            if end == start {
                joined.extend_from_slice(&self.scan_tail[..self.scan_tail.len() - 1]);
            }
        }
        let from = joined.len().max(1);
        joined.extend(samples.iter().zip(&scales).map(|(&(x, d), &s)| (x, d, s)));
        self.scan_tail = joined[joined.len().saturating_sub(WINDOW + 1)..].to_vec();
        // For the lowest `n`, the samples up to the first above the counting box's edge as
        // the roots found place it (`relevant_top`), and its right neighbour: a dip whose
        // bracket lies above the edge holds none of the lowest `n` and nothing of the box.
        let end = self.relevant_top(roots).map_or(joined.len(), |top| {
            joined.iter().position(|s| s.0 > top).map_or(joined.len(), |i| i + 1)
        });
        let joined = &joined[..end];
        if end > from {
            // The dips of two readings of the same `Δ`: scaled (the equilibrated matrix's
            // determinant) and unscaled (`det Ū_all` itself, the same for any sub-pieces). They
            // differ by a smooth positive factor, so a close pair or a cluster is a dip of both
            // where the grid is fine enough; but where `|Δ|` trends steeply between samples the
            // dip of a cluster is a smooth minimum displaced off it (a triple root beside a
            // simple one 2 rad/s apart on a grid of 11 rad/s, under a trend of e^0.5 per rad/s,
            // has its minimum 8 rad/s away), and the trends of the two differ (docs/theory.md
            // §9.3). Each reading zooms with its own values; the unscaled one only about the
            // samples the scaled one did not zoom about (`first_zoom_at`).
            self.zoomed.clear();
            let scaled: Vec<(f64, ScaledDet<f64>)> = joined.iter().map(|&(x, d, _)| (x, d)).collect();
            self.dips(&scaled, from, roots)?;
            self.trend_dips(&scaled, from, roots);
            self.flanked_pairs(&scaled, from, roots)?;
            let unscaled: Vec<(f64, ScaledDet<f64>)> = joined
                .iter()
                .map(|&(x, d, s)| {
                    (
                        x,
                        ScaledDet {
                            phase: d.phase,
                            log_abs: d.log_abs - s,
                        },
                    )
                })
                .collect();
            self.unscaled = true;
            let second = self.dips(&unscaled, from, roots).and_then(|()| {
                self.trend_dips(&unscaled, from, roots);
                self.flanked_pairs(&unscaled, from, roots)
            });
            self.unscaled = false;
            second?;
        }
        Ok(stopped)
    }

    /// Whether a zoom of `kind` about the sample at `x` is the first of this scan's samples
    /// (`scan_on`): the scaled reading records its zooms, the unscaled one takes only those
    /// about other samples (a second zoom from the same three samples lands where the first
    /// did, at the same dip or the same smooth minimum).
    fn first_zoom_at(&mut self, x: f64, kind: Zoom) -> bool {
        if self.unscaled {
            !self.zoomed.contains(&(x, kind))
        } else {
            self.zoomed.push((x, kind));
            true
        }
    }

    /// Close pairs beside a root that the scan found: where roots found by their sign change
    /// lie within [`WINDOW`] intervals of a sample `x_i` (neighbours `x_{i−1} < x_i < x_{i+1}`),
    /// `Δ` with those roots divided out (`log|Δ| − Σ log|ω² − ω_k²|`, its sign times `Π sgn(ω² − ω_k²)`) is
    /// examined for a dip at `x_i` (below both neighbours, one sign): two roots closer than
    /// the grid next to a third make `|Δ|` fall monotonically into the third's sign change, so
    /// [`dips`](Self::dips) does not see them (the booster's modes 40 and 41 at 433.7 and
    /// 434.0 rad/s beside 437.5 rad/s on a grid of 4 rad/s). A dip is zoomed into with the
    /// same roots divided out ([`zoom_dip`](Self::zoom_dip)) until new roots appear there, the
    /// bracket is `10⁻¹⁰·ω` wide, or a shallow floor (within `e^15` of the dip's sides) stops
    /// falling (their distance to the pair is what hides it: hence the window). A zoom that
    /// ends on a deep floor (`e^15` below the dip's sides) with no sign change is a root of
    /// even multiplicity beside the roots divided out: the resolvent's projection about the
    /// floor ([`resolvent_roots`](Self::resolvent_roots), a cluster of two to four) gives it.
    /// Only samples from `from` on are centres (the earlier ones, the seam with the previous
    /// scan, were examined with it). (What it misses, the count finds.)
    pub(super) fn flanked_pairs(
        &mut self,
        samples: &[(f64, ScaledDet<f64>)],
        from: usize,
        roots: &mut Vec<Root>,
    ) -> Result<(), SolveError> {
        if samples.len() < 3 {
            return Ok(());
        }
        let sign_roots: Vec<f64> = roots
            .iter()
            .filter(|r| r.multiplicity % 2 == 1 && r.lambda.im == 0.0 && r.omega > 0.0)
            .map(|r| r.omega)
            .collect();
        for i in from.max(1)..samples.len() - 1 {
            let ((x0, d0), (x1, d1), (x2, d2)) = (samples[i - 1], samples[i], samples[i + 1]);
            if [d0, d1, d2].iter().any(|d| d.log_abs == f64::NEG_INFINITY) {
                continue;
            }
            let (wa, wb) = (
                samples[i.saturating_sub(WINDOW)].0,
                samples[(i + WINDOW).min(samples.len() - 1)].0,
            );
            let known: Vec<f64> = sign_roots.iter().copied().filter(|&k| k > wa && k < wb).collect();
            if known.is_empty() {
                continue;
            }
            let (v0, p0) = deflated(x0, &d0, &known);
            let (v1, p1) = deflated(x1, &d1, &known);
            let (v2, p2) = deflated(x2, &d2, &known);
            if !(v1 < v0 && v1 < v2) || p0 != p1 || p1 != p2 || !v1.is_finite() {
                continue;
            }
            // A root divided out whose null space (of the condensed matrix, where its growth
            // allows) is larger than one is a repeated root, not a neighbour of a pair: its
            // multiplicity is the count's guess to make.
            if known.iter().any(|&r| self.condensed_nullity(r).is_some_and(|m| m > 1)) {
                continue;
            }
            if !self.first_zoom_at(x1, Zoom::Flanked) {
                continue;
            }
            let before = roots.len();
            let end = self.zoom_dip([(x0, d0), (x1, d1), (x2, d2)], &known, v0.min(v2), roots)?;
            // A deep floor without a sign change: a root of even multiplicity beside the roots
            // divided out (a double root of identical boosters 3 rad/s beside a simple one),
            // from the resolvent's projection as in `dips`.
            if roots.len() == before && end.floor <= v0.min(v2) - 15.0 {
                self.resolve_dip(x0, x2, &end, &known, roots);
                continue;
            }
            // Kept only as a pair apart from every other root by `PAIR_APART` (members of a
            // tighter cluster come within the tolerance at which a root found again is the
            // same root, and would be lost: the count and its multiplicity guess take them).
            let apart = |w: f64, v: f64| (w - v).abs() > PAIR_APART * w.abs().max(v.abs());
            let pair_ok = roots.len() == before + 2
                && roots[before..].iter().enumerate().all(|(j, r)| {
                    roots
                        .iter()
                        .enumerate()
                        .all(|(k, q)| k == before + j || apart(r.omega, q.omega))
                });
            if !pair_ok {
                roots.truncate(before);
            }
        }
        Ok(())
    }

    /// Zooms into a dip of `Δ` with the roots `known` divided out (`log|Δ| − Σ log|ω² − ω_k²|`,
    /// its sign times `Π sgn(ω² − ω_k²)`; nothing divided out where `known` is empty) at the
    /// middle of three ascending samples `start` of one sign, the middle one the smallest in
    /// modulus, by successive parabolic interpolation of the signed value: next to a close
    /// pair `Δ ≈ g(ω)·((ω − m)² − s²)` with `g` smooth, so the vertex of the parabola through
    /// the three points of smallest modulus lands ever nearer `m` (superlinearly: its error is
    /// the cubic term's, about the product of the points' distances to `m` over the scale of
    /// `g`), and where it lands within `s` of `m` the sign differs: both roots are then refined
    /// ([`refine_interval`](Self::refine_interval)). The vertex is kept inside the bracket of
    /// the minimum (the best point's neighbours); where that has not halved in three steps,
    /// the step bisects its wider side. Ends at a sign change; where the bracket is `10⁻¹⁰·ω`
    /// wide; where, narrowed to an eighth of the start's, it holds a root of `known`; after
    /// [`PARABOLA_STEPS`]; or where the floor (the smallest `log|·|` seen) has fallen by less
    /// than `ln 2` on two eight-fold narrowings of the bracket in a row while it lies within
    /// `e^15` of `sides` (a smooth minimum; a deep one, at the noise of `Δ` next to a pair not
    /// yet separated or at a root of even multiplicity, goes on). Each step costs one
    /// evaluation of the coarse `Δ` (a grid of sixteen intervals per eight-fold narrowing
    /// costs sixteen).
    fn zoom_dip(
        &mut self,
        start: [(f64, ScaledDet<f64>); 3],
        known: &[f64],
        sides: f64,
        roots: &mut Vec<Root>,
    ) -> Result<DipEnd, SolveError> {
        let deflated = |w: f64, d: &ScaledDet<f64>| deflated(w, d, known);
        // Every point evaluated: (ω, Δ, deflated log, deflated sign), ascending in ω.
        let mut pts: Vec<(f64, ScaledDet<f64>, f64, f64)> = start
            .iter()
            .map(|(w, d)| {
                let (v, sg) = deflated(*w, d);
                (*w, *d, v, sg)
            })
            .collect();
        let mut floor = pts[1].2;
        // The narrowing in levels of eight: the bracket's width and the floor where the level
        // began.
        let (mut level_width, mut level_floor) = (pts[2].0 - pts[0].0, floor);
        let mut was_stalled = false;
        let mut improved = true;
        let mut widths: Vec<f64> = Vec::new();
        let mut bracket = (pts[0].0, pts[2].0);
        for _ in 0..PARABOLA_STEPS {
            // The best point and its neighbours: the bracket of the minimum.
            let k = (1..pts.len() - 1)
                .min_by(|&p, &q| pts[p].2.total_cmp(&pts[q].2))
                .unwrap_or(1);
            let (lo, best, hi) = (pts[k - 1], pts[k], pts[k + 1]);
            bracket = (lo.0, hi.0);
            let width = hi.0 - lo.0;
            // (A root divided out inside the bracket once it is an eighth of the start's: the
            // minimum closing in on that root, whose multiplicity is then higher than its one
            // sign change shows — identical boosters — and the count takes it.)
            let closing = width <= 0.125 * (start[2].0 - start[0].0) && known.iter().any(|&r| r >= lo.0 && r <= hi.0);
            if width <= 1e-10 * hi.0 || closing {
                break;
            }
            // The three points of smallest modulus (the most local model; the bracket's ends
            // can stay far while the minimum is approached from one side).
            let mut order: Vec<usize> = (0..pts.len()).collect();
            order.sort_by(|&p, &q| pts[p].2.total_cmp(&pts[q].2));
            let (p0, p1, p2) = (pts[order[0]], pts[order[1]], pts[order[2]]);
            let reference = p0.2.max(p1.2).max(p2.2);
            let f = |p: &(f64, ScaledDet<f64>, f64, f64)| p.3 * (p.2 - reference).exp();
            let (x0, x1, x2) = (p1.0, p0.0, p2.0);
            let (f0, f1, f2) = (f(&p1), f(&p0), f(&p2));
            let num = (x1 - x0).powi(2) * (f1 - f2) - (x1 - x2).powi(2) * (f1 - f0);
            let den = (x1 - x0) * (f1 - f2) - (x1 - x2) * (f1 - f0);
            let mut m = x1 - 0.5 * num / den;
            // Safeguards: inside the bracket, away from its points, and the bracket halving at
            // least every third step (else the middle of its wider side).
            let slow = widths.len() >= 3 && width > 0.5 * widths[widths.len() - 3] && !improved;
            if slow || !(m.is_finite() && m > lo.0 && m < hi.0) {
                m = if best.0 - lo.0 > hi.0 - best.0 {
                    0.5 * (lo.0 + best.0)
                } else {
                    0.5 * (best.0 + hi.0)
                };
            }
            widths.push(width);
            // (Distinct from the best point by a millionth of its distance to the nearest of
            // the three: the bracket's far end can be many times further.)
            let near = (p1.0 - best.0).abs().min((p2.0 - best.0).abs());
            let close = (1e-6 * near).max(4.0 * f64::EPSILON * best.0);
            if (m - best.0).abs() < close {
                m = if m < best.0 { best.0 - close } else { best.0 + close };
            }
            let d = self.det_coarse_checked(m)?;
            let (v, sg) = deflated(m, &d);
            if d.log_abs == f64::NEG_INFINITY || sg != best.3 {
                // The sign differs from the bracket's: a root each side of `m` (or `m` itself).
                let (l, r) = if m < best.0 { (lo, best) } else { (best, hi) };
                if d.log_abs == f64::NEG_INFINITY {
                    push_root(roots, Root::real(m, 1));
                } else {
                    self.refine_interval(l.0, l.1, m, d, roots)?;
                    self.refine_interval(m, d, r.0, r.1, roots)?;
                }
                // (A coarse sign change the precise `Δ` does not confirm is its noise: the
                // floor is reached.)
                break;
            }
            let at = pts.partition_point(|p| p.0 < m);
            pts.insert(at, (m, d, v, sg));
            improved = v < floor;
            floor = floor.min(v);
            // A pair's floor falls by about 64 per eight-fold narrowing until the bracket
            // reaches its split; a smooth minimum (or the noise) levels off.
            let k = (1..pts.len() - 1)
                .min_by(|&p, &q| pts[p].2.total_cmp(&pts[q].2))
                .unwrap_or(1);
            let now = pts[k + 1].0 - pts[k - 1].0;
            if now <= 0.125 * level_width {
                let stalled = floor > level_floor - std::f64::consts::LN_2;
                if stalled && was_stalled && floor > sides - 15.0 {
                    break;
                }
                was_stalled = stalled;
                (level_width, level_floor) = (now, floor);
            }
        }
        Ok(DipEnd {
            a: bracket.0,
            b: bracket.1,
            floor,
        })
    }

    /// Roots with a sign change of `Δ` between consecutive points of `grid` (ascending,
    /// positive), refined by Brent to a relative `1e-13`. Returns the samples of the coarse `Δ`
    /// at the grid points and the `ln` scale of each one's equilibration (for the unscaled
    /// reading of `scan_on`); with `stop_above_box` (a scan for the lowest `n`) it stops at the
    /// first point beyond `1.1×` the counting box's edge as the roots found place it
    /// ([`relevant_top`](Self::relevant_top)).
    pub(super) fn scan_grid(
        &mut self,
        grid: &[f64],
        roots: &mut Vec<Root>,
        stop_above_box: bool,
    ) -> Result<(Samples, Vec<f64>), SolveError> {
        let (Some(&lo), Some(&hi)) = (grid.first(), grid.last()) else {
            return Ok((Vec::new(), Vec::new()));
        };
        self.design_for(hi);
        // Signs, not values: `|Δ_scaled|` of a large stacked matrix can be far below the
        // smallest f64 (its logarithm is kept), so only an exactly singular LU is a root.
        let mut samples = Vec::with_capacity(grid.len());
        let mut scales = Vec::with_capacity(grid.len());
        let mut xa = lo;
        let mut da = self.det_coarse_checked(xa)?;
        samples.push((xa, da));
        scales.push(self.last_log_scale);
        let (mut seen, mut top) = (usize::MAX, None);
        for &xb in &grid[1..] {
            let db = self.det_coarse_checked(xb)?;
            samples.push((xb, db));
            scales.push(self.last_log_scale);
            self.refine_interval(xa, da, xb, db, roots)?;
            // A scan for the lowest `n` ends a tenth past the counting box's edge as the roots
            // found place it (`relevant_top`): nothing above matters, and the roots just
            // beyond the edge are known to the count (divided out of its `Δ`).
            if stop_above_box {
                // (Found again only where a root was added: the refinement only adds.)
                if roots.len() != seen {
                    seen = roots.len();
                    top = self.relevant_top(roots);
                }
                if top.is_some_and(|top| xb > 1.1 * top) {
                    break;
                }
            }
            xa = xb;
            da = db;
        }
        Ok((samples, scales))
    }

    /// The root of `[xa, xb]` (coarse `Δ` values `da`, `db`) where `Δ` is exactly singular
    /// at `xa` or changes sign across it, refined ([`narrowed_root`](Self::narrowed_root)
    /// where the coarse and the precise `Δ` differ, else Brent on the precise `Δ` to a
    /// relative `1e-13`) and added to `roots`; a sign change of the coarse `Δ` that the
    /// precise one does not confirm is rounding noise near a root (the count catches the rest).
    fn refine_interval(
        &mut self,
        xa: f64,
        da: ScaledDet<f64>,
        xb: f64,
        db: ScaledDet<f64>,
        roots: &mut Vec<Root>,
    ) -> Result<(), SolveError> {
        if da.log_abs == f64::NEG_INFINITY {
            push_root(roots, Root::real(xa, 1));
            return Ok(());
        }
        if da.phase == db.phase || db.log_abs == f64::NEG_INFINITY {
            return Ok(());
        }
        // Where the coarse Δ is not the precise one, it first narrows the bracket (the
        // condensed matrix costs a fraction of the stacked one).
        if let Some(r) = self.narrowed_root(xa, da, xb, db)? {
            push_root(roots, Root::real(r, 1));
            return Ok(());
        }
        let (pa, pb) = (self.precise(xa, da), self.precise(xb, db));
        if pa.phase == pb.phase {
            return Ok(());
        }
        // Brent on Δ rescaled by its larger end value, so that it does not underflow, to a
        // bracket of `10⁻⁹·ω`; from there the secant steps with their error estimate
        // ([`secant_with_error`](Self::secant_with_error)), which spare the seven evaluations of
        // `root_error` at the end; Brent on to `10⁻¹³·ω` where they do not settle.
        let reference = pa.log_abs.max(pb.log_abs);
        let br = brent_bracket(
            |w| self.det(w).relative_to(reference),
            xa,
            xb,
            pa.relative_to(reference),
            pb.relative_to(reference),
            1e-9 * xb,
        )?;
        let (a, fa, b, fb) = if br.root < br.other {
            (br.root, br.f_root, br.other, br.f_other)
        } else {
            (br.other, br.f_other, br.root, br.f_root)
        };
        if fa == 0.0 || fb == 0.0 || a == b {
            push_root(roots, Root::real(br.root, 1));
            return Ok(());
        }
        if let Some(r) = self.secant_with_error(a, fa, b, fb, reference) {
            push_root(roots, Root::real(r, 1));
            return Ok(());
        }
        let (r, _) = brent_root(|w| self.det(w).relative_to(reference), a, b, fa, fb, 1e-13 * xb)?;
        push_root(roots, Root::real(r, 1));
        Ok(())
    }

    /// A root of the precise `Δ` in `[xa, xb]` (a sign change of the coarse `Δ`, values `da`,
    /// `db`) where the two differ (not [`coarse_is_precise`](Self::coarse_is_precise)):
    /// Brent on the coarse `Δ` to `10⁻⁹·xb`, to a root `r0`; then the secant steps of
    /// [`secant_with_error`](Self::secant_with_error) on the precise one in a bracket `10⁻⁹·r0`
    /// wide beside `r0` where the precise `Δ` changes sign across it (three evaluations in
    /// all), else in a bracket about `r0` as wide as the coarse one's noise allows
    /// (`10⁻¹³·e^g` relative, within `10⁻⁹` and `10⁻⁴`), if the precise `Δ` changes sign
    /// across that; `None` where it does not (or where both are the same `Δ`): the caller then
    /// brackets with the whole interval.
    fn narrowed_root(
        &mut self,
        xa: f64,
        da: ScaledDet<f64>,
        xb: f64,
        db: ScaledDet<f64>,
    ) -> Result<Option<f64>, SolveError> {
        if self.coarse_is_precise(xb) {
            return Ok(None);
        }
        let g = self.growth_at(xb.abs());
        let reference = da.log_abs.max(db.log_abs);
        let Ok((r0, _)) = brent_root(
            |w| self.det_coarse(w).relative_to(reference),
            xa,
            xb,
            da.relative_to(reference),
            db.relative_to(reference),
            1e-9 * xb,
        ) else {
            return Ok(None);
        };
        // First a bracket `10⁻⁹·r0` wide beside `r0`, on the side where the precise `Δ`'s sign
        // at `r0` puts the root (both have the same sign: it still has `xa`'s sign below the
        // root): the coarse root is that close far more often than its bound below says, and
        // then `secant_with_error` needs one more evaluation (its narrow bracket's ends are
        // points of its estimate), three in all.
        let h = 1e-9 * r0;
        let p0 = self.det(r0);
        if p0.log_abs.is_finite() {
            let above = p0.phase == da.phase;
            let x1 = if above { (r0 + h).min(xb) } else { (r0 - h).max(xa) };
            let p1 = self.det(x1);
            if p1.log_abs.is_finite() && p1.phase != p0.phase {
                let (a, pa, b, pb) = if above { (r0, p0, x1, p1) } else { (x1, p1, r0, p0) };
                let reference = pa.log_abs.max(pb.log_abs);
                let (fa, fb) = (pa.relative_to(reference), pb.relative_to(reference));
                // Kept where its estimate is that of a clean simple root: next to a close pair
                // (two pinned beams on a soft spring split by `2·10⁻¹⁰`, `tests/close_pairs.rs`)
                // the line of the narrow bracket's three points bends, and the estimate can
                // understate the error.
                if let Some(r) = self.secant_with_error(a, fa, b, fb, reference) {
                    if self.precise_errors.last().is_some_and(|e| e.1 <= FAST_ESTIMATE * r) {
                        return Ok(Some(r));
                    }
                    self.precise_errors.pop();
                }
            }
        }
        // Else the bracket the coarse root's rounding bounds.
        let delta = (1e-13 * g.exp()).clamp(1e-9, 1e-4) * r0;
        let (a, b) = ((r0 - delta).max(xa), (r0 + delta).min(xb));
        let (pa, pb) = (self.det(a), self.det(b));
        if pa.phase == pb.phase || pa.log_abs == f64::NEG_INFINITY || pb.log_abs == f64::NEG_INFINITY {
            return Ok(None);
        }
        let reference = pa.log_abs.max(pb.log_abs);
        let (fa, fb) = (pa.relative_to(reference), pb.relative_to(reference));
        if let Some(r) = self.secant_with_error(a, fa, b, fb, reference) {
            return Ok(Some(r));
        }
        let (r, _) = brent_root(|w| self.det(w).relative_to(reference), a, b, fa, fb, 1e-13 * xb)?;
        Ok(Some(r))
    }

    /// The root in a bracket `[a, b]` of the precise `Δ` (values `fa`, `fb` relative to
    /// `e^reference`, a sign change) that is narrow against the distance to other roots, with
    /// its error estimate: secant steps (from the bracket's ends, then from the last two
    /// iterates; at most six) until the next step is below `10⁻¹²·ω` (its end `r` is not
    /// evaluated). Three points then measure the noise: the bracket's ends and the last iterate
    /// where the bracket is within `10⁻⁸·ω` (Brent's on the precise `Δ`), else `Δ` at
    /// `r ± 10⁻⁹·r` and the last iterate. The root is where the line of the last secant slope
    /// through those three points is zero; its error is their spread about that line plus the
    /// line's offset at `r`, over the slope (the estimate of [`root_error`](Self::root_error),
    /// whose slope here comes from the secant). Recorded for the search's final error estimates
    /// (`precise_errors`). One to six evaluations of `Δ` besides the bracket's ends, against
    /// the seven of `root_error`. `None` where the secant steps do not settle or the slope
    /// across the outer two points differs from the secant's by more than 10 % (not a simple
    /// root: the caller then runs Brent).
    fn secant_with_error(&mut self, a: f64, fa: f64, b: f64, fb: f64, reference: f64) -> Option<f64> {
        let (mut x1, mut f1) = (b, fb);
        let mut slope = (fb - fa) / (b - a);
        // The points evaluated by the secant steps (not the bracket's ends).
        let mut evaluated: Vec<(f64, f64)> = Vec::new();
        let mut r = None;
        for _ in 0..6 {
            let step = f1 / slope;
            let x = (x1 - step).clamp(a, b);
            // Settled where the next step is below `10⁻¹²·ω`: the root is its end, which
            // need not be evaluated.
            if (x - x1).abs() <= 1e-12 * x1 || f1 == 0.0 {
                r = Some(if f1 == 0.0 { x1 } else { x });
                break;
            }
            let f = self.det(x).relative_to(reference);
            if !(f.is_finite() && x.is_finite()) {
                return None;
            }
            let s = (f - f1) / (x - x1);
            (x1, f1) = (x, f);
            evaluated.push((x, f));
            if s.is_finite() && s != 0.0 && s.signum() == slope.signum() {
                slope = s;
            }
        }
        let r = r?;
        // The points of the estimate: where the bracket is within `10⁻⁸·ω` of the root, its
        // ends (the line's curvature error there, `Δ''·10⁻¹⁶ω²`, is far below the noise) and
        // the last secant iterate (or `r` itself, evaluated); else `r ± 10⁻⁹·r` and the last
        // iterate (within `10⁻¹²·ω` of `r`).
        let pts: [(f64, f64); 3] = if b - a <= 2e-8 * r {
            let middle = match evaluated.last() {
                Some(&(x, f)) => (x - r, f),
                None => (0.0, self.det(r).relative_to(reference)),
            };
            [(a - r, fa), middle, (b - r, fb)]
        } else {
            let h = 1e-9 * r;
            let middle = match evaluated.last() {
                Some(&(x, f)) => (x - r, f),
                None => (b - r, fb),
            };
            [
                (-h, self.det(r - h).relative_to(reference)),
                middle,
                (h, self.det(r + h).relative_to(reference)),
            ]
        };
        // A simple root: the slope across `r ± h` is the secant's. Where it is not (a root of
        // odd multiplicity above one, `Δ ∝ (ω − ω₀)^m`, flat about its root), the line is not
        // the model: Brent, and `root_error` at the end.
        let local = (pts[2].1 - pts[0].1) / (pts[2].0 - pts[0].0);
        if (local - slope).abs().is_nan() || (local - slope).abs() > 0.1 * slope.abs() {
            return None;
        }
        let intercept = pts.iter().map(|(d, f)| f - slope * d).sum::<f64>() / 3.0;
        let spread = pts
            .iter()
            .map(|(d, f)| (f - intercept - slope * d).abs())
            .fold(0.0, f64::max);
        // The root is the secant's (the line's offset at `r` is noise, and next to a close
        // pair the curvature's bias, `d²/gap`, too).
        let root = r;
        let error = ((spread + intercept.abs()) / slope.abs()).max(4.0 * f64::EPSILON * root);
        if !(root.is_finite() && error.is_finite() && root >= a && root <= b) {
            return None;
        }
        let reach = pts.iter().map(|p| p.0.abs()).fold(0.0, f64::max);
        self.precise_errors.push((root, error, 0.5 * (b - a), reach));
        Some(root)
    }

    /// The precise `Δ` at `omega` given its coarse value `coarse`: the same where both come
    /// from one matrix ([`coarse_is_precise`](Self::coarse_is_precise)), evaluated again from
    /// the stacked matrix otherwise.
    fn precise(&mut self, omega: f64, coarse: ScaledDet<f64>) -> ScaledDet<f64> {
        if self.coarse_is_precise(omega) {
            coarse
        } else {
            self.det(omega)
        }
    }

    /// Zooms into the dips of `|Δ|` among `samples` (ascending grid points with their coarse
    /// `Δ`): a pair of close roots, or a root of even multiplicity, shows as a local minimum of
    /// `|Δ|` with no sign change on either side, so each such dip is zoomed into
    /// ([`zoom_dip`](Self::zoom_dip): parabolic steps on the signed `Δ`, down to `10⁻¹⁰·ω`,
    /// until its floor stops falling while it lies within `e^15` of its sides); a
    /// dip that still shows no sign change and is deep (its floor more than `e^15` below its
    /// sides) is resolved by the resolvent's projection about its floor
    /// ([`resolvent_roots`](Self::resolvent_roots), a cluster of two to four); where that finds
    /// nothing, it is minimised (Brent) and accepted as a root of even multiplicity where `Ū`
    /// is singular there — its null-space dimension, at least 2, is the multiplicity. Only the
    /// samples from `from` on are centres of a dip. (A minimum next to a sign change is the
    /// root found there, or a pair beside it: [`flanked_pairs`](Self::flanked_pairs); anything
    /// else the count catches, and the refinement's finer grids resolve.)
    pub(super) fn dips(
        &mut self,
        samples: &[(f64, ScaledDet<f64>)],
        from: usize,
        roots: &mut Vec<Root>,
    ) -> Result<(), SolveError> {
        for i in from.max(1)..samples.len().saturating_sub(1) {
            let ((x0, d0), (x1, d1), (x2, d2)) = (samples[i - 1], samples[i], samples[i + 1]);
            // Strictly below both neighbours: a flat |Δ| (a massless structure, whose Δ does not
            // depend on ω) has no dips.
            if !(d1.log_abs < d0.log_abs && d1.log_abs < d2.log_abs)
                || d0.phase != d1.phase
                || d1.phase != d2.phase
                || d1.log_abs == f64::NEG_INFINITY
            {
                continue;
            }
            if !self.first_zoom_at(x1, Zoom::Dip) {
                continue;
            }
            let before = roots.len();
            let end = self.zoom_dip([(x0, d0), (x1, d1), (x2, d2)], &[], d0.log_abs.min(d2.log_abs), roots)?;
            // A shallow dip (its floor within e^15 of its sides) holds no root of even
            // multiplicity at the precision of Δ: no minimisation and no SVD (the count checks).
            if roots.len() == before && end.floor > d0.log_abs.min(d2.log_abs) - 15.0 {
                continue;
            }
            // A root already known in the dip's first bracket (it has no sign change on either
            // side, so it is one of even multiplicity found before): the dip is that root;
            // minimising again would land elsewhere in its √ε-wide noise plateau and add it twice.
            if roots.len() > before || roots.iter().any(|r| r.omega >= x0 && r.omega <= x2) {
                continue;
            }
            // The resolvent's projection about the dip's floor (a root of even multiplicity, or
            // a pair the zoom could not split, at the precision of `Y` rather than of `Δ`);
            // where it finds nothing there, Brent's minimum and the null space of the matrix
            // (a dense SVD: of the stacked matrix, hundreds of evaluations' cost).
            if self.resolve_dip(x0, x2, &end, &[], roots) {
                continue;
            }
            let (x, _, _) = brent_min(|w| self.det(w).log_abs, end.a, end.b, 1e-14 * end.b);
            let m = self.nullity(x);
            if m >= 1 && !roots.iter().any(|r| (r.omega - x).abs() <= 1e-9 * x) {
                push_root(roots, Root::real(x, m.max(2)));
            }
        }
        Ok(())
    }

    /// The zeros of a deep dip that a zoom left without a sign change (`end`: its last
    /// bracket), in `(x0, x2)` (the dip's neighbouring samples): the resolvent's projection
    /// about the middle of that bracket ([`resolvent_roots`](Self::resolvent_roots), a
    /// cluster of two to four), added with [`push_resolved`] where a zero lies in the range
    /// apart (by `10⁻⁹`) from the roots `known` beside the dip. Whether anything was added.
    fn resolve_dip(&mut self, x0: f64, x2: f64, end: &DipEnd, known: &[f64], roots: &mut Vec<Root>) -> bool {
        let centre = 0.5 * (end.a + end.b);
        if !(centre > x0 && centre < x2) {
            return false;
        }
        let Some(found) = self.resolvent_roots(x0, x2, centre, 2..=4) else {
            return false;
        };
        let new = |f: &super::resolvent::Resolved| {
            f.omega > x0 && f.omega < x2 && known.iter().all(|&k| (f.omega - k).abs() > 1e-9 * k)
        };
        found.iter().any(new) && push_resolved(roots, &found)
    }

    /// Close pairs on a steep trend of `|Δ|`: at high frequency the scaled `Δ` of the stacked
    /// matrix falls by several `e`-folds per interval of the grid, so a pair (the dip
    /// `2·ln|ω − m|`) shows as no minimum of `|Δ|`, only as one of `log|Δ|` less the line
    /// through the samples two intervals either side, with the roots found within [`WINDOW`]
    /// intervals divided out (as in [`flanked_pairs`](Self::flanked_pairs)). Where that
    /// detrended value at `x_i` lies below both its neighbours and at least [`TREND_DIP`] below
    /// the higher, the five samples `x_{i−2} … x_{i+2}` have one (deflated) sign and no root
    /// is known in `[x_{i−1}, x_{i+1}]`, the resolvent's projection
    /// ([`resolvent_roots`](Self::resolvent_roots), a cluster of two or three) is centred at
    /// the vertex of the parabola through the three detrended values, and the zeros it finds
    /// are added (with [`push_resolved`]). (The booster's modes above 110 come in pairs
    /// split by `10⁻⁸` to `10⁻¹⁰`, which the count otherwise locates sub-box by sub-box.)
    fn trend_dips(&mut self, samples: &[(f64, ScaledDet<f64>)], from: usize, roots: &mut Vec<Root>) {
        for i in from.max(2)..samples.len().saturating_sub(2) {
            let w = &samples[i - 2..=i + 2];
            // The roots found within `WINDOW` intervals divided out (a pair beside a root).
            let reach = WINDOW as f64 * (w[4].0 - w[0].0) / 4.0;
            let near: Vec<f64> = roots
                .iter()
                .filter(|r| r.lambda.im == 0.0 && r.omega >= w[0].0 - reach && r.omega <= w[4].0 + reach)
                .map(|r| r.omega)
                .collect();
            let dv: Vec<(f64, f64)> = w.iter().map(|(x, d)| deflated(*x, d, &near)).collect();
            if dv.iter().any(|(v, sign)| *sign != dv[0].1 || !v.is_finite()) {
                continue;
            }
            let x: Vec<f64> = w.iter().map(|(x, _)| *x).collect();
            let f: Vec<f64> = dv.iter().map(|(v, _)| *v).collect();
            let line = |t: f64| f[0] + (f[4] - f[0]) * (t - x[0]) / (x[4] - x[0]);
            let g: Vec<f64> = (1..4).map(|k| f[k] - line(x[k])).collect();
            // (A plain minimum of |Δ| is `dips`'s.)
            if near.is_empty() && f[2] < f[1] && f[2] < f[3] {
                continue;
            }
            if !(g[1] <= g[0].min(g[2]) && g[1] + TREND_DIP <= g[0].max(g[2])) {
                continue;
            }
            if roots.iter().any(|r| r.omega >= x[1] && r.omega <= x[3]) {
                continue;
            }
            // The vertex of the parabola through the detrended values (equal spacing).
            let curvature = g[0] - 2.0 * g[1] + g[2];
            let shift = 0.5 * (g[0] - g[2]) / curvature;
            let centre = x[2] + shift.clamp(-0.9, 0.9) * 0.5 * (x[3] - x[1]);
            if let Some(found) = self.resolvent_roots(x[1], x[3], centre, 2..=3) {
                push_resolved(roots, &found);
            }
        }
    }

    /// Roots in `[a, b]` (rad/s) that the scan stepped over, where the count says there are
    /// `missing` (one or two) more than the roots found there (`known`: every real root found,
    /// in or outside the sub-box).
    ///
    /// One missing: the other member of a pair, or a further copy of a multiple root, next to
    /// a root found (by its sign change, in the noise of `Δ`): the resolvent's projection
    /// ([`resolvent_roots`](Self::resolvent_roots), a cluster of two or three, or beside a
    /// root of multiplicity `m` one of `m + 1`) about each root found in the sub-box.
    ///
    /// Two missing: `|Δ(ω)| / Π|ω² − ω_k²|` (the known roots divided out) on a grid of 32
    /// intervals; first, in each range between the roots found, the resolvent's projection
    /// about the smallest value above the least-squares line of that range's values (the
    /// scaled `Δ` trends exponentially, and a root just outside the sub-box would pull the
    /// plain minimum to its edge); then the overall minimum zoomed into by nested grids of
    /// [`DIP_GRID`] intervals about it (each 8 times narrower) until `Δ` changes sign there (a
    /// close pair separates: [`scan_grid`](Self::scan_grid) refines both roots), down to
    /// `10⁻¹¹·ω`. Roots found are added to `roots` (with [`push_resolved`]); none where the
    /// minimum is not a pair (the caller then takes the contour).
    pub(super) fn pair_search(
        &mut self,
        a: f64,
        b: f64,
        known: &[f64],
        missing: usize,
        roots: &mut Vec<Root>,
    ) -> Result<(), SolveError> {
        // One root missing: most likely the other member of a pair one of whose roots the
        // scan found (in the noise of `Δ` there): the resolvent next to each root found.
        if missing == 1 {
            let inside: Vec<f64> = known.iter().copied().filter(|&q| q > a && q < b).collect();
            for &q in &inside {
                let lo = known.iter().copied().filter(|&p| p < q).fold(a, f64::max);
                let hi = known.iter().copied().filter(|&p| p > q).fold(b, f64::min);
                let centre = q + 1e-6 * (hi - q).min(q - lo);
                // Beside a multiple root (its copies are the largest singular values), the
                // cluster is that root and the one missing.
                let m = roots
                    .iter()
                    .filter(|r| r.omega == q && r.lambda.im == 0.0)
                    .map(|r| r.multiplicity)
                    .max()
                    .unwrap_or(1);
                let sizes = if m > 1 { m + 1..=m + 1 } else { 2..=3 };
                if let Some(found) = self.resolvent_roots(lo, hi, centre, sizes) {
                    if push_resolved(roots, &found) {
                        return Ok(());
                    }
                }
            }
            return Ok(());
        }
        let deflated = |this: &mut Self, w: f64| {
            let d = this.det(w);
            d.log_abs - known.iter().map(|&k| (w * w - k * k).abs().ln()).sum::<f64>()
        };
        let grid = uniform(a, b, 32);
        let values: Vec<f64> = grid.iter().map(|&w| deflated(self, w)).collect();
        let Some(k) = (1..grid.len() - 1).min_by(|&p, &q| values[p].total_cmp(&values[q])) else {
            return Ok(());
        };
        // First the resolvent's projection (`resolvent_roots`) in each range between the
        // roots found, at its smallest grid value (a pair not yet found just outside the
        // sub-box can pull the overall minimum to its edge).
        let mut ends: Vec<f64> = known.iter().copied().filter(|&q| q > a && q < b).collect();
        ends.push(a);
        ends.push(b);
        ends.sort_by(f64::total_cmp);
        for pair in ends.windows(2) {
            let (ra, rb) = (pair[0], pair[1]);
            // The smallest value above the least-squares line through the range's values (the
            // scaled `Δ` trends exponentially; the pair is a dip `2·ln|ω − m|` on that trend).
            let inside: Vec<usize> = (1..grid.len() - 1).filter(|&p| grid[p] > ra && grid[p] < rb).collect();
            if inside.len() < 3 {
                continue;
            }
            let m = inside.len() as f64;
            let (sx, sy) = inside
                .iter()
                .fold((0.0, 0.0), |(x, y), &p| (x + grid[p], y + values[p]));
            let (mx, my) = (sx / m, sy / m);
            let (sxx, sxy) = inside.iter().fold((0.0, 0.0), |(a, b), &p| {
                (a + (grid[p] - mx).powi(2), b + (grid[p] - mx) * (values[p] - my))
            });
            let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
            let residual = |p: usize| values[p] - my - slope * (grid[p] - mx);
            let Some(c) = inside
                .iter()
                .copied()
                .filter(|&p| values[p].is_finite())
                .min_by(|&p, &q| residual(p).total_cmp(&residual(q)))
            else {
                continue;
            };
            if let Some(found) = self.resolvent_roots(ra, rb, grid[c], 2..=3) {
                if push_resolved(roots, &found) {
                    return Ok(());
                }
            }
        }
        let (mut lo, mut hi) = (grid[k - 1], grid[k + 1]);
        let before = roots.len();
        for _ in 0..12 {
            if hi - lo <= 1e-11 * hi {
                break;
            }
            let fine = uniform(lo, hi, DIP_GRID);
            let (samples, _) = self.scan_grid(&fine, roots, false)?;
            if roots.len() > before {
                break;
            }
            let vals: Vec<f64> = samples
                .iter()
                .map(|(w, d)| d.log_abs - known.iter().map(|&k| (w * w - k * k).abs().ln()).sum::<f64>())
                .collect();
            let j = (1..vals.len() - 1)
                .min_by(|&p, &q| vals[p].total_cmp(&vals[q]))
                .unwrap_or(DIP_GRID / 2);
            lo = samples[j - 1].0;
            hi = samples[j + 1].0;
        }
        Ok(())
    }

    /// The divergence roots of a self-adjoint part (no follower loads, so every root is real):
    /// sign changes of the real `Δ(λ)` on a geometric grid of `λ < 0` from the provable floor
    /// up to `10⁻¹²` of it (16 points a decade), each refined by Brent (`polish_real`'s
    /// bracketing on the negative axis). Roots of even multiplicity and roots closer to `0` are
    /// left to the count, which the contour search then resolves.
    pub(super) fn scan_negative(&mut self, floor: f64, roots: &mut Vec<Root>) {
        if !(floor < 0.0 && floor.is_finite()) || self.bounds.has_followers() {
            return;
        }
        let decades = 12.0;
        let n = (16.0 * decades) as usize;
        // λ = floor·10^(−decades·i/n), ascending towards 0.
        let grid: Vec<f64> = (0..=n)
            .map(|i| floor * 10f64.powf(-decades * i as f64 / n as f64))
            .collect();
        let sample = |this: &mut Self, l: f64| {
            let d = this.det_complex(Complex::new(l, 0.0));
            (d.phase.re.signum(), d.log_abs)
        };
        let (mut la, mut da) = (grid[0], sample(self, grid[0]));
        for &lb in &grid[1..] {
            let db = sample(self, lb);
            if da.0 != db.0 && da.0 != 0.0 && db.0 != 0.0 && da.1.is_finite() && db.1.is_finite() {
                let reference = da.1.max(db.1);
                let value = |d: (f64, f64)| d.0 * (d.1 - reference).exp();
                let tol = 1e-14 * lb.abs();
                if let Ok((r, _)) = brent_root(|l| value(sample(self, l)), la, lb, value(da), value(db), tol) {
                    roots.push(Root::at_lambda(Complex::new(r, 0.0), 1));
                }
            }
            la = lb;
            da = db;
        }
    }
}

/// Adds the roots of a cluster resolved from the resolvent ([`PartSolver::resolvent_roots`])
/// that are not already known: a root found within `10⁻⁹·ω` of more resolved zeros than its
/// multiplicity (one member of a pair closer than that, found by the scan in the noise of `Δ`)
/// is replaced by them; resolved zeros next to a root known as often are that root. Whether
/// anything was added.
pub(super) fn push_resolved(roots: &mut Vec<Root>, found: &[super::resolvent::Resolved]) -> bool {
    let close = |r: &Root, f: &super::resolvent::Resolved| (r.omega - f.omega).abs() <= 1e-9 * f.omega;
    let mut added = false;
    let mut taken = vec![false; found.len()];
    let mut replaced = vec![false; roots.len()];
    for (k, r) in roots.iter().enumerate() {
        let near: Vec<usize> = (0..found.len()).filter(|&j| close(r, &found[j])).collect();
        if near.is_empty() || r.lambda.im != 0.0 {
            continue;
        }
        let zeros: usize = near.iter().map(|&j| found[j].multiplicity).sum();
        if zeros > r.multiplicity {
            replaced[k] = true;
        }
        near.iter().for_each(|&j| taken[j] = !replaced[k] || taken[j]);
    }
    if replaced.iter().any(|&x| x) {
        let mut k = 0;
        roots.retain(|_| {
            k += 1;
            !replaced[k - 1]
        });
    }
    for (f, _) in found.iter().zip(&taken).filter(|(_, t)| !**t) {
        roots.push(Root {
            error: f.error,
            ..Root::real(f.omega, f.multiplicity)
        });
        added = true;
    }
    added
}

/// `Δ` at `w` (its coarse value `d`) with the roots `known` divided out:
/// `(log|Δ| − Σ log|ω² − ω_k²|, sign · Π sgn(ω² − ω_k²))`.
fn deflated(w: f64, d: &ScaledDet<f64>, known: &[f64]) -> (f64, f64) {
    let mut v = d.log_abs;
    let mut sign = d.phase;
    for &k in known {
        let q = w * w - k * k;
        v -= q.abs().ln();
        if q < 0.0 {
            sign = -sign;
        }
    }
    (v, sign)
}
