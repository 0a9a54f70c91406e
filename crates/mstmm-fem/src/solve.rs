//! Natural frequencies, with and without a Richardson error estimate.

use nalgebra::Complex;

use crate::eigen::{self, RawEigen};
use crate::error::FeError;
use crate::mesh::{assemble_refined, FeSystem, Mesh};
use crate::model::FeModel;

/// Which eigenvalues to compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Modes {
    /// Every eigenvalue of the discrete problem (dense `O(n³)`: small meshes only; the
    /// highest modes of a mesh are far from converged anyway).
    All,
    /// The `k` eigenvalues `λ = ω²` nearest a negative shift `σ`, i.e. the lowest modes
    /// (rigid-body modes included; real non-negative `λ` come in ascending order whatever
    /// `σ`). Shift-invert Lanczos (symmetric `K`) or Arnoldi, `O(n·m)` per Krylov step with
    /// a basis of `m` vectors.
    Lowest(usize),
}

/// Solver options: the mesh and how many modes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeOptions {
    /// The mesh (for [`frequencies_with_error`]: the coarse one of the pair).
    pub mesh: Mesh,
    /// Which eigenvalues.
    pub modes: Modes,
}

impl Default for FeOptions {
    /// Eight elements per piece, the lowest 12 modes.
    fn default() -> Self {
        FeOptions {
            mesh: Mesh::PerPiece(8),
            modes: Modes::Lowest(12),
        }
    }
}

impl FeOptions {
    /// `PerPiece(n)` elements, the lowest `k` modes.
    pub fn lowest(k: usize, elements_per_piece: usize) -> Self {
        FeOptions {
            mesh: Mesh::PerPiece(elements_per_piece),
            modes: Modes::Lowest(k),
        }
    }
}

/// The natural frequencies of one mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct FeSpectrum {
    /// Natural angular frequencies `ω` (rad/s) of the modes with real non-negative `λ = ω²`,
    /// ascending; rigid-body (zero) modes are reported as exactly `0.0`.
    pub omegas: Vec<f64>,
    /// For each entry of `omegas`, an estimate of its floating-point error in `ω`: the mode's
    /// rounding level `δλ` (see `lambda_rounding`) plus the iteration's convergence error,
    /// as `δλ/(ω + √δλ)` (`√δλ` for a zero mode). Not the discretisation error; see
    /// [`frequencies_with_error`] for that.
    pub rounding_errors: Vec<f64>,
    /// How many entries of `omegas` are zero modes (`|λ|` within the rounding level).
    pub zero_modes: usize,
    /// The computed `λ` of the zero modes before they were rounded to zero (diagnostics:
    /// how close to zero the rigid-body modes come out).
    pub zero_mode_lambdas: Vec<Complex<f64>>,
    /// Eigenvalues `λ = ω²` that are complex (flutter) or clearly negative (divergence),
    /// ascending by modulus. They are reported here rather than dropped.
    pub non_real: Vec<Complex<f64>>,
    /// [`Modes::All`] only: eigenvalues at the top of the spectrum that the shift-invert
    /// solution cannot resolve (`|μ| = 1/|λ − σ|` within a hundred times its rounding error,
    /// which happens with very short elements); they are omitted from the lists above.
    pub unresolved: usize,
    /// Free degrees of freedom of the mesh.
    pub dofs: usize,
    /// Beam elements of the mesh.
    pub elements: usize,
    /// `0.1·ε·λ_max` of the discrete problem: a global (pessimistic) rounding level, used for
    /// the complex eigenvalues, which are not refined. Every real mode has its own level,
    /// from its right and left eigenvectors `x`, `z`:
    /// `0.5·ε·(|z|ᵀ|K||x| + |λ|·|z|ᵀ|M||x|)/|zᵀMx|`, half the sensitivity of `λ` to a
    /// relative perturbation `ε` of every matrix entry, which is what double precision limits
    /// a Hermite mesh to (the measured noise stayed below it). A mode is a zero mode when `|λ|`
    /// is below its level plus the iteration's error.
    pub lambda_rounding: f64,
}

/// One mode of [`frequencies_with_error`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrequencyEstimate {
    /// Richardson-extrapolated `ω` (rad/s): `ω² = (16 ω²_{h/2} − ω²_h)/15`.
    pub omega: f64,
    /// Error estimate of `omega`: `|ω_R − ω_{h/2}|` plus the rounding level.
    pub error: f64,
    /// `ω` on the coarse mesh `h`.
    pub coarse: f64,
    /// `ω` on the fine mesh `h/2`.
    pub fine: f64,
}

/// Result of [`frequencies_with_error`].
#[derive(Debug, Clone, PartialEq)]
pub struct FeEstimate {
    /// Modes with real non-negative `λ`, ascending by `omega`; zero modes first.
    pub modes: Vec<FrequencyEstimate>,
    /// How many of `modes` are zero (rigid-body) modes.
    pub zero_modes: usize,
    /// Complex or negative `λ` of the fine mesh (not extrapolated).
    pub non_real: Vec<Complex<f64>>,
    /// The coarse-mesh solution.
    pub coarse: FeSpectrum,
    /// The fine-mesh solution.
    pub fine: FeSpectrum,
}

impl FeEstimate {
    /// The extrapolated frequencies, ascending.
    pub fn omegas(&self) -> Vec<f64> {
        self.modes.iter().map(|m| m.omega).collect()
    }
}

/// The shift is `σ = −τ` with `τ = 100·min EI/(m̄ L⁴)` over the beams (mass per length
/// averaged over the beam, lumped masses included): of the order of the first flexible
/// eigenvalue of a free–free beam (`500·EI/(m̄L⁴)`). It is mesh-independent, so both meshes of
/// a Richardson pair use the same shift and select the same modes.
///
/// A shift much closer to the rigid-body eigenvalue `λ = 0` than the flexible ones makes the
/// factorisation errors along the rigid-body directions huge (`∝ ‖K‖/τ`); with a non-symmetric
/// `K` (axial forces on free ends) the flexible and rigid-body eigenvectors are not
/// `M`-orthogonal and part of that error leaks into the flexible eigenvalues. With
/// `τ = min EI/(m̄L⁴)` a free–free beam under compression showed a relative noise of 3e-8 in
/// `ω` at 64 elements; with `100×` that it is back to the 1e-11 of the symmetric case.
pub(crate) fn shift_scale(model: &FeModel) -> f64 {
    let mut tau = f64::INFINITY;
    for (b, beam) in model.beams.iter().enumerate() {
        let len = beam.length();
        let ei_min = beam.segments.iter().map(|s| s.ei).fold(f64::INFINITY, f64::min);
        let mut mass: f64 = beam.segments.iter().map(|s| s.mass_per_length * s.length).sum();
        mass += model
            .masses
            .iter()
            .filter(|m| m.at.beam == b)
            .map(|m| m.mass)
            .sum::<f64>();
        if mass > 0.0 && len > 0.0 {
            tau = tau.min(ei_min / (mass / len * len.powi(4)));
        }
    }
    if tau.is_finite() && tau > 0.0 {
        100.0 * tau
    } else {
        1.0
    }
}

/// Whether a segment of `model` has a finite shear stiffness or a rotary inertia (Timoshenko
/// elements, which converge like `h²`).
pub(crate) fn uses_timoshenko(model: &FeModel) -> bool {
    model
        .beams
        .iter()
        .flat_map(|b| &b.segments)
        .any(|s| s.shear_stiffness != f64::INFINITY || s.rotary_inertia != 0.0)
}

fn solve_system(model: &FeModel, sys: &FeSystem, modes: Modes) -> Result<FeSpectrum, FeError> {
    let n = sys.len();
    let wanted = match modes {
        Modes::All => None,
        Modes::Lowest(0) => return Err(FeError::NoModesRequested),
        Modes::Lowest(k) => Some(k.min(n)),
    };
    let raw = eigen::solve(sys, wanted, shift_scale(model)).map_err(|e| match e {
        FeError::SingularMass { beam, x, dof, .. } => FeError::SingularMass {
            beam,
            name: model.beams[beam].name.clone(),
            x,
            dof,
        },
        other => other,
    })?;
    Ok(classify(&raw.eigen, 0.1 * f64::EPSILON * raw.lambda_max, sys))
}

fn classify(eigen: &[RawEigen], floor: f64, sys: &FeSystem) -> FeSpectrum {
    let mut real: Vec<(f64, f64)> = Vec::new();
    let mut zero = 0;
    let mut zero_lambdas = Vec::new();
    let mut non_real = Vec::new();
    let mut unresolved = 0;
    for e in eigen {
        if !e.lambda.re.is_finite() {
            unresolved += 1;
            continue;
        }
        let d = e.rounding + e.error + 4.0 * f64::EPSILON * e.lambda.norm();
        if e.lambda.norm() <= d {
            zero += 1;
            zero_lambdas.push(e.lambda);
            real.push((0.0, d.sqrt()));
        } else if e.lambda.im.abs() <= d && e.lambda.re > 0.0 {
            let w = e.lambda.re.sqrt();
            real.push((w, d / (w + d.sqrt())));
        } else {
            non_real.push(e.lambda);
        }
    }
    real.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal));
    non_real.sort_by(|a, b| a.norm().partial_cmp(&b.norm()).unwrap_or(std::cmp::Ordering::Equal));
    FeSpectrum {
        omegas: real.iter().map(|r| r.0).collect(),
        rounding_errors: real.iter().map(|r| r.1).collect(),
        zero_modes: zero,
        zero_mode_lambdas: zero_lambdas,
        non_real,
        unresolved,
        dofs: sys.len(),
        elements: sys.elements(),
        lambda_rounding: floor,
    }
}

/// Natural frequencies of `model` on the mesh `options.mesh`.
///
/// Dashpots and spring loss factors are ignored (`C = K_η = 0`): see
/// [`damped_frequencies`](crate::damped_frequencies) for the damped problem.
///
/// ```
/// use mstmm_fem::{frequencies, FeBeam, FeBoundary, FeModel, FeOptions};
///
/// // Pinned–pinned beam: ω₁ = (π/L)²·√(EI/m̄).
/// let mut model = FeModel::new();
/// model.add_beam(FeBeam::uniform("b", FeBoundary::Pinned, FeBoundary::Pinned, 2.0, 1.0e4, 10.0, 0.0));
/// let s = frequencies(&model, &FeOptions::lowest(3, 16))?;
/// let exact = (std::f64::consts::PI / 2.0).powi(2) * (1.0e4f64 / 10.0).sqrt();
/// assert!((s.omegas[0] / exact - 1.0).abs() < 2e-6); // h⁴ discretisation error
/// # Ok::<(), mstmm_fem::FeError>(())
/// ```
pub fn frequencies(model: &FeModel, options: &FeOptions) -> Result<FeSpectrum, FeError> {
    let sys = assemble_refined(model, options.mesh, 1)?;
    solve_system(model, &sys, options.modes)
}

/// Frequencies on the mesh `h = options.mesh` and on the mesh with every element halved
/// (dashpots and loss factors ignored, as by [`frequencies`]),
/// Richardson-extrapolated assuming `ω²` converges like `h⁴`:
/// `ω²_R = (16 ω²_{h/2} − ω²_h)/15`; the error estimate of each mode is
/// `|ω_R − ω_{h/2}|` plus the rounding level of the fine mesh.
///
/// Modes are paired by rank after sorting. Both meshes must agree on the number of zero
/// modes and of complex/negative eigenvalues, else [`FeError::InconsistentMeshes`]. With
/// [`Modes::Lowest`]`(k)` a few extra modes are computed on both meshes so that a near-tie
/// at the cut cannot pair different modes, and the `k` lowest pairs are returned.
pub fn frequencies_with_error(model: &FeModel, options: &FeOptions) -> Result<FeEstimate, FeError> {
    if options.modes == Modes::Lowest(0) {
        return Err(FeError::NoModesRequested);
    }
    let coarse_sys = assemble_refined(model, options.mesh, 1)?;
    let fine_sys = assemble_refined(model, options.mesh, 2)?;
    let (modes, keep) = match options.modes {
        Modes::All => (Modes::All, usize::MAX),
        Modes::Lowest(k) => (Modes::Lowest(k + 4), k),
    };
    let coarse = solve_system(model, &coarse_sys, modes)?;
    let fine = solve_system(model, &fine_sys, modes)?;
    // Timoshenko elements converge like h² (their shear strain is constant per element): a
    // third mesh, the fine one halved, and Richardson in two levels (h², then h⁴) with the
    // error of the last level.
    let finest = if uses_timoshenko(model) {
        let sys = assemble_refined(model, options.mesh, 4)?;
        let finest = solve_system(model, &sys, modes)?;
        if finest.zero_modes != fine.zero_modes {
            return Err(FeError::InconsistentMeshes {
                coarse_zero: fine.zero_modes,
                fine_zero: finest.zero_modes,
                coarse_other: fine.non_real.len(),
                fine_other: finest.non_real.len(),
            });
        }
        Some(finest)
    } else {
        None
    };
    if coarse.zero_modes != fine.zero_modes || (keep == usize::MAX && coarse.non_real.len() != fine.non_real.len()) {
        return Err(FeError::InconsistentMeshes {
            coarse_zero: coarse.zero_modes,
            fine_zero: fine.zero_modes,
            coarse_other: coarse.non_real.len(),
            fine_other: fine.non_real.len(),
        });
    }
    let mut npair = coarse.omegas.len().min(fine.omegas.len());
    if let Some(f) = &finest {
        npair = npair.min(f.omegas.len());
    }
    let mut out = Vec::with_capacity(npair);
    for i in 0..npair {
        let (wc, wf) = (coarse.omegas[i], fine.omegas[i]);
        let (omega, error) = if i < fine.zero_modes {
            (0.0, fine.rounding_errors[i].max(coarse.rounding_errors[i]))
        } else if let Some(finest) = &finest {
            let wff = finest.omegas[i];
            let r1 = (4.0 * wf * wf - wc * wc) / 3.0;
            let r2 = (4.0 * wff * wff - wf * wf) / 3.0;
            let wr = ((16.0 * r2 - r1) / 15.0).max(0.0).sqrt();
            // The error: the change of the first level between the two mesh pairs, which
            // estimates that level's h⁴ error and so bounds the second level's also where the
            // coarse mesh is not yet asymptotic (a random model with bodies and Timoshenko
            // segments had the second level off by 9× the second level's own change at 12
            // elements a piece).
            let (w1, w2) = (r1.max(0.0).sqrt(), r2.max(0.0).sqrt());
            (
                wr,
                (w1 - w2).abs() + finest.rounding_errors[i] + 4.0 * f64::EPSILON * wr,
            )
        } else {
            let l2 = (16.0 * wf * wf - wc * wc) / 15.0;
            let wr = l2.max(0.0).sqrt();
            (wr, (wr - wf).abs() + fine.rounding_errors[i] + 4.0 * f64::EPSILON * wr)
        };
        out.push(FrequencyEstimate {
            omega,
            error,
            coarse: wc,
            fine: wf,
        });
    }
    // Keep the k lowest; the non-real list is cut to those below the last kept mode.
    let mut non_real = fine.non_real.clone();
    if keep != usize::MAX {
        let total = keep;
        let lowest_real = out.len();
        let mut taken_real = 0;
        let mut taken_other = 0;
        // Merge by |λ| (ω² for real modes).
        while taken_real + taken_other < total && (taken_real < lowest_real || taken_other < non_real.len()) {
            let r = out.get(taken_real).map(|m| m.omega * m.omega);
            let o = non_real.get(taken_other).map(|z| z.norm());
            match (r, o) {
                (Some(r), Some(o)) if o < r => taken_other += 1,
                (Some(_), _) => taken_real += 1,
                (None, Some(_)) => taken_other += 1,
                (None, None) => break,
            }
        }
        out.truncate(taken_real);
        non_real.truncate(taken_other);
    }
    let zero_modes = fine.zero_modes.min(out.len());
    Ok(FeEstimate {
        modes: out,
        zero_modes,
        non_real,
        coarse,
        fine,
    })
}
