//! Refusals: bad sweep files exit 2 naming the parameter and the step and write nothing, and a
//! step the solver refuses exits 1 naming it, keeping the steps done (a corrupt plan is then
//! refused by `--resume` and by `merge`).

use super::*;

#[test]
fn bad_sweeps_exit_2_naming_the_parameter_and_the_step_and_write_nothing() {
    let dir = scratch("sweep_bad");
    let two = root().join("examples/models/two_beam_three_springs.json");
    let model = s(&two);
    let x = |values: Value| json!({"model": model, "parameters": [{"pointer": "/springs/0/a/x", "values": values}]});
    let cases: Vec<(&str, Value, Vec<&str>)> = vec![
        (
            "unknown_pointer",
            json!({"model": model, "parameters": [{"pointer": "/springs/7/a/x", "values": [0.1]}]}),
            vec!["parameter 1 `/springs/7/a/x`", "step 0", "no such location"],
        ),
        (
            "invalid_value",
            json!({"model": model, "parameters": [
                {"pointer": "/springs/1/stiffness", "values": [1000, 2000]},
                {"pointer": "/beams/0/segments/0/EI", "values": [1.0, 2.0, -1.0]}]}),
            vec!["step 2", "parameter 2 `/beams/0/segments/0/EI` = -1.0", "EI"],
        ),
        (
            "outside_beam",
            x(json!([0.1, 1.5])),
            vec!["step 1", "parameter 1 `/springs/0/a/x` = 1.5", "outside beam"],
        ),
        (
            "wrong_type",
            x(json!([0.1, "left"])),
            vec!["step 1", "parameter 1 `/springs/0/a/x` = \"left\""],
        ),
        (
            "empty_values",
            x(json!([])),
            vec!["parameter 1 `/springs/0/a/x`", "`values` is empty"],
        ),
        (
            "zip_unequal",
            json!({"model": model, "combine": "zip", "parameters": [
                {"pointer": "/springs/0/a/x", "values": [0.1, 0.2]},
                {"pointer": "/springs/0/b/x", "values": [0.1, 0.2, 0.3]}]}),
            vec![
                "zip",
                "parameter 1 `/springs/0/a/x` has 2",
                "parameter 2 `/springs/0/b/x` has 3",
            ],
        ),
        (
            "labels_count",
            json!({"model": model, "labels": ["a"], "parameters": [{"pointer": "/springs/0/a/x", "values": [0.1, 0.2]}]}),
            vec!["`labels` has 1 entries for 2 steps"],
        ),
        (
            "no_parameters",
            json!({"model": model, "parameters": []}),
            vec!["`parameters` is empty"],
        ),
        (
            "duplicate_pointer",
            json!({"model": model, "parameters": [
                {"pointer": "/springs/0/a/x", "values": [0.1]},
                {"pointer": "/springs/0/a/x", "values": [0.2]}]}),
            vec!["parameter 2 `/springs/0/a/x`: the same pointer as parameter 1"],
        ),
        (
            "too_many_samples",
            json!({"model": model, "modes": 100000, "parameters": [{"pointer": "/springs/0/a/x", "values": [0.1]}]}),
            vec!["shape samples per step"],
        ),
        (
            "pointer_into_replaced",
            json!({"model": model, "parameters": [
                {"pointer": "/springs/0/a", "values": [7]},
                {"pointer": "/springs/0/a/x", "values": [0.1]}]}),
            vec!["parameter 2 `/springs/0/a/x`", "step 0", "no such location"],
        ),
        (
            "modes_and_omega",
            json!({"model": model, "modes": 3, "omega_max": 10.0, "parameters": [{"pointer": "/name", "values": ["a"]}]}),
            vec!["not both"],
        ),
        (
            "modes_zero",
            json!({"model": model, "modes": 0, "parameters": []}),
            vec!["`modes` must be at least 1"],
        ),
        (
            "omega_negative",
            json!({"model": model, "omega_max": -1.0, "parameters": []}),
            vec!["`omega_max`"],
        ),
        (
            "unknown_field",
            json!({"model": model, "parameters": [], "stpes": 3}),
            vec!["unknown field `stpes`"],
        ),
        (
            "range_zero_steps",
            x(json!({"from": 0.1, "to": 0.4, "steps": 0})),
            vec!["parameter 1", "`steps`"],
        ),
        (
            "range_log_zero",
            x(json!({"from": 0.0, "to": 0.4, "steps": 3, "scale": "log"})),
            vec!["parameter 1", "log range"],
        ),
        (
            "range_scale",
            x(json!({"from": 0.1, "to": 0.4, "steps": 3, "scale": "cubic"})),
            vec!["parameter 1", "`scale`"],
        ),
        (
            "range_field",
            x(json!({"from": 0.1, "to": 0.4, "n": 3})),
            vec!["parameter 1", "unknown field `n`"],
        ),
        (
            "values_string",
            x(json!("0.1")),
            vec!["parameter 1", "`values` must be a list or a range"],
        ),
        (
            "combine",
            json!({"model": model, "combine": "cross", "parameters": []}),
            vec!["unknown variant `cross`"],
        ),
        (
            "points",
            json!({"model": model, "points": 1, "parameters": [{"pointer": "/name", "values": ["a"]}]}),
            vec!["`points`"],
        ),
        (
            "model_missing",
            json!({"model": "nowhere.json", "parameters": []}),
            vec!["nowhere.json"],
        ),
        (
            "model_number",
            json!({"model": 3, "parameters": []}),
            vec!["`model` must be a path"],
        ),
        (
            "model_invalid",
            json!({"model": {"beams": []}, "parameters": []}),
            vec!["`model`", "no beams"],
        ),
    ];
    for (name, sweep, needles) in cases {
        let file = dir.join(format!("{name}.json"));
        write(&file, &sweep);
        let out = dir.join(format!("out_{name}"));
        let err = fails(&["sweep", s(&file), "--out", s(&out)], 2, &needles);
        assert!(
            !out.exists(),
            "{name}: wrote {} although it failed: {err}",
            out.display()
        );
    }
    // Not JSON at all, and no file.
    let file = dir.join("garbage.json");
    std::fs::write(&file, "{\"model\": ").unwrap();
    fails(
        &["sweep", s(&file), "--out", s(&dir.join("o1"))],
        2,
        &["garbage.json", "EOF"],
    );
    fails(
        &["sweep", s(&dir.join("none.json")), "--out", s(&dir.join("o2"))],
        2,
        &["none.json"],
    );
    // Bad arguments.
    let good = dir.join("good.json");
    write(&good, &x(json!([0.1, 0.2])));
    for (args, needle) in [
        (vec!["--shard", "3/3"], "--shard 3/3"),
        (vec!["--shard", "x"], "--shard x"),
        (vec!["--shard", "1/0"], "--shard 1/0"),
        (vec!["--threads", "0"], "--threads"),
    ] {
        let out = dir.join("o3");
        let mut a = vec!["sweep", s(&good), "--out", s(&out)];
        a.extend(args);
        fails(&a, 2, &[needle]);
        assert!(!out.exists());
    }
    let r = mstmm(&["sweep", s(&good)]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    let r = mstmm(&["sweep", "merge", "--out", s(&dir.join("o4"))]);
    assert_eq!(r.code, 2, "{}", r.stderr);
}

#[test]
fn a_failed_solve_exits_1_naming_the_step_and_keeps_the_steps_done() {
    // The booster with one segment 8,000 km long: far outside a physical range, refused by the
    // solver (tests/cli_exit_codes.rs); step 0 is the model as it is.
    let dir = scratch("sweep_solve_fails");
    let sweep = dir.join("sweep.json");
    let booster = root().join("examples/models/triple_beam_booster.json");
    write(
        &sweep,
        &json!({"model": s(&booster), "modes": 3, "labels": ["as built", "absurd"],
            "parameters": [{"pointer": "/beams/2/segments/0/length", "values": [8, 8.0e6]}]}),
    );
    let out = dir.join("out");
    fails(
        &["sweep", s(&sweep), "--out", s(&out)],
        1,
        &["step 1 (absurd)", "part 1"],
    );
    assert!(out.join("steps/00000.json").exists());
    assert!(!out.join("steps/00001.json").exists() && !out.join("sweep.csv").exists());
    // A corrupt plan.json is refused by --resume and by merge (exit 2).
    std::fs::write(out.join("plan.json"), "{\"name\": 1}").unwrap();
    fails(
        &["sweep", s(&sweep), "--out", s(&out), "--resume"],
        2,
        &["plan.json", "not a sweep plan"],
    );
    fails(
        &["sweep", "merge", "--out", s(&dir.join("m")), s(&out)],
        2,
        &["plan.json", "not a sweep plan"],
    );
}
