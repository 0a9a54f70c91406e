//! Step 3 of the analysis: one connected part, opened by its cuts, oriented from its root.
//! A depth-first walk from the root boundary gives every node its output (towards the root)
//! and its inputs in order ([`traverse`]: before, after, springs by file order, or the order
//! the options give); every node becomes a [`Component`] ([`component_kind`]), beam ends and
//! cut sides become numbered [`Boundary`]s (the root first, then the tip beam ends in
//! depth-first order, then body side and spring side per cut), and the thrust of every beam
//! under the inertial axial model a [`Follower`] at its first piece.

use super::cuts::CutSelection;
use super::fmt_x;
use super::graph::{link_at, Link, ModelGraph, Proto};
use super::types::{
    AnalysisOptions, Boundary, BoundaryKind, Component, ComponentKey, ComponentKind, Cut, Downstream, Follower,
    Numbering, Part, PortRef, Upstream,
};
use crate::error::TopologyError;
use crate::model::{BeamEnd, SpringEnd, ValidModel, POSITION_TOLERANCE};
use mstmm_elements::{Direction, DummyBody, Port, Side};
use petgraph::graph::NodeIndex;
use petgraph::visit::EdgeRef;
use std::collections::HashMap;

/// An input of a node in the oriented tree: a child node through an edge, or a cut.
#[derive(Clone, Copy)]
enum In {
    Child(NodeIndex, Link),
    Cut(usize, Link),
}

/// A node as the depth-first walk from the root reaches it.
struct Visit {
    node: NodeIndex,
    /// The parent, with the link of the joining edge at the parent.
    parent: Option<(NodeIndex, Link)>,
    /// The link of the node's output.
    out_link: Link,
    /// The node's inputs, dominant first.
    inputs: Vec<In>,
}

/// A tip input whose boundary index is known only once all boundaries are numbered.
enum Pending {
    /// The `i`-th beam-end tip in depth-first order.
    End(usize),
    /// A cut's body side (`true`) or spring side.
    Cut(usize, bool),
}

/// Orients one part from its root and builds its components, boundaries and cuts.
pub(super) fn orient(
    model: &ValidModel,
    mg: &ModelGraph,
    root: (usize, BeamEnd),
    beams: Vec<usize>,
    loops: usize,
    part_cuts: &[usize],
    cut_selection: &CutSelection,
    options: &AnalysisOptions,
) -> Result<Part, TopologyError> {
    let g = &mg.graph;
    let order = traverse(model, mg, root, part_cuts, cut_selection, options)?;
    // Keep only components (beam ends are boundaries).
    let mut index_of: HashMap<NodeIndex, usize> = HashMap::new();
    for v in &order {
        if !matches!(g[v.node], Proto::End { .. }) {
            let k = index_of.len();
            index_of.insert(v.node, k);
        }
    }
    let labels = |key: &ComponentKey, default: String| -> String {
        match &options.numbering {
            Numbering::Names => default,
            Numbering::Labels(map) => map.get(key).cloned().unwrap_or(default),
        }
    };
    let mut components: Vec<Component> = Vec::new();
    let mut tip_ends: Vec<Boundary> = Vec::new();
    let mut cuts: Vec<Cut> = Vec::new();
    let mut cut_local: HashMap<usize, usize> = HashMap::new();
    for &c in part_cuts {
        cut_local.insert(c, cut_local.len());
        let (s, end) = cut_selection.ends[c];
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
    // Tip inputs: (component, input, which boundary).
    let mut pending: Vec<(usize, usize, Pending)> = Vec::new();
    for visit in &order {
        let Some(&id) = index_of.get(&visit.node) else {
            continue;
        };
        let (kind, key, default_label) = component_kind(model, g[visit.node], visit)?;
        let output = match visit.parent {
            Some((p, _)) if index_of.contains_key(&p) => {
                let pid = index_of[&p];
                let input = order
                    .iter()
                    .find(|o| o.node == p)
                    .map(|o| {
                        o.inputs
                            .iter()
                            .position(|i| matches!(i, In::Child(c, _) if *c == visit.node))
                            .expect("child listed at its parent")
                    })
                    .expect("parent visited");
                Downstream::Component { id: pid, input }
            }
            _ => Downstream::Root,
        };
        let mut inputs = Vec::new();
        for i in &visit.inputs {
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
                    let body_side = matches!(g[visit.node], Proto::Body { .. });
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
    let boundaries = number_boundaries(
        model,
        options,
        root,
        &components,
        tip_ends,
        &mut cuts,
        part_cuts,
        &cut_owner,
    );
    // Now that the boundaries are numbered, point the tip inputs at them.
    for (c, k, p) in pending {
        components[c].inputs[k] = Upstream::Boundary(match p {
            Pending::End(i) => 1 + i,
            Pending::Cut(l, true) => cuts[l].body_boundary,
            Pending::Cut(l, false) => cuts[l].spring_boundary,
        });
    }
    let mut bodies: Vec<usize> = (0..components.len())
        .filter(|&i| matches!(components[i].kind, ComponentKind::Body { .. }))
        .collect();
    if let Numbering::Labels(_) = options.numbering {
        bodies.sort_by(|&a, &b| label_order(&components[a].label, &components[b].label));
    }
    let followers = followers(model, &beams, &components);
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

/// The depth-first walk from the root, with every node's inputs in order (pre-order: a node
/// comes before its inputs).
fn traverse(
    model: &ValidModel,
    mg: &ModelGraph,
    root: (usize, BeamEnd),
    part_cuts: &[usize],
    cut_selection: &CutSelection,
    options: &AnalysisOptions,
) -> Result<Vec<Visit>, TopologyError> {
    let g = &mg.graph;
    let is_cut = |e: petgraph::graph::EdgeIndex| cut_selection.edges.contains(&e);
    // Cuts at each node: (global cut index, is body side).
    let mut cuts_at: HashMap<NodeIndex, Vec<(usize, bool)>> = HashMap::new();
    for &c in part_cuts {
        let (u, v) = g.edge_endpoints(cut_selection.edges[c]).expect("edge");
        let (spring_node, body_node) = if matches!(g[u], Proto::Spring { .. }) {
            (u, v)
        } else {
            (v, u)
        };
        cuts_at.entry(body_node).or_default().push((c, true));
        cuts_at.entry(spring_node).or_default().push((c, false));
    }
    let root_node = mg.ends[&root];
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
            let (s, end) = cut_selection.ends[c];
            inputs.push((Link::SpringAt(s, end), In::Cut(c, Link::SpringAt(s, end))));
        }
        let ins = order_inputs(model, options, g[node], inputs)?;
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
        order.push(Visit {
            node,
            parent,
            out_link,
            inputs: ins,
        });
    }
    Ok(order)
}

/// Orders the inputs of one node: by default before, after, springs by (index, end); a body's
/// input order from the options replaces that.
fn order_inputs(
    model: &ValidModel,
    options: &AnalysisOptions,
    proto: Proto,
    mut inputs: Vec<(Link, In)>,
) -> Result<Vec<In>, TopologyError> {
    let rank = |l: &Link| match l {
        Link::Before => (0, 0, 0),
        Link::After => (1, 0, 0),
        Link::SpringAt(s, e) => (2, *s, if *e == SpringEnd::A { 0 } else { 1 }),
        Link::EndPort => (3, 0, 0),
    };
    inputs.sort_by_key(|(l, _)| rank(l));
    if let Proto::Body { beam, x, .. } = proto {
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
    Ok(inputs.into_iter().map(|(_, i)| i).collect())
}

/// What the node of `visit` is as a component: its kind, key and default (name) label.
fn component_kind(
    model: &ValidModel,
    proto: Proto,
    visit: &Visit,
) -> Result<(ComponentKind, ComponentKey, String), TopologyError> {
    let side_dir = |out: Link| {
        if out == Link::After {
            Direction::Along
        } else {
            Direction::Against
        }
    };
    Ok(match proto {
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
                    direction: side_dir(visit.out_link),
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
                    direction: side_dir(visit.out_link),
                },
                ComponentKey::Point(item),
                p.name.clone(),
            )
        }
        Proto::Spring { spring } => {
            let input_end = match visit.inputs.first() {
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
            // A spring port sits at the spring end's arm (a rigid body's point; 0 at a beam
            // point); a cut boundary takes its spring's place and arm.
            let port_of = |l: Link| match l {
                Link::Before => (Port::Beam(Side::Before), PortRef::Before, 0.0),
                Link::After => (Port::Beam(Side::After), PortRef::After, 0.0),
                Link::SpringAt(s, e) => (
                    Port::Spring,
                    PortRef::Spring(model.springs[s].name.clone()),
                    model.springs[s].arm(e),
                ),
                Link::EndPort => unreachable!("a body has no end port"),
            };
            let (out_port, out_ref, out_arm) = port_of(visit.out_link);
            let mut in_ports = Vec::new();
            let mut in_refs = Vec::new();
            let mut in_arms = Vec::new();
            for i in &visit.inputs {
                let (p, r, a) = match i {
                    In::Child(_, l) | In::Cut(_, l) => port_of(*l),
                };
                in_ports.push(p);
                in_refs.push(r);
                in_arms.push(a);
            }
            let label = format!("{}@{}", model.beams[beam].name, fmt_x(x));
            let body = DummyBody::with_arms(out_port, out_arm, in_ports, in_arms).map_err(|e| {
                TopologyError::InvalidInputOrder {
                    body: label.clone(),
                    reason: e.to_string(),
                }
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
        Proto::End { .. } => unreachable!("beam ends are boundaries, not components"),
    })
}

/// Numbers the boundaries: the root first, then the tip beam ends in depth-first order, then
/// per cut its body side and its spring side; fills in the cuts' components and boundaries.
fn number_boundaries(
    model: &ValidModel,
    options: &AnalysisOptions,
    root: (usize, BeamEnd),
    components: &[Component],
    tip_ends: Vec<Boundary>,
    cuts: &mut [Cut],
    part_cuts: &[usize],
    cut_owner: &HashMap<(usize, bool), usize>,
) -> Vec<Boundary> {
    let mut boundaries = Vec::new();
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
    debug_assert!(n_ends + 1 + 2 * cuts.len() == boundaries.len());
    boundaries
}

/// The follower force of each beam under thrust (inertial model), at its first piece.
fn followers(model: &ValidModel, beams: &[usize], components: &[Component]) -> Vec<Follower> {
    let mut followers = Vec::new();
    for &b in beams {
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
    followers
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
