//! Closed-form spectra of uniform Euler–Bernoulli beams: the roots `λL` of the frequency
//! equations, with `ω = (λL)²·√(EI/(m̄L⁴))`.

use std::f64::consts::PI;

/// The `n`-th (from 1) root of the free–free equation `cos x · cosh x = 1`, solved as
/// `cos x = sech x` (no overflow) by Newton from `(n + ½)π`: 4.730041, 7.853205, …
///
/// ```
/// let x = mstmm_testkit::spectra::free_free_lambda(1);
/// assert!((x - 4.730_040_744_862_704).abs() < 1e-14);
/// ```
pub fn free_free_lambda(n: usize) -> f64 {
    let mut x = (n as f64 + 0.5) * PI;
    for _ in 0..50 {
        let sech = 1.0 / x.cosh();
        let g = x.cos() - sech;
        let dg = -x.sin() - sech * x.tanh();
        let dx = g / dg;
        x -= dx;
        if dx.abs() < 1e-16 * x {
            break;
        }
    }
    x
}

/// `βL` of the cantilever's (clamped–free) mode `n` (from 1): the root of
/// `1 + cos β·cosh β = 0`, solved as `cos β + 1/cosh β = 0` (no overflow) by bisection in
/// `(2n − 1)π/2 ± 0.6` (from 1 for the first): 1.875104, 4.694091, …
///
/// ```
/// let b = mstmm_testkit::spectra::cantilever_beta(1);
/// assert!((b - 1.875_104_068_711_961).abs() < 1e-14);
/// ```
pub fn cantilever_beta(n: usize) -> f64 {
    let f = |b: f64| b.cos() + 1.0 / b.cosh();
    let c = (2 * n - 1) as f64 * PI / 2.0;
    let (mut lo, mut hi) = (if n == 1 { 1.0 } else { c - 0.6 }, c + 0.6);
    assert!(f(lo) * f(hi) < 0.0, "no sign change about mode {n}");
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(lo) * f(mid) <= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// `σ = (cosh β + cos β)/(sinh β + sin β)` of the cantilever's mode
/// `cosh βx − cos βx − σ·(sinh βx − sin βx)` at the root `β`, without overflow.
pub fn cantilever_sigma(b: f64) -> f64 {
    (1.0 + b.cos() / b.cosh()) / (b.tanh() + b.sin() / b.cosh())
}

/// `ω = (λL)²·√(EI/(m̄L⁴))` for the root `lambda_l` of a frequency equation.
pub fn omega(lambda_l: f64, length: f64, ei: f64, mass_per_length: f64) -> f64 {
    lambda_l * lambda_l * (ei / (mass_per_length * length.powi(4))).sqrt()
}

/// The boundary determinant of Beal's beam at `ω` (AIAA J. 3(3), 1965): the free–free beam
/// `EI = m̄ = L = 1` under a follower thrust `p` at its tail, the compressive force
/// `N = p·(1 − x)`, `(EI·Y'')'' + (N·Y')' = m̄·ω²·Y`. The coefficients are polynomials: the two
/// solutions that satisfy the tail conditions are power series (400 terms of the recurrence
/// `(k+1)(k+2)(k+3)(k+4)·a_{k+4} = ω²·a_k + p·(k+1)²·a_{k+1} − p·(k+1)(k+2)·a_{k+2}` from
/// `a_0 = 1` or `a_1 = 1`), and the natural frequencies are the roots of the 2×2 determinant
/// of `(Y''(1), Y'''(1))`.
pub fn beal_determinant(omega: f64, p: f64) -> f64 {
    let w2 = omega * omega;
    let mut cols = [(0.0, 0.0); 2];
    for (c, init) in [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]].iter().enumerate() {
        let mut a: Vec<f64> = init.to_vec();
        for k in 0..400usize {
            let kf = k as f64;
            let next = (w2 * a[k] + p * (kf + 1.0).powi(2) * a[k + 1] - p * (kf + 1.0) * (kf + 2.0) * a[k + 2])
                / ((kf + 1.0) * (kf + 2.0) * (kf + 3.0) * (kf + 4.0));
            a.push(next);
        }
        let (mut y2, mut y3) = (0.0, 0.0);
        for (k, &ak) in a.iter().enumerate() {
            let kf = k as f64;
            y2 += kf * (kf - 1.0) * ak;
            y3 += kf * (kf - 1.0) * (kf - 2.0) * ak;
        }
        cols[c] = (y2, y3);
    }
    cols[0].0 * cols[1].1 - cols[0].1 * cols[1].0
}

/// The natural frequencies `ω` (rad/s, ascending) of the `n`-th half-wave (`n` from 0) of a
/// uniform pinned–pinned Timoshenko beam of length `l` with `EI`, `m̄`, shear stiffness
/// `g = κGA` (N), rotary inertia `j = ρI` (kg·m) and axial force `s` (N, tension positive):
/// both branches of its spectrum (one where `j = 0`).
///
/// With `Y = A·sin kx`, `ψ = B·cos kx`, `k = nπ/l` (every pinned end condition `Y = M = 0` holds)
/// the equations of motion `(g·(Y' − ψ) + S·Y')' + m̄ω²Y = 0` and
/// `EI·ψ'' + g·(Y' − ψ) + Jω²ψ = 0` give
/// `[(g + S)k² − m̄λ]·(EIk² + g − Jλ) = g²k²` (`λ = ω²`), a quadratic in `λ`:
/// `m̄J·λ² − [m̄(EIk² + g) + J(g + S)k²]·λ + (g + S)EI·k⁴ + S·g·k² = 0`.
/// Its Euler–Bernoulli limit (`g → ∞`, `J = 0`) is `m̄λ = EIk⁴ + S·k²`.
///
/// `n = 0` is the shear mode `Y = 0`, `ψ = B` (uniform rotation, `M = 0`): the moment
/// equation leaves `g = Jλ`, so `ω = √(g/J)`, the cut-off frequency, whatever `S` (none where
/// `J = 0`).
///
/// ```
/// use mstmm_testkit::spectra::timoshenko_pinned_pinned;
/// // Stiff in shear, no rotary inertia: the Euler–Bernoulli value (π²·√(EI/m̄) for l = 1).
/// let w = timoshenko_pinned_pinned(1, 1.0, 1.0, 1.0, 1e12, 0.0, 0.0);
/// assert_eq!(w.len(), 1);
/// assert!((w[0] / std::f64::consts::PI.powi(2) - 1.0).abs() < 1e-10);
/// ```
pub fn timoshenko_pinned_pinned(n: usize, l: f64, ei: f64, m: f64, g: f64, j: f64, s: f64) -> Vec<f64> {
    if n == 0 {
        return if j > 0.0 { vec![(g / j).sqrt()] } else { Vec::new() };
    }
    let k = n as f64 * PI / l;
    let k2 = k * k;
    let a = m * j;
    let b = m * (ei * k2 + g) + j * (g + s) * k2;
    let c = (g + s) * ei * k2 * k2 + s * g * k2;
    if a == 0.0 {
        return vec![(c / b).sqrt()];
    }
    // Roots of aλ² − bλ + c = 0 without cancellation: q = (b + √(b² − 4ac))/2.
    let q = 0.5 * (b + (b * b - 4.0 * a * c).sqrt());
    let (lo, hi) = (c / q, q / a);
    vec![lo.sqrt(), hi.sqrt()]
}
