//! The shapes of a cluster of close roots by Rayleigh–Ritz in the span of its members'
//! null vectors.

use super::*;

/// Relative gap in `λ` from a cluster's other members above which a simple member's null
/// vector comes from inverse iteration rather than the SVD: two solves leave about
/// `(10⁻¹⁴/10⁻⁶)² = 10⁻¹⁶` of a neighbour's direction in it.
const SEPARATE_GAP: f64 = 1e-6;

/// The relative residual `‖Ū x‖ / (‖Ū‖·‖x‖)` of `x` at `omega` in the equilibrated stacked
/// matrix (`x` in the unknowns of the unscaled matrix), as [`null_vectors`] measures it, by
/// [`balanced_residual`].
pub(super) fn residual_of(solver: &mut PartSolver, omega: f64, x: &DVector<f64>) -> f64 {
    let n = x.len();
    balanced_residual(n, solver.stacked_triplets(omega), x.as_slice())
}

/// The shapes of a cluster of roots `(ω, multiplicity)` (ascending), per root as many as its
/// multiplicity, by Rayleigh–Ritz in the span of every member's null vectors.
///
/// With the shapes `φ_j` of all null vectors (each at its own root, all on one quadrature),
/// `M_ij = m(φ_j, φ_i)` and `K_ij = k(φ_j, φ_i)` are the weak form's mass and stiffness forms
/// ([`Forms`]; docs/theory.md §9.6), and the Ritz vectors are the eigenvectors of the small
/// pencil `K·c = μ·M·c`. With `M = LLᵀ` it is the matrix `A = L⁻¹KL⁻ᵀ`, symmetric but for
/// rounding where the part is self-adjoint (no follower terms): there its eigenvectors
/// (`SymmetricEigen` of `½(A + Aᵀ)`) give `M`-orthonormal Ritz vectors, as the exact modes
/// are, whatever the gaps. With follower terms the exact modes are the right eigenvectors of the
/// non-symmetric `A`, not mass-orthogonal: in the eigenbasis `Q` of its symmetric part
/// (eigenvalues `μ_k`) the antisymmetric part is `E = Qᵀ·½(A − Aᵀ)·Q`, and the eigenvector of
/// `Λ + E` at `μ_k` is the fixed point `x_k = 1`, `x_l = (E·x)_l / (μ_k + (E·x)_k − μ_l)` for
/// the `l` outside `k`'s root (Rayleigh–Schrödinger; a repeated root keeps the symmetric
/// part's orthonormal basis, in which `E` vanishes for an exact eigenspace). Its
/// cross-products are then `2E_lk/(μ_k − μ_l)` to first order: the physical ones, computed
/// from `E`, not from the rounding of the gaps. The members keep their certified roots.
///
/// `None` (the caller falls back to [`mode_shapes`]) if a member's Rayleigh quotient is
/// farther than [`RITZ_CONSISTENCY`] from its root (the forms are not accurate enough), `M` is
/// not positive definite, the fixed point does not contract (`Σ_m|E_lm| ≥ ½|μ_k − μ_l|`: roots
/// about to meet), a Ritz value is farther from its root than from any other member, or a Ritz
/// vector's residual exceeds [`RITZ_CONSISTENCY`].
pub(super) fn cluster_shapes(
    model: &ValidModel,
    solver: &mut PartSolver,
    group: &[(f64, usize)],
    points: usize,
) -> Option<Vec<Vec<ModeShape>>> {
    let top = group.iter().map(|g| g.0).fold(0.0, f64::max);
    // One layout of the stacked unknowns for every member.
    solver.design_for(top);
    let mut basis: Vec<(DVector<f64>, Forms)> = Vec::new();
    let mut owner = Vec::new();
    for (g, &(w, m)) in group.iter().enumerate() {
        // A simple member at least `SEPARATE_GAP` from the others: its null vector by inverse
        // iteration (two sparse solves; the other members' directions are damped by
        // `σ_min/σ ≲ ε/gap` per solve), the dense SVD otherwise or where its residual is
        // above `INVERSE_ITERATION_RESIDUAL`.
        let separate = group
            .iter()
            .filter(|o| o.0 != w)
            .all(|o| (o.0 * o.0 - w * w).abs() >= SEPARATE_GAP * w * w);
        let iterated = if m == 1 && separate {
            isolated_null_vector(solver, w).filter(|(_, r)| *r <= INVERSE_ITERATION_RESIDUAL)
        } else {
            None
        };
        let (vectors, residual) = match iterated {
            Some((v, r)) => (vec![v], r),
            None => null_vectors(solver, w, m),
        };
        for v in vectors {
            let (_, forms, scale) = shape_from(model, solver, w, top, &v, points, residual);
            basis.push((v * scale, forms));
            owner.push(g);
        }
    }
    let p = basis.len();
    let mass = DMatrix::from_fn(p, p, |i, j| basis[j].1.mass_product(&basis[i].1));
    let stiff = DMatrix::from_fn(p, p, |i, j| basis[j].1.stiffness_product(&basis[i].1));
    // The forms' accuracy: each shape's Rayleigh quotient against its certified root.
    let consistency = (0..p)
        .map(|i| {
            let lambda = group[owner[i]].0 * group[owner[i]].0;
            (stiff[(i, i)] / mass[(i, i)] - lambda).abs() / lambda
        })
        .fold(0.0, f64::max);
    if consistency.is_nan() || consistency > RITZ_CONSISTENCY {
        return None;
    }
    let l = mass.clone().cholesky()?.l();
    // A = L⁻¹·K·L⁻ᵀ: the eigenvectors of its symmetric part.
    let l_inv = l.clone().try_inverse()?;
    let a_sym = &l_inv * ((&stiff + stiff.transpose()) * 0.5) * l_inv.transpose();
    let (values, vectors) = jacobi_eigen((&a_sym + a_sym.transpose()) * 0.5);
    let mut order: Vec<usize> = (0..p).collect();
    order.sort_by(|&i, &j| values[i].total_cmp(&values[j]));
    let mu: Vec<f64> = order.iter().map(|&i| values[i]).collect();
    let q = DMatrix::from_fn(p, p, |r, c| vectors[(r, order[c])]);
    // The Ritz values in ascending order belong to the members in ascending order.
    let block: Vec<usize> = owner.clone();
    for (k, &b) in block.iter().enumerate() {
        let lambda = group[b].0 * group[b].0;
        let d = (mu[k] - lambda).abs();
        if group
            .iter()
            .enumerate()
            .any(|(g, r)| g != b && (mu[k] - r.0 * r.0).abs() < d)
        {
            return None;
        }
    }
    let mut x = DMatrix::<f64>::identity(p, p);
    // With follower terms, the antisymmetric part in that eigenbasis, `E = T·½(K − Kᵀ)·Tᵀ` with
    // `T = Qᵀ·L⁻¹`, where it is resolved: above its rounding, `RESOLVED_ASYMMETRY·u` times the
    // magnitudes of the forms' terms carried by `|T|` (an entry below it is taken as zero: the
    // exact modes' cross-product it would give is below what the forms can show).
    let e = if solver.has_followers() {
        let t = q.transpose() * &l_inv;
        let t_abs = t.abs();
        let noise = DMatrix::from_fn(p, p, |i, j| {
            0.5 * RESOLVED_ASYMMETRY
                * f64::EPSILON
                * (basis[j].1.stiffness_magnitude(&basis[i].1) + basis[i].1.stiffness_magnitude(&basis[j].1))
        });
        let raw = &t * ((&stiff - stiff.transpose()) * 0.5) * t.transpose();
        let bound = &t_abs * noise * t_abs.transpose();
        let mut e = DMatrix::from_fn(p, p, |i, j| {
            if raw[(i, j)].abs() > bound[(i, j)] {
                raw[(i, j)]
            } else {
                0.0
            }
        });
        // Exactly antisymmetric.
        e = (&e - e.transpose()) * 0.5;
        Some(e)
    } else {
        None
    };
    if let Some(e) = e.filter(|e| e.iter().any(|&v| v != 0.0)) {
        for k in 0..p {
            let outside: Vec<usize> = (0..p).filter(|&l| block[l] != block[k]).collect();
            let contraction = outside
                .iter()
                .map(|&l| e.row(l).iter().map(|v| v.abs()).sum::<f64>() / (mu[k] - mu[l]).abs())
                .fold(0.0, f64::max);
            if contraction.is_nan() || contraction >= 0.5 {
                return None;
            }
            let mut xk = DVector::<f64>::zeros(p);
            xk[k] = 1.0;
            for _ in 0..60 {
                let ex = &e * &xk;
                let shifted = mu[k] + ex[k];
                let mut next = DVector::<f64>::zeros(p);
                next[k] = 1.0;
                for &l in &outside {
                    next[l] = ex[l] / (shifted - mu[l]);
                }
                let change = (&next - &xk).amax();
                xk = next;
                if change <= 1e-17 {
                    break;
                }
            }
            x.set_column(k, &xk);
        }
    }
    // Coefficients in the shapes φ_j: c = L⁻ᵀ·Q·x.
    let c = l.transpose().solve_upper_triangular(&(&q * &x))?;
    let mut out: Vec<Vec<ModeShape>> = vec![Vec::new(); group.len()];
    for k in 0..p {
        let w = group[block[k]].0;
        let mut v = DVector::<f64>::zeros(basis[0].0.len());
        for (j, (vj, _)) in basis.iter().enumerate() {
            v += vj * c[(j, k)];
        }
        let residual = residual_of(solver, w, &v);
        if residual.is_nan() || residual > RITZ_CONSISTENCY {
            // The forms' error rotated this Ritz vector off its root by more than the budget
            // (a cluster wide enough for the null vectors' own mass cross-products, about
            // their residual over the gap, to be small).
            return None;
        }
        out[block[k]].push(shape_from(model, solver, w, w, &v, points, residual).0);
    }
    Some(out)
}

/// Largest relative difference between a member's Rayleigh quotient `K_ii/M_ii` and its
/// certified root for which a cluster's Ritz vectors are kept. An error `δ` of the forms
/// rotates the Ritz vectors by `δ/g` within a cluster of relative gap `g`, which costs them a
/// residual of about `δ`: measured `δ ≤ 4·10⁻¹¹` on the booster clusters below 350 rad/s, but
/// `10⁻⁸` at 1800 rad/s (`mstmm-fuzz/tests/high_modes.rs`, modes 41 and 42, where the Ritz
/// vectors' residual was `7·10⁻¹⁰` against `1.5·10⁻¹⁵` of the null vectors). Above it the
/// shapes are the null vectors one by one.
pub(super) const RITZ_CONSISTENCY: f64 = 1e-10;

/// How many times the unit roundoff times the magnitudes of its terms an antisymmetric entry
/// `K_ij − K_ji` of a cluster's stiffness must be to count as resolved. Measured on the
/// booster clusters with thrust (`mstmm-fuzz/tests/clusters.rs`): 4 to 12 where the exact
/// asymmetry is far below the rounding (spreads ε = 10⁻⁶, 10⁻⁹: the cross-products of the exact
/// modes are `O(ε²)`), `1.6·10⁴` to `2.7·10⁹` where it is physical (ε = 10⁻³, cross-products up
/// to `5·10⁻⁶`, as the FE oracle's right eigenvectors give).
pub(super) const RESOLVED_ASYMMETRY: f64 = 1000.0;

/// Eigenvalues and orthonormal eigenvectors (columns) of the symmetric matrix `a` by cyclic
/// Jacobi rotations (Rutishauser's formulas), swept until every off-diagonal entry is below
/// `ε·√|a_ii·a_jj|` or underflows. Unlike a QR iteration after a tridiagonal reduction, it
/// keeps the small off-diagonal entries of a nearly diagonal matrix with their relative
/// accuracy, so that the eigenvectors of close eigenvalues are as accurate as the entries
/// allow (Demmel & Veselić 1992); the matrices here are a cluster's size.
pub(super) fn jacobi_eigen(mut a: DMatrix<f64>) -> (Vec<f64>, DMatrix<f64>) {
    let n = a.nrows();
    let mut v = DMatrix::<f64>::identity(n, n);
    for _sweep in 0..100 {
        let mut rotated = false;
        for p in 0..n {
            for q in p + 1..n {
                let apq = a[(p, q)];
                if apq == 0.0 || apq.abs() <= f64::EPSILON * (a[(p, p)] * a[(q, q)]).abs().sqrt() * 1e-3 {
                    continue;
                }
                rotated = true;
                // t = tan φ of the rotation that zeroes a_pq, the smaller root.
                let theta = (a[(q, q)] - a[(p, p)]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (a[(k, p)], a[(k, q)]);
                    a[(k, p)] = c * akp - s * akq;
                    a[(k, q)] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[(p, k)], a[(q, k)]);
                    a[(p, k)] = c * apk - s * aqk;
                    a[(q, k)] = s * apk + c * aqk;
                }
                for k in 0..n {
                    let (vkp, vkq) = (v[(k, p)], v[(k, q)]);
                    v[(k, p)] = c * vkp - s * vkq;
                    v[(k, q)] = s * vkp + c * vkq;
                }
            }
        }
        if !rotated {
            break;
        }
    }
    ((0..n).map(|i| a[(i, i)]).collect(), v)
}
