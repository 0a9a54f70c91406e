//! Eigenvalues of the characteristic matrix function `T(λ)`, `λ = ω²`, inside a closed contour:
//! the block-Hankel contour-integral method (Beyn, Linear Algebra Appl. 436 (2012), its
//! Sect. 5 with higher moments; Asakura et al., JSIAM Letters 1 (2009)).
//!
//! `T` is an entire matrix function (every element matrix is entire in `ω²`). For a random real
//! `n × ℓ` matrix `V` the moments
//!
//! `A_p = (1/2πi) ∮ ζ(z)^p · T(z)⁻¹·V dz`, `ζ = (z − c)/ρ`,
//!
//! are sums over the eigenvalues `λ_j` inside the contour of `ζ(λ_j)^p · v_j·(w_jᵀ V)` (for
//! semisimple eigenvalues: right and left null vectors), so the block Hankel matrices
//! `B₀ = [A_{i+j}]`, `B₁ = [A_{i+j+1}]` (`i, j < K`) factor as `B₀ = 𝒱·𝒲`, `B₁ = 𝒱·Λ·𝒲`, and
//! with the truncated SVD `B₀ = U_k Σ_k W_kᵀ` the `k × k` matrix `U_kᵀ B₁ W_k Σ_k⁻¹` is similar
//! to `Λ`: its eigenvalues are the `ζ(λ_j)`, each as often as its multiplicity, and `k` (the
//! numerical rank of `B₀`) is their number. It needs `k ≤ K·min(n, ℓ)`: `K` is chosen from the
//! count the argument principle already gave.
//!
//! The contour is an ellipse `z = c + a·cos θ + i·b·sin θ`; the trapezoid rule in `θ` converges
//! geometrically. `T(z̄) = conj T(z)` (real model data) halves the solves: the moments are
//! real, `A_p = (2/N)·Σ_upper Im(ζ^p·z'(θ)·T(z)⁻¹V)`.

use nalgebra::{Complex, DMatrix};
use std::f64::consts::PI;

/// An ellipse in the `λ = ω²` plane, symmetric about the real axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Ellipse {
    /// Centre on the real axis.
    pub centre: f64,
    /// Real semi-axis.
    pub a: f64,
    /// Imaginary semi-axis.
    pub b: f64,
}

impl Ellipse {
    /// Whether `z` lies strictly inside, with a relative margin `margin` (`0` = the ellipse).
    pub fn contains(&self, z: Complex<f64>, margin: f64) -> bool {
        let u = (z.re - self.centre) / self.a;
        let v = z.im / self.b;
        u * u + v * v < (1.0 - margin).powi(2)
    }

    /// Normalisation radius of `ζ = (z − c)/ρ`.
    fn rho(&self) -> f64 {
        self.a.max(self.b)
    }
}

/// Relative singular value below which `B₀` has no rank left (rounding).
const RANK_TOLERANCE: f64 = 1e-13;

/// Probe columns `ℓ` and moment blocks `K` for a contour expected to hold `expected` roots of an
/// `n × n` matrix: `K·ℓ ≥ expected + 4` (a margin for roots the count may straddle and for the
/// rank decision), `ℓ ≤ n`.
fn block_sizes(n: usize, expected: usize) -> (usize, usize) {
    let want = expected + 4;
    let l = want.min(n).max(1);
    (l, want.div_ceil(l).max(1))
}

/// The block Hankel matrices `B₀ = [A_{i+j}]`, `B₁ = [A_{i+j+1}]` (`i, j < K`) of the `2K`
/// moments `a` (each `n × ℓ`).
fn block_hankel<T: nalgebra::Scalar + Copy>(a: &[DMatrix<T>], zero: T) -> (DMatrix<T>, DMatrix<T>) {
    let k_blocks = a.len() / 2;
    let (n, l) = a[0].shape();
    let mut b0 = DMatrix::from_element(k_blocks * n, k_blocks * l, zero);
    let mut b1 = b0.clone();
    for i in 0..k_blocks {
        for j in 0..k_blocks {
            b0.view_mut((i * n, j * l), (n, l)).copy_from(&a[i + j]);
            b1.view_mut((i * n, j * l), (n, l)).copy_from(&a[i + j + 1]);
        }
    }
    (b0, b1)
}

/// The indices of the singular values `s` (in any order) kept at the numerical rank, largest
/// first.
fn kept_triplets(s: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..s.len()).collect();
    order.sort_by(|&p, &q| s[q].total_cmp(&s[p]));
    let sorted: Vec<f64> = order.iter().map(|&i| s[i]).collect();
    order.truncate(numerical_rank(&sorted));
    order
}

/// The numerical rank of `B₀` from its singular values `s` (descending): the position of the
/// largest drop `s_k/s_{k+1}` among those above [`RANK_TOLERANCE`] (all of them when no drop
/// exceeds 10³). A fixed threshold fails both ways: an eigenvalue near the centre of a
/// higher-moment contour has a small singular value (`|ζ|^{2(K−1)}`), and on a small circle
/// the rounding of `T⁻¹` leaves values of `10⁻¹⁰` that are noise.
fn numerical_rank(s: &[f64]) -> usize {
    let Some(&top) = s.first() else {
        return 0;
    };
    let above: Vec<f64> = s.iter().copied().take_while(|&v| v > RANK_TOLERANCE * top).collect();
    let mut best = (above.len(), 1e3);
    for k in 0..above.len() {
        let next = above.get(k + 1).copied().unwrap_or(RANK_TOLERANCE * top);
        let ratio = above[k] / next;
        if ratio > best.1 {
            best = (k + 1, ratio);
        }
    }
    best.0
}

/// A deterministic pseudo-random real matrix with entries in `[−1, 1]` (splitmix64).
fn probe(n: usize, l: usize, seed: u64) -> DMatrix<f64> {
    let mut s = seed;
    DMatrix::from_fn(n, l, |_, _| {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        2.0 * (z >> 11) as f64 / (1u64 << 53) as f64 - 1.0
    })
}

/// The eigenvalues of `T` inside `ellipse`, `T` being `n × n`; `expected` is the number the
/// argument principle counted in the region the ellipse is meant to cover (it sizes the probe
/// block); `solve(z, V)` returns `T(z)⁻¹·V` (`None` where `T(z)` is singular: a node on an
/// eigenvalue); `nodes` is the number of quadrature nodes on the whole ellipse (even).
///
/// Returns the eigenvalues inside the ellipse, each as often as its multiplicity, or `None`
/// when a solve failed or the moments are not finite.
pub(crate) fn eigenvalues_inside(
    mut solve: impl FnMut(Complex<f64>, &DMatrix<f64>) -> Option<DMatrix<Complex<f64>>>,
    n: usize,
    ellipse: &Ellipse,
    expected: usize,
    nodes: usize,
) -> Option<Vec<Complex<f64>>> {
    if n == 0 {
        return Some(Vec::new());
    }
    let (l, k_blocks) = block_sizes(n, expected);
    let v = probe(n, l, 0x6d73_746d_6d00 + n as u64);
    let half = (nodes / 2).max(4);
    let rho = ellipse.rho();
    let moments = 2 * k_blocks;
    let mut a: Vec<DMatrix<f64>> = (0..moments).map(|_| DMatrix::zeros(n, l)).collect();
    for j in 0..half {
        let theta = PI * (j as f64 + 0.5) / half as f64;
        let (s, c) = theta.sin_cos();
        let z = Complex::new(ellipse.centre + ellipse.a * c, ellipse.b * s);
        let dz = Complex::new(-ellipse.a * s, ellipse.b * c) / rho;
        let zeta = (z - Complex::new(ellipse.centre, 0.0)) / rho;
        let x = solve(z, &v)?;
        let mut w = dz;
        for ap in a.iter_mut() {
            for (dst, src) in ap.iter_mut().zip(x.iter()) {
                *dst += (w * src).im;
            }
            w *= zeta;
        }
    }
    let scale = 1.0 / half as f64;
    for ap in a.iter_mut() {
        *ap *= scale;
        if ap.iter().any(|x| !x.is_finite()) {
            return None;
        }
    }
    let (rows, cols) = (k_blocks * n, k_blocks * l);
    let (b0, b1) = block_hankel(&a, 0.0);
    let svd = b0.svd(true, true);
    let (u, w_t) = (svd.u?, svd.v_t?);
    if svd.singular_values.iter().all(|&v| v == 0.0) {
        return Some(Vec::new());
    }
    let kept = kept_triplets(svd.singular_values.as_slice());
    let k = kept.len();
    let uk = DMatrix::from_fn(rows, k, |r, c| u[(r, kept[c])]);
    let wk = DMatrix::from_fn(cols, k, |r, c| w_t[(kept[c], r)] / svd.singular_values[kept[c]]);
    let d = uk.transpose() * b1 * wk;
    let mu = eigenvalues_of(&d)?;
    Some(
        mu.iter()
            .map(|m| Complex::new(ellipse.centre, 0.0) + m * rho)
            .filter(|z| ellipse.contains(*z, 0.0))
            .collect(),
    )
}

/// The eigenvalues of `T` inside the circle `|z − centre| < radius` (any complex centre: a
/// flutter root and its neighbours), by the same block-Hankel method without the conjugate
/// symmetry: `nodes` solves, complex moments `A_p = (1/N)·Σ w_j^{p+1}·T(z_j)⁻¹V`,
/// `z_j = centre + radius·w_j`.
pub(crate) fn eigenvalues_in_circle(
    mut solve: impl FnMut(Complex<f64>, &DMatrix<f64>) -> Option<DMatrix<Complex<f64>>>,
    n: usize,
    centre: Complex<f64>,
    radius: f64,
    expected: usize,
    nodes: usize,
) -> Option<Vec<Complex<f64>>> {
    if n == 0 {
        return Some(Vec::new());
    }
    let (l, k_blocks) = block_sizes(n, expected);
    let v = probe(n, l, 0x6d73_746d_6d00 + n as u64);
    let nodes = nodes.max(8);
    let zero = Complex::new(0.0, 0.0);
    let mut a: Vec<DMatrix<Complex<f64>>> = (0..2 * k_blocks).map(|_| DMatrix::from_element(n, l, zero)).collect();
    for j in 0..nodes {
        let theta = 2.0 * PI * (j as f64 + 0.5) / nodes as f64;
        let w = Complex::new(theta.cos(), theta.sin());
        let x = solve(centre + w * radius, &v)?;
        let mut f = w;
        for ap in a.iter_mut() {
            for (dst, src) in ap.iter_mut().zip(x.iter()) {
                *dst += f * src;
            }
            f *= w;
        }
    }
    let scale = 1.0 / nodes as f64;
    for ap in a.iter_mut() {
        *ap *= Complex::new(scale, 0.0);
        if ap.iter().any(|x| !(x.re.is_finite() && x.im.is_finite())) {
            return None;
        }
    }
    let (rows, cols) = (k_blocks * n, k_blocks * l);
    let (b0, b1) = block_hankel(&a, zero);
    let svd = b0.svd(true, true);
    let (u, w_t) = (svd.u?, svd.v_t?);
    let smax = svd.singular_values.iter().copied().fold(0.0, f64::max);
    if smax == 0.0 {
        return Some(Vec::new());
    }
    let kept = kept_triplets(svd.singular_values.as_slice());
    let k = kept.len();
    let uk = DMatrix::from_fn(rows, k, |r, c| u[(r, kept[c])]);
    let wk = DMatrix::from_fn(cols, k, |r, c| w_t[(kept[c], r)].conj() / svd.singular_values[kept[c]]);
    let d = uk.adjoint() * b1 * wk;
    let mut mu = None;
    for eps in [1e-15, 1e-14, 1e-13] {
        if let Some(schur) = nalgebra::Schur::try_new(d.clone(), eps, 200 * k.max(10)) {
            mu = schur.eigenvalues();
            break;
        }
    }
    Some(
        mu?.iter()
            .filter(|m| m.norm() < 1.0)
            .map(|m| centre + m * radius)
            .collect(),
    )
}

/// The eigenvalues of a small real matrix by the real Schur form, with a bounded number of QR
/// iterations: nalgebra's `complex_eigenvalues` iterates without bound, and its deflation test
/// at `ε` never passes on some near-multiple clusters (found on the core with four boosters);
/// at `10⁻¹⁵`, `10⁻¹⁴`, `10⁻¹³` relative it does, then a fixed well-conditioned similarity is
/// tried.
fn eigenvalues_of(d: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    let n = d.nrows();
    let max_iterations = 200 * n.max(10);
    for eps in [1e-15, 1e-14, 1e-13] {
        if let Some(s) = nalgebra::Schur::try_new(d.clone(), eps, max_iterations) {
            return Some(s.complex_eigenvalues().iter().copied().collect());
        }
    }
    let p = DMatrix::identity(n, n) + probe(n, n, 1) * 0.25;
    let p_inv = p.clone().try_inverse()?;
    nalgebra::Schur::try_new(&p * d * p_inv, 1e-14, max_iterations)
        .map(|s| s.complex_eigenvalues().iter().copied().collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `T(z) = diag(z − λ_i)` for a few λ, rotated by a fixed orthogonal-ish matrix.
    fn diag_solver(lambdas: Vec<f64>) -> impl FnMut(Complex<f64>, &DMatrix<f64>) -> Option<DMatrix<Complex<f64>>> {
        let n = lambdas.len();
        let q = probe(n, n, 7) + DMatrix::identity(n, n) * 3.0;
        move |z, v| {
            let t = DMatrix::from_fn(n, n, |i, j| {
                q[(i, j)] * Complex::new(1.0, 0.0) * (Complex::new(lambdas[j], 0.0) - z) * -1.0
            });
            let vc = v.map(|x| Complex::new(x, 0.0));
            t.lu().solve(&vc)
        }
    }

    #[test]
    fn triple_root_and_neighbours() {
        let ls = vec![1.0, 2.0, 2.0, 2.0, 2.5, 5.0, -3.0];
        let e = Ellipse {
            centre: 2.0,
            a: 0.8,
            b: 0.3,
        };
        let out = eigenvalues_inside(diag_solver(ls), 7, &e, 4, 64).unwrap();
        let mut re: Vec<f64> = out.iter().map(|z| z.re).collect();
        re.sort_by(f64::total_cmp);
        assert_eq!(re.len(), 4, "{:?}", out);
        for (x, y) in re.iter().zip([2.0, 2.0, 2.0, 2.5]) {
            assert!((x - y).abs() < 1e-8, "{re:?}");
        }
    }

    #[test]
    fn more_roots_than_columns() {
        // A 2×2 T(z) = [[sin z, 0],[0, sin 2z]] has zeros at kπ and kπ/2: inside (0.5, 7) there
        // are π, 2π (first) and π/2, π, 3π/2, 2π (second): 6 > n = 2.
        let solve = |z: Complex<f64>, v: &DMatrix<f64>| {
            let t = DMatrix::from_row_slice(
                2,
                2,
                &[z.sin(), Complex::new(0.0, 0.0), Complex::new(0.0, 0.0), (z * 2.0).sin()],
            );
            t.lu().solve(&v.map(|x| Complex::new(x, 0.0)))
        };
        let e = Ellipse {
            centre: 3.75,
            a: 3.25,
            b: 0.5,
        };
        let out = eigenvalues_inside(solve, 2, &e, 6, 256).unwrap();
        let mut re: Vec<f64> = out.iter().map(|z| z.re).collect();
        re.sort_by(f64::total_cmp);
        let expect = [0.5 * PI, PI, PI, 1.5 * PI, 2.0 * PI, 2.0 * PI];
        assert_eq!(re.len(), 6, "{:?}", out);
        for (x, y) in re.iter().zip(expect) {
            assert!((x - y).abs() < 1e-6, "{re:?}");
        }
    }

    #[test]
    fn near_triple_cluster_where_the_default_schur_stalls() {
        // A matrix of the core with four boosters's contour (a triple eigenvalue and one more):
        // nalgebra's Schur at ε does not deflate it.
        #[rustfmt::skip]
        let m = DMatrix::<f64>::from_row_slice(4, 4, &[
            -0.8366404426025061, -6.129124985321255e-14, -6.286637876939949e-14, 1.1009706213371828e-7,
            -6.161564314322021e-14, -0.8366404426025598, -9.798585554054995e-14, 1.7401691820850829e-7,
            -6.16685522092375e-14, -9.747237739166081e-14, -0.836640442602566, 1.8061882656184025e-7,
            1.1036300158387982e-7, 1.7401203993611375e-7, 1.8153573083418906e-7, -1.1633595566138735,
        ]);
        assert!(nalgebra::Schur::try_new(m.clone(), f64::EPSILON, 2000).is_none());
        let mut e: Vec<f64> = eigenvalues_of(&m).unwrap().iter().map(|z| z.re).collect();
        e.sort_by(f64::total_cmp);
        // The trace and the isolated eigenvalue (Gershgorin: within 5e-7 of −1.16336).
        assert!((e.iter().sum::<f64>() - m.trace()).abs() < 1e-13);
        assert!((e[0] + 1.1633595566138735).abs() < 1e-6 && e[1..].iter().all(|x| (x + 0.8366404426025).abs() < 1e-6));
    }

    #[test]
    fn complex_pair_in_a_circle_about_one_member() {
        let solve = |z: Complex<f64>, v: &DMatrix<f64>| {
            let one = Complex::new(1.0, 0.0);
            let t = DMatrix::from_row_slice(2, 2, &[z - one, one * 4.0, -one, z - one]);
            t.lu().solve(&v.map(|x| Complex::new(x, 0.0)))
        };
        let out = eigenvalues_in_circle(solve, 2, Complex::new(1.1, 1.9), 0.5, 1, 64).unwrap();
        assert_eq!(out.len(), 1, "{out:?}");
        assert!((out[0] - Complex::new(1.0, 2.0)).norm() < 1e-12, "{out:?}");
    }

    #[test]
    fn complex_pair() {
        // T(z) = [[z − 1, 4],[−1, z − 1]]: det = (z−1)² + 4, zeros 1 ± 2i.
        let solve = |z: Complex<f64>, v: &DMatrix<f64>| {
            let one = Complex::new(1.0, 0.0);
            let t = DMatrix::from_row_slice(2, 2, &[z - one, one * 4.0, -one, z - one]);
            t.lu().solve(&v.map(|x| Complex::new(x, 0.0)))
        };
        let e = Ellipse {
            centre: 1.0,
            a: 3.0,
            b: 3.0,
        };
        let out = eigenvalues_inside(solve, 2, &e, 2, 64).unwrap();
        assert_eq!(out.len(), 2);
        for z in &out {
            assert!((z.re - 1.0).abs() < 1e-10 && (z.im.abs() - 2.0).abs() < 1e-10, "{z}");
        }
    }
}
