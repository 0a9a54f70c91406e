//! `mstmm sweep`: every step equals an independent solve of its model bit for bit; the seed's
//! Fig. 8b comes out with its symmetric/antisymmetric branches and the FE reference values at
//! ξ₁ = 0.2; a crossing of two uncoupled beams keeps the branches on their analytic curves and
//! a weakly coupled pair veers; a run killed by SIGKILL and resumed, and shards merged, give
//! the bytes of one uninterrupted run; bad sweep files exit 2 naming the parameter and the
//! step, and write nothing ([`refusals`]).

#[path = "../common/mod.rs"]
mod common;
mod refusals;

use common::{fails, mstmm, ok, scratch, svg_texts};
use mstmm::solver::{Solver, Target};
use mstmm::topology::{AnalysisOptions, Model};
use serde_json::{json, Value};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn write(path: &Path, v: &Value) {
    std::fs::write(path, serde_json::to_string_pretty(v).unwrap()).unwrap();
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `(branch, mode, omega)` of every row of `sweep.csv`, per step.
fn csv_rows(dir: &Path, n_params: usize) -> Vec<Vec<(usize, usize, f64)>> {
    let text = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let mut out: Vec<Vec<(usize, usize, f64)>> = Vec::new();
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let step: usize = f[0].parse().unwrap();
        if out.len() <= step {
            out.resize(step + 1, Vec::new());
        }
        let b = 2 + n_params;
        out[step].push((
            f[b].parse().unwrap(),
            f[b + 1].parse().unwrap(),
            f[b + 2].parse().unwrap(),
        ));
    }
    out
}

/// The library's spectrum of a model JSON.
fn solve(model: &Value, target: Target) -> mstmm::solver::Spectrum {
    let m = Model::from_json(&model.to_string()).unwrap();
    Solver::new(m, &AnalysisOptions::default())
        .unwrap()
        .solve(target)
        .unwrap()
}

#[test]
fn each_step_equals_an_independent_solve_bit_for_bit() {
    let dir = scratch("sweep_bits");
    let booster = root().join("examples/models/triple_beam_booster.json");
    let sweep = dir.join("sweep.json");
    write(
        &sweep,
        &json!({"model": s(&booster), "modes": 6, "parameters": [
            {"pointer": "/beams/0/thrust", "values": [2.0e6, 2.55e6]},
            {"pointer": "/springs/0/stiffness", "values": {"from": 1e8, "to": 4e8, "steps": 2, "scale": "log"}}
        ]}),
    );
    let out = dir.join("out");
    ok(&["sweep", s(&sweep), "--out", s(&out), "--threads", "2"]);
    let rows = csv_rows(&out, 2);
    assert_eq!(rows.len(), 4);
    let base = read_json(&booster);
    // Product order: the first parameter varies slowest.
    let mut k = 0;
    for thrust in [2.0e6, 2.55e6] {
        for stiffness in [1e8, 4e8] {
            let mut m = base.clone();
            m["beams"][0]["thrust"] = json!(thrust);
            m["springs"][0]["stiffness"] = json!(stiffness);
            let lib = solve(&m, Target::Lowest(6));
            assert_eq!(rows[k].len(), lib.modes.len(), "step {k}");
            for (r, m) in rows[k].iter().zip(&lib.modes) {
                assert_eq!(r.1, m.index);
                assert_eq!(r.2.to_bits(), m.omega.to_bits(), "step {k}, mode {}", m.index);
            }
            let step = read_json(&out.join(format!("steps/{k:05}.json")));
            for (sm, m) in step["modes"].as_array().unwrap().iter().zip(&lib.modes) {
                assert_eq!(sm["omega"].as_f64().unwrap().to_bits(), m.omega.to_bits());
                assert_eq!(sm["multiplicity"].as_u64().unwrap() as usize, m.multiplicity);
            }
            k += 1;
        }
    }
    // The two rigid-body modes (a double root at ω = 0) are one branch pair from step to step.
    let doc = read_json(&out.join("sweep.json"));
    for st in doc["steps"].as_array().unwrap() {
        let b: Vec<u64> = st["modes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["branch"].as_u64().unwrap())
            .collect();
        assert!(b[..2].contains(&1) && b[..2].contains(&2), "{b:?}");
    }
    let svg = std::fs::read_to_string(out.join("sweep.svg")).unwrap();
    assert!(svg_texts(&svg, "figure-title")[0].starts_with("Sweep: "));
}

/// `Σ u_i·u_{n−1−i} / Σ u_i²` of a step file's shape (per beam, mirrored about mid-span).
fn mirror_symmetry(shape: &Value) -> f64 {
    let (mut c, mut q) = (0.0, 0.0);
    for b in shape.as_array().unwrap() {
        let v: Vec<f64> = b.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        let n = v.len();
        for i in 0..n {
            c += v[i] * v[n - 1 - i];
            q += v[i] * v[i];
        }
    }
    c / q
}

#[test]
fn fig8b_branches_keep_their_symmetry_class_and_match_the_fe_reference() {
    // The first eight ω̄ at ξ₁ = 0.2 from the independent Hermite-cubic FE model
    // (crates/mstmm-fem/tests/seed_section3.rs).
    const FE: [f64; 8] = [
        2.849384, 3.601030, 4.748817, 5.380846, 6.755855, 7.933210, 9.675992, 11.103553,
    ];
    let (ei, mass) = (166.67_f64, 0.78_f64);
    let bar = |w: f64| (mass * w * w / ei).powf(0.25);
    let out = scratch("sweep_fig8b");
    let r = ok(&["sweep", "examples/models/two_beam_fig8b.sweep.json", "--out", s(&out)]);
    assert!(r.contains("26 steps"), "{r}");
    let doc = read_json(&out.join("sweep.json"));
    let steps = doc["steps"].as_array().unwrap();
    assert_eq!(steps.len(), 26);
    assert_eq!(steps[10]["values"]["/springs/0/a/x"], json!(0.2));
    let omegas: Vec<f64> = steps[10]["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["omega"].as_f64().unwrap())
        .collect();
    for (w, fe) in omegas.iter().zip(FE) {
        assert!((bar(*w) - fe).abs() < 2e-6, "ω̄ = {} against FE {fe}", bar(*w));
    }
    // The class of every branch: one sign of the mirror symmetry over all its steps.
    let mut class: std::collections::BTreeMap<u64, f64> = Default::default();
    for st in steps {
        let k = st["step"].as_u64().unwrap();
        let file = read_json(&out.join(format!("steps/{k:05}.json")));
        for (m, sm) in st["modes"]
            .as_array()
            .unwrap()
            .iter()
            .zip(file["modes"].as_array().unwrap())
        {
            let sym = mirror_symmetry(&sm["shape"]);
            assert!(sym.abs() > 0.99, "step {k}, mode {}: symmetry {sym}", m["mode"]);
            let b = m["branch"].as_u64().unwrap();
            let c = *class.entry(b).or_insert(sym.signum());
            assert_eq!(c, sym.signum(), "branch {b} changes class at step {k}");
        }
    }
    // The classes at ξ₁ = 0.2 are those of the library's own shapes of that model
    // (mstmm::shapes::symmetry, an independent classification on the solver's samples).
    let m = read_json(&root().join("examples/models/two_beam_three_springs.json"));
    let mut solver = Solver::new(Model::from_json(&m.to_string()).unwrap(), &AnalysisOptions::default()).unwrap();
    let spectrum = solver.solve(Target::Lowest(8)).unwrap();
    for (m, st) in spectrum.modes.iter().zip(steps[10]["modes"].as_array().unwrap()) {
        let sym = mstmm::shapes::symmetry(&solver.mode_shape(m, 201).unwrap());
        assert_eq!(class[&st["branch"].as_u64().unwrap()], sym.signum(), "mode {}", m.index);
    }
    // Modes of one class do not cross (a crossing needs decoupled shapes): every crossing is
    // between a symmetric and an antisymmetric branch, and there are some.
    let events = doc["events"].as_array().unwrap();
    let crossings: Vec<&Value> = events.iter().filter(|e| e["kind"] == "crossing").collect();
    let branches = |e: &Value| -> Vec<u64> {
        let b = e["branches"].as_array().unwrap();
        b.iter().map(|x| x.as_u64().unwrap()).collect()
    };
    assert!(!crossings.is_empty());
    for e in crossings {
        let b = branches(e);
        assert_ne!(class[&b[0]], class[&b[1]], "crossing {e}");
    }
    for e in events.iter().filter(|e| e["kind"] == "veering") {
        let b = branches(e);
        assert_eq!(class[&b[0]], class[&b[1]], "veering {e}");
    }
}

/// Two pinned–pinned beams (`L = m̄ = 1`), `a` with `EI = 1`, `b` with `EI` swept, joined by
/// a spring `k` at `x = 0.3` on both (none for `k = 0`).
fn pair(k: f64) -> Value {
    let beam = |name: &str| {
        json!({"name": name, "start": "pinned", "end": "pinned",
            "segments": [{"length": 1.0, "EI": 1.0, "mass_per_length": 1.0}]})
    };
    let springs = if k > 0.0 {
        json!([{"name": "k", "stiffness": k, "a": {"beam": "a", "x": 0.3}, "b": {"beam": "b", "x": 0.3}}])
    } else {
        json!([])
    };
    json!({"name": "two pinned beams", "beams": [beam("a"), beam("b")], "springs": springs})
}

#[test]
fn a_crossing_of_two_uncoupled_beams_keeps_the_branches_on_their_analytic_curves() {
    let dir = scratch("sweep_crossing");
    let sweep = dir.join("sweep.json");
    let ei: Vec<f64> = (0..15).map(|i| 0.3 * (12.0_f64 / 0.3).powf(i as f64 / 14.0)).collect();
    write(
        &sweep,
        &json!({"model": pair(0.0), "omega_max": 5.0 * PI * PI, "points": 41,
            "parameters": [{"pointer": "/beams/1/segments/0/EI", "values": ei}]}),
    );
    let out = dir.join("out");
    ok(&["sweep", s(&sweep), "--out", s(&out)]);
    let rows = csv_rows(&out, 1);
    // ω_n = (nπ)²·√EI of a pinned–pinned beam: each branch follows one (beam, n) throughout.
    let mut curve: std::collections::BTreeMap<usize, (usize, u32)> = Default::default();
    for (k, row) in rows.iter().enumerate() {
        for &(branch, _, w) in row {
            let fit = (0..2)
                .flat_map(|b| (1..=3).map(move |n| (b, n)))
                .find(|&(b, n)| {
                    let e = if b == 0 { 1.0 } else { ei[k] };
                    ((n as f64 * PI).powi(2) * e.sqrt() - w).abs() < 1e-8 * w
                })
                .unwrap_or_else(|| panic!("step {k}: ω = {w} on no analytic curve"));
            let c = *curve.entry(branch).or_insert(fit);
            assert_eq!(c, fit, "branch {branch} leaves its curve at step {k}");
        }
    }
    let branch_of = |c: (usize, u32)| curve.iter().find(|(_, v)| **v == c).map(|(b, _)| *b as u64).unwrap();
    let doc = read_json(&out.join("sweep.json"));
    let events = doc["events"].as_array().unwrap();
    assert!(events.iter().all(|e| e["kind"] == "crossing"), "{events:?}");
    // b₁ crosses a₁ where EI = 1, between steps 4 and 5 (EI = 0.86, 1.12), and b₂ crosses a₂
    // there too; b₁ also crosses nothing else below 5π².
    for (x, y) in [((0, 1), (1, 1)), ((0, 2), (1, 2))] {
        let mut want = [branch_of(x), branch_of(y)];
        want.sort();
        let e = events
            .iter()
            .find(|e| e["branches"] == json!(want))
            .unwrap_or_else(|| panic!("no crossing of {x:?} and {y:?}: {events:?}"));
        assert_eq!(e["steps"], json!([4, 5]));
    }
}

#[test]
fn a_weakly_coupled_pair_veers() {
    let dir = scratch("sweep_veering");
    let sweep = dir.join("sweep.json");
    let ei: Vec<f64> = (0..31).map(|i| (85 + i) as f64 / 100.0).collect();
    write(
        &sweep,
        &json!({"model": pair(1.0), "modes": 2, "points": 41,
            "parameters": [{"pointer": "/beams/1/segments/0/EI", "values": ei}]}),
    );
    let out = dir.join("out");
    ok(&["sweep", s(&sweep), "--out", s(&out)]);
    let doc = read_json(&out.join("sweep.json"));
    let events = doc["events"].as_array().unwrap();
    assert_eq!(events.len(), 1, "{events:?}");
    let e = &events[0];
    assert_eq!(e["kind"], "veering");
    assert_eq!(e["branches"], json!([1, 2]));
    // The smallest gap is at EI = 1 (step 15), where the lower mode is both beams in phase:
    // the spring is not stretched, ω = π² exactly.
    assert_eq!(e["step"], 15);
    let lower = doc["steps"][15]["modes"][0]["omega"].as_f64().unwrap();
    assert!((lower - PI * PI).abs() < 1e-9 * lower, "{lower}");
    // The branches stay in frequency order (no crossing) and their shapes turn: mac_prev
    // dips near the veering.
    let rows = csv_rows(&out, 1);
    assert!(rows.iter().all(|r| r[0].0 == 1 && r[1].0 == 2));
    let min_mac = doc["steps"].as_array().unwrap()[1..]
        .iter()
        .map(|s| s["modes"][0]["mac_prev"].as_f64().unwrap())
        .fold(1.0, f64::min);
    assert!(min_mac < 0.99, "{min_mac}");
}

/// A sweep of 60 steps of the two-beam model (spring positions × stiffness).
fn long_sweep(dir: &Path) -> PathBuf {
    let sweep = dir.join("long.json");
    let model = root().join("examples/models/two_beam_three_springs.json");
    write(
        &sweep,
        &json!({"model": s(&model), "modes": 6, "points": 51, "parameters": [
            {"pointer": "/springs/0/a/x", "values": {"from": 0.05, "to": 0.4, "steps": 12}},
            {"pointer": "/springs/1/stiffness", "values": {"from": 5000, "to": 30000, "steps": 5}}
        ]}),
    );
    sweep
}

fn outputs(dir: &Path) -> Vec<Vec<u8>> {
    ["sweep.csv", "sweep.json", "sweep.svg"]
        .iter()
        .map(|f| std::fs::read(dir.join(f)).unwrap_or_else(|e| panic!("{}/{f}: {e}", dir.display())))
        .collect()
}

fn step_files(dir: &Path) -> usize {
    std::fs::read_dir(dir.join("steps")).map_or(0, |d| {
        d.flatten()
            .filter(|e| {
                e.file_name().to_string_lossy().ends_with(".json") && !e.file_name().to_string_lossy().starts_with('.')
            })
            .count()
    })
}

#[test]
fn a_killed_run_resumed_and_merged_shards_give_the_bytes_of_one_run() {
    let dir = scratch("sweep_resume");
    let sweep = long_sweep(&dir);
    let whole = dir.join("whole");
    ok(&["sweep", s(&sweep), "--out", s(&whole), "--threads", "2"]);
    assert_eq!(step_files(&whole), 60);

    // SIGKILL once a few steps are stored.
    let killed = dir.join("killed");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_mstmm"))
        .args(["sweep", s(&sweep), "--out", s(&killed), "--threads", "1"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while step_files(&killed) < 3 {
        assert!(start.elapsed().as_secs() < 120, "no step file after 120 s");
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let done = step_files(&killed);
    assert!((3..60).contains(&done), "{done} step files when killed");
    assert!(!killed.join("sweep.csv").exists());
    let r = ok(&["sweep", s(&sweep), "--out", s(&killed), "--resume", "--threads", "2"]);
    assert!(
        r.contains(&format!("solved {} step(s), {done} already done", 60 - done)),
        "{r}"
    );
    assert_eq!(
        outputs(&killed),
        outputs(&whole),
        "resumed run differs from the whole run"
    );
    // A resume of a complete run solves nothing and rewrites the same bytes.
    let r = ok(&["sweep", s(&sweep), "--out", s(&killed), "--resume"]);
    assert!(r.contains("solved 0 step(s), 60 already done"), "{r}");
    assert_eq!(outputs(&killed), outputs(&whole));

    // Three shards, merged.
    let shards: Vec<PathBuf> = (0..3).map(|i| dir.join(format!("shard{i}"))).collect();
    for (i, d) in shards.iter().enumerate() {
        let r = ok(&[
            "sweep",
            s(&sweep),
            "--out",
            s(d),
            "--shard",
            &format!("{i}/3"),
            "--threads",
            "1",
        ]);
        assert!(r.contains("solved 20 step(s)"), "{r}");
        assert!(!d.join("sweep.csv").exists());
    }
    let merged = dir.join("merged");
    // Two of three shards leave steps out.
    fails(
        &["sweep", "merge", "--out", s(&merged), s(&shards[0]), s(&shards[1])],
        2,
        &["20 step(s) without a file: 2, 5, 8"],
    );
    let mut args = vec!["sweep", "merge", "--out", s(&merged)];
    args.extend(shards.iter().map(|d| s(d)));
    let r = ok(&args);
    assert!(r.contains("60 steps"), "{r}");
    assert_eq!(
        outputs(&merged),
        outputs(&whole),
        "merged shards differ from the whole run"
    );

    // Another sweep's folder: refused by --resume and by merge, and left as it was.
    let other = dir.join("other.json");
    let mut v = read_json(&sweep);
    v["modes"] = json!(5);
    write(&other, &v);
    fails(
        &["sweep", s(&other), "--out", s(&whole), "--resume"],
        2,
        &["plan.json", "another sweep"],
    );
    assert_eq!(outputs(&whole), outputs(&merged));
    let odd = dir.join("odd");
    ok(&["sweep", s(&other), "--out", s(&odd), "--shard", "0/30"]);
    fails(
        &["sweep", "merge", "--out", s(&dir.join("m2")), s(&shards[0]), s(&odd)],
        2,
        &["another sweep"],
    );
    fails(
        &["sweep", "merge", "--out", s(&dir.join("m3")), s(&dir.join("nothing"))],
        2,
        &["no plan.json"],
    );
}

#[test]
fn flight_table_example_runs_with_labels() {
    let out = scratch("sweep_flight");
    ok(&["sweep", "examples/models/booster_flight.sweep.json", "--out", s(&out)]);
    let doc = read_json(&out.join("sweep.json"));
    let labels: Vec<&str> = doc["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels.first(), Some(&"ignition"));
    assert!(labels.contains(&"booster burnout"));
    let svg = std::fs::read_to_string(out.join("sweep.svg")).unwrap();
    let shown = svg_texts(&svg, "root-label");
    assert!(shown.iter().any(|t| t == "booster burnout"), "{shown:?}");
    // Burning propellant raises the first flexible frequency (the vehicle gets lighter).
    let first_flexible = |k: usize| {
        doc["steps"][k]["modes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["omega"].as_f64().unwrap())
            .find(|&w| w > 1.0)
            .unwrap()
    };
    assert!(first_flexible(labels.len() - 1) > first_flexible(0));
}
