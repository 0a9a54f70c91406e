//! The root search of one connected part: scan, bracket and refine with Brent, then prove
//! completeness with an argument-principle count of the zeros of `Δ(ω²)` in a box around the
//! searched interval, refining wherever the count and the roots found disagree.

use crate::bounds::SpectrumBounds;
use crate::brent::{brent_min, brent_root};
use crate::contour::{self, Ellipse};
use crate::det::{balance, DetWorkspace, ScaledDet, SparseDetWorkspace};
use crate::error::SolveError;
use mstmm_compiler::{CompiledPart, Evaluator, StackedEvaluator, Stage};
use mstmm_elements::{Complex, PointElement};
use mstmm_topology::ComponentKind;
use nalgebra::DMatrix;
use std::f64::consts::PI;

/// Growth of a condensed transfer product (a path's `wave·√ω + static + Σ ln(1 + mass·ω²)`,
/// see `PathGrowth`) above which `Δ` is taken from the stacked matrix.
pub const STACKED_GROWTH: f64 = 10.0;

/// Growth up to which the condensed `Δ` serves where only its sign (the scan grid) or its
/// phase (the count) matters: a relative error of about `ε·e^30/2 ≈ 10⁻³`.
pub const COARSE_GROWTH: f64 = 30.0;

/// Largest extent of the provable region (floor below 0, height) counted, in units of the
/// searched range `max(|z_right|, |lowest root|, ω_scale²)` (see [`SolveError::RegionTooLarge`]).
pub const MAX_REGION: f64 = 1e7;

/// Relative gap in `Re λ` below which roots share a counting sub-box (a cluster).
pub const CLUSTER_GAP: f64 = 1e-4;

/// Relative singular-value threshold for the null-space dimension of the equilibrated `Ū`.
pub const NULLITY_TOLERANCE: f64 = 1e-9;

/// The growth of one path's condensed transfer product at `|ω|`: `ln` of how far its entries
/// can exceed the result they cancel to, `wave·√ω + static + Σ ln(1 + mass·ω²)`.
///
/// The beams give `Σβl` (`βl = l·(m̄ω²/EI)^{1/4}`, the `cosh βl` of their exponentials) and
/// `Σ l·√(|S|/EI)` (the axial force); each point element and spring gives `ln(1 + κ)` with its
/// dimensionless stiffness against the beam's bending stiffness `EI/L³` (a stiff ground spring
/// or a heavy mass puts `κ·Y` into `Q`, which the next beam turns back into `κ·Y`; a soft
/// spring between beams puts `Q/K` into `Y`).
#[derive(Debug, Clone, Default)]
struct PathGrowth {
    wave: f64,
    static_: f64,
    /// `m·L³/EI + J·L/EI` of the lumped masses on the path.
    masses: Vec<f64>,
}

impl PathGrowth {
    fn at(&self, omega_abs: f64) -> f64 {
        let w2 = omega_abs * omega_abs;
        self.wave * omega_abs.sqrt() + self.static_ + self.masses.iter().map(|m| (m * w2).ln_1p()).sum::<f64>()
    }
}

/// What the growth estimate and the frequency scale need of one beam of a part.
#[derive(Debug, Clone, Copy)]
struct BeamScales {
    /// Length, m.
    length: f64,
    /// Softest `EI` of its segments.
    ei: f64,
    /// Heaviest `m̄` of its segments.
    mass: f64,
    /// Smallest axial force of its segments (tension positive).
    axial: f64,
}

/// A root of one part: `λ = ω²` with its multiplicity.
///
/// A stable root has real `λ ≥ 0` and `ω = √λ`; a root at real `λ < 0` is a divergence (a static
/// instability: the motion grows like `e^{√−λ·t}`), a complex `λ` a flutter (its conjugate is a
/// root too, listed separately). For unstable roots `omega` is `Re √λ` (`0` for a divergence).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// Angular frequency `Re √λ`, rad/s.
    pub omega: f64,
    /// `λ = ω²`, rad²/s².
    pub lambda: Complex<f64>,
    /// Multiplicity (null-space dimension; 1 for a simple root).
    pub multiplicity: usize,
    /// Whether this is the rigid-body root at `ω = 0`.
    pub rigid_body: bool,
    /// Estimated error of `omega` (rad/s) from the rounding noise of `Δ` near the root (see
    /// [`PartSolver::root_error`]); `0` for rigid-body roots. For an unstable root, the error
    /// of `|√λ|`.
    pub error: f64,
}

impl Root {
    /// A real root at `ω ≥ 0`.
    pub fn real(omega: f64, multiplicity: usize) -> Self {
        Self {
            omega,
            lambda: Complex::new(omega * omega, 0.0),
            multiplicity,
            rigid_body: false,
            error: 0.0,
        }
    }

    /// A root at `λ` (any sign, possibly complex).
    pub fn at_lambda(lambda: Complex<f64>, multiplicity: usize) -> Self {
        Self {
            omega: lambda.sqrt().re.abs(),
            lambda,
            multiplicity,
            rigid_body: false,
            error: 0.0,
        }
    }

    /// Whether `λ` is real and non-negative (an oscillation that neither grows nor decays).
    pub fn is_stable(&self) -> bool {
        self.lambda.im == 0.0 && self.lambda.re >= 0.0
    }
}

/// The argument-principle check of one part.
#[derive(Debug, Clone, PartialEq)]
pub struct CompletenessCheck {
    /// 1-based part.
    pub part: usize,
    /// The box: `Re ω² ∈ [z_left, z_right]`, `0 ≤ |Im ω²| ≤ height`.
    pub z_left: f64,
    /// Right edge of the box in `ω²`.
    pub z_right: f64,
    /// Half height of the box.
    pub height: f64,
    /// Zeros of `Δ` counted in the box (rounded winding number).
    pub counted: i64,
    /// Roots found, with multiplicity, rigid-body roots included.
    pub found: usize,
    /// Largest distance of a sub-box winding number from an integer (a quality measure).
    pub worst_rounding: f64,
    /// Complex `Δ` evaluations spent on the count.
    pub evaluations: usize,
}

/// Search state of one part.
pub struct PartSolver {
    /// 1-based index of the part.
    pub index: usize,
    /// The compiled part.
    pub compiled: CompiledPart,
    real: Evaluator<f64>,
    complex: Evaluator<Complex<f64>>,
    det_real: DetWorkspace<f64>,
    det_complex: DetWorkspace<Complex<f64>>,
    stacked_real: StackedEvaluator<f64>,
    stacked_complex: StackedEvaluator<Complex<f64>>,
    sparse_real: SparseDetWorkspace<f64>,
    sparse_complex: SparseDetWorkspace<Complex<f64>>,
    /// `(−1)^n_conn`: `det(stacked) = stacked_sign · det(Ū_all)`.
    stacked_sign: f64,
    /// Growth of the condensed transfer products, per path from a tip to the root.
    growth: Vec<PathGrowth>,
    /// A provable lower bound of `Re λ` over the part's spectrum (`0` without compression or
    /// follower loads; see `bounds`).
    lambda_floor: f64,
    /// The provable region of the spectrum.
    bounds: SpectrumBounds,
    /// Real `Δ` evaluations so far.
    pub real_evaluations: usize,
    /// Complex `Δ` evaluations so far.
    pub complex_evaluations: usize,
    /// A frequency scale of the part (rad/s): the first free–free frequency of its softest
    /// beam (with the string term of a beam in tension), used only to size the first scan.
    pub omega_scale: f64,
}

impl std::fmt::Debug for PartSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PartSolver")
            .field("index", &self.index)
            .finish_non_exhaustive()
    }
}

fn wrap(d: f64) -> f64 {
    let mut d = d % (2.0 * PI);
    if d > PI {
        d -= 2.0 * PI;
    } else if d < -PI {
        d += 2.0 * PI;
    }
    d
}

impl PartSolver {
    /// Prepares the search of `compiled` (part `index`, 1-based).
    pub fn new(index: usize, compiled: CompiledPart) -> Self {
        let real = compiled.evaluator::<f64>();
        let complex = compiled.evaluator::<Complex<f64>>();
        let n = real.columns(Stage::Reduced);
        let stacked_real = compiled.stacked_evaluator::<f64>(0.0);
        let stacked_complex = compiled.stacked_evaluator::<Complex<f64>>(0.0);
        let n_stacked = stacked_real.size();
        let stacked_sign = if stacked_real.connections() % 2 == 0 { 1.0 } else { -1.0 };
        // Per beam of the part: its length, softest EI, heaviest m̄ and smallest axial force
        // (tension positive).
        let mut beams: std::collections::BTreeMap<usize, BeamScales> = Default::default();
        for c in &compiled.part.components {
            if let ComponentKind::Piece { beam, x1, segments, .. } = &c.kind {
                let b = beams.entry(*beam).or_insert(BeamScales {
                    length: 0.0,
                    ei: f64::INFINITY,
                    mass: 0.0,
                    axial: f64::INFINITY,
                });
                b.length = b.length.max(*x1);
                for s in segments {
                    b.ei = b.ei.min(s.ei());
                    b.mass = b.mass.max(s.mass_per_length());
                    b.axial = b.axial.min(s.axial_force());
                }
            }
        }
        // The largest bending scale EI/L³ over the beams of the part, each beam with its softest
        // EI (for springs between beams).
        let beam_stiffness = beams
            .values()
            .filter(|b| b.length > 0.0)
            .map(|b| b.ei / b.length.powi(3))
            .fold(0.0_f64, f64::max);
        let growth = compiled
            .equations
            .paths
            .iter()
            .map(|path| {
                let mut g = PathGrowth::default();
                for f in path {
                    match &compiled.part.components[f.component].kind {
                        ComponentKind::Piece { segments, .. } => {
                            for s in segments {
                                g.wave += s.length() * (s.mass_per_length() / s.ei()).sqrt().sqrt();
                                g.static_ += s.length() * (s.axial_force().abs() / s.ei()).sqrt();
                            }
                        }
                        ComponentKind::Point { beam, element, .. } => {
                            // A point element adds f·Y to Q and c·Θ to M; against the bending
                            // stiffness of its beam, κ = |f|·L³/EI + |c|·L/EI.
                            let (l, ei) = beams.get(beam).map_or((1.0, 1.0), |b| (b.length, b.ei));
                            let term = match *element {
                                PointElement::GroundSpring { stiffness } => (stiffness * l.powi(3) / ei, 0.0),
                                PointElement::RotationalGroundSpring { stiffness } => (stiffness * l / ei, 0.0),
                                PointElement::LumpedMass { mass, rotary_inertia } => {
                                    (0.0, mass * l.powi(3) / ei + rotary_inertia * l / ei)
                                }
                            };
                            if term.1 > 0.0 {
                                g.masses.push(term.1);
                            } else {
                                g.static_ += term.0.ln_1p();
                            }
                        }
                        ComponentKind::Spring { element, .. } => {
                            // A spring on the path adds Q/K to Y: κ = (EI/L³)/K.
                            g.static_ += (beam_stiffness / element.stiffness()).ln_1p();
                        }
                        ComponentKind::Body { .. } => {}
                    }
                }
                g
            })
            .collect();
        // Frequency scale: the first free–free bending frequency 22.37·√(EI/(m̄L⁴)) of each
        // beam, raised by the string term (π/L)·√(S/m̄) of a beam in tension throughout;
        // smallest over beams.
        let mut scale = f64::INFINITY;
        for b in beams.values() {
            let (l, m) = (b.length, b.mass);
            if l > 0.0 && m > 0.0 {
                let bending = 22.37_f64.powi(2) * b.ei / (m * l.powi(4));
                scale = scale.min((bending + PI * PI * b.axial.max(0.0) / (m * l * l)).sqrt());
            }
        }
        if !scale.is_finite() {
            scale = 1.0;
        }
        let bounds = SpectrumBounds::new(&compiled.part.components, &compiled.part.boundaries);
        Self {
            index,
            compiled,
            real,
            complex,
            det_real: DetWorkspace::new(n),
            det_complex: DetWorkspace::new(n),
            stacked_real,
            stacked_complex,
            sparse_real: SparseDetWorkspace::new(n_stacked),
            sparse_complex: SparseDetWorkspace::new(n_stacked),
            stacked_sign,
            growth,
            lambda_floor: 1.05 * bounds.floor(),
            bounds,
            real_evaluations: 0,
            complex_evaluations: 0,
            omega_scale: scale,
        }
    }

    /// Sizes the stacked matrix's sub-pieces for frequencies up to at least `omega` (rebuilt
    /// with 50 % margin when needed). Sub-pieces add four unknowns each, so the sign
    /// `(−1)^n_conn` does not change.
    pub fn design_for(&mut self, omega: f64) {
        if omega > self.stacked_real.omega_design() {
            let design = 1.5 * omega;
            self.stacked_real = self.compiled.stacked_evaluator::<f64>(design);
            self.stacked_complex = self.compiled.stacked_evaluator::<Complex<f64>>(design);
            debug_assert_eq!(
                if self.stacked_real.connections() % 2 == 0 {
                    1.0
                } else {
                    -1.0
                },
                self.stacked_sign
            );
        }
    }

    /// The stacked evaluator (for mode shapes).
    pub fn stacked(&self) -> &StackedEvaluator<f64> {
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
    fn growth_at(&self, omega_abs: f64) -> f64 {
        self.growth.iter().map(|g| g.at(omega_abs)).fold(0.0, f64::max)
    }

    /// The scaled characteristic determinant at real `ω`: from the condensed `Ū_all` where it
    /// is accurate, from the stacked matrix (same roots and sign) above that.
    pub fn det(&mut self, omega: f64) -> ScaledDet<f64> {
        self.det_below(omega, STACKED_GROWTH)
    }

    /// `Δ` for the scan grid, where only its sign matters: the condensed matrix is used up to
    /// a growth of [`COARSE_GROWTH`] (a relative error of about `10⁻³`).
    fn det_coarse(&mut self, omega: f64) -> ScaledDet<f64> {
        self.det_below(omega, COARSE_GROWTH)
    }

    /// `Δ` from the condensed matrix while its growth is at most `limit`, else from the stacked
    /// one.
    fn det_below(&mut self, omega: f64, limit: f64) -> ScaledDet<f64> {
        self.real_evaluations += 1;
        if self.growth_at(omega.abs()) > limit {
            self.stacked_det(omega)
        } else {
            let u = self.real.evaluate(omega * omega, Stage::Reduced);
            self.det_real.scaled_det(u)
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
    fn stacked_det(&mut self, omega: f64) -> ScaledDet<f64> {
        let n = self.stacked_real.size();
        let t = self.stacked_real.evaluate_triplets(omega * omega);
        let mut d = self.sparse_real.scaled_det(n, t);
        d.phase *= self.stacked_sign;
        d
    }

    /// The stacked matrix at real `ω` (a copy).
    pub fn stacked_matrix(&mut self, omega: f64) -> DMatrix<f64> {
        self.stacked_real.evaluate(omega * omega).clone()
    }

    /// Number of connection unknowns of the stacked matrix (they come first; the boundary
    /// unknowns follow in the reduced column order).
    pub fn stacked_connections(&self) -> usize {
        self.stacked_real.connections()
    }

    /// `Δ_scaled(ω) ∈ [−1, 1]`.
    pub fn f(&mut self, omega: f64) -> f64 {
        self.det(omega).value()
    }

    /// The coarse `Δ` of the scan grid, with an error where it is not a number (overflow of
    /// the transfer matrices far beyond the useful range).
    fn det_coarse_checked(&mut self, omega: f64) -> Result<ScaledDet<f64>, SolveError> {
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
        if self.growth_at(z.norm().sqrt()) > COARSE_GROWTH {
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
    pub fn evaluator(&mut self) -> &mut Evaluator<f64> {
        &mut self.real
    }

    /// Singular values (descending) of the equilibrated `Ū(ω)` (of the stacked matrix where
    /// [`uses_stacked`](Self::uses_stacked)); the null-space dimensions agree.
    pub fn singular_values(&mut self, omega: f64) -> Vec<f64> {
        self.real_evaluations += 1;
        let mut eq = if self.uses_stacked(omega.abs()) {
            self.stacked_real.evaluate(omega * omega).clone()
        } else {
            self.real.evaluate(omega * omega, Stage::Reduced).clone()
        };
        // Balanced to convergence, not once as for the determinant: one pass leaves singular
        // values far below the largest that are only units (see `balance`).
        balance(&mut eq);
        let mut s: Vec<f64> = eq.singular_values().iter().copied().collect();
        s.sort_by(|a, b| b.total_cmp(a));
        s
    }

    /// Null-space dimension of `Ū(ω)`: singular values below [`NULLITY_TOLERANCE`] × the largest.
    pub fn nullity(&mut self, omega: f64) -> usize {
        let s = self.singular_values(omega);
        let max = s.first().copied().unwrap_or(0.0);
        s.iter().filter(|&&v| v <= NULLITY_TOLERANCE * max).count()
    }

    fn phase(&mut self, z: Complex<f64>) -> Result<f64, SolveError> {
        let d = self.det_complex(z);
        let p = d.phase.arg();
        if p.is_finite() {
            Ok(p)
        } else {
            Err(SolveError::ContourUnresolved {
                part: self.index,
                at: z.re,
            })
        }
    }

    /// Phase change of `Δ` along the segment `z0 → z1`, sampled at most `step` apart and
    /// refined until every accepted step changes the phase by at most π/4 *and* its midpoint
    /// confirms it (both halves at most π/4 and adding up), which guards against a full turn
    /// hidden between two samples.
    fn track(&mut self, z0: Complex<f64>, z1: Complex<f64>, step: f64) -> Result<f64, SolveError> {
        let len = (z1 - z0).norm();
        let n0 = ((len / step).ceil() as usize).clamp(4, 100_000);
        let point = |t: f64| z0 + (z1 - z0) * t;
        let mut total = 0.0;
        let mut ta = 0.0;
        let mut pa = self.phase(point(0.0))?;
        for i in 1..=n0 {
            let tb = i as f64 / n0 as f64;
            let pb = self.phase(point(tb))?;
            let mut stack = vec![(ta, pa, tb, pb, 0u32)];
            while let Some((a, p_a, b, p_b, depth)) = stack.pop() {
                let d = wrap(p_b - p_a);
                let m = 0.5 * (a + b);
                let p_m = self.phase(point(m))?;
                let (d1, d2) = (wrap(p_m - p_a), wrap(p_b - p_m));
                if d.abs() <= PI / 4.0 && d1.abs() <= PI / 4.0 && d2.abs() <= PI / 4.0 && (d1 + d2 - d).abs() < 1e-9 {
                    total += d;
                    continue;
                }
                if depth >= 48 {
                    return Err(SolveError::ContourUnresolved {
                        part: self.index,
                        at: point(m).re,
                    });
                }
                stack.push((m, p_m, b, p_b, depth + 1));
                stack.push((a, p_a, m, p_m, depth + 1));
            }
            ta = tb;
            pa = pb;
        }
        Ok(total)
    }

    /// Winding numbers of `Δ(ω²)` in the boxes `[x_i, x_{i+1}] × [−h, h]` of the real
    /// breakpoints `xs` (ascending, in `ω²`). By the symmetry `Δ(z̄) = conj Δ(z)` only the
    /// upper half of each box is traversed: count = (1/π)·Δarg along `x_{i+1} → x_{i+1} + ih →
    /// x_i + ih → x_i`.
    pub fn count_boxes(&mut self, xs: &[f64], h: f64) -> Result<Vec<f64>, SolveError> {
        let reach = xs.iter().map(|x| x.abs()).fold(0.0_f64, f64::max);
        self.design_for(Complex::new(reach, h).norm().sqrt());
        let c = |re: f64, im: f64| Complex::new(re, im);
        let width = xs.last().copied().unwrap_or(0.0) - xs.first().copied().unwrap_or(0.0);
        let step = (0.5 * h).min(width / (16.0 * xs.len() as f64));
        // The vertical sides need no more than 64 first samples (the tracking refines where the
        // phase moves): a box much narrower than it is tall would otherwise sample them at the
        // top's density (10⁵ points each).
        let step_up = step.max(h / 64.0);
        let mut up = Vec::with_capacity(xs.len());
        for &x in xs {
            up.push(self.track(c(x, 0.0), c(x, h), step_up)?);
        }
        let mut counts = Vec::with_capacity(xs.len().saturating_sub(1));
        for i in 0..xs.len() - 1 {
            // A sub-box far wider than the box is tall (a negative part reaching the provable
            // floor) starts from 256 samples on its top, not from the density of the others.
            let w = xs[i + 1] - xs[i];
            let top = self.track(c(xs[i + 1], h), c(xs[i], h), step.max(w / 256.0))?;
            counts.push((up[i + 1] + top - up[i]) / PI);
        }
        Ok(counts)
    }

    /// Roots with a sign change of `Δ` on a uniform grid of `n` intervals over `[lo, hi]`
    /// (`lo > 0`), refined by Brent to a relative `1e-13`.
    /// Then zooms into the dips of `|Δ|` on that grid ([`dips`](Self::dips)).
    fn scan(&mut self, lo: f64, hi: f64, n: usize, roots: &mut Vec<Root>) -> Result<(), SolveError> {
        let samples = self.scan_grid(&uniform(lo, hi, n), roots)?;
        self.dips(&samples, roots)
    }

    /// Roots with a sign change of `Δ` between consecutive points of `grid` (ascending,
    /// positive), refined by Brent to a relative `1e-13`. Returns the samples of the coarse `Δ`
    /// at the grid points.
    fn scan_grid(&mut self, grid: &[f64], roots: &mut Vec<Root>) -> Result<Vec<(f64, ScaledDet<f64>)>, SolveError> {
        let (Some(&lo), Some(&hi)) = (grid.first(), grid.last()) else {
            return Ok(Vec::new());
        };
        self.design_for(hi);
        // Signs, not values: `|Δ_scaled|` of a large stacked matrix can be far below the
        // smallest f64 (its logarithm is kept), so only an exactly singular LU is a root.
        let mut samples = Vec::with_capacity(grid.len());
        let mut xa = lo;
        let mut da = self.det_coarse_checked(xa)?;
        samples.push((xa, da));
        for &xb in &grid[1..] {
            let db = self.det_coarse_checked(xb)?;
            samples.push((xb, db));
            if da.log_abs == f64::NEG_INFINITY {
                push_root(roots, Root::real(xa, 1));
            } else if da.phase != db.phase && db.log_abs != f64::NEG_INFINITY {
                // Refine with the precise Δ; a sign change the precise Δ does not confirm was
                // rounding noise of the coarse one near a root (the count catches the rest).
                let (pa, pb) = (self.det(xa), self.det(xb));
                if pa.phase == pb.phase {
                    xa = xb;
                    da = db;
                    continue;
                }
                // Brent on Δ rescaled by its larger end value, so that it does not underflow.
                let reference = pa.log_abs.max(pb.log_abs);
                let value = |d: ScaledDet<f64>| d.phase * (d.log_abs - reference).exp();
                let tol = 1e-13 * xb;
                let (r, _) = brent_root(|w| value(self.det(w)), xa, xb, value(pa), value(pb), tol)?;
                push_root(roots, Root::real(r, 1));
            }
            xa = xb;
            da = db;
        }
        Ok(samples)
    }

    /// Zooms into the dips of `|Δ|` among `samples` (ascending grid points with their coarse
    /// `Δ`): a pair of close roots, or a root of even multiplicity, shows as a local minimum of
    /// `|Δ|` with no sign change on either side, so each such dip is rescanned on a 64-interval
    /// grid of its own (nested, up to six times, down to 1e-10·ω); a dip that still shows no
    /// sign change is minimised (Brent) and accepted as a root of even multiplicity where `Ū`
    /// is singular there — its null-space dimension, at least 2, is the multiplicity. (A
    /// minimum next to a sign change
    /// is the root found there; anything else the count catches, and the refinement's finer
    /// grids resolve.)
    fn dips(&mut self, samples: &[(f64, ScaledDet<f64>)], roots: &mut Vec<Root>) -> Result<(), SolveError> {
        for i in 1..samples.len().saturating_sub(1) {
            let ((x0, d0), (_, d1), (x2, d2)) = (samples[i - 1], samples[i], samples[i + 1]);
            // Strictly below both neighbours: a flat |Δ| (a massless structure, whose Δ does not
            // depend on ω) has no dips.
            if !(d1.log_abs < d0.log_abs && d1.log_abs < d2.log_abs)
                || d0.phase != d1.phase
                || d1.phase != d2.phase
                || d1.log_abs == f64::NEG_INFINITY
            {
                continue;
            }
            let (mut a, mut b) = (x0, x2);
            let before = roots.len();
            // Nested grids until the pair separates or the dip is 1e-10·ω wide.
            for _ in 0..6 {
                if b - a <= 1e-10 * b {
                    break;
                }
                let fine = self.scan_grid(&uniform(a, b, 64), roots)?;
                if roots.len() > before {
                    break;
                }
                // Narrow to the dip of the finer grid.
                // (`fine` holds the 65 grid points.)
                let k = (0..fine.len())
                    .min_by(|&p, &q| fine[p].1.log_abs.total_cmp(&fine[q].1.log_abs))
                    .unwrap_or(32)
                    .clamp(1, 63);
                a = fine[k - 1].0;
                b = fine[k + 1].0;
            }
            // A root already known in the dip's first bracket (it has no sign change on either
            // side, so it is one of even multiplicity found before): the dip is that root;
            // minimising again would land elsewhere in its √ε-wide noise plateau and add it twice.
            if roots.len() > before || roots.iter().any(|r| r.omega >= x0 && r.omega <= x2) {
                continue;
            }
            let (x, _, _) = brent_min(|w| self.det(w).log_abs, a, b, 1e-14 * b);
            let m = self.nullity(x);
            if m >= 1 && !roots.iter().any(|r| (r.omega - x).abs() <= 1e-9 * x) {
                push_root(roots, Root::real(x, m.max(2)));
            }
        }
        Ok(())
    }

    /// The natural frequencies of this part in `[0, omega_max]`, or its lowest `n` (rigid-body
    /// roots included), with the argument-principle check.
    /// `omega_limit` bounds the search for [`Target::Lowest`](crate::Target::Lowest)
    /// (default `10⁸` × the part's frequency scale).
    pub fn solve(
        &mut self,
        target: crate::Target,
        omega_limit: Option<f64>,
    ) -> Result<(Vec<Root>, CompletenessCheck), SolveError> {
        let rigid = self.nullity(0.0);
        let mut roots: Vec<Root> = Vec::new();
        let base = 64;
        let limit = omega_limit.unwrap_or(1e8 * self.omega_scale);
        let (mut hi, wanted) = match target {
            crate::Target::UpTo(w) => (w, None),
            crate::Target::Lowest(n) => ((4.0 * self.omega_scale).min(limit), Some(n)),
        };
        let lo = hi / (4.0 * base as f64);
        // First scan; for Lowest(n) extend until n + 1 roots (rigid included) are known, or up
        // to the limit, which then becomes the right edge of the counting box.
        self.scan(lo, hi, base, &mut roots)?;
        let mut edge_at_limit = false;
        if let Some(n) = wanted {
            while rigid + total(&roots) < n + 1 {
                if hi >= limit {
                    if rigid + total(&roots) < n {
                        return Err(SolveError::TooFewRoots {
                            part: self.index,
                            found: rigid + total(&roots),
                            wanted: n,
                            omega_limit: limit,
                        });
                    }
                    edge_at_limit = true;
                    break;
                }
                let next = (2.0 * hi).min(limit);
                self.scan(hi, next, base, &mut roots)?;
                hi = next;
            }
        }
        let target = if edge_at_limit {
            crate::Target::UpTo(limit)
        } else {
            target
        };
        // Completeness loop.
        let mut refinement = 1usize;
        // Breakpoints added where a contour failed on a sub-box much wider than the roots near
        // its right end (a negative part reaching the provable floor): geometric steps towards
        // zero, so that each new sub-box has a well-proportioned circle.
        let mut extra: Vec<f64> = Vec::new();
        loop {
            roots.sort_by(|a, b| {
                a.lambda
                    .re
                    .total_cmp(&b.lambda.re)
                    .then(a.lambda.im.total_cmp(&b.lambda.im))
            });
            let (z_right, included) = self.right_edge(target, rigid, &roots, hi);
            let inc: Vec<Root> = roots[..included].to_vec();
            // Every root of the box, the rigid-body root at λ = 0 included.
            let mut members = inc.clone();
            if rigid > 0 {
                members.push(Root {
                    rigid_body: true,
                    ..Root::real(0.0, rigid)
                });
            }
            members.sort_by(|a, b| a.lambda.re.total_cmp(&b.lambda.re));
            let first_positive = members
                .iter()
                .chain(roots.iter())
                .map(|r| r.lambda.re)
                .find(|&l| l > 0.0)
                .unwrap_or(z_right);
            let lowest = members.first().map_or(0.0, |r| r.lambda.re).min(0.0);
            // The box reaches below every root found and below the provable floor of the
            // spectrum (see `bounds`).
            let z_roots = -0.25 * first_positive + 1.25 * lowest;
            let z_left = z_roots.min(self.lambda_floor);
            // Sub-boxes between the roots; roots closer than `CLUSTER_GAP` (relative) share one
            // (a cluster is counted as a whole: a side between its members would pass closer
            // to them than the phase of Δ can be tracked).
            let mut xs = vec![z_left];
            for w in members.windows(2) {
                let (a, b) = (w[0].lambda.re, w[1].lambda.re);
                if b - a > CLUSTER_GAP * a.abs().max(b.abs()) {
                    xs.push(0.5 * (a + b));
                }
            }
            xs.push(z_right);
            for &x in &extra {
                if x > z_left && x < z_right && !members.iter().any(|r| (r.lambda.re - x).abs() <= 1e-6 * x.abs()) {
                    xs.push(x);
                }
            }
            xs.sort_by(f64::total_cmp);
            xs.dedup();
            let boxes = xs.len() - 1;
            let top = members.iter().map(|r| r.lambda.im.abs()).fold(0.0, f64::max);
            // (The height scales with the span of the roots, not with the provable floor, which
            // can lie far below them.)
            let height = (0.1 * (z_right - z_roots) / (boxes as f64 + 1.0))
                .max(self.height_bound(z_right))
                .max(1.25 * top);
            if std::env::var_os("MSTMM_TRACE").is_some() {
                eprintln!(
                    "count: z ∈ [{z_left:e}, {z_right:e}] ± {height:e}, {boxes} boxes, floor {:e}",
                    self.lambda_floor
                );
            }
            // The count's cost grows with the region against the features it must resolve.
            let range = z_right.abs().max(lowest.abs()).max(self.omega_scale * self.omega_scale);
            let bound_height = self.height_bound(z_right);
            if !(self.lambda_floor >= -MAX_REGION * range && bound_height <= MAX_REGION * range) {
                return Err(SolveError::RegionTooLarge {
                    part: self.index,
                    floor: self.lambda_floor,
                    height: bound_height,
                    z_right,
                });
            }
            let before = self.complex_evaluations;
            let counts = self.count_boxes(&xs, height)?;
            let evaluations = self.complex_evaluations - before;
            let in_box = |i: usize, r: &Root| r.lambda.re > xs[i] && r.lambda.re < xs[i + 1];
            let mut worst = 0.0_f64;
            let mut bad = Vec::new();
            for (i, c) in counts.iter().enumerate() {
                let expected: usize = members.iter().filter(|r| in_box(i, r)).map(|r| r.multiplicity).sum();
                worst = worst.max((c - c.round()).abs());
                if c.round() as i64 != expected as i64 {
                    bad.push((i, c.round() as i64, expected));
                }
            }
            let counted: i64 = counts.iter().map(|c| c.round() as i64).sum();
            let found = rigid + total(&inc);
            if std::env::var_os("MSTMM_TRACE").is_some() {
                eprintln!("refinement {refinement}: boxes {boxes}, bad {bad:?}, evaluations {evaluations}");
            }
            if bad.is_empty() && worst < 0.25 {
                let check = CompletenessCheck {
                    part: self.index,
                    z_left,
                    z_right,
                    height,
                    counted,
                    found,
                    worst_rounding: worst,
                    evaluations,
                };
                let mut out = Vec::new();
                if rigid > 0 {
                    out.push(Root {
                        rigid_body: true,
                        ..Root::real(0.0, rigid)
                    });
                }
                for mut r in inc {
                    if r.is_stable() && r.omega > 0.0 {
                        // The distance to the nearest other root bounds the slope's step.
                        let gap = roots
                            .iter()
                            .filter(|q| q.lambda != r.lambda)
                            .map(|q| (q.omega - r.omega).abs())
                            .fold(r.omega, f64::min);
                        let noise = self.root_error_with_gap(r.omega, r.multiplicity, gap);
                        // A member of a cluster keeps the bound of its contour refinement.
                        r.error = r.error.max(noise);
                    }
                    out.push(r);
                }
                return Ok((out, check));
            }
            if refinement > 6 {
                let (i, c, e) = bad.first().copied().unwrap_or((0, counted, found));
                let lo_w = xs[i].max(0.0).sqrt();
                let hi_w = xs[i + 1].max(0.0).sqrt();
                let hint = if c > e as i64 {
                    format!(
                        " (the contour search found no more in Re ω² ∈ [{:.6e}, {:.6e}], |Im ω²| ≤ {height:.3e}: \
                         roots closer than the precision of Δ, or Δ without precision there — a model far outside \
                         a physical range?)",
                        xs[i],
                        xs[i + 1]
                    )
                } else {
                    " (the count is below the roots found: Δ without precision here?)".to_string()
                };
                return Err(SolveError::Incomplete {
                    part: self.index,
                    omega_lo: lo_w,
                    omega_hi: hi_w,
                    counted: c,
                    found: e,
                    hint,
                });
            }
            // Boxes with more zeros than roots found: the contour-integral eigenvalues of the
            // matrix there (clusters, roots of any multiplicity, roots off the positive axis).
            let mut resolved = false;
            for &(i, c, e) in &bad {
                if c <= e as i64 {
                    continue;
                }
                let rigid_here = if xs[i] < 0.0 && xs[i + 1] > 0.0 { rigid } else { 0 };
                let Some(found) = self.contour_roots(xs[i], xs[i + 1], height, c as usize, rigid_here) else {
                    if std::env::var_os("MSTMM_TRACE").is_some() {
                        eprintln!("  contour failed in box {i}");
                    }
                    // A negative part far wider than its right end: split it geometrically.
                    let right = xs[i + 1].abs().max(1e-300);
                    if xs[i] < 0.0 && -xs[i] > 100.0 * right {
                        let mut p = 0.1 * xs[i];
                        while -p > 3.0 * right {
                            extra.push(p * (1.0 + 1.234e-3));
                            p *= 0.1;
                        }
                        resolved = true;
                    }
                    continue;
                };
                if std::env::var_os("MSTMM_TRACE").is_some() {
                    eprintln!(
                        "  contour in box {i} [{:.6e}, {:.6e}]: {:?}",
                        xs[i],
                        xs[i + 1],
                        found.iter().map(|r| (r.lambda, r.multiplicity)).collect::<Vec<_>>()
                    );
                }
                if total(&found) + rigid_here == c as usize {
                    roots.retain(|r| !in_box(i, r));
                    roots.extend(found);
                    resolved = true;
                }
            }
            if !resolved {
                // Refine every box whose count exceeds the roots found in it on the positive
                // axis; a round that finds nothing new ends the search (the next count fails
                // with the same disagreement: finer grids of the positive axis cannot find roots
                // that the contour did not see).
                let known = roots.len();
                for &(i, c, expected) in &bad {
                    if c <= expected as i64 {
                        continue;
                    }
                    let a = xs[i].max(0.0).sqrt();
                    let b = xs[i + 1].max(0.0).sqrt();
                    if b <= 0.0 {
                        continue;
                    }
                    let n = 128 << refinement.min(6);
                    let grid = if a > 0.0 {
                        uniform(a, b, n)
                    } else {
                        // The box reaching ω = 0: roots far below the part's frequency scale (a
                        // structure on soft springs) need a geometric grid, down to 10⁻⁹ of `b`.
                        let mut g = geometric(1e-9 * b, b / n as f64, 4 * n / 16 + 36);
                        g.extend(uniform(b / n as f64, b, n - 1).into_iter().skip(1));
                        g
                    };
                    let samples = self.scan_grid(&grid, &mut roots)?;
                    self.dips(&samples, &mut roots)?;
                }
                if roots.len() == known && refinement >= 2 {
                    refinement = 6;
                }
            }
            refinement += 1;
        }
    }

    /// The roots in the box `Re λ ∈ (lo, hi)`, `|Im λ| ≤ height` from the contour-integral
    /// eigenvalues of the characteristic matrix (module `contour`) on the ellipse through `lo`
    /// and `hi` (a circle, or taller to reach `height`), `count` being the argument
    /// principle's count there and `rigid` the rigid-body roots at `λ = 0` among them (dropped
    /// from the result). Each group of close eigenvalues is refined on a small circle of its
    /// own; a group narrower than `10⁻¹⁰·|λ|` is one root of that multiplicity, and every member
    /// keeps as its error the change of the refinement. `None` where the contour failed or did
    /// not see the rigid-body roots.
    fn contour_roots(&mut self, lo: f64, hi: f64, height: f64, count: usize, rigid: usize) -> Option<Vec<Root>> {
        let a = 0.5 * (hi - lo);
        // First the circle on [lo, hi] (the real roots; a flat ellipse converges slowly for
        // them), then, if it holds fewer than the count, the ellipse reaching `height`.
        let mut vals: Vec<Complex<f64>> = Vec::new();
        for b in [a, a.max(height)] {
            let ellipse = Ellipse {
                centre: 0.5 * (hi + lo),
                a,
                b,
            };
            vals = self
                .contour_eigenvalues(&ellipse, count)?
                .into_iter()
                .filter(|z| z.re > lo && z.re < hi && z.im.abs() <= height)
                .collect();
            if vals.len() >= count || b >= a.max(height) {
                break;
            }
        }
        if rigid > 0 {
            vals.sort_by(|p, q| p.norm().total_cmp(&q.norm()));
            if vals.len() < rigid || vals[rigid - 1].norm() > 1e-6 * a {
                return None;
            }
            vals.drain(..rigid);
        }
        vals.sort_by(|p, q| p.re.total_cmp(&q.re));
        // Groups of values within 1e-4 of the ellipse's size of each other.
        let near = 1e-4 * a;
        let mut groups: Vec<Vec<Complex<f64>>> = Vec::new();
        for z in vals {
            match groups.last_mut() {
                Some(g) if g.iter().any(|w| (w - z).norm() <= near) => g.push(z),
                _ => groups.push(vec![z]),
            }
        }
        let centres: Vec<Complex<f64>> = groups
            .iter()
            .map(|g| g.iter().sum::<Complex<f64>>() / g.len() as f64)
            .collect();
        let mut out = Vec::new();
        for (gi, g) in groups.iter().enumerate() {
            let c = centres[gi];
            let spread = g.iter().map(|z| (z - c).norm()).fold(0.0, f64::max);
            // A circle about the group, well inside the box and away from the other groups.
            let others = centres
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != gi)
                .map(|(_, w)| (w - c).norm())
                .chain([c.re - lo, hi - c.re])
                .fold(f64::INFINITY, f64::min);
            let radius = (8.0 * spread).max(1e-6 * c.norm().max(a)).min(0.3 * others);
            let refined: Vec<Complex<f64>> = if c.im.abs() > 2.0 * radius {
                // Off the real axis (flutter): a circle about the group alone.
                self.contour_circle(c, radius.min(0.3 * c.im.abs()), g.len())
                    .unwrap_or_default()
            } else {
                let small = Ellipse {
                    centre: c.re,
                    a: radius,
                    b: radius.max(c.im.abs() + radius),
                };
                self.contour_eigenvalues(&small, g.len())
                    .map(|v| v.into_iter().filter(|z| small.contains(*z, 0.0)).collect())
                    .unwrap_or_default()
            };
            let (values, change) = if refined.len() == g.len() {
                // The change of each member, matched in order of real part.
                let mut r = refined.clone();
                r.sort_by(|p, q| p.re.total_cmp(&q.re).then(p.im.total_cmp(&q.im)));
                let mut f = g.clone();
                f.sort_by(|p, q| p.re.total_cmp(&q.re).then(p.im.total_cmp(&q.im)));
                let change = r.iter().zip(&f).map(|(p, q)| (p - q).norm()).fold(0.0, f64::max);
                (r, change)
            } else {
                // The refinement does not confirm the group: the first pass was not accurate
                // enough to trust here.
                return None;
            };
            // Real where the imaginary part is below what the refinement resolves.
            let snap = |z: Complex<f64>| {
                if z.im.abs() <= 10.0 * change + 1e-12 * z.norm() {
                    Complex::new(z.re, 0.0)
                } else {
                    z
                }
            };
            let values: Vec<Complex<f64>> = values.into_iter().map(snap).collect();
            let mean = values.iter().sum::<Complex<f64>>() / values.len() as f64;
            let width = values.iter().map(|z| (z - mean).norm()).fold(0.0, f64::max);
            let merge = width <= 1e-10 * mean.norm().max(1e-300);
            let members: Vec<(Complex<f64>, usize)> = if merge {
                vec![(mean, values.len())]
            } else {
                values.iter().map(|&z| (z, 1)).collect()
            };
            for (z, m) in members {
                // The error of ω = √λ (of |√λ| off the positive axis) from the change of λ.
                let dl = change.max(width);
                let w = z.norm().sqrt();
                let error = if w > 0.0 { dl / (2.0 * w) } else { dl.sqrt() };
                // A simple real root is polished by Brent on the sign change of Δ about it
                // (then its error is the noise estimate of the certified result).
                let polished = if m == 1 && z.im == 0.0 && z.re != 0.0 {
                    self.polish_real(z.re, dl.max(1e-12 * z.re.abs()))
                } else {
                    None
                };
                let r = match polished {
                    Some(l) => Root {
                        error: if l > 0.0 {
                            0.0
                        } else {
                            4.0 * f64::EPSILON * l.abs().sqrt()
                        },
                        ..Root::at_lambda(Complex::new(l, 0.0), 1)
                    },
                    None => Root {
                        error,
                        ..Root::at_lambda(z, m)
                    },
                };
                out.push(r);
            }
        }
        Some(out)
    }

    /// A simple real root near `lambda` (within `8·delta`), refined by Brent on a sign change
    /// of `Δ` (the real `Δ(ω)` for `λ > 0`, the complex evaluator at real `λ` below); `None`
    /// without a sign change.
    fn polish_real(&mut self, lambda: f64, delta: f64) -> Option<f64> {
        let positive = lambda > 0.0;
        let mut sample = |l: f64| -> ScaledDet<f64> {
            if positive {
                self.det(l.max(0.0).sqrt())
            } else {
                let d = self.det_complex(Complex::new(l, 0.0));
                ScaledDet {
                    phase: d.phase.re.signum(),
                    log_abs: d.log_abs,
                }
            }
        };
        // Brackets from 1e-11·|λ| up to 8·delta: the smallest with a sign change (a wide one
        // could hold a close neighbour, and no sign change).
        let mut d = 1e-11 * lambda.abs();
        while d <= 8.0 * delta {
            d *= 8.0;
            let (a, b) = if positive {
                ((lambda - d).max(0.25 * lambda), lambda + d)
            } else {
                (lambda - d, (lambda + d).min(0.25 * lambda))
            };
            let (da, db) = (sample(a), sample(b));
            if !(da.phase != db.phase && da.phase != 0.0 && db.phase != 0.0) {
                continue;
            }
            let reference = da.log_abs.max(db.log_abs);
            let value = |d: ScaledDet<f64>| d.phase * (d.log_abs - reference).exp();
            let (fa, fb) = (value(da), value(db));
            let tol = 1e-14 * lambda.abs();
            return brent_root(|l| value(sample(l)), a, b, fa, fb, tol).ok().map(|r| r.0);
        }
        None
    }

    /// The contour-integral eigenvalues of the characteristic matrix inside `ellipse` (module
    /// `contour`): the condensed `Ū_all` where its growth on the ellipse is below
    /// [`STACKED_GROWTH`], the stacked matrix above; rows and columns scaled by factors fixed
    /// on the contour (from `|T|` at its centre), so the function stays analytic.
    fn contour_eigenvalues(&mut self, ellipse: &Ellipse, expected: usize) -> Option<Vec<Complex<f64>>> {
        let reach = ellipse.centre.abs() + ellipse.a.max(ellipse.b);
        let centre = Complex::new(ellipse.centre, 0.0);
        let nodes = 96;
        self.with_contour_solver(reach, centre, |solve, n| {
            let out = contour::eigenvalues_inside(solve, n, ellipse, expected, nodes);
            if std::env::var_os("MSTMM_TRACE").is_some() {
                match &out {
                    Some(o) => eprintln!(
                        "    ellipse {ellipse:?} n {n}: {:?}; σ {:?}",
                        o.values,
                        o.singular_values
                            .iter()
                            .take(expected + 6)
                            .map(|s| format!("{s:.1e}"))
                            .collect::<Vec<_>>()
                    ),
                    None => eprintln!("    ellipse {ellipse:?} n {n}: failed"),
                }
            }
            out.map(|o| o.values)
        })
    }

    /// The contour-integral eigenvalues inside the circle `|z − centre| < radius` (any complex
    /// centre), with the matrix and scaling of [`contour_eigenvalues`](Self::contour_eigenvalues).
    fn contour_circle(&mut self, centre: Complex<f64>, radius: f64, expected: usize) -> Option<Vec<Complex<f64>>> {
        let reach = centre.norm() + radius;
        self.with_contour_solver(reach, Complex::new(centre.re, 0.0), |solve, n| {
            contour::eigenvalues_in_circle(solve, n, centre, radius, expected, 64)
        })
    }

    /// Runs `f` with the solver `z, V ↦ T(z)⁻¹·V` of the characteristic matrix on a contour
    /// reaching `|z| ≤ reach` (its size `n` as the second argument): the condensed `Ū_all`
    /// where its growth there is below [`STACKED_GROWTH`], the stacked matrix above; rows and
    /// columns scaled by factors fixed on the contour (from `|T|` at `scale_at`), so the
    /// function stays analytic and the moments' rows (displacements and forces of beams of
    /// very different stiffness) are of one size. The condensed matrix is small and dense
    /// (nalgebra's LU); the stacked one goes to the sparse LU.
    fn with_contour_solver<R>(
        &mut self,
        reach: f64,
        scale_at: Complex<f64>,
        f: impl FnOnce(&mut dyn FnMut(Complex<f64>, &DMatrix<f64>) -> Option<DMatrix<Complex<f64>>>, usize) -> Option<R>,
    ) -> Option<R> {
        let reach = reach.sqrt();
        let stacked = self.growth_at(reach) > STACKED_GROWTH;
        if stacked {
            self.design_for(reach);
        }
        let n = if stacked {
            self.stacked_complex.size()
        } else {
            self.complex.columns(Stage::Reduced)
        };
        let (row_scale, col_scale) = if stacked {
            let t = self.stacked_complex.evaluate_triplets(scale_at);
            triplet_scales(n, t)
        } else {
            fixed_scales(self.complex.evaluate(scale_at, Stage::Reduced))
        };
        let mut scaled: Vec<(usize, usize, Complex<f64>)> = Vec::new();
        let mut solve = |z: Complex<f64>, v: &DMatrix<f64>| -> Option<DMatrix<Complex<f64>>> {
            self.complex_evaluations += 1;
            let rhs = v.map(|x| Complex::new(x, 0.0));
            let y = if stacked {
                scaled.clear();
                scaled.extend(
                    self.stacked_complex
                        .evaluate_triplets(z)
                        .iter()
                        .map(|&(i, j, v)| (i, j, v * (row_scale[i] * col_scale[j]))),
                );
                self.sparse_complex.solve(n, &scaled, &rhs)?
            } else {
                let t = self.complex.evaluate(z, Stage::Reduced);
                let t = DMatrix::from_fn(n, n, |i, j| t[(i, j)] * (row_scale[i] * col_scale[j]));
                t.lu().solve(&rhs)?
            };
            Some(DMatrix::from_fn(n, y.ncols(), |i, j| y[(i, j)] * col_scale[i]))
        };
        f(&mut solve, n)
    }

    /// A provable bound of `|Im λ|` over the roots with `Re λ ≤ z_right` (`0` where the part
    /// is self-adjoint: no follower loads).
    fn height_bound(&self, z_right: f64) -> f64 {
        1.05 * self.bounds.height(z_right)
    }

    /// Estimated error of a root at `omega` from the rounding noise of `Δ`: the spread of
    /// `Δ_scaled` over seven points `1e-9·ω` apart about the root, around the parabola of slope
    /// `Δ'` and curvature `½Δ''` (taken from `ω ± 1e-5·ω`), divided by that slope (for a multiple
    /// root, the square root of the spread over the curvature). Its floor is `4ε·ω`.
    pub fn root_error(&mut self, omega: f64, multiplicity: usize) -> f64 {
        self.root_error_with_gap(omega, multiplicity, f64::INFINITY)
    }

    /// [`root_error`](Self::root_error) for a root whose nearest other root is `gap` away: the
    /// slope is taken from `ω ± min(1e-5·ω, gap/4)`, so that it does not straddle the neighbour
    /// of a close pair (which made the estimate 10⁴ times too large there).
    pub fn root_error_with_gap(&mut self, omega: f64, multiplicity: usize, gap: f64) -> f64 {
        let h = (1e-5 * omega).min(0.25 * gap);
        let (dp, d0, dm) = (self.det(omega + h), self.det(omega), self.det(omega - h));
        // Values rescaled by the larger of the ±h ends, so that nothing underflows.
        let reference = dp.log_abs.max(dm.log_abs);
        let value = |d: ScaledDet<f64>| d.phase * (d.log_abs - reference).exp();
        let (fp, f0, fm) = (value(dp), value(d0), value(dm));
        let slope = (fp - fm) / (2.0 * h);
        let curvature = (fp + fm - 2.0 * f0) / (2.0 * h * h);
        let pts: Vec<(f64, f64)> = (-3..=3)
            .map(|k| {
                let w = omega * (1.0 + k as f64 * 1e-9);
                (w - omega, value(self.det(w)))
            })
            .collect();
        let floor = 4.0 * f64::EPSILON * omega;
        if multiplicity == 1 && slope != 0.0 {
            // Around the parabola `f(ω) + Δ'·d + ½Δ''·d²` (the curvature matters next to the
            // other root of a close pair, where it would otherwise pass for noise).
            let smooth = |d: f64| slope * d + curvature * d * d;
            let intercept = pts.iter().map(|(d, f)| f - smooth(*d)).sum::<f64>() / pts.len() as f64;
            let spread = pts
                .iter()
                .map(|(d, f)| (f - intercept - smooth(*d)).abs())
                .fold(0.0, f64::max);
            ((spread + intercept.abs()) / slope.abs()).max(floor)
        } else {
            let spread = pts.iter().map(|(_, f)| f.abs()).fold(0.0, f64::max);
            (spread / curvature.abs().max(1e-300)).sqrt().max(floor)
        }
    }

    /// The right edge of the counting box (in `ω²`) and how many of `roots` lie inside.
    fn right_edge(&mut self, target: crate::Target, rigid: usize, roots: &[Root], hi: f64) -> (f64, usize) {
        match target {
            crate::Target::UpTo(w) => {
                let mut edge = w;
                // Keep the edge away from a root.
                if roots.iter().any(|r| (r.omega - w).abs() <= 1e-6 * w) {
                    edge = w * (1.0 + 1e-5);
                }
                let inc = roots.iter().filter(|r| r.lambda.re <= edge * edge).count();
                (edge * edge, inc)
            }
            crate::Target::Lowest(n) => {
                let mut acc = rigid;
                let mut k = 0;
                while k < roots.len() && acc < n {
                    acc += roots[k].multiplicity;
                    k += 1;
                }
                // A conjugate pair (or roots of one real part) stays on one side of the edge.
                let same = |a: &Root, b: &Root| {
                    (b.lambda.re - a.lambda.re).abs() <= 1e-9 * a.lambda.norm().max(b.lambda.norm())
                };
                while k > 0 && k < roots.len() && same(&roots[k - 1], &roots[k]) {
                    k += 1;
                }
                let z = match (
                    k.checked_sub(1).map(|i| roots[i].lambda.re),
                    roots.get(k).map(|r| r.lambda.re),
                ) {
                    (Some(a), Some(b)) => 0.5 * (a + b),
                    (None, Some(b)) => 0.25 * b,
                    (Some(a), None) => a + 0.01 * a.abs(),
                    (None, None) => hi * hi,
                };
                (z, k)
            }
        }
    }
}

/// `n + 1` equally spaced points from `lo` to `hi`.
fn uniform(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..=n).map(|i| lo + (hi - lo) * i as f64 / n as f64).collect()
}

/// `n + 1` geometrically spaced points from `lo` to `hi` (both positive).
fn geometric(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let r = (hi / lo).ln();
    (0..=n).map(|i| lo * (r * i as f64 / n as f64).exp()).collect()
}

fn total(roots: &[Root]) -> usize {
    roots.iter().map(|r| r.multiplicity).sum()
}

fn push_root(roots: &mut Vec<Root>, r: Root) {
    if !roots
        .iter()
        .any(|x| (x.omega - r.omega).abs() <= 1e-9 * r.omega.abs().max(1e-300))
    {
        roots.push(r);
    }
}

/// Row and column scale factors of `t` (each row divided by its 2-norm, then each column of the
/// result), fixed for all points of a contour.
fn fixed_scales(t: &DMatrix<Complex<f64>>) -> (Vec<f64>, Vec<f64>) {
    let (r, c) = t.shape();
    let rows: Vec<f64> = (0..r)
        .map(|i| {
            let n = (0..c).map(|j| t[(i, j)].norm_sqr()).sum::<f64>().sqrt();
            if n > 0.0 && n.is_finite() {
                1.0 / n
            } else {
                1.0
            }
        })
        .collect();
    let cols: Vec<f64> = (0..c)
        .map(|j| {
            let n = (0..r).map(|i| (t[(i, j)] * rows[i]).norm_sqr()).sum::<f64>().sqrt();
            if n > 0.0 && n.is_finite() {
                1.0 / n
            } else {
                1.0
            }
        })
        .collect();
    (rows, cols)
}

/// [`fixed_scales`] of the matrix given as `(row, column, value)` contributions.
fn triplet_scales(n: usize, t: &[(usize, usize, Complex<f64>)]) -> (Vec<f64>, Vec<f64>) {
    let mut a = DMatrix::<Complex<f64>>::zeros(n, n);
    for &(i, j, v) in t {
        a[(i, j)] += v;
    }
    fixed_scales(&a)
}
