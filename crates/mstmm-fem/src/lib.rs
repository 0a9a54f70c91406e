//! # mstmm-fem
//!
//! An independent finite-element oracle for the plane transverse vibration of Euler–Bernoulli
//! beams coupled by springs, used by the tests of the transfer-matrix (MSTMM) crates. It
//! shares no code with them: only the physics and the sign conventions are common.
//!
//! ## The model
//!
//! A [`FeModel`] holds beams ([`FeBeam`]), each running from `x = 0` (its start) to `x = L`
//! (its end) and made of property segments ([`FeSegment`]: length, `EI`, `m̄`, constant axial
//! force `S`, tension positive), with a [`FeBoundary`] at each end (free, pinned `Y = 0`,
//! clamped `Y = Θ = 0`, sliding `Θ = 0`); springs between two beam points, translational and
//! rotational springs to the ground, and lumped masses with rotary inertia (and, for the damped
//! solver only, dashpots and spring loss factors: see below). Points are
//! `(beam index, x)` ([`FePoint`]).
//!
//! A segment with a shear stiffness `κGA` or a rotary inertia `ρI`
//! ([`FeSegment::with_timoshenko`]) is meshed with Timoshenko elements: the interdependent
//! interpolation (cubic deflection, quadratic section rotation `ψ`, exact for the static beam,
//! free of shear locking), stiffness `∫EI·ψ'² + κGA·(v' − ψ)² + S·v'²` and consistent mass
//! `∫m̄·v² + ρI·ψ²`, integrated exactly. The rotation DOF is then `ψ`. Their shear strain is
//! constant per element, so they converge like `h²`: [`frequencies_with_error`] then solves a
//! third mesh (the fine one halved) and extrapolates in two Richardson levels (`h²`, `h⁴`),
//! its error estimate being the change of the first level between the two mesh pairs.
//!
//! ## The equations
//!
//! In each segment `EI Y'''' − S Y'' = m̄ ω² Y` for `y = Y e^{iωt}`. The force state is the
//! project's (the seed paper's) `Q = EI·Y'''`, continuous across segment boundaries and zero
//! at a free end — not the conservative `V = EI·Y''' − S·Y'`. Multiplying by a test function
//! `δY` and integrating by parts over a segment `[x_{k−1}, x_k]`:
//!
//! ```text
//! ∫ EI Y''δY'' + S_k ∫ Y'δY' − S_k [Y' δY]_{x_{k−1}}^{x_k} + [Q δY − M δY']_{x_{k−1}}^{x_k} = ω² ∫ m̄ Y δY
//! ```
//!
//! The `[Q δY − M δY']` terms telescope (continuity of `Q` and `M`) to the beam ends, where the
//! boundary conditions remove them, and to attachment points, where the jump of `Q` is the
//! spring or inertia force. The `S_k` boundary term does not telescope where `S` jumps: it adds
//! the non-symmetric entries `K[v(x_k), θ(x_k)] −= S_k` and `K[v(x_{k−1}), θ(x_{k−1})] += S_k`
//! (row: deflection, column: rotation) for every segment. With them a free–free beam under any
//! piecewise-constant axial force has `K·1 = 0` and `K·x = 0` exactly: its two rigid-body modes
//! stay at `ω = 0`.
//!
//! That is [`FeAxialModel::Seed`], the default of every [`FeBeam`]. With
//! [`FeBeam::with_axial_model`] a beam takes one of the project's other axial models instead:
//! [`FeAxialModel::Dead`] keeps `V = EI·Y''' − S·Y'` continuous, i.e. writes the weak form with
//! `[V δY − M δY']` (which telescopes): the symmetric geometric stiffness only;
//! [`FeAxialModel::Inertial`] adds the virtual work `T·Θ(0)·δY(0)` of a follower thrust `T`
//! at the start, the one non-symmetric entry `K[v(0), θ(0)] −= T`.
//!
//! Discretisation: Hermite-cubic elements (`v`, `θ` per node), consistent mass
//! `m̄h/420·[156, 22h, 54, −13h; …]`, elastic stiffness `EI/h³·[12, 6h, −12, 6h; …]`,
//! consistent geometric stiffness `S/(30h)·[36, 3h, −36, 3h; …]` (tension stiffens). A node
//! lies on every segment boundary and attachment point ([`Mesh`]). `ω²` converges like `h⁴`.
//!
//! `K φ = ω² M φ` is solved by shift-invert with the negative shift
//! `σ = −100·min EI/(m̄L⁴)`, on the linear algebra of the [`faer`](https://docs.rs/faer)
//! crate: `K − σM` is factorised once by faer's sparse Cholesky factorisation (when `K` is
//! symmetric and `K − σM` positive definite) or its sparse LU, and the operator
//! `(K − σM)⁻¹M` is either formed densely and handed to faer's dense non-symmetric
//! eigensolver ([`Modes::All`]) or projected on a Krylov basis built with full
//! reorthogonalisation in the `M` inner product ([`Modes::Lowest`]): block Lanczos when `K`
//! is symmetric (the [`FeAxialModel::Dead`] model, or no axial force), block Arnoldi when it
//! is not, from a deterministic start block of `k + 1` vectors, so that multiple eigenvalues
//! (the double rigid-body zero, identical boosters) are found whole. Every real eigenvalue
//! is then refined by a two-sided Rayleigh quotient `zᵀKx/zᵀMx` with right and left
//! eigenvectors from inverse iteration (the symmetric case: `z = x`, the Ritz vector after one
//! more application of the operator). `M` must be positive definite (checked by a Cholesky
//! factorisation; a massless segment gives [`FeError::SingularMass`]). Complex or clearly
//! negative `λ = ω²` are returned in [`FeSpectrum::non_real`], not dropped.
//!
//! [`frequencies_with_error`] solves on the mesh and on its halved copy and
//! Richardson-extrapolates `ω²_R = (16 ω²_{h/2} − ω²_h)/15`, with the error estimate
//! `|ω_R − ω_{h/2}|` plus the rounding level.
//!
//! ## Damping: dashpots, loss factors and the damped solve
//!
//! A model may also carry viscous dashpots between two beam points ([`FeDashpot`], with arms
//! like [`FeSpring`]) or to the ground ([`FeGroundDashpot`]), and loss factors `η` on its
//! translational springs ([`FeSpring::loss_factor`], [`FeGroundSpring::loss_factor`]: the
//! hysteretic stiffness `K_s·(1 + iη)`). With `y = φ·e^{iωt}` every mode solves
//!
//! ```text
//! (K + i·K_η + i·ω·C − ω²·M)·φ = 0,
//! ```
//!
//! `K`, `M` the undamped matrices above, `C` assembled like the springs' stiffness with the
//! coefficient `c` in place of `K_s` (the same arms `v + arm·θ`, the same relative DOFs in runs
//! of short elements), `K_η` like the springs' stiffness times their `η`
//! ([`FeSystem::damping`], [`FeSystem::loss_stiffness`]). Roots with `Im ω > 0` decay.
//! [`damped_frequencies`] solves one mesh: the quadratic problem is linearised on the state
//! `[φ; ωφ]` (order `2n`), shift-inverted around `σ = −i·√τ` (the shift scale `τ` of the
//! undamped solver, below the stable half-plane), its eigenvalues computed by faer's dense
//! complex eigensolver, and every kept root refined on the quadratic itself by inverse
//! iteration for its right and left null vectors `x`, `z` and the root nearest of the scalar
//! quadratic `zᴴ(K + iK_η + iωC − ω²M)x = 0`. Each root carries its rounding level
//! `½ε·|z|ᵀ(|K| + |K_η| + |ω||C| + |ω|²|M|)|x| / |zᴴ(iC − 2ωM)x|`. Only roots with
//! `Re ω ≥ 0` are reported (the roots come in pairs `ω`, `−ω̄` without loss factors; with them
//! the roots with `Re ω < 0` are the growing, non-causal ones of hysteretic damping);
//! overdamped roots lie on the imaginary axis and are reported once, with `Re ω = 0` exactly.
//! Rigid-body roots `ω = 0` are counted as zero modes: the dimension of the null space of
//! `K + iK_η` spanned by the roots whose `|ω|²` is within their rounding level. Per root the
//! natural frequency `|ω|` and the damping ratio `ζ = Im ω/|ω|` are given (for a viscous
//! underdamped mode `ω = ω_n(√(1 − ζ²) + iζ)`). [`damped_frequencies_with_error`] solves the
//! mesh and its halved copy (and a third mesh with Timoshenko segments), matches the roots
//! by nearest neighbour and Richardson-extrapolates `ω²` like [`frequencies_with_error`],
//! whose results it reproduces in the undamped limit. The damped solve is dense
//! ([`DAMPED_MAX_DOFS`]).
//!
//! The undamped solvers ([`frequencies`], [`frequencies_with_error`]) ignore dashpots and loss
//! factors: they solve `K φ = ω² M φ` of the same model, as if `C = K_η = 0`
//! ([`FeModel::is_damped`] tells whether a model has any damping).
//!
//! ## Accuracy
//!
//! Double precision limits a Hermite mesh: the lowest eigenvalues are sensitive to rounding of
//! the matrix entries like `ε·EI/(m̄h⁴)/λ` (the condition of the discrete problem grows like
//! `h⁻⁴`). Each mode carries its own rounding level `ε·(|z|ᵀ|K||x| + |λ||z|ᵀ|M||x|)/|zᵀMx|`
//! ([`FeSpectrum::rounding_errors`]), measured to lie 3 to 200 times above the actual rounding
//! noise; it is part of every error estimate. In practice: a uniform beam at 16 to 40 elements
//! gives 8 to 10 digits after extrapolation; very stiff beams under soft springs cost digits,
//! and the error estimates say so. Very short elements (two attachment points, or one and a
//! segment boundary, closer than [`SHORT_ELEMENT`] of the beam length) are assembled in
//! relative DOFs: in physical DOFs the rounding of their `EI/h³` entries is a spurious
//! stiffness that the entrywise estimate does not see (1.7e-5 m apart it gave a mode that does
//! not exist, with an estimate of 2e-4). Zero modes are those whose `|λ|` is below that level.
//!
//! ## Example
//!
//! ```
//! use mstmm_fem::{frequencies_with_error, FeBeam, FeBoundary, FeModel, FeOptions};
//!
//! // A uniform free–free beam: two rigid-body modes, then λL = 4.730041, 7.853205, …
//! // with λ⁴ = m̄ω²L⁴/EI.
//! let (l, ei, m) = (2.0, 3.0e4, 5.0);
//! let mut model = FeModel::new();
//! model.add_beam(FeBeam::uniform("beam", FeBoundary::Free, FeBoundary::Free, l, ei, m, 0.0));
//! let est = frequencies_with_error(&model, &FeOptions::lowest(4, 16))?;
//! assert_eq!(est.zero_modes, 2);
//! let first = est.modes[2];
//! let lambda_l = (m * first.omega.powi(2) * l.powi(4) / ei).powf(0.25);
//! assert!((lambda_l - 4.730041).abs() < 1e-6);
//! assert!(first.error < 1e-6 * first.omega);
//! # Ok::<(), mstmm_fem::FeError>(())
//! ```

mod damped;
mod eigen;
mod element;
mod error;
mod mesh;
mod model;
mod solve;
mod sparse;

pub use damped::{
    damped_frequencies, damped_frequencies_with_error, DampedRootEstimate, FeDampedEstimate, FeDampedOptions,
    FeDampedRoot, FeDampedSpectrum, DAMPED_MAX_DOFS,
};
pub use error::{FeError, Item};
pub use mesh::{assemble, Dof, DofKind, FeSystem, Mesh, MAX_DOFS, SHORT_ELEMENT};
pub use model::{
    FeAxialModel, FeBeam, FeBoundary, FeDashpot, FeGroundDashpot, FeGroundSpring, FeMass, FeModel, FePoint,
    FeRotationalSpring, FeSegment, FeSpring,
};
pub use solve::{frequencies, frequencies_with_error, FeEstimate, FeOptions, FeSpectrum, FrequencyEstimate, Modes};

/// Complex numbers (for complex eigenvalues), re-exported from nalgebra.
pub use nalgebra::Complex;
