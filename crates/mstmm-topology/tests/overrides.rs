//! The analysis overrides: the root, the virtual cuts (valid ones, and every way a cut list can
//! be wrong), the input order of a body (valid and invalid), the model file's `analysis`
//! section, and that options given by the caller take precedence over that section.

mod common;

use common::{analyse_json, check_tree, example};
use mstmm_topology::{
    analyse, AnalysisOptions, BeamEnd, CutRef, EndRef, InputOrder, Model, PortRef, SpringEnd, TopologyError, Upstream,
};

fn cut(spring: &str, end: SpringEnd) -> CutRef {
    CutRef {
        spring: spring.to_string(),
        end,
    }
}

fn with_root(beam: &str, end: BeamEnd) -> AnalysisOptions {
    AnalysisOptions {
        root: Some(EndRef { beam: beam.into(), end }),
        ..Default::default()
    }
}

fn with_cuts(cuts: Vec<CutRef>) -> AnalysisOptions {
    AnalysisOptions {
        cuts: Some(cuts),
        ..Default::default()
    }
}

#[track_caller]
fn cuts_error(options: &AnalysisOptions) -> String {
    match analyse(example("two_beam_three_springs"), options) {
        Err(TopologyError::InvalidCuts { reason }) => reason,
        other => panic!("expected InvalidCuts, got {other:?}"),
    }
}

#[test]
fn root_override_moves_the_root_and_the_directions() {
    let options = with_root("lower", BeamEnd::End);
    let a = analyse(example("two_beam_three_springs"), &options).unwrap();
    check_tree(&a);
    let p = &a.parts[0];
    assert_eq!(p.root().label, "lower.end");
    assert_eq!(p.components[0].label, "lower(0.8,1)");
    assert_eq!((a.loops(), a.boundaries(), a.unknowns()), (2, 8, 12));
    // The pieces of `lower` now transfer along x, towards its end.
    for c in &p.components {
        if let mstmm_topology::ComponentKind::Piece { beam, direction, .. } = &c.kind {
            if a.model.beams[*beam].name == "lower" {
                assert_eq!(*direction, mstmm_elements::Direction::Along, "{}", c.label);
            }
        }
    }
}

#[test]
fn root_override_with_an_unknown_beam() {
    let options = with_root("middle", BeamEnd::Start);
    let err = analyse(example("two_beam_three_springs"), &options).unwrap_err();
    assert_eq!(
        err,
        TopologyError::UnknownBeam {
            item: "root".into(),
            beam: "middle".into()
        }
    );
    assert!(err.to_string().contains("`middle`"), "{err}");
}

#[test]
fn root_override_applies_to_its_own_part_only() {
    let json = r#"{"beams": [
        {"name": "p", "start": "free", "end": "free", "segments": [{"length": 1, "EI": 1, "mass_per_length": 1}]},
        {"name": "q", "start": "free", "end": "free", "segments": [{"length": 1, "EI": 1, "mass_per_length": 1}]}]}"#;
    let options = with_root("q", BeamEnd::End);
    let a = analyse(Model::from_json(json).unwrap(), &options).unwrap();
    check_tree(&a);
    let roots: Vec<&str> = a.parts.iter().map(|p| p.root().label.as_str()).collect();
    assert_eq!(roots, ["p.start", "q.end"]);
}

#[test]
fn valid_cut_override_keeps_the_given_order() {
    let options = with_cuts(vec![cut("k3", SpringEnd::A), cut("k1", SpringEnd::A)]);
    let a = analyse(example("two_beam_three_springs"), &options).unwrap();
    check_tree(&a);
    let p = &a.parts[0];
    let springs: Vec<(&str, SpringEnd)> = p
        .cuts
        .iter()
        .map(|c| (a.model.springs[c.spring].name.as_str(), c.end))
        .collect();
    assert_eq!(springs, [("k3", SpringEnd::A), ("k1", SpringEnd::A)]);
    let labels: Vec<&str> = p.boundaries[4..].iter().map(|b| b.label.as_str()).collect();
    assert_eq!(labels, ["upper@0.8,0", "upper@0.8,k3", "upper@0.2,0", "upper@0.2,k1"]);
    assert_eq!((a.loops(), a.boundaries(), a.unknowns()), (2, 8, 12));
}

#[test]
fn cutting_a_spring_on_no_loop() {
    let json = r#"{"beams": [
        {"name": "p", "start": "free", "end": "free", "segments": [{"length": 1, "EI": 1, "mass_per_length": 1}]},
        {"name": "q", "start": "free", "end": "free", "segments": [{"length": 1, "EI": 1, "mass_per_length": 1}]}],
      "springs": [{"name": "only", "stiffness": 1, "a": {"beam": "p", "x": 0.5}, "b": {"beam": "q", "x": 0.5}}]}"#;
    let err = analyse(
        Model::from_json(json).unwrap(),
        &with_cuts(vec![cut("only", SpringEnd::A)]),
    )
    .unwrap_err();
    let TopologyError::InvalidCuts { reason } = &err else {
        panic!("{err:?}")
    };
    assert!(
        reason.contains("`only`") && reason.contains("end a") && reason.contains("disconnects"),
        "{reason}"
    );
}

#[test]
fn too_few_cuts() {
    let reason = cuts_error(&with_cuts(vec![cut("k2", SpringEnd::B)]));
    assert!(reason.contains("`k3`") && reason.contains("not cut"), "{reason}");
    let reason = cuts_error(&with_cuts(vec![]));
    assert!(reason.contains("`k2`") && reason.contains("not cut"), "{reason}");
}

#[test]
fn too_many_cuts() {
    let reason = cuts_error(&with_cuts(vec![
        cut("k1", SpringEnd::A),
        cut("k2", SpringEnd::A),
        cut("k3", SpringEnd::A),
    ]));
    assert!(reason.contains("disconnects"), "{reason}");
}

#[test]
fn the_same_cut_twice() {
    let reason = cuts_error(&with_cuts(vec![cut("k2", SpringEnd::B), cut("k2", SpringEnd::B)]));
    assert!(reason.contains("`k2`") && reason.contains("twice"), "{reason}");
}

#[test]
fn one_spring_cut_at_both_ends() {
    // With only k2 given, k3's loop is the first problem found.
    let reason = cuts_error(&with_cuts(vec![cut("k2", SpringEnd::A), cut("k2", SpringEnd::B)]));
    assert!(reason.contains("`k3`") && reason.contains("not cut"), "{reason}");
    let reason = cuts_error(&with_cuts(vec![
        cut("k2", SpringEnd::A),
        cut("k2", SpringEnd::B),
        cut("k3", SpringEnd::B),
    ]));
    assert!(reason.contains("`k2`") && reason.contains("disconnects"), "{reason}");
}

#[test]
fn cutting_an_unknown_or_ground_spring() {
    let err = analyse(
        example("two_beam_three_springs"),
        &with_cuts(vec![cut("k9", SpringEnd::A), cut("k2", SpringEnd::B)]),
    )
    .unwrap_err();
    assert_eq!(
        err,
        TopologyError::UnknownSpring {
            item: "cut".into(),
            spring: "k9".into()
        }
    );
    // A spring to ground is a point element; it is on no loop and cannot be cut.
    let json = r#"{"beams": [{"name": "p", "start": "free", "end": "free",
        "segments": [{"length": 1, "EI": 1, "mass_per_length": 1}]}],
      "springs": [{"name": "g", "stiffness": 1, "a": {"beam": "p", "x": 0.5}}]}"#;
    let err = analyse(
        Model::from_json(json).unwrap(),
        &with_cuts(vec![cut("g", SpringEnd::A)]),
    )
    .unwrap_err();
    assert!(
        matches!(&err, TopologyError::UnknownSpring { spring, .. } if spring == "g"),
        "{err:?}"
    );
}

fn order(beam: &str, x: f64, order: Vec<PortRef>) -> AnalysisOptions {
    AnalysisOptions {
        input_orders: vec![InputOrder {
            beam: beam.into(),
            x,
            order,
        }],
        ..Default::default()
    }
}

#[test]
fn valid_input_order_override() {
    let options = order("upper", 0.5, vec![PortRef::Spring("k2".into()), PortRef::After]);
    let a = analyse(example("two_beam_three_springs"), &options).unwrap();
    check_tree(&a);
    let p = &a.parts[0];
    let body = p.components.iter().find(|c| c.label == "upper@0.5").unwrap();
    let mstmm_topology::ComponentKind::Body { input_ports, .. } = &body.kind else {
        panic!()
    };
    assert_eq!(*input_ports, [PortRef::Spring("k2".into()), PortRef::After]);
    let Upstream::Component(k) = body.inputs[0] else {
        panic!()
    };
    assert_eq!(p.components[k].label, "k2");
    // The dominant input changes the equations, not their number.
    assert_eq!(common::equations(p), 12);
}

#[track_caller]
fn order_error(options: &AnalysisOptions) -> (String, String) {
    match analyse(example("two_beam_three_springs"), options) {
        Err(TopologyError::InvalidInputOrder { body, reason }) => (body, reason),
        other => panic!("expected InvalidInputOrder, got {other:?}"),
    }
}

#[test]
fn input_order_errors() {
    // The output port is not an input.
    let (body, reason) = order_error(&order(
        "upper",
        0.5,
        vec![PortRef::Before, PortRef::After, PortRef::Spring("k2".into())],
    ));
    assert_eq!(body, "upper@0.5");
    assert!(reason.contains("Before") && reason.contains("not an input"), "{reason}");
    // An input left out.
    let (body, reason) = order_error(&order("upper", 0.5, vec![PortRef::After]));
    assert_eq!(body, "upper@0.5");
    assert!(reason.contains("1 input(s) not listed"), "{reason}");
    // A port listed twice.
    let (_, reason) = order_error(&order("upper", 0.5, vec![PortRef::After, PortRef::After]));
    assert!(reason.contains("After") && reason.contains("not an input"), "{reason}");
    // A spring of another body.
    let (_, reason) = order_error(&order("upper", 0.5, vec![PortRef::After, PortRef::Spring("k1".into())]));
    assert!(reason.contains("k1"), "{reason}");
    // No dummy body at that point (regression: such an override used to be ignored).
    let (body, reason) = order_error(&order("upper", 0.4, vec![PortRef::After, PortRef::Spring("k2".into())]));
    assert_eq!(body, "upper@0.4");
    assert!(reason.contains("no dummy body"), "{reason}");
    // The same body twice (regression: the second one used to be ignored).
    let mut options = order("upper", 0.5, vec![PortRef::After, PortRef::Spring("k2".into())]);
    options.input_orders.push(options.input_orders[0].clone());
    let (body, reason) = order_error(&options);
    assert_eq!(body, "upper@0.5");
    assert!(reason.contains("more than once"), "{reason}");
    // An unknown beam.
    let err = analyse(
        example("two_beam_three_springs"),
        &order("middle", 0.5, vec![PortRef::After]),
    )
    .unwrap_err();
    assert!(
        matches!(&err, TopologyError::UnknownBeam { beam, .. } if beam == "middle"),
        "{err:?}"
    );
}

const WITH_SECTION: &str = r#"{
  "name": "two beams, three springs, with an analysis section",
  "beams": [
    {"name": "upper", "start": "free", "end": "free",
     "segments": [{"length": 1.0, "EI": 166.67, "mass_per_length": 0.78}]},
    {"name": "lower", "start": "pinned", "end": "pinned",
     "segments": [{"length": 1.0, "EI": 166.67, "mass_per_length": 0.78, "axial_force": 666.68}]}
  ],
  "springs": [
    {"name": "k1", "stiffness": 16667.0, "a": {"beam": "upper", "x": 0.2}, "b": {"beam": "lower", "x": 0.2}},
    {"name": "k2", "stiffness": 16667.0, "a": {"beam": "upper", "x": 0.5}, "b": {"beam": "lower", "x": 0.5}},
    {"name": "k3", "stiffness": 16667.0, "a": {"beam": "upper", "x": 0.8}, "b": {"beam": "lower", "x": 0.8}}
  ],
  "analysis": {
    "root": {"beam": "lower", "end": "start"},
    "cuts": [{"spring": "k1", "end": "a"}, {"spring": "k3", "end": "a"}]
  }
}"#;

#[test]
fn analysis_section_of_the_model_file() {
    let a = analyse_json(WITH_SECTION);
    check_tree(&a);
    let p = &a.parts[0];
    assert_eq!(p.root().label, "lower.start");
    let cuts: Vec<&str> = p.cuts.iter().map(|c| a.model.springs[c.spring].name.as_str()).collect();
    assert_eq!(cuts, ["k1", "k3"]);
    assert!(p.cuts.iter().all(|c| c.end == SpringEnd::A));
    assert_eq!((a.loops(), a.boundaries(), a.unknowns()), (2, 8, 12));
}

#[test]
fn caller_options_take_precedence_over_the_file() {
    let options = with_root("upper", BeamEnd::End);
    let a = analyse(Model::from_json(WITH_SECTION).unwrap(), &options).unwrap();
    check_tree(&a);
    let p = &a.parts[0];
    assert_eq!(p.root().label, "upper.end", "the caller's root wins");
    let cuts: Vec<&str> = p.cuts.iter().map(|c| a.model.springs[c.spring].name.as_str()).collect();
    assert_eq!(cuts, ["k1", "k3"], "the file's cuts still apply");
}

#[test]
fn analysis_section_errors_name_the_item() {
    let bad = WITH_SECTION.replace(r#"{"spring": "k3", "end": "a"}"#, r#"{"spring": "k4", "end": "a"}"#);
    let err = analyse(Model::from_json(&bad).unwrap(), &AnalysisOptions::default()).unwrap_err();
    assert!(
        matches!(&err, TopologyError::UnknownSpring { spring, .. } if spring == "k4"),
        "{err:?}"
    );
    let bad = WITH_SECTION.replace(r#""end": "start"}"#, r#""end": "middle"}"#);
    let err = Model::from_json(&bad).unwrap_err();
    assert!(
        matches!(&err, TopologyError::Json { message, .. } if message.contains("middle")),
        "{err:?}"
    );
    let bad = WITH_SECTION.replace(r#""cuts":"#, r#""cut":"#);
    let err = Model::from_json(&bad).unwrap_err();
    assert!(
        matches!(&err, TopologyError::Json { message, line: 16, .. } if message.contains("`cut`")),
        "{err:?}"
    );
}
