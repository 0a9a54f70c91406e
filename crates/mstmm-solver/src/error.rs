//! Errors of the solver.

use mstmm_compiler::CompileError;
use mstmm_topology::TopologyError;
use thiserror::Error;

/// A solve failed. No partial result is returned as if it were complete.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SolveError {
    /// The model could not be analysed.
    #[error(transparent)]
    Topology(#[from] TopologyError),
    /// The equations could not be compiled.
    #[error(transparent)]
    Compile(#[from] CompileError),
    /// A bracket given to the root finder has no sign change.
    #[error("no sign change in [{a}, {b}]: f(a) = {fa}, f(b) = {fb}")]
    NoSignChange {
        /// Left end.
        a: f64,
        /// `f(a)`.
        fa: f64,
        /// Right end.
        b: f64,
        /// `f(b)`.
        fb: f64,
    },
    /// An iteration did not converge.
    #[error("{what} did not converge (last point {at})")]
    NoConvergence {
        /// What was iterating.
        what: &'static str,
        /// The last point.
        at: f64,
    },
    /// The root count from the argument principle disagrees with the roots found, after all
    /// refinements.
    #[error(
        "part {part}: the argument principle counts {counted} root(s) of Δ(ω²) in ω ∈ [{omega_lo:.6e}, {omega_hi:.6e}] \
         rad/s but the search found {found}{hint}"
    )]
    Incomplete {
        /// 1-based part.
        part: usize,
        /// Lower end of the interval (rad/s).
        omega_lo: f64,
        /// Upper end.
        omega_hi: f64,
        /// Zeros counted in the box around the interval.
        counted: i64,
        /// Roots found (with multiplicity).
        found: usize,
        /// A hint (complex roots, precision).
        hint: String,
    },
    /// The provable region of the spectrum (where divergence and flutter roots can lie) is too
    /// large, against the searched range, to be counted in bounded time: axial loads far
    /// outside a physical range, or a massless stretch of beam under axial load (no bound).
    #[error(
        "part {part}: the region that provably holds every root (Re ω² ≥ {floor:.3e}, |Im ω²| ≤ {height:.3e} \
         rad²/s²) is too large to count against the searched range (ω² ≤ {z_right:.3e}): axial loads far outside \
         a physical range, or a massless beam segment under axial load"
    )]
    RegionTooLarge {
        /// 1-based part.
        part: usize,
        /// The provable floor of `Re ω²`.
        floor: f64,
        /// The provable bound of `|Im ω²|`.
        height: f64,
        /// The right edge of the count.
        z_right: f64,
    },
    /// The phase of Δ along the counting contour could not be resolved.
    #[error("part {part}: the phase of Δ could not be tracked near ω² = {at:.6e} (contour through a root?)")]
    ContourUnresolved {
        /// 1-based part.
        part: usize,
        /// Where.
        at: f64,
    },
    /// `Δ` is not a finite number at this frequency (the transfer matrices overflow).
    #[error("part {part}: Δ(ω) is not finite at ω = {omega:.6e} rad/s (transfer matrices overflow)")]
    NotFinite {
        /// 1-based part.
        part: usize,
        /// Where.
        omega: f64,
    },
    /// An option is out of range.
    #[error("invalid option `{option}`: {reason}")]
    InvalidOption {
        /// The option.
        option: &'static str,
        /// Why.
        reason: String,
    },
    /// Fewer roots than asked exist below the search limit.
    #[error("part {part}: only {found} natural frequencies found below {omega_limit:.6e} rad/s, {wanted} asked")]
    TooFewRoots {
        /// 1-based part.
        part: usize,
        /// Found.
        found: usize,
        /// Asked.
        wanted: usize,
        /// The search limit.
        omega_limit: f64,
    },
    /// The search range holds more roots than one solve handles.
    #[error(
        "part {part}: about {expected:.0} natural frequencies lie below ω = {omega:.6e} rad/s (Weyl's estimate), \
         more than the solver's limit of {limit:.0} per part: ask for a lower omega_max",
        limit = crate::part::MAX_EXPECTED_ROOTS
    )]
    TooManyRoots {
        /// 1-based part.
        part: usize,
        /// Weyl's estimate of the roots below `omega`.
        expected: f64,
        /// The top of the search range (rad/s).
        omega: f64,
    },
}
