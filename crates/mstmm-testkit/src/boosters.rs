//! Cores with `N` strap-on boosters, built as JSON from the seed's booster
//! (examples/models/triple_beam_booster.json) so that every model goes through the real reader.

use serde_json::{json, Map, Value};

/// The seed's core with two boosters, as the file reads.
pub const SEED_BOOSTER: &str = crate::models::BOOSTER_JSON;

/// The parts of the seed's file that the generated models copy.
struct Seed {
    /// Top-level fields other than the beams, springs, name and analysis section (for example
    /// an `"axial_model"`), copied through unchanged.
    extra: Map<String, Value>,
    core: Value,
    booster: Value,
    /// `(core x, booster x, stiffness)` of the springs of the file's first booster.
    springs: Vec<(Value, Value, Value)>,
}

fn seed() -> Seed {
    let v: Value = serde_json::from_str(SEED_BOOSTER).expect("the seed's booster file is JSON");
    let top = v.as_object().expect("a JSON object");
    let beams = v["beams"].as_array().expect("beams");
    let core = beams[0].clone();
    let booster = beams[1].clone();
    assert_eq!(core["name"], "core");
    assert_eq!(booster["name"], "booster_a");
    let springs: Vec<(Value, Value, Value)> = v["springs"]
        .as_array()
        .expect("springs")
        .iter()
        .filter(|s| s["b"]["beam"] == "booster_a")
        .map(|s| {
            assert_eq!(s["a"]["beam"], "core", "a booster spring goes to the core");
            (s["a"]["x"].clone(), s["b"]["x"].clone(), s["stiffness"].clone())
        })
        .collect();
    // The layout: two springs of 2e8 N/m at booster x = 3 and 21 m.
    assert_eq!(springs.len(), 2);
    for (s, x) in springs.iter().zip([3.0, 21.0]) {
        assert_eq!(s.1.as_f64(), Some(x), "booster station");
        assert_eq!(s.2.as_f64(), Some(2.0e8), "spring stiffness");
    }
    for unsupported in ["masses", "rotational_springs"] {
        assert!(
            top.get(unsupported).is_none(),
            "the booster file now has `{unsupported}`: teach mstmm_testkit::boosters where they go"
        );
    }
    // `analysis` names the file's springs and cuts; it does not fit another layout.
    let extra = top
        .iter()
        .filter(|(k, _)| !matches!(k.as_str(), "name" | "beams" | "springs" | "analysis"))
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    Seed {
        extra,
        core,
        booster,
        springs,
    }
}

/// `beam` without its `thrust` field when `thrust` is false.
fn with_or_without_thrust(mut beam: Value, thrust: bool) -> Value {
    if !thrust {
        beam.as_object_mut().expect("a beam object").remove("thrust");
    }
    beam
}

/// A core with `n` copies of the seed's booster, booster `i` (0-based) named `booster_i` with
/// every segment's `mass_per_length` multiplied by `1 + i·eps`, each on two springs of the
/// file's stiffness (2e8 N/m) from its stations x = 3 and 21 m to the core at the file's core
/// stations. With `thrust` every beam keeps the file's thrust; without, no beam has a `thrust`
/// field. Top-level fields of the file other than `name`, `beams`, `springs` and `analysis`
/// are copied through.
pub fn core_with_boosters(n: usize, thrust: bool, eps: f64) -> String {
    let s = seed();
    let mut beams = vec![with_or_without_thrust(s.core.clone(), thrust)];
    let mut springs = Vec::new();
    for i in 0..n {
        let name = format!("booster_{i}");
        let mut b = with_or_without_thrust(s.booster.clone(), thrust);
        b["name"] = json!(name);
        let factor = 1.0 + i as f64 * eps;
        for seg in b["segments"].as_array_mut().expect("segments") {
            let m = seg["mass_per_length"].as_f64().expect("mass_per_length");
            seg["mass_per_length"] = json!(m * factor);
        }
        beams.push(b);
        for (k, (core_x, booster_x, stiffness)) in s.springs.iter().enumerate() {
            springs.push(json!({
                "name": format!("core_x{}_{i}", k + 1),
                "stiffness": stiffness,
                "a": {"beam": "core", "x": core_x},
                "b": {"beam": name, "x": booster_x},
            }));
        }
    }
    let mut top = s.extra;
    top.insert(
        "name".into(),
        json!(format!(
            "core with {n} boosters, {} thrust, masses x (1 + i*{eps:e})",
            if thrust { "with" } else { "no" }
        )),
    );
    top.insert("beams".into(), Value::Array(beams));
    top.insert("springs".into(), Value::Array(springs));
    Value::Object(top).to_string()
}

/// One booster of the file (the first, unscaled) on its two springs, now to ground: the model
/// whose natural frequencies are the booster-only modes of [`core_with_boosters`] with
/// `eps = 0` (the core at rest, the boosters' motions summing to zero at every station).
/// Eq. 6 gives each beam's axial force from its own thrust and masses, so with `thrust` the
/// single booster carries the same axial forces.
pub fn booster_on_ground_springs(thrust: bool) -> String {
    let s = seed();
    let b = with_or_without_thrust(s.booster.clone(), thrust);
    let springs: Vec<Value> = s
        .springs
        .iter()
        .map(|(_, x, k)| json!({"stiffness": k, "a": {"beam": "booster_a", "x": x}}))
        .collect();
    let mut top = s.extra;
    top.insert("name".into(), json!("one booster on two ground springs"));
    top.insert("beams".into(), json!([b]));
    top.insert("springs".into(), Value::Array(springs));
    Value::Object(top).to_string()
}
