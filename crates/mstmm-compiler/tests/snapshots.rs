//! Snapshots (insta) of the plain-text and LaTeX dumps of the overall transfer equation for:
//! the booster in the seed's numbering and with the default choices, the seed's two-beam
//! example (12 rows, 12×12 after the boundary conditions), a core with three boosters, a chain
//! (one clamped–free beam of three segments with point elements) and a tree (two beams, one
//! spring). Each test also asserts the size line, whose numbers come from the seed (16×32 →
//! 16×28 → 16×16 for the booster, 12×12 for the two-beam example) or from counting by hand
//! (stated next to each). The snapshots were reviewed line by line against the seed's notation;
//! `seed_equations.rs` checks the seed-numbered one term by term.

mod common;

use common::*;
use mstmm_compiler::{compile, Flavour};
use mstmm_testkit::fixtures::TWO_BEAMS_ONE_SPRING;
use mstmm_topology::Analysis;

/// Snapshots both flavours and returns the text dump.
#[track_caller]
fn snapshot(name: &str, a: &Analysis) -> String {
    let c = compile(a).unwrap_or_else(|e| panic!("{name}: {e}"));
    let text = c.dump(Flavour::Text);
    let latex = c.dump(Flavour::Latex);
    insta::assert_snapshot!(format!("{name}_text"), text);
    insta::assert_snapshot!(format!("{name}_latex"), latex);
    text
}

#[test]
fn booster_seed_numbering() {
    let text = snapshot("booster_seed", &booster_seed());
    assert!(text.starts_with("U_all: 16x32 -> 16x28 -> 16x16\n"));
}

#[test]
fn booster_default_choices() {
    let text = snapshot("booster_default", &analyse_default(example("triple_beam_booster")));
    // The same sizes whichever root, cuts and input orders are chosen.
    assert!(text.starts_with("U_all: 16x32 -> 16x28 -> 16x16\n"));
}

#[test]
fn two_beam_example() {
    let text = snapshot("two_beam", &analyse_default(example("two_beam_three_springs")));
    // Sect. 3: 12 rows and Ū_all 12×12; 4 beam ends and 2 cuts give 4·4 + 4·2 = 24 columns,
    // 20 after the cut relations.
    assert!(text.starts_with("U_all: 12x24 -> 12x20 -> 12x12\n"));
}

#[test]
fn core_with_three_boosters() {
    let text = snapshot("three_boosters", &analyse_default(three_boosters()));
    // 4 beams × 2 ends and 3 cuts (6 springs, 4 beams: 6 − 4 + 1 loops): 8·4 + 6·2 = 44
    // columns, 38 after the cut relations, 8·2 + 3·2 = 22 unknowns.
    assert!(text.starts_with("U_all: 22x44 -> 22x38 -> 22x22\n"));
}

#[test]
fn chain() {
    let a = analyse_default(from_json(
        r#"{
          "name": "clamped-free mast: three segments, a rotational spring, a tip mass",
          "beams": [{"name": "mast", "start": "clamped", "end": "free", "segments": [
            {"length": 2.0, "EI": 3.0e6, "mass_per_length": 40.0},
            {"length": 1.5, "EI": 2.0e6, "mass_per_length": 30.0, "axial_force": -1.0e3},
            {"length": 0.5, "EI": 1.0e6, "mass_per_length": 20.0}]}],
          "rotational_springs": [{"name": "hinge", "beam": "mast", "x": 2.0, "stiffness": 5.0e5}],
          "masses": [{"name": "tip", "beam": "mast", "x": 4.0, "mass": 12.0, "rotary_inertia": 0.3}]
        }"#,
    ));
    let text = snapshot("chain", &a);
    // Only transfer rows: 4 × (4 + 4), 4 unknowns.
    assert!(text.starts_with("U_all: 4x8 -> 4x8 -> 4x4\n"));
    assert!(text.contains("T_{tip-mast(0,2)} = U_mast(0,2) U_hinge U_mast(2,4) U_tip"));
}

#[test]
fn tree() {
    let a = analyse_default(from_json(TWO_BEAMS_ONE_SPRING));
    let text = snapshot("tree", &a);
    // 4 beam ends, no cut: 16 columns; body left@1.2: one Y row; body right@0.7 (spring output):
    // Y and Θ rows and a moment balance; 4 + 1 + 2 + 1 = 8 rows = 4·2 unknowns.
    assert!(text.starts_with("U_all: 8x16 -> 8x16 -> 8x8\n"));
}

/// The booster under the inertial model: the same blocks on the `V` state, and the follower
/// force of each beam's thrust inside its first piece (the core's root piece, and each
/// booster's rear piece). The sizes do not change.
#[test]
fn booster_inertial() {
    let mut model = example("triple_beam_booster");
    model.spec.axial_model = Some("inertial".into());
    let model = model.spec.validate().unwrap();
    let text = snapshot("booster_inertial", &seed_numbered(model));
    assert!(text.starts_with("U_all: 16x32 -> 16x28 -> 16x16\n"));
    assert!(
        text.contains("beam states: Z = [Y, Θ, M, V] on every beam piece"),
        "{text}"
    );
    assert_eq!(text.matches("follower thrust").count(), 3, "{text}");
}

/// Mixed models: the core under the seed's, the boosters under the dead model.
#[test]
fn booster_mixed_states() {
    let mut model = example("triple_beam_booster");
    model.spec.beams[1].axial_model = Some("dead".into());
    model.spec.beams[2].axial_model = Some("dead".into());
    let text = snapshot("booster_mixed", &seed_numbered(model.spec.validate().unwrap()));
    assert!(text.contains("beam states: Z = [Y, Θ, M, Q] on 1, 4, 7 ("), "{text}");
    assert!(text.contains("beam states: Z = [Y, Θ, M, V] on "), "{text}");
    assert!(!text.contains("follower"), "{text}");
}

/// Item names with TeX's special characters typeset as written in `--latex` (issue 18, class
/// 6): every one is escaped, none is left to TeX.
#[test]
fn latex_escapes_every_special_character() {
    let specials = r"a#b&c%d$e{f}g\h^i~j_k";
    assert_eq!(
        mstmm_compiler::latex_text(specials),
        r"a\#b\&c\%d\$e\{f\}g\textbackslash{}h\textasciicircum{}i\textasciitilde{}j\_k"
    );
    let json = format!(
        r#"{{"beams": [{{"name": "{}", "start": "free", "end": "free",
            "segments": [{{"length": 1.0, "EI": 1.0, "mass_per_length": 1.0}}]}}]}}"#,
        specials.replace('\\', "\\\\")
    );
    let model = mstmm_topology::Model::from_json(&json).unwrap();
    let analysis = mstmm_topology::analyse(model, &mstmm_topology::AnalysisOptions::default()).unwrap();
    let compiled = mstmm_compiler::compile(&analysis).unwrap();
    let latex = compiled.dump(mstmm_compiler::Flavour::Latex);
    // Outside comments, no special character of the name survives unescaped.
    for line in latex.lines().filter(|l| !l.starts_with('%')) {
        if let Some(i) = line.find("a\\#b") {
            let rest = &line[i..];
            assert!(rest.starts_with(r"a\#b\&c\%d\$e\{f\}g\textbackslash{}h"), "{line}");
        }
        assert!(!line.contains("a#b"), "{line}");
    }
    assert!(latex.contains(r"a\#b\&c"), "{latex}");
}

/// A rigid body with offsets (`examples/models/rigid_bodies.json`): the state lines name the
/// body's inertia with its centre-of-mass offset, the ground spring at a body point and the
/// dummy body whose spring ports sit at arms. 2 beams (8 unknowns) and 2 cuts (4): 12 rows;
/// 4·4 + 4·2 = 24 columns, 20 after the cut relations.
#[test]
fn rigid_bodies() {
    let text = snapshot("rigid_bodies", &analyse_default(example("rigid_bodies")));
    assert!(text.starts_with("U_all: 12x24 -> 12x20 -> 12x12\n"), "{text}");
    assert!(text.contains("rigid body frame: m = 6 kg, J = 0.8 kg·m² at its centre of mass c = -0.3 m"));
    assert!(text.contains("ground spring g at a rigid body's point, arm a = 0.2 m"));
    assert!(text.contains("body upper@1.2: spring ports at a rigid body's points"));
}

/// A Timoshenko segment in a tree (two beams, one spring): the same blocks and sizes as the
/// Euler–Bernoulli tree (8×8, counted in `tree`), and a line naming the pieces whose `Θ` is the
/// section rotation.
#[test]
fn tree_with_a_timoshenko_segment() {
    let json = TWO_BEAMS_ONE_SPRING.replacen(
        r#""mass_per_length": 2.0}"#,
        r#""mass_per_length": 2.0, "shear_stiffness": 4.0e5, "rotary_inertia": 0.01}"#,
        1,
    );
    assert_ne!(json, TWO_BEAMS_ONE_SPRING, "the fixture has the segment to change");
    let text = snapshot("tree_timoshenko", &analyse_default(from_json(&json)));
    assert!(text.starts_with("U_all: 8x16 -> 8x16 -> 8x8\n"));
    assert_eq!(text.matches("Timoshenko segments").count(), 1, "{text}");
    assert!(text.contains("section rotation ψ"), "{text}");
}

/// Dampers and a loss factor (the model of the topology snapshot `two_beams_dampers`): the state
/// lines give each damped spring's `U` with its dynamic stiffness `K(ω)` (Eq. 5 with
/// `K(ω) = K·(1 + iη·sgn Re ω) + iωc`) and the damped ground spring's jumps.
#[test]
fn two_beams_with_dampers() {
    let json = r#"{
      "name": "two beams, a lossy spring, a dashpot between them and one to ground",
      "beams": [
        {"name": "a", "start": "clamped", "end": "free", "segments": [{"length": 2.0, "EI": 1.0e4, "mass_per_length": 3.0}]},
        {"name": "b", "start": "free", "end": "free", "segments": [{"length": 1.5, "EI": 5.0e3, "mass_per_length": 2.0}]}],
      "springs": [{"name": "k", "stiffness": 2.0e3, "loss_factor": 0.05, "a": {"beam": "a", "x": 2.0}, "b": {"beam": "b", "x": 0.5}}],
      "dampers": [{"name": "d", "coefficient": 40.0, "a": {"beam": "a", "x": 1.0}, "b": {"beam": "b", "x": 1.2}},
                  {"name": "g", "coefficient": 10.0, "a": {"beam": "b", "x": 1.5}}]
    }"#;
    let text = snapshot("two_beams_dampers", &analyse_default(from_json(json)));
    // 10 unknowns (the topology test's count): 10 rows; 6 boundaries of 4 or 2 entries
    // (4·4 + 2·2 = 20 columns), 18 after the cut relation, 10 after the boundary conditions.
    assert!(text.starts_with("U_all: 10x20 -> 10x18 -> 10x10\n"), "{text}");
    assert_eq!(text.matches("damped spring").count(), 2, "{text}");
    assert!(text.contains("K = 2000 N/m, η = 0.05, c = 0 N·s/m"), "{text}");
    assert!(text.contains("K = 0 N/m, η = 0, c = 40 N·s/m"), "{text}");
    assert!(text.contains("damped ground spring"), "{text}");
}
