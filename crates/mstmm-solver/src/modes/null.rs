//! The null vectors of the stacked matrix at a root: the SVD of the equilibrated matrix, or
//! inverse iteration with the sparse LU at an isolated simple root.

use super::*;

/// The `count` null vectors of the stacked matrix at `omega` (right singular vectors of the
/// equilibrated matrix, column scaling undone), and the relative residual.
pub(super) fn null_vectors(solver: &mut PartSolver, omega: f64, count: usize) -> (Vec<DVector<f64>>, f64) {
    solver.design_for(omega);
    let mut a = solver.stacked_matrix(omega);
    let n = a.ncols();
    let col_scale = balance(&mut a);
    let svd = a.clone().svd(false, true);
    let v_t = svd.v_t.expect("requested V");
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]));
    let smax = svd.singular_values.max();
    let mut out = Vec::new();
    let mut residual: f64 = 0.0;

    for &k in order.iter().take(count.max(1)) {
        let y = v_t.row(k).transpose();
        residual = residual.max((&a * &y).norm() / smax.max(1e-300));
        // A = R·S·D⁻¹ with column scales D: the null vector of S is x = D⁻¹·y.
        out.push(DVector::from_iterator(n, (0..n).map(|j| y[j] / col_scale[j])));
    }
    (out, residual)
}

/// The null vector of the stacked matrix at a simple root `omega` that no other root comes
/// within [`RITZ_GAP`] of, by inverse iteration with the sparse LU (two solves from a fixed
/// start: at a root the matrix is singular to rounding, so each solve leaves about
/// `σ_min/σ_{n−1}` of the other directions), and its relative residual as [`null_vectors`]
/// measures it, but over the nonzeros ([`balanced_residual`]: fewer balancing passes, and a
/// lower bound of the largest singular value for `‖Ū‖`, so that the residual is not
/// understated). `None` where the LU is
/// exactly singular. (Inside a cluster the other members' directions have singular values
/// near the rounding too, and inverse iteration mixes them: there the SVD serves.)
pub(super) fn isolated_null_vector(solver: &mut PartSolver, omega: f64) -> Option<(DVector<f64>, f64)> {
    solver.design_for(omega);
    let n = solver.stacked().size();
    let mut x = DMatrix::from_fn(n, 1, |i, _| 1.0 + ((i * 7919 + 13) % 97) as f64 / 97.0);
    for _ in 0..2 {
        x = solver.stacked_solve(omega, &x)?;
        let norm = x.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return None;
        }
        x /= norm;
    }
    let x = DVector::from_iterator(n, x.iter().copied());
    let residual = balanced_residual(n, solver.stacked_triplets(omega), x.as_slice());
    Some((x, residual))
}

/// Relative residual above which [`isolated_null_vector`]'s vector is not used (the SVD's
/// is then computed instead).
pub(super) const INVERSE_ITERATION_RESIDUAL: f64 = 1e-12;
