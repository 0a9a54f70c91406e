//! Exit codes and messages of `mstmm`: 2 for a malformed model file, an unknown field, an
//! invalid model, a missing file and bad arguments (the message names the offending item);
//! 1 when the solve itself fails (a pinned–pinned column past its Euler load, where the
//! completeness check counts a root at ω² < 0); stdout stays empty on every failure and no
//! output file is written.

mod common;

use common::{fails, model, scratch};
use std::path::PathBuf;

fn write_model(test: &str, text: &str) -> PathBuf {
    let dir = scratch(test);
    let path = dir.join("model.json");
    std::fs::write(&path, text).unwrap();
    path
}

const BEAM: &str = r#"{"name": "b", "start": "free", "end": "free", "segments": [{"length": 1.0, "EI": 1.0, "mass_per_length": 1.0}]}"#;

#[test]
fn malformed_json_names_line_and_column() {
    let path = write_model("malformed", "{\n  \"beams\": [\n    {\"name\": \"b\",,}\n  ]\n}\n");
    let p = path.to_str().unwrap();
    for cmd in ["topology", "equations", "solve"] {
        fails(&[cmd, p], 2, &[p, "line 3, column"]);
    }
}

#[test]
fn unknown_field_is_named() {
    let text = format!(r#"{{"beams": [{BEAM}], "springz": []}}"#);
    let path = write_model("unknown_field", &text);
    let p = path.to_str().unwrap();
    fails(&["solve", p], 2, &[p, "unknown field `springz`"]);
    fails(&["topology", p, "--json"], 2, &["springz"]);
}

#[test]
fn invalid_models_name_the_item() {
    let spring_outside = format!(
        r#"{{"beams": [{BEAM}], "springs": [{{"name": "k9", "stiffness": 10.0, "a": {{"beam": "b", "x": 2.5}}}}]}}"#
    );
    let p = write_model("outside", &spring_outside);
    fails(&["solve", p.to_str().unwrap()], 2, &["spring `k9`", "outside beam `b`"]);
    let bad_segment = r#"{"beams": [{"name": "core", "start": "free", "end": "free",
        "segments": [{"length": 1.0, "EI": 1.0, "mass_per_length": 1.0}, {"length": -2.0, "EI": 1.0, "mass_per_length": 1.0}]}]}"#;
    let p = write_model("bad_segment", bad_segment);
    fails(
        &["modes", p.to_str().unwrap(), "--out", "/nonexistent"],
        2,
        &["beam `core`, segment 2"],
    );
    let unknown_beam = format!(
        r#"{{"beams": [{BEAM}], "springs": [{{"name": "k1", "stiffness": 10.0, "a": {{"beam": "b", "x": 0.5}}, "b": {{"beam": "nope", "x": 0.5}}}}]}}"#
    );
    let p = write_model("unknown_beam", &unknown_beam);
    fails(
        &["equations", p.to_str().unwrap()],
        2,
        &["spring `k1`", "unknown beam `nope`"],
    );
}

#[test]
fn missing_file_names_the_path() {
    for cmd in ["topology", "equations", "solve"] {
        fails(&[cmd, "no/such/model.json"], 2, &["no/such/model.json"]);
    }
    fails(
        &[
            "det",
            "no/such/model.json",
            "--omega-min",
            "1",
            "--omega-max",
            "2",
            "--out",
            "x.svg",
        ],
        2,
        &["no/such/model.json"],
    );
}

#[test]
fn bad_arguments_exit_2() {
    let two = model("two_beam_three_springs");
    // clap's own errors.
    fails(&[], 2, &["Usage"]);
    fails(&["frobnicate", &two], 2, &["frobnicate"]);
    fails(&["solve", &two, "--modes", "many"], 2, &["--modes"]);
    fails(
        &["solve", &two, "--modes", "3", "--omega-max", "50"],
        2,
        &["--omega-max"],
    );
    fails(&["solve", &two, "--json", "--csv"], 2, &["--csv"]);
    fails(&["solve", &two, "--numbering", "roman"], 2, &["roman"]);
    fails(&["modes", &two], 2, &["--out"]);
    fails(
        &["det", &two, "--omega-max", "5", "--out", "x.svg"],
        2,
        &["--omega-min"],
    );
    // Ours.
    fails(&["solve", &two, "--modes", "0"], 2, &["--modes"]);
    fails(&["solve", &two, "--omega-max", "-5"], 2, &["--omega-max"]);
    fails(
        &["modes", &two, "--out", "/nonexistent", "--points", "1"],
        2,
        &["--points"],
    );
    fails(
        &["det", &two, "--omega-min", "5", "--omega-max", "1", "--out", "x.svg"],
        2,
        &["--omega-max"],
    );
    fails(
        &["det", &two, "--omega-min", "1", "--omega-max", "5", "--out", "x.png"],
        2,
        &["x.png", ".svg or .csv"],
    );
    fails(
        &[
            "det",
            &two,
            "--omega-min",
            "1",
            "--omega-max",
            "5",
            "--part",
            "2",
            "--out",
            "x.svg",
        ],
        2,
        &["--part 2"],
    );
    // The seed numbering needs the booster's structure.
    fails(
        &["topology", &two, "--numbering", "seed"],
        2,
        &["--numbering seed", "3 beams"],
    );
}

/// A pinned–pinned column under 1.5 times its Euler load: `ω₁² < 0`, which the
/// argument-principle count sees and no real root accounts for.
#[test]
fn a_column_past_its_euler_load_reports_a_divergence_with_exit_0() {
    // (π/L)⁴·EI/m̄·(1 − 1.5) = −48.70 for L = EI = m̄ = 1 at 1.5 × the Euler load.
    let s = -1.5 * std::f64::consts::PI.powi(2);
    let text = format!(
        r#"{{"name": "column past its Euler load", "beams": [{{"name": "column", "start": "pinned", "end": "pinned",
            "segments": [{{"length": 1.0, "EI": 1.0, "mass_per_length": 1.0, "axial_force": {s}}}]}}]}}"#
    );
    let path = write_model("euler_divergence", &text);
    let p = path.to_str().unwrap();
    let r = common::mstmm(&["solve", p, "--modes", "3", "--json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stderr.contains("warning: mode 1 is unstable (divergence)"),
        "{}",
        r.stderr
    );
    let v: serde_json::Value = serde_json::from_str(&r.stdout).expect("JSON");
    let first = &v["modes"][0];
    assert_eq!(first["stability"], "divergence");
    let exact = -0.5 * std::f64::consts::PI.powi(4);
    let got = first["omega_sq_re"].as_f64().unwrap();
    assert!((got - exact).abs() < 1e-9 * exact.abs(), "{got} vs {exact}");
    assert_eq!(v["modes"][1]["stability"], "stable");
    let csv = common::mstmm(&["solve", p, "--modes", "3", "--csv"]).stdout;
    assert!(csv.lines().nth(1).unwrap().contains(",divergence,"), "{csv}");
}

#[test]
fn solve_failure_exits_1_with_nothing_written() {
    // The booster with one segment 8,000 km long: far outside a physical range, refused.
    let mut v: serde_json::Value =
        serde_json::from_str(include_str!("../examples/models/triple_beam_booster.json")).unwrap();
    v["beams"][2]["segments"][0]["length"] = serde_json::json!(8.0e6);
    let path = write_model("absurd", &v.to_string());
    let p = path.to_str().unwrap();
    fails(&["solve", p, "--modes", "3"], 1, &[p, "part 1"]);
    fails(&["solve", p, "--modes", "3", "--json"], 1, &["part 1"]);
    let out = path.parent().unwrap().join("modes_out");
    fails(
        &["modes", p, "--modes", "3", "--out", out.to_str().unwrap()],
        1,
        &["part 1"],
    );
    assert!(!out.exists(), "nothing written on failure");
    let fig = path.parent().unwrap().join("det.svg");
    fails(
        &[
            "det",
            p,
            "--omega-min",
            "1",
            "--omega-max",
            "30",
            "--out",
            fig.to_str().unwrap(),
        ],
        2,
        // An 8,000 km beam has half a million natural frequencies below 30 rad/s (Weyl's
        // law): more than the solver searches, a refusal of the range asked (exit 2).
        &["part 1", "Weyl's estimate", "limit of 500"],
    );
    assert!(!fig.exists(), "nothing written on failure");
    // The topology and the equations of that model are fine.
    common::ok(&["topology", p]);
    common::ok(&["equations", p]);
}

#[test]
fn unwritable_output_exits_1() {
    let dir = scratch("unwritable");
    let blocker = dir.join("file");
    std::fs::write(&blocker, "not a folder").unwrap();
    let out = blocker.join("sub");
    fails(
        &[
            "modes",
            &model("two_beam_three_springs"),
            "--modes",
            "1",
            "--out",
            out.to_str().unwrap(),
        ],
        1,
        &["cannot create"],
    );
}

/// `-` as the model path reads standard input (issue 18, class 8); a bad model there is named
/// `-`; a top-level JSON array is refused with exit 2 (class 7).
#[test]
fn dash_reads_the_model_from_standard_input() {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let run = |stdin: &str, args: &[&str]| {
        let mut child = Command::new(env!("CARGO_BIN_EXE_mstmm"))
            .args(args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        child.stdin.take().unwrap().write_all(stdin.as_bytes()).unwrap();
        let out = child.wait_with_output().unwrap();
        (
            out.status.code().unwrap(),
            String::from_utf8(out.stdout).unwrap(),
            String::from_utf8(out.stderr).unwrap(),
        )
    };
    let text =
        std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(model("two_beam_three_springs")))
            .unwrap();
    let (code, from_stdin, _) = run(&text, &["solve", "-", "--modes", "4", "--json"]);
    assert_eq!(code, 0);
    let from_file = common::ok(&["solve", &model("two_beam_three_springs"), "--modes", "4", "--json"]);
    assert_eq!(from_stdin, from_file);
    let (code, out, err) = run(r#"["x", [["b","free","free",[[1.0,166.67,0.78]]]]]"#, &["solve", "-"]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty());
    assert!(
        err.contains("-: model file, at `(top level)`: expected a JSON object, found an array"),
        "{err}"
    );
    let (code, _, err) = run(&format!(r#"{{"beams": [{BEAM}], "springz": []}}"#), &["solve", "-"]);
    assert_eq!(code, 2);
    assert!(err.contains("unknown field `springz`"), "{err}");
}

/// `--points` is bounded (issue 18, class 4): a billion points is refused at once with exit 2
/// and the limit, not run until memory runs out; so is a modest `--points` times many modes.
#[test]
fn huge_point_counts_are_refused() {
    let m = model("two_beam_three_springs");
    let dir = scratch("huge_points");
    let out = dir.join("modes");
    fails(
        &["modes", &m, "--out", out.to_str().unwrap(), "--points", "1000000000"],
        2,
        &["--points: must be from 2 to 100001, got 1000000000"],
    );
    assert!(!out.exists(), "nothing written");
    let csv = dir.join("det.csv");
    fails(
        &[
            "det",
            &m,
            "--omega-min",
            "1",
            "--omega-max",
            "2",
            "--points",
            "1000000000",
            "--out",
            csv.to_str().unwrap(),
        ],
        2,
        &["--points: must be from 2 to 1000000, got 1000000000"],
    );
    fails(
        &[
            "modes",
            &m,
            "--out",
            out.to_str().unwrap(),
            "--modes",
            "400",
            "--points",
            "100001",
        ],
        2,
        &["samples, more than the 25000000"],
    );
    assert!(!out.exists() && !csv.exists(), "nothing written");
}

/// `mstmm modes` writes its files as one set (issue 18, class 5): where one cannot be written
/// none of the run's files appear (and none is truncated), and a second run into the same folder
/// leaves no mode file of the first behind.
#[test]
fn mode_files_are_written_as_one_set() {
    let m = model("two_beam_three_springs");
    let dir = scratch("one_set");
    let out = dir.join("modes");
    let o = out.to_str().unwrap();
    // A folder named modes.svg: the figure cannot be written, so nothing is.
    std::fs::create_dir_all(out.join("modes.svg")).unwrap();
    fails(
        &["modes", &m, "--out", o, "--modes", "4"],
        1,
        &["cannot write", "modes.svg"],
    );
    let names = |p: &std::path::Path| {
        let mut v: Vec<String> = std::fs::read_dir(p)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
            .collect();
        v.sort();
        v
    };
    assert_eq!(names(&out), ["modes.svg"], "only the blocker remains");
    std::fs::remove_dir(out.join("modes.svg")).unwrap();
    // Four modes, then two: the folder holds the second run's files only.
    common::ok(&["modes", &m, "--out", o, "--modes", "4", "--points", "5"]);
    assert_eq!(
        names(&out),
        [
            "mode_01.csv",
            "mode_02.csv",
            "mode_03.csv",
            "mode_04.csv",
            "modes.csv",
            "modes.svg"
        ]
    );
    common::ok(&["modes", &m, "--out", o, "--modes", "2", "--points", "5"]);
    assert_eq!(names(&out), ["mode_01.csv", "mode_02.csv", "modes.csv", "modes.svg"]);
    // A staging folder an interrupted run left behind is removed by the next run.
    std::fs::create_dir_all(out.join(".mstmm-partial-99999")).unwrap();
    std::fs::write(out.join(".mstmm-partial-99999").join("mode_01.csv"), "trunc").unwrap();
    common::ok(&["modes", &m, "--out", o, "--modes", "2", "--points", "5"]);
    assert_eq!(names(&out), ["mode_01.csv", "mode_02.csv", "modes.csv", "modes.svg"]);
    // Files other than mode files are not the run's to remove.
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    common::ok(&["modes", &m, "--out", o, "--modes", "1", "--points", "5"]);
    assert_eq!(names(&out), ["mode_01.csv", "modes.csv", "modes.svg", "notes.txt"]);
}

/// A `modes` run stopped by SIGTERM, SIGINT or SIGKILL at any moment of its writing leaves no
/// half-written file (issue 18, class 5): the folder holds either nothing of the run or the
/// whole set, byte for byte that of an uninterrupted run (the staging folder aside, which the
/// next run removes).
#[test]
fn an_interrupted_modes_run_leaves_no_partial_file() {
    use std::process::{Command, Stdio};
    let m = model("two_beam_three_springs");
    let dir = scratch("interrupted");
    let full = dir.join("full");
    let args = |out: &std::path::Path| {
        vec![
            "modes".to_string(),
            m.clone(),
            "--modes".into(),
            "12".into(),
            "--points".into(),
            "20001".into(),
            "--out".into(),
            out.to_str().unwrap().to_string(),
        ]
    };
    let a = args(&full);
    let a: Vec<&str> = a.iter().map(String::as_str).collect();
    common::ok(&a);
    let visible = |p: &std::path::Path| -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(p)
            .map(|r| {
                r.map(|e| e.unwrap().file_name().to_string_lossy().to_string())
                    .filter(|n| !n.starts_with('.'))
                    .collect()
            })
            .unwrap_or_default();
        v.sort();
        v
    };
    let complete = visible(&full);
    assert_eq!(complete.len(), 14, "{complete:?}");
    let mut outcomes = (0, 0);
    for (k, (signal, delay_ms)) in [
        ("-TERM", 150u64),
        ("-INT", 300),
        ("-KILL", 450),
        ("-TERM", 600),
        ("-KILL", 800),
        ("-INT", 1000),
    ]
    .into_iter()
    .enumerate()
    {
        let out = dir.join(format!("run{k}"));
        let mut child = Command::new(env!("CARGO_BIN_EXE_mstmm"))
            .args(args(&out))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(delay_ms));
        let _ = Command::new("kill").args([signal, &child.id().to_string()]).status();
        let _ = child.wait();
        let names = visible(&out);
        if names.is_empty() {
            outcomes.0 += 1;
            continue;
        }
        assert_eq!(names, complete, "{signal} after {delay_ms} ms: a partial set {names:?}");
        for n in &names {
            let (a, b) = (
                std::fs::read(full.join(n)).unwrap(),
                std::fs::read(out.join(n)).unwrap(),
            );
            assert!(a == b, "{signal} after {delay_ms} ms: {n} differs from the full run's");
        }
        outcomes.1 += 1;
    }
    println!(
        "interrupted runs: {} left nothing, {} the whole set",
        outcomes.0, outcomes.1
    );
}

/// Searches past the solver's limit of 500 natural frequencies per part (issue 18, class 3:
/// `--modes 1000` once claimed that only 967 existed below 3.27e10 rad/s) exit 2 at once with
/// the limit as the reason.
#[test]
fn searches_past_the_root_limit_exit_2_with_the_reason() {
    let booster = model("triple_beam_booster");
    fails(
        &["solve", &booster, "--modes", "1000"],
        2,
        &["invalid option `modes`", "1000 asked", "limit of 500"],
    );
    let two = model("two_beam_three_springs");
    fails(
        &["solve", &two, "--omega-max", "1e9", "--json"],
        2,
        &["Weyl's estimate", "limit of 500", "omega_max"],
    );
}
