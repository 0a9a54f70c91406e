//! The seed numbering of the booster (its Fig. 6 and Eq. 10): root `Z_{1,0}`, the ten boundary
//! columns in the seed's order, the two cuts, the input orders of bodies 2, 5, 9, 11, 16 and 18
//! read from the `Component` structs, the body row order, and the transfer directions of the
//! nine beam pieces.

mod common;

use common::{check_tree, example};
use mstmm_elements::{Direction, Port, Side};
use mstmm_topology::{
    analyse, seed_booster_options, Analysis, BoundaryKind, ComponentKind, Downstream, Part, PortRef, SpringEnd,
    Upstream,
};

fn seed() -> Analysis {
    let model = example("triple_beam_booster");
    let options = seed_booster_options(&model).expect("the booster has the seed's structure");
    analyse(model, &options).expect("analysis")
}

#[track_caller]
fn id(p: &Part, label: &str) -> usize {
    p.components
        .iter()
        .position(|c| c.label == label)
        .unwrap_or_else(|| panic!("no component {label}"))
}

/// The label of what feeds each input of component `label`: a component label, or `Z_{..}`.
fn inputs(p: &Part, label: &str) -> Vec<String> {
    p.components[id(p, label)]
        .inputs
        .iter()
        .map(|u| match u {
            Upstream::Component(k) => p.components[*k].label.clone(),
            Upstream::Boundary(b) => format!("Z_{{{}}}", p.boundaries[*b].label),
        })
        .collect()
}

#[test]
fn nineteen_components_and_root() {
    let a = seed();
    check_tree(&a);
    let p = &a.parts[0];
    let mut labels: Vec<usize> = p.components.iter().map(|c| c.label.parse().unwrap()).collect();
    labels.sort_unstable();
    assert_eq!(labels, (1..=19).collect::<Vec<_>>());
    assert_eq!(p.root().label, "1,0");
    assert_eq!(p.components[0].label, "1");
    assert_eq!(p.components[0].output, Downstream::Root);
    assert_eq!(a.summary().root, "Z_{1,0}");
}

#[test]
fn boundaries_in_the_order_of_eq_10() {
    let a = seed();
    let p = &a.parts[0];
    let labels: Vec<&str> = p.boundaries.iter().map(|b| b.label.as_str()).collect();
    assert_eq!(
        labels,
        ["1,0", "12,0", "8,0", "7,0", "19,0", "15,0", "9,0", "9,3", "2,0", "2,13"]
    );
    assert_eq!(a.boundaries(), 10);
    assert_eq!(a.loops(), 2);
    assert_eq!(a.unknowns(), 16);
    // Before the boundary conditions: 6 beam ends × 4 + 4 cut boundaries × 2 = 32 columns.
    assert_eq!(p.boundaries.iter().map(|b| b.dim()).sum::<usize>(), 32);
    // After the cut relations (the body side is eliminated): 28 columns (Eq. 12).
    let after_cut: usize = p
        .boundaries
        .iter()
        .filter(|b| !matches!(b.kind, BoundaryKind::CutBody { .. }))
        .map(|b| b.dim())
        .sum();
    assert_eq!(after_cut, 28);
    // Rows: 4 + geometric + supplementary = 16 (U_all is 16×32, 16×28, 16×16).
    assert_eq!(common::equations(p), 16);
}

#[test]
fn cuts_between_body_9_and_spring_3_and_body_2_and_spring_13() {
    let a = seed();
    let p = &a.parts[0];
    let cuts: Vec<(String, String, String, String)> = p
        .cuts
        .iter()
        .map(|c| {
            (
                p.components[c.body].label.clone(),
                p.components[c.spring_component].label.clone(),
                p.boundaries[c.body_boundary].label.clone(),
                p.boundaries[c.spring_boundary].label.clone(),
            )
        })
        .collect();
    let s = |a: &str, b: &str, c: &str, d: &str| (a.to_string(), b.to_string(), c.to_string(), d.to_string());
    assert_eq!(cuts, [s("9", "3", "9,0", "9,3"), s("2", "13", "2,0", "2,13")]);
    // Spring 3 (core x₁–A) is cut at its booster end, spring 13 (core x₁–B) at its core end.
    let m = &a.model;
    assert_eq!(m.springs[p.cuts[0].spring].name, "core_x1_a");
    assert_eq!(p.cuts[0].end, SpringEnd::B);
    assert_eq!(m.springs[p.cuts[1].spring].name, "core_x1_b");
    assert_eq!(p.cuts[1].end, SpringEnd::A);
    assert_eq!(a.summary().cuts, ["Z_{9,0} = C Z_{9,3}", "Z_{2,0} = C Z_{2,13}"]);
}

#[test]
fn input_orders_of_the_seed() {
    let a = seed();
    let p = &a.parts[0];
    let spring = |n: &str| PortRef::Spring(n.to_string());
    // (body, input ports, what feeds them, output port, dummy-body ports)
    let cases = [
        (
            "2",
            vec![spring("core_x1_a"), PortRef::After, spring("core_x1_b")],
            vec!["3", "4", "Z_{2,0}"],
            PortRef::Before,
        ),
        (
            "5",
            vec![spring("core_x2_a"), PortRef::After, spring("core_x2_b")],
            vec!["6", "7", "14"],
            PortRef::Before,
        ),
        (
            "9",
            vec![PortRef::Before, spring("core_x1_a")],
            vec!["8", "Z_{9,0}"],
            PortRef::After,
        ),
        (
            "11",
            vec![PortRef::After, PortRef::Before],
            vec!["12", "10"],
            spring("core_x2_a"),
        ),
        (
            "16",
            vec![PortRef::Before, spring("core_x1_b")],
            vec!["15", "13"],
            PortRef::After,
        ),
        (
            "18",
            vec![PortRef::After, PortRef::Before],
            vec!["19", "17"],
            spring("core_x2_b"),
        ),
    ];
    for (label, ports, feeds, out) in cases {
        let c = &p.components[id(p, label)];
        let ComponentKind::Body {
            body,
            output_port,
            input_ports,
            ..
        } = &c.kind
        else {
            panic!("{label} is not a body");
        };
        assert_eq!(*input_ports, ports, "input ports of body {label}");
        assert_eq!(inputs(p, label), feeds, "what feeds body {label}");
        assert_eq!(*output_port, out, "output of body {label}");
        // The element body has the same ports in the same order.
        let to_port = |r: &PortRef| match r {
            PortRef::Before => Port::Beam(Side::Before),
            PortRef::After => Port::Beam(Side::After),
            PortRef::Spring(_) => Port::Spring,
        };
        assert_eq!(body.inputs(), ports.iter().map(to_port).collect::<Vec<_>>().as_slice());
        assert_eq!(body.output(), to_port(&out));
    }
    // The springs: 3 and 13 are fed by their cut boundaries, 6 and 14 by bodies 11 and 18.
    assert_eq!(inputs(p, "3"), ["Z_{9,3}"]);
    assert_eq!(inputs(p, "13"), ["Z_{2,13}"]);
    assert_eq!(inputs(p, "6"), ["11"]);
    assert_eq!(inputs(p, "14"), ["18"]);
}

#[test]
fn body_rows_in_label_order_with_the_seeds_row_counts() {
    let a = seed();
    let p = &a.parts[0];
    let bodies: Vec<&str> = p.bodies.iter().map(|&b| p.components[b].label.as_str()).collect();
    assert_eq!(bodies, ["2", "5", "9", "11", "16", "18"]);
    // Eq. (8): GE rows 2, 2, 1, 2, 1, 2; Eq. (9): SE at bodies 11 and 18.
    let rows: Vec<(usize, usize)> = p
        .bodies
        .iter()
        .map(|&b| {
            let ComponentKind::Body { body, .. } = &p.components[b].kind else {
                unreachable!()
            };
            let ge = body.geometric_equations().iter().map(|g| g.entries.len()).sum();
            (ge, body.supplementary_equations().len())
        })
        .collect();
    assert_eq!(rows, [(2, 0), (2, 0), (1, 0), (2, 1), (1, 0), (2, 1)]);
}

#[test]
fn pieces_transfer_towards_the_root() {
    let a = seed();
    let p = &a.parts[0];
    for (label, want) in [
        ("1", Direction::Against),
        ("4", Direction::Against),
        ("7", Direction::Against),
        ("8", Direction::Along),
        ("10", Direction::Along),
        ("12", Direction::Against),
        ("15", Direction::Along),
        ("17", Direction::Along),
        ("19", Direction::Against),
    ] {
        let ComponentKind::Piece { direction, .. } = &p.components[id(p, label)].kind else {
            panic!("{label} is not a piece");
        };
        assert_eq!(*direction, want, "piece {label}");
    }
}

#[test]
fn body_rows_with_mixed_labels_are_totally_ordered() {
    // Regression: numeric labels were compared as numbers and the rest as strings, which is
    // not a total order ("2" < "11" numerically, "11" < "1a" < "2" as strings).
    let model = example("triple_beam_booster");
    let mut options = seed_booster_options(&model).unwrap();
    let mstmm_topology::Numbering::Labels(labels) = &mut options.numbering else {
        panic!("seed numbering has labels")
    };
    let two = mstmm_topology::ComponentKey::Body { beam: 0, index: 0 };
    assert_eq!(labels.insert(two, "1a".to_string()).as_deref(), Some("2"));
    let a = analyse(model, &options).unwrap();
    let p = &a.parts[0];
    let bodies: Vec<&str> = p.bodies.iter().map(|&b| p.components[b].label.as_str()).collect();
    assert_eq!(
        bodies,
        ["5", "9", "11", "16", "18", "1a"],
        "numbers first, then the other labels"
    );
}
