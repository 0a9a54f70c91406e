//! The stacked evaluator: the same equations as [`Evaluator`](crate::Evaluator) without
//! condensing the states between components, and with long beam pieces split into short
//! sub-pieces.
//!
//! Every component's output state, and the state at every sub-piece node, is kept as an
//! unknown. The rows are, per element (a body, a spring, a point element or a sub-piece), its
//! transfer equation `Σ_k U_{c,Ik} Z_{c,Ik} − Z_{c,O} = 0` (for the root component `Z_{c,O}` is
//! the root boundary: these are the T rows, placed after all the others), then the geometric
//! and supplementary rows of the bodies on their input states, in the order of
//! [`PartEquations`]. The connection unknowns are ordered so that their block is upper
//! triangular with `−I` on the diagonal (components in depth-first pre-order; within a piece
//! its output first, then its nodes from the output end towards the input end). The Schur
//! complement onto the boundary unknowns is therefore exactly the reduced `Ū_all`, and
//!
//! `det(stacked) = (−1)^n_conn · det(Ū_all)`
//!
//! with `n_conn` the number of connection unknowns: the same roots, a constant sign. Every
//! block is one element's matrix, and a sub-piece spans at most `β₁l ≈ 2` at the design
//! frequency (or the growth it is laid out for, [`StackedEvaluator::with_growth`]), so no entry
//! grows beyond `cosh 2` there: factorised with pivoting, the
//! determinant and the null vectors keep full precision where the condensed products
//! (entries like `cosh Σβl` of a whole transfer path) have lost it.

use crate::eval::{build_elements, follower_of, update_elements, Elem};
use crate::symbolic::{PartEquations, RowKind};
use mstmm_elements::{BeamSegment, Direction, FollowerForce, Scalar};
use mstmm_topology::{ComponentKind, Part, Upstream};
use nalgebra::{DMatrix, Matrix4};

/// Largest `β₁·l` of a sub-piece at the design frequency (consecutive short segments share
/// a sub-piece, long ones are split) of [`StackedEvaluator::new`]; others through
/// [`StackedEvaluator::with_growth`]. (The solver's search lays its real matrix out at 4:
/// about half the size, the determinant within a few ulps; its mode shapes keep 2, where the
/// null vectors of Beal's column across its follower force are precise to `10⁻⁹` rather than
/// `2·10⁻⁴`.)
pub const SUB_PIECE_GROWTH: f64 = 2.0;

/// Most sub-pieces in one part (each adds four unknowns): beyond it the sub-pieces grow
/// longer than [`SUB_PIECE_GROWTH`] and the precision falls off gracefully instead of the
/// matrix growing without bound at absurd design frequencies.
pub const MAX_SUB_PIECES: usize = 160;

/// What a sub-piece transfers over.
#[derive(Debug, Clone)]
enum SubElem {
    /// Segment parts with signed lengths, in transfer order (each in its segment's state).
    Parts(Vec<(BeamSegment, f64)>),
    /// The follower force at the piece's `x0` end, crossed in the piece's direction: a
    /// zero-length sub-piece of its own, so that the node at `x0` holds the state after it
    /// (inside the piece) and the piece's end state the one before it.
    Follower(FollowerForce, Direction),
}

/// A sub-piece and the `x` of its output end.
type SubPiece = (SubElem, f64);

/// What a sub-piece's matrix is made of in [`StackedEvaluator::update`].
#[derive(Debug, Clone)]
enum SubMat {
    /// The product of one of the distinct chains of segment parts.
    Chain(usize),
    /// A follower force's jump (see [`SubElem::Follower`]).
    Follower(FollowerForce, Direction),
}

/// Where a state lives.
#[derive(Debug, Clone)]
enum Source {
    /// Columns `col..col+dim`.
    Columns(usize),
    /// Per entry: `(column, factor)` or `None` (known zero).
    Boundary(Vec<Option<(usize, f64)>>),
}

/// One block row: `Σ_k M_k·in_k − own = 0`.
#[derive(Debug, Clone)]
struct BlockRow {
    row: usize,
    dim: usize,
    inputs: Vec<(usize, Source, usize)>,
    own: Source,
}

/// One entry of a G or S row: `sign · e_entry(Z_in(body, input))` (`sign` the block's entry: ±1
/// for a selector, the lever of a spring port at an arm for its `Θ` or `Q` terms).
#[derive(Debug, Clone, Copy)]
struct Pick {
    row: usize,
    component: usize,
    input: usize,
    entry: usize,
    sign: f64,
}

/// A node of a beam piece in the stacked unknowns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PieceNode {
    /// Position on the beam, m.
    pub x: f64,
    /// First of the node's four columns.
    pub column: usize,
}

/// The stacked (uncondensed, sub-divided) matrix of one part at any `ω²`.
#[derive(Debug, Clone)]
pub struct StackedEvaluator<T: Scalar> {
    points: Vec<(usize, Elem)>,
    /// The distinct segment parts `(segment, signed length)` of the sub-pieces: each transfer
    /// matrix is computed once per `ω` (a long uniform segment splits into equal sub-pieces,
    /// identical boosters repeat theirs).
    parts: Vec<(BeamSegment, f64)>,
    /// The distinct sub-pieces of segment parts: indices into `parts`, in transfer order.
    chains: Vec<Vec<usize>>,
    /// Per sub-piece: its arena slot and what it transfers over.
    subs: Vec<(usize, SubMat)>,
    /// The matrices of `parts` and `chains` at the last `ω`.
    part_mats: Vec<Matrix4<T>>,
    chain_mats: Vec<Matrix4<T>>,
    /// The `(ω², ω)` of the element matrices in `mats`, if any.
    updated_at: Option<(T, T)>,
    mats: Vec<Matrix4<T>>,
    blocks: Vec<BlockRow>,
    /// Per component and input: where the input state lives (for the G and S picks).
    inputs: Vec<Vec<Source>>,
    picks: Vec<Pick>,
    nodes: Vec<Vec<PieceNode>>,
    outputs: Vec<Option<usize>>,
    n_conn: usize,
    omega_design: f64,
    /// The largest `β₁l` of a sub-piece at `omega_design` (see [`SUB_PIECE_GROWTH`]).
    sub_piece_growth: f64,
    out: DMatrix<T>,
    /// The contributions of [`evaluate_triplets`](Self::evaluate_triplets) (reused).
    triplets: Vec<(usize, usize, T)>,
}

/// `β₁·l` of a segment of `length` at `omega`.
fn growth(s: &BeamSegment, length: f64, omega: f64) -> f64 {
    if !s.is_euler_bernoulli() {
        return s.growth_bound(omega) * length;
    }
    let sa = s.axial_force() / s.ei();
    let k4 = s.mass_per_length() * omega * omega / s.ei();
    (0.5 * (sa + (sa * sa + 4.0 * k4).sqrt())).max(0.0).sqrt() * length
}

impl<T: Scalar> StackedEvaluator<T> {
    /// Builds the stacked evaluator of `part`, with sub-pieces sized for frequencies up to
    /// `omega_design` (rad/s); `reduced_column(b, e)` is the reduced column map of the condensed
    /// evaluator (both share the boundary unknowns' order). Sub-pieces of at most
    /// [`SUB_PIECE_GROWTH`] (see [`with_growth`](Self::with_growth)).
    pub fn new(
        part: &Part,
        eq: &PartEquations,
        omega_design: f64,
        reduced_column: impl Fn(usize, usize) -> Option<(usize, f64)>,
    ) -> Self {
        Self::with_growth(part, eq, omega_design, SUB_PIECE_GROWTH, reduced_column)
    }

    /// [`new`](Self::new) with sub-pieces of growth `β₁l` at most `sub_piece_growth` at
    /// `omega_design` (a positive number; larger ones give a smaller matrix whose entries reach
    /// `cosh(sub_piece_growth)`: a determinant as precise to within a few ulps per unit of
    /// growth, null vectors less so).
    pub fn with_growth(
        part: &Part,
        eq: &PartEquations,
        omega_design: f64,
        sub_piece_growth: f64,
        reduced_column: impl Fn(usize, usize) -> Option<(usize, f64)>,
    ) -> Self {
        let (elems, elem_slot, mut mats) = build_elements::<T>(part);
        let points: Vec<(usize, Elem)> = elems
            .into_iter()
            .filter(|(_, e)| matches!(e, Elem::Point { .. } | Elem::Spring { .. }))
            .collect();
        let n = part.components.len();
        // Sub-pieces of every piece, in transfer order: (its segment parts with signed lengths,
        // x at its output end). A sub-piece gathers consecutive segments, and splits long ones,
        // so that its growth β₁l stays at most `step`.
        let mut piece_subs: Vec<Vec<SubPiece>> = vec![Vec::new(); n];
        let total: f64 = part
            .components
            .iter()
            .filter_map(|c| match &c.kind {
                ComponentKind::Piece { segments, .. } => Some(
                    segments
                        .iter()
                        .map(|s| growth(s, s.length(), omega_design))
                        .sum::<f64>(),
                ),
                _ => None,
            })
            .sum();
        let step = sub_piece_growth.max(total / MAX_SUB_PIECES as f64);
        for (c, comp) in part.components.iter().enumerate() {
            if let ComponentKind::Piece {
                segments,
                direction,
                x0,
                x1,
                ..
            } = &comp.kind
            {
                // Along the axis first: (parts, x at the sub-piece's far end).
                let mut list: Vec<(Vec<(BeamSegment, f64)>, f64)> = Vec::new();
                let mut cur: Vec<(BeamSegment, f64)> = Vec::new();
                let (mut g, mut x) = (0.0, *x0);
                let tol = 1e-9 * (x1 - x0);
                for s in segments {
                    let rate = growth(s, 1.0, omega_design);
                    let mut remaining = s.length();
                    while remaining > 0.0 {
                        let fit = if rate > 0.0 { (step - g) / rate } else { f64::INFINITY };
                        if fit >= remaining - tol {
                            cur.push((*s, remaining));
                            g += rate * remaining;
                            x += remaining;
                            remaining = 0.0;
                        } else {
                            cur.push((*s, fit));
                            x += fit;
                            remaining -= fit;
                            list.push((std::mem::take(&mut cur), x));
                            g = 0.0;
                        }
                    }
                }
                if !cur.is_empty() {
                    list.push((cur, *x1));
                }
                let follower = follower_of(part, c);
                let subs: Vec<SubPiece> = if *direction == Direction::Against {
                    // From x1 back to x0: reverse order, negative lengths; each sub-piece's output
                    // end is its smaller x. The follower at x0 comes last.
                    let mut rev = Vec::new();
                    let mut x = *x1;
                    for (parts, _) in list.iter().rev() {
                        let len: f64 = parts.iter().map(|p| p.1).sum();
                        x -= len;
                        rev.push((SubElem::Parts(parts.iter().rev().map(|&(s, l)| (s, -l)).collect()), x));
                    }
                    if let Some(f) = follower {
                        rev.push((SubElem::Follower(f, *direction), *x0));
                    }
                    rev
                } else {
                    // The follower at x0 comes first.
                    follower
                        .map(|f| (SubElem::Follower(f, *direction), *x0))
                        .into_iter()
                        .chain(list.into_iter().map(|(parts, x)| (SubElem::Parts(parts), x)))
                        .collect()
                };
                piece_subs[c] = subs;
            }
        }
        // Columns: per component in pre-order, its output (non-root), then its piece nodes from
        // the output end towards the input end.
        let mut outputs = vec![None; n];
        let mut nodes = vec![Vec::new(); n];
        let mut col = 0;
        for (c, comp) in part.components.iter().enumerate() {
            if c > 0 {
                outputs[c] = Some(col);
                col += comp.output_dim();
            }
            let subs = &piece_subs[c];
            for j in (0..subs.len().saturating_sub(1)).rev() {
                nodes[c].push(PieceNode {
                    x: subs[j].1,
                    column: col,
                });
                col += 4;
            }
        }
        let n_conn = col;
        let boundary = |b: usize| -> Source {
            let dim = part.boundaries[b].dim();
            Source::Boundary(
                (0..dim)
                    .map(|e| reduced_column(b, e).map(|(c, f)| (n_conn + c, f)))
                    .collect(),
            )
        };
        let root_own = boundary(0);
        let inputs: Vec<Vec<Source>> = part
            .components
            .iter()
            .map(|comp| {
                comp.inputs
                    .iter()
                    .map(|u| match u {
                        Upstream::Component(ch) => Source::Columns(outputs[*ch].expect("a child is not the root")),
                        Upstream::Boundary(b) => boundary(*b),
                    })
                    .collect()
            })
            .collect();
        // Block rows, in the order of the columns they own; the root's own row last.
        let mut blocks = Vec::new();
        let mut subs_slots = Vec::new();
        let mut row = 0;
        let mut root_blocks = Vec::new();
        for (c, comp) in part.components.iter().enumerate() {
            let own_out = match outputs[c] {
                Some(col) => Source::Columns(col),
                None => root_own.clone(),
            };
            let subs = &piece_subs[c];
            if subs.is_empty() {
                let ins = (0..comp.inputs.len())
                    .map(|k| (elem_slot[c][k], inputs[c][k].clone(), comp.input_dim(k)))
                    .collect();
                let b = BlockRow {
                    row: 0,
                    dim: comp.output_dim(),
                    inputs: ins,
                    own: own_out,
                };
                if c == 0 {
                    root_blocks.push(b);
                } else {
                    blocks.push(b);
                    row += comp.output_dim();
                }
                continue;
            }
            // Sub-piece j maps node j−1 (or the input) to node j (or the output).
            let m = subs.len();
            let node_col = |j: usize| nodes[c][m - 2 - j].column;
            for j in (0..m).rev() {
                let slot = mats.len();
                mats.push(Matrix4::identity());
                subs_slots.push((slot, subs[j].0.clone()));
                let input = if j == 0 {
                    inputs[c][0].clone()
                } else {
                    Source::Columns(node_col(j - 1))
                };
                let own = if j == m - 1 {
                    own_out.clone()
                } else {
                    Source::Columns(node_col(j))
                };
                let b = BlockRow {
                    row: 0,
                    dim: 4,
                    inputs: vec![(slot, input, 4)],
                    own,
                };
                if c == 0 && j == m - 1 {
                    root_blocks.push(b);
                } else {
                    blocks.push(b);
                    row += 4;
                }
            }
        }
        for (b, r) in blocks.iter_mut().scan(0, |acc, b| {
            let r = *acc;
            *acc += b.dim;
            Some((b, r))
        }) {
            b.row = r;
        }
        debug_assert_eq!(row, n_conn);
        for mut b in root_blocks {
            b.row = row;
            row += b.dim;
            blocks.push(b);
        }
        // G and S rows: selectors on body input states, from the compiled rows.
        let mut picks = Vec::new();
        for r in eq.rows.iter().filter(|r| r.kind != RowKind::Transfer) {
            let j = r.body.expect("G and S rows belong to a body");
            let ComponentKind::Body { body, .. } = &part.components[j].kind else {
                continue;
            };
            match r.kind {
                RowKind::Geometric => {
                    let (a, b) = r.pair.expect("a geometric row has a pair");
                    let g = body
                        .geometric_equations()
                        .into_iter()
                        .find(|g| g.reference == a && g.input == b)
                        .expect("the compiled row comes from this body");
                    for i in 0..g.entries.len() {
                        // A selector, plus the lever `a·Θ` of a spring port at an arm.
                        for (k, sign, h) in [(a, -1.0, &g.h_reference), (b, 1.0, &g.h_input)] {
                            for e in (0..h.cols).filter(|&m| h.get(i, m) != 0.0) {
                                picks.push(Pick {
                                    row: row + i,
                                    component: j,
                                    input: k,
                                    entry: e,
                                    sign: sign * h.get(i, e),
                                });
                            }
                        }
                    }
                }
                RowKind::Supplementary => {
                    let se = body.supplementary_equations();
                    for (k, sign, e) in &se[0].terms {
                        for m in (0..e.cols).filter(|&m| e.get(0, m) != 0.0) {
                            picks.push(Pick {
                                row,
                                component: j,
                                input: *k,
                                entry: m,
                                sign: *sign * e.get(0, m),
                            });
                        }
                    }
                }
                RowKind::Transfer => {}
            }
            row += r.height();
        }
        let size = n_conn + part.unknowns();
        debug_assert_eq!(row, size, "the stacked matrix is square");
        // The distinct parts and chains (lengths compared by their bits).
        let same = |a: &(BeamSegment, f64), b: &(BeamSegment, f64)| a.0 == b.0 && a.1.to_bits() == b.1.to_bits();
        let mut parts: Vec<(BeamSegment, f64)> = Vec::new();
        let mut chains: Vec<Vec<usize>> = Vec::new();
        let subs: Vec<(usize, SubMat)> = subs_slots
            .into_iter()
            .map(|(slot, sub)| match sub {
                SubElem::Parts(list) => {
                    let chain: Vec<usize> = list
                        .iter()
                        .map(|p| {
                            parts.iter().position(|q| same(p, q)).unwrap_or_else(|| {
                                parts.push(*p);
                                parts.len() - 1
                            })
                        })
                        .collect();
                    let c = chains.iter().position(|c| *c == chain).unwrap_or_else(|| {
                        chains.push(chain);
                        chains.len() - 1
                    });
                    (slot, SubMat::Chain(c))
                }
                SubElem::Follower(f, d) => (slot, SubMat::Follower(f, d)),
            })
            .collect();
        Self {
            points,
            updated_at: None,
            part_mats: vec![Matrix4::identity(); parts.len()],
            chain_mats: vec![Matrix4::identity(); chains.len()],
            parts,
            chains,
            subs,
            mats,
            blocks,
            inputs,
            picks,
            nodes,
            outputs,
            n_conn,
            omega_design,
            sub_piece_growth,
            out: DMatrix::zeros(size, size),
            triplets: Vec::new(),
        }
    }

    /// Size of the (square) stacked matrix.
    pub fn size(&self) -> usize {
        self.out.nrows()
    }

    /// Number of connection unknowns (they come first; the boundary unknowns follow in the
    /// reduced column order): `det(stacked) = (−1)^n_conn · det(Ū_all)`.
    pub fn connections(&self) -> usize {
        self.n_conn
    }

    /// The frequency the sub-pieces were sized for.
    pub fn omega_design(&self) -> f64 {
        self.omega_design
    }

    /// The largest growth `β₁l` of a sub-piece at [`omega_design`](Self::omega_design) (unless
    /// the part needed more than [`MAX_SUB_PIECES`] sub-pieces for it).
    pub fn sub_piece_growth(&self) -> f64 {
        self.sub_piece_growth
    }

    /// The first column of component `c`'s output state (`None` for the root component, whose
    /// output is the root boundary).
    pub fn output_column(&self, c: usize) -> Option<usize> {
        self.outputs[c]
    }

    /// The inner nodes of piece `c` (empty for other components and unsplit pieces).
    pub fn piece_nodes(&self, c: usize) -> &[PieceNode] {
        &self.nodes[c]
    }

    /// Computes the element matrices at `ω²` (points, damped springs and sub-pieces), damped
    /// elements at `ω`.
    fn update(&mut self, omega_sq: T, omega: T) {
        // Already the matrices of exactly these values (the cluster screen's equilibration
        // and its solve evaluate one centre twice).
        if self.updated_at == Some((omega_sq, omega)) {
            return;
        }
        self.updated_at = Some((omega_sq, omega));
        update_elements(&self.points, &mut self.mats, omega_sq, omega);
        // Each distinct part and chain once, then every sub-piece from them.
        for (m, (s, l)) in self.part_mats.iter_mut().zip(&self.parts) {
            *m = s.transfer_over(*l, omega_sq);
        }
        for (m, chain) in self.chain_mats.iter_mut().zip(&self.chains) {
            let mut product = Matrix4::identity();
            for &k in chain {
                product = self.part_mats[k] * product;
            }
            *m = product;
        }
        for (slot, sub) in &self.subs {
            self.mats[*slot] = match sub {
                SubMat::Chain(c) => self.chain_mats[*c],
                SubMat::Follower(f, direction) => f.transfer(*direction),
            };
        }
    }

    /// Assembles the stacked matrix at `ω²`; the returned matrix lives in the evaluator.
    pub fn evaluate(&mut self, omega_sq: T) -> &DMatrix<T> {
        self.update(omega_sq, omega_sq.sqrt());
        let out = &mut self.out;
        out.fill(T::zero());
        assemble(&self.blocks, &self.mats, &self.inputs, &self.picks, |r, c, v| {
            out[(r, c)] += v
        });
        &self.out
    }

    /// The stacked matrix at `ω²` as a list of `(row, column, value)` contributions, for a
    /// sparse factorisation: the matrix of [`evaluate`](Self::evaluate) (of size
    /// [`size`](Self::size)) is the sum of the values at each position, accumulated from zero in
    /// the order of the list (so summing them reproduces it exactly). A position may appear
    /// several times (duplicates are to be summed), and values may be exactly zero; positions
    /// not listed are zero. The list has a few entries per row (one per input column of the
    /// row's element, plus the `−I` and selector entries, about `5·size` in all) and lives in
    /// the evaluator: after the first call, no allocation.
    pub fn evaluate_triplets(&mut self, omega_sq: T) -> &[(usize, usize, T)] {
        self.update(omega_sq, omega_sq.sqrt());
        self.triplets()
    }

    /// [`evaluate_triplets`](Self::evaluate_triplets) at the frequency `ω` (complex for a
    /// damped part, whose dampers depend on `ω` itself).
    pub fn evaluate_triplets_at(&mut self, omega: T) -> &[(usize, usize, T)] {
        self.update(omega * omega, omega);
        self.triplets()
    }

    /// The triplets of the current element matrices.
    fn triplets(&mut self) -> &[(usize, usize, T)] {
        let list = &mut self.triplets;
        list.clear();
        assemble(&self.blocks, &self.mats, &self.inputs, &self.picks, |r, c, v| {
            list.push((r, c, v))
        });
        &self.triplets
    }
}

/// Emits every contribution `(row, column, value)` of the stacked matrix, in a fixed order:
/// the matrix is their sum, accumulated from zero in that order.
fn assemble<T: Scalar>(
    blocks: &[BlockRow],
    mats: &[Matrix4<T>],
    inputs: &[Vec<Source>],
    picks: &[Pick],
    mut emit: impl FnMut(usize, usize, T),
) {
    for b in blocks {
        for (slot, src, din) in &b.inputs {
            let m = &mats[*slot];
            match src {
                Source::Columns(col) => {
                    for i in 0..b.dim {
                        for e in 0..*din {
                            emit(b.row + i, col + e, m[(i, e)]);
                        }
                    }
                }
                Source::Boundary(cols) => {
                    for (e, ce) in cols.iter().enumerate() {
                        if let Some((col, f)) = ce {
                            for i in 0..b.dim {
                                emit(b.row + i, *col, m[(i, e)] * T::from_real(*f));
                            }
                        }
                    }
                }
            }
        }
        // `x − a` and `x + (−a)` are the same floating-point operation.
        match &b.own {
            Source::Columns(col) => {
                for i in 0..b.dim {
                    emit(b.row + i, col + i, -T::one());
                }
            }
            Source::Boundary(cols) => {
                for (i, ce) in cols.iter().enumerate() {
                    if let Some((col, f)) = ce {
                        emit(b.row + i, *col, -T::from_real(*f));
                    }
                }
            }
        }
    }
    for p in picks {
        match &inputs[p.component][p.input] {
            Source::Columns(col) => emit(p.row, col + p.entry, T::from_real(p.sign)),
            Source::Boundary(cols) => {
                if let Some((col, f)) = cols[p.entry] {
                    emit(p.row, col, T::from_real(p.sign * f));
                }
            }
        }
    }
}
