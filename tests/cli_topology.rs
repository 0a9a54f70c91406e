//! `mstmm topology`: the readable dump and the `--json` summary of both example models, with
//! the default rule and with the seed's numbering, checked against the library's analysis.

mod common;

use common::{model, ok, MODELS};
use mstmm::topology::{analyse, seed_booster_options, AnalysisOptions};
use serde_json::Value;

fn library_analysis(name: &str, seed: bool) -> mstmm::topology::Analysis {
    let m = mstmm::read_model(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(model(name))).unwrap();
    let opts = if seed {
        seed_booster_options(&m).unwrap()
    } else {
        AnalysisOptions::default()
    };
    analyse(m, &opts).unwrap()
}

#[test]
fn text_dump_is_the_library_display() {
    for name in MODELS {
        let out = ok(&["topology", &model(name)]);
        assert_eq!(out, library_analysis(name, false).to_string(), "{name}");
        assert!(out.contains("loops: 2"), "{name}:\n{out}");
    }
}

#[test]
fn json_summary_matches_the_library() {
    for name in MODELS {
        let out = ok(&["topology", &model(name), "--json"]);
        let v: Value = serde_json::from_str(&out).expect("valid JSON");
        let lib = library_analysis(name, false).summary();
        assert_eq!(v["root"], lib.root.as_str());
        assert_eq!(v["loops"], lib.loops);
        assert_eq!(v["boundaries"], lib.boundaries);
        assert_eq!(v["unknowns"], lib.unknowns);
        let cuts: Vec<&str> = v["cuts"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_str().unwrap())
            .collect();
        assert_eq!(cuts, lib.cuts);
        assert_eq!(v["parts"].as_array().unwrap().len(), 1);
    }
    let v: Value = serde_json::from_str(&ok(&["topology", &model("two_beam_three_springs"), "--json"])).unwrap();
    assert_eq!(
        (v["loops"].as_u64(), v["boundaries"].as_u64(), v["unknowns"].as_u64()),
        (Some(2), Some(8), Some(12))
    );
}

#[test]
fn seed_numbering_of_the_booster() {
    let out = ok(&[
        "topology",
        &model("triple_beam_booster"),
        "--json",
        "--numbering",
        "seed",
    ]);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["root"], "Z_{1,0}");
    assert_eq!(v["loops"], 2);
    assert_eq!(v["boundaries"], 10);
    assert_eq!(v["unknowns"], 16);
    assert_eq!(
        v["cuts"],
        serde_json::json!(["Z_{9,0} = C Z_{9,3}", "Z_{2,0} = C Z_{2,13}"])
    );
    let text = ok(&["topology", &model("triple_beam_booster"), "--numbering", "seed"]);
    assert_eq!(text, library_analysis("triple_beam_booster", true).to_string());
}
