//! Meshing and assembly of the stiffness and mass matrices.

use std::fmt;

use nalgebra::DMatrix;

use crate::element::element_matrices;
use crate::error::{FeError, Item};
use crate::model::{point_tolerance, FeModel};
use crate::sparse::Csr;

/// Largest number of degrees of freedom a mesh may have.
pub const MAX_DOFS: usize = 100_000;

/// How finely each piece of beam is meshed.
///
/// A *piece* is the part of a beam between two consecutive breakpoints, the breakpoints being
/// the segment boundaries and every attachment point; a node lies on every breakpoint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mesh {
    /// This many equal elements in every piece (≥ 1).
    PerPiece(usize),
    /// In every piece, the fewest equal elements no longer than this (> 0, in metres).
    MaxElementLength(f64),
}

impl Default for Mesh {
    fn default() -> Self {
        Mesh::PerPiece(8)
    }
}

impl Mesh {
    pub(crate) fn validate(self) -> Result<(), FeError> {
        match self {
            Mesh::PerPiece(0) => Err(FeError::InvalidMesh {
                reason: "PerPiece(0): at least one element per piece".into(),
            }),
            Mesh::MaxElementLength(h) if !(h.is_finite() && h > 0.0) => Err(FeError::InvalidMesh {
                reason: format!("MaxElementLength({h}) must be finite and > 0"),
            }),
            _ => Ok(()),
        }
    }

    /// Elements in a piece of length `len`, before refinement.
    fn elements(self, len: f64) -> f64 {
        match self {
            Mesh::PerPiece(n) => n as f64,
            Mesh::MaxElementLength(h) => (len / h * (1.0 - 1e-12)).ceil().max(1.0),
        }
    }
}

/// Which degree of freedom of a node.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DofKind {
    /// Transverse deflection `v = Y`.
    Deflection,
    /// Rotation `θ = Y'`.
    Rotation,
}

impl fmt::Display for DofKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DofKind::Deflection => write!(f, "deflection"),
            DofKind::Rotation => write!(f, "rotation"),
        }
    }
}

/// A free (unconstrained) degree of freedom of the mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dof {
    /// Beam index.
    pub beam: usize,
    /// Node coordinate on the beam.
    pub x: f64,
    /// Deflection or rotation.
    pub kind: DofKind,
    /// Whether this is a relative DOF of a node in a run of short elements (see
    /// [`SHORT_ELEMENT`]): the node's deflection or rotation minus that of the rigid motion of
    /// the run's anchor node. Otherwise it is the node's own deflection or rotation.
    pub relative: bool,
}

/// An element shorter than this fraction of its beam's length is *short*. A maximal run of
/// consecutive short elements (two attachment points closer than this, or an attachment point
/// this close to a segment boundary or an end) is assembled in relative DOFs: every node of
/// the run but one, its anchor (the run's first node, or the beam end it touches), moves as
/// the anchor's rigid motion `v_A + (x − x_A)·θ_A, θ_A` plus its own relative DOFs. The
/// Ritz space is the same; only its basis changes. In physical DOFs the `EI/h³` entries of a
/// short element meet the entries of its neighbours and of the springs, and their rounding
/// (`ε·EI/h³`, 1e3 N/m for `h = 1.7e-5` m and `EI = 5e4` N·m²) is a spurious stiffness of
/// the size of the springs; in relative DOFs they act on the relative DOFs alone.
pub const SHORT_ELEMENT: f64 = 1e-3;

/// The physical deflection or rotation of a node as a combination `Σ c·q_g` of DOFs.
type Combo = Vec<(usize, f64)>;

/// For every node of a beam with node coordinates `nodes` (length `len`), the anchor of its
/// run of short elements, or `None` for an anchor and a node outside every run. A run that
/// touches a beam end is anchored there (the end's boundary condition stays on its own DOFs);
/// a run spanning the whole beam keeps physical DOFs.
fn short_run_anchors(nodes: &[f64], len: f64) -> Vec<Option<usize>> {
    let mut anchor = vec![None; nodes.len()];
    let last = nodes.len() - 1;
    let mut e = 0;
    while e < last {
        if nodes[e + 1] - nodes[e] >= SHORT_ELEMENT * len {
            e += 1;
            continue;
        }
        let first = e;
        while e < last && nodes[e + 1] - nodes[e] < SHORT_ELEMENT * len {
            e += 1;
        }
        // The run covers nodes first..=e.
        let a = match (first == 0, e == last) {
            (true, true) => continue,
            (false, true) => e,
            _ => first,
        };
        for (i, slot) in anchor.iter_mut().enumerate().take(e + 1).skip(first) {
            if i != a {
                *slot = Some(a);
            }
        }
    }
    anchor
}

/// Adds `Σ_ij rows[i]ᵀ·m[i][j]·cols[j]` to the triplets `t`.
fn push_combos<const R: usize, const C: usize>(
    t: &mut Vec<(usize, usize, f64)>,
    rows: &[&Combo; R],
    cols: &[&Combo; C],
    m: &[[f64; C]; R],
) {
    for (ri, mi) in rows.iter().zip(m) {
        for (cj, &v) in cols.iter().zip(mi) {
            for &(gi, a) in ri.iter() {
                for &(gj, c) in cj.iter() {
                    t.push((gi, gj, a * c * v));
                }
            }
        }
    }
}

/// The assembled finite-element system `K φ = ω² M φ` over the free degrees of freedom, with
/// the damping matrices of the damped problem `(K + i·K_η + i·ω·C − ω²·M)·φ = 0`.
#[derive(Debug, Clone)]
pub struct FeSystem {
    pub(crate) k: Csr,
    pub(crate) m: Csr,
    /// The viscous damping matrix `C` of the dashpots.
    pub(crate) c: Csr,
    /// `K_η`: the springs' stiffness times their loss factors.
    pub(crate) k_eta: Csr,
    dofs: Vec<Dof>,
    elements: usize,
    /// For every beam, its node coordinates.
    nodes: Vec<Vec<f64>>,
    /// For every beam and node, the index of its `(v, θ)` DOFs (None where constrained).
    node_dofs: Vec<Vec<[Option<usize>; 2]>>,
}

impl FeSystem {
    /// Number of free degrees of freedom.
    pub fn len(&self) -> usize {
        self.dofs.len()
    }

    /// Whether there is no free degree of freedom.
    pub fn is_empty(&self) -> bool {
        self.dofs.is_empty()
    }

    /// Number of beam elements.
    pub fn elements(&self) -> usize {
        self.elements
    }

    /// The free degrees of freedom, in matrix order.
    pub fn dofs(&self) -> &[Dof] {
        &self.dofs
    }

    /// Node coordinates of beam `beam` (empty for an unknown beam).
    pub fn nodes(&self, beam: usize) -> &[f64] {
        self.nodes.get(beam).map_or(&[], Vec::as_slice)
    }

    /// Index of a degree of freedom at a node of beam `beam` at `x` (within `1e-9·L`), or
    /// `None` if there is no node there or the DOF is constrained. At a node of a run of short
    /// elements this is the relative DOF ([`Dof::relative`]).
    pub fn dof_index(&self, beam: usize, x: f64, kind: DofKind) -> Option<usize> {
        let nodes = self.nodes.get(beam)?;
        let len = *nodes.last()?;
        let i = nearest(nodes, x)?;
        if (nodes[i] - x).abs() > point_tolerance(len) {
            return None;
        }
        self.node_dofs[beam][i][kind as usize]
    }

    /// The stiffness matrix `K` (dense copy; non-symmetric when axial forces are present).
    pub fn stiffness(&self) -> DMatrix<f64> {
        self.k.to_dense()
    }

    /// The mass matrix `M` (dense copy).
    pub fn mass(&self) -> DMatrix<f64> {
        self.m.to_dense()
    }

    /// The viscous damping matrix `C` of the dashpots (dense copy), assembled like a spring's
    /// stiffness with the coefficient `c` in place of the stiffness.
    pub fn damping(&self) -> DMatrix<f64> {
        self.c.to_dense()
    }

    /// The hysteretic (loss) stiffness `K_η` (dense copy): every spring's stiffness
    /// contribution times its loss factor, so that the complex stiffness is `K + i·K_η`.
    pub fn loss_stiffness(&self) -> DMatrix<f64> {
        self.k_eta.to_dense()
    }
}

fn nearest(sorted: &[f64], x: f64) -> Option<usize> {
    if sorted.is_empty() {
        return None;
    }
    let i = sorted.partition_point(|&v| v < x);
    let mut best = i.min(sorted.len() - 1);
    if i > 0 && (sorted[i - 1] - x).abs() <= (sorted[best] - x).abs() {
        best = i - 1;
    }
    Some(best)
}

/// Meshes and assembles `model`; every element of the mesh is split into `refine` equal parts
/// (1 for the mesh itself, 2 for the half-size mesh of a Richardson pair).
pub(crate) fn assemble_refined(model: &FeModel, mesh: Mesh, refine: usize) -> Result<FeSystem, FeError> {
    model.validate()?;
    mesh.validate()?;
    let attachments = model.attachment_points();

    // Breakpoints of every beam, each with the index of the segment boundary it is (if any).
    let mut beam_pieces: Vec<(Vec<f64>, Vec<usize>)> = Vec::with_capacity(model.beams.len());
    let mut total_nodes = 0f64;
    for (b, beam) in model.beams.iter().enumerate() {
        let len = beam.length();
        let tol = point_tolerance(len);
        let mut bounds = vec![0.0];
        let mut acc = 0.0;
        for (k, s) in beam.segments.iter().enumerate() {
            acc += s.length;
            let prev = *bounds.last().expect("bounds starts with 0");
            if acc - prev <= tol {
                return Err(FeError::InvalidSegment {
                    beam: b,
                    name: beam.name.clone(),
                    segment: k,
                    parameter: "length",
                    requirement: "must exceed 1e-9 times the beam length",
                    value: s.length,
                });
            }
            bounds.push(acc);
        }
        // Breakpoints: segment bounds plus attachment points not within tol of one.
        let mut points = bounds.clone();
        for (item, p) in attachments.iter().filter(|(_, p)| p.beam == b) {
            let x = model.locate(*item, *p)?;
            points.push(x);
        }
        points.sort_by(|a, c| a.partial_cmp(c).expect("finite coordinates"));
        let mut merged: Vec<f64> = Vec::with_capacity(points.len());
        for x in points {
            match merged.last() {
                Some(&last) if x - last <= tol => {
                    // Keep a segment bound rather than an attachment coordinate.
                    if bounds.contains(&x) {
                        *merged.last_mut().expect("non-empty") = x;
                    }
                }
                _ => merged.push(x),
            }
        }
        // Segment of each piece.
        let mut piece_segment = Vec::with_capacity(merged.len().saturating_sub(1));
        let mut k = 0;
        for w in merged.windows(2) {
            let mid = 0.5 * (w[0] + w[1]);
            while k + 1 < beam.segments.len() && mid > bounds[k + 1] {
                k += 1;
            }
            piece_segment.push(k);
            total_nodes += mesh.elements(w[1] - w[0]) * refine as f64;
        }
        total_nodes += 1.0;
        beam_pieces.push((merged, piece_segment));
    }
    if 2.0 * total_nodes > MAX_DOFS as f64 {
        return Err(FeError::TooManyDofs {
            dofs: (2.0 * total_nodes).min(usize::MAX as f64) as usize,
            limit: MAX_DOFS,
        });
    }

    // Nodes and DOF numbering.
    let mut dofs = Vec::new();
    let mut nodes_all = Vec::with_capacity(model.beams.len());
    let mut node_dofs_all = Vec::with_capacity(model.beams.len());
    let mut anchors_all: Vec<Vec<Option<usize>>> = Vec::with_capacity(model.beams.len());
    let mut phys_all: Vec<Vec<[Combo; 2]>> = Vec::with_capacity(model.beams.len());
    let mut elements = Vec::new(); // (beam, node a, node b, h, segment)
    for (b, beam) in model.beams.iter().enumerate() {
        let (points, piece_segment) = &beam_pieces[b];
        let mut nodes = vec![points[0]];
        for (pi, w) in points.windows(2).enumerate() {
            let ne = mesh.elements(w[1] - w[0]) as usize * refine;
            for e in 1..=ne {
                let x = if e == ne {
                    w[1]
                } else {
                    w[0] + (w[1] - w[0]) * e as f64 / ne as f64
                };
                let a = nodes.len() - 1;
                elements.push((b, a, a + 1, x - nodes[a], piece_segment[pi]));
                nodes.push(x);
            }
        }
        let last = nodes.len() - 1;
        let anchor = short_run_anchors(&nodes, beam.length());
        let mut nd = Vec::with_capacity(nodes.len());
        for (i, &x) in nodes.iter().enumerate() {
            let bc = if i == 0 {
                Some(beam.start)
            } else if i == last {
                Some(beam.end)
            } else {
                None
            };
            let relative = anchor[i].is_some();
            let mut pair = [None, None];
            let fixed = [
                bc.is_some_and(|c| c.fixes_deflection()),
                bc.is_some_and(|c| c.fixes_rotation()),
            ];
            for (k, kind) in [DofKind::Deflection, DofKind::Rotation].into_iter().enumerate() {
                if !fixed[k] {
                    pair[k] = Some(dofs.len());
                    dofs.push(Dof {
                        beam: b,
                        x,
                        kind,
                        relative,
                    });
                }
            }
            nd.push(pair);
        }
        // The physical deflection and rotation of every node as combinations of DOFs: a node
        // of a run of short elements moves with the rigid motion of the run's anchor plus
        // its own relative DOFs.
        let own = |pair: [Option<usize>; 2], k: usize| -> Combo { pair[k].map(|g| vec![(g, 1.0)]).unwrap_or_default() };
        let mut phys: Vec<[Combo; 2]> = nd.iter().map(|&pair| [own(pair, 0), own(pair, 1)]).collect();
        for (i, a) in anchor.iter().enumerate() {
            if let Some(a) = *a {
                let dx = nodes[i] - nodes[a];
                let [va, ta] = phys[a].clone();
                let mut v = va;
                v.extend(ta.iter().map(|&(g, c)| (g, c * dx)));
                v.extend(own(nd[i], 0));
                let mut t = ta;
                t.extend(own(nd[i], 1));
                phys[i] = [v, t];
            }
        }
        nodes_all.push(nodes);
        node_dofs_all.push(nd);
        anchors_all.push(anchor);
        phys_all.push(phys);
    }
    if dofs.is_empty() {
        return Err(FeError::NoDegreesOfFreedom);
    }
    let n = dofs.len();

    let mut kt: Vec<(usize, usize, f64)> = Vec::with_capacity(elements.len() * 16 + 64);
    let mut ct: Vec<(usize, usize, f64)> = Vec::new();
    let mut et: Vec<(usize, usize, f64)> = Vec::new();
    let mut mt: Vec<(usize, usize, f64)> = Vec::with_capacity(elements.len() * 16 + 64);
    for &(b, na, nb, h, seg) in &elements {
        let s = model.beams[b].segments[seg];
        let (ke, me) = element_matrices(h, &s);
        let ph = &phys_all[b];
        let loc = [&ph[na][0], &ph[na][1], &ph[nb][0], &ph[nb][1]];
        push_combos(&mut mt, &loc, &loc, &me);
        let anchor = &anchors_all[b];
        let (aa, ab) = (anchor[na].unwrap_or(na), anchor[nb].unwrap_or(nb));
        if (anchor[na].is_some() || anchor[nb].is_some()) && aa == ab {
            // An element of a run of short elements: its motion is a rigid motion (the
            // translation c and the anchor's rotation θ_A) plus the nodes' relative DOFs r.
            // The bending stiffness annihilates rigid motions; the geometric one has
            // `K·trans = 0`, `K·rot = S·(−1, 0, 1, 0)` and `rotᵀ·K·rot = S·h` for
            // `rot = (0, 1, h, 1)`. Assembled in that form, the `EI/h³` entries act on the
            // small relative DOFs only and never cancel against each other.
            let nd = &node_dofs_all[b];
            let rel = |i: usize, k: usize| -> Combo {
                match (anchor[i], nd[i][k]) {
                    (Some(_), Some(g)) => vec![(g, 1.0)],
                    _ => Vec::new(),
                }
            };
            let r = [rel(na, 0), rel(na, 1), rel(nb, 0), rel(nb, 1)];
            let rr = [&r[0], &r[1], &r[2], &r[3]];
            push_combos(&mut kt, &rr, &rr, &ke);
            let theta = &ph[aa][1];
            let sf = s.axial_force;
            push_combos(&mut kt, &[theta], &rr, &[[-sf, 0.0, sf, 0.0]]);
            push_combos(&mut kt, &rr, &[theta], &[[-sf], [0.0], [sf], [0.0]]);
            push_combos(&mut kt, &[theta], &[theta], &[[sf * h]]);
        } else {
            push_combos(&mut kt, &loc, &loc, &ke);
        }
    }

    // Non-symmetric end terms of the Q = EI·Y''' convention: the boundary term −[S Y' δY] of
    // each segment, i.e. K[v, θ] += S at the segment's start node and −= S at its end node.
    // Under the dead model there are none; under the inertial model only the follower force
    // at the start: its virtual work T·Θ(0)·δY(0) is the entry K[v(0), θ(0)] −= T.
    let node_at = |b: usize, x: f64| -> usize { nearest(&nodes_all[b], x).expect("beam has nodes") };
    for (b, beam) in model.beams.iter().enumerate() {
        match beam.axial_model {
            crate::model::FeAxialModel::Seed => {}
            crate::model::FeAxialModel::Dead => continue,
            crate::model::FeAxialModel::Inertial => {
                if beam.follower_thrust != 0.0 {
                    let [v, t] = &phys_all[b][node_at(b, 0.0)];
                    push_combos(&mut kt, &[v], &[t], &[[-beam.follower_thrust]]);
                }
                continue;
            }
        }
        let mut x0 = 0.0;
        for s in &beam.segments {
            let x1 = x0 + s.length;
            if s.axial_force != 0.0 {
                for (x, sign) in [(x0, 1.0), (x1, -1.0)] {
                    let [v, t] = &phys_all[b][node_at(b, x)];
                    push_combos(&mut kt, &[v], &[t], &[[sign * s.axial_force]]);
                }
            }
            x0 = x1;
        }
    }

    let combo_of = |item: Item, p: crate::model::FePoint, kind: DofKind| -> Result<&Combo, FeError> {
        let x = model.locate(item, p)?;
        Ok(&phys_all[p.beam][node_at(p.beam, x)][kind as usize])
    };
    // The displacement `v + arm·θ` of a rigid body's point at `arm` from the node `p`.
    let at_arm = |item: Item, p: crate::model::FePoint, arm: f64| -> Result<Combo, FeError> {
        let mut v = combo_of(item, p, DofKind::Deflection)?.clone();
        if arm != 0.0 {
            let t = combo_of(item, p, DofKind::Rotation)?;
            v.extend(t.iter().map(|&(g, c)| (g, c * arm)));
        }
        Ok(v)
    };
    for (i, sp) in model.springs.iter().enumerate() {
        let a = at_arm(Item::Spring(i), sp.a, sp.arm_a)?;
        let b = at_arm(Item::Spring(i), sp.b, sp.arm_b)?;
        // k·(v_a − v_b)²; the coefficients of a DOF common to both ends cancel exactly.
        let mut d: Combo = a;
        d.extend(b.iter().map(|&(g, c)| (g, -c)));
        push_combos(&mut kt, &[&d], &[&d], &[[sp.stiffness]]);
        if sp.loss_factor != 0.0 {
            push_combos(&mut et, &[&d], &[&d], &[[sp.stiffness * sp.loss_factor]]);
        }
    }
    for (i, sp) in model.ground_springs.iter().enumerate() {
        let a = at_arm(Item::GroundSpring(i), sp.at, sp.arm)?;
        push_combos(&mut kt, &[&a], &[&a], &[[sp.stiffness]]);
        if sp.loss_factor != 0.0 {
            push_combos(&mut et, &[&a], &[&a], &[[sp.stiffness * sp.loss_factor]]);
        }
    }
    // Dashpots: C is assembled exactly like the springs' stiffness, with the same arms and the
    // same (relative) DOF combinations of the short-element runs.
    for (i, dp) in model.dashpots.iter().enumerate() {
        let a = at_arm(Item::Dashpot(i), dp.a, dp.arm_a)?;
        let b = at_arm(Item::Dashpot(i), dp.b, dp.arm_b)?;
        let mut d: Combo = a;
        d.extend(b.iter().map(|&(g, c)| (g, -c)));
        push_combos(&mut ct, &[&d], &[&d], &[[dp.coefficient]]);
    }
    for (i, dp) in model.ground_dashpots.iter().enumerate() {
        let a = at_arm(Item::GroundDashpot(i), dp.at, dp.arm)?;
        push_combos(&mut ct, &[&a], &[&a], &[[dp.coefficient]]);
    }
    for (i, sp) in model.rotational_ground_springs.iter().enumerate() {
        let a = combo_of(Item::RotationalGroundSpring(i), sp.at, DofKind::Rotation)?;
        push_combos(&mut kt, &[a], &[a], &[[sp.stiffness]]);
    }
    for (i, m) in model.masses.iter().enumerate() {
        // The centre of mass moves by `v + c·θ`: m·(v + c·θ)² + J·θ².
        let v = at_arm(Item::Mass(i), m.at, m.offset)?;
        push_combos(&mut mt, &[&v], &[&v], &[[m.mass]]);
        let t = combo_of(Item::Mass(i), m.at, DofKind::Rotation)?;
        push_combos(&mut mt, &[t], &[t], &[[m.rotary_inertia]]);
    }
    // Keep the patterns of K and M identical (zeros included), so that K − σM has no
    // entries outside the pattern of either and one symbolic factorisation serves every shift.
    let pattern: Vec<(usize, usize, f64)> = kt.iter().map(|&(i, j, _)| (i, j, 0.0)).collect();
    mt.extend(pattern);
    let mpattern: Vec<(usize, usize, f64)> = mt.iter().map(|&(i, j, _)| (i, j, 0.0)).collect();
    kt.extend(mpattern);

    Ok(FeSystem {
        k: Csr::from_triplets(n, kt),
        m: Csr::from_triplets(n, mt),
        c: Csr::from_triplets(n, ct),
        k_eta: Csr::from_triplets(n, et),
        dofs,
        elements: elements.len(),
        nodes: nodes_all,
        node_dofs: node_dofs_all,
    })
}

/// Meshes `model` with `mesh` and assembles `K` and `M` over the free degrees of freedom.
///
/// Mostly useful to inspect the discretisation (e.g. to check that `K` annihilates the
/// rigid-body modes); [`frequencies`](crate::frequencies) does this internally.
pub fn assemble(model: &FeModel, mesh: Mesh) -> Result<FeSystem, FeError> {
    assemble_refined(model, mesh, 1)
}
