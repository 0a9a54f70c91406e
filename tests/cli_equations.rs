//! `mstmm equations`: the compiler's text and LaTeX dumps of both example models, with the
//! seed's numbering of the booster (its Eq. 7 block `T_{12-1}` and the sizes 16x32 -> 16x28
//! -> 16x16).

mod common;

use common::{model, ok, MODELS};
use mstmm::compiler::{compile, Flavour};
use mstmm::topology::{analyse, seed_booster_options, AnalysisOptions};

fn library_dump(name: &str, seed: bool, flavour: Flavour) -> String {
    let m = mstmm::read_model(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(model(name))).unwrap();
    let opts = if seed {
        seed_booster_options(&m).unwrap()
    } else {
        AnalysisOptions::default()
    };
    let mut s = compile(&analyse(m, &opts).unwrap()).unwrap().dump(flavour);
    if !s.ends_with('\n') {
        s.push('\n');
    }
    s
}

#[test]
fn text_and_latex_dumps_are_the_compilers() {
    for name in MODELS {
        assert_eq!(
            ok(&["equations", &model(name)]),
            library_dump(name, false, Flavour::Text),
            "{name}"
        );
        assert_eq!(
            ok(&["equations", &model(name), "--latex"]),
            library_dump(name, false, Flavour::Latex),
            "{name}"
        );
    }
}

#[test]
fn two_beam_reduces_to_12_by_12() {
    let out = ok(&["equations", &model("two_beam_three_springs")]);
    assert!(out.contains("U_all: 12x24 -> 12x20 -> 12x12"), "{out}");
}

#[test]
fn booster_in_seed_numbering() {
    let out = ok(&["equations", &model("triple_beam_booster"), "--numbering", "seed"]);
    assert_eq!(out.lines().next(), Some("U_all: 16x32 -> 16x28 -> 16x16"));
    assert!(
        out.contains("T_{12-1} = U_1 U_{2,I2} U_4 U_{5,I1} U_6 U_{11,I1} U_12"),
        "{out}"
    );
    assert_eq!(out, library_dump("triple_beam_booster", true, Flavour::Text));
    let latex = ok(&[
        "equations",
        &model("triple_beam_booster"),
        "--numbering",
        "seed",
        "--latex",
    ]);
    assert_eq!(latex, library_dump("triple_beam_booster", true, Flavour::Latex));
    assert!(latex.contains("\\mathbf{U}"), "{latex}");
}

/// `mstmm equations` states which state vector its blocks use: `Q` for the example models (the
/// seed's convention), `V` and the follower force under the inertial model.
#[test]
fn equations_state_the_state_vector() {
    let out = ok(&["equations", &model("triple_beam_booster"), "--numbering", "seed"]);
    assert!(
        out.contains("# beam states: Z = [Y, Θ, M, Q] on every beam piece"),
        "{out}"
    );
    assert!(!out.contains("follower"), "{out}");
    let dir = common::scratch("equations_state");
    let path = dir.join("inertial.json");
    let text =
        std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(model("triple_beam_booster")))
            .unwrap()
            .replace(r#""axial_model": "seed""#, r#""axial_model": "inertial""#);
    std::fs::write(&path, text).unwrap();
    let out = ok(&["equations", path.to_str().unwrap(), "--numbering", "seed"]);
    assert!(
        out.contains("# beam states: Z = [Y, Θ, M, V] on every beam piece"),
        "{out}"
    );
    assert!(
        out.contains("# follower thrust T = 2550000 N at x = 0 of 1: U_1 includes F = I + T·e4·e2^T there"),
        "{out}"
    );
    // A bad value is a model error (exit 2) naming the field and the beam.
    let bad = dir.join("bad.json");
    let text = std::fs::read_to_string(&path).unwrap().replacen(
        r#""name": "core","#,
        r#""name": "core", "axial_model": "follower","#,
        1,
    );
    std::fs::write(&bad, text).unwrap();
    common::fails(
        &["equations", bad.to_str().unwrap()],
        2,
        &["beam `core`", "`axial_model`", "follower"],
    );
}
