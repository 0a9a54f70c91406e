//! The generalised non-symmetric eigenproblem `K φ = λ M φ` by shift-invert.
//!
//! With a shift `σ < 0` below the spectrum of interest the operator `T = (K − σM)⁻¹ M` has
//! eigenvalues `μ = 1/(λ − σ)`; the eigenvalues `λ` nearest `σ` (the lowest modes) are the
//! `μ` of largest modulus. `T` is applied through a banded LU factorisation after a reverse
//! Cuthill–McKee ordering.
//!
//! - All eigenvalues: `T` is formed densely and reduced by Hessenberg QR.
//! - The `k` nearest `σ`: subspace iteration on a block of `p ≥ 2k` vectors with an
//!   `M`-Galerkin Rayleigh–Ritz step (`XᵀM T X z = μ XᵀM X z`) every iteration. A block
//!   method finds multiple eigenvalues (the double rigid-body zero of a free–free beam, the
//!   repeated modes of identical uncoupled beams) that a single Krylov sequence would miss.
//!   Eigenvalue `i` converges like `|μ_{p+1}/μ_i|` per iteration.

use nalgebra::{Complex, DMatrix};

use crate::dense;
use crate::error::FeError;
use crate::mesh::FeSystem;
use crate::sparse::{rcm, BandCholesky, BandLu, Csr};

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

const MAX_ITERATIONS: usize = 400;

struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

fn mul_block(a: &Csr, x: &DMatrix<f64>) -> DMatrix<f64> {
    let mut y = DMatrix::zeros(x.nrows(), x.ncols());
    for c in 0..x.ncols() {
        let xc = x.column(c);
        let mut yc = y.column_mut(c);
        for i in 0..a.n {
            yc[i] = a.row(i).map(|(j, v)| v * xc[j]).sum();
        }
    }
    y
}

/// Solves the eigenproblem of `sys` with shift `−tau` (`tau > 0`): all eigenvalues when
/// `wanted` is `None`, otherwise the `wanted` nearest the shift (a conjugate pair split by the
/// cut is completed).
///
/// Every eigenvalue comes with its rounding level; where no eigenvector is computed (complex
/// eigenvalues of the dense path) it is the global `0.1·ε·λ_max`.
pub(crate) fn solve(sys: &FeSystem, wanted: Option<usize>, tau: f64) -> Result<RawSpectrum, FeError> {
    let n = sys.len();
    let new = rcm(&sys.k);
    let kp = sys.k.permuted(&new);
    let mp = sys.m.permuted(&new);

    let chol = BandCholesky::new(&mp).map_err(|row| {
        let old = new.iter().position(|&r| r == row).unwrap_or(0);
        let d = sys.dofs()[old];
        let name = String::new();
        FeError::SingularMass {
            beam: d.beam,
            name,
            x: d.x,
            dof: d.kind,
        }
    })?;

    let lambda_max = estimate_lambda_max(&kp, &mp, &chol);
    let floor = 0.1 * f64::EPSILON * lambda_max;

    // Factor K − σM = K + τM, moving the shift if it is (numerically) an eigenvalue.
    let mut tau = tau;
    let mut lu = None;
    for _ in 0..8 {
        let a = kp.add_scaled(tau, &mp);
        if let Some(f) = BandLu::new(&a) {
            let (pmin, pmax) = f.pivot_range;
            if pmin > 1e-15 * pmax {
                lu = Some(f);
                break;
            }
        }
        tau *= 3.7;
    }
    let lu = lu.ok_or(FeError::SingularShift { sigma: -tau })?;
    let sigma = -tau;

    let p = match wanted {
        None => n,
        Some(k) => (2 * k).max(k + 10).min(n),
    };
    let mut eigen = if wanted.is_none() || n <= 2 * p + 20 {
        let mut e = dense_shift_invert(&mp, &lu, n, sigma)?;
        if let Some(k) = wanted {
            sort_by_distance(&mut e, sigma);
            e.truncate((k + 1).min(e.len()));
        }
        e
    } else {
        subspace(&mp, &lu, n, p, wanted.unwrap_or(n), sigma)?
    };
    // Two-sided Rayleigh refinement of every real eigenvalue; the others keep the global level.
    let kt = kp.transpose();
    for ev in eigen.iter_mut() {
        match refine(&kp, &kt, &mp, ev.lambda, tau) {
            Some((lambda, rounding)) => {
                ev.lambda = Complex::new(lambda, 0.0);
                ev.rounding = rounding;
                ev.error = 0.0;
            }
            None => ev.rounding = ev.rounding.max(floor),
        }
    }
    if let Some(k) = wanted {
        // Nearest the shift first; keep k (plus a split conjugate).
        eigen.sort_by(|a, b| {
            (a.lambda - sigma)
                .norm()
                .partial_cmp(&(b.lambda - sigma).norm())
                .unwrap_or(std::cmp::Ordering::Equal)
        });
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

fn sort_by_distance(e: &mut [RawEigen], sigma: f64) {
    e.sort_by(|a, b| (a.lambda - sigma).norm().total_cmp(&(b.lambda - sigma).norm()));
}

/// `Σ |a_ij| |z_i| |x_j|`.
fn abs_bilinear(a: &Csr, z: &[f64], x: &[f64]) -> f64 {
    (0..a.n)
        .map(|i| z[i].abs() * a.row(i).map(|(j, v)| v.abs() * x[j].abs()).sum::<f64>())
        .sum()
}

/// Inverse iteration `x ← (A − sB)⁻¹ B x`, normalised, from a fixed pseudo-random start.
fn inverse_iteration(lu: &BandLu, b: &Csr, seed: u64) -> Option<Vec<f64>> {
    let n = b.n;
    let mut rng = XorShift(seed);
    let mut x: Vec<f64> = (0..n).map(|_| rng.next()).collect();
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

/// Refines a real eigenvalue by a two-sided Rayleigh quotient `λ = zᵀKx / zᵀMx`, with the
/// right and left eigenvectors `x`, `z` from inverse iteration at the eigenvalue, and returns
/// it with its rounding level `ε·(|z|ᵀ|K||x| + |λ|·|z|ᵀ|M||x|)/|zᵀMx|` (times
/// [`ROUNDING_FACTOR`]). `None` for a complex eigenvalue or when it fails.
///
/// The shift-invert iteration leaves a rounding error in the lowest flexible eigenvalues that
/// grows like `1/τ` when `K` is non-symmetric (the factorisation error along the rigid-body
/// directions, which are not `M`-orthogonal to the flexible modes, leaks into them); the
/// Rayleigh quotient, being second order in the eigenvector errors, removes it.
fn refine(k: &Csr, kt: &Csr, m: &Csr, lambda: Complex<f64>, tau: f64) -> Option<(f64, f64)> {
    if lambda.im.abs() > 1e-8 * lambda.norm() || !lambda.re.is_finite() {
        return None;
    }
    let shift = lambda.re + 1e-10 * (lambda.re.abs() + tau);
    let x = inverse_iteration(&BandLu::new(&k.add_scaled(-shift, m))?, m, 0x1234_5678_9abc_def1)?;
    let z = inverse_iteration(&BandLu::new(&kt.add_scaled(-shift, m))?, m, 0x0fed_cba9_8765_4321)?;
    let n = k.n;
    let mut kx = vec![0.0; n];
    let mut mx = vec![0.0; n];
    k.mul_vec(&x, &mut kx);
    m.mul_vec(&x, &mut mx);
    let num: f64 = z.iter().zip(&kx).map(|(a, b)| a * b).sum();
    let den: f64 = z.iter().zip(&mx).map(|(a, b)| a * b).sum();
    let mx_norm = mx.iter().map(|v| v * v).sum::<f64>().sqrt();
    // z ⊥ Mx (possible inside a multiple eigenvalue): the quotient is meaningless.
    if den.is_nan() || den.abs() <= 1e-8 * mx_norm {
        return None;
    }
    let refined = num / den;
    let level = abs_bilinear(k, &z, &x) + refined.abs() * abs_bilinear(m, &z, &x);
    Some((refined, ROUNDING_FACTOR * f64::EPSILON * level / den.abs()))
}

/// Power iteration on `M⁻¹K` for the modulus of its largest eigenvalue (within a small factor).
fn estimate_lambda_max(k: &Csr, m: &Csr, chol: &BandCholesky) -> f64 {
    let n = k.n;
    let mut rng = XorShift(0x5eed_1234_abcd_9876);
    let mut x: Vec<f64> = (0..n).map(|_| rng.next()).collect();
    let mut y = vec![0.0; n];
    let mut mx = vec![0.0; n];
    let mut est: f64 = 0.0;
    for it in 0..40 {
        k.mul_vec(&x, &mut y);
        chol.solve_in_place(&mut y);
        m.mul_vec(&x, &mut mx);
        let xm: f64 = x.iter().zip(&mx).map(|(a, b)| a * b).sum();
        m.mul_vec(&y, &mut mx);
        let ym: f64 = y.iter().zip(&mx).map(|(a, b)| a * b).sum();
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

fn dense_shift_invert(m: &Csr, lu: &BandLu, n: usize, sigma: f64) -> Result<Vec<RawEigen>, FeError> {
    let mut t = DMatrix::zeros(n, n);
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
    let tnorm = t.norm();
    let mu = dense::eigenvalues(&t).ok_or(FeError::QrNoConvergence { order: n })?;
    let dmu = 8.0 * f64::EPSILON * tnorm;
    Ok(mu
        .into_iter()
        .map(|mu| {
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

fn orthonormalize(y: DMatrix<f64>) -> DMatrix<f64> {
    y.qr().q()
}

fn subspace(m: &Csr, lu: &BandLu, n: usize, p: usize, k: usize, sigma: f64) -> Result<Vec<RawEigen>, FeError> {
    let mut rng = XorShift(0x0dd5_eed0_f00d_cafe);
    let mut x = orthonormalize(DMatrix::from_fn(n, p, |_, _| rng.next()));
    let mut prev: Vec<Complex<f64>> = Vec::new();
    let mut calm = 0;
    let mut history: Vec<f64> = Vec::new();
    let mut worst = f64::INFINITY;
    let mut col = vec![0.0; n];
    let not_converged = |it: usize| FeError::NotConverged {
        iterations: it,
        change: f64::NAN,
    };
    for it in 1..=MAX_ITERATIONS {
        let mx = mul_block(m, &x);
        let mut y = mx.clone();
        for c in 0..p {
            col.copy_from_slice(y.column(c).as_slice());
            lu.solve_in_place(&mut col);
            y.column_mut(c).copy_from_slice(&col);
        }
        // M-Galerkin Rayleigh–Ritz: (XᵀMX)⁻¹ (XᵀM Y).
        let bm = x.transpose() * &mx;
        let bm = (&bm + bm.transpose()) * 0.5;
        let bt = mx.transpose() * &y;
        let chol = bm.cholesky().ok_or_else(|| not_converged(it))?;
        let l = chol.l();
        let g1 = l.solve_lower_triangular(&bt).ok_or_else(|| not_converged(it))?;
        let g = l
            .solve_lower_triangular(&g1.transpose())
            .ok_or_else(|| not_converged(it))?
            .transpose();
        let mut mu = dense::eigenvalues(&g).ok_or(FeError::QrNoConvergence { order: p })?;
        mu.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
        let kk = (k + 1).min(p);
        if !prev.is_empty() {
            // Relative change of each wanted Ritz value; its tolerance is the larger of 1e-10
            // (the real eigenvalues are refined afterwards, see `refine`) and the noise of the
            // projected problem, whose Ritz values carry an absolute error of a few ε·|μ_max|.
            let mu_max = mu[0].norm();
            let mut ok = true;
            worst = 0.0;
            let mut errors = Vec::with_capacity(kk);
            for &z in &mu[..kk] {
                let a = z.norm();
                let change = prev.iter().map(|&w| (z - w).norm()).fold(f64::INFINITY, f64::min) / a;
                let noise = 64.0 * f64::EPSILON * mu_max / a;
                let tol = 1e-10f64.max(noise);
                worst = worst.max(change / tol);
                // (NaN counts as not converged.)
                if change.is_nan() || change > tol {
                    ok = false;
                }
                errors.push((change + noise) / a);
            }
            history.push(worst);
            let n_h = history.len();
            // Stagnation above the tolerance (rounding noise of an ill-conditioned mesh, e.g.
            // with very short elements): no progress by a factor 2 in 10 iterations while
            // within 1e5 of it (relative changes ≤ 1e-5, enough for `refine` to start from).
            // Accepted, with the change as the error.
            let stagnated = n_h > 11 && worst <= 1e5 && history[n_h - 1] > 0.5 * history[n_h - 11];
            calm = if ok { calm + 1 } else { 0 };
            if calm >= 2 || stagnated {
                return Ok(mu[..kk]
                    .iter()
                    .zip(errors)
                    .map(|(&z, error)| RawEigen {
                        lambda: Complex::new(sigma, 0.0) + z.inv(),
                        error,
                        rounding: 0.0,
                    })
                    .collect());
            }
        }
        // All p Ritz values: a wanted value that swaps places with its neighbour across the
        // cut still finds itself.
        prev = mu.clone();
        x = orthonormalize(y);
    }
    Err(FeError::NotConverged {
        iterations: MAX_ITERATIONS,
        change: worst,
    })
}
