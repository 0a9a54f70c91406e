//! The fast numeric evaluator of `U_all(ω)` and of the reduced square matrix `Ū_all(ω)`.
//!
//! Per evaluation every element matrix is computed once, the product of chain elements
//! between two bodies (a "stretch") is formed once, and each tip's block below every body on
//! its path costs two 4×4 products: the work grows linearly with the number of components
//! for a given set of tips. All storage is allocated when the evaluator is built; an
//! evaluation allocates nothing.

use crate::symbolic::{PartEquations, RowKind, Selector};
use mstmm_elements::{BeamSegment, Direction, FollowerForce, Scalar, CUT_C};
use mstmm_topology::{BoundaryKind, ComponentKind, Part, Upstream};
use nalgebra::{DMatrix, Matrix4};

/// Which stage of `U_all` to assemble.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Every boundary has its own columns (the seed's Eq. 10).
    Full,
    /// The cut relations folded in (Eq. 12).
    AfterCuts,
    /// Known-zero boundary entries removed: the square matrix of the solver.
    Reduced,
}

/// An ω-dependent element matrix.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Elem {
    Piece {
        segments: Vec<BeamSegment>,
        direction: Direction,
        /// The follower force at the piece's `x0` end (the thrust of its beam, inertial model).
        follower: Option<FollowerForce>,
    },
    Point {
        element: mstmm_elements::PointElement,
        direction: Direction,
    },
    /// A damped spring: its `K(ω)` depends on `ω` (an elastic one is constant).
    Spring {
        element: mstmm_elements::TranslationalSpring,
    },
}

#[derive(Debug, Clone, Copy)]
enum Op {
    /// `mats[dst] = mats[a] · mats[b]`.
    Mul { dst: usize, a: usize, b: usize },
    /// `mats[dst] = mats[src]`.
    Copy { dst: usize, src: usize },
}

/// One scalar contribution `U[row, column(boundary, entry)] += coef · mats[slot][(w_row, entry)]`.
#[derive(Debug, Clone, Copy)]
struct Scatter {
    row: usize,
    boundary: usize,
    entry: usize,
    slot: usize,
    w_row: usize,
    coef: f64,
}

/// Column map of one stage: `(boundary, entry) → Some((column, factor))`.
type ColumnMap = Vec<Vec<Option<(usize, f64)>>>;

/// Numeric evaluator of one part's `U_all` at any `ω²` (real or complex).
#[derive(Debug, Clone)]
pub struct Evaluator<T: Scalar> {
    /// The element matrices to compute at each `ω` (one of each set of identical pieces).
    elems: Vec<(usize, Elem)>,
    /// `(slot, source)`: a piece identical to the one in slot `source` (the same segments,
    /// direction and follower force: identical boosters), whose matrix is copied.
    copies: Vec<(usize, usize)>,
    /// The `(ω², ω)` of the element matrices in `mats`, if any.
    updated_at: Option<(T, T)>,
    /// Slot of element matrix `(component, input)`.
    elem_slot: Vec<Vec<usize>>,
    ops: Vec<Op>,
    scatter: Vec<Scatter>,
    maps: [ColumnMap; 3],
    widths: [usize; 3],
    rows: usize,
    root_dim: usize,
    mats: Vec<Matrix4<T>>,
    out: [DMatrix<T>; 3],
    /// Whether an element depends on `ω` itself, not only on `ω²` (a damper or a loss factor).
    damped: bool,
}

/// Slots of `W(anchor, tip)`: anchor `None` is the root, `Some((j, k))` input `k` of body `j`.
type WSlots = std::collections::HashMap<(Option<(usize, usize)>, usize), usize>;

/// The slot holding the identity matrix.
const IDENTITY: usize = 0;

impl<T: Scalar> Evaluator<T> {
    /// Builds the evaluator of `part` from its compiled rows.
    pub fn new(part: &Part, eq: &PartEquations) -> Self {
        let (elems, elem_slot, mut mats) = build_elements::<T>(part);
        // W slots: for every anchor (root = None, or body input (j, k)) and tip below it, the
        // matrix mapping the tip state to the state entering the anchor.
        let mut ops = Vec::new();
        let mut w = WSlots::default();
        build_anchor(part, None, &elem_slot, &mut mats, &mut ops, &mut w);
        // Scatter list.
        let mut scatter = Vec::new();
        let mut row0 = 0;
        for row in &eq.rows {
            for t in &row.terms {
                // Per row, the entries of the input state it takes with their coefficients: a
                // selector (1), plus the lever of a spring port at an arm.
                type Select = Vec<Vec<(usize, f64)>>;
                let (anchor, select): (Option<(usize, usize)>, Select) = match (&row.kind, &t.selector) {
                    (RowKind::Transfer, _) => (None, (0..4).map(|r| vec![(r, 1.0)]).collect()),
                    (_, Some((j, k, sel))) => {
                        let block = match sel {
                            Selector::H(b) | Selector::E(b) => b,
                        };
                        let picks = (0..block.rows)
                            .map(|i| {
                                (0..block.cols)
                                    .filter(|&m| block.get(i, m) != 0.0)
                                    .map(|m| (m, block.get(i, m)))
                                    .collect()
                            })
                            .collect();
                        (Some((*j, *k)), picks)
                    }
                    _ => unreachable!("G and S terms carry a selector"),
                };
                let slot = w[&(anchor, t.boundary)];
                for (i, entries) in select.iter().enumerate() {
                    for &(w_row, c) in entries {
                        for e in 0..part.boundaries[t.boundary].dim() {
                            scatter.push(Scatter {
                                row: row0 + i,
                                boundary: t.boundary,
                                entry: e,
                                slot,
                                w_row,
                                coef: t.sign * c,
                            });
                        }
                    }
                }
            }
            row0 += row.height();
        }
        // Column maps: Z_all = [tips in order, root].
        let mut order: Vec<usize> = part.tips().collect();
        order.push(0);
        let mut maps: [ColumnMap; 3] = std::array::from_fn(|_| vec![Vec::new(); part.boundaries.len()]);
        let mut widths = [0; 3];
        for (s, map) in maps.iter_mut().enumerate() {
            let mut col = 0;
            for &b in &order {
                let bd = &part.boundaries[b];
                let known = bd.known_zero();
                map[b] = (0..bd.dim())
                    .map(|e| {
                        let skip = match s {
                            0 => false,
                            1 => matches!(bd.kind, BoundaryKind::CutBody { .. }),
                            _ => matches!(bd.kind, BoundaryKind::CutBody { .. }) || known[e],
                        };
                        if skip {
                            None
                        } else {
                            col += 1;
                            Some((col - 1, 1.0))
                        }
                    })
                    .collect();
            }
            widths[s] = col;
            if s > 0 {
                for cut in &part.cuts {
                    let spring_cols = map[cut.spring_boundary].clone();
                    map[cut.body_boundary] = (0..2).map(|e| spring_cols[e].map(|(c, f)| (c, f * CUT_C[e]))).collect();
                }
            }
        }
        let rows = row0;
        let out = std::array::from_fn(|s| DMatrix::zeros(rows, widths[s]));
        // Identical pieces are computed once.
        let mut unique: Vec<(usize, Elem)> = Vec::with_capacity(elems.len());
        let mut copies = Vec::new();
        for (slot, e) in elems {
            let twin = if matches!(e, Elem::Piece { .. }) {
                unique.iter().find(|(_, f)| *f == e).map(|(u, _)| *u)
            } else {
                None
            };
            match twin {
                Some(source) => copies.push((slot, source)),
                None => unique.push((slot, e)),
            }
        }
        let elems = unique;
        let damped = elems.iter().any(|(_, e)| match e {
            Elem::Spring { .. } => true,
            Elem::Point { element, .. } => element.is_damped(),
            Elem::Piece { .. } => false,
        });
        Self {
            damped,
            elems,
            copies,
            updated_at: None,
            elem_slot,
            ops,
            scatter,
            maps,
            widths,
            rows,
            root_dim: part.root().dim(),
            mats,
            out,
        }
    }

    /// Number of scalar rows.
    pub fn rows(&self) -> usize {
        self.rows
    }
    /// Number of columns at `stage`.
    pub fn columns(&self, stage: Stage) -> usize {
        self.widths[stage as usize]
    }
    /// `(column, factor)` of entry `entry` of boundary `boundary` at `stage` (`None` when the
    /// entry is known to be zero; cut body-side entries map to the spring side with `C`).
    pub fn column_of(&self, stage: Stage, boundary: usize, entry: usize) -> Option<(usize, f64)> {
        self.maps[stage as usize][boundary][entry]
    }

    /// Element matrix of input `k` of component `c` at the last evaluated `ω²` (4×4, with a
    /// 2-state element in its top-left corner).
    pub fn element(&self, c: usize, k: usize) -> &Matrix4<T> {
        &self.mats[self.elem_slot[c][k]]
    }

    /// Computes the element matrices at `ω²` (a damped element at `ω = √ω²`, the principal
    /// root: see [`update_elements_at`](Self::update_elements_at)).
    pub fn update_elements(&mut self, omega_sq: T) {
        self.update_at(omega_sq, omega_sq.sqrt());
    }

    /// The element matrices at `(ω², ω)`, unless they are already those of exactly these
    /// values (the cluster screen's equilibration and its solve evaluate one centre twice).
    fn update_at(&mut self, omega_sq: T, omega: T) {
        if self.updated_at == Some((omega_sq, omega)) {
            return;
        }
        update_elements(&self.elems, &mut self.mats, omega_sq, omega);
        self.copy_twins();
        self.updated_at = Some((omega_sq, omega));
    }

    /// The matrices of the pieces identical to a computed one.
    fn copy_twins(&mut self) {
        for &(slot, source) in &self.copies {
            self.mats[slot] = self.mats[source];
        }
    }

    /// Computes the element matrices at `ω` (a damped element's `K(ω)` is linear in `ω`, so the
    /// branch of `√ω²` matters; the others depend on `ω²` only).
    pub fn update_elements_at(&mut self, omega: T) {
        self.update_at(omega * omega, omega);
    }

    /// Whether an element depends on `ω` itself (a damper, a spring's loss factor): the part's
    /// matrix is then a function of `ω`, to be evaluated with [`evaluate_at`](Self::evaluate_at)
    /// in complex arithmetic.
    pub fn is_damped(&self) -> bool {
        self.damped
    }

    /// Evaluates `U_all(ω²)` at `stage`; the returned matrix lives in the evaluator.
    pub fn evaluate(&mut self, omega_sq: T, stage: Stage) -> &DMatrix<T> {
        self.update_elements(omega_sq);
        self.assemble(stage)
    }

    /// Evaluates `U_all` at the frequency `ω` (complex for a damped part) at `stage`.
    pub fn evaluate_at(&mut self, omega: T, stage: Stage) -> &DMatrix<T> {
        self.update_elements_at(omega);
        self.assemble(stage)
    }

    /// The products and the scatter of `U_all` from the current element matrices.
    fn assemble(&mut self, stage: Stage) -> &DMatrix<T> {
        for op in &self.ops {
            match *op {
                Op::Mul { dst, a, b } => self.mats[dst] = self.mats[a] * self.mats[b],
                Op::Copy { dst, src } => self.mats[dst] = self.mats[src],
            }
        }
        let s = stage as usize;
        let out = &mut self.out[s];
        out.fill(T::zero());
        let map = &self.maps[s];
        for sc in &self.scatter {
            if let Some((col, f)) = map[sc.boundary][sc.entry] {
                let v = self.mats[sc.slot][(sc.w_row, sc.entry)] * T::from_real(sc.coef * f);
                out[(sc.row, col)] += v;
            }
        }
        // −I for the root state in the T rows.
        for e in 0..self.root_dim {
            if let Some((col, f)) = map[0][e] {
                out[(e, col)] -= T::from_real(f);
            }
        }
        &self.out[s]
    }
}

/// `(ω-dependent elements, slots per component input, arena)` of [`build_elements`].
pub(crate) type Elements<T> = (Vec<(usize, Elem)>, Vec<Vec<usize>>, Vec<Matrix4<T>>);

/// Element matrices of every component: `(slot, kind)` of the ω-dependent ones, the slot of
/// each `(component, input)`, and the arena (slot 0 is the identity).
pub(crate) fn build_elements<T: Scalar>(part: &Part) -> Elements<T> {
    let mut mats: Vec<Matrix4<T>> = vec![Matrix4::identity()];
    let mut elems = Vec::new();
    let mut elem_slot = Vec::new();
    let real = |m: &Matrix4<f64>| m.map(T::from_real);
    for (c, comp) in part.components.iter().enumerate() {
        let mut slots = Vec::new();
        match &comp.kind {
            ComponentKind::Piece {
                segments, direction, ..
            } => {
                slots.push(mats.len());
                mats.push(Matrix4::identity());
                elems.push((
                    slots[0],
                    Elem::Piece {
                        segments: segments.clone(),
                        direction: *direction,
                        follower: follower_of(part, c),
                    },
                ));
            }
            ComponentKind::Point { element, direction, .. } => {
                slots.push(mats.len());
                mats.push(Matrix4::identity());
                elems.push((
                    slots[0],
                    Elem::Point {
                        element: *element,
                        direction: *direction,
                    },
                ));
            }
            ComponentKind::Spring { element, .. } => {
                slots.push(mats.len());
                if element.is_damped() {
                    mats.push(Matrix4::zeros());
                    elems.push((slots[0], Elem::Spring { element: *element }));
                } else {
                    let mut m = Matrix4::zeros();
                    m.fixed_view_mut::<2, 2>(0, 0).copy_from(&element.transfer::<T>());
                    mats.push(m);
                }
            }
            ComponentKind::Body { body, .. } => {
                for k in 0..body.inputs().len() {
                    slots.push(mats.len());
                    mats.push(real(&body.transfer_block(k).data));
                }
            }
        }
        elem_slot.push(slots);
    }
    (elems, elem_slot, mats)
}

/// The follower force at the `x0` end of piece `c` of `part`, if any.
pub(crate) fn follower_of(part: &Part, c: usize) -> Option<FollowerForce> {
    part.follower_at(c)
        .map(|f| FollowerForce::new(f.thrust).expect("the thrust of a valid model is finite"))
}

/// Recomputes the ω-dependent element matrices in `mats` at `ω²` (`omega_sq`), damped
/// elements at `ω` (`omega`, a root of `omega_sq`).
pub(crate) fn update_elements<T: Scalar>(elems: &[(usize, Elem)], mats: &mut [Matrix4<T>], omega_sq: T, omega: T) {
    for (slot, e) in elems {
        match e {
            Elem::Piece {
                segments,
                direction,
                follower,
            } => {
                let mut m = Matrix4::identity();
                match direction {
                    Direction::Along => {
                        // The follower acts at x0, where the transfer enters the piece.
                        if let Some(f) = follower {
                            m = f.transfer(*direction);
                        }
                        for s in segments {
                            m = s.transfer(omega_sq) * m;
                        }
                    }
                    Direction::Against => {
                        for s in segments.iter().rev() {
                            m = s.reverse_transfer(omega_sq) * m;
                        }
                        if let Some(f) = follower {
                            m = f.transfer::<T>(*direction) * m;
                        }
                    }
                }
                mats[*slot] = m;
            }
            Elem::Point { element, direction } => mats[*slot] = element.transfer_at(*direction, omega_sq, omega),
            // Eq. 5 with the dynamic stiffness K(ω).
            Elem::Spring { element } => mats[*slot]
                .fixed_view_mut::<2, 2>(0, 0)
                .copy_from(&element.transfer_at::<T>(omega)),
        }
    }
}

/// Emits the ops that form `W(anchor, tip)` for every tip below `anchor` and records their
/// slots. The anchor is the root (`None`) or a body input `(j, k)`.
fn build_anchor<T: Scalar>(
    part: &Part,
    anchor: Option<(usize, usize)>,
    elem_slot: &[Vec<usize>],
    mats: &mut Vec<Matrix4<T>>,
    ops: &mut Vec<Op>,
    w: &mut WSlots,
) {
    // Walk down the chain below the anchor.
    let mut next = match anchor {
        None => Upstream::Component(0),
        Some((j, k)) => part.components[j].inputs[k],
    };
    let mut stretch = IDENTITY;
    let alloc = |mats: &mut Vec<Matrix4<T>>| {
        mats.push(Matrix4::zeros());
        mats.len() - 1
    };
    loop {
        match next {
            Upstream::Boundary(b) => {
                w.insert((anchor, b), stretch);
                return;
            }
            Upstream::Component(c) => {
                if let ComponentKind::Body { .. } = part.components[c].kind {
                    for k in 0..part.components[c].inputs.len() {
                        build_anchor(part, Some((c, k)), elem_slot, mats, ops, w);
                        // SE = stretch · E(c, k); W(anchor, t) = SE · W((c, k), t).
                        let se = alloc(mats);
                        ops.push(Op::Mul {
                            dst: se,
                            a: stretch,
                            b: elem_slot[c][k],
                        });
                        let tips: Vec<(usize, usize)> = w
                            .iter()
                            .filter(|((a, _), _)| *a == Some((c, k)))
                            .map(|((_, t), s)| (*t, *s))
                            .collect();
                        for (t, s) in tips {
                            let dst = alloc(mats);
                            ops.push(Op::Mul { dst, a: se, b: s });
                            w.insert((anchor, t), dst);
                        }
                    }
                    return;
                }
                let e = elem_slot[c][0];
                if stretch == IDENTITY {
                    let dst = alloc(mats);
                    ops.push(Op::Copy { dst, src: e });
                    stretch = dst;
                } else {
                    let dst = alloc(mats);
                    ops.push(Op::Mul { dst, a: stretch, b: e });
                    stretch = dst;
                }
                next = part.components[c].inputs[0];
            }
        }
    }
}
