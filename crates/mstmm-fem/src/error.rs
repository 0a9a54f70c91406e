//! Typed errors: invalid input names the offending item, solver failures say what failed.

use std::fmt;

use thiserror::Error;

/// A point load or coupling of a [`FeModel`](crate::FeModel), used to name the offending item
/// in an [`FeError`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Item {
    /// `model.springs[i]` (between two beam points).
    Spring(usize),
    /// `model.ground_springs[i]`.
    GroundSpring(usize),
    /// `model.rotational_ground_springs[i]`.
    RotationalGroundSpring(usize),
    /// `model.masses[i]`.
    Mass(usize),
    /// `model.dashpots[i]` (between two beam points).
    Dashpot(usize),
    /// `model.ground_dashpots[i]`.
    GroundDashpot(usize),
}

impl fmt::Display for Item {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Item::Spring(i) => write!(f, "spring {i}"),
            Item::GroundSpring(i) => write!(f, "ground spring {i}"),
            Item::RotationalGroundSpring(i) => write!(f, "rotational ground spring {i}"),
            Item::Mass(i) => write!(f, "mass {i}"),
            Item::Dashpot(i) => write!(f, "dashpot {i}"),
            Item::GroundDashpot(i) => write!(f, "ground dashpot {i}"),
        }
    }
}

/// Everything that can go wrong when building or solving a finite-element model.
///
/// Input errors carry the index (and, for beams, the name) of the offending item and the
/// offending value; no input makes the crate panic.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FeError {
    /// The model has no beam.
    #[error("the model has no beam")]
    NoBeams,
    /// A beam has no property segment.
    #[error("beam {beam} (`{name}`): no segment")]
    NoSegments {
        /// Beam index.
        beam: usize,
        /// Beam name.
        name: String,
    },
    /// A segment parameter is invalid (non-finite, non-positive length or EI, negative mass).
    #[error("beam {beam} (`{name}`), segment {segment}: `{parameter}` {requirement}, got {value}")]
    InvalidSegment {
        /// Beam index.
        beam: usize,
        /// Beam name.
        name: String,
        /// Segment index, counted from the beam's start.
        segment: usize,
        /// `"length"`, `"ei"`, `"mass_per_length"` or `"axial_force"`.
        parameter: &'static str,
        /// What the parameter must satisfy, e.g. `"must be > 0"`.
        requirement: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A beam's follower thrust is not finite.
    #[error("beam {beam} (`{name}`): `follower_thrust` must be finite, got {value}")]
    InvalidFollower {
        /// Beam index.
        beam: usize,
        /// Beam name.
        name: String,
        /// The offending value.
        value: f64,
    },
    /// An attachment refers to a beam index that does not exist.
    #[error("{item}: beam index {beam} does not exist (the model has {beams} beams)")]
    UnknownBeam {
        /// The attachment.
        item: Item,
        /// The offending beam index.
        beam: usize,
        /// Number of beams in the model.
        beams: usize,
    },
    /// An attachment point lies outside its beam (or is not finite).
    #[error("{item}: x = {x} is outside beam {beam} (`{name}`) of length {length}")]
    PointOutsideBeam {
        /// The attachment.
        item: Item,
        /// Beam index.
        beam: usize,
        /// Beam name.
        name: String,
        /// The offending coordinate.
        x: f64,
        /// The beam's length.
        length: f64,
    },
    /// A spring stiffness or loss factor, a dashpot coefficient, a mass or rotary inertia is
    /// negative or not finite, or an arm or offset is not finite.
    #[error("{item}: `{parameter}` must be finite and >= 0, got {value}")]
    InvalidParameter {
        /// The attachment.
        item: Item,
        /// `"stiffness"`, `"loss_factor"`, `"coefficient"`, `"mass"`, `"rotary_inertia"`,
        /// `"arm"`, `"arm_a"`, `"arm_b"` or `"offset"`.
        parameter: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The mesh options are invalid (zero elements, non-positive or non-finite element length).
    #[error("invalid mesh: {reason}")]
    InvalidMesh {
        /// What is wrong.
        reason: String,
    },
    /// [`Modes::Lowest`](crate::Modes::Lowest)`(0)`: no mode was asked for.
    #[error("Modes::Lowest(0) asks for no mode")]
    NoModesRequested,
    /// The mesh would have more degrees of freedom than [`MAX_DOFS`](crate::MAX_DOFS).
    #[error("the mesh has {dofs} degrees of freedom, more than the limit {limit}")]
    TooManyDofs {
        /// Degrees of freedom the mesh would have.
        dofs: usize,
        /// The limit.
        limit: usize,
    },
    /// Every degree of freedom is constrained: there is nothing to vibrate.
    #[error("every degree of freedom is constrained")]
    NoDegreesOfFreedom,
    /// The mass matrix is singular (not positive definite), e.g. at the inner nodes of a
    /// massless segment. The reported degree of freedom is where the Cholesky factorisation
    /// broke down.
    #[error("the mass matrix is singular at beam {beam} (`{name}`), x = {x}, {dof}")]
    SingularMass {
        /// Beam index.
        beam: usize,
        /// Beam name.
        name: String,
        /// Node coordinate on the beam.
        x: f64,
        /// Which degree of freedom of the node.
        dof: crate::DofKind,
    },
    /// `K − σM` stayed numerically singular for every shift tried.
    #[error("K - sigma*M is singular for every shift tried (last sigma = {sigma})")]
    SingularShift {
        /// The last shift tried.
        sigma: f64,
    },
    /// faer's dense eigensolver (of the formed shift-invert operator, or of the projected
    /// matrix of the Krylov method) did not converge.
    #[error("the dense eigensolver did not converge (matrix of order {order})")]
    QrNoConvergence {
        /// Order of the matrix.
        order: usize,
    },
    /// The shift-invert Krylov method (Lanczos or Arnoldi) did not converge within its basis
    /// budget.
    #[error(
        "the shift-invert Krylov method did not converge with {iterations} basis vectors \
         (worst residual of a wanted Ritz pair: {change:e} times its tolerance)"
    )]
    NotConverged {
        /// Krylov basis vectors built.
        iterations: usize,
        /// Worst ratio, at the last check, of a wanted Ritz pair's relative residual to its
        /// tolerance.
        change: f64,
    },
    /// The two meshes of [`frequencies_with_error`](crate::frequencies_with_error) disagree on
    /// how many rigid-body (zero) or non-real modes there are, so modes cannot be paired.
    #[error(
        "coarse and fine meshes disagree: {coarse_zero} vs {fine_zero} zero modes, \
         {coarse_other} vs {fine_other} complex or negative eigenvalues"
    )]
    InconsistentMeshes {
        /// Zero modes on the coarse mesh.
        coarse_zero: usize,
        /// Zero modes on the fine mesh.
        fine_zero: usize,
        /// Complex or negative eigenvalues on the coarse mesh.
        coarse_other: usize,
        /// Complex or negative eigenvalues on the fine mesh.
        fine_other: usize,
    },
}
