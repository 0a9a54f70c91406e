//! The generalised eigenproblem `K φ = λ M φ` by shift-invert, on faer's sparse
//! factorisations and dense eigensolvers.
//!
//! With a shift `σ < 0` below the spectrum of interest the operator `T = (K − σM)⁻¹ M` has
//! eigenvalues `μ = 1/(λ − σ)`; the eigenvalues `λ` nearest `σ` (the lowest modes) are the
//! `μ` of largest modulus. `K − σM` is factorised once: by faer's sparse Cholesky
//! factorisation when `K` is symmetric and `K − σM` positive definite, by its sparse LU
//! otherwise. `σ < 0` keeps the factorisation away from the rigid-body modes of free–free
//! structures (`λ = 0`).
//!
//! - All eigenvalues: `T` is formed densely and its eigenvalues are faer's (dense
//!   non-symmetric eigensolver).
//! - The `k` nearest `σ`: a shift-invert block Krylov method with full reorthogonalisation
//!   in the `M` inner product (classical Gram–Schmidt, twice), from a deterministic start
//!   block. When `K` is symmetric, `T` is `M`-self-adjoint and this is block Lanczos: the
//!   projected matrix `QᵀM T Q` is symmetric (block tridiagonal) and its eigenpairs are
//!   faer's self-adjoint ones. Otherwise (the axial models `seed` and `inertial` with axial
//!   forces make `K` non-symmetric) it is block Arnoldi with faer's dense non-symmetric
//!   eigensolver on the projected matrix. A Krylov sequence from `b` start vectors holds at
//!   most `b` vectors of an eigenspace, so the block has `k + 1` vectors: an eigenvalue of any
//!   multiplicity up to the number wanted is found whole (the double rigid-body zero, the
//!   `N − 1` copies of a booster mode with `N` identical boosters), one of higher
//!   multiplicity fills the wanted set anyway. A Ritz pair has converged when its residual
//!   `‖T y − μ y‖/(|μ|‖y‖)` is below `10⁻¹⁰` (or the rounding level of the projection).

use faer::{Col, ColRef, Mat, MatRef, Side};
use nalgebra::Complex;

use crate::error::FeError;
use crate::mesh::FeSystem;
use crate::sparse::{solves, Csr, Factor, Symbolic};

/// An eigenvalue `λ = ω²` with estimates of its absolute errors, not including
/// discretisation error.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RawEigen {
    pub lambda: Complex<f64>,
    /// Convergence error of the iteration.
    pub error: f64,
    /// Rounding level: [`ROUNDING_FACTOR`] times the sensitivity of `λ` to relative
    /// perturbations `ε` of every entry of `K` and `M`.
    pub rounding: f64,
}

/// Multiplier of the entrywise sensitivity `ε·(|z|ᵀ|K||x| + |λ|·|z|ᵀ|M||x|)/|zᵀMx|` (right
/// and left eigenvectors `x`, `z`) that gives the rounding level of an eigenvalue. The spread
/// of the refined `λ` over problems that differ only in rounding (`EI`, `m̄`, `S`, `K` scaled
/// together) was measured at 0.15 times the sensitivity for uniform beams (16 to 512
/// elements, with and without axial force) and at 0.003 to 0.1 times it for a booster-like
/// three-beam model under thrust; 0.5 keeps the estimate above the worst seen.
pub(crate) const ROUNDING_FACTOR: f64 = 0.5;

/// Result of [`solve`].
#[derive(Debug, Clone)]
pub(crate) struct RawSpectrum {
    pub eigen: Vec<RawEigen>,
    /// Estimate of the largest `|λ|` of the discrete problem.
    pub lambda_max: f64,
}

/// A deterministic pseudo-random vector in `[−1, 1]ⁿ` (SplitMix64 of `seed` and the index):
/// the start vectors of the Krylov sequences and of the inverse iterations.
fn start_vector(n: usize, seed: u64) -> Vec<f64> {
    (0..n as u64)
        .map(|i| {
            let mut z = seed
                .wrapping_mul(0x9e37_79b9_7f4a_7c15)
                .wrapping_add(i.wrapping_mul(0xbf58_476d_1ce4_e5b9))
                .wrapping_add(0x94d0_49bb_1331_11eb);
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^= z >> 31;
            (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        })
        .collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Solves the eigenproblem of `sys` with shift `−tau` (`tau > 0`): all eigenvalues when
/// `wanted` is `None`, otherwise the `wanted` nearest the shift (a conjugate pair split by the
/// cut is completed).
///
/// Every eigenvalue comes with its rounding level; where no eigenvector is computed (complex
/// eigenvalues) it is the global `0.1·ε·λ_max`.
pub(crate) fn solve(sys: &FeSystem, wanted: Option<usize>, tau: f64) -> Result<RawSpectrum, FeError> {
    let n = sys.len();
    let symmetric = sys.k.is_symmetric();
    let k = &sys.k;
    let m = &sys.m;

    let chol = Symbolic::default()
        .cholesky(m)
        .ok_or_else(|| singular_mass_error(sys))?;
    let lambda_max = estimate_lambda_max(k, m, &chol);
    let floor = 0.1 * f64::EPSILON * lambda_max;

    // Factor K − σM = K + τM, moving the shift if it is (numerically) an eigenvalue.
    let mut shifted = Symbolic::default();
    let mut tau = tau;
    let mut op = None;
    for _ in 0..8 {
        let a = k.add_scaled(tau, m);
        let f = if symmetric { shifted.cholesky(&a) } else { None };
        if let Some(f) = f.or_else(|| shifted.lu(&a)) {
            if solves(&a, &f) {
                op = Some(f);
                break;
            }
        }
        tau *= 3.7;
    }
    let op = op.ok_or(FeError::SingularShift { sigma: -tau })?;
    let sigma = -tau;

    let p = match wanted {
        None => n,
        Some(k) => (2 * k).max(k + 10).min(n),
    };
    let found: Vec<EigenPair> = if wanted.is_none() || n <= 2 * p + 20 {
        let mut e = dense_shift_invert(m, &op, n, sigma)?;
        if let Some(k) = wanted {
            sort_by_distance(&mut e, sigma);
            e.truncate((k + 1).min(e.len()));
        }
        e.into_iter().map(|e| (e, None)).collect()
    } else {
        krylov(m, &op, n, wanted.unwrap_or(n), sigma, symmetric)?
    };
    // Rayleigh refinement of every real eigenvalue; the others keep the global level. When K
    // is symmetric the left and right eigenvectors coincide: a Ritz vector, improved by one
    // step of inverse iteration with the operator, serves as both; otherwise both come from
    // inverse iteration at the eigenvalue.
    let kt = if symmetric { None } else { Some(k.transpose()) };
    let mut near = Symbolic::default();
    let mut near_t = Symbolic::default();
    let mut eigen = Vec::with_capacity(found.len());
    for (mut ev, vector) in found {
        let refined = match (&kt, vector) {
            (None, Some(mut x)) => {
                let mut mx = vec![0.0; n];
                m.mul_vec(&x, &mut mx);
                op.solve_in_place(&mut mx);
                x.copy_from_slice(&mx);
                rayleigh(k, m, &x, &x)
            }
            (_, vector) => refine(
                k,
                kt.as_ref(),
                m,
                ev.lambda,
                vector.as_deref(),
                tau,
                &mut near,
                &mut near_t,
            ),
        };
        match refined {
            Some((lambda, rounding)) => {
                ev.lambda = Complex::new(lambda, 0.0);
                ev.rounding = rounding;
                ev.error = 0.0;
            }
            None => ev.rounding = ev.rounding.max(floor),
        }
        eigen.push(ev);
    }
    if let Some(k) = wanted {
        // Nearest the shift first; keep k (plus a split conjugate).
        sort_by_distance(&mut eigen, sigma);
        let mut keep = k.min(eigen.len());
        if keep > 0 && keep < eigen.len() {
            let last = eigen[keep - 1].lambda;
            let next = eigen[keep].lambda;
            if last.im != 0.0 && (next - last.conj()).norm() <= 1e-12 * last.norm() {
                keep += 1;
            }
        }
        eigen.truncate(keep);
    }
    Ok(RawSpectrum { eigen, lambda_max })
}

/// The error for a mass matrix that is not positive definite, at the degree of freedom with
/// the smallest diagonal entry relative to its row (zero at the inner nodes of a massless
/// segment).
pub(crate) fn singular_mass_error(sys: &FeSystem) -> FeError {
    let m = &sys.m;
    let ratio = |i: usize| {
        let (mut diag, mut row) = (0.0, 0.0);
        for (j, v) in m.row(i) {
            row += v.abs();
            if j == i {
                diag = v;
            }
        }
        if row > 0.0 {
            diag / row
        } else {
            0.0
        }
    };
    let worst = (0..m.n).min_by(|&a, &b| ratio(a).total_cmp(&ratio(b))).unwrap_or(0);
    let d = sys.dofs()[worst];
    FeError::SingularMass {
        beam: d.beam,
        name: String::new(),
        x: d.x,
        dof: d.kind,
    }
}

fn sort_by_distance(e: &mut [RawEigen], sigma: f64) {
    e.sort_by(|a, b| (a.lambda - sigma).norm().total_cmp(&(b.lambda - sigma).norm()));
}

/// `Σ |a_ij| |z_i| |x_j|`.
fn abs_bilinear(a: &Csr, z: &[f64], x: &[f64]) -> f64 {
    (0..a.n)
        .map(|i| z[i].abs() * a.row(i).map(|(j, v)| v.abs() * x[j].abs()).sum::<f64>())
        .sum()
}

/// Inverse iteration `x ← (A − sB)⁻¹ B x`, normalised, from `start` or else a fixed
/// pseudo-random vector.
fn inverse_iteration(lu: &Factor, b: &Csr, start: Option<&[f64]>, seed: u64) -> Option<Vec<f64>> {
    let n = b.n;
    let mut x = start.map_or_else(|| start_vector(n, seed), <[f64]>::to_vec);
    let mut y = vec![0.0; n];
    for _ in 0..4 {
        b.mul_vec(&x, &mut y);
        lu.solve_in_place(&mut y);
        let norm = y.iter().map(|v| v * v).sum::<f64>().sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return None;
        }
        for (a, v) in x.iter_mut().zip(&y) {
            *a = v / norm;
        }
    }
    Some(x)
}

/// The two-sided Rayleigh quotient `λ = zᵀKx / zᵀMx` and its rounding level
/// `ε·(|z|ᵀ|K||x| + |λ|·|z|ᵀ|M||x|)/|zᵀMx|` (times [`ROUNDING_FACTOR`]); `None` when
/// `z ⊥ Mx` (possible inside a multiple eigenvalue), where the quotient is meaningless.
fn rayleigh(k: &Csr, m: &Csr, x: &[f64], z: &[f64]) -> Option<(f64, f64)> {
    let n = k.n;
    let mut kx = vec![0.0; n];
    let mut mx = vec![0.0; n];
    k.mul_vec(x, &mut kx);
    m.mul_vec(x, &mut mx);
    let num = dot(z, &kx);
    let den = dot(z, &mx);
    let mx_norm = dot(&mx, &mx).sqrt();
    let z_norm = dot(z, z).sqrt();
    if den.is_nan() || den.abs() <= 1e-8 * mx_norm * z_norm {
        return None;
    }
    let refined = num / den;
    let level = abs_bilinear(k, z, x) + refined.abs() * abs_bilinear(m, z, x);
    Some((refined, ROUNDING_FACTOR * f64::EPSILON * level / den.abs()))
}

/// Refines a real eigenvalue by a two-sided Rayleigh quotient ([`rayleigh`]) with the right
/// and left eigenvectors `x`, `z` from inverse iteration at the eigenvalue (`kt = None`: `K`
/// is symmetric and `z = x`), both started from the Ritz vector where there is one: inside a
/// tight cluster, independent random starts can give an `x` and a `z` of different members,
/// nearly `M`-orthogonal, and a quotient off by the cluster's width. `None` for a complex
/// eigenvalue or when it fails.
///
/// The shift-invert iteration leaves a rounding error in the lowest flexible eigenvalues that
/// grows like `1/τ` when `K` is non-symmetric (the factorisation error along the rigid-body
/// directions, which are not `M`-orthogonal to the flexible modes, leaks into them); the
/// Rayleigh quotient, being second order in the eigenvector errors, removes it.
fn refine(
    k: &Csr,
    kt: Option<&Csr>,
    m: &Csr,
    lambda: Complex<f64>,
    start: Option<&[f64]>,
    tau: f64,
    near: &mut Symbolic,
    near_t: &mut Symbolic,
) -> Option<(f64, f64)> {
    if lambda.im.abs() > 1e-8 * lambda.norm() || !lambda.re.is_finite() {
        return None;
    }
    let shift = lambda.re + 1e-10 * (lambda.re.abs() + tau);
    let x = inverse_iteration(&near.lu(&k.add_scaled(-shift, m))?, m, start, 0x1234_5678_9abc_def1)?;
    let z = match kt {
        Some(kt) => inverse_iteration(&near_t.lu(&kt.add_scaled(-shift, m))?, m, start, 0x0fed_cba9_8765_4321)?,
        None => x.clone(),
    };
    rayleigh(k, m, &x, &z)
}

/// Power iteration on `M⁻¹K` for the modulus of its largest eigenvalue (within a small factor).
fn estimate_lambda_max(k: &Csr, m: &Csr, chol: &Factor) -> f64 {
    let n = k.n;
    let mut x = start_vector(n, 0x5eed_1234_abcd_9876);
    let mut y = vec![0.0; n];
    let mut mx = vec![0.0; n];
    let mut est: f64 = 0.0;
    for it in 0..40 {
        k.mul_vec(&x, &mut y);
        chol.solve_in_place(&mut y);
        m.mul_vec(&x, &mut mx);
        let xm = dot(&x, &mx);
        m.mul_vec(&y, &mut mx);
        let ym = dot(&y, &mx);
        let ratio = (ym / xm).sqrt();
        if it >= 30 {
            est = est.max(ratio);
        }
        let norm = ym.sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            break;
        }
        for (a, b) in x.iter_mut().zip(&y) {
            *a = b / norm;
        }
    }
    if est.is_finite() && est > 0.0 {
        est
    } else {
        0.0
    }
}

fn to_complex(z: faer::c64) -> Complex<f64> {
    Complex::new(z.re, z.im)
}

fn dense_shift_invert(m: &Csr, lu: &Factor, n: usize, sigma: f64) -> Result<Vec<RawEigen>, FeError> {
    let mut t = Mat::<f64>::zeros(n, n);
    let mut col = vec![0.0; n];
    for j in 0..n {
        col.iter_mut().for_each(|c| *c = 0.0);
        // Column j of M (M is symmetric: row j).
        for (i, v) in m.row(j) {
            col[i] = v;
        }
        lu.solve_in_place(&mut col);
        for i in 0..n {
            t[(i, j)] = col[i];
        }
    }
    let tnorm = t.norm_l2();
    let mu = t.eigenvalues().map_err(|_| FeError::QrNoConvergence { order: n })?;
    let dmu = 8.0 * f64::EPSILON * tnorm;
    Ok(mu
        .into_iter()
        .map(|mu| {
            let mu = to_complex(mu);
            let a = mu.norm();
            // |μ| within a hundred times its own rounding: λ = σ + 1/μ is not resolved (the
            // top of the spectrum of a mesh with very short elements). Marked infinite.
            if a <= 100.0 * dmu {
                RawEigen {
                    lambda: Complex::new(f64::INFINITY, 0.0),
                    error: f64::INFINITY,
                    rounding: f64::INFINITY,
                }
            } else {
                RawEigen {
                    lambda: Complex::new(sigma, 0.0) + mu.inv(),
                    error: dmu / (a * a),
                    rounding: 0.0,
                }
            }
        })
        .collect())
}

/// An eigenvalue with its (right) eigenvector, where one was computed.
type EigenPair = (RawEigen, Option<Vec<f64>>);

/// An `M`-orthonormal Krylov basis `Q` with `M Q`, `W = T Q` and the projected matrix
/// `G = (MQ)ᵀ W = QᵀM T Q`, columns stored contiguously.
struct Basis {
    n: usize,
    q: Vec<f64>,
    mq: Vec<f64>,
    w: Vec<f64>,
    /// `G`, row-major over the current size, rebuilt when the basis grows.
    g: Vec<Vec<f64>>,
}

impl Basis {
    fn len(&self) -> usize {
        self.q.len() / self.n
    }

    fn view(data: &[f64], n: usize) -> MatRef<'_, f64> {
        MatRef::from_column_major_slice(data, n, data.len() / n)
    }

    /// `M`-orthogonalises `v` against the basis (classical Gram–Schmidt, twice) and appends
    /// it with its image `T v`, unless less than `1e-8` of its `M`-norm is left (it lies in
    /// the span). Returns whether it was appended.
    fn push(&mut self, mut v: Vec<f64>, m: &Csr, op: &Factor) -> bool {
        let n = self.n;
        let mut mv = vec![0.0; n];
        m.mul_vec(&v, &mut mv);
        let norm0 = dot(&v, &mv).max(0.0).sqrt();
        if !(norm0.is_finite() && norm0 > 0.0) {
            return false;
        }
        for _ in 0..2 {
            if self.len() > 0 {
                let c: Col<f64> = Basis::view(&self.mq, n).transpose() * ColRef::from_slice(&v);
                let proj: Col<f64> = Basis::view(&self.q, n) * &c;
                for (a, b) in v.iter_mut().zip(proj.iter()) {
                    *a -= b;
                }
            }
            m.mul_vec(&v, &mut mv);
        }
        let norm = dot(&v, &mv).max(0.0).sqrt();
        if !(norm.is_finite() && norm > 1e-8 * norm0) {
            return false;
        }
        v.iter_mut().for_each(|a| *a /= norm);
        mv.iter_mut().for_each(|a| *a /= norm);
        let mut tv = mv.clone();
        op.solve_in_place(&mut tv);
        let j = self.len();
        // New row j of G: (Mq_j)ᵀ w_i for the old columns; new column j: (Mq_i)ᵀ w_j.
        for (i, row) in self.g.iter_mut().enumerate() {
            row.push(dot(&self.mq[i * n..(i + 1) * n], &tv));
        }
        let mut row: Vec<f64> = (0..j).map(|i| dot(&mv, &self.w[i * n..(i + 1) * n])).collect();
        row.push(dot(&mv, &tv));
        self.g.push(row);
        self.q.extend_from_slice(&v);
        self.mq.extend_from_slice(&mv);
        self.w.extend_from_slice(&tv);
        true
    }

    /// The image `T q_j`.
    fn image(&self, j: usize) -> Vec<f64> {
        self.w[j * self.n..(j + 1) * self.n].to_vec()
    }

    /// The `kk` Ritz pairs of largest `|μ|`: `(μ, relative residual ‖Wy − μQy‖/(|μ|‖Qy‖),
    /// Ritz vector when μ is real)`.
    fn ritz(&self, kk: usize, symmetric: bool) -> Result<Vec<Ritz>, FeError> {
        let (n, mm) = (self.n, self.len());
        let no = |_| FeError::QrNoConvergence { order: mm };
        let (mus, ys): (Vec<Complex<f64>>, Mat<faer::c64>) = if symmetric {
            let g = Mat::<f64>::from_fn(mm, mm, |i, j| 0.5 * (self.g[i][j] + self.g[j][i]));
            let e = g.self_adjoint_eigen(Side::Lower).map_err(no)?;
            let mus = (0..mm).map(|i| Complex::new(e.S()[i], 0.0)).collect();
            let ys = Mat::from_fn(mm, mm, |i, j| faer::c64::new(e.U()[(i, j)], 0.0));
            (mus, ys)
        } else {
            let g = Mat::<f64>::from_fn(mm, mm, |i, j| self.g[i][j]);
            let e = g.eigen().map_err(no)?;
            let mus = (0..mm).map(|i| to_complex(e.S()[i])).collect();
            (mus, e.U().to_owned())
        };
        let mut order: Vec<usize> = (0..mm).collect();
        order.sort_by(|&a, &b| mus[b].norm().total_cmp(&mus[a].norm()));
        order.truncate(kk.min(mm));
        let yr = Mat::<f64>::from_fn(mm, order.len(), |i, j| ys[(i, order[j])].re);
        let yi = Mat::<f64>::from_fn(mm, order.len(), |i, j| ys[(i, order[j])].im);
        let (q, w) = (Basis::view(&self.q, n), Basis::view(&self.w, n));
        let (qr, qi, wr, wi): (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>) = (q * &yr, q * &yi, w * &yr, w * &yi);
        Ok(order
            .iter()
            .enumerate()
            .map(|(c, &o)| {
                let mu = mus[o];
                let (mut res, mut size) = (0.0, 0.0);
                for i in 0..n {
                    let (xr, xi) = (qr[(i, c)], qi[(i, c)]);
                    let rr = wr[(i, c)] - (mu.re * xr - mu.im * xi);
                    let ri = wi[(i, c)] - (mu.re * xi + mu.im * xr);
                    res += rr * rr + ri * ri;
                    size += xr * xr + xi * xi;
                }
                let residual = (res / size).sqrt() / mu.norm();
                let vector = (mu.im == 0.0).then(|| (0..n).map(|i| qr[(i, c)]).collect());
                Ritz { mu, residual, vector }
            })
            .collect())
    }
}

/// A Ritz pair of [`Basis::ritz`].
struct Ritz {
    mu: Complex<f64>,
    residual: f64,
    vector: Option<Vec<f64>>,
}

/// The `k + 1` eigenvalues `λ` nearest `σ` by the shift-invert block Krylov method of the
/// module documentation, with the Ritz vectors of the real ones.
fn krylov(m: &Csr, op: &Factor, n: usize, k: usize, sigma: f64, symmetric: bool) -> Result<Vec<EigenPair>, FeError> {
    let kk = (k + 1).min(n);
    // The block size: an eigenvalue of multiplicity up to `kk` is seen whole, and one of
    // higher multiplicity fills the wanted set anyway.
    let b = kk;
    // A basis this large without convergence is a failure.
    let cap = n.min(30 * b + 100);
    let mut basis = Basis {
        n,
        q: Vec::new(),
        mq: Vec::new(),
        w: Vec::new(),
        g: Vec::new(),
    };
    let mut seed = 0x0dd5_eed0_f00d_cafe_u64;
    for _ in 0..b {
        basis.push(start_vector(n, seed), m, op);
        seed += 1;
    }
    // The next image `T q_j` to extend the basis with (sequential block Krylov: the image of
    // the column one block back).
    let mut cursor = 0;
    let mut next_check = 2 * b;
    let mut history: Vec<f64> = Vec::new();
    loop {
        let size = basis.len();
        let full = size >= n;
        if size >= next_check || full || size >= cap {
            next_check = size + b;
            let ritz = basis.ritz(kk, symmetric)?;
            let mu_max = ritz.first().map_or(0.0, |r| r.mu.norm());
            let tol = |r: &Ritz| 1e-10f64.max(64.0 * f64::EPSILON * mu_max / r.mu.norm());
            let worst = ritz.iter().map(|r| r.residual / tol(r)).fold(0.0, f64::max);
            history.push(worst);
            let h = history.len();
            // Stagnation above the tolerance (the rounding noise of an ill-conditioned mesh):
            // no progress by a factor 2 in 10 checks while within 1e5 of it.
            let stagnated = h > 11 && worst <= 1e5 && history[h - 1] > 0.5 * history[h - 11];
            if (ritz.len() == kk && (worst <= 1.0 || stagnated)) || full {
                return Ok(ritz
                    .into_iter()
                    .map(|r| {
                        let a = r.mu.norm();
                        let noise = 64.0 * f64::EPSILON * mu_max / a;
                        let ev = RawEigen {
                            lambda: Complex::new(sigma, 0.0) + r.mu.inv(),
                            error: (r.residual + noise) / a,
                            rounding: 0.0,
                        };
                        (ev, r.vector)
                    })
                    .collect());
            }
            if size >= cap {
                return Err(FeError::NotConverged {
                    iterations: size,
                    change: worst,
                });
            }
        }
        // Extend by the next image; where every image lies in the span (an invariant
        // subspace), by a new start vector.
        let candidate = if cursor < size {
            cursor += 1;
            basis.image(cursor - 1)
        } else {
            seed += 1;
            start_vector(n, seed)
        };
        basis.push(candidate, m, op);
    }
}
