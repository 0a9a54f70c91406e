//! The damped eigenproblem `(K + i·K_η + i·ω·C − ω²·M)·φ = 0`: dashpots and spring loss
//! factors, solved densely by a shift-invert linearisation and refined root by root.
//!
//! ## Linearisation
//!
//! With `K_c = K + i·K_η` and the state `[φ; ωφ]` the quadratic problem is the linear pencil
//!
//! ```text
//! [K_c  iC] [φ ]       [0  M] [φ ]
//! [0    I ] [ωφ]  = ω ·[I  0] [ωφ],     i.e.  A z = ω B z,
//! ```
//!
//! of order `2n`. It is solved by shift-invert around `σ = −i·s`, `s = √τ` with the
//! undamped solver's shift scale `τ` (`100·min EI/(m̄L⁴)`): the operator `(A − σB)⁻¹B` has the
//! eigenvalues `μ = 1/(ω − σ)`, and every stable root (`Im ω ≥ 0`) lies at least `s` from
//! `σ`, so the lowest roots are the `μ` of largest modulus and the factorised matrix
//! `Q(σ) = K_c + s·C + s²·M` is far from singular (for a passive model its real part is
//! positive definite). Eliminating the second block row, with `X₁ = Q(σ)⁻¹(iC − σM)` and
//! `X₂ = Q(σ)⁻¹M`, the operator is `[[−X₁, X₂], [I − σX₁, σX₂]]`; its second block row is
//! scaled by `1/s` (the state `[φ; ωφ/s]`) so that all four blocks are of the same size. Its
//! `2n` eigenvalues are faer's (dense complex eigensolver), `ω = σ + 1/μ`.
//!
//! ## Refinement
//!
//! Every root that is kept (and every candidate zero root) is refined on the quadratic itself:
//! right and left null vectors `x`, `z` of `Q(ω)` by inverse iteration (dense complex LU of
//! `Q(ω)`, symmetrically diagonal-scaled, both started from the same deterministic vector),
//! then `ω ←` the root nearest `ω` of the scalar quadratic `zᴴ Q(ω) x = 0`
//! (`−zᴴMx·ω² + i·zᴴCx·ω + zᴴK_c x = 0`), three times at most. This is the two-sided
//! Rayleigh quotient of the undamped solver generalised: exact for an exact pair `(x, z)` and
//! second order in their errors. A refined root that moves more than `10⁻³|ω| + 10⁻⁶s` from
//! its dense value (a jump to a neighbour), or whose `|zᴴMx|` vanishes, keeps the dense value
//! (and is a zero root when `|ω| ≤ 10⁻⁴s`). Near zero (`|ω| ≤ 10⁻³s`) the refined root may
//! move anywhere within `2|ω| + 10⁻⁶s`: rounding splits the double root `ω² = 0` of an
//! undamped rigid-body mode into `±√δ`, measured up to `2.5·10⁻⁵s` apart, and its refinement
//! falls back towards zero.
//!
//! ## Rounding, zero modes, the pairing
//!
//! The sensitivity of a root to relative perturbations `ε` of every matrix entry is
//! `ε·|z|ᵀ(|K| + |K_η| + |ω||C| + |ω|²|M|)|x| / |zᴴ(iC − 2ωM)x|`; half of it
//! (the undamped solver's `ROUNDING_FACTOR`) is the
//! rounding level of the root. A root is a zero (rigid-body) root when
//! `|ω|² ≤ 4·ε·|z|ᵀ(…)|x| / |zᴴMx|` — the undamped solver's `|λ| ≤` level test in `λ = ω²`,
//! which is the right measure at an undamped rigid-body mode, a double root `ω² = 0` that
//! rounding splits into `±√δ`. An undamped rigid-body mode gives two zero roots, one damped by
//! a dashpot gives one (and a root `≈ i·c/m`); the number of rigid-body modes reported is the
//! dimension of the null space of `K_c` that they span: for every zero root a vector of it by
//! inverse iteration with `K_c + 10⁻¹⁰s²M` from a random start, and the numerical rank of these
//! unit vectors (singular values above `10⁻⁴` of the largest). (The null vector of `Q(ω)` at
//! the zero root itself would not do: there inverse iteration prefers an undamped rigid-body
//! mode, `|Q(ω)x| ≈ |ω|²m`, to a damped one, `≈ |ω|c`.)
//!
//! Without loss factors the roots come in pairs `ω`, `−ω̄`; with them the root `−ω̄` of the
//! pair belongs to the problem with `−η` and the roots with `Re ω < 0` are the growing,
//! non-causal ones of hysteretic damping. Either way only the roots with `Re ω ≥ 0` are
//! reported. A root with `|Re ω|` within four times its rounding level plus `16ε|ω|` lies on
//! the imaginary axis (overdamped): its real part is set to zero and it is reported once.

use faer::linalg::solvers::Solve;
use faer::{c64, Mat};
use nalgebra::Complex;

use crate::eigen::{singular_mass_error, ROUNDING_FACTOR};
use crate::error::FeError;
use crate::mesh::{assemble_refined, FeSystem, Mesh};
use crate::model::FeModel;
use crate::solve::{shift_scale, uses_timoshenko};
use crate::sparse::{Csr, Symbolic};

/// Largest number of degrees of freedom the dense damped solver accepts (its dense complex
/// eigensolver works on `2n × 2n`, `O(n³)` time and `O(n²)` memory).
pub const DAMPED_MAX_DOFS: usize = 1500;

/// Options of the damped solvers: the mesh and how many roots.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeDampedOptions {
    /// The mesh (for [`damped_frequencies_with_error`]: the coarsest one).
    pub mesh: Mesh,
    /// How many roots (zero roots not counted) to return, the lowest `|ω|`.
    pub count: usize,
}

impl Default for FeDampedOptions {
    /// Eight elements per piece, the lowest 12 roots.
    fn default() -> Self {
        FeDampedOptions {
            mesh: Mesh::PerPiece(8),
            count: 12,
        }
    }
}

impl FeDampedOptions {
    /// `PerPiece(n)` elements, the lowest `count` roots.
    pub fn lowest(count: usize, elements_per_piece: usize) -> Self {
        FeDampedOptions {
            mesh: Mesh::PerPiece(elements_per_piece),
            count,
        }
    }
}

/// `(|ω|, Im ω/|ω|)`, zero damping ratio for `ω = 0`.
fn natural_and_ratio(omega: Complex<f64>) -> (f64, f64) {
    let n = omega.norm();
    (n, if n > 0.0 { omega.im / n } else { 0.0 })
}

/// One root of the damped problem on one mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeDampedRoot {
    /// The root `ω` (rad/s): the mode is `φ·e^{iωt}`, decaying when `Im ω > 0`. For an
    /// underdamped viscous mode `ω = ω_n(√(1 − ζ²) + iζ)`; overdamped roots are imaginary.
    pub omega: Complex<f64>,
    /// The natural frequency `|ω|` (rad/s).
    pub natural_frequency: f64,
    /// The damping ratio `ζ = Im ω / |ω|`.
    pub damping_ratio: f64,
    /// Estimate of the floating-point error of `omega` (absolute, rad/s): its rounding level
    /// (module documentation of the damped solver: half the entrywise sensitivity) plus the
    /// last change of the refinement; for an unrefined root the dense eigensolver's
    /// `8ε‖T‖/|μ|²`. Not the discretisation error.
    pub rounding_error: f64,
    /// Whether the root was refined on the quadratic (else it is the dense eigensolver's).
    pub refined: bool,
}

/// The damped roots of one mesh ([`damped_frequencies`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FeDampedSpectrum {
    /// The lowest roots by `|ω|` with `Re ω ≥ 0`, zero roots excluded, at most the number
    /// asked for, ordered by `Re ω` ascending (the imaginary, overdamped ones first, by
    /// `Im ω`), ties by `Im ω`.
    pub roots: Vec<FeDampedRoot>,
    /// Number of rigid-body modes (`ω = 0`): the dimension of the null space spanned by the
    /// zero roots.
    pub zero_modes: usize,
    /// The computed values of every zero root (refined; diagnostics: how close to zero they
    /// come out). An undamped rigid-body mode contributes two.
    pub zero_roots: Vec<Complex<f64>>,
    /// Free degrees of freedom of the mesh.
    pub dofs: usize,
    /// Beam elements of the mesh.
    pub elements: usize,
    /// The shift distance `s` (rad/s), the shift being `σ = −i·s`.
    pub shift: f64,
}

impl FeDampedSpectrum {
    /// The roots `ω`, in the order of [`FeDampedSpectrum::roots`].
    pub fn omegas(&self) -> Vec<Complex<f64>> {
        self.roots.iter().map(|r| r.omega).collect()
    }
}

/// One root of [`damped_frequencies_with_error`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedRootEstimate {
    /// The Richardson-extrapolated root `ω` (rad/s).
    pub omega: Complex<f64>,
    /// `|ω|` of the extrapolated root.
    pub natural_frequency: f64,
    /// `Im ω/|ω|` of the extrapolated root.
    pub damping_ratio: f64,
    /// Error estimate of `omega` (absolute, rad/s): `|ω_R − ω_{h/2}|` (Euler–Bernoulli) or
    /// the change of the first Richardson level between the two mesh pairs (Timoshenko),
    /// plus the rounding level of the finest mesh and `4ε|ω|`.
    pub error: f64,
    /// The root on the coarse mesh `h`.
    pub coarse: Complex<f64>,
    /// The root on the mesh `h/2`.
    pub fine: Complex<f64>,
}

/// Result of [`damped_frequencies_with_error`].
#[derive(Debug, Clone, PartialEq)]
pub struct FeDampedEstimate {
    /// The extrapolated roots, the lowest `count` by `|ω|`, ordered like
    /// [`FeDampedSpectrum::roots`].
    pub roots: Vec<DampedRootEstimate>,
    /// Number of rigid-body modes (of the fine mesh).
    pub zero_modes: usize,
    /// The coarse-mesh solution.
    pub coarse: FeDampedSpectrum,
    /// The solution on the mesh `h/2`.
    pub fine: FeDampedSpectrum,
    /// With Timoshenko segments, the solution on the mesh `h/4`.
    pub finest: Option<FeDampedSpectrum>,
}

impl FeDampedEstimate {
    /// The extrapolated roots `ω`, in order.
    pub fn omegas(&self) -> Vec<Complex<f64>> {
        self.roots.iter().map(|r| r.omega).collect()
    }
}

fn c(re: f64, im: f64) -> c64 {
    c64::new(re, im)
}

fn to_nc(z: c64) -> Complex<f64> {
    Complex::new(z.re, z.im)
}

fn to_fc(z: Complex<f64>) -> c64 {
    c64::new(z.re, z.im)
}

/// The real sparse matrices of the damped problem as dense complex ones.
struct Dense {
    n: usize,
    k: Mat<c64>,
    c: Mat<c64>,
    m: Mat<c64>,
    /// `|K| + |K_η|`, `|C|`, `|M|` entrywise.
    abs_k: Mat<f64>,
    abs_c: Mat<f64>,
    abs_m: Mat<f64>,
}

fn densify(a: &Csr, scale: c64, into: &mut Mat<c64>, abs: &mut Mat<f64>) {
    for i in 0..a.n {
        for (j, v) in a.row(i) {
            into[(i, j)] += scale * v;
            abs[(i, j)] += v.abs();
        }
    }
}

impl Dense {
    fn new(sys: &FeSystem) -> Dense {
        let n = sys.len();
        let mut d = Dense {
            n,
            k: Mat::zeros(n, n),
            c: Mat::zeros(n, n),
            m: Mat::zeros(n, n),
            abs_k: Mat::zeros(n, n),
            abs_c: Mat::zeros(n, n),
            abs_m: Mat::zeros(n, n),
        };
        densify(&sys.k, c(1.0, 0.0), &mut d.k, &mut d.abs_k);
        densify(&sys.k_eta, c(0.0, 1.0), &mut d.k, &mut d.abs_k);
        densify(&sys.c, c(1.0, 0.0), &mut d.c, &mut d.abs_c);
        densify(&sys.m, c(1.0, 0.0), &mut d.m, &mut d.abs_m);
        d
    }

    /// `Q(ω) = K_c + iωC − ω²M`.
    fn q(&self, w: Complex<f64>) -> Mat<c64> {
        let (iw, w2) = (to_fc(Complex::<f64>::i() * w), to_fc(-w * w));
        Mat::from_fn(self.n, self.n, |i, j| {
            self.k[(i, j)] + iw * self.c[(i, j)] + w2 * self.m[(i, j)]
        })
    }
}

/// A dense LU of `D A D` (`D_ii = |A_ii|^{-1/2}`) solving `A x = b` and `Aᴴ x = b`.
struct ScaledLu {
    lu: faer::linalg::solvers::PartialPivLu<c64>,
    d: Vec<f64>,
}

impl ScaledLu {
    fn new(a: &Mat<c64>) -> ScaledLu {
        let n = a.nrows();
        let d: Vec<f64> = (0..n)
            .map(|i| {
                let v = a[(i, i)].norm();
                if v > 0.0 && v.is_finite() {
                    1.0 / v.sqrt()
                } else {
                    1.0
                }
            })
            .collect();
        let s = Mat::from_fn(n, n, |i, j| a[(i, j)] * (d[i] * d[j]));
        ScaledLu {
            lu: s.partial_piv_lu(),
            d,
        }
    }

    fn solve(&self, b: &Mat<c64>, adjoint: bool) -> Mat<c64> {
        let rhs = Mat::from_fn(b.nrows(), b.ncols(), |i, j| b[(i, j)] * self.d[i]);
        let x = if adjoint {
            self.lu.solve_adjoint(&rhs)
        } else {
            self.lu.solve(&rhs)
        };
        Mat::from_fn(b.nrows(), b.ncols(), |i, j| x[(i, j)] * self.d[i])
    }
}

/// A deterministic pseudo-random complex unit vector.
fn start(n: usize, seed: u64) -> Mat<c64> {
    let mut state = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ 0x94d0_49bb_1331_11eb;
    let mut next = || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let v = Mat::from_fn(n, 1, |_, _| c(next(), next()));
    normalized(v)
}

fn norm(v: &Mat<c64>) -> f64 {
    (0..v.nrows()).map(|i| v[(i, 0)].norm_sqr()).sum::<f64>().sqrt()
}

fn normalized(v: Mat<c64>) -> Mat<c64> {
    let s = norm(&v);
    if s > 0.0 && s.is_finite() {
        Mat::from_fn(v.nrows(), 1, |i, _| v[(i, 0)] * (1.0 / s))
    } else {
        v
    }
}

/// `zᴴ A x`.
fn form(z: &Mat<c64>, a: &Mat<c64>, x: &Mat<c64>) -> Complex<f64> {
    let ax = a * x;
    let mut s = Complex::new(0.0, 0.0);
    for i in 0..z.nrows() {
        s += to_nc(z[(i, 0)]).conj() * to_nc(ax[(i, 0)]);
    }
    s
}

/// `|z|ᵀ |A| |x|`.
fn abs_form(z: &Mat<c64>, a: &Mat<f64>, x: &Mat<c64>) -> f64 {
    let n = z.nrows();
    let ax: Vec<f64> = (0..n).map(|j| x[(j, 0)].norm()).collect();
    (0..n)
        .map(|i| z[(i, 0)].norm() * (0..n).map(|j| a[(i, j)] * ax[j]).sum::<f64>())
        .sum()
}

/// A refined root with its rounding measures.
struct Refined {
    omega: Complex<f64>,
    /// Rounding level of `ω` (absolute), or the dense level when not refined.
    rounding: f64,
    /// `4·ε·|z|ᵀ(…)|x|/|zᴴMx|`: the zero-root threshold of `|ω|²`.
    zero_level: f64,
    refined: bool,
}

/// Refines the dense root `w0` (see the module documentation).
fn refine(d: &Dense, w0: Complex<f64>, dense_level: f64, s: f64, seed: u64) -> Refined {
    let n = d.n;
    let mut w = w0;
    let mut x = start(n, seed);
    let mut z = x.clone();
    let mut change = f64::INFINITY;
    let mut levels = None;
    let mut ok = false;
    for _ in 0..3 {
        let shift = w + Complex::new(1e-10 * (w.norm() + s), 0.0);
        let lu = ScaledLu::new(&d.q(shift));
        let mut finite = true;
        for _ in 0..3 {
            let xn = normalized(lu.solve(&(&d.m * &x), false));
            let zn = normalized(lu.solve(&(&d.m * &z), true));
            if !(norm(&xn).is_finite() && norm(&zn).is_finite()) {
                finite = false;
                break;
            }
            x = xn;
            z = zn;
        }
        if !finite {
            break;
        }
        let a = -form(&z, &d.m, &x);
        let b = Complex::<f64>::i() * form(&z, &d.c, &x);
        let c0 = form(&z, &d.k, &x);
        let mx = norm(&(&d.m * &x));
        if a.norm().is_nan() || a.norm() <= 1e-8 * mx {
            break;
        }
        // Roots of a ω² + b ω + c0, in the cancellation-free form.
        let disc = (b * b - 4.0 * a * c0).sqrt();
        let q = if (b + disc).norm() >= (b - disc).norm() {
            -(b + disc) / 2.0
        } else {
            -(b - disc) / 2.0
        };
        let r1 = q / a;
        let r2 = if q.norm() > 0.0 { c0 / q } else { r1 };
        let next = if (r1 - w).norm() <= (r2 - w).norm() { r1 } else { r2 };
        // A jump to a neighbour is refused, except near zero, where rounding splits a double
        // root into `±√δ` (that may be `1e-5·s` wide) and the refined root may fall to zero.
        let near_zero = w0.norm() <= 1e-3 * s && next.norm() <= 2.0 * w0.norm() + 1e-6 * s;
        if !(next.re.is_finite() && next.im.is_finite())
            || (!near_zero && (next - w0).norm() > 1e-3 * w0.norm() + 1e-6 * s)
        {
            ok = false;
            break;
        }
        change = (next - w).norm();
        w = next;
        ok = true;
        let sens = f64::EPSILON
            * (abs_form(&z, &d.abs_k, &x)
                + w.norm() * abs_form(&z, &d.abs_c, &x)
                + w.norm_sqr() * abs_form(&z, &d.abs_m, &x));
        let deriv = (Complex::<f64>::i() * form(&z, &d.c, &x) - 2.0 * w * form(&z, &d.m, &x)).norm();
        levels = Some((sens / deriv, 4.0 * sens / a.norm()));
        if change <= 4.0 * f64::EPSILON * w.norm() {
            break;
        }
    }
    match (ok, levels) {
        (true, Some((lin, zero))) => Refined {
            omega: w,
            rounding: ROUNDING_FACTOR * lin + if change.is_finite() { change } else { 0.0 },
            zero_level: zero,
            refined: true,
        },
        _ => Refined {
            omega: w0,
            rounding: dense_level,
            zero_level: (1e-4 * s).powi(2),
            refined: false,
        },
    }
}

/// A vector of the null space of `K_c` by inverse iteration from a random start, with the
/// real shift `δ = −10⁻¹⁰s²` (in `λ = ω²` units) that amplifies every null direction alike: the
/// null vector of `Q(ω)` at a zero root `ω ≈ 10⁻⁵s` would not do, inverse iteration there
/// preferring an undamped rigid-body mode (`|Q(ω)x| ≈ ω²m`) to a damped one (`≈ ωc`).
fn null_vector(d: &Dense, s: f64, seed: u64) -> Mat<c64> {
    let delta = 1e-10 * s * s;
    let n = d.n;
    let a = Mat::from_fn(n, n, |i, j| d.k[(i, j)] + d.m[(i, j)] * delta);
    let lu = ScaledLu::new(&a);
    let mut x = start(n, seed);
    for _ in 0..3 {
        x = normalized(lu.solve(&(&d.m * &x), false));
    }
    x
}

/// Numerical rank of the unit vectors `vs` (singular values above `1e-4` of the largest).
fn rank(vs: &[Mat<c64>]) -> usize {
    if vs.is_empty() {
        return 0;
    }
    let n = vs[0].nrows();
    let a = Mat::from_fn(n, vs.len(), |i, j| vs[j][(i, 0)]);
    match a.singular_values() {
        Ok(sv) => {
            let top = sv.iter().copied().fold(0.0, f64::max);
            sv.iter().filter(|&&v| v > 1e-4 * top).count()
        }
        Err(_) => vs.len(),
    }
}

fn order_roots(a: &Complex<f64>, b: &Complex<f64>) -> std::cmp::Ordering {
    a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im))
}

/// The damped roots of one assembled mesh, the lowest `want` (by `|ω|`, zero roots excluded).
fn solve_damped(model: &FeModel, sys: &FeSystem, want: usize) -> Result<FeDampedSpectrum, FeError> {
    let n = sys.len();
    if n > DAMPED_MAX_DOFS {
        return Err(FeError::TooManyDofs {
            dofs: n,
            limit: DAMPED_MAX_DOFS,
        });
    }
    if Symbolic::default().cholesky(&sys.m).is_none() {
        return Err(match singular_mass_error(sys) {
            FeError::SingularMass { beam, x, dof, .. } => FeError::SingularMass {
                beam,
                name: model.beams[beam].name.clone(),
                x,
                dof,
            },
            other => other,
        });
    }
    let d = Dense::new(sys);

    // Factorise Q(σ) = K_c + sC + s²M, σ = −is, moving s if it is (numerically) singular.
    let mut s = shift_scale(model).sqrt();
    let mut factor = None;
    for _ in 0..8 {
        let sigma = Complex::new(0.0, -s);
        let q = d.q(sigma);
        let lu = ScaledLu::new(&q);
        let b = start(n, 0x5eed);
        let x = lu.solve(&b, false);
        let r = &q * &x - &b;
        let qn = q.norm_l2();
        if norm(&x).is_finite() && norm(&r) <= 1e-6 * (qn * norm(&x)).max(norm(&b)) {
            factor = Some(lu);
            break;
        }
        s *= 3.7;
    }
    let lu = factor.ok_or(FeError::SingularShift { sigma: -s })?;
    let sigma = Complex::new(0.0, -s);
    let sg = to_fc(sigma);
    // X₁ = Q⁻¹(iC − σM), X₂ = Q⁻¹M.
    let icm = Mat::from_fn(n, n, |i, j| c(0.0, 1.0) * d.c[(i, j)] - sg * d.m[(i, j)]);
    let x1 = lu.solve(&icm, false);
    let x2 = lu.solve(&d.m, false);
    let t = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => -x1[(i, j)],
        (true, false) => x2[(i, j - n)] * s,
        (false, true) => {
            let id = if i - n == j { c(1.0, 0.0) } else { c(0.0, 0.0) };
            (id - sg * x1[(i - n, j)]) * (1.0 / s)
        }
        (false, false) => sg * x2[(i - n, j - n)],
    });
    let tnorm = t.norm_l2();
    let mus = t.eigenvalues().map_err(|_| FeError::QrNoConvergence { order: 2 * n })?;
    let dmu = 8.0 * f64::EPSILON * tnorm;
    let mut raw: Vec<(Complex<f64>, f64)> = mus
        .into_iter()
        .map(to_nc)
        .filter(|mu| mu.norm() > 100.0 * dmu)
        .map(|mu| (sigma + mu.inv(), dmu / mu.norm_sqr()))
        .collect();
    raw.sort_by(|a, b| a.0.norm().total_cmp(&b.0.norm()));

    let mut zero_roots = Vec::new();
    let mut zero_vectors = Vec::new();
    let mut kept: Vec<FeDampedRoot> = Vec::new();
    for (idx, &(w0, level)) in raw.iter().enumerate() {
        if kept.len() >= want {
            break;
        }
        // The partner −ω̄ of a kept root (or a growing root of hysteretic damping).
        if w0.re < -1e-6 * w0.norm() && w0.norm() > 1e-4 * s {
            continue;
        }
        let r = refine(&d, w0, level, s, 0x0dd5_eed0 + idx as u64);
        if r.omega.norm_sqr() <= r.zero_level {
            zero_roots.push(r.omega);
            zero_vectors.push(null_vector(&d, s, 0x2e50 + idx as u64));
            continue;
        }
        let mut omega = r.omega;
        if omega.re.abs() <= 4.0 * r.rounding + 16.0 * f64::EPSILON * omega.norm() {
            omega.re = 0.0;
        } else if omega.re < 0.0 {
            continue;
        }
        let (natural_frequency, damping_ratio) = natural_and_ratio(omega);
        kept.push(FeDampedRoot {
            omega,
            natural_frequency,
            damping_ratio,
            rounding_error: r.rounding,
            refined: r.refined,
        });
    }
    kept.sort_by(|a, b| order_roots(&a.omega, &b.omega));
    Ok(FeDampedSpectrum {
        roots: kept,
        zero_modes: rank(&zero_vectors),
        zero_roots,
        dofs: n,
        elements: sys.elements(),
        shift: s,
    })
}

/// The damped roots of `model` on the mesh `options.mesh`: the lowest `options.count` by
/// `|ω|` with `Re ω ≥ 0`, zero (rigid-body) roots excluded and counted in
/// [`FeDampedSpectrum::zero_modes`], ordered by `Re ω` (see [`FeDampedSpectrum::roots`]).
///
/// Solves `(K + i·K_η + i·ω·C − ω²·M)·φ = 0` with the dashpots (`C`) and the springs' loss
/// factors (`K_η`) of the model; the undamped part (`K`, `M`) is that of [`frequencies`]
/// (axial forces and models, Timoshenko segments, offset masses). Dense: at most
/// [`DAMPED_MAX_DOFS`] degrees of freedom.
///
/// ```
/// use mstmm_fem::{damped_frequencies, FeBeam, FeBoundary, FeDampedOptions, FeModel};
///
/// // A pinned–pinned beam with a light dashpot to the ground at a quarter of its length.
/// let mut model = FeModel::new();
/// model.add_beam(FeBeam::uniform("b", FeBoundary::Pinned, FeBoundary::Pinned, 2.0, 1.0e4, 10.0, 0.0));
/// model.add_ground_dashpot((0, 0.5), 5.0);
/// let s = damped_frequencies(&model, &FeDampedOptions::lowest(3, 16))?;
/// let first = s.roots[0];
/// assert!(first.omega.im > 0.0 && first.damping_ratio < 0.05); // decaying, lightly damped
/// # Ok::<(), mstmm_fem::FeError>(())
/// ```
///
/// [`frequencies`]: crate::frequencies
pub fn damped_frequencies(model: &FeModel, options: &FeDampedOptions) -> Result<FeDampedSpectrum, FeError> {
    if options.count == 0 {
        return Err(FeError::NoModesRequested);
    }
    let sys = assemble_refined(model, options.mesh, 1)?;
    solve_damped(model, &sys, options.count)
}

/// The square root of `w2` nearest `near`; on the imaginary axis when both `on_axis` roots are.
fn root_near(w2: Complex<f64>, near: Complex<f64>, on_axis: [Complex<f64>; 2]) -> Complex<f64> {
    let r = w2.sqrt();
    let mut w = if (r - near).norm() <= (-r - near).norm() { r } else { -r };
    if on_axis.iter().all(|z| z.re == 0.0) {
        w.re = 0.0;
    }
    w
}

/// For every root of `fine`, the index of the nearest unused root of `coarse` (greedy, in the
/// order of `fine` by `|ω|`).
fn match_roots(fine: &[Complex<f64>], coarse: &[Complex<f64>]) -> Vec<Option<usize>> {
    let mut used = vec![false; coarse.len()];
    let mut order: Vec<usize> = (0..fine.len()).collect();
    order.sort_by(|&a, &b| fine[a].norm().total_cmp(&fine[b].norm()));
    let mut out = vec![None; fine.len()];
    for i in order {
        let best = (0..coarse.len())
            .filter(|&j| !used[j])
            .min_by(|&a, &b| (coarse[a] - fine[i]).norm().total_cmp(&(coarse[b] - fine[i]).norm()));
        if let Some(j) = best {
            used[j] = true;
            out[i] = Some(j);
        }
    }
    out
}

/// The damped roots on the mesh `h = options.mesh` and on the mesh with every element halved
/// (with Timoshenko segments also on `h/4`), Richardson-extrapolated.
///
/// Hermite elements make the roots converge like `h⁴` (`ω` is a smooth function of the
/// matrices away from a multiple root; the test `damped.rs` measures the order 4 on three
/// meshes). The extrapolation is done on `ω²`, as in
/// [`frequencies_with_error`](crate::frequencies_with_error):
/// `ω²_R = (16 ω²_{h/2} − ω²_h)/15`, `ω_R` the square root nearest `ω_{h/2}`. Extrapolating
/// `ω` instead would be as good in order (the two differ by `O(h⁸)`, a relative
/// `(ω_h/ω − 1)²/32`), but `ω²` makes the undamped limit reproduce `frequencies_with_error`
/// to rounding (`ω` differed by 1e-8 for the sixth mode of a free–free beam at 8 elements),
/// and `ω² = (K + iK_η)/M`-like is the quantity that is linear in the hysteretic stiffness.
/// Imaginary (overdamped) roots have a negative real `ω²` and stay on the axis. With
/// Timoshenko segments (order `h²`) two levels, `r = (4ω²_{h/2} − ω²_h)/3` on both pairs and
/// `ω²_R = (16r₂ − r₁)/15`, the error being the change `|√r₁ − √r₂|` of the first level.
/// Without them the error estimate is `|ω_R − ω_{h/2}|`. Both add the rounding level of the
/// finest mesh and `4ε|ω|`.
///
/// Roots are matched between meshes by nearest neighbour (each coarse root used once), from
/// `count + 4` roots computed on every mesh; the `count` lowest extrapolated roots by `|ω|` are
/// returned, ordered by `Re ω` (see [`FeDampedSpectrum::roots`]). The meshes must agree on the
/// number of rigid-body modes, else [`FeError::InconsistentMeshes`] (whose `coarse_other` and
/// `fine_other` then count the roots kept on the two meshes).
pub fn damped_frequencies_with_error(model: &FeModel, options: &FeDampedOptions) -> Result<FeDampedEstimate, FeError> {
    if options.count == 0 {
        return Err(FeError::NoModesRequested);
    }
    let want = options.count + 4;
    let coarse = solve_damped(model, &assemble_refined(model, options.mesh, 1)?, want)?;
    let fine = solve_damped(model, &assemble_refined(model, options.mesh, 2)?, want)?;
    let finest = if uses_timoshenko(model) {
        Some(solve_damped(model, &assemble_refined(model, options.mesh, 4)?, want)?)
    } else {
        None
    };
    let inconsistent = |a: &FeDampedSpectrum, b: &FeDampedSpectrum| FeError::InconsistentMeshes {
        coarse_zero: a.zero_modes,
        fine_zero: b.zero_modes,
        coarse_other: a.roots.len(),
        fine_other: b.roots.len(),
    };
    if coarse.zero_modes != fine.zero_modes {
        return Err(inconsistent(&coarse, &fine));
    }
    if let Some(f) = &finest {
        if f.zero_modes != fine.zero_modes {
            return Err(inconsistent(&fine, f));
        }
    }
    let (wc, wf) = (coarse.omegas(), fine.omegas());
    let fine_to_coarse = match_roots(&wf, &wc);
    let mut out = Vec::new();
    match &finest {
        None => {
            for (i, m) in fine_to_coarse.iter().enumerate() {
                let Some(j) = *m else { continue };
                let (c0, f0) = (wc[j], wf[i]);
                let w = root_near((16.0 * f0 * f0 - c0 * c0) / 15.0, f0, [c0, f0]);
                let error = (w - f0).norm() + fine.roots[i].rounding_error + 4.0 * f64::EPSILON * w.norm();
                out.push((w, error, c0, f0));
            }
        }
        Some(finest) => {
            let wff = finest.omegas();
            let finest_to_fine = match_roots(&wff, &wf);
            for (k, m) in finest_to_fine.iter().enumerate() {
                let Some(i) = *m else { continue };
                let Some(j) = fine_to_coarse[i] else { continue };
                let (c0, f0, ff) = (wc[j], wf[i], wff[k]);
                let r1 = (4.0 * f0 * f0 - c0 * c0) / 3.0;
                let r2 = (4.0 * ff * ff - f0 * f0) / 3.0;
                let w = root_near((16.0 * r2 - r1) / 15.0, ff, [c0, ff]);
                // As the undamped solver: the change of the first level between the pairs.
                let (w1, w2) = (root_near(r1, f0, [c0, f0]), root_near(r2, ff, [f0, ff]));
                let error = (w1 - w2).norm() + finest.roots[k].rounding_error + 4.0 * f64::EPSILON * w.norm();
                out.push((w, error, c0, f0));
            }
        }
    }
    out.sort_by(|a, b| a.0.norm().total_cmp(&b.0.norm()));
    out.truncate(options.count);
    out.sort_by(|a, b| order_roots(&a.0, &b.0));
    let roots = out
        .into_iter()
        .map(|(omega, error, coarse, fine)| {
            let (natural_frequency, damping_ratio) = natural_and_ratio(omega);
            DampedRootEstimate {
                omega,
                natural_frequency,
                damping_ratio,
                error,
                coarse,
                fine,
            }
        })
        .collect();
    Ok(FeDampedEstimate {
        roots,
        zero_modes: fine.zero_modes,
        coarse,
        fine,
        finest,
    })
}
