//! The damped booster example (`examples/models/triple_beam_booster_damped.json`: the booster
//! with a loss factor on every joint spring and a dashpot beside each aft joint) through the
//! command line: it solves in the complex `ω` plane, the count certifies it, every flexible mode
//! decays and stays near the undamped booster's (light damping), the outputs carry `ζ` and
//! `Im ω`, and the commands that need real mode shapes refuse it by name.

mod common;

use serde_json::Value;

fn modes(name: &str) -> Value {
    let out = common::ok(&["solve", &common::model(name), "--modes", "10", "--json"]);
    serde_json::from_str(&out).unwrap()
}

#[test]
fn damped_booster_decays_near_the_undamped_frequencies() {
    let undamped = modes("triple_beam_booster");
    let damped = modes("triple_beam_booster_damped");
    let (u, d) = (
        undamped["modes"].as_array().unwrap(),
        damped["modes"].as_array().unwrap(),
    );
    assert_eq!(u.len(), 10);
    assert_eq!(d.len(), 10);
    for (k, (u, d)) in u.iter().zip(d).enumerate() {
        let rigid = d["rigid_body"].as_bool().unwrap();
        assert_eq!(rigid, u["rigid_body"].as_bool().unwrap(), "mode {}", k + 1);
        let (wu, wd) = (u["omega"].as_f64().unwrap(), d["omega"].as_f64().unwrap());
        let zeta = d["damping_ratio"].as_f64().unwrap();
        let decay = d["decay_rate"].as_f64().unwrap();
        if rigid {
            assert_eq!((wd, zeta), (0.0, 0.0));
            continue;
        }
        // ζ = Im ω/|ω|, both reported.
        assert!((decay - zeta * wd).abs() <= 1e-12 * wd, "mode {}", k + 1);
        assert!(zeta > 0.0 && zeta < 0.05, "mode {}: ζ = {zeta}", k + 1);
        assert!(
            (wd - wu).abs() < 0.05 * wu,
            "mode {}: |ω| = {wd} vs {wu} undamped",
            k + 1
        );
        assert_eq!(d["stability"], "stable");
    }
    let checks = damped["checks"].as_array().unwrap();
    assert!(checks.iter().all(|c| c["complete"].as_bool().unwrap()), "{checks:?}");
    // The undamped model's output is unchanged: no damping fields.
    assert!(u[2].get("damping_ratio").is_none());
}

#[test]
fn the_example_is_the_booster_with_damped_joints() {
    let read =
        |name: &str| -> Value { serde_json::from_str(&std::fs::read_to_string(common::model(name)).unwrap()).unwrap() };
    let (eb, mut d) = (read("triple_beam_booster"), read("triple_beam_booster_damped"));
    assert_eq!(eb["beams"], d["beams"]);
    for s in d["springs"].as_array_mut().unwrap() {
        let eta = s.as_object_mut().unwrap().remove("loss_factor").unwrap();
        assert_eq!(eta.as_f64(), Some(0.04));
    }
    assert_eq!(eb["springs"], d["springs"]);
    assert_eq!(d["dampers"].as_array().unwrap().len(), 2);
}

#[test]
fn table_and_csv_carry_the_damping() {
    let model = common::model("triple_beam_booster_damped");
    let table = common::ok(&["solve", &model, "--modes", "4", "--summary"]);
    assert!(table.contains("zeta") && table.contains("Im ω [1/s]"), "{table}");
    assert!(table.contains("counts") && table.contains("|ω| ≤"), "{table}");
    assert!(table.contains("not computed for a damped model"), "{table}");
    let csv = common::ok(&["solve", &model, "--modes", "4", "--csv"]);
    assert!(
        csv.lines().next().unwrap().ends_with(",damping_ratio,decay_rate"),
        "{csv}"
    );
    assert_eq!(csv.lines().count(), 5);
}

#[test]
fn mode_shapes_of_a_damped_model_are_refused() {
    let model = common::model("triple_beam_booster_damped");
    let dir = common::scratch("damped-modes");
    common::fails(
        &["modes", &model, "--modes", "3", "--out", dir.to_str().unwrap()],
        2,
        &["damped", "complex"],
    );
}
