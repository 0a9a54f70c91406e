//! Topology analysis, one step per module: the component graph ([`graph`], petgraph), the
//! virtual cuts that open its independent loops ([`cuts`]), and the orientation of each
//! connected part from its root into a tree of components with numbered boundaries
//! ([`orient`]). The public types are in [`types`]; [`analyse`] runs the steps.

mod cuts;
mod graph;
mod orient;
mod types;

pub use types::{
    Analysis, AnalysisOptions, Boundary, BoundaryKind, Component, ComponentKey, ComponentKind, Cut, Downstream,
    Follower, InputOrder, Numbering, Part, PortRef, Upstream,
};

use crate::error::TopologyError;
use crate::model::{BeamEnd, ValidModel};
use graph::{ModelGraph, Proto};
use petgraph::graph::NodeIndex;
use petgraph::unionfind::UnionFind;
use petgraph::visit::EdgeRef;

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
    let mg = graph::build_graph(&model);
    check_input_orders(&model, &mg, options)?;
    let g = &mg.graph;
    // Connected parts.
    let mut uf_all = UnionFind::<usize>::new(g.node_count());
    for e in g.edge_references() {
        uf_all.union(e.source().index(), e.target().index());
    }
    let cuts = cuts::select_cuts(&model, &mg, options.cuts.as_deref())?;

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
        let part_cuts: Vec<usize> = (0..cuts.ends.len())
            .filter(|&c| {
                let (u, _) = g.edge_endpoints(cuts.edges[c]).expect("edge");
                uf_all.find(u.index()) == rep
            })
            .collect();
        if part_cuts.len() != loops {
            return Err(TopologyError::InvalidCuts {
                reason: format!("{} cut(s) given for {} independent loop(s)", part_cuts.len(), loops),
            });
        }
        parts.push(orient::orient(
            &model, &mg, root, beams, loops, &part_cuts, &cuts, options,
        )?);
    }
    Ok(Analysis { model, parts })
}

/// Every input order must name a dummy body, once; otherwise it would be silently ignored.
fn check_input_orders(model: &ValidModel, mg: &ModelGraph, options: &AnalysisOptions) -> Result<(), TopologyError> {
    for (k, o) in options.input_orders.iter().enumerate() {
        let beam = model.beam_index(&o.beam).ok_or_else(|| TopologyError::UnknownBeam {
            item: format!("input order at {}@{}", o.beam, fmt_x(o.x)),
            beam: o.beam.clone(),
        })?;
        let tol = 1e-9 * model.beams[beam].length;
        let body = format!("{}@{}", o.beam, fmt_x(o.x));
        let is_body = mg
            .graph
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
    Ok(())
}
