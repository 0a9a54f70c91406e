//! # mstmm-solver
//!
//! Natural frequencies and mode shapes from the overall transfer equation of MSTMM:
//! boundary conditions and cut relations give the square reduced matrix `Ū_all(ω)`
//! ([`mstmm_compiler::Stage::Reduced`]); its equilibrated determinant `Δ(ω)` stays finite and
//! keeps its sign at every frequency ([`ScaledDet`]); the roots are bracketed on a grid and
//! refined by Brent's method; and every result is checked by an independent count of the
//! zeros of `Δ(ω²)` (the argument principle) on a region of the complex `ω²` plane that
//! provably holds every root up to the searched limit — below by a floor of `Re ω²`, around by
//! a bound of `|Im ω²|`, both from the weak form (`docs/theory.md` §9.8). The count is first
//! taken on the whole region with the roots found divided out of `Δ` (a winding of 0: none
//! missing; [`PartSolver::count_unknown`] probes it), and only where that finds unknown zeros is
//! the region halved to say where. Where a part of the region counts more zeros than roots found, the roots there are the contour-integral
//! eigenvalues of the characteristic matrix (block Hankel, Beyn 2012): repeated roots of any
//! multiplicity, tight clusters, and unstable roots — a divergence at real `ω² < 0`, a flutter
//! pair at complex `ω²` ([`Stability`]) — which are reported, not refused. A disagreement that
//! remains is an error ([`SolveError::Incomplete`]), never a silent partial result.
//! Rigid-body modes are reported at `ω = 0` with the multiplicity of the null space of
//! `Ū_all(0)`.
//!
//! A model with dampers or loss factors is solved in the complex `ω` plane instead
//! (`docs/theory.md` §10): its roots are complex, refined by Muller's method from the undamped
//! roots, and certified by the argument principle on the square `[0, W] × [−W, W]`, which holds
//! every root with `|ω| ≤ W`; each [`Mode`] then carries its natural frequency `|ω|`, its
//! [`damping_ratio`](Mode::damping_ratio) and its [`decay_rate`](Mode::decay_rate).
//!
//! ```
//! use mstmm_solver::{Solver, Target};
//! use mstmm_topology::{AnalysisOptions, Model};
//!
//! // A uniform free-free beam: two rigid-body modes, then λL = 4.730041, 7.853205, ...
//! let json = r#"{"beams": [{"name": "b", "start": "free", "end": "free",
//!   "segments": [{"length": 1.0, "EI": 1.0, "mass_per_length": 1.0}]}]}"#;
//! let mut solver = Solver::new(Model::from_json(json)?, &AnalysisOptions::default())?;
//! let spectrum = solver.solve(Target::Lowest(4))?;
//! assert!(spectrum.modes[0].rigid_body && spectrum.modes[1].rigid_body);
//! let lambda = spectrum.modes[2].omega.sqrt(); // λ = (ω²)^{1/4} for L = EI = m̄ = 1
//! assert!((lambda - 4.730040745).abs() < 1e-8);
//! assert!(spectrum.checks.iter().all(|c| c.counted as usize == c.found));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod bounds;
mod brent;
mod contour;
mod det;
mod error;
pub mod modal;
mod modes;
mod ordering;
mod part;

pub use brent::{brent_min, brent_root};
pub use det::{DetWorkspace, ScaledDet, SparseDetWorkspace};
pub use error::SolveError;
pub use modes::{BeamShape, ModeShape};
pub use ordering::column_order;
pub use part::{
    CompletenessCheck, DampedCheck, DampedRoot, PartSolver, Root, MAX_EXPECTED_ROOTS, NULLITY_TOLERANCE,
    PRECISION_TARGET, REAL_SUB_PIECE_GROWTH, STACKED_GROWTH,
};
// `Stability` is defined below.

use mstmm_compiler::compile;
use mstmm_elements::Complex;
use mstmm_topology::{analyse, Analysis, AnalysisOptions, ValidModel};

/// The modes of part `part`'s (undamped) `roots`, each listed once per multiplicity.
fn undamped_modes(part: usize, roots: &[Root]) -> Vec<Mode> {
    roots
        .iter()
        .flat_map(|r| {
            (0..r.multiplicity).map(move |copy| Mode {
                index: 0,
                omega: r.omega,
                omega_sq_re: r.lambda.re,
                omega_sq_im: r.lambda.im,
                stability: Stability::of(r.lambda),
                rigid_body: r.rigid_body,
                part,
                multiplicity: r.multiplicity,
                copy,
                error: r.error,
                damping_ratio: 0.0,
                decay_rate: 0.0,
            })
        })
        .collect()
}

/// The rank of the dashpots' action on the rigid-body `shapes`: the matrix of the stretch
/// `Δy` (ends at rigid-body arms included) of each dashpot on the beams `beams` in each shape.
fn damped_rigid_rank(model: &ValidModel, beams: &[usize], shapes: &[&ModeShape]) -> usize {
    use mstmm_elements::PointElement;
    if shapes.is_empty() {
        return 0;
    }
    let y = |shape: &ModeShape, beam: usize, x: f64, arm: f64| {
        modal::state_at(model, shape, beam, x).map_or(0.0, |z| z[0] + arm * z[1])
    };
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for s in &model.springs {
        if s.element.damping().coefficient > 0.0 && beams.contains(&s.a.beam) {
            rows.push(
                shapes
                    .iter()
                    .map(|sh| y(sh, s.a.beam, s.a.x, s.arm_a) - y(sh, s.b.beam, s.b.x, s.arm_b))
                    .collect(),
            );
        }
    }
    for p in &model.points {
        if let PointElement::DampedGroundSpring { damping, arm, .. } = p.element {
            if damping.coefficient > 0.0 && beams.contains(&p.at.beam) {
                rows.push(shapes.iter().map(|sh| y(sh, p.at.beam, p.at.x, arm)).collect());
            }
        }
    }
    if rows.is_empty() {
        return 0;
    }
    // Against the shapes' own displacements (a dashpot at a node of a rigid-body mode stretches
    // by rounding only).
    let scale = shapes
        .iter()
        .flat_map(|sh| sh.beams.iter().flat_map(|b| b.y.iter()))
        .fold(0.0_f64, |a, v| a.max(v.abs()));
    let a = nalgebra::DMatrix::from_fn(rows.len(), shapes.len(), |i, j| rows[i][j]);
    a.singular_values().iter().filter(|&&v| v > 1e-8 * scale).count()
}

/// Which natural frequencies to find.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// The lowest `n`, rigid-body modes included (each counted with its multiplicity).
    Lowest(usize),
    /// Every natural frequency in `[0, ω_max]` (rad/s).
    UpTo(f64),
}

/// Options of the root search.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SearchOptions {
    /// For [`Target::Lowest`]: search no higher than this (rad/s); default `10⁸` × a frequency
    /// scale of each part.
    pub omega_limit: Option<f64>,
}

/// Whether a root is a stable oscillation or grows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Stability {
    /// Real `λ = ω² ≥ 0`: an oscillation at `ω`.
    Stable,
    /// Real `λ < 0`: a static instability (buckling); the motion grows like `e^{√−λ·t}`.
    Divergence,
    /// Complex `λ`: a dynamic instability (flutter under follower loads); one of each
    /// conjugate pair grows like `e^{|Im √λ|·t}` while oscillating at `Re √λ`.
    Flutter,
}

impl Stability {
    /// The lower-case name used in the outputs (`"stable"`, `"divergence"`, `"flutter"`).
    pub fn name(self) -> &'static str {
        match self {
            Stability::Stable => "stable",
            Stability::Divergence => "divergence",
            Stability::Flutter => "flutter",
        }
    }

    fn of(lambda: Complex<f64>) -> Self {
        if lambda.im != 0.0 {
            Stability::Flutter
        } else if lambda.re < 0.0 {
            Stability::Divergence
        } else {
            Stability::Stable
        }
    }
}

/// One natural mode.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Mode {
    /// 1-based index in the merged spectrum.
    pub index: usize,
    /// Angular frequency, rad/s (`Re √λ` for an unstable root: `0` for a divergence). For a
    /// damped mode (a model with dampers or loss factors) the natural frequency `|ω|` of its
    /// complex root `ω` ([`damping_ratio`](Self::damping_ratio) gives the rest).
    pub omega: f64,
    /// `Re λ`, `λ = ω²` (rad²/s²): negative for a divergence.
    pub omega_sq_re: f64,
    /// `Im λ`: nonzero for a flutter root.
    pub omega_sq_im: f64,
    /// Stable, divergence or flutter (from `λ`).
    pub stability: Stability,
    /// Whether it is a rigid-body mode (`ω = 0`).
    pub rigid_body: bool,
    /// 1-based part it belongs to.
    pub part: usize,
    /// Multiplicity of its root (the mode is listed that many times).
    pub multiplicity: usize,
    /// Which of the `multiplicity` modes of that root this is (0-based).
    pub copy: usize,
    /// Estimated error of `omega` (rad/s) from the rounding noise of `Δ` near the root
    /// ([`PartSolver::root_error`]); `0` for rigid-body modes. For a damped mode, of the complex
    /// `ω` (modulus).
    pub error: f64,
    /// Damping ratio `ζ = Im ω/|ω|` of a damped mode (`0` without damping): for viscous damping
    /// `ω = ω_n·(√(1 − ζ²) + iζ)`, `ω_n = |ω|`; `1` for an overdamped root on the imaginary
    /// axis.
    pub damping_ratio: f64,
    /// Decay rate `Im ω` (1/s) of a damped mode (`0` without damping): the motion decays like
    /// `e^{−Im ω·t}`; negative grows.
    pub decay_rate: f64,
}

impl Mode {
    /// Frequency in Hz.
    pub fn hz(&self) -> f64 {
        self.omega / (2.0 * std::f64::consts::PI)
    }
}

/// The merged spectrum of all parts, with each part's completeness check.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Spectrum {
    /// Modes in ascending `ω`, each root listed once per multiplicity.
    pub modes: Vec<Mode>,
    /// The argument-principle check of every part.
    pub checks: Vec<CompletenessCheck>,
    /// Real `Δ` evaluations of the search.
    pub real_evaluations: usize,
    /// Complex `Δ` evaluations of the completeness checks.
    pub complex_evaluations: usize,
}

/// A local minimum of `|Δ|` found by the seed's fMin1D-style search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Minimum {
    /// Where, rad/s.
    pub omega: f64,
    /// `|Δ_scaled|` there.
    pub abs_det: f64,
    /// Whether `Ū` is singular there (a root) rather than a near miss.
    pub is_root: bool,
}

/// The solver of a model: one [`PartSolver`] per connected part.
#[derive(Debug)]
pub struct Solver {
    /// The analysed model.
    pub analysis: Analysis,
    /// Per part.
    pub parts: Vec<PartSolver>,
}

impl Solver {
    /// Analyses and compiles `model`.
    ///
    /// # Errors
    /// [`SolveError::Topology`] or [`SolveError::Compile`].
    pub fn new(model: ValidModel, options: &AnalysisOptions) -> Result<Self, SolveError> {
        Self::from_analysis(analyse(model, options)?)
    }

    /// Compiles an analysed model.
    ///
    /// # Errors
    /// [`SolveError::Compile`].
    pub fn from_analysis(analysis: Analysis) -> Result<Self, SolveError> {
        let compiled = compile(&analysis)?;
        let parts = compiled
            .parts
            .into_iter()
            .enumerate()
            .map(|(i, p)| PartSolver::new(i + 1, p))
            .collect();
        Ok(Self { analysis, parts })
    }

    /// Finds the natural frequencies asked by `target`, with the completeness check.
    ///
    /// # Errors
    /// [`SolveError::InvalidOption`] for a bad target; [`SolveError::Incomplete`] if the
    /// argument-principle count disagrees with the roots found after refinement; root-finder
    /// errors.
    pub fn solve(&mut self, target: Target) -> Result<Spectrum, SolveError> {
        self.solve_with(target, &SearchOptions::default())
    }

    /// [`solve`](Self::solve) with search options.
    ///
    /// # Errors
    /// As [`solve`](Self::solve); [`SolveError::TooFewRoots`] if fewer than the asked number of
    /// modes lie below `options.omega_limit`.
    pub fn solve_with(&mut self, target: Target, options: &SearchOptions) -> Result<Spectrum, SolveError> {
        if let Some(l) = options.omega_limit {
            if !(l.is_finite() && l > 0.0) {
                return Err(SolveError::InvalidOption {
                    option: "omega_limit",
                    reason: format!("must be finite and > 0, got {l}"),
                });
            }
        }
        match target {
            Target::Lowest(0) => {
                return Err(SolveError::InvalidOption {
                    option: "modes",
                    reason: "must be at least 1".into(),
                })
            }
            Target::UpTo(w) if !(w.is_finite() && w > 0.0) => {
                return Err(SolveError::InvalidOption {
                    option: "omega_max",
                    reason: format!("must be finite and > 0, got {w}"),
                })
            }
            _ => {}
        }
        if self.parts.iter().any(|p| p.is_damped()) {
            return self.solve_damped(target, options);
        }
        let mut all = Vec::new();
        let mut checks = Vec::new();
        let (r0, c0) = self.evaluations();
        for p in self.parts.iter_mut() {
            let (roots, check) = p.solve(target, options.omega_limit)?;
            all.extend(undamped_modes(p.index, &roots));
            checks.push(check);
        }
        all.sort_by(|a, b| {
            a.omega_sq_re
                .total_cmp(&b.omega_sq_re)
                .then(a.omega_sq_im.total_cmp(&b.omega_sq_im))
                .then(a.part.cmp(&b.part))
        });
        Ok(self.spectrum(all, checks, target, (r0, c0)))
    }

    /// The real and complex `Δ` evaluations of every part so far.
    fn evaluations(&self) -> (usize, usize) {
        self.parts
            .iter()
            .map(|p| (p.real_evaluations, p.complex_evaluations))
            .fold((0, 0), |a, b| (a.0 + b.0, a.1 + b.1))
    }

    /// The spectrum of the sorted modes `all`: the lowest `n` for [`Target::Lowest`], numbered,
    /// with the evaluations spent since `before` (see [`evaluations`](Self::evaluations)).
    fn spectrum(
        &self,
        mut all: Vec<Mode>,
        checks: Vec<CompletenessCheck>,
        target: Target,
        before: (usize, usize),
    ) -> Spectrum {
        if let Target::Lowest(n) = target {
            all.truncate(n);
        }
        for (i, m) in all.iter_mut().enumerate() {
            m.index = i + 1;
        }
        let (r1, c1) = self.evaluations();
        Spectrum {
            modes: all,
            checks,
            real_evaluations: r1 - before.0,
            complex_evaluations: c1 - before.1,
        }
    }

    /// [`solve_with`](Self::solve_with) for a model with dampers or loss factors: the roots of
    /// each damped part in the complex `ω` plane (`PartSolver::solve_damped`), from the roots of
    /// the undamped model (the dampers removed, the loss factors zero), which also give the
    /// rigid-body modes; the modes in ascending `|ω|`.
    fn solve_damped(&mut self, target: Target, options: &SearchOptions) -> Result<Spectrum, SolveError> {
        let model = self.analysis.model.clone();
        let mut spec = model.spec.clone();
        spec.dampers.clear();
        for s in spec.springs.iter_mut() {
            s.loss_factor = None;
        }
        // Cuts may name dampers: the undamped model takes the default analysis.
        spec.analysis = None;
        let undamped_target = match target {
            Target::Lowest(n) => Target::Lowest(n + 4),
            Target::UpTo(w) => Target::UpTo(1.25 * w),
        };
        let undamped = spec
            .validate()
            .map_err(SolveError::from)
            .and_then(|m| Solver::new(m, &AnalysisOptions::default()))
            .and_then(|mut s| {
                let spectrum = s.solve_with(undamped_target, options)?;
                let beams: Vec<Vec<usize>> = s.parts.iter().map(|p| p.compiled.part.beams.clone()).collect();
                // The rigid-body shapes, for the dashpots' action on them.
                let mut rigid_shapes = Vec::new();
                for m in spectrum.modes.iter().filter(|m| m.rigid_body) {
                    rigid_shapes.push((m.part, s.mode_shape(m, 3)?));
                }
                Ok((spectrum, beams, rigid_shapes))
            })?;
        let (undamped_spectrum, undamped_beams, rigid_shapes) = undamped;
        let (r0, c0) = self.evaluations();
        let mut all = Vec::new();
        let mut checks = Vec::new();
        for p in self.parts.iter_mut() {
            if !p.is_damped() {
                let (roots, check) = p.solve(target, options.omega_limit)?;
                all.extend(undamped_modes(p.index, &roots));
                checks.push(check);
                continue;
            }
            // The undamped parts within this one give its rigid-body modes and the guesses.
            let beams = &p.compiled.part.beams;
            let within = |part: usize| {
                undamped_beams
                    .get(part.wrapping_sub(1))
                    .is_some_and(|b| b.iter().all(|x| beams.contains(x)))
            };
            let mine: Vec<&Mode> = undamped_spectrum.modes.iter().filter(|m| within(m.part)).collect();
            let rigid = mine.iter().filter(|m| m.rigid_body).count();
            let guesses: Vec<Complex<f64>> = mine
                .iter()
                .filter(|m| !m.rigid_body)
                .map(|m| Complex::new(m.omega_sq_re, m.omega_sq_im).sqrt())
                .collect();
            let shapes: Vec<&ModeShape> = rigid_shapes.iter().filter(|s| within(s.0)).map(|s| &s.1).collect();
            let zero_multiplicity = 2 * rigid - damped_rigid_rank(&model, beams, &shapes);
            let before = p.complex_evaluations;
            let (roots, check) = p.solve_damped(target, rigid, zero_multiplicity, &guesses, options.omega_limit)?;
            let found: usize = roots.iter().map(|r| r.multiplicity).sum();
            checks.push(CompletenessCheck {
                part: p.index,
                z_left: 0.0,
                z_right: check.omega_right * check.omega_right,
                height: check.im_high.max(-check.im_low).powi(2),
                counted: found as i64,
                found,
                worst_rounding: 0.0,
                evaluations: p.complex_evaluations - before,
                damped: Some(check),
            });
            for r in roots {
                let w = r.omega;
                let lambda = w * w;
                let norm = w.norm();
                // Grows where Im ω < 0 beyond its error.
                let stability = if w.im < -r.error.max(1e-12 * norm) {
                    if w.re > 0.0 {
                        Stability::Flutter
                    } else {
                        Stability::Divergence
                    }
                } else {
                    Stability::Stable
                };
                for copy in 0..r.multiplicity {
                    all.push(Mode {
                        index: 0,
                        omega: norm,
                        omega_sq_re: lambda.re,
                        omega_sq_im: lambda.im,
                        stability,
                        rigid_body: r.rigid_body,
                        part: p.index,
                        multiplicity: r.multiplicity,
                        copy,
                        error: r.error,
                        damping_ratio: if norm > 0.0 { w.im / norm } else { 0.0 },
                        decay_rate: w.im,
                    });
                }
            }
        }
        all.sort_by(|a, b| {
            a.omega
                .total_cmp(&b.omega)
                .then(a.decay_rate.total_cmp(&b.decay_rate))
                .then(a.part.cmp(&b.part))
        });
        Ok(self.spectrum(all, checks, target, (r0, c0)))
    }

    /// The mode shape of `mode`, sampled with about `points` points per beam and
    /// mass-normalised (unit generalised mass), its sign by [`modal::apply_sign_rule`] (the
    /// first of the largest displacements in model order positive).
    ///
    /// # Errors
    /// [`SolveError::InvalidOption`] if `mode.part` does not exist or `points < 2`.
    pub fn mode_shape(&mut self, mode: &Mode, points: usize) -> Result<ModeShape, SolveError> {
        if points < 2 {
            return Err(SolveError::InvalidOption {
                option: "points",
                reason: format!("must be at least 2, got {points}"),
            });
        }
        if mode.stability != Stability::Stable {
            return Err(SolveError::InvalidOption {
                option: "mode",
                reason: format!(
                    "mode {} is unstable ({}, ω² = {:e} {:+e}i): its shape is not computed",
                    mode.index,
                    mode.stability.name(),
                    mode.omega_sq_re,
                    mode.omega_sq_im
                ),
            });
        }
        let model = self.analysis.model.clone();
        let part = self
            .parts
            .get_mut(mode.part.wrapping_sub(1))
            .ok_or_else(|| SolveError::InvalidOption {
                option: "mode",
                reason: format!("no part {}", mode.part),
            })?;
        if part.is_damped() {
            return Err(SolveError::InvalidOption {
                option: "mode",
                reason: format!(
                    "mode {} belongs to a damped part (dampers or loss factors): its shape is complex and is not computed",
                    mode.index
                ),
            });
        }
        let shapes = modes::root_shapes(&model, part, mode.omega, mode.multiplicity, points);
        let mut shape = shapes
            .into_iter()
            .nth(mode.copy)
            .unwrap_or_else(|| unreachable!("one shape per multiplicity"));
        modal::apply_sign_rule(&mut shape);
        Ok(shape)
    }

    /// The seed's fMin1D-style search: `n_x0` samples of `|Δ|` on `[lo, hi]` in part `part`,
    /// each local minimum refined by Brent's minimiser to `eps` (relative), with a singular
    /// value test telling roots from near misses.
    pub fn fmin1d(&mut self, part: usize, lo: f64, hi: f64, n_x0: usize, eps: f64) -> Vec<Minimum> {
        let Some(p) = self.parts.get_mut(part.wrapping_sub(1)) else {
            return Vec::new();
        };
        let n = n_x0.max(3);
        let xs: Vec<f64> = (0..n).map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64).collect();
        let vals: Vec<f64> = xs.iter().map(|&x| p.det(x).log_abs).collect();
        let mut out = Vec::new();
        for i in 1..n - 1 {
            if vals[i] <= vals[i - 1] && vals[i] <= vals[i + 1] {
                let (x, fx, _) = brent_min(|w| p.det(w).log_abs, xs[i - 1], xs[i + 1], eps * xs[i + 1]);
                let is_root = p.nullity(x) > 0;
                out.push(Minimum {
                    omega: x,
                    abs_det: fx.exp(),
                    is_root,
                });
            }
        }
        out
    }
}
