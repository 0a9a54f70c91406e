//! Snapshots of the analysed topology (the readable dump and the JSON summary) for the models
//! the issue lists: a multi-segment single beam, a beam on a ground spring with a lumped mass,
//! two beams joined by one spring, the seed's two-beam example, the booster (default rule and
//! seed numbering), a core with three boosters and a model with two disconnected parts. Each
//! test also asserts the headline numbers explicitly and checks the tree invariants.

mod common;

use common::{analyse_json, check_tree, example};
use mstmm_testkit::fixtures::TWO_BEAMS_ONE_SPRING;
use mstmm_topology::{analyse, seed_booster_options, Analysis, AnalysisOptions, TopologyError};

fn summary(a: &Analysis) -> String {
    serde_json::to_string_pretty(&a.summary()).expect("summary serialises")
}

/// Checks the tree invariants, and snapshots the dump as `<name>_dump` and the summary as
/// `<name>_summary`.
#[track_caller]
fn snapshot(name: &str, a: &Analysis) {
    check_tree(a);
    insta::assert_snapshot!(format!("{name}_dump"), format!("{a}"));
    insta::assert_snapshot!(format!("{name}_summary"), summary(a));
}

#[test]
fn chain_clamped_free_three_segments() {
    let a = analyse_json(
        r#"{
          "name": "clamped-free beam, three segments",
          "beams": [{"name": "mast", "start": "clamped", "end": "free", "segments": [
            {"length": 2.0, "EI": 3.0e6, "mass_per_length": 40.0},
            {"length": 1.5, "EI": 2.0e6, "mass_per_length": 30.0, "axial_force": -1.0e3},
            {"length": 0.5, "EI": 1.0e6, "mass_per_length": 20.0}]}]
        }"#,
    );
    assert_eq!((a.parts.len(), a.loops(), a.boundaries(), a.unknowns()), (1, 0, 2, 4));
    assert_eq!(a.parts[0].components.len(), 1, "one piece of three segments");
    snapshot("chain", &a);
}

#[test]
fn beam_on_ground_spring_with_mass() {
    let a = analyse_json(
        r#"{
          "name": "free-free beam on a ground spring, lumped mass at the tip",
          "beams": [{"name": "beam", "start": "free", "end": "free",
                     "segments": [{"length": 4.0, "EI": 1.0e5, "mass_per_length": 10.0}]}],
          "springs": [{"name": "ground", "stiffness": 5.0e4, "a": {"beam": "beam", "x": 1.5}}],
          "masses": [{"name": "tip", "beam": "beam", "x": 4.0, "mass": 12.0, "rotary_inertia": 0.3}]
        }"#,
    );
    assert_eq!((a.parts.len(), a.loops(), a.boundaries(), a.unknowns()), (1, 0, 2, 4));
    // Point elements are chain components: two pieces, the ground spring and the mass.
    assert_eq!(a.parts[0].components.len(), 4);
    assert!(a.parts[0].bodies.is_empty(), "no spring between beams, no dummy body");
    snapshot("ground_spring", &a);
}

#[test]
fn two_beams_one_spring_tree() {
    let a = analyse_json(TWO_BEAMS_ONE_SPRING);
    assert_eq!((a.parts.len(), a.loops(), a.boundaries(), a.unknowns()), (1, 0, 4, 8));
    assert!(a.parts[0].cuts.is_empty());
    snapshot("tree", &a);
}

#[test]
fn two_beam_three_springs_example() {
    let a = analyse(example("two_beam_three_springs"), &AnalysisOptions::default()).unwrap();
    assert_eq!(a.loops(), 2);
    assert_eq!(a.parts[0].cuts.len(), 2);
    assert_eq!(a.unknowns(), 12, "the seed's 12×12 reduced matrix");
    assert_eq!(a.boundaries(), 8);
    snapshot("two_beam", &a);
}

#[test]
fn booster_default_rule() {
    let a = analyse(example("triple_beam_booster"), &AnalysisOptions::default()).unwrap();
    assert_eq!((a.loops(), a.boundaries(), a.unknowns()), (2, 10, 16));
    assert_eq!(a.parts[0].components.len(), 19, "the seed's 19 components");
    snapshot("booster_default", &a);
}

#[test]
fn booster_seed_numbering() {
    let model = example("triple_beam_booster");
    let options = seed_booster_options(&model).unwrap();
    let a = analyse(model, &options).unwrap();
    assert_eq!((a.loops(), a.boundaries(), a.unknowns()), (2, 10, 16));
    // The boundary columns of the seed's Eq. (10), root first.
    let labels: Vec<&str> = a.parts[0].boundaries.iter().map(|b| b.label.as_str()).collect();
    assert_eq!(
        labels,
        ["1,0", "12,0", "8,0", "7,0", "19,0", "15,0", "9,0", "9,3", "2,0", "2,13"]
    );
    snapshot("booster_seed", &a);
}

#[test]
fn core_with_three_boosters() {
    let model = example("core_three_boosters");
    // The seed numbering is for exactly two boosters.
    assert!(matches!(
        seed_booster_options(&model),
        Err(TopologyError::NotSeedBooster { .. })
    ));
    let a = analyse(model, &AnalysisOptions::default()).unwrap();
    // Component graph: 4 beams × (2 ends + 3 pieces + 2 bodies) + 6 springs = 34 vertices;
    // 4 × 6 chain edges + 6 × 2 spring edges = 36 edges; E − V + 1 = 3.
    let (v, e) = (4 * 7 + 6, 4 * 6 + 6 * 2);
    assert_eq!(a.parts.len(), 1);
    assert_eq!(a.loops(), e + 1 - v);
    assert_eq!(a.loops(), 3);
    assert_eq!(
        a.parts[0].components.len(),
        v - 8,
        "beam ends are boundaries, not components"
    );
    assert_eq!(a.boundaries(), 1 + 7 + 2 * 3);
    assert_eq!(a.unknowns(), 8 * 2 + 3 * 2);
    snapshot("three_boosters", &a);
}

#[test]
fn two_disconnected_parts() {
    let a = analyse_json(
        r#"{
          "name": "two independent pairs of beams",
          "beams": [
            {"name": "p1", "start": "free", "end": "free", "segments": [{"length": 1.0, "EI": 100.0, "mass_per_length": 1.0}]},
            {"name": "q1", "start": "pinned", "end": "pinned", "segments": [{"length": 1.0, "EI": 100.0, "mass_per_length": 1.0}]},
            {"name": "p2", "start": "free", "end": "free", "segments": [{"length": 1.0, "EI": 100.0, "mass_per_length": 1.0}]},
            {"name": "q2", "start": "clamped", "end": "free", "segments": [{"length": 2.0, "EI": 100.0, "mass_per_length": 1.0}]}],
          "springs": [
            {"name": "a1", "stiffness": 10.0, "a": {"beam": "p1", "x": 0.2}, "b": {"beam": "p2", "x": 0.2}},
            {"name": "b1", "stiffness": 10.0, "a": {"beam": "q1", "x": 0.3}, "b": {"beam": "q2", "x": 0.3}},
            {"name": "a2", "stiffness": 10.0, "a": {"beam": "p1", "x": 0.5}, "b": {"beam": "p2", "x": 0.5}},
            {"name": "a3", "stiffness": 10.0, "a": {"beam": "p1", "x": 0.8}, "b": {"beam": "p2", "x": 0.8}},
            {"name": "b2", "stiffness": 10.0, "a": {"beam": "q1", "x": 0.6}, "b": {"beam": "q2", "x": 1.6}}]
        }"#,
    );
    assert_eq!(a.parts.len(), 2);
    let names = |p: usize| -> Vec<&str> {
        a.parts[p]
            .beams
            .iter()
            .map(|&b| a.model.beams[b].name.as_str())
            .collect()
    };
    assert_eq!(names(0), ["p1", "p2"], "parts are ordered by their first beam");
    assert_eq!(names(1), ["q1", "q2"]);
    assert_eq!((a.parts[0].loops, a.parts[1].loops), (2, 1));
    assert_eq!(a.loops(), 3, "loops add up over parts: E − V + parts");
    assert_eq!(
        a.parts[1].root().label,
        "q1.start",
        "each part has its own default root"
    );
    assert_eq!(a.unknowns(), a.parts[0].unknowns() + a.parts[1].unknowns());
    assert_eq!((a.parts[0].unknowns(), a.parts[1].unknowns()), (12, 10));
    snapshot("two_parts", &a);
}

/// A rigid body with offsets (`examples/models/rigid_bodies.json`): its inertia is a point
/// element at the mount (centre of mass 0.3 m behind it), a ground spring sits at one of its
/// points, and the body's spring ports carry their arms (k1 at −1.2 m, the cut k2 at +0.8 m:
/// the default cut falls on a body point). Two beams, three springs between them: 2 loops,
/// 2·4 + 2·2 = 12 unknowns; 4 + 2·2 + 2·2 boundaries.
#[test]
fn rigid_body_with_points() {
    let a = analyse(example("rigid_bodies"), &AnalysisOptions::default()).unwrap();
    assert_eq!((a.parts.len(), a.loops(), a.boundaries(), a.unknowns()), (1, 2, 8, 12));
    let dump = format!("{a}");
    assert!(dump.contains("Spring(\"k1\") arm -1.2"), "{dump}");
    assert!(dump.contains("Spring(\"k2\") arm 0.8"), "{dump}");
    assert!(dump.contains("rigid body m = 6 kg, J = 0.8 kg·m² about its centre of mass at -0.3 m from the mount"));
    assert!(
        dump.contains("point element g on upper at 1.2 m, against x, at a rigid body's point, arm 0.2 m"),
        "{dump}"
    );
    snapshot("rigid_bodies", &a);
}

/// A chain whose middle segment is a Timoshenko segment: one piece, marked in the dump.
#[test]
fn chain_with_a_timoshenko_segment() {
    let a = analyse_json(
        r#"{
          "name": "clamped-free beam, a Timoshenko segment",
          "beams": [{"name": "mast", "start": "clamped", "end": "free", "segments": [
            {"length": 2.0, "EI": 3.0e6, "mass_per_length": 40.0},
            {"length": 1.5, "EI": 2.0e6, "mass_per_length": 30.0, "shear_stiffness": 4.0e8, "rotary_inertia": 0.2},
            {"length": 0.5, "EI": 1.0e6, "mass_per_length": 20.0}]}]
        }"#,
    );
    assert_eq!((a.parts.len(), a.loops(), a.boundaries(), a.unknowns()), (1, 0, 2, 4));
    assert!(format!("{a}").contains("3 segment(s), against x, 1 Timoshenko"), "{a}");
    snapshot("chain_timoshenko", &a);
}

/// Dampers and a loss factor: a lossy spring and a dashpot join two beams (two connections of
/// the graph: one loop, one cut), a dashpot to ground is a point element; the dump names each
/// one's damping.
#[test]
fn two_beams_with_dampers() {
    let a = analyse_json(
        r#"{
          "name": "two beams, a lossy spring, a dashpot between them and one to ground",
          "beams": [
            {"name": "a", "start": "clamped", "end": "free", "segments": [{"length": 2.0, "EI": 1.0e4, "mass_per_length": 3.0}]},
            {"name": "b", "start": "free", "end": "free", "segments": [{"length": 1.5, "EI": 5.0e3, "mass_per_length": 2.0}]}],
          "springs": [{"name": "k", "stiffness": 2.0e3, "loss_factor": 0.05, "a": {"beam": "a", "x": 2.0}, "b": {"beam": "b", "x": 0.5}}],
          "dampers": [{"name": "d", "coefficient": 40.0, "a": {"beam": "a", "x": 1.0}, "b": {"beam": "b", "x": 1.2}},
                      {"name": "g", "coefficient": 10.0, "a": {"beam": "b", "x": 1.5}}]
        }"#,
    );
    // Root (2 unknowns), three free or clamped tips (2 each), the cut of one spring (2): 10.
    assert_eq!((a.parts.len(), a.loops(), a.boundaries(), a.unknowns()), (1, 1, 6, 10));
    let dump = format!("{a}");
    assert!(dump.contains("loss factor η = 0.05"), "{dump}");
    assert!(
        dump.contains("spring d, K = 0") && dump.contains("dashpot c = 40 N·s/m"),
        "{dump}"
    );
    assert!(
        dump.contains("point element g on b at 1.5 m") && dump.contains("dashpot c = 10 N·s/m"),
        "{dump}"
    );
    snapshot("two_beams_dampers", &a);
}
