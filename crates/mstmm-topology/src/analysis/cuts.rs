//! Step 2 of the analysis: the virtual cuts. Every independent loop is opened at one spring end
//! (between the spring and the dummy body at that end): by default the springs join the tree in
//! file order (end `a`, then `b`) and a spring end that would close a loop is cut; requested
//! cuts are checked to open every loop exactly once.

use super::graph::{ModelGraph, Proto};
use crate::error::TopologyError;
use crate::model::{CutRef, SpringEnd, ValidModel};
use petgraph::graph::EdgeIndex;
use petgraph::unionfind::UnionFind;
use petgraph::visit::EdgeRef;

/// The cut spring ends, over all parts, in the order they are numbered.
pub(super) struct CutSelection {
    /// `(spring, end)` of each cut.
    pub(super) ends: Vec<(usize, SpringEnd)>,
    /// The graph edge of each cut.
    pub(super) edges: Vec<EdgeIndex>,
}

/// The model-format name of a spring end.
fn end_name(end: SpringEnd) -> &'static str {
    match end {
        SpringEnd::A => "a",
        SpringEnd::B => "b",
    }
}

/// Chooses the cuts (`requested` is `None`) or checks the requested ones, which are kept in
/// the order given.
///
/// # Errors
/// [`TopologyError::UnknownSpring`] if a cut names no spring, [`TopologyError::InvalidCuts`] if
/// a spring end is cut twice, a loop is left uncut or a cut disconnects the model.
pub(super) fn select_cuts(
    model: &ValidModel,
    mg: &ModelGraph,
    requested: Option<&[CutRef]>,
) -> Result<CutSelection, TopologyError> {
    let g = &mg.graph;
    // Cut selection with a union-find: chain edges first, then springs in file order.
    let mut uf = UnionFind::<usize>::new(g.node_count());
    for e in g.edge_references() {
        if !matches!(g[e.source()], Proto::Spring { .. }) && !matches!(g[e.target()], Proto::Spring { .. }) {
            uf.union(e.source().index(), e.target().index());
        }
    }
    let requested: Option<Vec<(usize, SpringEnd)>> = match requested {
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
    let mut cut_ends: Vec<(usize, SpringEnd)> = Vec::new();
    for s in 0..model.springs.len() {
        for end in [SpringEnd::A, SpringEnd::B] {
            let (u, v) = g.edge_endpoints(mg.spring_edge(s, end)).expect("edge exists");
            let is_requested = requested.as_ref().map(|r| r.contains(&(s, end)));
            match is_requested {
                Some(true) => cut_ends.push((s, end)),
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
                        cut_ends.push((s, end));
                    }
                }
            }
        }
    }
    if let Some(r) = &requested {
        // Requested cuts must not disconnect the tree: every requested cut must correspond to
        // a loop, i.e. the tree still connects what the full graph connects.
        for &(s, end) in r {
            let (u, v) = g.edge_endpoints(mg.spring_edge(s, end)).expect("edge exists");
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
        cut_ends = r.clone();
    }
    let edges = cut_ends.iter().map(|&(s, end)| mg.spring_edge(s, end)).collect();
    Ok(CutSelection { ends: cut_ends, edges })
}
