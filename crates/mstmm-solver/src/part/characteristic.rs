//! The characteristic function of a part: the scaled determinant of the condensed `Ū_all`
//! where its growth is small, of the stacked matrix above (same roots, constant sign), at real
//! or complex `ω²`; singular values and the null-space dimension.

use super::{PartSolver, COARSE_GROWTH, NULLITY_TOLERANCE, STACKED_GROWTH};
use crate::det::{balance, ScaledDet};
use crate::error::SolveError;
use crate::ordering::column_order;
use mstmm_compiler::{Evaluator, StackedEvaluator, Stage};
use mstmm_elements::Complex;
use nalgebra::DMatrix;

impl PartSolver {
    /// Sizes the stacked matrix's sub-pieces for frequencies up to at least `omega` (laid out
    /// again with 50 % margin when needed, at the next use of each stacked evaluator: a scan
    /// that stays where the condensed matrix serves builds none). Sub-pieces add four unknowns
    /// each, so the sign `(−1)^n_conn` does not change.
    pub fn design_for(&mut self, omega: f64) {
        if omega > self.stacked_design {
            self.stacked_design = 1.5 * omega;
        }
    }

    /// Runs `f` with the real stacked evaluator laid out for `omega_design` where that is below
    /// the search's layout (fewer sub-pieces: the shapes of the rigid-body modes at `ω = 0` need
    /// no more than one sub-piece per segment), and puts the search's layout back afterwards.
    /// Inside `f` only real stacked evaluations at `|ω| ≤ omega_design` are meaningful.
    pub(crate) fn with_stacked_design<R>(&mut self, omega_design: f64, f: impl FnOnce(&mut Self) -> R) -> R {
        if omega_design >= self.stacked_design {
            return f(self);
        }
        let small = self
            .compiled
            .stacked_evaluator_with_growth::<f64, f64>(omega_design, self.real_growth, &self.real);
        let search = std::mem::replace(&mut self.stacked_real, small);
        let design = std::mem::replace(&mut self.stacked_design, omega_design);
        let out = f(self);
        self.stacked_real = search;
        self.stacked_design = design;
        out
    }

    /// Lays the real stacked matrix out for the mode shapes from now on: sub-pieces of
    /// [`SUB_PIECE_GROWTH`](mstmm_compiler::SUB_PIECE_GROWTH) (the null vectors of Beal's column
    /// across its follower force keep their precision there), where the search takes
    /// [`REAL_SUB_PIECE_GROWTH`](super::REAL_SUB_PIECE_GROWTH) (the next solve sets it back).
    pub(crate) fn for_shapes(&mut self) {
        self.real_growth = mstmm_compiler::SUB_PIECE_GROWTH;
    }

    /// The real stacked evaluator laid out for the current design ([`design_for`]) and
    /// sub-pieces (the search's or the shapes', [`for_shapes`](Self::for_shapes)), and the
    /// real sparse LU's column order set for its pattern.
    pub(super) fn ensure_stacked_real(&mut self) {
        let layout = (self.stacked_design, self.real_growth);
        if (self.stacked_real.omega_design(), self.stacked_real.sub_piece_growth()) != layout {
            self.stacked_real = self
                .compiled
                .stacked_evaluator_with_growth::<f64, f64>(layout.0, layout.1, &self.real);
        }
        if self.real_order_for != Some(layout) {
            let order = self.stacked_order(layout, true);
            self.sparse_real.set_column_order(Some(&order));
            self.real_order_for = Some(layout);
        }
    }

    /// [`ensure_stacked_real`](Self::ensure_stacked_real) for the complex evaluator, always
    /// in sub-pieces of [`SUB_PIECE_GROWTH`](mstmm_compiler::SUB_PIECE_GROWTH) (the count,
    /// the contour solver, a damped part's roots). (At 4 the booster's lowest 100 took 12 %
    /// fewer instructions, but on a random compressed model under the inertial axial model,
    /// whose provable region reaches `|Im ω²| ≈ 1.8·10⁶`, the search lost a root the count had
    /// counted: `fe_oracle`'s inertial model 57.)
    pub(super) fn ensure_stacked_complex(&mut self) {
        let layout = (self.stacked_design, mstmm_compiler::SUB_PIECE_GROWTH);
        if self.stacked_complex.omega_design() != layout.0 {
            self.stacked_complex = self
                .compiled
                .stacked_evaluator_using::<Complex<f64>, f64>(layout.0, &self.real);
        }
        if self.complex_order_for != Some(layout) {
            let order = self.stacked_order(layout, false);
            self.sparse_complex.set_column_order(Some(&order));
            self.complex_order_for = Some(layout);
        }
    }

    /// The sparse LU's column order ([`column_order`]) for the stacked pattern of the layout
    /// `(design, sub-piece growth)`, computed once per layout from whichever evaluator (`real`
    /// or complex, already laid out for it) asks first: both list the same positions where
    /// they are laid out alike (one compiled structure).
    fn stacked_order(&mut self, layout: (f64, f64), real: bool) -> Vec<usize> {
        if let Some((l, order)) = &self.stacked_order {
            if *l == layout {
                return order.clone();
            }
        }
        let order = if real {
            let n = self.stacked_real.size();
            column_order(n, self.stacked_real.evaluate_triplets(1.0))
        } else {
            let n = self.stacked_complex.size();
            column_order(n, self.stacked_complex.evaluate_triplets(Complex::new(1.0, 0.0)))
        };
        self.stacked_order = Some((layout, order.clone()));
        order
    }

    /// The stacked evaluator (for mode shapes), laid out for the current design.
    pub(crate) fn stacked(&mut self) -> &StackedEvaluator<f64> {
        self.ensure_stacked_real();
        &self.stacked_real
    }

    /// Whether `Δ` at `|ω|` is taken from the stacked matrix: where the largest growth `g` of a
    /// condensed transfer product (beams, axial forces, point elements and springs on a path:
    /// `PathGrowth`) would cost more than about `e^g = e^{10} ≈ 2·10⁴` ulps (see
    /// `docs/theory.md`, precision).
    pub fn uses_stacked(&self, omega_abs: f64) -> bool {
        self.growth_at(omega_abs) > STACKED_GROWTH
    }

    /// The largest growth of a condensed transfer product at `|ω|`, over the paths.
    pub(super) fn growth_at(&self, omega_abs: f64) -> f64 {
        self.growth.iter().map(|g| g.at(omega_abs)).fold(0.0, f64::max)
    }

    /// The scaled characteristic determinant at real `ω`: from the condensed `Ū_all` where it
    /// is accurate, from the stacked matrix (same roots and sign) above that.
    pub fn det(&mut self, omega: f64) -> ScaledDet<f64> {
        self.det_below(omega, STACKED_GROWTH)
    }

    /// `Δ` for the scan grid, where only its sign matters: the condensed matrix is used up to
    /// a growth of [`COARSE_GROWTH`] (a relative error of about `10⁻³`).
    pub(super) fn det_coarse(&mut self, omega: f64) -> ScaledDet<f64> {
        self.det_below(omega, COARSE_GROWTH)
    }

    /// Whether the coarse `Δ` at `omega` ([`det_coarse`](Self::det_coarse)) comes from the
    /// same matrix as the precise one ([`det`](Self::det)): growth up to [`STACKED_GROWTH`]
    /// (both condensed) or above [`COARSE_GROWTH`] (both stacked).
    pub(super) fn coarse_is_precise(&self, omega: f64) -> bool {
        let g = self.growth_at(omega.abs());
        g <= STACKED_GROWTH || g > COARSE_GROWTH
    }

    /// `Δ` from the condensed matrix while its growth is at most `limit`, else from the stacked
    /// one.
    pub(super) fn det_below(&mut self, omega: f64, limit: f64) -> ScaledDet<f64> {
        self.real_evaluations += 1;
        if self.growth_at(omega.abs()) > limit {
            self.stacked_det(omega)
        } else {
            let u = self.real.evaluate(omega * omega, Stage::Reduced);
            let mut d = self.det_real.scaled_det(u);
            self.last_log_scale = self.det_real.log_scale();
            if self.unscaled {
                d.log_abs -= self.last_log_scale;
            }
            d
        }
    }

    /// The scaled determinant of the condensed `Ū_all` only (for comparisons).
    pub fn det_condensed(&mut self, omega: f64) -> ScaledDet<f64> {
        self.real_evaluations += 1;
        let u = self.real.evaluate(omega * omega, Stage::Reduced);
        self.det_real.scaled_det(u)
    }

    /// The scaled determinant of the stacked matrix only, with the sign of `Ū_all`.
    pub fn det_stacked(&mut self, omega: f64) -> ScaledDet<f64> {
        self.real_evaluations += 1;
        self.stacked_det(omega)
    }

    /// The stacked determinant (sparse LU), with the sign of `Ū_all`.
    pub(super) fn stacked_det(&mut self, omega: f64) -> ScaledDet<f64> {
        self.ensure_stacked_real();
        let n = self.stacked_real.size();
        let t = self.stacked_real.evaluate_triplets(omega * omega);
        let mut d = self.sparse_real.scaled_det(n, t);
        d.phase *= self.stacked_sign;
        self.last_log_scale = self.sparse_real.log_scale();
        if self.unscaled {
            d.log_abs -= self.last_log_scale;
        }
        d
    }

    /// `x` with `S(ω)·x = b` for the stacked matrix `S` (sparse LU); `None` where the LU is
    /// exactly singular.
    pub(crate) fn stacked_solve(&mut self, omega: f64, b: &DMatrix<f64>) -> Option<DMatrix<f64>> {
        self.ensure_stacked_real();
        let n = self.stacked_real.size();
        let t = self.stacked_real.evaluate_triplets(omega * omega);
        self.sparse_real.solve(n, t, b)
    }

    /// The nonzeros of the stacked matrix at real `ω` (a position may repeat: its values add).
    pub(crate) fn stacked_triplets(&mut self, omega: f64) -> &[(usize, usize, f64)] {
        self.ensure_stacked_real();
        self.stacked_real.evaluate_triplets(omega * omega)
    }

    /// The stacked matrix at real `ω` (a copy).
    pub fn stacked_matrix(&mut self, omega: f64) -> DMatrix<f64> {
        self.ensure_stacked_real();
        self.stacked_real.evaluate(omega * omega).clone()
    }

    /// Number of connection unknowns of the stacked matrix (they come first; the boundary
    /// unknowns follow in the reduced column order).
    pub(crate) fn stacked_connections(&self) -> usize {
        self.stacked_real.connections()
    }

    /// The coarse `Δ` of the scan grid, with an error where it is not a number (overflow of
    /// the transfer matrices far beyond the useful range).
    pub(super) fn det_coarse_checked(&mut self, omega: f64) -> Result<ScaledDet<f64>, SolveError> {
        let d = self.det_coarse(omega);
        if d.phase.is_finite() && !d.log_abs.is_nan() && d.log_abs != f64::INFINITY {
            Ok(d)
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
        // Only the phase is used (the count): the condensed matrix serves up to COARSE_GROWTH.
        let limit = COARSE_GROWTH;
        if self.growth_at(z.norm().sqrt()) > limit {
            self.ensure_stacked_complex();
            let n = self.stacked_complex.size();
            let t = self.stacked_complex.evaluate_triplets(z);
            let mut d = self.sparse_complex.scaled_det(n, t);
            d.phase *= Complex::new(self.stacked_sign, 0.0);
            d
        } else {
            let u = self.complex.evaluate(z, Stage::Reduced);
            self.det_complex.scaled_det(u)
        }
    }

    /// The reduced matrix `Ū_all` at real `ω` (a copy).
    pub fn reduced_matrix(&mut self, omega: f64) -> DMatrix<f64> {
        self.real.evaluate(omega * omega, Stage::Reduced).clone()
    }

    /// The condensed real evaluator (its reduced column map gives the boundary unknowns' order).
    pub(crate) fn evaluator(&mut self) -> &mut Evaluator<f64> {
        &mut self.real
    }

    /// Singular values (descending) of the equilibrated `Ū(ω)` (of the stacked matrix where
    /// [`uses_stacked`](Self::uses_stacked)); the null-space dimensions agree.
    pub(crate) fn singular_values(&mut self, omega: f64) -> Vec<f64> {
        let stacked = self.uses_stacked(omega.abs());
        self.singular_values_of(omega, stacked)
    }

    /// The null-space dimension of the condensed `Ū(ω)` where its growth is at most
    /// [`COARSE_GROWTH`] (a guess of a root's multiplicity, which the count then checks: the
    /// small SVD in place of the stacked matrix's); `None` above.
    pub(super) fn condensed_nullity(&mut self, omega: f64) -> Option<usize> {
        (self.growth_at(omega.abs()) <= COARSE_GROWTH).then(|| nullity_of(&self.singular_values_of(omega, false)))
    }

    /// [`singular_values`](Self::singular_values) of the stacked or the condensed matrix.
    fn singular_values_of(&mut self, omega: f64, stacked: bool) -> Vec<f64> {
        self.real_evaluations += 1;
        let mut eq = if stacked {
            self.ensure_stacked_real();
            self.stacked_real.evaluate(omega * omega).clone()
        } else {
            self.real.evaluate(omega * omega, Stage::Reduced).clone()
        };
        // Balanced to convergence, not once as for the determinant: one pass leaves singular
        // values far below the largest that are only units (see `balance`).
        balance(&mut eq);
        // Bounded: nalgebra's `singular_values` iterates without limit, forever on a matrix
        // with non-finite entries (axial forces far outside a physical range). NaN where it
        // fails.
        let n = eq.nrows().max(eq.ncols()).max(1);
        let svd = if eq.iter().all(|v| v.is_finite()) {
            nalgebra::SVD::try_new(eq, false, false, f64::EPSILON, 100 * n)
        } else {
            None
        };
        let Some(svd) = svd else {
            return vec![f64::NAN; n];
        };
        let mut s: Vec<f64> = svd.singular_values.iter().copied().collect();
        s.sort_by(|a, b| b.total_cmp(a));
        s
    }

    /// Null-space dimension of `Ū(ω)`: singular values below [`NULLITY_TOLERANCE`] × the largest.
    pub(crate) fn nullity(&mut self, omega: f64) -> usize {
        nullity_of(&self.singular_values(omega))
    }
}

/// The null-space dimension of descending singular values: those below [`NULLITY_TOLERANCE`]
/// × the largest, cut at the widest gap among them. (Far above the part's frequency scale the
/// equilibrated stacked matrix has singular values far below the largest that are not null:
/// `[…, 3e-8, 1e-10, 2.5e-11, 2.5e-11, 0, 0]` relative at a double root, whose null space is
/// the two zeros; the count checks what this says.) Values below [`ROUNDING_NULL`] × the
/// largest are null in any case.
/// Relative singular value below which a value is null whatever the gaps: about 500 ulps.
const ROUNDING_NULL: f64 = 1e-13;

pub(super) fn nullity_of(s: &[f64]) -> usize {
    let max = s.first().copied().unwrap_or(0.0);
    let below = s.iter().filter(|&&v| v <= NULLITY_TOLERANCE * max).count();
    // Values at rounding level are null whatever the gaps among them (the rigid-body pair of
    // a free structure at ω = 0 can sit at 1e-14 and 1e-30).
    let null = s.iter().filter(|&&v| v <= ROUNDING_NULL * max).count();
    if below <= null {
        return below;
    }
    let tiny = max * 1e-300;
    let first = s.len() - below;
    let last = s.len() - null;
    // The ratio across the cut before index `k` (`k = first` is the tolerance's own cut).
    let ratio = |k: usize| {
        let upper = if k == 0 { max } else { s[k - 1] };
        upper.max(tiny) / s[k].max(tiny)
    };
    let cut = (first..=last.min(s.len() - 1))
        .max_by(|&a, &b| ratio(a).total_cmp(&ratio(b)).then(b.cmp(&a)))
        .unwrap_or(first);
    s.len() - cut
}

#[cfg(test)]
mod tests {
    use super::nullity_of;

    #[test]
    fn nullity_is_cut_at_the_widest_gap_below_the_tolerance() {
        // Nothing below the tolerance, one value, two values far apart.
        assert_eq!(nullity_of(&[1.0, 0.5, 1e-3]), 0);
        assert_eq!(nullity_of(&[1.0, 0.5, 1e-14]), 1);
        assert_eq!(nullity_of(&[1.0, 1e-10, 1e-11]), 2);
        // A double root far above the frequency scale (the booster at 8.55e4 rad/s): small
        // singular values that are not null, then the null space.
        let s = [1.0, 0.3, 3.2e-8, 1e-10, 2.5e-11, 2.5e-11, 0.0, 0.0];
        assert_eq!(nullity_of(&s), 2);
        // Values of one size below the tolerance: all null.
        assert_eq!(nullity_of(&[1.0, 0.2, 3e-15, 2e-15, 1e-15]), 3);
        // The rigid-body pair of a free structure at ω = 0: rounding-level values, both null.
        assert_eq!(nullity_of(&[1.0, 0.1, 1e-14, 1e-30]), 2);
        assert_eq!(nullity_of(&[]), 0);
        assert_eq!(nullity_of(&[0.0, 0.0]), 2);
    }
}
