//! Helpers shared by the integration tests: reading the example models, the tree invariants
//! every analysis must satisfy, and the equation count of a part.

// Each test binary uses a subset of the helpers.
#![allow(dead_code)]

use mstmm_elements::{Direction, Port};
use mstmm_topology::model::Point;
use mstmm_topology::{
    Analysis, AnalysisOptions, BeamEnd, BoundaryKind, Component, ComponentKind, Downstream, Model, Part, PortRef,
    Upstream, ValidModel,
};

/// Reads and validates `examples/models/<name>.json`.
#[track_caller]
pub fn example(name: &str) -> ValidModel {
    let path = format!("{}/../../examples/models/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    Model::from_json(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Validates and analyses JSON text with the default rules.
#[track_caller]
pub fn analyse_json(json: &str) -> Analysis {
    let model = Model::from_json(json).unwrap_or_else(|e| panic!("model: {e}"));
    mstmm_topology::analyse(model, &AnalysisOptions::default()).unwrap_or_else(|e| panic!("analysis: {e}"))
}

/// Rows a body contributes to the overall equation: geometric plus supplementary equations, as
/// the element library states them.
pub fn body_rows(c: &Component) -> usize {
    let ComponentKind::Body { body, .. } = &c.kind else {
        return 0;
    };
    let ge: usize = body.geometric_equations().iter().map(|g| g.entries.len()).sum();
    let se = body.supplementary_equations().len();
    // The same count from the ports: one Y row per further input, one Θ row per further beam
    // input, one moment balance when the output is a spring and a beam input exists.
    let inputs = body.inputs().len();
    let beam_inputs = body.inputs().iter().filter(|p| matches!(p, Port::Beam(_))).count();
    let by_ports =
        (inputs - 1) + beam_inputs.saturating_sub(1) + usize::from(body.output() == Port::Spring && beam_inputs > 0);
    assert_eq!(
        ge + se,
        by_ports,
        "body {}: rows from the equations vs from the ports",
        c.label
    );
    ge + se
}

/// Equations of a part: 4 transfer rows to the root plus every body's rows.
pub fn equations(part: &Part) -> usize {
    4 + part.components.iter().map(body_rows).sum::<usize>()
}

fn same(m: &ValidModel, a: Point, b: Point) -> bool {
    a.beam == b.beam && (a.x - b.x).abs() <= 1e-9 * m.beams[a.beam].length
}

fn end_point(m: &ValidModel, beam: usize, end: BeamEnd) -> Point {
    let x = if end == BeamEnd::Start {
        0.0
    } else {
        m.beams[beam].length
    };
    Point { beam, x }
}

/// Where a component's output end is.
fn out_point(m: &ValidModel, c: &Component) -> Point {
    port_point(m, c, true)
}

/// Where input `k` of a component is.
fn in_point(m: &ValidModel, c: &Component) -> Point {
    port_point(m, c, false)
}

/// Where a component's output end (`output`) or its input end is: a piece transferring along x
/// leaves at `x1`, a spring fed at end A leaves at end B.
fn port_point(m: &ValidModel, c: &Component, output: bool) -> Point {
    match &c.kind {
        ComponentKind::Piece {
            beam,
            x0,
            x1,
            direction,
            ..
        } => Point {
            beam: *beam,
            x: if (*direction == Direction::Along) == output {
                *x1
            } else {
                *x0
            },
        },
        ComponentKind::Point { beam, x, .. } | ComponentKind::Body { beam, x, .. } => Point { beam: *beam, x: *x },
        ComponentKind::Spring { spring, input_end, .. } => {
            let s = &m.springs[*spring];
            if (*input_end == mstmm_topology::SpringEnd::A) == output {
                s.b
            } else {
                s.a
            }
        }
    }
}

/// The side of the beam a chain component (piece, point element) lies on relative to the
/// component it feeds: a component transferring along x arrives from the `Before` side.
fn arrives_from(c: &Component) -> Option<PortRef> {
    let d = match &c.kind {
        ComponentKind::Piece { direction, .. } | ComponentKind::Point { direction, .. } => *direction,
        _ => return None,
    };
    Some(if d == Direction::Along {
        PortRef::Before
    } else {
        PortRef::After
    })
}

/// Checks that every part is a tree that transfers from the tips to the root: outputs and
/// inputs agree, every chain of outputs ends at the root, positions match at every joint, each
/// piece's direction points towards the component it feeds, every boundary is fed into exactly
/// one input, and the cut boundaries sit between their body and spring.
#[track_caller]
pub fn check_tree(a: &Analysis) {
    let m = &a.model;
    for (pi, p) in a.parts.iter().enumerate() {
        let comps = &p.components;
        assert!(!comps.is_empty(), "part {pi} has no components");
        assert_eq!(p.root().component, 0, "part {pi}: root boundary belongs to component 0");
        let BoundaryKind::BeamEnd {
            beam: rb, end: rend, ..
        } = p.root().kind
        else {
            panic!("part {pi}: the root is not a beam end");
        };
        let root_point = end_point(m, rb, rend);
        let mut fed = vec![0usize; p.boundaries.len()];
        let mut consumed = vec![0usize; comps.len()];
        for (i, c) in comps.iter().enumerate() {
            // Outputs reach the root.
            let mut k = i;
            let mut steps = 0;
            while let Downstream::Component { id, .. } = comps[k].output {
                k = id;
                steps += 1;
                assert!(steps <= comps.len(), "part {pi}: cycle through {}", c.label);
            }
            assert_eq!(k, 0, "part {pi}: {} does not reach the root component", c.label);
            match c.output {
                Downstream::Root => {
                    assert_eq!(
                        i, 0,
                        "part {pi}: {} outputs to the root but is not component 0",
                        c.label
                    );
                    assert!(
                        same(m, out_point(m, c), root_point),
                        "part {pi}: root component is not at the root"
                    );
                    let side = if rend == BeamEnd::Start {
                        PortRef::Before
                    } else {
                        PortRef::After
                    };
                    match &c.kind {
                        ComponentKind::Body { output_port, .. } => assert_eq!(*output_port, side, "{}", c.label),
                        // A chain component at the start root transfers against x.
                        _ => assert_ne!(arrives_from(c), Some(side), "{} transfers away from the root", c.label),
                    }
                }
                Downstream::Component { id, input } => {
                    let d = &comps[id];
                    assert_eq!(
                        d.inputs[input],
                        Upstream::Component(i),
                        "{} -> {} I{}",
                        c.label,
                        d.label,
                        input + 1
                    );
                    consumed[i] += 1;
                    assert!(
                        same(m, out_point(m, c), in_point(m, d)),
                        "{} output does not meet {} input",
                        c.label,
                        d.label
                    );
                    // Port agreement at bodies and springs.
                    if let ComponentKind::Body { input_ports, .. } = &d.kind {
                        match (&input_ports[input], &c.kind) {
                            (PortRef::Spring(name), ComponentKind::Spring { spring, .. }) => {
                                assert_eq!(*name, m.springs[*spring].name)
                            }
                            (side, _) => {
                                assert_eq!(arrives_from(c).as_ref(), Some(side), "{} into {}", c.label, d.label)
                            }
                        }
                    } else if let ComponentKind::Spring { spring, .. } = &d.kind {
                        let ComponentKind::Body { output_port, .. } = &c.kind else {
                            panic!("spring {} fed by a non-body {}", d.label, c.label);
                        };
                        assert_eq!(*output_port, PortRef::Spring(m.springs[*spring].name.clone()));
                    } else {
                        // A chain component fed by a body or chain component on the same side.
                        let side = arrives_from(d).expect("chain component");
                        if let ComponentKind::Body { output_port, .. } = &c.kind {
                            let other = if side == PortRef::Before {
                                PortRef::After
                            } else {
                                PortRef::Before
                            };
                            // d lies on the body's output side: it transfers away from the body.
                            assert_eq!(*output_port, other, "{} -> {}", c.label, d.label);
                        } else {
                            assert_eq!(arrives_from(c), Some(side), "{} -> {}", c.label, d.label);
                        }
                    }
                }
            }
            // Inputs.
            for (k, u) in c.inputs.iter().enumerate() {
                match *u {
                    Upstream::Component(j) => {
                        assert_eq!(
                            comps[j].output,
                            Downstream::Component { id: i, input: k },
                            "{} I{} <- {}",
                            c.label,
                            k + 1,
                            comps[j].label
                        );
                    }
                    Upstream::Boundary(b) => {
                        assert!(b > 0, "{}: the root boundary is an input", c.label);
                        fed[b] += 1;
                        let bd = &p.boundaries[b];
                        assert_eq!(bd.component, i, "boundary {} belongs to {}", bd.label, c.label);
                        match bd.kind {
                            BoundaryKind::BeamEnd { beam, end, .. } => {
                                assert!(same(m, in_point(m, c), end_point(m, beam, end)), "{}", bd.label);
                                let side = if end == BeamEnd::Start {
                                    PortRef::Before
                                } else {
                                    PortRef::After
                                };
                                match &c.kind {
                                    ComponentKind::Body { input_ports, .. } => assert_eq!(input_ports[k], side),
                                    _ => assert_eq!(arrives_from(c), Some(side), "{} from {}", c.label, bd.label),
                                }
                            }
                            BoundaryKind::CutBody { cut } => {
                                let ct = &p.cuts[cut];
                                assert_eq!(ct.body, i);
                                assert_eq!(ct.body_boundary, b);
                                let ComponentKind::Body { input_ports, .. } = &c.kind else {
                                    panic!("cut body side at a non-body {}", c.label);
                                };
                                assert_eq!(input_ports[k], PortRef::Spring(m.springs[ct.spring].name.clone()));
                                let s = &m.springs[ct.spring];
                                let at = if ct.end == mstmm_topology::SpringEnd::A {
                                    s.a
                                } else {
                                    s.b
                                };
                                assert!(same(m, in_point(m, c), at), "cut body {} not at the cut end", c.label);
                            }
                            BoundaryKind::CutSpring { cut } => {
                                let ct = &p.cuts[cut];
                                assert_eq!(ct.spring_component, i);
                                assert_eq!(ct.spring_boundary, b);
                                let ComponentKind::Spring { spring, input_end, .. } = &c.kind else {
                                    panic!("cut spring side at a non-spring {}", c.label);
                                };
                                assert_eq!((*spring, *input_end), (ct.spring, ct.end));
                            }
                        }
                    }
                }
            }
        }
        for (i, n) in consumed.iter().enumerate().skip(1) {
            assert_eq!(*n, 1, "{} feeds {} inputs", comps[i].label, n);
        }
        for (b, n) in fed.iter().enumerate().skip(1) {
            assert_eq!(*n, 1, "boundary {} feeds {} inputs", p.boundaries[b].label, n);
        }
        assert_eq!(p.boundaries.len(), 1 + 2 * p.beams.len() - 1 + 2 * p.cuts.len());
        assert_eq!(p.cuts.len(), p.loops, "part {pi}: one cut per loop");
        assert_eq!(equations(p), p.unknowns(), "part {pi}: equations vs unknowns");
    }
}
