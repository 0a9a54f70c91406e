//! The root search of one connected part: scan, bracket and refine with Brent, then prove
//! completeness with an argument-principle count of the zeros of `Δ(ω²)` in a box around the
//! searched interval, refining wherever the count and the roots found disagree.
//!
//! By responsibility: the characteristic function (`characteristic`), the count (`count`), the
//! scan of the positive axis (`scan`), the contour search of a sub-box (`contour_search`), the
//! error estimate (`estimate`); the search policy — which region, which boxes, what to refine —
//! is [`PartSolver::solve`] here.

mod characteristic;
mod contour_search;
mod count;
mod damped;
mod estimate;
mod layout;
mod resolvent;
mod root;
mod scales;
mod scan;
mod weyl;

pub use damped::{DampedCheck, DampedRoot};
pub use root::{CompletenessCheck, Root};

use crate::bounds::SpectrumBounds;
use crate::det::{DetWorkspace, SparseDetWorkspace};
use crate::error::SolveError;
use characteristic::nullity_of;
use layout::Layout;
use mstmm_compiler::{CompiledPart, Evaluator, StackedEvaluator, Stage};
use mstmm_elements::Complex;
use scales::{PathGrowth, Scales};
pub use weyl::MAX_EXPECTED_ROOTS;

/// Growth of a condensed transfer product (a path's `wave·√ω + static + Σ ln(1 + mass·ω²)`,
/// see `PathGrowth`) above which `Δ` is taken from the stacked matrix.
pub const STACKED_GROWTH: f64 = 10.0;

/// Growth up to which the condensed `Δ` serves where only its sign (the scan grid) or its
/// phase (the count) matters: a relative error of about `ε·e^30/2 ≈ 10⁻³`.
pub const COARSE_GROWTH: f64 = 30.0;

/// Largest extent of the provable region (floor below 0, height) counted, in units of the
/// searched range `max(|z_right|, |lowest root|, ω_scale²)` (see [`SolveError::RegionTooLarge`]).
pub const MAX_REGION: f64 = 1e7;

/// Largest growth `β₁l` of a sub-piece of the real stacked matrix of an undamped part in the
/// search (its precise `Δ`, the scan above the condensed matrix's reach, the cluster screen):
/// a matrix about half the size of that in sub-pieces of
/// [`SUB_PIECE_GROWTH`](mstmm_compiler::SUB_PIECE_GROWTH), the same determinant a few ulps less
/// precise (docs/theory.md §9.2). The mode shapes take the latter (`for_shapes`: the null
/// vectors of Beal's column across its follower force lose five digits at 4), and so does a
/// damped part. Where a real root's error estimate ends above [`PRECISION_TARGET`], the solve
/// runs again on the latter (`PartSolver::solve`).
pub const REAL_SUB_PIECE_GROWTH: f64 = 4.0;

/// The relative error estimate a real root's search aims at: where the search on the real
/// stacked matrix in sub-pieces of [`REAL_SUB_PIECE_GROWTH`] leaves one above it, the solve
/// is repeated in sub-pieces of [`SUB_PIECE_GROWTH`](mstmm_compiler::SUB_PIECE_GROWTH)
/// (`PartSolver::solve`).
pub const PRECISION_TARGET: f64 = 1e-10;

/// Relative gap in `Re λ` below which roots share a counting sub-box (a cluster).
pub const CLUSTER_GAP: f64 = 1e-4;

/// Relative singular-value threshold for the null-space dimension of the equilibrated `Ū`.
pub const NULLITY_TOLERANCE: f64 = 1e-9;

/// One connected part's characteristic function and search state. The search itself is run
/// by [`Solver::solve`](crate::Solver::solve); what is public here probes the characteristic
/// function as the search sees it: `Δ` at real `ω` ([`det`](Self::det), from the matrix the
/// search would use, or [`det_condensed`](Self::det_condensed) /
/// [`det_stacked`](Self::det_stacked)) and at complex `ω²` ([`det_complex`](Self::det_complex)),
/// the argument-principle count on boxes ([`count_boxes`](Self::count_boxes)), a root's error
/// estimate ([`root_error`](Self::root_error)) and the evaluation counters.
pub struct PartSolver {
    /// 1-based index of the part.
    pub(crate) index: usize,
    /// The compiled part.
    pub compiled: CompiledPart,
    real: Evaluator<f64>,
    complex: Evaluator<Complex<f64>>,
    det_real: DetWorkspace<f64>,
    det_complex: DetWorkspace<Complex<f64>>,
    stacked_real: StackedEvaluator<f64>,
    stacked_complex: StackedEvaluator<Complex<f64>>,
    /// The layout (`omega_design`) the stacked evaluators are wanted for (`design_for`); each
    /// is laid out again for it at its next use (`ensure_stacked_real`, `_complex`).
    stacked_design: f64,
    /// The largest growth of a sub-piece of `stacked_real`: [`REAL_SUB_PIECE_GROWTH`] in the
    /// search of an undamped part, the compiler's `SUB_PIECE_GROWTH` for the mode shapes
    /// (`for_shapes`) and in a damped part.
    real_growth: f64,
    /// The growth of the search's real layout (`real_growth` at the start of a solve).
    search_growth: f64,
    /// Whether the real `Δ` is read unscaled (`log_abs` less the equilibration's
    /// `log_scale`): the scan's second reading of its samples (`scan_on`).
    unscaled: bool,
    /// The equilibration's `ln` scale of the last real `Δ` (`det_below`, `stacked_det`).
    last_log_scale: f64,
    /// The samples the scaled reading of a scan zoomed about, and how (`first_zoom_at`).
    zoomed: Vec<(f64, scan::Zoom)>,
    /// The sparse LUs' column order for the stacked pattern of a layout `((omega_design,
    /// growth), order)`, kept for the other evaluator where both are laid out alike.
    stacked_order: Option<((f64, f64), Vec<usize>)>,
    /// The layouts `(omega_design, growth)` whose column order `sparse_real`,
    /// `sparse_complex` hold.
    real_order_for: Option<(f64, f64)>,
    complex_order_for: Option<(f64, f64)>,
    sparse_real: SparseDetWorkspace<f64>,
    sparse_complex: SparseDetWorkspace<Complex<f64>>,
    /// `(−1)^n_conn`: `det(stacked) = stacked_sign · det(Ū_all)`.
    stacked_sign: f64,
    /// Growth of the condensed transfer products, per path from a tip to the root.
    growth: Vec<PathGrowth>,
    /// Weyl's estimate of the number of roots below `ω`, so that scans are sized to the roots
    /// they can expect.
    weyl: weyl::Weyl,
    /// A provable lower bound of `Re λ` over the part's spectrum (`0` without compression or
    /// follower loads; see `bounds`).
    lambda_floor: f64,
    /// The provable region of the spectrum.
    bounds: SpectrumBounds,
    /// The roots of the last successful [`solve`](Self::solve) (for the mode shapes of a
    /// cluster, which are computed together).
    pub(crate) roots: Vec<Root>,
    /// The shapes of the last cluster computed: its roots' `ω`, the sampling, one list of
    /// shapes per root.
    pub(crate) cluster_shapes: Option<(Vec<f64>, usize, Vec<Vec<crate::modes::ModeShape>>)>,

    /// Real `Δ` evaluations so far.
    pub real_evaluations: usize,
    /// Complex `Δ` evaluations so far.
    pub complex_evaluations: usize,
    /// A frequency scale of the part (rad/s): the first free–free frequency of its softest
    /// beam (with the string term of a beam in tension), used only to size the first scan.
    pub(crate) omega_scale: f64,
    /// Whether the phase tracking of the count runs in the `ω` plane (a damped part, `Δ̃(ω)`)
    /// rather than the `ω²` plane.
    omega_plane: bool,
    /// The undamped roots a damped search starts from (`ω`, `Re ω ≥ 0`).
    damped_guesses: Vec<Complex<f64>>,
    /// The damped springs between two beams, whose `K(ω)` multiplies `Δ` in `Δ̃`.
    damped_springs: Vec<mstmm_elements::TranslationalSpring>,
    /// Known roots `(λ, multiplicity)` divided out of `Δ` by the phase of the count
    /// (`count_deflated`); empty otherwise.
    deflation: Vec<(Complex<f64>, f64)>,
    /// Roots refined by `secant_with_error`: `(ω, error estimate, half-width of the bracket,
    /// reach)` (the reach: the largest distance from the root of the points the estimate
    /// used), so that the search's final error estimate need not evaluate `Δ` again where no
    /// other root is within four half-widths and the line of the estimate holds
    /// (`reach² ≤ 10⁻¹³·ω·gap`).
    precise_errors: Vec<(f64, f64, f64, f64)>,
    /// The simple roots resolved from the resolvent's projection (`resolvent_roots`): `(ω,
    /// error estimate)`, the estimate their chord gave (the `Δ`-noise estimate beside the
    /// cluster they belong to measures how the cluster flattens `Δ`, not where they lie).
    resolved_errors: Vec<(f64, f64)>,
    /// For a search of the lowest `n` roots, `(n, rigid-body roots)`: what lies wholly above
    /// the counting box's edge as the roots found place it does not matter (`relevant_top`).
    lowest: Option<(usize, usize)>,
    /// The last samples of the scan of the positive axis (its seam with the next).
    scan_tail: Vec<(f64, crate::det::ScaledDet<f64>, f64)>,
    /// The evaluation count at which a deflated count stops (`usize::MAX` outside one).
    deflation_budget: usize,
    /// Whether the running deflated count has reached its budget.
    deflation_exhausted: bool,
}

impl std::fmt::Debug for PartSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PartSolver")
            .field("index", &self.index)
            .finish_non_exhaustive()
    }
}

impl PartSolver {
    /// Prepares the search of `compiled` (part `index`, 1-based).
    pub(crate) fn new(index: usize, compiled: CompiledPart) -> Self {
        let real = compiled.evaluator::<f64>();
        let complex = compiled.evaluator::<Complex<f64>>();
        let n = real.columns(Stage::Reduced);
        let stacked_real = compiled.stacked_evaluator_using::<f64, f64>(0.0, &real);
        let n_stacked = stacked_real.size();
        let stacked_sign = if stacked_real.connections() % 2 == 0 { 1.0 } else { -1.0 };
        let Scales {
            growth,
            weyl,
            omega_scale: scale,
        } = Scales::of(&compiled);
        let damped_springs = compiled
            .part
            .components
            .iter()
            .filter_map(|c| match &c.kind {
                mstmm_topology::ComponentKind::Spring { element, .. } if element.is_damped() => Some(*element),
                _ => None,
            })
            .collect::<Vec<_>>();
        let real_growth = if damped_springs.is_empty() {
            REAL_SUB_PIECE_GROWTH
        } else {
            mstmm_compiler::SUB_PIECE_GROWTH
        };
        let stacked_complex = compiled.stacked_evaluator_using::<Complex<f64>, f64>(0.0, &real);
        let bounds = SpectrumBounds::new(
            &compiled.part.components,
            &compiled.part.boundaries,
            &compiled.part.followers,
        );
        Self {
            index,
            compiled,
            real,
            complex,
            det_real: tracking(DetWorkspace::new(n)),
            det_complex: DetWorkspace::new(n),
            stacked_real,
            stacked_complex,
            stacked_design: 0.0,
            real_growth,
            search_growth: real_growth,
            unscaled: false,
            last_log_scale: 0.0,
            zoomed: Vec::new(),
            stacked_order: None,
            real_order_for: None,
            complex_order_for: None,
            sparse_real: {
                let mut ws = SparseDetWorkspace::new(n_stacked);
                ws.track_scale(true);
                ws
            },
            sparse_complex: SparseDetWorkspace::new(n_stacked),
            stacked_sign,
            growth,
            weyl,
            lambda_floor: 1.05 * bounds.floor(),
            bounds,
            roots: Vec::new(),
            cluster_shapes: None,

            real_evaluations: 0,
            complex_evaluations: 0,
            omega_scale: scale,
            omega_plane: false,
            damped_guesses: Vec::new(),
            damped_springs,
            deflation: Vec::new(),
            precise_errors: Vec::new(),
            resolved_errors: Vec::new(),
            deflation_budget: usize::MAX,
            lowest: None,
            scan_tail: Vec::new(),
            deflation_exhausted: false,
        }
    }

    /// The natural frequencies of this part in `[0, omega_max]`, or its lowest `n` (rigid-body
    /// roots included), with the argument-principle check.
    /// `omega_limit` bounds the search for [`Target::Lowest`](crate::Target::Lowest)
    /// (default `10⁸` × the part's frequency scale).
    ///
    /// The search runs on the real stacked matrix in sub-pieces of [`REAL_SUB_PIECE_GROWTH`];
    /// where that leaves a real root's error estimate above [`PRECISION_TARGET`] (a close pair
    /// the coarser matrix could not split, merged into a double root), it runs again in
    /// sub-pieces of [`SUB_PIECE_GROWTH`](mstmm_compiler::SUB_PIECE_GROWTH), whose result it
    /// returns (the evaluations of both are counted).
    pub(crate) fn solve(
        &mut self,
        target: crate::Target,
        omega_limit: Option<f64>,
    ) -> Result<(Vec<Root>, CompletenessCheck), SolveError> {
        let (search, design) = (self.search_growth, self.stacked_design);
        let first = self.solve_on_layout(target, omega_limit);
        let imprecise = |roots: &[Root]| {
            roots
                .iter()
                .any(|r| r.lambda.im == 0.0 && r.omega > 0.0 && r.error > PRECISION_TARGET * r.omega)
        };
        let fine = mstmm_compiler::SUB_PIECE_GROWTH;
        match first {
            Ok((roots, _)) if search != fine && imprecise(&roots) => {
                // From the layout the first search started from (the null space at `ω = 0` of
                // a column at a multiple of its Euler load, whose stacked matrix serves there,
                // depends on it).
                self.search_growth = fine;
                self.stacked_design = design;
                let again = self.solve_on_layout(target, omega_limit);
                self.search_growth = search;
                again
            }
            other => other,
        }
    }

    /// [`solve`](Self::solve) on the real stacked layout of `search_growth`.
    fn solve_on_layout(
        &mut self,
        target: crate::Target,
        omega_limit: Option<f64>,
    ) -> Result<(Vec<Root>, CompletenessCheck), SolveError> {
        self.precise_errors.clear();
        self.resolved_errors.clear();
        self.scan_tail.clear();
        self.real_growth = self.search_growth;
        let at_zero = self.singular_values(0.0);
        if at_zero.iter().any(|v| !v.is_finite()) {
            // `Ū(0)` itself overflows or its SVD does not converge: far outside the range of
            // f64 (axial forces, stiffnesses or masses of absurd size).
            return Err(SolveError::NotFinite {
                part: self.index,
                omega: 0.0,
            });
        }
        let rigid = nullity_of(&at_zero);
        self.lowest = match target {
            crate::Target::Lowest(n) => Some((n, rigid)),
            crate::Target::UpTo(_) => None,
        };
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
        let grid = self.scan_points(lo, hi, base, true)?;
        if let Some(end) = self.scan_on(&grid, &mut roots)? {
            hi = end;
        }
        let mut target = target;
        if let Some(n) = wanted {
            if n as f64 > MAX_EXPECTED_ROOTS {
                return Err(SolveError::InvalidOption {
                    option: "modes",
                    reason: format!(
                        "{n} asked, more than the solver's limit of {MAX_EXPECTED_ROOTS:.0} natural frequencies per part"
                    ),
                });
            }
            hi = self.extend_scan(hi, n, rigid, limit, base, &mut roots, true)?;
            target = self.at_limit(target, hi, n, rigid, limit, &roots)?;
        }
        // The divergence roots of a self-adjoint part: a scan of the negative axis.
        let floor = self.lambda_floor;
        self.scan_negative(floor, &mut roots);
        // The clusters beside the roots found (close pairs, the multiple roots of identical
        // substructures), before the count has to locate them.
        self.screen_clusters(&mut roots);
        // Completeness loop.
        let mut refinement = 1usize;
        // Breakpoints added where a contour failed on a sub-box much wider than the roots near
        // its right end (a negative part reaching the provable floor): geometric steps towards
        // zero, so that each new sub-box has a well-proportioned circle.
        let mut extra: Vec<f64> = Vec::new();
        let mut full_height = false;
        // Whether the null-space dimensions of the simple roots have been checked once.
        let mut multiplicities_checked = false;
        // The roots whose multiplicity is such a guess.
        let mut guessed: Vec<f64> = Vec::new();
        // The sub-boxes (by left end) already searched for a close pair (`pair_search`).
        let mut paired: Vec<f64> = Vec::new();
        // The multiple roots whose multiplicity a count on a small box about them confirmed.
        let mut confirmed: Vec<f64> = Vec::new();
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
            let Layout {
                xs,
                strips,
                caps,
                bound,
                height,
            } = self.layout(&members, z_left, z_roots, z_right, &extra, full_height);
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
            let near: Vec<f64> = xs
                .iter()
                .map(|&x| {
                    members
                        .iter()
                        .map(|r| (r.lambda - Complex::new(x, 0.0)).norm())
                        .fold(f64::INFINITY, f64::min)
                })
                .collect();
            // First the whole region at once with every known root divided out (a few samples
            // per side of its outer boundary); the staircase of sub-box counts, which says
            // where the roots are, only where that finds a zero not known.
            let tops = Self::union_tops(&strips, &caps);
            let known: Vec<(Complex<f64>, f64)> = members
                .iter()
                .chain(&roots[included..])
                .map(|r| (r.lambda, r.multiplicity as f64))
                .collect();
            let deflated = if conjugate_closed(&roots) {
                let w = self.count_deflated(&xs, &tops, &known)?;
                if w.abs() < 0.25 {
                    Some((vec![0.0; xs.len() - 1], 0.0, w.abs()))
                } else if (w.is_nan() || w > 0.75) && !multiplicities_checked {
                    // Zeros not known (or a phase too rough to count them at once): first the
                    // null-space dimensions of the simple roots found, from the condensed
                    // matrix (a small SVD each) where its growth allows, for the roots of
                    // identical substructures, which a sign change shows as simple (the count
                    // then checks the guess).
                    multiplicities_checked = true;
                    let mut raised = false;
                    // (Not a member of a cluster resolved into simple roots: the null space
                    // there holds its neighbours' too.)
                    let omegas: Vec<f64> = roots.iter().map(|r| r.omega).collect();
                    let clustered = |w: f64| omegas.iter().any(|&q| q != w && (q - w).abs() <= 1e-6 * w);
                    for r in roots.iter_mut() {
                        if r.multiplicity == 1 && r.is_stable() && r.omega > 0.0 && !clustered(r.omega) {
                            let m = self.condensed_nullity(r.omega).unwrap_or(1);
                            if m > 1 {
                                r.multiplicity = m;
                                guessed.push(r.omega);
                                raised = true;
                            }
                        }
                    }
                    if raised {
                        continue;
                    }
                    self.locate_deflated(&xs, &strips, &tops, &known, w)?
                } else {
                    self.locate_deflated(&xs, &strips, &tops, &known, w)?
                }
            } else {
                None
            };
            let mut rounding = 0.0_f64;
            let (counts, caps) = match deflated {
                Some((extra, in_caps, r)) => {
                    rounding = r;
                    // Every sub-box holds the roots found in it and the unknown zeros located
                    // there (their total is proven; a root recorded is a zero of Δ: a sign
                    // change, a null space or a contour count).
                    let counts = extra
                        .iter()
                        .enumerate()
                        .map(|(i, x)| {
                            let e: usize = members
                                .iter()
                                .filter(|r| in_box_of(&xs, i, r))
                                .map(|r| r.multiplicity)
                                .sum();
                            e as f64 + x
                        })
                        .collect();
                    (counts, in_caps)
                }
                None => self.count_staircase(&xs, &strips, &caps, &near)?,
            };
            let evaluations = self.complex_evaluations - before;
            if caps.round() != 0.0 || (caps - caps.round()).abs() >= 0.25 {
                // Zeros off the strip (flutter roots the search has not seen): the sub-boxes
                // at full height from now on, so that the count says where they are.
                full_height = true;
                continue;
            }
            let in_box = |i: usize, r: &Root| in_box_of(&xs, i, r);
            let mut worst = (caps - caps.round()).abs().max(rounding);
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
            if bad.is_empty() && worst < 0.25 {
                // The count certifies the total with each root at its stated multiplicity; a
                // multiplicity stated too high (from a null space or a projection) would pass
                // with a root as multiple missing elsewhere. So each multiple root's is counted
                // on a small box about it first, and set to that count where it differs.
                let mut changed = false;
                for r in inc
                    .iter()
                    .filter(|r| r.multiplicity > 1 && !r.rigid_body && r.lambda.im == 0.0)
                {
                    if confirmed.contains(&r.omega) {
                        continue;
                    }
                    let zeros = self.zeros_about(r, &members)?;
                    if zeros == Some(r.multiplicity) {
                        confirmed.push(r.omega);
                        continue;
                    }
                    let Some(z) = zeros else {
                        return Err(SolveError::Incomplete {
                            part: self.index,
                            omega_lo: r.omega,
                            omega_hi: r.omega,
                            counted: r.multiplicity as i64,
                            found: r.multiplicity,
                            hint: " (the multiplicity of this root could not be confirmed by a count about it)".into(),
                        });
                    };
                    changed = true;
                    if z == 0 {
                        roots.retain(|q| q.omega != r.omega);
                    } else if let Some(q) = roots.iter_mut().find(|q| q.omega == r.omega) {
                        q.multiplicity = z;
                    }
                }
                if changed {
                    continue;
                }
                let check = CompletenessCheck {
                    part: self.index,
                    z_left,
                    z_right,
                    height,
                    counted,
                    found,
                    worst_rounding: worst,
                    evaluations,
                    damped: None,
                };
                if let Some(n) = wanted {
                    if rigid + total(&inc) < n {
                        if matches!(target, crate::Target::UpTo(_)) {
                            // Counted up to the limit: there are no more.
                            return Err(SolveError::TooFewRoots {
                                part: self.index,
                                found: rigid + total(&inc),
                                wanted: n,
                                omega_limit: limit,
                            });
                        }
                        // The scan stopped where Weyl's estimate expects the roots asked, but
                        // clusters it could not split left it short: one step further.
                        hi = self.extend_scan(hi, n, rigid, limit, base, &mut roots, false)?;
                        target = self.at_limit(target, hi, n, rigid, limit, &roots)?;
                        refinement = 1;
                        continue;
                    }
                }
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
                        let known = self
                            .precise_errors
                            .iter()
                            .find(|e| {
                                // The line of the estimate holds to `10⁻¹³·ω` where its points'
                                // reach `d` is small against the gap: the other root of a close
                                // pair bends `Δ` by about `d²/gap`.
                                e.0 == r.omega
                                    && 4.0 * e.2 <= gap
                                    && e.3 * e.3 <= 1e-13 * r.omega * gap
                                    && r.multiplicity == 1
                            })
                            .map(|e| e.1);
                        // A simple root the projection resolved keeps its chord's estimate.
                        let resolved = self
                            .resolved_errors
                            .iter()
                            .find(|e| e.0 == r.omega && r.multiplicity == 1)
                            .map(|e| e.1);
                        // A multiple root: the spread of its copies in the resolvent's
                        // projection (the `Δ`-noise estimate, `√(spread/curvature)`, where that
                        // does not confirm the multiplicity).
                        let noise = match known.or(resolved) {
                            Some(e) => e,
                            None => match self.multiple_root_error(r.omega, r.multiplicity, gap) {
                                Some(e) => e,
                                None => self.root_error_with_gap(r.omega, r.multiplicity, gap),
                            },
                        };
                        // A member of a cluster keeps the bound of its contour refinement.
                        r.error = r.error.max(noise);
                    }
                    out.push(r);
                }
                self.roots = out.clone();
                self.cluster_shapes = None;
                return Ok((out, check));
            }
            if refinement > 6 {
                let (i, c, e) = bad.first().copied().unwrap_or((0, counted, found));
                let lo_w = xs[i].max(0.0).sqrt();
                let hi_w = xs[i + 1].max(0.0).sqrt();
                let hint = if c > e as i64 {
                    format!(
                        " (the contour search found no more in Re ω² ∈ [{:.6e}, {:.6e}], |Im ω²| ≤ {:.3e}: \
                         roots closer than the precision of Δ, or Δ without precision there — a model far outside \
                         a physical range?)",
                        xs[i],
                        xs[i + 1],
                        strips[i].max(bound[i])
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
            // Boxes with fewer zeros than roots found where a multiplicity was guessed from a
            // null space of the condensed matrix (too large where its growth blurs it): the
            // guess lowered by the difference.
            let mut lowered = false;
            for &(i, c, e) in &bad {
                let mut excess = e as i64 - c;
                for r in roots.iter_mut().filter(|r| in_box(i, r) && guessed.contains(&r.omega)) {
                    let cut = (r.multiplicity as i64 - 1).min(excess).max(0);
                    r.multiplicity -= cut as usize;
                    excess -= cut;
                    lowered |= cut > 0;
                }
            }
            if lowered {
                continue;
            }
            // Boxes with more zeros than roots found: the contour-integral eigenvalues of the
            // matrix there (clusters, roots of any multiplicity, roots off the positive axis).
            let mut resolved = false;
            for &(i, c, e) in &bad {
                if c <= e as i64 {
                    continue;
                }
                let rigid_here = if xs[i] < 0.0 && xs[i + 1] > 0.0 { rigid } else { 0 };
                let known: Vec<Complex<f64>> = members
                    .iter()
                    .filter(|r| in_box(i, r) && !r.rigid_body)
                    .map(|r| r.lambda)
                    .collect();
                let outside: Vec<f64> = members.iter().filter(|r| !in_box(i, r)).map(|r| r.lambda.re).collect();
                // First, once per sub-box with one or two zeros more than roots found, the close
                // pair on the positive axis that the scan stepped over (at high frequency the two
                // boosters' modes split by 1e-5 to 1e-10), or the multiple root whose sign change
                // showed one copy: `pair_search`, by the resolvent's projection (a cluster of up
                // to three with the roots found about it), then for two missing the dip of |Δ|
                // with the known roots divided out, zoomed into. (A larger cluster goes to the
                // contour as a whole: found member by member, its last members came from a
                // contour of their own, 1e-5 from the FE.)
                if (1..=2).contains(&(c - e as i64))
                    && xs[i] > 0.0
                    && known.iter().all(|l| l.im == 0.0)
                    && !paired.contains(&xs[i])
                {
                    paired.push(xs[i]);
                    let before = total(&roots);
                    // Every real root found is divided out (one just outside the sub-box would
                    // otherwise pull the minimum to its edge).
                    let omegas: Vec<f64> = members
                        .iter()
                        .chain(&roots[included..])
                        .filter(|r| r.lambda.im == 0.0 && r.omega > 0.0 && !r.rigid_body)
                        .map(|r| r.omega)
                        .collect();
                    self.pair_search(
                        xs[i].sqrt(),
                        xs[i + 1].sqrt(),
                        &omegas,
                        (c - e as i64) as usize,
                        &mut roots,
                    )?;
                    // (Counted with multiplicity: a root found may be replaced by a multiple one.)
                    if total(&roots) > before {
                        resolved = true;
                        continue;
                    }
                }
                let Some(found) =
                    self.contour_roots(xs[i], xs[i + 1], strips[i], c as usize, rigid_here, &known, &outside)
                else {
                    // A negative part far wider than its right end: split it geometrically.
                    let right = xs[i + 1].abs().max(1e-300);
                    let mut new = Vec::new();
                    if xs[i] < 0.0 && -xs[i] > 100.0 * right {
                        let mut p = 0.1 * xs[i];
                        while -p > 3.0 * right {
                            new.push(p * (1.0 + 1.234e-3));
                            p *= 0.1;
                        }
                    } else if xs[i] < 0.0 && xs[i + 1] < 0.0 {
                        // A negative sub-box whose roots crowd its right end (the provable floor
                        // lies far below the divergence roots): steps shrinking by 4 towards
                        // that end, so that each new sub-box's circle is well proportioned.
                        let w = xs[i + 1] - xs[i];
                        let mut d = 0.25 * w;
                        while d > 0.02 * right && new.len() < 12 {
                            new.push(xs[i + 1] - d * (1.0 + 1.234e-3));
                            d *= 0.25;
                        }
                    }
                    new.retain(|&x| !extra_known(&xs, x) && !extra_known(&extra, x));
                    resolved |= !new.is_empty();
                    extra.extend(new);
                    continue;
                };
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
                    let (samples, _) = self.scan_grid(&grid, &mut roots, false)?;
                    self.dips(&samples, 1, &mut roots)?;
                }
                if roots.len() == known && refinement >= 2 {
                    refinement = 6;
                }
            }
            refinement += 1;
        }
    }

    /// For a search of the lowest `n` roots, the `ω` of the counting box's right edge as
    /// `roots` place it ([`right_edge`](Self::right_edge)): halfway in `ω²` between the `n`-th
    /// and the `(n + 1)`-th of them (in the order of `Re λ`, with multiplicity, the rigid-body
    /// roots first), where the latter is a real positive root. The roots found are roots, so
    /// the lowest `n` lie below the `(n + 1)`-th, and the box ends at this edge: a close pair
    /// or a cluster wholly above it is neither among the lowest `n` nor in the box, and need not
    /// be searched. `None` otherwise (fewer roots found, or a complex one there).
    pub(super) fn relevant_top(&self, roots: &[Root]) -> Option<f64> {
        let (n, rigid) = self.lowest?;
        let mut sorted: Vec<&Root> = roots.iter().filter(|r| !r.rigid_body).collect();
        sorted.sort_by(|a, b| a.lambda.re.total_cmp(&b.lambda.re));
        let mut acc = rigid;
        let mut below = 0.0_f64;
        for r in sorted {
            acc += r.multiplicity;
            if acc > n {
                let edge = 0.5 * (below + r.lambda.re);
                return (r.lambda.im == 0.0 && r.omega > 0.0 && edge > 0.0).then(|| edge.sqrt());
            }
            below = r.lambda.re;
        }
        None
    }

    /// Whether the part has follower terms (the seed's `Q = EI·Y'''` convention with a jump of
    /// `S` or an axial force at a free end, docs/theory.md §6): a non-self-adjoint problem,
    /// whose eigenvectors need not be mass-orthogonal.
    pub(crate) fn has_followers(&self) -> bool {
        self.bounds.has_followers()
    }

    /// A provable bound of `|Im λ|` over the roots with `Re λ ≤ z_right` (`0` where the part
    /// is self-adjoint: no follower loads).
    fn height_bound(&self, z_right: f64) -> f64 {
        1.05 * self.bounds.height(z_right)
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

/// Whether every complex root of `roots` has its conjugate among them (so that dividing them
/// out of `Δ` keeps `Δ(z̄) = conj Δ(z)`).
fn conjugate_closed(roots: &[Root]) -> bool {
    roots.iter().filter(|r| r.lambda.im != 0.0).all(|r| {
        roots
            .iter()
            .any(|q| (q.lambda - r.lambda.conj()).norm() <= 1e-9 * r.lambda.norm() && q.multiplicity == r.multiplicity)
    })
}

/// Whether the breakpoint `x` is (nearly) one of `xs` already.
fn extra_known(xs: &[f64], x: f64) -> bool {
    xs.iter().any(|&b| (b - x).abs() <= 1e-9 * b.abs().max(x.abs()))
}

/// Whether `r` lies in sub-box `i` of the breakpoints `xs` (by its real part).
fn in_box_of(xs: &[f64], i: usize, r: &Root) -> bool {
    r.lambda.re > xs[i] && r.lambda.re < xs[i + 1]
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

/// `ws` keeping the scale of its equilibrations (for the unscaled reading of `Δ`).
fn tracking(mut ws: DetWorkspace<f64>) -> DetWorkspace<f64> {
    ws.track_scale(true);
    ws
}

fn push_root(roots: &mut Vec<Root>, r: Root) {
    if !roots
        .iter()
        .any(|x| (x.omega - r.omega).abs() <= 1e-9 * r.omega.abs().max(1e-300))
    {
        roots.push(r);
    }
}
