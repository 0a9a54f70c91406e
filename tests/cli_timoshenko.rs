//! The Timoshenko booster example (`examples/models/triple_beam_booster_timoshenko.json`: the
//! booster's segments as thin-walled shells with shear stiffness and rotary inertia) through the
//! command line: it solves, the count certifies it, every flexible frequency lies below the
//! Euler–Bernoulli booster's (shear deformation and rotary inertia only soften: Rayleigh's
//! principle), and the example is the Euler–Bernoulli booster with exactly those two fields
//! added to every segment. A segment that buckles in shear is refused naming it.

mod common;

use serde_json::Value;

fn omegas(name: &str) -> Vec<(f64, bool)> {
    let out = common::ok(&["solve", &common::model(name), "--modes", "12", "--json"]);
    let v: Value = serde_json::from_str(&out).unwrap();
    v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| (m["omega"].as_f64().unwrap(), m["rigid_body"].as_bool().unwrap()))
        .collect()
}

#[test]
fn timoshenko_booster_softens_every_mode() {
    let eb = omegas("triple_beam_booster");
    let t = omegas("triple_beam_booster_timoshenko");
    assert_eq!(eb.len(), 12);
    assert_eq!(t.len(), 12);
    for (k, (e, t)) in eb.iter().zip(&t).enumerate() {
        assert_eq!(e.1, t.1, "mode {}: rigid in one only", k + 1);
        if !e.1 {
            assert!(t.0 < e.0, "mode {}: {} ≥ {}", k + 1, t.0, e.0);
        }
    }
    // The shells are slender (L/r ≈ 30): the first flexible mode moves by well under 10 %.
    let first = eb.iter().zip(&t).find(|(e, _)| !e.1).unwrap();
    assert!((first.0 .0 - first.1 .0) / first.0 .0 < 0.1, "{first:?}");
}

#[test]
fn the_example_is_the_booster_with_two_fields_per_segment() {
    let read =
        |name: &str| -> Value { serde_json::from_str(&std::fs::read_to_string(common::model(name)).unwrap()).unwrap() };
    let (eb, mut t) = (read("triple_beam_booster"), read("triple_beam_booster_timoshenko"));
    let r: f64 = 1.2;
    for (b, bt) in eb["beams"]
        .as_array()
        .unwrap()
        .iter()
        .zip(t["beams"].as_array_mut().unwrap())
    {
        for (s, st) in b["segments"]
            .as_array()
            .unwrap()
            .iter()
            .zip(bt["segments"].as_array_mut().unwrap())
        {
            let (ei, m) = (s["EI"].as_f64().unwrap(), s["mass_per_length"].as_f64().unwrap());
            let g = st
                .as_object_mut()
                .unwrap()
                .remove("shear_stiffness")
                .unwrap()
                .as_f64()
                .unwrap();
            let j = st
                .as_object_mut()
                .unwrap()
                .remove("rotary_inertia")
                .unwrap()
                .as_f64()
                .unwrap();
            assert!((g / (0.5 * ei / (r * r)) - 1.0).abs() < 1e-5, "{g}");
            assert!((j / (m * r * r) - 1.0).abs() < 1e-5, "{j}");
            assert_eq!(s, st);
        }
    }
    assert_eq!(eb["springs"], t["springs"]);
}

#[test]
fn shear_buckling_is_refused_naming_the_segment() {
    let dir = std::env::temp_dir().join(format!("mstmm-cli-timoshenko-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("buckled.json");
    let text = std::fs::read_to_string(common::model("triple_beam_booster_timoshenko"))
        .unwrap()
        .replacen("\"shear_stiffness\": 1388890000.0", "\"shear_stiffness\": 1000.0", 1);
    std::fs::write(&path, text).unwrap();
    common::fails(
        &["solve", path.to_str().unwrap()],
        2,
        &["beam `core`, segment 1", "shear_stiffness", "shear buckling"],
    );
    std::fs::remove_dir_all(&dir).ok();
}
