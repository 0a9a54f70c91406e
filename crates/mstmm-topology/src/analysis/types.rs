//! The public types of the analysis: options ([`AnalysisOptions`], [`InputOrder`],
//! [`Numbering`]) and its result ([`Analysis`] of [`Part`]s, each a tree of [`Component`]s with
//! its [`Boundary`]s, [`Cut`]s and [`Follower`] forces).

use crate::model::{BeamEnd, BoundaryCondition, CutRef, EndRef, SpringEnd, ValidModel};
use mstmm_elements::{BeamSegment, Direction, DummyBody, PointElement, TranslationalSpring};
use std::collections::HashMap;

/// A port of a dummy body, as the topology names it.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PortRef {
    /// The beam side at `x < x₀` (a beam piece, a point element or the beam's start boundary).
    Before,
    /// The beam side at `x > x₀`.
    After,
    /// The spring called by this name (also when that spring is cut at this body: the cut
    /// boundary takes its place).
    Spring(String),
}

/// Override of the input order of one dummy body.
#[derive(Debug, Clone, PartialEq)]
pub struct InputOrder {
    /// Beam the body sits on.
    pub beam: String,
    /// Position of the body on the beam, m.
    pub x: f64,
    /// All inputs of the body, dominant first.
    pub order: Vec<PortRef>,
}

/// How components are labelled in dumps.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Numbering {
    /// Names: pieces `beam(x0,x1)`, bodies `beam@x`, springs and point elements by name,
    /// beam ends `beam.start` / `beam.end`.
    #[default]
    Names,
    /// Explicit labels (e.g. the seed's numbers), keyed by [`ComponentKey`]; bodies' equation
    /// rows are then ordered by label (numerically where labels are numbers).
    Labels(HashMap<ComponentKey, String>),
}

/// A model-level identity of a component, independent of the analysis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ComponentKey {
    /// The `index`-th beam piece (0-based, from the start) of beam `beam`.
    Piece {
        /// Beam index.
        beam: usize,
        /// Piece index along the beam.
        index: usize,
    },
    /// The `index`-th dummy body (0-based, from the start) of beam `beam`.
    Body {
        /// Beam index.
        beam: usize,
        /// Body index along the beam.
        index: usize,
    },
    /// Spring (between two beams) `index`.
    Spring(usize),
    /// Point element `index` of [`ValidModel::points`].
    Point(usize),
}

/// Options of the analysis; every field defaults to the documented rule.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AnalysisOptions {
    /// Root boundary. Default: the start of the first beam (in file order) of each part.
    pub root: Option<EndRef>,
    /// Virtual cuts. Default: springs are added to the tree in file order (end `a`, then `b`);
    /// a spring end that would close a loop is cut.
    pub cuts: Option<Vec<CutRef>>,
    /// Input orders of bodies. Default: beam side before, beam side after, then springs in
    /// file order (end `a` before `b`); cut boundaries sit where their spring would.
    pub input_orders: Vec<InputOrder>,
    /// Labels.
    pub numbering: Numbering,
}

/// What a component is.
#[derive(Debug, Clone, PartialEq)]
pub enum ComponentKind {
    /// A beam piece from `x0` to `x1` (`x0 ≤ x1`), made of property segments.
    Piece {
        /// Beam index.
        beam: usize,
        /// Start of the piece, m.
        x0: f64,
        /// End of the piece, m.
        x1: f64,
        /// Property segments from `x0` to `x1`.
        segments: Vec<BeamSegment>,
        /// Transfer direction (from input end to output end).
        direction: Direction,
    },
    /// A translational spring between two beams.
    Spring {
        /// Spring index.
        spring: usize,
        /// The element.
        element: TranslationalSpring,
        /// The end at the spring's input.
        input_end: SpringEnd,
    },
    /// A point element on a beam.
    Point {
        /// Index into [`ValidModel::points`].
        item: usize,
        /// Beam index.
        beam: usize,
        /// Position, m.
        x: f64,
        /// The element.
        element: PointElement,
        /// Transfer direction.
        direction: Direction,
    },
    /// A massless dummy body at a beam point.
    Body {
        /// Beam index.
        beam: usize,
        /// Position, m.
        x: f64,
        /// The body's ports and blocks.
        body: DummyBody,
        /// The output port.
        output_port: PortRef,
        /// The input ports, dominant first.
        input_ports: Vec<PortRef>,
    },
}

/// Where a component's output goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Downstream {
    /// Into input `input` of component `id`.
    Component {
        /// Component index.
        id: usize,
        /// Input index at that component.
        input: usize,
    },
    /// Into the root boundary.
    Root,
}

/// What feeds an input of a component.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Upstream {
    /// The output of another component.
    Component(usize),
    /// A tip boundary.
    Boundary(usize),
}

/// A component of the tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    /// Label in the numbering in use.
    pub label: String,
    /// Model-level identity.
    pub key: ComponentKey,
    /// What it is.
    pub kind: ComponentKind,
    /// Where its output goes.
    pub output: Downstream,
    /// What feeds each input (one for a chain element, several for a body).
    pub inputs: Vec<Upstream>,
}

impl Component {
    /// Dimension of the output state (4 beam, 2 spring).
    pub fn output_dim(&self) -> usize {
        match &self.kind {
            ComponentKind::Spring { .. } => 2,
            ComponentKind::Body { body, .. } => body.output().dim(),
            _ => 4,
        }
    }
    /// Dimension of input `k`.
    pub fn input_dim(&self, k: usize) -> usize {
        match &self.kind {
            ComponentKind::Spring { .. } => 2,
            ComponentKind::Body { body, .. } => body.inputs()[k].dim(),
            _ => 4,
        }
    }
}

/// What a boundary is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoundaryKind {
    /// A beam end with its condition.
    BeamEnd {
        /// Beam index.
        beam: usize,
        /// Which end.
        end: BeamEnd,
        /// Condition.
        condition: BoundaryCondition,
    },
    /// The body side of virtual cut `cut`: a spring-type input of the body.
    CutBody {
        /// Cut index.
        cut: usize,
    },
    /// The spring side of virtual cut `cut`: the spring's input end.
    CutSpring {
        /// Cut index.
        cut: usize,
    },
}

/// A boundary state vector.
#[derive(Debug, Clone, PartialEq)]
pub struct Boundary {
    /// Label, e.g. `1,0` or `core.start` (printed as `Z_{label}`).
    pub label: String,
    /// What it is.
    pub kind: BoundaryKind,
    /// The component it belongs to.
    pub component: usize,
}

impl Boundary {
    /// Number of state entries.
    pub fn dim(&self) -> usize {
        match self.kind {
            BoundaryKind::BeamEnd { .. } => 4,
            _ => 2,
        }
    }
    /// For each entry, whether it is known to be zero (beam ends only).
    pub fn known_zero(&self) -> Vec<bool> {
        match self.kind {
            BoundaryKind::BeamEnd { condition, .. } => condition.known_zero().to_vec(),
            _ => vec![false; 2],
        }
    }
}

/// A virtual cut between a dummy body and a spring: `Z_body = C·Z_spring`, `C = diag(1, −1)`
/// ([`CUT_C`](mstmm_elements::CUT_C)).
#[derive(Debug, Clone, PartialEq)]
pub struct Cut {
    /// Spring index.
    pub spring: usize,
    /// The spring end at which the loop is cut.
    pub end: SpringEnd,
    /// The body (component index).
    pub body: usize,
    /// The spring (component index).
    pub spring_component: usize,
    /// Boundary on the body side (`Z_{body,0}`).
    pub body_boundary: usize,
    /// Boundary on the spring side (`Z_{body,spring}`).
    pub spring_boundary: usize,
}

/// A follower point force (the thrust of a beam under the inertial axial model): it acts at the
/// `x0` end of piece `component`, the beam's first piece, between that piece and whatever lies
/// before it at its start (the start boundary, point elements, a body), in the piece's transfer.
///
/// It is carried by the piece and not by a component of its own so that every component kind,
/// and the tree, stay those of the seed; the compiler applies
/// [`FollowerForce`](mstmm_elements::FollowerForce) at the piece's `x0` end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Follower {
    /// The piece (component index) at whose `x0` end the force acts.
    pub component: usize,
    /// Beam index.
    pub beam: usize,
    /// Position (the piece's `x0`), m.
    pub x: f64,
    /// The thrust `T`, N, compressive positive.
    pub thrust: f64,
}

/// One connected part of the model, opened into a tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// Beams in the part (indices, ascending).
    pub beams: Vec<usize>,
    /// Components in depth-first pre-order from the root (the root component is 0).
    pub components: Vec<Component>,
    /// Boundaries: the root first, then the tips in column order.
    pub boundaries: Vec<Boundary>,
    /// The virtual cuts.
    pub cuts: Vec<Cut>,
    /// Bodies (component indices) in the order of their equation rows.
    pub bodies: Vec<usize>,
    /// Number of independent loops (`E − V + 1` of the part's graph).
    pub loops: usize,
    /// The follower forces of the part's beams (inertial axial model with thrust), by beam.
    pub followers: Vec<Follower>,
}

impl Part {
    /// The follower force acting at the `x0` end of piece `component`, if any.
    pub fn follower_at(&self, component: usize) -> Option<&Follower> {
        self.followers.iter().find(|f| f.component == component)
    }

    /// The root boundary.
    pub fn root(&self) -> &Boundary {
        &self.boundaries[0]
    }
    /// The tip boundaries (all but the root), in column order.
    pub fn tips(&self) -> std::ops::Range<usize> {
        1..self.boundaries.len()
    }
    /// Unknown boundary entries after the cut relations and boundary conditions: the unknown
    /// entries of beam-end boundaries plus both entries of each cut's spring-side boundary.
    pub fn unknowns(&self) -> usize {
        self.boundaries
            .iter()
            .filter(|b| !matches!(b.kind, BoundaryKind::CutBody { .. }))
            .map(|b| b.known_zero().iter().filter(|k| !**k).count())
            .sum()
    }
}

/// The analysed model.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The validated model.
    pub model: ValidModel,
    /// Connected parts, each analysed on its own (their spectra are merged).
    pub parts: Vec<Part>,
}

impl Analysis {
    /// Independent loops over all parts (`E − V + parts`).
    pub fn loops(&self) -> usize {
        self.parts.iter().map(|p| p.loops).sum()
    }
    /// Boundary state vectors after cutting, over all parts.
    pub fn boundaries(&self) -> usize {
        self.parts.iter().map(|p| p.boundaries.len()).sum()
    }
    /// Unknown boundary entries, over all parts.
    pub fn unknowns(&self) -> usize {
        self.parts.iter().map(|p| p.unknowns()).sum()
    }
}
