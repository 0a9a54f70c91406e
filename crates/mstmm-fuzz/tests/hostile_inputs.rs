//! Fuzzing with hostile values (issue 18): seeded structurally valid models
//! (`mstmm_fuzz::generate`) in which numbers are replaced by absurd magnitudes (±1e300, 1e308,
//! 1e-300, the smallest subnormal, ±1e15, ±0) and names by strings no output can hold (control
//! characters, empty). Every case runs on the watched worker thread: no panic, no case longer
//! than the guard, and either a typed error whose message names what is wrong (a bad name is
//! refused as a name) or a spectrum with finite frequencies and every part's count equal to the
//! roots found.

use mstmm_fuzz::generate::structurally_valid;
use mstmm_fuzz::watchdog::{fuzz, Budget};
use mstmm_solver::{SearchOptions, Solver, Target};
use mstmm_topology::{AnalysisOptions, Model};
use serde_json::Value;

const HUGE: [f64; 10] = [1e300, -1e300, 1e308, 1e-300, 5e-324, 1e15, -1e15, 0.0, -0.0, -1e-300];
const BAD_NAMES: [&str; 5] = ["", "a\u{1}b", "\u{0}", "line\nbreak", "tab\t"];

struct Case {
    seed: u64,
    json: String,
    bad_name: bool,
}

/// Every path to a number in `v`, and every path to a `"name"` string.
fn paths(v: &Value, at: &mut Vec<String>, numbers: &mut Vec<Vec<String>>, names: &mut Vec<Vec<String>>) {
    match v {
        Value::Number(_) => numbers.push(at.clone()),
        Value::String(_) if at.last().is_some_and(|k| k == "name") && at.len() > 1 => names.push(at.clone()),
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                at.push(i.to_string());
                paths(x, at, numbers, names);
                at.pop();
            }
        }
        Value::Object(o) => {
            for (k, x) in o {
                at.push(k.clone());
                paths(x, at, numbers, names);
                at.pop();
            }
        }
        _ => {}
    }
}

fn at<'a>(v: &'a mut Value, path: &[String]) -> &'a mut Value {
    path.iter().fold(v, |v, k| match v {
        Value::Array(a) => &mut a[k.parse::<usize>().expect("index")],
        other => &mut other[k.as_str()],
    })
}

fn next(rng: &mut fastrand::Rng) -> Case {
    let seed = rng.u64(..);
    let mut r = fastrand::Rng::with_seed(seed);
    let model = structurally_valid(&mut r);
    let mut v = serde_json::to_value(&model).expect("a model serialises");
    let (mut numbers, mut names) = (Vec::new(), Vec::new());
    paths(&v, &mut Vec::new(), &mut numbers, &mut names);
    let bad_name = !names.is_empty() && r.usize(0..3) == 0;
    if bad_name {
        let p = &names[r.usize(0..names.len())];
        *at(&mut v, p) = Value::from(BAD_NAMES[r.usize(0..BAD_NAMES.len())]);
    } else {
        for _ in 0..r.usize(1..=2) {
            let p = &numbers[r.usize(0..numbers.len())];
            let x = HUGE[r.usize(0..HUGE.len())];
            // (serde_json writes ±0 and subnormals as numbers; it refuses nothing finite.)
            *at(&mut v, p) = serde_json::json!(x);
        }
    }
    Case {
        seed,
        json: v.to_string(),
        bad_name,
    }
}

fn check(c: &Case) -> Result<String, String> {
    let model = match Model::from_json(&c.json) {
        Ok(m) => m,
        Err(e) => {
            let text = e.to_string();
            if text.is_empty() {
                return Err(format!("empty message for {e:?}"));
            }
            if c.bad_name && !text.contains("name") {
                return Err(format!("a bad name refused without naming it: {text}"));
            }
            return Ok("refused at validation".into());
        }
    };
    if c.bad_name {
        return Err("a name with a control character, or an empty name, was accepted".into());
    }
    let mut solver = match Solver::new(model, &AnalysisOptions::default()) {
        Ok(s) => s,
        Err(e) if e.to_string().is_empty() => return Err(format!("empty message for {e:?}")),
        Err(_) => return Ok("refused at analysis".into()),
    };
    match solver.solve_with(Target::Lowest(4), &SearchOptions { omega_limit: None }) {
        Ok(sp) => {
            for m in &sp.modes {
                if !(m.omega.is_finite() && m.omega_sq_re.is_finite() && m.omega_sq_im.is_finite()) {
                    return Err(format!("mode {}: non-finite ω or ω²", m.index));
                }
            }
            for ch in &sp.checks {
                if ch.counted < 0 || ch.counted as usize != ch.found {
                    return Err(format!("check {ch:?}"));
                }
            }
            Ok("solved".into())
        }
        Err(e) if e.to_string().is_empty() => Err(format!("empty message for {e:?}")),
        Err(_) => Ok("refused by the solver".into()),
    }
}

#[test]
fn hostile_values_get_an_answer_or_a_clear_error() {
    let mut rng = fastrand::Rng::with_seed(0x5eed_0018);
    let stats = fuzz(
        // 60 s a case: a guard against hangs (absurd magnitudes once ran for minutes).
        Budget::new(240, 200, 60),
        move || next(&mut rng),
        |c: &Case| format!("seed {}: {}", c.seed, c.json),
        check,
    )
    .unwrap_or_else(|f| panic!("{f}"));
    println!("hostile values: {stats}");
    assert_eq!(stats.cases, 200, "{stats}");
}
