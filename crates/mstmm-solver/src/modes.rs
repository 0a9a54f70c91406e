//! Mode shapes: the null vectors of `Ū_all` at a root, every boundary state recovered, the
//! states propagated through the tree, and `Y, Θ, M, Q` sampled along every beam.

use crate::det::balance;
use crate::part::PartSolver;
use mstmm_compiler::Stage;
use mstmm_elements::{BeamSegment, PointElement};
use mstmm_topology::{ComponentKind, Upstream, ValidModel};
use nalgebra::{DVector, Vector4};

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

/// A beam piece with its state at `x0`.
struct PieceState {
    beam: usize,
    x0: f64,
    x1: f64,
    /// States at the piece's ends and sub-piece nodes, ascending in `x`.
    nodes: Vec<(f64, Vector4<f64>)>,
    segments: Vec<BeamSegment>,
}

/// The `count` null vectors of the stacked matrix at `omega` (right singular vectors of the
/// equilibrated matrix, column scaling undone), and the relative residual.
fn null_vectors(solver: &mut PartSolver, omega: f64, count: usize) -> (Vec<DVector<f64>>, f64) {
    solver.design_for(omega);
    let mut a = solver.stacked_matrix(omega);
    let n = a.ncols();
    let col_scale = balance(&mut a);
    let svd = a.clone().svd(false, true);
    let v_t = svd.v_t.expect("requested V");
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]));
    let smax = svd.singular_values.max();
    let mut out = Vec::new();
    let mut residual: f64 = 0.0;

    for &k in order.iter().take(count.max(1)) {
        let y = v_t.row(k).transpose();
        residual = residual.max((&a * &y).norm() / smax.max(1e-300));
        // A = R·S·D⁻¹ with column scales D: the null vector of S is x = D⁻¹·y.
        out.push(DVector::from_iterator(n, (0..n).map(|j| y[j] / col_scale[j])));
    }
    (out, residual)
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
            .map(|v| shape_from(model, solver, omega, v, points, residual).0)
            .collect();
    }
    // A repeated root: a mass-orthonormal basis of its null space. At ω = 0 with two rigid-body
    // modes, the first is the pure translation (no rotation anywhere: the combination with
    // Θ = 0 where the shapes rotate most) and the second, mass-orthogonal to it, the rotation
    // about the centre of mass.
    let first: Vec<(ModeShape, Vec<f64>, f64)> = vectors
        .iter()
        .map(|v| shape_from(model, solver, omega, v, points, residual))
        .collect();
    let mut basis: Vec<(DVector<f64>, Vec<f64>)> = vectors
        .iter()
        .zip(&first)
        .map(|(v, (_, mv, s))| (v * *s, mv.clone()))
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
        .map(|(v, _)| shape_from(model, solver, omega, v, points, residual).0)
        .collect()
}

/// The shape of the null vector `v`, mass-normalised, with its mass vector: the entries
/// `√(w·m̄)·Y` at the quadrature points and `√m·Y`, `√J·Θ` at the lumped masses of the
/// normalised shape, so that the mass inner product of two shapes is the dot product of their
/// mass vectors; and the factor `s` of the normalisation (the shape is that of `s·v`).
fn shape_from(
    model: &ValidModel,
    solver: &mut PartSolver,
    omega: f64,
    v: &DVector<f64>,
    points: usize,
    residual: f64,
) -> (ModeShape, Vec<f64>, f64) {
    let part = solver.compiled.part.clone();
    let n_conn = solver.stacked_connections();
    // The reduced column map (static: no evaluation needed).
    let ev = solver.evaluator();
    // Boundary states: the boundary unknowns follow the connection unknowns.
    let mut bstate: Vec<Vector4<f64>> = Vec::new();
    for (b, bd) in part.boundaries.iter().enumerate() {
        let mut z = Vector4::zeros();
        for e in 0..bd.dim() {
            if let Some((col, f)) = ev.column_of(Stage::Reduced, b, e) {
                z[e] = f * v[n_conn + col];
            }
        }
        bstate.push(z);
    }
    // Output states and piece nodes from the stacked unknowns; the root component's output
    // is the root boundary.
    let n = part.components.len();
    let mut out: Vec<Vector4<f64>> = vec![Vector4::zeros(); n];
    out[0] = bstate[0];
    let mut inner: Vec<Vec<(f64, Vector4<f64>)>> = vec![Vec::new(); n];
    {
        let st = solver.stacked();
        for (c, comp) in part.components.iter().enumerate() {
            if let Some(col) = st.output_column(c) {
                for e in 0..comp.output_dim() {
                    out[c][e] = v[col + e];
                }
            }
            for node in st.piece_nodes(c) {
                inner[c].push((node.x, Vector4::from_fn(|i, _| v[node.column + i])));
            }
        }
    }
    let mut pieces = Vec::new();
    let mut point_states: Vec<(usize, Vector4<f64>)> = Vec::new();
    for (c, comp) in part.components.iter().enumerate() {
        let input = |k: usize| match comp.inputs[k] {
            Upstream::Component(i) => out[i],
            Upstream::Boundary(b) => bstate[b],
        };
        match &comp.kind {
            ComponentKind::Piece {
                beam,
                x0,
                x1,
                segments,
                direction,
            } => {
                let (z0, z1) = if *direction == mstmm_elements::Direction::Along {
                    (input(0), out[c])
                } else {
                    (out[c], input(0))
                };
                let mut nodes = vec![(*x0, z0), (*x1, z1)];
                nodes.extend(inner[c].iter().copied());
                nodes.sort_by(|a, b| a.0.total_cmp(&b.0));
                pieces.push(PieceState {
                    beam: *beam,
                    x0: *x0,
                    x1: *x1,
                    nodes,
                    segments: segments.clone(),
                });
            }
            ComponentKind::Point { item, .. } => point_states.push((*item, input(0))),
            _ => {}
        }
    }
    // Sample every beam and integrate the generalised mass.
    let w2 = omega * omega;
    let mut beams: Vec<BeamShape> = model
        .beams
        .iter()
        .map(|b| BeamShape {
            beam: b.name.clone(),
            x: vec![],
            y: vec![],
            theta: vec![],
            m: vec![],
            q: vec![],
        })
        .collect();
    pieces.sort_by(|a, b| (a.beam, a.x0).partial_cmp(&(b.beam, b.x0)).expect("finite"));
    let mut modal_mass = 0.0;
    let mut mass_vector = Vec::new();
    for p in &pieces {
        let len = model.beams[p.beam].length;
        let n_pts = ((points as f64 * (p.x1 - p.x0) / len).ceil() as usize).max(2);
        // Every point is reached from the nearest node (piece end or sub-piece node), with the
        // matrix of the segment that holds the interval.
        let mut seg_ends = Vec::new();
        let mut xe = p.x0;
        for s in &p.segments {
            xe += s.length();
            seg_ends.push(xe);
        }
        let state_at = |x: f64| -> Vector4<f64> {
            let i = p.nodes.partition_point(|nd| nd.0 < x).min(p.nodes.len() - 1);
            let (a, b) = if i == 0 {
                (0, 1.min(p.nodes.len() - 1))
            } else {
                (i - 1, i)
            };
            let near = if (x - p.nodes[a].0).abs() <= (p.nodes[b].0 - x).abs() {
                a
            } else {
                b
            };
            transfer_along(&p.segments, p.x0, p.nodes[near].0, x, w2, p.nodes[near].1)
        };
        for i in 0..n_pts {
            let x = p.x0 + (p.x1 - p.x0) * i as f64 / (n_pts - 1) as f64;
            let z = state_at(x);
            let bs = &mut beams[p.beam];
            bs.x.push(x);
            bs.y.push(z[0]);
            bs.theta.push(z[1]);
            bs.m.push(z[2]);
            bs.q.push(z[3]);
        }
        // Generalised mass by Gauss–Legendre on sub-intervals of each segment.
        for (k, s) in p.segments.iter().enumerate() {
            let kk = (s.mass_per_length() * w2 / s.ei()).sqrt().sqrt();
            let chunks = ((kk * s.length()).ceil() as usize + 1).clamp(1, 10_000);
            let h = s.length() / chunks as f64;
            let start = seg_ends[k] - s.length();
            for c in 0..chunks {
                for (t, wt) in GAUSS5 {
                    let z = state_at(start + (c as f64 + t) * h);
                    modal_mass += wt * h * s.mass_per_length() * z[0] * z[0];
                    mass_vector.push((wt * h * s.mass_per_length()).sqrt() * z[0]);
                }
            }
        }
    }
    for (item, z) in &point_states {
        if let PointElement::LumpedMass { mass, rotary_inertia } = model.points[*item].element {
            modal_mass += mass * z[0] * z[0] + rotary_inertia * z[1] * z[1];
            mass_vector.push(mass.sqrt() * z[0]);
            mass_vector.push(rotary_inertia.sqrt() * z[1]);
        }
    }
    // Normalise: unit generalised mass, largest |Y| positive.
    let mut peak = 0.0_f64;
    for b in &beams {
        for &y in &b.y {
            if y.abs() > peak.abs() {
                peak = y;
            }
        }
    }
    let scale = if modal_mass > 0.0 { 1.0 / modal_mass.sqrt() } else { 1.0 } * if peak < 0.0 { -1.0 } else { 1.0 };
    for b in beams.iter_mut() {
        for v in
            b.y.iter_mut()
                .chain(b.theta.iter_mut())
                .chain(b.m.iter_mut())
                .chain(b.q.iter_mut())
        {
            *v *= scale;
        }
        if b.x.is_empty() {
            // A beam of another part: at rest.
            let len = model
                .beams
                .iter()
                .find(|m| m.name == b.beam)
                .map(|m| m.length)
                .unwrap_or(0.0);
            b.x = vec![0.0, len];
            b.y = vec![0.0; 2];
            b.theta = vec![0.0; 2];
            b.m = vec![0.0; 2];
            b.q = vec![0.0; 2];
        }
    }
    mass_vector.iter_mut().for_each(|m| *m *= scale);
    (
        ModeShape {
            omega,
            beams,
            residual,
            modal_mass,
        },
        mass_vector,
        scale,
    )
}

/// Transfers the state `z` at `from` to `to` (either way) across the segments of a piece that
/// starts at `x0`.
fn transfer_along(segments: &[BeamSegment], x0: f64, from: f64, to: f64, w2: f64, z: Vector4<f64>) -> Vector4<f64> {
    let mut z = z;
    let mut start = x0;
    let (lo, hi) = (from.min(to), from.max(to));
    let mut pieces = Vec::new();
    for s in segments {
        let end = start + s.length();
        let (a, b) = (start.max(lo), end.min(hi));
        if b > a {
            pieces.push((s, b - a));
        }
        start = end;
    }
    if to >= from {
        for (s, l) in pieces {
            z = s.transfer_over(l, w2) * z;
        }
    } else {
        for (s, l) in pieces.into_iter().rev() {
            z = s.transfer_over(-l, w2) * z;
        }
    }
    z
}

/// 5-point Gauss–Legendre rule on `[0, 1]`.
#[allow(clippy::excessive_precision)]
const GAUSS5: [(f64, f64); 5] = [
    (0.046_910_077_030_668_0, 0.118_463_442_528_094_5),
    (0.230_765_344_947_158_5, 0.239_314_335_249_683_2),
    (0.5, 0.284_444_444_444_444_4),
    (0.769_234_655_052_841_5, 0.239_314_335_249_683_2),
    (0.953_089_922_969_332_0, 0.118_463_442_528_094_5),
];
