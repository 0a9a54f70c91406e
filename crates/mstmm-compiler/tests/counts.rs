//! The equation count: after the boundary conditions the reduced matrix is square.
//!
//! - For 300 seeded random models every part compiles and `rows == unknowns ==
//!   columns(Stage::Reduced)`, with both numbers also counted here from the ports: 4 transfer
//!   rows, per body one `Y` row per further input, one `Θ` row per further beam input and one
//!   moment balance when the output is a spring; unknowns 2 per beam end (Table 1 fixes two of
//!   four entries) plus 2 per cut (Eq. 11 leaves the spring side's `[Y, Q]`). The column counts
//!   of the three stages are checked against the boundary dimensions.
//! - `CompileError::NotSquare` cannot arise from a valid model (the counts above always agree,
//!   as the random models show); it is produced here from a hand-built part whose boundary
//!   bookkeeping is wrong (a free end relabelled as a cut's body side, which leaves the
//!   unknowns), and it names the part and its root.
//! - `CompileError::BodyBalance` cannot arise at all: every body that `DummyBody::new` accepts
//!   gives exactly as many rows (`dim O` transfer rows + geometric + supplementary) as its ports
//!   need relations, `2·(beam ports) + (spring ports)` (each port's `Y` and each beam port's `Θ`
//!   equal the junction's, one force and, with a beam port, one moment balance). The check is
//!   still exercised: every port combination `DummyBody::new` accepts, up to four inputs, is
//!   compiled in a hand-built part and balances. One of them — a spring output with a single
//!   beam input, a spring at a free beam end written without the end boundary — was rejected
//!   before the count was corrected (regression test); its spectrum equals that of the same
//!   structure as the topology builds it (with the end as a boundary).

mod common;

use common::*;
use mstmm_compiler::{compile, CompileError, Stage};
use mstmm_elements::{BeamSegment, DummyBody, Port, Side, TranslationalSpring};
use mstmm_testkit::roots::bisect;
use mstmm_topology::{
    Analysis, BeamEnd, Boundary, BoundaryCondition, BoundaryKind, Component, ComponentKey, ComponentKind, Downstream,
    Part, PortRef, Upstream,
};

/// Rows of a part counted from its bodies' ports.
fn rows_by_ports(part: &Part) -> usize {
    let mut rows = 4;
    for c in &part.components {
        if let ComponentKind::Body { body, .. } = &c.kind {
            let inputs = body.inputs().len();
            let beams = body.inputs().iter().filter(|p| matches!(p, Port::Beam(_))).count();
            rows += (inputs - 1) + beams.saturating_sub(1) + usize::from(body.output() == Port::Spring && beams > 0);
        }
    }
    rows
}

#[test]
fn random_models_give_square_reduced_matrices() {
    let mut rng = fastrand::Rng::with_seed(77);
    let (mut n_parts, mut n_cuts) = (0, 0);
    for m in 0..300 {
        let a = analyse_default(random_model(&mut rng));
        let c = compile(&a).unwrap_or_else(|e| panic!("random model {m}: {e}"));
        for p in &c.parts {
            n_parts += 1;
            n_cuts += p.part.cuts.len();
            let ends = p
                .part
                .boundaries
                .iter()
                .filter(|b| matches!(b.kind, BoundaryKind::BeamEnd { .. }))
                .count();
            let unknowns = 2 * ends + 2 * p.part.cuts.len();
            let eval = p.evaluator::<f64>();
            assert_eq!(eval.rows(), rows_by_ports(&p.part), "model {m}: rows");
            assert_eq!(eval.rows(), unknowns, "model {m}: rows vs unknowns");
            assert_eq!(eval.columns(Stage::Reduced), unknowns, "model {m}: reduced columns");
            assert_eq!(eval.columns(Stage::Full), 4 * ends + 4 * p.part.cuts.len());
            assert_eq!(eval.columns(Stage::AfterCuts), 4 * ends + 2 * p.part.cuts.len());
            assert_eq!(p.part.unknowns(), unknowns);
            assert_eq!(
                (
                    p.sizes.rows,
                    p.sizes.columns,
                    p.sizes.columns_after_cuts,
                    p.sizes.unknowns
                ),
                (
                    unknowns,
                    eval.columns(Stage::Full),
                    eval.columns(Stage::AfterCuts),
                    unknowns
                )
            );
        }
    }
    assert!(n_parts > 400 && n_cuts > 100, "{n_parts} parts, {n_cuts} cuts");
}

/// A free–free beam segment.
fn seg(len: f64) -> BeamSegment {
    BeamSegment::new(len, 2.0e3, 3.0, 0.0).unwrap()
}

fn end(beam: usize, end: BeamEnd, component: usize, label: &str) -> Boundary {
    Boundary {
        label: label.into(),
        kind: BoundaryKind::BeamEnd {
            beam,
            end,
            condition: BoundaryCondition::Free,
        },
        component,
    }
}

fn piece(beam: usize, x0: f64, x1: f64, along: bool, output: Downstream, input: Upstream) -> Component {
    Component {
        label: format!("b{beam}({x0},{x1})"),
        key: ComponentKey::Piece { beam, index: 0 },
        kind: ComponentKind::Piece {
            beam,
            x0,
            x1,
            segments: vec![seg(x1 - x0)],
            direction: if along {
                mstmm_elements::Direction::Along
            } else {
                mstmm_elements::Direction::Against
            },
        },
        output,
        inputs: vec![input],
    }
}

fn body(label: &str, output: Port, inputs: Vec<Port>, out: Downstream, ins: Vec<Upstream>) -> Component {
    let refs = |p: &Port| match p {
        Port::Beam(Side::Before) => PortRef::Before,
        Port::Beam(Side::After) => PortRef::After,
        Port::Spring => PortRef::Spring("k".into()),
    };
    Component {
        label: label.into(),
        key: ComponentKey::Body { beam: 0, index: 0 },
        kind: ComponentKind::Body {
            beam: 0,
            x: 1.0,
            output_port: refs(&output),
            input_ports: inputs.iter().map(refs).collect(),
            body: DummyBody::new(output, inputs).expect("a valid body"),
        },
        output: out,
        inputs: ins,
    }
}

/// Wraps hand-built parts into an analysis (the model is only carried along).
fn analysis(parts: Vec<Part>) -> Analysis {
    let model = from_json(
        r#"{"beams": [{"name": "b", "start": "free", "end": "free",
             "segments": [{"length": 2.0, "EI": 2.0e3, "mass_per_length": 3.0}]}]}"#,
    );
    Analysis { model, parts }
}

/// Root `b0.start` ← piece b0(0,1) ← body `J` (the body under test) whose inputs are fed by
/// one free beam end each (through a piece for beam ports, through a spring from a second
/// two-input body on its own beam for spring ports), so that every input is a real subtree.
fn part_with_body(output: Port, inputs: Vec<Port>) -> Part {
    let mut components = vec![Component {
        label: "root piece".into(),
        key: ComponentKey::Piece { beam: 0, index: 0 },
        kind: ComponentKind::Piece {
            beam: 0,
            x0: 0.0,
            x1: 1.0,
            segments: vec![seg(1.0)],
            direction: mstmm_elements::Direction::Against,
        },
        output: Downstream::Root,
        inputs: vec![Upstream::Component(1)],
    }];
    let mut boundaries = vec![end(0, BeamEnd::Start, 0, "root")];
    // The root piece carries a beam state: a spring-output body needs a spring in between.
    let spring_out = output == Port::Spring;
    let j = if spring_out {
        // root piece ← body R [Spring] (output Before... the spring output of J feeds it).
        components[0].inputs = vec![Upstream::Component(1)];
        components.push(body(
            "R",
            Port::Beam(Side::Before),
            vec![Port::Beam(Side::After), Port::Spring],
            Downstream::Component { id: 0, input: 0 },
            vec![Upstream::Component(2), Upstream::Component(3)],
        ));
        components.push(piece(
            0,
            1.0,
            2.0,
            false,
            Downstream::Component { id: 1, input: 0 },
            Upstream::Boundary(1),
        ));
        boundaries.push(end(0, BeamEnd::End, 2, "R end"));
        components.push(Component {
            label: "k".into(),
            key: ComponentKey::Spring(0),
            kind: ComponentKind::Spring {
                spring: 0,
                element: TranslationalSpring::new(1.0e4).unwrap(),
                input_end: mstmm_topology::SpringEnd::B,
            },
            output: Downstream::Component { id: 1, input: 1 },
            inputs: vec![Upstream::Component(4)],
        });
        4
    } else {
        1
    };
    let out = if spring_out {
        Downstream::Component { id: 3, input: 0 }
    } else {
        Downstream::Component { id: 0, input: 0 }
    };
    components.push(body("J", output, inputs.clone(), out, Vec::new()));
    assert_eq!(components.len() - 1, j);
    let mut ins = Vec::new();
    for (k, p) in inputs.iter().enumerate() {
        let c = components.len();
        let b = boundaries.len();
        match p {
            Port::Beam(side) => {
                components.push(piece(
                    1 + k,
                    0.0,
                    1.0,
                    *side == Side::Before,
                    Downstream::Component { id: j, input: k },
                    Upstream::Boundary(b),
                ));
                boundaries.push(end(1 + k, BeamEnd::Start, c, &format!("J{k}")));
            }
            Port::Spring => {
                // spring ← body [Before, After] with two free ends: a beam hanging on a spring.
                components.push(Component {
                    label: format!("k{k}"),
                    key: ComponentKey::Spring(k),
                    kind: ComponentKind::Spring {
                        spring: k,
                        element: TranslationalSpring::new(1.0e4).unwrap(),
                        input_end: mstmm_topology::SpringEnd::A,
                    },
                    output: Downstream::Component { id: j, input: k },
                    inputs: vec![Upstream::Component(c + 1)],
                });
                components.push(body(
                    &format!("S{k}"),
                    Port::Spring,
                    vec![Port::Beam(Side::Before), Port::Beam(Side::After)],
                    Downstream::Component { id: c, input: 0 },
                    vec![Upstream::Component(c + 2), Upstream::Component(c + 3)],
                ));
                components.push(piece(
                    1 + k,
                    0.0,
                    1.0,
                    true,
                    Downstream::Component { id: c + 1, input: 0 },
                    Upstream::Boundary(b),
                ));
                components.push(piece(
                    1 + k,
                    1.0,
                    2.0,
                    false,
                    Downstream::Component { id: c + 1, input: 1 },
                    Upstream::Boundary(b + 1),
                ));
                boundaries.push(end(1 + k, BeamEnd::Start, c + 2, &format!("J{k}a")));
                boundaries.push(end(1 + k, BeamEnd::End, c + 3, &format!("J{k}b")));
            }
        }
        ins.push(Upstream::Component(c));
    }
    components[j].inputs = ins;
    let bodies = (0..components.len())
        .filter(|&i| matches!(components[i].kind, ComponentKind::Body { .. }))
        .collect();
    Part {
        beams: (0..=inputs.len()).collect(),
        components,
        boundaries,
        cuts: Vec::new(),
        bodies,
        loops: 0,
        followers: Vec::new(),
    }
}

/// Every output × input list (up to four inputs) that `DummyBody::new` accepts.
fn accepted_bodies() -> Vec<(Port, Vec<Port>)> {
    let ports = [Port::Beam(Side::Before), Port::Beam(Side::After), Port::Spring];
    let mut lists: Vec<Vec<Port>> = vec![Vec::new()];
    let mut all = Vec::new();
    for _ in 0..4 {
        let mut next = Vec::new();
        for l in &lists {
            for p in ports {
                let mut l2 = l.clone();
                l2.push(p);
                next.push(l2);
            }
        }
        all.extend(next.iter().cloned());
        lists = next;
    }
    let mut out = Vec::new();
    for o in ports {
        for l in &all {
            if DummyBody::new(o, l.clone()).is_ok() {
                out.push((o, l.clone()));
            }
        }
    }
    out
}

#[test]
fn every_body_the_element_library_accepts_balances() {
    let bodies = accepted_bodies();
    // Beam outputs need the opposite beam side among the inputs; spring outputs take anything
    // with at most one port per beam side.
    assert!(bodies.len() > 50, "{} bodies", bodies.len());
    for (o, ins) in bodies {
        let part = part_with_body(o, ins.clone());
        let c = compile(&analysis(vec![part])).unwrap_or_else(|e| panic!("{o:?} ← {ins:?}: {e}"));
        let p = &c.parts[0];
        assert_eq!(p.sizes.rows, p.sizes.unknowns, "{o:?} ← {ins:?}");
        // The naive assembly agrees with the evaluator on these hand-built parts too.
        check_rows_against_tree(&p.part, &p.equations);
        let naive = naive_full(&p.part, &p.equations, 7.0e3);
        let fast = p.evaluator::<f64>().evaluate(7.0e3, Stage::Full).clone();
        assert!(worst_row_error(&p.equations, &fast, &naive) <= 1e-12, "{o:?} ← {ins:?}");
    }
}

#[test]
fn spring_at_a_free_end_without_the_end_boundary_balances() {
    // Beam b0 (root at its start) carries at x = 1 a body with a spring to the free end x = 1 of
    // beam b1; written by hand, the spring's body on b1 has the single beam input b1(0,1) and
    // the spring as output: it states Y, q = Q_before and M_before = 0 (3 rows for 2·1 + 1
    // relations). The old count (3·beam ports + spring ports − 2 = 2) rejected it.
    let part = part_with_body(Port::Spring, vec![Port::Beam(Side::Before)]);
    let hand = compile(&analysis(vec![part])).expect("balances");
    assert_eq!(hand.parts[0].sizes.to_string(), "U_all: 6x12 -> 6x12 -> 6x6");
    // The topology's own version: the end x = 1 of b1 is a free boundary after the body.
    let topo = analyse_default(from_json(
        r#"{"beams": [
             {"name": "b0", "start": "free", "end": "free", "segments": [{"length": 2.0, "EI": 2.0e3, "mass_per_length": 3.0}]},
             {"name": "b1", "start": "free", "end": "free", "segments": [{"length": 1.0, "EI": 2.0e3, "mass_per_length": 3.0}]}],
           "springs": [{"name": "k", "stiffness": 1.0e4, "a": {"beam": "b0", "x": 1.0}, "b": {"beam": "b1", "x": 1.0}}]}"#,
    ));
    let topo = compile(&topo).unwrap();
    assert_eq!(topo.parts[0].sizes.to_string(), "U_all: 8x16 -> 8x16 -> 8x8");
    // Same structure, same spectrum: at every sign change of the topology version's
    // determinant the hand-built matrix is singular too.
    let mut det = |w: f64| {
        topo.parts[0]
            .evaluator::<f64>()
            .evaluate(w * w, Stage::Reduced)
            .clone()
            .determinant()
    };
    let mut roots = 0;
    let (mut lo, mut f_lo) = (1.0, det(1.0));
    // Up to kL ≈ 12 on b0 (higher, the growth e^{kL} blurs the singularity measure).
    while lo < 1.0e3 {
        let hi = lo * 1.02;
        let f_hi = det(hi);
        if f_lo.signum() != f_hi.signum() {
            let w = bisect(&mut det, lo, hi, f_lo);
            let s = singularity(&hand.parts[0], w * w);
            assert!(s <= 1e-10, "ω = {w}: hand-built σ_min/σ_max = {s:e}");
            let off = singularity(&hand.parts[0], w * w * 1.1);
            assert!(off > 1e-8, "ω = {w}: 5 % off, σ_min/σ_max = {off:e}");
            roots += 1;
        }
        (lo, f_lo) = (hi, f_hi);
    }
    assert!(roots >= 5, "{roots} roots");
}

#[test]
fn not_square_names_the_part_and_its_root() {
    // A valid part whose boundary bookkeeping is then broken: a free end relabelled as the body
    // side of a cut is no longer counted among the unknowns (2 fewer), the rows stay.
    let a = analyse_default(example("two_beam_three_springs"));
    let mut part = a.parts[0].clone();
    let tip = part
        .boundaries
        .iter()
        .position(|b| matches!(b.kind, BoundaryKind::BeamEnd { .. }) && b.component != 0)
        .unwrap();
    part.boundaries[tip].kind = BoundaryKind::CutBody { cut: 0 };
    let err = compile(&Analysis {
        model: a.model.clone(),
        parts: vec![a.parts[0].clone(), part],
    })
    .unwrap_err();
    assert_eq!(
        err,
        CompileError::NotSquare {
            part: 2,
            root: "upper.start".into(),
            equations: 12,
            unknowns: 10
        }
    );
    assert_eq!(
        err.to_string(),
        "part 2 (root upper.start): 12 equation(s) for 10 unknown(s) after boundary conditions"
    );
}
