//! Mode shapes: the null vectors of `Ū_all` at a root, every boundary state recovered, the
//! states propagated through the tree, and `Y, Θ, M, Q` sampled along every beam.

use crate::det::balance;
use crate::part::PartSolver;
use mstmm_compiler::Stage;
use mstmm_elements::{BeamSegment, PointElement};
use mstmm_topology::{ComponentKind, Upstream, ValidModel};
use nalgebra::{DMatrix, DVector, Vector4};

/// `Y, Θ, M, Q` sampled along one beam.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BeamShape {
    /// Beam name.
    pub beam: String,
    /// Positions from the beam's start, m (a point where `M` or `Q` jumps appears twice).
    pub x: Vec<f64>,
    /// Displacement.
    pub y: Vec<f64>,
    /// Rotation.
    pub theta: Vec<f64>,
    /// Bending moment.
    pub m: Vec<f64>,
    /// Shear force.
    pub q: Vec<f64>,
}

/// A mode shape of the whole model.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ModeShape {
    /// Angular frequency, rad/s.
    pub omega: f64,
    /// Every beam of the model (beams of other parts are at rest).
    pub beams: Vec<BeamShape>,
    /// Relative residual `‖Ū v‖ / (‖Ū‖·‖v‖)` of the null vector (equilibrated matrix).
    pub residual: f64,
    /// The generalised mass `Σ∫ m̄ Y² dx + Σ (m Y² + J Θ²)` before normalisation.
    pub modal_mass: f64,
}

impl ModeShape {
    /// The same shape scaled so that its largest displacement `|Y|` is 1 (its sign kept),
    /// instead of the default unit generalised mass; its generalised mass is then `1/Y_peak²`, with
    /// `Y_peak` the largest displacement of the mass-normalised shape.
    pub fn normalised_to_peak(&self) -> ModeShape {
        let peak = self
            .beams
            .iter()
            .flat_map(|b| &b.y)
            .fold(0.0_f64, |a, &y| if y.abs() > a.abs() { y } else { a });
        // The magnitude only: the sign is the shape's own (the sign rule of `Solver::mode_shape`;
        // with two tied peaks the one found first here is decided by rounding).
        let k = if peak != 0.0 { 1.0 / peak.abs() } else { 1.0 };
        let mut out = self.clone();
        for b in out.beams.iter_mut() {
            for v in
                b.y.iter_mut()
                    .chain(b.theta.iter_mut())
                    .chain(b.m.iter_mut())
                    .chain(b.q.iter_mut())
            {
                *v *= k;
            }
        }
        out
    }
}

/// A beam piece with its state at `x0`.
struct PieceState {
    beam: usize,
    x0: f64,
    x1: f64,
    /// States at the piece's ends and sub-piece nodes, ascending in `x`.
    nodes: Vec<(f64, Vector4<f64>)>,
    segments: Vec<BeamSegment>,
    /// The thrust `T` of a follower force at `x0` (inertial axial model), if any.
    follower: Option<f64>,
}

/// The `count` null vectors of the stacked matrix at `omega` (right singular vectors of the
/// equilibrated matrix, column scaling undone), and the relative residual.
fn null_vectors(solver: &mut PartSolver, omega: f64, count: usize) -> (Vec<DVector<f64>>, f64) {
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
/// measures it, with the largest column norm of the equilibrated matrix (at most its largest
/// singular value) for `‖Ū‖`, so that the residual is not understated. `None` where the LU is
/// exactly singular. (Inside a cluster the other members' directions have singular values
/// near the rounding too, and inverse iteration mixes them: there the SVD serves.)
fn isolated_null_vector(solver: &mut PartSolver, omega: f64) -> Option<(DVector<f64>, f64)> {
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
    let mut a = solver.stacked_matrix(omega);
    let col_scale = balance(&mut a);
    let y = DVector::from_iterator(n, (0..n).map(|j| x[j] * col_scale[j]));
    let largest_column = a.column_iter().map(|c| c.norm()).fold(0.0_f64, f64::max);
    let residual = (&a * &y).norm() / (largest_column.max(1e-300) * y.norm().max(1e-300));
    Some((x, residual))
}

/// Relative residual above which [`isolated_null_vector`]'s vector is not used (the SVD's
/// is then computed instead).
const INVERSE_ITERATION_RESIDUAL: f64 = 1e-12;

/// Relative gap in `λ = ω²` below which neighbouring roots form a cluster whose shapes are
/// computed together ([`cluster_shapes`]). A null vector of `T` at a root `g` (relative) away
/// from the next carries about `u·κ/g` of that root's shape (`u` the unit roundoff, `κ` how much
/// the rounding of `T` exceeds `u·‖T‖`; measured `κ ≈ 2·10³` on the booster clusters of
/// `mstmm-fuzz/tests/clusters.rs`, whose members at `g = 10⁻³` had mass cross-products of
/// `3.5·10⁻¹⁰`), so below `g = 10⁻²` the shapes computed one by one can be `10⁻¹¹` from
/// mass-orthogonal; above it they are as good as the cluster's (which costs a null vector of
/// every member per cluster).
pub(crate) const RITZ_GAP: f64 = 1e-2;

/// The shapes of the root at `omega` of `solver`'s part (as many as `multiplicity`): those of
/// its cluster ([`cluster_shapes`]) when the last solve put other roots within [`RITZ_GAP`] of
/// it, else [`mode_shapes`]. The last cluster's shapes are kept, so that asking for every
/// member costs one computation.
pub(crate) fn root_shapes(
    model: &ValidModel,
    solver: &mut PartSolver,
    omega: f64,
    multiplicity: usize,
    points: usize,
) -> Vec<ModeShape> {
    let group = cluster_of(solver, omega);
    if group.len() == 1 && multiplicity == 1 {
        if let Some((v, residual)) = isolated_null_vector(solver, omega) {
            if residual <= INVERSE_ITERATION_RESIDUAL {
                return vec![shape_from(model, solver, omega, omega, &v, points, residual).0];
            }
        }
    }
    if group.len() < 2 {
        if multiplicity < 2 {
            return mode_shapes(model, solver, omega, multiplicity, points);
        }
        // A repeated root (the rigid pair at ω = 0): its basis is computed once for all its
        // copies.
        let key = vec![omega];
        if let Some((kk, pts, shapes)) = &solver.cluster_shapes {
            if *kk == key && *pts == points {
                return shapes[0].clone();
            }
        }
        let shapes = mode_shapes(model, solver, omega, multiplicity, points);
        solver.cluster_shapes = Some((key, points, vec![shapes.clone()]));
        return shapes;
    }
    let key: Vec<f64> = group.iter().map(|g| g.0).collect();
    let Some(k) = key.iter().position(|&w| w == omega) else {
        return mode_shapes(model, solver, omega, multiplicity, points);
    };
    if let Some((kk, pts, shapes)) = &solver.cluster_shapes {
        if *kk == key && *pts == points {
            return shapes[k].clone();
        }
    }
    match cluster_shapes(model, solver, &group, points) {
        Some(all) => {
            let out = all[k].clone();
            solver.cluster_shapes = Some((key, points, all));
            out
        }
        None => mode_shapes(model, solver, omega, multiplicity, points),
    }
}

/// The stable roots `(ω, multiplicity)` of the last solve that are chained to the root at
/// `omega` by relative gaps in `λ` below [`RITZ_GAP`], ascending (empty if `omega` is not a
/// positive root of it).
fn cluster_of(solver: &PartSolver, omega: f64) -> Vec<(f64, usize)> {
    let mut roots: Vec<(f64, usize)> = solver
        .roots
        .iter()
        .filter(|r| r.is_stable() && !r.rigid_body && r.omega > 0.0)
        .map(|r| (r.omega, r.multiplicity))
        .collect();
    roots.sort_by(|a, b| a.0.total_cmp(&b.0));
    let Some(k) = roots.iter().position(|r| r.0 == omega) else {
        return Vec::new();
    };
    let close = |a: f64, b: f64| (b * b - a * a) < RITZ_GAP * b * b;
    let (mut lo, mut hi) = (k, k);
    while lo > 0 && close(roots[lo - 1].0, roots[lo].0) {
        lo -= 1;
    }
    while hi + 1 < roots.len() && close(roots[hi].0, roots[hi + 1].0) {
        hi += 1;
    }
    roots[lo..=hi].to_vec()
}

/// The relative residual `‖Ū x‖ / (‖Ū‖·‖x‖)` of `x` at `omega` in the equilibrated stacked
/// matrix (`x` in the unknowns of the unscaled matrix), as [`null_vectors`] measures it.
fn residual_of(solver: &mut PartSolver, omega: f64, x: &DVector<f64>) -> f64 {
    let mut a = solver.stacked_matrix(omega);
    let col_scale = balance(&mut a);
    let y = DVector::from_iterator(x.len(), (0..x.len()).map(|j| x[j] * col_scale[j]));
    let smax = a.singular_values().max();
    (&a * &y).norm() / (smax.max(1e-300) * y.norm().max(1e-300))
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
fn cluster_shapes(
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
        let (vectors, residual) = null_vectors(solver, w, m);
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
const RITZ_CONSISTENCY: f64 = 1e-10;

/// How many times the unit roundoff times the magnitudes of its terms an antisymmetric entry
/// `K_ij − K_ji` of a cluster's stiffness must be to count as resolved. Measured on the
/// booster clusters with thrust (`mstmm-fuzz/tests/clusters.rs`): 4 to 12 where the exact
/// asymmetry is far below the rounding (spreads ε = 10⁻⁶, 10⁻⁹: the cross-products of the exact
/// modes are `O(ε²)`), `1.6·10⁴` to `2.7·10⁹` where it is physical (ε = 10⁻³, cross-products up
/// to `5·10⁻⁶`, as the FE oracle's right eigenvectors give).
const RESOLVED_ASYMMETRY: f64 = 1000.0;

/// Eigenvalues and orthonormal eigenvectors (columns) of the symmetric matrix `a` by cyclic
/// Jacobi rotations (Rutishauser's formulas), swept until every off-diagonal entry is below
/// `ε·√|a_ii·a_jj|` or underflows. Unlike a QR iteration after a tridiagonal reduction, it
/// keeps the small off-diagonal entries of a nearly diagonal matrix with their relative
/// accuracy, so that the eigenvectors of close eigenvalues are as accurate as the entries
/// allow (Demmel & Veselić 1992); the matrices here are a cluster's size.
fn jacobi_eigen(mut a: DMatrix<f64>) -> (Vec<f64>, DMatrix<f64>) {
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

/// Mode shapes of `solver`'s part at `omega` (as many as `multiplicity`), sampled with about
/// `points` points per beam, mass-normalised.
pub(crate) fn mode_shapes(
    model: &ValidModel,
    solver: &mut PartSolver,
    omega: f64,
    multiplicity: usize,
    points: usize,
) -> Vec<ModeShape> {
    let (vectors, residual) = null_vectors(solver, omega, multiplicity);
    if vectors.len() < 2 {
        return vectors
            .iter()
            .map(|v| shape_from(model, solver, omega, omega, v, points, residual).0)
            .collect();
    }
    // A repeated root: a mass-orthonormal basis of its null space. At ω = 0 with two rigid-body
    // modes, the first is the pure translation (no rotation anywhere: the combination with
    // Θ = 0 where the shapes rotate most) and the second, mass-orthogonal to it, the rotation
    // about the centre of mass.
    let first: Vec<(ModeShape, Forms, f64)> = vectors
        .iter()
        .map(|v| shape_from(model, solver, omega, omega, v, points, residual))
        .collect();
    let mut basis: Vec<(DVector<f64>, Vec<f64>)> = vectors
        .iter()
        .zip(&first)
        .map(|(v, (_, f, s))| (v * *s, f.mass.clone()))
        .collect();
    if omega == 0.0 && basis.len() == 2 {
        let theta = |sh: &ModeShape| {
            sh.beams
                .iter()
                .flat_map(|b| b.theta.iter().copied())
                .collect::<Vec<f64>>()
        };
        let (t0, t1) = (theta(&first[0].0), theta(&first[1].0));
        let k = (0..t0.len())
            .max_by(|&i, &j| (t0[i].hypot(t1[i])).total_cmp(&t0[j].hypot(t1[j])))
            .unwrap_or(0);
        let (a, b) = (t1.get(k).copied().unwrap_or(0.0), -t0.get(k).copied().unwrap_or(0.0));
        if a != 0.0 || b != 0.0 {
            let combine = |x: &(DVector<f64>, Vec<f64>), y: &(DVector<f64>, Vec<f64>), p: f64, q: f64| {
                (
                    &x.0 * p + &y.0 * q,
                    x.1.iter().zip(&y.1).map(|(u, w)| p * u + q * w).collect::<Vec<f64>>(),
                )
            };
            let translation = combine(&basis[0], &basis[1], a, b);
            let other = if a.abs() >= b.abs() {
                basis[1].clone()
            } else {
                basis[0].clone()
            };
            basis = vec![translation, other];
        }
    }
    // Modified Gram–Schmidt in the mass inner product.
    let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(u, w)| u * w).sum::<f64>();
    let mut ortho: Vec<(DVector<f64>, Vec<f64>)> = Vec::new();
    for (mut v, mut mv) in basis {
        for (u, mu) in &ortho {
            let c = dot(&mv, mu);
            v -= u * c;
            mv.iter_mut().zip(mu).for_each(|(x, y)| *x -= c * y);
        }
        let n = dot(&mv, &mv).sqrt();
        if n > 0.0 {
            v /= n;
            mv.iter_mut().for_each(|x| *x /= n);
        }
        ortho.push((v, mv));
    }
    ortho
        .iter()
        .map(|(v, _)| shape_from(model, solver, omega, omega, v, points, residual).0)
        .collect()
}

/// The quadrature entries of one shape for the bilinear forms of the weak form
/// (docs/theory.md §9.8): `m(u, v) = mass_u · mass_v` and
/// `k(u, v) = Σ_q w_q·stiff_u[q]·stiff_v[q] + Σ_p f_p·Θ_u(x_p)·Y_v(x_p)` (`u` the trial shape,
/// `v` the test shape), so that `k(Y, v) = λ·m(Y, v)` for every test shape `v` when `Y` is an
/// eigenfunction at `λ`. The weights are those of the quadrature, the same for every shape
/// computed with the same quadrature frequency.
#[derive(Debug, Clone)]
struct Forms {
    /// `√(w·m̄)·Y` at the Gauss points, `√m·Y` and `√J·Θ` at the lumped masses.
    mass: Vec<f64>,
    /// `M` at the Gauss points (weight `w/EI`), `Θ` there (weight `w·S`), `Y` at the ground
    /// springs (weight `K`), `Θ` at the rotational ground springs (weight `k`), `Y_a − Y_b` of
    /// the springs between beams (weight `K`).
    stiff: Vec<f64>,
    /// The weights of `stiff` (signed: `S < 0` in compression).
    stiff_w: Vec<f64>,
    /// `Θ` at the ends of every segment.
    end_theta: Vec<f64>,
    /// `Y` at the ends of every segment.
    end_y: Vec<f64>,
    /// The weights of the end terms: `+S` at a segment's start, `−S` at its end.
    end_w: Vec<f64>,
}

impl Forms {
    /// `m(u, v)`.
    fn mass_product(&self, other: &Forms) -> f64 {
        self.mass.iter().zip(&other.mass).map(|(a, b)| a * b).sum()
    }

    /// `k(u, v)` with `self = u` (trial), `test = v`: the symmetric part
    /// `Σ∫(EI·Y_u''·Y_v'' + S·Y_u'·Y_v') + springs`, and the segment-end terms
    /// `−Σ_seg [S·Θ_u·Y_v]` from integrating `−S·Y''·v` by parts on each segment, which sum to
    /// the follower terms `ΔS·Θ_u·Y_v` where `S` jumps and `∓S·Θ_u·Y_v` at free beam ends
    /// (zero where `Y` or `Θ` is held).
    fn stiffness_product(&self, test: &Forms) -> f64 {
        let sym: f64 = self
            .stiff_w
            .iter()
            .zip(self.stiff.iter().zip(&test.stiff))
            .map(|(w, (a, b))| w * a * b)
            .sum();
        let ends: f64 = self
            .end_w
            .iter()
            .zip(self.end_theta.iter().zip(&test.end_y))
            .map(|(w, (t, y))| w * t * y)
            .sum();
        sym + ends
    }

    /// [`stiffness_product`](Self::stiffness_product) with every term by its magnitude: the
    /// scale of its rounding.
    fn stiffness_magnitude(&self, test: &Forms) -> f64 {
        let sym: f64 = self
            .stiff_w
            .iter()
            .zip(self.stiff.iter().zip(&test.stiff))
            .map(|(w, (a, b))| (w * a * b).abs())
            .sum();
        let ends: f64 = self
            .end_w
            .iter()
            .zip(self.end_theta.iter().zip(&test.end_y))
            .map(|(w, (t, y))| (w * t * y).abs())
            .sum();
        sym + ends
    }
}

/// The state of piece `p` at `x`, transferred from the nearest node (piece end or sub-piece
/// node) with the matrix of the segment that holds the interval.
fn piece_state(p: &PieceState, x: f64, w2: f64) -> Vector4<f64> {
    let i = p.nodes.partition_point(|nd| nd.0 < x).min(p.nodes.len() - 1);
    let (a, b) = if i == 0 {
        (0, 1.min(p.nodes.len() - 1))
    } else {
        (i - 1, i)
    };
    let near = if (x - p.nodes[a].0).abs() <= (p.nodes[b].0 - x).abs() {
        a
    } else {
        b
    };
    transfer_along(&p.segments, p.x0, p.nodes[near].0, x, w2, p.nodes[near].1)
}

/// The shape of the null vector `v`, mass-normalised, with its quadrature entries ([`Forms`],
/// of the normalised shape: the mass inner product of two shapes is the dot product of their
/// mass vectors), and the factor `s` of the normalisation (the shape is that of `s·v`). The
/// quadrature is sized for `quad_omega` (≥ `omega`), so that shapes computed with the same
/// `quad_omega` share their quadrature points.
fn shape_from(
    model: &ValidModel,
    solver: &mut PartSolver,
    omega: f64,
    quad_omega: f64,
    v: &DVector<f64>,
    points: usize,
    residual: f64,
) -> (ModeShape, Forms, f64) {
    let part = solver.compiled.part.clone();
    let n_conn = solver.stacked_connections();
    // The reduced column map (static: no evaluation needed).
    let ev = solver.evaluator();
    // Boundary states: the boundary unknowns follow the connection unknowns.
    let mut bstate: Vec<Vector4<f64>> = Vec::new();
    for (b, bd) in part.boundaries.iter().enumerate() {
        let mut z = Vector4::zeros();
        for e in 0..bd.dim() {
            if let Some((col, f)) = ev.column_of(Stage::Reduced, b, e) {
                z[e] = f * v[n_conn + col];
            }
        }
        bstate.push(z);
    }
    // Output states and piece nodes from the stacked unknowns; the root component's output
    // is the root boundary.
    let n = part.components.len();
    let mut out: Vec<Vector4<f64>> = vec![Vector4::zeros(); n];
    out[0] = bstate[0];
    let mut inner: Vec<Vec<(f64, Vector4<f64>)>> = vec![Vec::new(); n];
    {
        let st = solver.stacked();
        for (c, comp) in part.components.iter().enumerate() {
            if let Some(col) = st.output_column(c) {
                for e in 0..comp.output_dim() {
                    out[c][e] = v[col + e];
                }
            }
            for node in st.piece_nodes(c) {
                inner[c].push((node.x, Vector4::from_fn(|i, _| v[node.column + i])));
            }
        }
    }
    let mut pieces = Vec::new();
    let mut point_states: Vec<(usize, Vector4<f64>)> = Vec::new();
    for (c, comp) in part.components.iter().enumerate() {
        let input = |k: usize| match comp.inputs[k] {
            Upstream::Component(i) => out[i],
            Upstream::Boundary(b) => bstate[b],
        };
        match &comp.kind {
            ComponentKind::Piece {
                beam,
                x0,
                x1,
                segments,
                direction,
            } => {
                let (z0, z1) = if *direction == mstmm_elements::Direction::Along {
                    (input(0), out[c])
                } else {
                    (out[c], input(0))
                };
                let mut nodes = vec![(*x0, z0), (*x1, z1)];
                nodes.extend(inner[c].iter().copied());
                nodes.sort_by(|a, b| a.0.total_cmp(&b.0));
                pieces.push(PieceState {
                    beam: *beam,
                    x0: *x0,
                    x1: *x1,
                    nodes,
                    segments: segments.clone(),
                    follower: part.follower_at(c).map(|f| f.thrust),
                });
            }
            ComponentKind::Point { item, .. } => point_states.push((*item, input(0))),
            _ => {}
        }
    }
    // Sample every beam and integrate the generalised mass.
    let w2 = omega * omega;
    let mut beams: Vec<BeamShape> = model
        .beams
        .iter()
        .map(|b| BeamShape {
            beam: b.name.clone(),
            x: vec![],
            y: vec![],
            theta: vec![],
            m: vec![],
            q: vec![],
        })
        .collect();
    pieces.sort_by(|a, b| (a.beam, a.x0).partial_cmp(&(b.beam, b.x0)).expect("finite"));
    let mut modal_mass = 0.0;
    let mut forms = Forms {
        mass: Vec::new(),
        stiff: Vec::new(),
        stiff_w: Vec::new(),
        end_theta: Vec::new(),
        end_y: Vec::new(),
        end_w: Vec::new(),
    };
    let wq = quad_omega.max(omega);
    for p in &pieces {
        let len = model.beams[p.beam].length;
        let n_pts = ((points as f64 * (p.x1 - p.x0) / len).ceil() as usize).max(2);
        // Every point is reached from the nearest node (piece end or sub-piece node), with the
        // matrix of the segment that holds the interval.
        let mut seg_ends = Vec::new();
        let mut xe = p.x0;
        for s in &p.segments {
            xe += s.length();
            seg_ends.push(xe);
        }
        let state_at = |x: f64| piece_state(p, x, w2);
        for i in 0..n_pts {
            let x = p.x0 + (p.x1 - p.x0) * i as f64 / (n_pts - 1) as f64;
            let z = state_at(x);
            let bs = &mut beams[p.beam];
            bs.x.push(x);
            bs.y.push(z[0]);
            bs.theta.push(z[1]);
            bs.m.push(z[2]);
            bs.q.push(z[3]);
        }
        // The forms by 5-point Gauss–Legendre on chunks of each segment with κh ≤ ¼ at the
        // quadrature frequency (κ⁴ = m̄ω²/EI; the rule's error on the products of two shapes,
        // ~(2κh)¹⁰·4·10⁻¹³, is then below 10⁻¹⁵ of the integral): `m̄·Y²` for the generalised
        // mass, `M²/EI = EI·Y''²` and `S·Θ²` for the stiffness.
        for (k, s) in p.segments.iter().enumerate() {
            let kk = (s.mass_per_length() * wq * wq / s.ei()).sqrt().sqrt();
            let chunks = ((4.0 * kk * s.length()).ceil() as usize + 1).clamp(1, 40_000);
            let h = s.length() / chunks as f64;
            let start = seg_ends[k] - s.length();
            for c in 0..chunks {
                for (t, wt) in GAUSS5 {
                    let z = state_at(start + (c as f64 + t) * h);
                    modal_mass += wt * h * s.mass_per_length() * z[0] * z[0];
                    forms.mass.push((wt * h * s.mass_per_length()).sqrt() * z[0]);
                    forms.stiff.push(z[2]);
                    forms.stiff_w.push(wt * h / s.ei());
                    forms.stiff.push(z[1]);
                    forms.stiff_w.push(wt * h * s.axial_force());
                }
            }
            // −[S·Θ·v] over the segment (the by-parts term of −S·Y''·v) in the seed's `Q` state;
            // in the `V` state the by-parts terms are `[V·v − M·v']`, which the point elements
            // and the free ends account for (docs/theory.md §9.8): none here.
            if s.shear_entry() == mstmm_elements::ShearEntry::V {
                continue;
            }
            for (x, w) in [(start, s.axial_force()), (seg_ends[k], -s.axial_force())] {
                let z = state_at(x);
                forms.end_theta.push(z[1]);
                forms.end_y.push(z[0]);
                forms.end_w.push(w);
            }
        }
    }
    // The follower thrust of the inertial model at its piece's start: the force `T·Θ` (in
    // `+y`, `V⁺ = V⁻ + T·Θ`) does the virtual work `T·Θ_u·v`, so `k(u, v)` holds `−T·Θ_u·Y_v`
    // (the FE oracle's `K[v, θ] −= T`). Checked by the Rayleigh quotients: with it the members
    // of a cluster under the inertial model reproduce their roots to 8·10⁻¹², with the opposite
    // sign to 2·10⁻² (`clusters::shapes_in_the_v_state`).
    for p in &pieces {
        if let Some(t) = p.follower {
            let z = piece_state(p, p.x0, w2);
            forms.end_theta.push(z[1]);
            forms.end_y.push(z[0]);
            forms.end_w.push(-t);
        }
    }
    for (item, z) in &point_states {
        match model.points[*item].element {
            PointElement::LumpedMass { mass, rotary_inertia } => {
                modal_mass += mass * z[0] * z[0] + rotary_inertia * z[1] * z[1];
                forms.mass.push(mass.sqrt() * z[0]);
                forms.mass.push(rotary_inertia.sqrt() * z[1]);
            }
            // §4: F = −K·Y does the virtual work −K·Y·v; C = −k·Θ the work −k·Θ·v'.
            PointElement::GroundSpring { stiffness } => {
                forms.stiff.push(z[0]);
                forms.stiff_w.push(stiffness);
            }
            PointElement::RotationalGroundSpring { stiffness } => {
                forms.stiff.push(z[1]);
                forms.stiff_w.push(stiffness);
            }
        }
    }
    // Springs between beams of this part: K·(Y_a − Y_b)·(v_a − v_b) (a rigid link, K = ∞, holds
    // Y_a = Y_b for every shape and does no work).
    let y_at = |beam: usize, x: f64| {
        let tol = 1e-9 * model.beams[beam].length;
        pieces
            .iter()
            .find(|p| p.beam == beam && p.x0 - tol <= x && x <= p.x1 + tol)
            .map(|p| piece_state(p, x, w2)[0])
    };
    for spring in &model.springs {
        let k = spring.element.stiffness();
        if let (Some(ya), Some(yb)) = (y_at(spring.a.beam, spring.a.x), y_at(spring.b.beam, spring.b.x)) {
            if k.is_finite() {
                forms.stiff.push(ya - yb);
                forms.stiff_w.push(k);
            }
        }
    }
    // Normalise: unit generalised mass, largest |Y| positive.
    let mut peak = 0.0_f64;
    for b in &beams {
        for &y in &b.y {
            if y.abs() > peak.abs() {
                peak = y;
            }
        }
    }
    let scale = if modal_mass > 0.0 { 1.0 / modal_mass.sqrt() } else { 1.0 } * if peak < 0.0 { -1.0 } else { 1.0 };
    for b in beams.iter_mut() {
        for v in
            b.y.iter_mut()
                .chain(b.theta.iter_mut())
                .chain(b.m.iter_mut())
                .chain(b.q.iter_mut())
        {
            *v *= scale;
        }
        if b.x.is_empty() {
            // A beam of another part: at rest.
            let len = model
                .beams
                .iter()
                .find(|m| m.name == b.beam)
                .map(|m| m.length)
                .unwrap_or(0.0);
            b.x = vec![0.0, len];
            b.y = vec![0.0; 2];
            b.theta = vec![0.0; 2];
            b.m = vec![0.0; 2];
            b.q = vec![0.0; 2];
        }
    }
    for x in forms
        .mass
        .iter_mut()
        .chain(forms.stiff.iter_mut())
        .chain(forms.end_theta.iter_mut())
        .chain(forms.end_y.iter_mut())
    {
        *x *= scale;
    }
    (
        ModeShape {
            omega,
            beams,
            residual,
            modal_mass,
        },
        forms,
        scale,
    )
}

/// Transfers the state `z` at `from` to `to` (either way) across the segments of a piece that
/// starts at `x0`.
pub(crate) fn transfer_along(
    segments: &[BeamSegment],
    x0: f64,
    from: f64,
    to: f64,
    w2: f64,
    z: Vector4<f64>,
) -> Vector4<f64> {
    let mut z = z;
    let mut start = x0;
    let (lo, hi) = (from.min(to), from.max(to));
    let mut pieces = Vec::new();
    for s in segments {
        let end = start + s.length();
        let (a, b) = (start.max(lo), end.min(hi));
        if b > a {
            pieces.push((s, b - a));
        }
        start = end;
    }
    if to >= from {
        for (s, l) in pieces {
            z = s.transfer_over(l, w2) * z;
        }
    } else {
        for (s, l) in pieces.into_iter().rev() {
            z = s.transfer_over(-l, w2) * z;
        }
    }
    z
}

/// 5-point Gauss–Legendre rule on `[0, 1]`.
#[allow(clippy::excessive_precision)]
const GAUSS5: [(f64, f64); 5] = [
    (0.046_910_077_030_668_0, 0.118_463_442_528_094_5),
    (0.230_765_344_947_158_5, 0.239_314_335_249_683_2),
    (0.5, 0.284_444_444_444_444_4),
    (0.769_234_655_052_841_5, 0.239_314_335_249_683_2),
    (0.953_089_922_969_332_0, 0.118_463_442_528_094_5),
];
