//! Step 1 of the analysis: the component graph (petgraph) of a validated model. Every beam is
//! split at its stations (the points where point elements or spring ends attach, coincident
//! points merged) into a chain `start end — piece — point elements — body — piece — … — end
//! end`; every spring between two beams is a node joined to the bodies at its two ends.

use crate::model::{BeamEnd, SpringEnd, ValidModel, POSITION_TOLERANCE};
use petgraph::graph::{EdgeIndex, NodeIndex, UnGraph};
use petgraph::visit::EdgeRef;
use std::collections::HashMap;

/// A node of the component graph before orientation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Proto {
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
pub(super) enum Link {
    /// Towards smaller x along the beam (the node's Before side).
    Before,
    /// Towards larger x.
    After,
    /// A spring's end (at the spring node, or at the body node it attaches to).
    SpringAt(usize, SpringEnd),
    /// A beam-end boundary.
    EndPort,
}

/// An edge of the component graph: how it meets each of its two stored endpoints.
#[derive(Debug, Clone, Copy)]
pub(super) struct Edge {
    link_u: Link,
    link_v: Link,
}

/// The component graph of a model.
pub(super) struct ModelGraph {
    /// Nodes are components and beam ends; edges join an output to an input.
    pub(super) graph: UnGraph<Proto, Edge>,
    /// The node of each beam end.
    pub(super) ends: HashMap<(usize, BeamEnd), NodeIndex>,
    /// The two edges of each spring between beams, end `a` first.
    pub(super) spring_edges: Vec<[EdgeIndex; 2]>,
}

impl ModelGraph {
    /// The edge of spring `s` at end `end`.
    pub(super) fn spring_edge(&self, s: usize, end: SpringEnd) -> EdgeIndex {
        self.spring_edges[s][if end == SpringEnd::A { 0 } else { 1 }]
    }
}

/// How edge `e` meets `node`, one of its endpoints.
pub(super) fn link_at(g: &UnGraph<Proto, Edge>, e: petgraph::graph::EdgeReference<'_, Edge>, node: NodeIndex) -> Link {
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

/// Builds the component graph of a validated model.
pub(super) fn build_graph(model: &ValidModel) -> ModelGraph {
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
