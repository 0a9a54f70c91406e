//! Topology analysis: the component graph (petgraph), connected parts, root, spanning tree,
//! independent loops and their virtual cuts, transfer directions and input orders.

use crate::error::TopologyError;
use crate::model::{BeamEnd, BoundaryCondition, CutRef, EndRef, SpringEnd, ValidModel, POSITION_TOLERANCE};
use mstmm_elements::{BeamSegment, Direction, DummyBody, PointElement, Port, Side, TranslationalSpring};
use petgraph::graph::{NodeIndex, UnGraph};
use petgraph::unionfind::UnionFind;
use petgraph::visit::EdgeRef;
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

/// A virtual cut between a dummy body and a spring: `Z_body = C·Z_spring`, `C = diag(1, −1)`.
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

/// The cut relation matrix `C = diag(1, −1)` (the seed's Eq. 11b).
pub const CUT_C: [f64; 2] = [1.0, -1.0];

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

// ---------------------------------------------------------------------------------------------
// Graph construction.

/// A node of the component graph before orientation.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Proto {
    Piece {
        beam: usize,
        index: usize,
        x0: f64,
        x1: f64,
    },
    Point {
        item: usize,
    },
    Body {
        beam: usize,
        index: usize,
        x: f64,
    },
    Spring {
        spring: usize,
    },
    End {
        beam: usize,
        end: BeamEnd,
    },
}

/// How an edge meets a node.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Link {
    /// Towards smaller x along the beam (the node's Before side).
    Before,
    /// Towards larger x.
    After,
    /// A spring's end (at the spring node, or at the body node it attaches to).
    SpringAt(usize, SpringEnd),
    /// A beam-end boundary.
    EndPort,
}

#[derive(Debug, Clone, Copy)]
struct Edge {
    link_u: Link,
    link_v: Link,
}

struct ModelGraph {
    graph: UnGraph<Proto, Edge>,
    ends: HashMap<(usize, BeamEnd), NodeIndex>,
    spring_edges: Vec<[petgraph::graph::EdgeIndex; 2]>,
}

fn link_at(g: &UnGraph<Proto, Edge>, e: petgraph::graph::EdgeReference<'_, Edge>, node: NodeIndex) -> Link {
    // `edges(node)` of an undirected graph reports `node` as the source; the stored endpoint
    // order tells which link belongs to which end.
    let (u, _) = g.edge_endpoints(e.id()).expect("edge exists");
    if u == node {
        e.weight().link_u
    } else {
        e.weight().link_v
    }
}

/// A point of a beam where elements attach: `(x, point elements, spring ends)`.
type Station = (f64, Vec<usize>, Vec<(usize, SpringEnd)>);

fn station(list: &mut Vec<Station>, x: f64, tol: f64) -> &mut Station {
    match list.iter().position(|s| (s.0 - x).abs() <= tol) {
        Some(i) => &mut list[i],
        None => {
            list.push((x, Vec::new(), Vec::new()));
            list.last_mut().expect("just pushed")
        }
    }
}

fn build_graph(model: &ValidModel) -> ModelGraph {
    let mut graph = UnGraph::<Proto, Edge>::new_undirected();
    let mut ends = HashMap::new();
    // Stations per beam: (x, point elements, spring ends), coincident points merged.
    let mut stations: Vec<Vec<Station>> = vec![Vec::new(); model.beams.len()];
    for (i, p) in model.points.iter().enumerate() {
        station(
            &mut stations[p.at.beam],
            p.at.x,
            POSITION_TOLERANCE * model.beams[p.at.beam].length,
        )
        .1
        .push(i);
    }
    for (s, spring) in model.springs.iter().enumerate() {
        for (end, at) in [(SpringEnd::A, spring.a), (SpringEnd::B, spring.b)] {
            let tol = POSITION_TOLERANCE * model.beams[at.beam].length;
            station(&mut stations[at.beam], at.x, tol).2.push((s, end));
        }
    }
    for list in stations.iter_mut() {
        list.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    let mut spring_attach: HashMap<(usize, SpringEnd), NodeIndex> = HashMap::new();
    for (b, beam) in model.beams.iter().enumerate() {
        let start = graph.add_node(Proto::End {
            beam: b,
            end: BeamEnd::Start,
        });
        ends.insert((b, BeamEnd::Start), start);
        let mut prev = (start, Link::EndPort);
        let mut x_prev = 0.0;
        let (mut n_piece, mut n_body) = (0, 0);
        let tol = POSITION_TOLERANCE * beam.length;
        let chain = |graph: &mut UnGraph<Proto, Edge>, prev: &mut (NodeIndex, Link), node: NodeIndex| {
            graph.add_edge(
                prev.0,
                node,
                Edge {
                    link_u: prev.1,
                    link_v: Link::Before,
                },
            );
            *prev = (node, Link::After);
        };
        for (x, pts, sprs) in &stations[b] {
            let x = *x;
            if x - x_prev > tol {
                let n = graph.add_node(Proto::Piece {
                    beam: b,
                    index: n_piece,
                    x0: x_prev,
                    x1: x,
                });
                n_piece += 1;
                chain(&mut graph, &mut prev, n);
            }
            for &i in pts {
                let n = graph.add_node(Proto::Point { item: i });
                chain(&mut graph, &mut prev, n);
            }
            if !sprs.is_empty() {
                let n = graph.add_node(Proto::Body {
                    beam: b,
                    index: n_body,
                    x,
                });
                n_body += 1;
                chain(&mut graph, &mut prev, n);
                for &(s, end) in sprs {
                    spring_attach.insert((s, end), n);
                }
            }
            x_prev = x;
        }
        if beam.length - x_prev > tol {
            let n = graph.add_node(Proto::Piece {
                beam: b,
                index: n_piece,
                x0: x_prev,
                x1: beam.length,
            });
            chain(&mut graph, &mut prev, n);
        }
        let end = graph.add_node(Proto::End {
            beam: b,
            end: BeamEnd::End,
        });
        ends.insert((b, BeamEnd::End), end);
        graph.add_edge(
            prev.0,
            end,
            Edge {
                link_u: prev.1,
                link_v: Link::EndPort,
            },
        );
    }
    let mut spring_edges = Vec::new();
    for s in 0..model.springs.len() {
        let n = graph.add_node(Proto::Spring { spring: s });
        let mut pair = Vec::new();
        for end in [SpringEnd::A, SpringEnd::B] {
            let body = spring_attach[&(s, end)];
            pair.push(graph.add_edge(
                n,
                body,
                Edge {
                    link_u: Link::SpringAt(s, end),
                    link_v: Link::SpringAt(s, end),
                },
            ));
        }
        spring_edges.push([pair[0], pair[1]]);
    }
    ModelGraph {
        graph,
        ends,
        spring_edges,
    }
}

fn end_name(end: SpringEnd) -> &'static str {
    match end {
        SpringEnd::A => "a",
        SpringEnd::B => "b",
    }
}

/// Formats a position for labels: shortest round-trip form, in exponent form outside
/// `[1e-5, 1e15)` and `0` for both zeros ([`mstmm_elements::compact`]).
pub fn fmt_x(x: f64) -> String {
    mstmm_elements::compact(x)
}

/// Analyses a validated model.
///
/// # Errors
/// [`TopologyError`] if an override names an unknown beam or spring, if the requested cuts do
/// not open every loop exactly once, or if an input order names no dummy body, names one twice
/// or does not list exactly the body's inputs.
pub fn analyse(model: ValidModel, options: &AnalysisOptions) -> Result<Analysis, TopologyError> {
    // Overrides in the model file apply where the caller sets none.
    let mut merged = options.clone();
    if let Some(spec) = &model.spec.analysis {
        if merged.root.is_none() {
            merged.root = spec.root.clone();
        }
        if merged.cuts.is_none() {
            merged.cuts = spec.cuts.clone();
        }
    }
    let options = &merged;
    let mg = build_graph(&model);
    let g = &mg.graph;
    let n = g.node_count();
    // Every input order must name a dummy body, once; otherwise it would be silently ignored.
    for (k, o) in options.input_orders.iter().enumerate() {
        let beam = model.beam_index(&o.beam).ok_or_else(|| TopologyError::UnknownBeam {
            item: format!("input order at {}@{}", o.beam, fmt_x(o.x)),
            beam: o.beam.clone(),
        })?;
        let tol = 1e-9 * model.beams[beam].length;
        let body = format!("{}@{}", o.beam, fmt_x(o.x));
        let is_body = g
            .node_weights()
            .any(|w| matches!(*w, Proto::Body { beam: b, x, .. } if b == beam && (o.x - x).abs() <= tol));
        if !is_body {
            return Err(TopologyError::InvalidInputOrder {
                body,
                reason: "no dummy body here (no spring between beams attaches at this point)".to_string(),
            });
        }
        if options.input_orders[..k]
            .iter()
            .any(|p| p.beam == o.beam && (p.x - o.x).abs() <= tol)
        {
            return Err(TopologyError::InvalidInputOrder {
                body,
                reason: "given more than once".to_string(),
            });
        }
    }
    // Connected parts.
    let mut uf_all = UnionFind::<usize>::new(n);
    for e in g.edge_references() {
        uf_all.union(e.source().index(), e.target().index());
    }
    // Cut selection with a union-find: chain edges first, then springs in file order.
    let mut uf = UnionFind::<usize>::new(n);
    for e in g.edge_references() {
        if !matches!(g[e.source()], Proto::Spring { .. }) && !matches!(g[e.target()], Proto::Spring { .. }) {
            uf.union(e.source().index(), e.target().index());
        }
    }
    let requested: Option<Vec<(usize, SpringEnd)>> = match &options.cuts {
        None => None,
        Some(list) => {
            let mut v = Vec::new();
            for c in list {
                let s = model
                    .spring_index(&c.spring)
                    .ok_or_else(|| TopologyError::UnknownSpring {
                        item: "cut".to_string(),
                        spring: c.spring.clone(),
                    })?;
                if v.contains(&(s, c.end)) {
                    return Err(TopologyError::InvalidCuts {
                        reason: format!("spring `{}` end {} is cut twice", c.spring, end_name(c.end)),
                    });
                }
                v.push((s, c.end));
            }
            Some(v)
        }
    };
    let mut cut_edges: Vec<(usize, SpringEnd)> = Vec::new();
    for s in 0..model.springs.len() {
        for (i, end) in [SpringEnd::A, SpringEnd::B].into_iter().enumerate() {
            let e = mg.spring_edges[s][i];
            let (u, v) = g.edge_endpoints(e).expect("edge exists");
            let is_requested = requested.as_ref().map(|r| r.contains(&(s, end)));
            match is_requested {
                Some(true) => cut_edges.push((s, end)),
                Some(false) => {
                    if !uf.union(u.index(), v.index()) {
                        return Err(TopologyError::InvalidCuts {
                            reason: format!(
                                "the loop closed by spring `{}` (end {}) is not cut",
                                model.springs[s].name,
                                end_name(end)
                            ),
                        });
                    }
                }
                None => {
                    if !uf.union(u.index(), v.index()) {
                        cut_edges.push((s, end));
                    }
                }
            }
        }
    }
    if let Some(r) = &requested {
        // Requested cuts must not disconnect the tree: every requested cut must correspond to
        // a loop, i.e. the tree still connects what the full graph connects.
        for &(s, end) in r {
            let e = mg.spring_edges[s][if end == SpringEnd::A { 0 } else { 1 }];
            let (u, v) = g.edge_endpoints(e).expect("edge exists");
            if !uf.equiv(u.index(), v.index()) {
                return Err(TopologyError::InvalidCuts {
                    reason: format!(
                        "cutting spring `{}` at end {} disconnects the model (it is on no loop, or another cut \
                         already opened that loop)",
                        model.springs[s].name,
                        end_name(end)
                    ),
                });
            }
        }
        // Keep the order the user gave.
        cut_edges = r.clone();
    }
    let cut_edge_ids: Vec<petgraph::graph::EdgeIndex> = cut_edges
        .iter()
        .map(|&(s, end)| mg.spring_edges[s][if end == SpringEnd::A { 0 } else { 1 }])
        .collect();

    // Parts, ordered by their lowest beam.
    let mut part_of_beam: Vec<usize> = Vec::new();
    let mut part_reps: Vec<usize> = Vec::new();
    for b in 0..model.beams.len() {
        let rep = uf_all.find(mg.ends[&(b, BeamEnd::Start)].index());
        let p = match part_reps.iter().position(|&r| r == rep) {
            Some(p) => p,
            None => {
                part_reps.push(rep);
                part_reps.len() - 1
            }
        };
        part_of_beam.push(p);
    }
    let root_override = match &options.root {
        None => None,
        Some(r) => {
            let b = model.beam_index(&r.beam).ok_or_else(|| TopologyError::UnknownBeam {
                item: "root".to_string(),
                beam: r.beam.clone(),
            })?;
            Some((b, r.end))
        }
    };
    let mut parts = Vec::new();
    for (p, &rep) in part_reps.iter().enumerate() {
        let beams: Vec<usize> = (0..model.beams.len()).filter(|&b| part_of_beam[b] == p).collect();
        let root = match root_override {
            Some((b, end)) if part_of_beam[b] == p => (b, end),
            _ => (beams[0], BeamEnd::Start),
        };
        let nodes: Vec<NodeIndex> = g.node_indices().filter(|&v| uf_all.find(v.index()) == rep).collect();
        let edges = g
            .edge_references()
            .filter(|e| uf_all.find(e.source().index()) == rep)
            .count();
        let loops = edges + 1 - nodes.len();
        let part_cuts: Vec<usize> = (0..cut_edges.len())
            .filter(|&c| {
                let (u, _) = g.edge_endpoints(cut_edge_ids[c]).expect("edge");
                uf_all.find(u.index()) == rep
            })
            .collect();
        if part_cuts.len() != loops {
            return Err(TopologyError::InvalidCuts {
                reason: format!("{} cut(s) given for {} independent loop(s)", part_cuts.len(), loops),
            });
        }
        parts.push(orient(
            &model,
            &mg,
            root,
            beams,
            loops,
            &part_cuts,
            &cut_edges,
            &cut_edge_ids,
            options,
        )?);
    }
    Ok(Analysis { model, parts })
}

/// Orients one part from its root and builds its components, boundaries and cuts.
fn orient(
    model: &ValidModel,
    mg: &ModelGraph,
    root: (usize, BeamEnd),
    beams: Vec<usize>,
    loops: usize,
    part_cuts: &[usize],
    cut_edges: &[(usize, SpringEnd)],
    cut_edge_ids: &[petgraph::graph::EdgeIndex],
    options: &AnalysisOptions,
) -> Result<Part, TopologyError> {
    let g = &mg.graph;
    let is_cut = |e: petgraph::graph::EdgeIndex| cut_edge_ids.contains(&e);
    // Cuts at each node: (global cut index, is body side).
    let mut cuts_at: HashMap<NodeIndex, Vec<(usize, bool)>> = HashMap::new();
    for &c in part_cuts {
        let (u, v) = g.edge_endpoints(cut_edge_ids[c]).expect("edge");
        let (spring_node, body_node) = if matches!(g[u], Proto::Spring { .. }) {
            (u, v)
        } else {
            (v, u)
        };
        cuts_at.entry(body_node).or_default().push((c, true));
        cuts_at.entry(spring_node).or_default().push((c, false));
    }
    let root_node = mg.ends[&root];
    // An input of a node in the oriented tree: a child node through an edge, or a cut.
    #[derive(Clone, Copy)]
    enum In {
        Child(NodeIndex, Link),
        Cut(usize, Link),
    }
    // Depth-first pre-order with ordered inputs.
    // (node, parent with the link at the parent, output link, inputs).
    type Visit = (NodeIndex, Option<(NodeIndex, Link)>, Link, Vec<In>);
    let mut order: Vec<Visit> = Vec::new();
    let mut stack = vec![(root_node, None::<(NodeIndex, Link)>, Link::EndPort)];
    let mut visited = vec![false; g.node_count()];
    while let Some((node, parent, out_link)) = stack.pop() {
        if visited[node.index()] {
            continue;
        }
        visited[node.index()] = true;
        let mut inputs: Vec<(Link, In)> = Vec::new();
        for e in g.edges(node) {
            if is_cut(e.id()) {
                continue;
            }
            let other = if e.source() == node { e.target() } else { e.source() };
            if Some(other) == parent.map(|p| p.0) && link_at(g, e, node) == out_link {
                continue;
            }
            let link = link_at(g, e, node);
            inputs.push((link, In::Child(other, link)));
        }
        for &(c, _) in cuts_at.get(&node).map(|v| v.as_slice()).unwrap_or(&[]) {
            let (s, end) = cut_edges[c];
            inputs.push((Link::SpringAt(s, end), In::Cut(c, Link::SpringAt(s, end))));
        }
        // Default input order: Before, After, springs by (index, end).
        let rank = |l: &Link| match l {
            Link::Before => (0, 0, 0),
            Link::After => (1, 0, 0),
            Link::SpringAt(s, e) => (2, *s, if *e == SpringEnd::A { 0 } else { 1 }),
            Link::EndPort => (3, 0, 0),
        };
        inputs.sort_by_key(|(l, _)| rank(l));
        if let Proto::Body { beam, x, .. } = g[node] {
            if let Some(ov) = options
                .input_orders
                .iter()
                .find(|o| model.beam_index(&o.beam) == Some(beam) && (o.x - x).abs() <= 1e-9 * model.beams[beam].length)
            {
                let label = format!("{}@{}", model.beams[beam].name, fmt_x(x));
                let mut reordered = Vec::new();
                for p in &ov.order {
                    let pos = inputs.iter().position(|(l, _)| match (p, l) {
                        (PortRef::Before, Link::Before) | (PortRef::After, Link::After) => true,
                        (PortRef::Spring(name), Link::SpringAt(s, _)) => &model.springs[*s].name == name,
                        _ => false,
                    });
                    match pos {
                        Some(i) => reordered.push(inputs.remove(i)),
                        None => {
                            return Err(TopologyError::InvalidInputOrder {
                                body: label,
                                reason: format!("{p:?} is not an input of this body"),
                            })
                        }
                    }
                }
                if !inputs.is_empty() {
                    return Err(TopologyError::InvalidInputOrder {
                        body: label,
                        reason: format!("{} input(s) not listed", inputs.len()),
                    });
                }
                inputs = reordered;
            }
        }
        let ins: Vec<In> = inputs.into_iter().map(|(_, i)| i).collect();
        for i in ins.iter().rev() {
            if let In::Child(c, link) = *i {
                // The child's output link is the link of the same edge at the child.
                let child_link = g
                    .edges(c)
                    .find(|e| {
                        let other = if e.source() == c { e.target() } else { e.source() };
                        other == node && link_at(g, *e, node) == link && !is_cut(e.id())
                    })
                    .map(|e| link_at(g, e, c))
                    .expect("edge back to parent");
                stack.push((c, Some((node, link)), child_link));
            }
        }
        order.push((node, parent, out_link, ins));
    }
    // Keep only components (beam ends are boundaries).
    let mut index_of: HashMap<NodeIndex, usize> = HashMap::new();
    for (node, ..) in &order {
        if !matches!(g[*node], Proto::End { .. }) {
            let k = index_of.len();
            index_of.insert(*node, k);
        }
    }
    let labels = |key: &ComponentKey, default: String| -> String {
        match &options.numbering {
            Numbering::Names => default,
            Numbering::Labels(map) => map.get(key).cloned().unwrap_or(default),
        }
    };
    let mut components: Vec<Component> = Vec::new();
    let mut boundaries: Vec<Boundary> = Vec::new();
    let mut tip_ends: Vec<Boundary> = Vec::new();
    let mut cuts: Vec<Cut> = Vec::new();
    let mut cut_local: HashMap<usize, usize> = HashMap::new();
    for &c in part_cuts {
        cut_local.insert(c, cut_local.len());
        let (s, end) = cut_edges[c];
        cuts.push(Cut {
            spring: s,
            end,
            body: 0,
            spring_component: 0,
            body_boundary: 0,
            spring_boundary: 0,
        });
    }
    // Pending cut boundaries: (cut, body side) → component.
    let mut cut_owner: HashMap<(usize, bool), usize> = HashMap::new();
    // Tip inputs whose boundary index is known only once all boundaries are numbered:
    // (component, input, which boundary).
    enum Pending {
        /// The `i`-th beam-end tip in depth-first order.
        End(usize),
        /// A cut's body side (`true`) or spring side.
        Cut(usize, bool),
    }
    let mut pending: Vec<(usize, usize, Pending)> = Vec::new();
    for (node, parent, out_link, ins) in &order {
        let Some(&id) = index_of.get(node) else {
            continue;
        };
        let side_dir = |out: Link| {
            if out == Link::After {
                Direction::Along
            } else {
                Direction::Against
            }
        };
        let (kind, key, default_label) = match g[*node] {
            Proto::Piece { beam, index, x0, x1 } => {
                let b = &model.beams[beam];
                let mut segs = Vec::new();
                let offs = b.segment_offsets();
                for (k, s) in b.segments.iter().enumerate() {
                    let (a, e) = (offs[k].max(x0), offs[k + 1].min(x1));
                    if e - a > POSITION_TOLERANCE * b.length {
                        segs.push(s.with_length(e - a).expect("positive piece of a valid segment"));
                    }
                }
                (
                    ComponentKind::Piece {
                        beam,
                        x0,
                        x1,
                        segments: segs,
                        direction: side_dir(*out_link),
                    },
                    ComponentKey::Piece { beam, index },
                    format!("{}({},{})", b.name, fmt_x(x0), fmt_x(x1)),
                )
            }
            Proto::Point { item } => {
                let p = &model.points[item];
                (
                    ComponentKind::Point {
                        item,
                        beam: p.at.beam,
                        x: p.at.x,
                        element: p.element,
                        direction: side_dir(*out_link),
                    },
                    ComponentKey::Point(item),
                    p.name.clone(),
                )
            }
            Proto::Spring { spring } => {
                let input_end = match ins.first() {
                    Some(In::Child(_, Link::SpringAt(_, e))) | Some(In::Cut(_, Link::SpringAt(_, e))) => *e,
                    _ => SpringEnd::A,
                };
                (
                    ComponentKind::Spring {
                        spring,
                        element: model.springs[spring].element,
                        input_end,
                    },
                    ComponentKey::Spring(spring),
                    model.springs[spring].name.clone(),
                )
            }
            Proto::Body { beam, index, x } => {
                let port_of = |l: Link| match l {
                    Link::Before => (Port::Beam(Side::Before), PortRef::Before),
                    Link::After => (Port::Beam(Side::After), PortRef::After),
                    Link::SpringAt(s, _) => (Port::Spring, PortRef::Spring(model.springs[s].name.clone())),
                    Link::EndPort => unreachable!("a body has no end port"),
                };
                let (out_port, out_ref) = port_of(*out_link);
                let mut in_ports = Vec::new();
                let mut in_refs = Vec::new();
                for i in ins {
                    let (p, r) = match i {
                        In::Child(_, l) | In::Cut(_, l) => port_of(*l),
                    };
                    in_ports.push(p);
                    in_refs.push(r);
                }
                let label = format!("{}@{}", model.beams[beam].name, fmt_x(x));
                let body = DummyBody::new(out_port, in_ports).map_err(|e| TopologyError::InvalidInputOrder {
                    body: label.clone(),
                    reason: e.to_string(),
                })?;
                (
                    ComponentKind::Body {
                        beam,
                        x,
                        body,
                        output_port: out_ref,
                        input_ports: in_refs,
                    },
                    ComponentKey::Body { beam, index },
                    label,
                )
            }
            Proto::End { .. } => unreachable!("filtered"),
        };
        let output = match parent {
            Some((p, _)) if index_of.contains_key(p) => {
                let pid = index_of[p];
                let input = order
                    .iter()
                    .find(|o| o.0 == *p)
                    .map(|o| {
                        o.3.iter()
                            .position(|i| matches!(i, In::Child(c, _) if c == node))
                            .expect("child listed at its parent")
                    })
                    .expect("parent visited");
                Downstream::Component { id: pid, input }
            }
            _ => Downstream::Root,
        };
        let mut inputs = Vec::new();
        for i in ins {
            match i {
                In::Child(c, _) => match g[*c] {
                    Proto::End { beam, end } => {
                        let b = &model.beams[beam];
                        let condition = if end == BeamEnd::Start { b.start } else { b.end };
                        let label = match &options.numbering {
                            Numbering::Names => {
                                format!("{}.{}", b.name, if end == BeamEnd::Start { "start" } else { "end" })
                            }
                            Numbering::Labels(_) => String::new(), // filled below from the component label
                        };
                        tip_ends.push(Boundary {
                            label,
                            kind: BoundaryKind::BeamEnd { beam, end, condition },
                            component: id,
                        });
                        pending.push((id, inputs.len(), Pending::End(tip_ends.len() - 1)));
                        inputs.push(Upstream::Boundary(0));
                    }
                    _ => inputs.push(Upstream::Component(index_of[c])),
                },
                In::Cut(c, _) => {
                    let body_side = matches!(g[*node], Proto::Body { .. });
                    cut_owner.insert((*c, body_side), id);
                    pending.push((id, inputs.len(), Pending::Cut(cut_local[c], body_side)));
                    inputs.push(Upstream::Boundary(0));
                }
            }
        }
        let label = labels(&key, default_label);
        components.push(Component {
            label,
            key,
            kind,
            output,
            inputs,
        });
    }
    // Root boundary.
    let (rb, rend) = root;
    let rbeam = &model.beams[rb];
    let root_component = 0;
    let root_label = match &options.numbering {
        Numbering::Names => format!(
            "{}.{}",
            rbeam.name,
            if rend == BeamEnd::Start { "start" } else { "end" }
        ),
        Numbering::Labels(_) => format!("{},0", components[root_component].label),
    };
    boundaries.push(Boundary {
        label: root_label,
        kind: BoundaryKind::BeamEnd {
            beam: rb,
            end: rend,
            condition: if rend == BeamEnd::Start { rbeam.start } else { rbeam.end },
        },
        component: root_component,
    });
    // Tip beam ends in depth-first order, then cut boundaries (body side, spring side) per cut.
    let n_ends = tip_ends.len();
    for mut b in tip_ends {
        if b.label.is_empty() {
            b.label = format!("{},0", components[b.component].label);
        }
        boundaries.push(b);
    }
    for (local, cut) in cuts.iter_mut().enumerate() {
        let global = *part_cuts.get(local).expect("local cut");
        cut.body = cut_owner[&(global, true)];
        cut.spring_component = cut_owner[&(global, false)];
        let body_label = components[cut.body].label.clone();
        let spring_label = components[cut.spring_component].label.clone();
        cut.body_boundary = boundaries.len();
        boundaries.push(Boundary {
            label: format!("{body_label},0"),
            kind: BoundaryKind::CutBody { cut: local },
            component: cut.body,
        });
        cut.spring_boundary = boundaries.len();
        boundaries.push(Boundary {
            label: format!("{body_label},{spring_label}"),
            kind: BoundaryKind::CutSpring { cut: local },
            component: cut.spring_component,
        });
    }
    // Now that the boundaries are numbered, point the tip inputs at them.
    for (c, k, p) in pending {
        components[c].inputs[k] = Upstream::Boundary(match p {
            Pending::End(i) => 1 + i,
            Pending::Cut(l, true) => cuts[l].body_boundary,
            Pending::Cut(l, false) => cuts[l].spring_boundary,
        });
    }
    debug_assert!(n_ends + 1 + 2 * cuts.len() == boundaries.len());
    let mut bodies: Vec<usize> = (0..components.len())
        .filter(|&i| matches!(components[i].kind, ComponentKind::Body { .. }))
        .collect();
    if let Numbering::Labels(_) = options.numbering {
        bodies.sort_by(|&a, &b| label_order(&components[a].label, &components[b].label));
    }
    // The follower force of each beam under thrust (inertial model) at its first piece.
    let mut followers = Vec::new();
    for &b in &beams {
        let Some(thrust) = model.beams[b].follower_thrust() else {
            continue;
        };
        let first = components
            .iter()
            .enumerate()
            .filter_map(|(c, comp)| match comp.kind {
                ComponentKind::Piece { beam, x0, .. } if beam == b => Some((c, x0)),
                _ => None,
            })
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((component, x)) = first {
            followers.push(Follower {
                component,
                beam: b,
                x,
                thrust,
            });
        }
    }
    Ok(Part {
        beams,
        components,
        boundaries,
        cuts,
        bodies,
        loops,
        followers,
    })
}

/// Numeric labels first (by value), then the others (as strings): a total order also when only
/// some labels are numbers.
fn label_order(a: &str, b: &str) -> std::cmp::Ordering {
    match (a.parse::<f64>(), b.parse::<f64>()) {
        (Ok(x), Ok(y)) => x.total_cmp(&y),
        (Ok(_), Err(_)) => std::cmp::Ordering::Less,
        (Err(_), Ok(_)) => std::cmp::Ordering::Greater,
        (Err(_), Err(_)) => a.cmp(b),
    }
}
