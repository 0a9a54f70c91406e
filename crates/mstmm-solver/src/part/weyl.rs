//! Scans sized by Weyl's estimate of the number of roots below `ω`: the grid of a scan, the
//! steps of the search for the lowest `n` roots, and the limit of roots per part.

use super::{total, uniform, PartSolver, Root};
use crate::error::SolveError;
use mstmm_elements::BeamSegment;
use std::f64::consts::PI;

/// The most roots of one part a solve searches (asked for, or expected by Weyl's estimate
/// below the search limit). The booster's lowest 300 take about 25 s, its lowest 1000 (up to
/// 180 kHz, far past where a beam model holds) minutes, and past a few hundred the count's
/// sub-boxes grow so tall that `Δ` loses the precision it needs; a larger search is refused
/// with this reason rather than run for minutes to an uncertain end.
pub const MAX_EXPECTED_ROOTS: f64 = 500.0;

/// Weyl's estimate of the number of roots of a part below `ω`: `Σ l·k(ω)/π` over its beam
/// segments, `k` the sum of a segment's oscillatory wavenumbers. For an Euler–Bernoulli
/// segment `k = (m̄ω²/EI)^¼` (a free beam's `n`-th root is near `(n + ½)π` in
/// `βL = L·(m·ω²/EI)^¼`), summed in closed form as `length·√ω`; a Timoshenko segment's
/// wavenumbers are evaluated ([`BeamSegment::oscillation_rate`]): its two branches give more
/// roots than that at high frequency.
#[derive(Debug, Clone, Default)]
pub(crate) struct Weyl {
    /// `Σ l·(m/EI)^¼` over the Euler–Bernoulli segments.
    pub length: f64,
    /// The Timoshenko segments.
    pub timoshenko: Vec<BeamSegment>,
}

impl Weyl {
    /// The estimated number of roots with `ω` in `[0, omega]`.
    pub fn count(&self, omega: f64) -> f64 {
        let omega = omega.max(0.0);
        let t: f64 = self
            .timoshenko
            .iter()
            .map(|s| s.length() * s.oscillation_rate(omega))
            .sum();
        (self.length * omega.sqrt() + t) / PI
    }

    /// The `ω` below which the estimate expects `count` roots (the inverse of
    /// [`count`](Self::count), by bisection where Timoshenko segments make it non-algebraic).
    pub fn omega(&self, count: f64) -> f64 {
        let eb = (PI * count / self.length.max(f64::MIN_POSITIVE)).powi(2);
        if self.timoshenko.is_empty() {
            return eb;
        }
        if count <= 0.0 {
            return 0.0;
        }
        let mut hi = eb.clamp(1e-300, 1.0);
        while self.count(hi) < count && hi < 1e300 {
            hi *= 2.0;
        }
        let mut lo = 0.0;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.count(mid) < count {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo <= 1e-12 * hi {
                break;
            }
        }
        hi
    }
}

impl PartSolver {
    /// The `ω` below which Weyl's estimate expects `count` roots (the inverse of
    /// [`weyl_roots`](Self::weyl_roots) from 0).
    pub(super) fn weyl_omega(&self, count: f64) -> f64 {
        self.weyl.omega(count)
    }

    /// Weyl's estimate of the number of roots with `ω` in `[lo, hi]` ([`Weyl`]).
    pub(super) fn weyl_roots(&self, lo: f64, hi: f64) -> f64 {
        if self.weyl.timoshenko.is_empty() {
            return self.weyl.length * (hi.max(0.0).sqrt() - lo.max(0.0).sqrt()) / PI;
        }
        self.weyl.count(hi) - self.weyl.count(lo)
    }

    /// The search for the lowest `n` roots when its scan has reached `hi`: unchanged below the
    /// limit; at it, refused if the scan found fewer than `n` (rigid ones included), else every
    /// root up to the limit (the right edge of the counting box).
    pub(super) fn at_limit(
        &self,
        target: crate::Target,
        hi: f64,
        n: usize,
        rigid: usize,
        limit: f64,
        roots: &[Root],
    ) -> Result<crate::Target, SolveError> {
        let found = rigid + total(roots);
        if found > n || hi < limit {
            return Ok(target);
        }
        if found < n {
            return Err(SolveError::TooFewRoots {
                part: self.index,
                found,
                wanted: n,
                omega_limit: limit,
            });
        }
        Ok(crate::Target::UpTo(limit))
    }

    /// Extends the scan for the lowest `n` roots from `hi` (returned: the new top) until
    /// `n + 1` roots (the `rigid` ones included) are known or `limit` is reached; if
    /// `until_weyl`, also stops where Weyl's estimate expects 5 % more than `n + 1`
    /// (and eight) — the scan misses the members of clusters, which the count then finds, so
    /// going on until it sees them all would search a range far above the roots asked — and
    /// otherwise after one step. Each step doubles `hi` where Weyl's estimate expects at most
    /// `base / 4` roots in that step, and otherwise reaches where it expects the missing roots
    /// and two more, at least 5 % further.
    pub(super) fn extend_scan(
        &mut self,
        mut hi: f64,
        n: usize,
        rigid: usize,
        limit: f64,
        base: usize,
        roots: &mut Vec<Root>,
        until_weyl: bool,
    ) -> Result<f64, SolveError> {
        while rigid + total(roots) < n + 1 && hi < limit {
            if until_weyl && self.weyl_roots(0.0, hi) >= 1.05 * (n + 1) as f64 + 8.0 {
                break;
            }
            let missing = (n + 1 - rigid - total(roots)) as f64;
            let weyl = self.weyl_roots(0.0, hi) + missing + 2.0;
            let predicted = self.weyl_omega(weyl);
            // (Doubling where that adds few roots: the scan's grid for the low modes.)
            let next = if self.weyl_roots(hi, 2.0 * hi) <= (base / 4) as f64 {
                2.0 * hi
            } else {
                predicted.clamp(1.05 * hi, 2.0 * hi)
            }
            .min(limit);
            let grid = self.scan_points(hi, next, base, false)?;
            // (Where it stopped past the box of the lowest `n`, a further step starts there.)
            hi = self.scan_on(&grid, roots)?.unwrap_or(next);
            if !until_weyl {
                break;
            }
        }
        Ok(hi)
    }

    /// The grid of a scan of `[lo, hi]`: `base` uniform intervals, or, where Weyl's estimate
    /// expects more than `base / 4` roots there, four per expected root, uniform in `√ω` as the
    /// roots are (so that the sign changes of neighbouring roots are not lost to one interval
    /// holding two), then from `ω = 0` if `first` (the first point `hi/n²`); an error where
    /// the estimate passes [`MAX_EXPECTED_ROOTS`].
    pub(super) fn scan_points(&self, lo: f64, hi: f64, base: usize, first: bool) -> Result<Vec<f64>, SolveError> {
        let expected = self.weyl_roots(0.0, hi);
        if expected > MAX_EXPECTED_ROOTS {
            return Err(SolveError::TooManyRoots {
                part: self.index,
                expected,
                omega: hi,
            });
        }
        let n = (4.0 * self.weyl_roots(lo, hi)).ceil() as usize;
        if n <= base {
            return Ok(uniform(lo, hi, base));
        }
        let (a, b) = (if first { 0.0 } else { lo.sqrt() }, hi.sqrt());
        Ok((usize::from(first)..=n)
            .map(|i| {
                let r = a + (b - a) * i as f64 / n as f64;
                if i == n {
                    hi
                } else {
                    r * r
                }
            })
            .collect())
    }
}

/// `l·(m̄/EI)^¼` of a beam segment: its bending wavenumber's length factor, `βl = this·√ω`
/// (the growth of its transfer matrix, and Weyl's count of its roots, `this·√ω/π`).
pub(super) fn wave_length(s: &BeamSegment) -> f64 {
    s.length() * (s.mass_per_length() / s.ei()).sqrt().sqrt()
}
