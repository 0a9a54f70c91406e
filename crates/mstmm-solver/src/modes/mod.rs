//! Mode shapes: the null vectors of `Ū_all` at a root, every boundary state recovered, the
//! states propagated through the tree, and `Y, Θ, M, Q` sampled along every beam.

//!
//! By responsibility: the null vectors (`null`), the Rayleigh–Ritz shapes of a cluster
//! (`cluster`), the shape of one null vector, sampled, and its weak-form products (`shape`);
//! which path a root takes is [`root_shapes`] here.

mod cluster;
mod null;
mod shape;

pub(crate) use shape::{transfer_along, GAUSS5};

use crate::det::{balance, balanced_residual};
use crate::part::PartSolver;
use cluster::cluster_shapes;
use mstmm_compiler::Stage;
use mstmm_elements::{BeamSegment, PointElement};
use mstmm_topology::{ComponentKind, Upstream, ValidModel};
use nalgebra::{DMatrix, DVector, Vector4};
use null::{isolated_null_vector, null_vectors, INVERSE_ITERATION_RESIDUAL};
use shape::{shape_from, Forms};

/// `Y, Θ, M, Q` sampled along one beam.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BeamShape {
    /// Beam name.
    pub beam: String,
    /// Positions from the beam's start, m (a point where `M` or `Q` jumps appears twice).
    pub x: Vec<f64>,
    /// Displacement.
    pub y: Vec<f64>,
    /// Rotation.
    pub theta: Vec<f64>,
    /// Bending moment.
    pub m: Vec<f64>,
    /// Shear force.
    pub q: Vec<f64>,
}

/// A mode shape of the whole model.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ModeShape {
    /// Angular frequency, rad/s.
    pub omega: f64,
    /// Every beam of the model (beams of other parts are at rest).
    pub beams: Vec<BeamShape>,
    /// Relative residual `‖Ū v‖ / (‖Ū‖·‖v‖)` of the null vector (equilibrated matrix).
    pub residual: f64,
    /// The generalised mass `Σ∫ m̄ Y² dx + Σ (m Y² + J Θ²)` before normalisation.
    pub modal_mass: f64,
}

impl ModeShape {
    /// The same shape scaled so that its largest displacement `|Y|` is 1 (its sign kept),
    /// instead of the default unit generalised mass; its generalised mass is then `1/Y_peak²`, with
    /// `Y_peak` the largest displacement of the mass-normalised shape.
    pub fn normalised_to_peak(&self) -> ModeShape {
        let peak = self
            .beams
            .iter()
            .flat_map(|b| &b.y)
            .fold(0.0_f64, |a, &y| if y.abs() > a.abs() { y } else { a });
        // The magnitude only: the sign is the shape's own (the sign rule of `Solver::mode_shape`;
        // with two tied peaks the one found first here is decided by rounding).
        let k = if peak != 0.0 { 1.0 / peak.abs() } else { 1.0 };
        let mut out = self.clone();
        for b in out.beams.iter_mut() {
            for v in
                b.y.iter_mut()
                    .chain(b.theta.iter_mut())
                    .chain(b.m.iter_mut())
                    .chain(b.q.iter_mut())
            {
                *v *= k;
            }
        }
        out
    }
}

/// Relative gap in `λ = ω²` below which neighbouring roots form a cluster whose shapes are
/// computed together ([`cluster_shapes`]). A null vector of `T` at a root `g` (relative) away
/// from the next carries about `u·κ/g` of that root's shape (`u` the unit roundoff, `κ` how much
/// the rounding of `T` exceeds `u·‖T‖`; measured `κ ≈ 2·10³` on the booster clusters of
/// `mstmm-fuzz/tests/clusters.rs`, whose members at `g = 10⁻³` had mass cross-products of
/// `3.5·10⁻¹⁰`), so below `g = 10⁻²` the shapes computed one by one can be `10⁻¹¹` from
/// mass-orthogonal; above it they are as good as the cluster's (which costs a null vector of
/// every member per cluster).
pub(crate) const RITZ_GAP: f64 = 1e-2;

/// The shapes of the root at `omega` of `solver`'s part (as many as `multiplicity`): a simple
/// root with no other root within [`RITZ_GAP`] by inverse iteration
/// ([`isolated_null_vector`]); otherwise those of its chain of close roots
/// ([`chain_shapes`]), a repeated root (the rigid pair) a chain of its own. The last chain's
/// shapes are kept, so that asking for every member costs one computation.
pub(crate) fn root_shapes(
    model: &ValidModel,
    solver: &mut PartSolver,
    omega: f64,
    multiplicity: usize,
    points: usize,
) -> Vec<ModeShape> {
    // The shapes' own layout: sub-pieces of the compiler's growth, not the search's.
    solver.for_shapes();
    let mut group = cluster_of(solver, omega);
    if group.len() == 1 && multiplicity == 1 {
        if let Some((v, residual)) = isolated_null_vector(solver, omega) {
            if residual <= INVERSE_ITERATION_RESIDUAL {
                return vec![shape_from(model, solver, omega, omega, &v, points, residual).0];
            }
        }
    }
    if group.is_empty() {
        // Not a positive root of the last solve (the rigid pair at ω = 0).
        group = vec![(omega, multiplicity)];
    }
    let key: Vec<f64> = group.iter().map(|g| g.0).collect();
    let k = key.iter().position(|&w| w == omega).expect("the chain holds its root");
    if let Some((kk, pts, shapes)) = &solver.cluster_shapes {
        if *kk == key && *pts == points {
            return shapes[k].clone();
        }
    }
    let all = if omega == 0.0 {
        // The rigid-body modes: on the stacked layout of the lowest frequencies (one sub-piece
        // per segment), whose dense SVD costs a fraction of the search's layout's.
        solver.with_stacked_design(0.0, |s| chain_shapes(model, s, &group, points))
    } else {
        chain_shapes(model, solver, &group, points)
    };
    let out = all[k].clone();
    solver.cluster_shapes = Some((key, points, all));
    out
}

/// The shapes of every root of a chain `group` (ascending `(ω, multiplicity)`), per root as
/// many as its multiplicity: by Rayleigh–Ritz over the whole chain ([`cluster_shapes`]); where
/// that fails, the chain is split at its widest relative gap in `λ` and each part solved the
/// same way (a member whose null vector or forms are less accurate, such as a core mode
/// chained to a booster cluster by `RITZ_GAP`, then leaves the others their Ritz shapes); a
/// part of one root, or a failed pair, from the null vectors one root at a time
/// ([`mode_shapes`]).
fn chain_shapes(
    model: &ValidModel,
    solver: &mut PartSolver,
    group: &[(f64, usize)],
    points: usize,
) -> Vec<Vec<ModeShape>> {
    if group.len() >= 2 {
        if let Some(all) = cluster_shapes(model, solver, group, points) {
            return all;
        }
    }
    if group.len() > 2 {
        let gap = |i: usize| {
            let (a, b) = (group[i - 1].0, group[i].0);
            (b * b - a * a) / (b * b)
        };
        let cut = (1..group.len()).max_by(|&i, &j| gap(i).total_cmp(&gap(j))).unwrap_or(1);
        let mut all = chain_shapes(model, solver, &group[..cut], points);
        all.extend(chain_shapes(model, solver, &group[cut..], points));
        return all;
    }
    group
        .iter()
        .map(|&(w, m)| mode_shapes(model, solver, w, m, points))
        .collect()
}

/// The stable roots `(ω, multiplicity)` of the last solve that are chained to the root at
/// `omega` by relative gaps in `λ` below [`RITZ_GAP`], ascending (empty if `omega` is not a
/// positive root of it).
fn cluster_of(solver: &PartSolver, omega: f64) -> Vec<(f64, usize)> {
    let mut roots: Vec<(f64, usize)> = solver
        .roots
        .iter()
        .filter(|r| r.is_stable() && !r.rigid_body && r.omega > 0.0)
        .map(|r| (r.omega, r.multiplicity))
        .collect();
    roots.sort_by(|a, b| a.0.total_cmp(&b.0));
    let Some(k) = roots.iter().position(|r| r.0 == omega) else {
        return Vec::new();
    };
    let close = |a: f64, b: f64| (b * b - a * a) < RITZ_GAP * b * b;
    let (mut lo, mut hi) = (k, k);
    while lo > 0 && close(roots[lo - 1].0, roots[lo].0) {
        lo -= 1;
    }
    while hi + 1 < roots.len() && close(roots[hi].0, roots[hi + 1].0) {
        hi += 1;
    }
    roots[lo..=hi].to_vec()
}

/// Mode shapes of `solver`'s part at `omega` (as many as `multiplicity`), sampled with about
/// `points` points per beam, mass-normalised.
pub(crate) fn mode_shapes(
    model: &ValidModel,
    solver: &mut PartSolver,
    omega: f64,
    multiplicity: usize,
    points: usize,
) -> Vec<ModeShape> {
    let (vectors, residual) = null_vectors(solver, omega, multiplicity);
    if vectors.len() < 2 {
        return vectors
            .iter()
            .map(|v| shape_from(model, solver, omega, omega, v, points, residual).0)
            .collect();
    }
    // A repeated root: a mass-orthonormal basis of its null space. At ω = 0 with two rigid-body
    // modes, the first is the pure translation (no rotation anywhere: the combination with
    // Θ = 0 where the shapes rotate most) and the second, mass-orthogonal to it, the rotation
    // about the centre of mass.
    let first: Vec<(ModeShape, Forms, f64)> = vectors
        .iter()
        .map(|v| shape_from(model, solver, omega, omega, v, points, residual))
        .collect();
    let mut basis: Vec<(DVector<f64>, Vec<f64>)> = vectors
        .iter()
        .zip(&first)
        .map(|(v, (_, f, s))| (v * *s, f.mass.clone()))
        .collect();
    if omega == 0.0 && basis.len() == 2 {
        let theta = |sh: &ModeShape| {
            sh.beams
                .iter()
                .flat_map(|b| b.theta.iter().copied())
                .collect::<Vec<f64>>()
        };
        let (t0, t1) = (theta(&first[0].0), theta(&first[1].0));
        let k = (0..t0.len())
            .max_by(|&i, &j| (t0[i].hypot(t1[i])).total_cmp(&t0[j].hypot(t1[j])))
            .unwrap_or(0);
        let (a, b) = (t1.get(k).copied().unwrap_or(0.0), -t0.get(k).copied().unwrap_or(0.0));
        if a != 0.0 || b != 0.0 {
            let combine = |x: &(DVector<f64>, Vec<f64>), y: &(DVector<f64>, Vec<f64>), p: f64, q: f64| {
                (
                    &x.0 * p + &y.0 * q,
                    x.1.iter().zip(&y.1).map(|(u, w)| p * u + q * w).collect::<Vec<f64>>(),
                )
            };
            let translation = combine(&basis[0], &basis[1], a, b);
            let other = if a.abs() >= b.abs() {
                basis[1].clone()
            } else {
                basis[0].clone()
            };
            basis = vec![translation, other];
        }
    }
    // Modified Gram–Schmidt in the mass inner product.
    let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(u, w)| u * w).sum::<f64>();
    let mut ortho: Vec<(DVector<f64>, Vec<f64>)> = Vec::new();
    for (mut v, mut mv) in basis {
        for (u, mu) in &ortho {
            let c = dot(&mv, mu);
            v -= u * c;
            mv.iter_mut().zip(mu).for_each(|(x, y)| *x -= c * y);
        }
        let n = dot(&mv, &mv).sqrt();
        if n > 0.0 {
            v /= n;
            mv.iter_mut().for_each(|x| *x /= n);
        }
        ortho.push((v, mv));
    }
    ortho
        .iter()
        .map(|(v, _)| shape_from(model, solver, omega, omega, v, points, residual).0)
        .collect()
}
