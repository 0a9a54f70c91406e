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

/// An eigenvalue `λ = ω²` with an estimate of its absolute error from the iteration
/// (rounding of the eigensolver), not including discretisation error.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RawEigen {
    pub lambda: Complex<f64>,
    pub error: f64,
}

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
/// `rounding` is the eigenvalue noise floor `C·ε·λ_max` as a function of `λ_max`, used as the
/// convergence tolerance of the subspace iteration.
pub(crate) fn solve(
    sys: &FeSystem,
    wanted: Option<usize>,
    tau: f64,
    rounding: impl Fn(f64) -> f64,
) -> Result<RawSpectrum, FeError> {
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
    let floor = rounding(lambda_max);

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
    let eigen = if wanted.is_none() || n <= 2 * p + 20 {
        dense_shift_invert(&mp, &lu, n, sigma)?
    } else {
        subspace(&mp, &lu, n, p, wanted.unwrap_or(n), sigma, floor)?
    };
    let mut eigen = eigen;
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
            if a == 0.0 {
                RawEigen {
                    lambda: Complex::new(f64::INFINITY, 0.0),
                    error: f64::INFINITY,
                }
            } else {
                RawEigen {
                    lambda: Complex::new(sigma, 0.0) + mu.inv(),
                    error: dmu / (a * a),
                }
            }
        })
        .collect())
}

fn orthonormalize(y: DMatrix<f64>) -> DMatrix<f64> {
    y.qr().q()
}

fn subspace(
    m: &Csr,
    lu: &BandLu,
    n: usize,
    p: usize,
    k: usize,
    sigma: f64,
    floor: f64,
) -> Result<Vec<RawEigen>, FeError> {
    let mut rng = XorShift(0x0dd5_eed0_f00d_cafe);
    let mut x = orthonormalize(DMatrix::from_fn(n, p, |_, _| rng.next()));
    let mut prev: Vec<Complex<f64>> = Vec::new();
    let mut calm = 0;
    let mut history: Vec<f64> = Vec::new();
    let mut worst = f64::INFINITY;
    let mut col = vec![0.0; n];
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
        let chol = bm.cholesky().ok_or(FeError::NotConverged {
            iterations: it,
            change: f64::NAN,
        })?;
        let l = chol.l();
        let g1 = l.solve_lower_triangular(&bt).ok_or(FeError::NotConverged {
            iterations: it,
            change: f64::NAN,
        })?;
        let g = l
            .solve_lower_triangular(&g1.transpose())
            .ok_or(FeError::NotConverged {
                iterations: it,
                change: f64::NAN,
            })?
            .transpose();
        let mut mu = dense::eigenvalues(&g).ok_or(FeError::QrNoConvergence { order: p })?;
        mu.sort_by(|a, b| b.norm().partial_cmp(&a.norm()).unwrap_or(std::cmp::Ordering::Equal));
        let kk = (k + 1).min(p);
        if !prev.is_empty() {
            // Relative change of each wanted Ritz value against its tolerance: the larger of
            // 1e-13, the rounding floor of the discrete problem (δλ = δμ/|μ|²) and the noise
            // of the projected problem, whose Ritz values carry an absolute error of a few
            // ε·|μ_max|.
            let mu_max = mu[0].norm();
            let mut ok = true;
            worst = 0.0;
            let mut errors = Vec::with_capacity(kk);
            for &z in &mu[..kk] {
                let a = z.norm();
                let change = prev.iter().map(|&w| (z - w).norm()).fold(f64::INFINITY, f64::min) / a;
                let noise = 64.0 * f64::EPSILON * mu_max / a;
                let tol = 1e-13f64.max(floor * a).max(noise);
                worst = worst.max(change / tol);
                // (NaN counts as not converged.)
                if change.is_nan() || change > tol {
                    ok = false;
                }
                errors.push((change + noise) / a);
            }
            history.push(worst);
            let n_h = history.len();
            // Stagnation a little above the tolerance: no progress by a factor 2 in 10
            // iterations while within 1e5 of it. Accepted, with the change as the error.
            let stagnated = n_h > 11 && worst <= 1e5 && history[n_h - 1] > 0.5 * history[n_h - 11];
            calm = if ok { calm + 1 } else { 0 };
            if calm >= 2 || stagnated {
                return Ok(mu[..kk]
                    .iter()
                    .zip(errors)
                    .map(|(&z, error)| RawEigen {
                        lambda: Complex::new(sigma, 0.0) + z.inv(),
                        error,
                    })
                    .collect());
            }
        }
        prev = mu[..kk].to_vec();
        x = orthonormalize(y);
    }
    Err(FeError::NotConverged {
        iterations: MAX_ITERATIONS,
        change: worst,
    })
}
