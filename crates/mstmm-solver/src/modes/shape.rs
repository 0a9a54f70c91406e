//! One shape from one null vector: the boundary states, the states propagated through the
//! tree, `Y, Θ, M, Q` sampled along every beam, and the weak form's mass and stiffness
//! products of the shape.

use super::*;

/// A beam piece with its state at `x0`.
pub(super) struct PieceState {
    beam: usize,
    x0: f64,
    x1: f64,
    /// States at the piece's ends and sub-piece nodes, ascending in `x`.
    nodes: Vec<(f64, Vector4<f64>)>,
    segments: Vec<BeamSegment>,
    /// The thrust `T` of a follower force at `x0` (inertial axial model), if any.
    follower: Option<f64>,
}

/// The quadrature entries of one shape for the bilinear forms of the weak form
/// (docs/theory.md §9.8): `m(u, v) = mass_u · mass_v` and
/// `k(u, v) = Σ_q w_q·stiff_u[q]·stiff_v[q] + Σ_p f_p·Θ_u(x_p)·Y_v(x_p)` (`u` the trial shape,
/// `v` the test shape), so that `k(Y, v) = λ·m(Y, v)` for every test shape `v` when `Y` is an
/// eigenfunction at `λ`. The weights are those of the quadrature, the same for every shape
/// computed with the same quadrature frequency.
#[derive(Debug, Clone)]
pub(super) struct Forms {
    /// `√(w·m̄)·Y` at the Gauss points, `√m·Y` and `√J·Θ` at the lumped masses.
    pub(super) mass: Vec<f64>,
    /// `M` at the Gauss points (weight `w/EI`), `Θ` there (weight `w·S`), `Y` at the ground
    /// springs (weight `K`), `Θ` at the rotational ground springs (weight `k`), `Y_a − Y_b` of
    /// the springs between beams (weight `K`).
    pub(super) stiff: Vec<f64>,
    /// The weights of `stiff` (signed: `S < 0` in compression).
    pub(super) stiff_w: Vec<f64>,
    /// `Θ` at the ends of every segment.
    pub(super) end_theta: Vec<f64>,
    /// `Y` at the ends of every segment.
    pub(super) end_y: Vec<f64>,
    /// The weights of the end terms: `+S` at a segment's start, `−S` at its end.
    pub(super) end_w: Vec<f64>,
}

impl Forms {
    /// `m(u, v)`.
    pub(super) fn mass_product(&self, other: &Forms) -> f64 {
        self.mass.iter().zip(&other.mass).map(|(a, b)| a * b).sum()
    }

    /// `k(u, v)` with `self = u` (trial), `test = v`: the symmetric part
    /// `Σ∫(EI·Y_u''·Y_v'' + S·Y_u'·Y_v') + springs`, and the segment-end terms
    /// `−Σ_seg [S·Θ_u·Y_v]` from integrating `−S·Y''·v` by parts on each segment, which sum to
    /// the follower terms `ΔS·Θ_u·Y_v` where `S` jumps and `∓S·Θ_u·Y_v` at free beam ends
    /// (zero where `Y` or `Θ` is held).
    pub(super) fn stiffness_product(&self, test: &Forms) -> f64 {
        let sym: f64 = self
            .stiff_w
            .iter()
            .zip(self.stiff.iter().zip(&test.stiff))
            .map(|(w, (a, b))| w * a * b)
            .sum();
        let ends: f64 = self
            .end_w
            .iter()
            .zip(self.end_theta.iter().zip(&test.end_y))
            .map(|(w, (t, y))| w * t * y)
            .sum();
        sym + ends
    }

    /// [`stiffness_product`](Self::stiffness_product) with every term by its magnitude: the
    /// scale of its rounding.
    pub(super) fn stiffness_magnitude(&self, test: &Forms) -> f64 {
        let sym: f64 = self
            .stiff_w
            .iter()
            .zip(self.stiff.iter().zip(&test.stiff))
            .map(|(w, (a, b))| (w * a * b).abs())
            .sum();
        let ends: f64 = self
            .end_w
            .iter()
            .zip(self.end_theta.iter().zip(&test.end_y))
            .map(|(w, (t, y))| (w * t * y).abs())
            .sum();
        sym + ends
    }
}

/// The state of piece `p` at `x`, transferred from the nearest node (piece end or sub-piece
/// node) with the matrix of the segment that holds the interval.
pub(super) fn piece_state(p: &PieceState, x: f64, w2: f64) -> Vector4<f64> {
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
}

/// The shape of the null vector `v`, mass-normalised, with its quadrature entries ([`Forms`],
/// of the normalised shape: the mass inner product of two shapes is the dot product of their
/// mass vectors), and the factor `s` of the normalisation (the shape is that of `s·v`). The
/// quadrature is sized for `quad_omega` (≥ `omega`), so that shapes computed with the same
/// `quad_omega` share their quadrature points.
pub(super) fn shape_from(
    model: &ValidModel,
    solver: &mut PartSolver,
    omega: f64,
    quad_omega: f64,
    v: &DVector<f64>,
    points: usize,
    residual: f64,
) -> (ModeShape, Forms, f64) {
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
                    follower: part.follower_at(c).map(|f| f.thrust),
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
    let mut forms = Forms {
        mass: Vec::new(),
        stiff: Vec::new(),
        stiff_w: Vec::new(),
        end_theta: Vec::new(),
        end_y: Vec::new(),
        end_w: Vec::new(),
    };
    let wq = quad_omega.max(omega);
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
        let state_at = |x: f64| piece_state(p, x, w2);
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
        // The forms by 5-point Gauss–Legendre on chunks of each segment with κh ≤ ¼ at the
        // quadrature frequency (κ⁴ = m̄ω²/EI; the rule's error on the products of two shapes,
        // ~(2κh)¹⁰·4·10⁻¹³, is then below 10⁻¹⁵ of the integral): `m̄·Y²` for the generalised
        // mass, `M²/EI = EI·Y''²` and `S·Θ²` for the stiffness.
        for (k, s) in p.segments.iter().enumerate() {
            let kk = if s.is_euler_bernoulli() {
                (s.mass_per_length() * wq * wq / s.ei()).sqrt().sqrt()
            } else {
                s.wavenumber(wq)
            };
            let chunks = ((4.0 * kk * s.length()).ceil() as usize + 1).clamp(1, 40_000);
            let h = s.length() / chunks as f64;
            let start = seg_ends[k] - s.length();
            for c in 0..chunks {
                for (t, wt) in GAUSS5 {
                    let z = state_at(start + (c as f64 + t) * h);
                    modal_mass += wt * h * s.mass_per_length() * z[0] * z[0];
                    forms.mass.push((wt * h * s.mass_per_length()).sqrt() * z[0]);
                    forms.stiff.push(z[2]);
                    forms.stiff_w.push(wt * h / s.ei());
                    if s.is_euler_bernoulli() {
                        forms.stiff.push(z[1]);
                        forms.stiff_w.push(wt * h * s.axial_force());
                        continue;
                    }
                    // Timoshenko (theory §2.7): ρI·ψ² in the mass, κGA·γ² and S·Y'² (the
                    // slope Y' = ψ + γ) in the stiffness.
                    let j = s.rotary_inertia();
                    modal_mass += wt * h * j * z[1] * z[1];
                    forms.mass.push((wt * h * j).sqrt() * z[1]);
                    let gamma = s.shear_angle(&z);
                    forms.stiff.push(z[1] + gamma);
                    forms.stiff_w.push(wt * h * s.axial_force());
                    if let Some(g) = s.shear_stiffness() {
                        forms.stiff.push(gamma);
                        forms.stiff_w.push(wt * h * g);
                    }
                }
            }
            // −[S·Θ·v] over the segment (the by-parts term of −S·Y''·v) in the seed's `Q` state;
            // in the `V` state the by-parts terms are `[V·v − M·v']`, which the point elements
            // and the free ends account for (docs/theory.md §9.8): none here.
            if s.shear_entry() == mstmm_elements::ShearEntry::V {
                continue;
            }
            for (x, w) in [(start, s.axial_force()), (seg_ends[k], -s.axial_force())] {
                let z = state_at(x);
                forms.end_theta.push(z[1]);
                forms.end_y.push(z[0]);
                forms.end_w.push(w);
            }
        }
    }
    // The follower thrust of the inertial model at its piece's start: the force `T·Θ` (in
    // `+y`, `V⁺ = V⁻ + T·Θ`) does the virtual work `T·Θ_u·v`, so `k(u, v)` holds `−T·Θ_u·Y_v`
    // (the FE oracle's `K[v, θ] −= T`). Checked by the Rayleigh quotients: with it the members
    // of a cluster under the inertial model reproduce their roots to 8·10⁻¹², with the opposite
    // sign to 2·10⁻² (`clusters::shapes_in_the_v_state`).
    for p in &pieces {
        if let Some(t) = p.follower {
            let z = piece_state(p, p.x0, w2);
            forms.end_theta.push(z[1]);
            forms.end_y.push(z[0]);
            forms.end_w.push(-t);
        }
    }
    for (item, z) in &point_states {
        match model.points[*item].element {
            PointElement::LumpedMass {
                mass,
                rotary_inertia,
                offset,
            } => {
                // A rigid body's centre of mass at `offset` moves by `Y + offset·Θ`.
                let yc = z[0] + offset * z[1];
                modal_mass += mass * yc * yc + rotary_inertia * z[1] * z[1];
                forms.mass.push(mass.sqrt() * yc);
                forms.mass.push(rotary_inertia.sqrt() * z[1]);
            }
            // §4: F = −K·Y does the virtual work −K·Y·v; C = −k·Θ the work −k·Θ·v'.
            PointElement::GroundSpring { stiffness, arm } | PointElement::DampedGroundSpring { stiffness, arm, .. } => {
                forms.stiff.push(z[0] + arm * z[1]);
                forms.stiff_w.push(stiffness);
            }
            PointElement::RotationalGroundSpring { stiffness } => {
                forms.stiff.push(z[1]);
                forms.stiff_w.push(stiffness);
            }
        }
    }
    // Springs between beams of this part: K·(Y_a − Y_b)·(v_a − v_b) (a rigid link, K = ∞, holds
    // Y_a = Y_b for every shape and does no work).
    let y_at = |beam: usize, x: f64| {
        let tol = 1e-9 * model.beams[beam].length;
        pieces
            .iter()
            .find(|p| p.beam == beam && p.x0 - tol <= x && x <= p.x1 + tol)
            .map(|p| piece_state(p, x, w2))
            .map(|z| (z[0], z[1]))
    };
    // A spring end at a rigid body's point moves by `Y + arm·Θ` of the mount.
    let end_y = |(y, theta): (f64, f64), arm: f64| y + arm * theta;
    for spring in &model.springs {
        let k = spring.element.stiffness();
        if let (Some(za), Some(zb)) = (y_at(spring.a.beam, spring.a.x), y_at(spring.b.beam, spring.b.x)) {
            let (ya, yb) = (end_y(za, spring.arm_a), end_y(zb, spring.arm_b));
            if k.is_finite() {
                forms.stiff.push(ya - yb);
                forms.stiff_w.push(k);
            }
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
    for x in forms
        .mass
        .iter_mut()
        .chain(forms.stiff.iter_mut())
        .chain(forms.end_theta.iter_mut())
        .chain(forms.end_y.iter_mut())
    {
        *x *= scale;
    }
    (
        ModeShape {
            omega,
            beams,
            residual,
            modal_mass,
        },
        forms,
        scale,
    )
}

/// Transfers the state `z` at `from` to `to` (either way) across the segments of a piece that
/// starts at `x0`.
pub(crate) fn transfer_along(
    segments: &[BeamSegment],
    x0: f64,
    from: f64,
    to: f64,
    w2: f64,
    z: Vector4<f64>,
) -> Vector4<f64> {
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
pub(crate) const GAUSS5: [(f64, f64); 5] = [
    (0.046_910_077_030_668_0, 0.118_463_442_528_094_5),
    (0.230_765_344_947_158_5, 0.239_314_335_249_683_2),
    (0.5, 0.284_444_444_444_444_4),
    (0.769_234_655_052_841_5, 0.239_314_335_249_683_2),
    (0.953_089_922_969_332_0, 0.118_463_442_528_094_5),
];
