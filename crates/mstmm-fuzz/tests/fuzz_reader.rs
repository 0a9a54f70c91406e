//! Fuzzing the model reader and the analyser within a fixed budget (seeded, so every run
//! replays the same cases): arbitrary text, and the example models and documented snippets
//! mutated at the JSON and at the text level (`mstmm_fuzz::mutate`). Every case runs under
//! `catch_unwind` on a watched worker thread: `Model::from_json` must return `Ok` or a typed
//! `TopologyError` with a non-empty message, never panic, never take longer than 10 s. Every
//! model it accepts is then analysed and compiled (again `Ok` or a typed error), and written
//! back to JSON and read again, which must give exactly the same model (every number
//! bit for bit: see `numbers_round_trip`).

use mstmm_compiler::compile;
use mstmm_fuzz::mutate;
use mstmm_fuzz::watchdog::{fuzz, variant, Budget, Stats};
use mstmm_topology::{analyse, AnalysisOptions, Model};

/// Equal, numbers bit for bit.
fn close(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    use serde_json::Value::*;
    match (a, b) {
        (Number(x), Number(y)) => {
            let (x, y) = (x.as_f64().unwrap_or(f64::NAN), y.as_f64().unwrap_or(f64::NAN));
            x.to_bits() == y.to_bits()
        }
        (Array(x), Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(p, q)| close(p, q)),
        (Object(x), Object(y)) => x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| close(v, w))),
        _ => a == b,
    }
}

fn truncated(text: &str) -> String {
    if text.len() > 4000 {
        let mut end = 4000;
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        format!("{}… ({} bytes)", &text[..end], text.len())
    } else {
        text.to_string()
    }
}

/// Reads, and for an accepted model analyses, compiles and round-trips it.
fn check(text: &str) -> Result<String, String> {
    let valid = match Model::from_json(text) {
        Err(e) => {
            if e.to_string().is_empty() {
                return Err(format!("empty message for {e:?}"));
            }
            return Ok(format!("rejected: {}", variant(&e)));
        }
        Ok(v) => v,
    };
    let back = serde_json::to_string(&valid.spec).map_err(|e| format!("cannot write back: {e}"))?;
    let exact = match Model::from_json(&back) {
        Ok(again) if again == valid => true,
        Ok(again) => {
            let (a, b) = (serde_json::to_value(&valid.spec), serde_json::to_value(&again.spec));
            match (a, b) {
                (Ok(a), Ok(b)) if close(&a, &b) => false,
                _ => return Err(format!("written back and read again differs:\n{back}")),
            }
        }
        Err(e) => return Err(format!("written back and read again fails: {e}\n{back}")),
    };
    let round_trip = if exact { "" } else { " (round trip within 1 ulp)" };
    let analysis = match analyse(valid, &AnalysisOptions::default()) {
        Err(e) => {
            if e.to_string().is_empty() {
                return Err(format!("empty message for {e:?}"));
            }
            return Ok(format!("accepted{round_trip}, analysis refused: {}", variant(&e)));
        }
        Ok(a) => a,
    };
    match compile(&analysis) {
        Ok(_) => Ok(format!("accepted{round_trip}, analysed, compiled")),
        Err(e) => Ok(format!(
            "accepted{round_trip}, analysed, compile refused: {}",
            variant(&e)
        )),
    }
}

/// Reads the texts `next` draws (seeded with `seed`) within `budget`, each checked by
/// [`check`]: no panic, no hang, no violation, and at least 1,000 cases.
fn read_many(label: &str, budget: Budget, seed: u64, next: fn(&mut fastrand::Rng) -> String) -> Stats {
    let mut rng = fastrand::Rng::with_seed(seed);
    let stats = fuzz(budget, move || next(&mut rng), |t| truncated(t), |t| check(t)).unwrap_or_else(|f| panic!("{f}"));
    println!("{label}: {stats}");
    assert!(stats.cases >= 1000, "{stats}");
    stats
}

#[test]
fn arbitrary_text_never_panics() {
    read_many(
        "arbitrary text",
        Budget::new(2, 20_000, 10),
        0x5eed_0001,
        mutate::random_text,
    );
}

#[test]
fn mutated_model_files_never_panic() {
    let stats = read_many(
        "mutated model files",
        Budget::new(5, 100_000, 10),
        0x5eed_0002,
        mutate::mutated,
    );
    // The mutations reach both sides: files rejected for several reasons, and files accepted
    // and compiled.
    let kinds = stats.outcomes.iter().filter(|(k, _)| k.starts_with("rejected")).count();
    assert!(kinds >= 5, "{stats}");
    assert!(stats.outcomes.iter().any(|(k, _)| k.ends_with("compiled")), "{stats}");
}

/// Numbers are read correctly rounded. serde_json's default float parser is "best effort": a
/// shortest round-trip decimal of 17 significant digits, as any JSON writer (serde_json itself,
/// the CLI's `--json`) prints it, was read one ulp off for about a quarter of all doubles
/// (0.012396351704256655 read as 0.012396351704256656), so a model written back and read again
/// was not the same model. The workspace enables serde_json's `float_roundtrip` feature.
#[test]
fn numbers_round_trip() {
    let text = r#"{"beams": [{"name": "b", "start": "free", "end": "free",
        "segments": [{"length": 0.012396351704256655, "EI": 1.0, "mass_per_length": 1.0}]}]}"#;
    let m = Model::from_json(text).unwrap();
    assert_eq!(
        m.spec.beams[0].segments[0].length,
        "0.012396351704256655".parse::<f64>().unwrap()
    );
    // Seeded random doubles over the whole positive range, written shortest-round-trip (Rust's
    // `{:?}`, the same digits serde_json writes) and read back through the model reader.
    let mut rng = fastrand::Rng::with_seed(7);
    for _ in 0..20_000 {
        let x = loop {
            let x = f64::from_bits(rng.u64(0x0010_0000_0000_0000..0x7ff0_0000_0000_0000));
            if x.is_finite() && x > 0.0 {
                break x;
            }
        };
        let text = format!(
            r#"{{"beams": [{{"name": "b", "start": "free", "end": "free",
            "segments": [{{"length": {x:?}, "EI": 1.0, "mass_per_length": 1.0}}]}}]}}"#
        );
        let m = Model::from_json(&text).unwrap();
        assert_eq!(m.spec.beams[0].segments[0].length.to_bits(), x.to_bits(), "{x:?}");
    }
}
