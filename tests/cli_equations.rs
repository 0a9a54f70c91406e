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
