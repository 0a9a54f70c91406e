//! Every error that reading a model can produce names the offending item: malformed JSON
//! (line and column), unknown fields, no beams, duplicate names, unknown beams, attachments
//! outside a beam (and the tolerance that is accepted), empty segments, non-physical numbers
//! (naming beam and segment, or the spring, mass or rotational spring), thrust together with an
//! axial force, a spring from a point to itself, the seed numbering on a non-booster model, and
//! stations ([`stations`]), rigid bodies and springs at their points ([`rigid_bodies`]), and the
//! Timoshenko fields (non-physical values, shear buckling).

#[path = "../common/mod.rs"]
mod common;
mod rigid_bodies;
mod stations;

use mstmm_elements::ElementError;
use mstmm_topology::{seed_booster_options, Model, TopologyError};
use serde_json::{json, Value};

/// A valid two-beam model to break in one place.
fn base() -> Value {
    json!({
        "name": "base",
        "beams": [
            {"name": "upper", "start": "free", "end": "free",
             "segments": [{"length": 1.0, "EI": 100.0, "mass_per_length": 1.0},
                          {"length": 1.0, "EI": 100.0, "mass_per_length": 1.0}]},
            {"name": "lower", "start": "pinned", "end": "pinned",
             "segments": [{"length": 2.0, "EI": 100.0, "mass_per_length": 1.0}]}
        ],
        "springs": [
            {"name": "k1", "stiffness": 10.0, "a": {"beam": "upper", "x": 0.5}, "b": {"beam": "lower", "x": 0.5}},
            {"name": "g1", "stiffness": 10.0, "a": {"beam": "lower", "x": 1.5}}
        ],
        "masses": [{"name": "m1", "beam": "upper", "x": 2.0, "mass": 1.0}],
        "rotational_springs": [{"name": "r1", "beam": "lower", "x": 0.0, "stiffness": 5.0}]
    })
}

#[track_caller]
fn read(v: &Value) -> Result<mstmm_topology::ValidModel, TopologyError> {
    Model::from_json(&v.to_string())
}

#[track_caller]
fn err(v: &Value) -> TopologyError {
    match read(v) {
        Ok(_) => panic!("model accepted: {v}"),
        Err(e) => e,
    }
}

#[track_caller]
fn element_error(v: &Value) -> (String, ElementError) {
    match err(v) {
        TopologyError::Element { item, source } => (item, source),
        e => panic!("expected an element error, got {e:?}"),
    }
}

/// The item, parameter and value of the non-positive or negative number reading `v` refuses.
#[track_caller]
fn bad_number(v: &Value) -> (String, &'static str, f64) {
    match element_error(v) {
        (
            item,
            ElementError::NonPositive { parameter, value, .. } | ElementError::Negative { parameter, value, .. },
        ) => (item, parameter, value),
        (item, e) => panic!("{item}: {e:?}"),
    }
}

/// `v` with the values at the JSON pointers set (a missing last key is added).
#[track_caller]
fn changed(mut v: Value, edits: &[(&str, Value)]) -> Value {
    for (at, value) in edits {
        let (parent, key) = at.rsplit_once('/').unwrap();
        match v.pointer_mut(parent) {
            Some(Value::Object(o)) => o.insert(key.into(), value.clone()),
            Some(Value::Array(a)) => Some(std::mem::replace(&mut a[key.parse::<usize>().unwrap()], value.clone())),
            _ => panic!("no {parent} in the model"),
        };
    }
    v
}

/// Errors compared whole, with their messages: a duplicate name (also between beams, and
/// between stations, which share the one namespace of the model's items), an unknown beam, a
/// beam without segments, thrust with an axial force, a spring from a point to itself (also
/// within the tolerance) and a bad axial model.
#[test]
fn refusals_are_the_exact_error_and_message() {
    use TopologyError::*;
    let no_attachments = [
        ("/springs", json!([])),
        ("/masses", json!([])),
        ("/rotational_springs", json!([])),
    ];
    let beam_named_upper = [&no_attachments[..], &[("/beams/1/name", json!("upper"))]].concat();
    #[rustfmt::skip]
    let cases = [
        (changed(base(), &beam_named_upper),
         DuplicateName { name: "upper".into(), first: "beam", second: "beam" },
         "duplicate name `upper`: used by a beam and a beam"),
        (changed(base(), &[("/springs/0/name", json!("lower"))]),
         DuplicateName { name: "lower".into(), first: "beam", second: "spring" },
         "duplicate name `lower`: used by a beam and a spring"),
        (changed(stations::with_stations(), &[("/stations/1/name", json!("gimbal"))]),
         DuplicateName { name: "gimbal".into(), first: "station", second: "station" },
         "duplicate name `gimbal`: used by a station and a station"),
        (changed(stations::with_stations(), &[("/stations/0/name", json!("k1"))]),
         DuplicateName { name: "k1".into(), first: "spring", second: "station" },
         "duplicate name `k1`: used by a spring and a station"),
        (changed(base(), &[("/springs/0/b/beam", json!("middle"))]),
         UnknownBeam { item: "spring `k1`".into(), beam: "middle".into() },
         "spring `k1`: unknown beam `middle`"),
        (changed(stations::with_stations(), &[("/stations/1/beam", json!("nowhere"))]),
         UnknownBeam { item: "station `imu`".into(), beam: "nowhere".into() },
         "station `imu`: unknown beam `nowhere`"),
        (changed(base(), &[("/beams/1/segments", json!([]))]),
         EmptySegments { beam: "lower".into() },
         "beam `lower` has no segments"),
        (changed(base(), &[("/beams/0/thrust", json!(1.0e3)), ("/beams/0/segments/1/axial_force", json!(-5.0))]),
         ThrustAndAxialForce { beam: "upper".into(), segment: 2 },
         "beam `upper`: `thrust` and `axial_force` (segment 2) are both given"),
        (changed(base(), &[("/springs/0/b", json!({"beam": "upper", "x": 0.5}))]),
         SpringToSamePoint { spring: "k1".into() },
         "spring `k1` connects a point to itself"),
        (changed(base(), &[("/springs/0/b", json!({"beam": "upper", "x": 0.5 + 1e-10}))]),
         SpringToSamePoint { spring: "k1".into() },
         "spring `k1` connects a point to itself"),
        (changed(base(), &[("/beams/1/axial_model", json!("follower"))]),
         InvalidAxialModel { item: "beam `lower`".into(), value: "follower".into() },
         "beam `lower`: `axial_model` must be `inertial`, `seed` or `dead`, got `follower`"),
    ];
    for (v, expected, message) in cases {
        let e = err(&v);
        assert_eq!(e, expected, "{v}");
        assert_eq!(e.to_string(), message);
    }
}

#[test]
fn the_base_model_is_valid() {
    let m = read(&base()).unwrap();
    assert_eq!((m.beams.len(), m.springs.len(), m.points.len()), (2, 1, 3));
}

#[test]
fn malformed_json_gives_line_and_column() {
    let text = "{\n  \"beams\": [\n    {\"name\": \"b\" \"start\": \"free\"}\n  ]\n}";
    let e = Model::from_json(text).unwrap_err();
    let TopologyError::Json { line, column, message } = &e else {
        panic!("{e:?}")
    };
    // The missing comma is found at the second key, line 3, column 18.
    assert_eq!((*line, *column), (3, 18), "{message}");
    assert!(e.to_string().starts_with("model file, line 3, column 18:"), "{e}");
    // Truncated input: the error is at the end.
    let e = Model::from_json("{\"beams\": [").unwrap_err();
    assert!(
        matches!(
            e,
            TopologyError::Json {
                line: 1,
                column: 11,
                ..
            }
        ),
        "{e:?}"
    );
    // A wrong type names the expectation.
    let e = Model::from_json(r#"{"beams": [{"name": 3}]}"#).unwrap_err();
    assert!(
        matches!(&e, TopologyError::Json { message, .. } if message.contains("expected a string")),
        "{e:?}"
    );
}

#[test]
fn unknown_fields_are_named() {
    let text = r#"{"beams": [{"name": "b", "start": "free", "end": "free",
        "segments": [{"length": 1, "EIx": 1, "mass_per_length": 1}]}]}"#;
    let e = Model::from_json(text).unwrap_err();
    let TopologyError::Json { line, message, .. } = &e else {
        panic!("{e:?}")
    };
    assert!(message.contains("unknown field `EIx`"), "{message}");
    assert_eq!(*line, 2);
    let mut v = base();
    v["springs"][0]["stifness"] = json!(10.0);
    let e = err(&v);
    assert!(
        matches!(&e, TopologyError::Json { message, .. } if message.contains("`stifness`")),
        "{e:?}"
    );
    let mut v = base();
    v["version"] = json!(2);
    let e = err(&v);
    assert!(
        matches!(&e, TopologyError::Json { message, .. } if message.contains("`version`")),
        "{e:?}"
    );
    // A misspelt end condition names the value and the variants.
    let mut v = base();
    v["beams"][0]["end"] = json!("fixed");
    let e = err(&v);
    assert!(
        matches!(&e, TopologyError::Json { message, .. } if message.contains("`fixed`") && message.contains("clamped")),
        "{e:?}"
    );
}

#[test]
fn missing_or_empty_beams() {
    let e = Model::from_json(r#"{"name": "nothing"}"#).unwrap_err();
    assert!(
        matches!(&e, TopologyError::Json { message, .. } if message.contains("missing field `beams`")),
        "{e:?}"
    );
    let e = Model::from_json(r#"{"beams": []}"#).unwrap_err();
    assert_eq!(e, TopologyError::NoBeams);
}

#[test]
fn duplicate_names() {
    // Two beams, a beam and a spring: in `refusals_are_the_exact_error_and_message`.
    // A default name (`spring<N>`, 1-based) also counts.
    let mut v = base();
    v["springs"][0]["name"] = json!("spring2");
    v["springs"][1].as_object_mut().unwrap().remove("name");
    assert!(matches!(err(&v), TopologyError::DuplicateName { name, .. } if name == "spring2"));
    let mut v = base();
    v["masses"][0]["name"] = json!("k1");
    assert!(matches!(err(&v), TopologyError::DuplicateName { name, first: "spring", second: "mass" } if name == "k1"));
}

#[test]
fn unknown_beam() {
    // A spring's: in `refusals_are_the_exact_error_and_message`.
    let mut v = base();
    v["masses"][0]["beam"] = json!("nowhere");
    assert!(matches!(err(&v), TopologyError::UnknownBeam { item, beam } if item == "mass `m1`" && beam == "nowhere"));
    let mut v = base();
    v["rotational_springs"][0]["beam"] = json!("nowhere");
    assert!(matches!(err(&v), TopologyError::UnknownBeam { item, .. } if item == "rotational spring `r1`"));
}

#[test]
fn attachment_outside_the_beam() {
    // `upper` is 2 m long; the tolerance is 1e-9 relative.
    let mut v = base();
    v["springs"][0]["a"]["x"] = json!(2.0 * (1.0 + 1e-8));
    let e = err(&v);
    let TopologyError::OutsideBeam { item, beam, x, length } = &e else {
        panic!("{e:?}")
    };
    assert_eq!((item.as_str(), beam.as_str(), *length), ("spring `k1`", "upper", 2.0));
    assert!(*x > 2.0);
    assert!(
        e.to_string().contains("spring `k1`") && e.to_string().contains("`upper`"),
        "{e}"
    );
    let mut v = base();
    v["springs"][1]["a"]["x"] = json!(-0.01);
    assert!(
        matches!(err(&v), TopologyError::OutsideBeam { item, beam, .. } if item == "spring `g1`" && beam == "lower")
    );
    let mut v = base();
    v["masses"][0]["x"] = json!(2.5);
    assert!(matches!(err(&v), TopologyError::OutsideBeam { item, .. } if item == "mass `m1`"));

    // Just inside the tolerance is accepted and clamped onto the beam.
    let mut v = base();
    v["springs"][0]["a"]["x"] = json!(2.0 * (1.0 + 0.5e-9));
    v["springs"][1]["a"]["x"] = json!(-0.5e-9);
    let m = read(&v).unwrap();
    assert_eq!(m.springs[0].a.x, 2.0);
    assert_eq!(m.points[0].at.x, 0.0);
}

#[test]
fn non_physical_segment_numbers_name_beam_and_segment() {
    for (field, value, parameter) in [
        ("EI", 0.0, "EI"),
        ("EI", -5.0, "EI"),
        ("length", 0.0, "length"),
        ("length", -1.0, "length"),
        ("mass_per_length", -1.0, "mass_per_length"),
        ("shear_stiffness", 0.0, "shear_stiffness"),
        ("shear_stiffness", -3.0e6, "shear_stiffness"),
        ("rotary_inertia", -0.5, "rotary_inertia"),
    ] {
        let mut v = base();
        v["beams"][0]["segments"][1][field] = json!(value);
        let (item, p, x) = bad_number(&v);
        assert_eq!(item, "beam `upper`, segment 2", "{field} = {value}");
        assert_eq!((p, x), (parameter, value));
    }
    // Also when the axial force comes from a thrust.
    let mut v = base();
    v["beams"][0]["thrust"] = json!(100.0);
    v["beams"][0]["segments"][0]["length"] = json!(-2.0);
    let (item, source) = element_error(&v);
    assert_eq!(item, "beam `upper`, segment 1");
    assert!(
        matches!(
            source,
            ElementError::NonPositive {
                parameter: "length",
                ..
            }
        ),
        "{source:?}"
    );
    // Zero mass is allowed without thrust; with thrust the beam has no mass to accelerate.
    let mut v = base();
    v["beams"][1]["segments"][0]["mass_per_length"] = json!(0.0);
    read(&v).unwrap();
    v["beams"][1]["thrust"] = json!(10.0);
    let (item, source) = element_error(&v);
    assert_eq!(item, "beam `lower`");
    assert!(
        matches!(source, ElementError::NonPositive { element: "thrust", .. }),
        "{source:?}"
    );
    // A number beyond f64 is not a number JSON can give us.
    let text = base().to_string().replace("\"EI\":100.0", "\"EI\":1e999");
    assert!(matches!(Model::from_json(&text), Err(TopologyError::Json { .. })));
}

#[test]
fn non_physical_point_element_and_spring_numbers() {
    for (path, value, item, parameter) in [
        (("springs", 0, "stiffness"), 0.0, "spring `k1`", "stiffness"),
        (("springs", 0, "stiffness"), -1.0, "spring `k1`", "stiffness"),
        (("springs", 1, "stiffness"), 0.0, "spring `g1`", "stiffness"),
        (("masses", 0, "mass"), -1.0, "mass `m1`", "mass"),
        (("masses", 0, "rotary_inertia"), -0.1, "mass `m1`", "rotary_inertia"),
        (
            ("rotational_springs", 0, "stiffness"),
            -2.0,
            "rotational spring `r1`",
            "stiffness",
        ),
    ] {
        let mut v = base();
        v[path.0][path.1][path.2] = json!(value);
        let (got, p, x) = bad_number(&v);
        assert_eq!(got, item);
        assert_eq!((p, x), (parameter, value), "{item}");
    }
}

#[test]
fn thrust_and_axial_force() {
    // A non-zero axial force: in `refusals_are_the_exact_error_and_message`. An explicit zero
    // axial force counts as given.
    let v = changed(
        base(),
        &[
            ("/beams/0/thrust", json!(1.0e3)),
            ("/beams/0/segments/1/axial_force", json!(0.0)),
        ],
    );
    assert!(matches!(err(&v), TopologyError::ThrustAndAxialForce { .. }));
}

#[test]
fn spring_from_a_point_to_itself() {
    // The same point, and one within the tolerance: in `refusals_are_the_exact_error_and_message`.
    let mut v = base();
    // The same x on two beams, or two points of one beam, is fine.
    v["springs"][0]["b"] = json!({"beam": "upper", "x": 1.5});
    read(&v).unwrap();
}

#[test]
fn seed_numbering_on_a_non_booster_model() {
    let m = read(&base()).unwrap();
    let e = seed_booster_options(&m).unwrap_err();
    let TopologyError::NotSeedBooster { reason } = &e else {
        panic!("{e:?}")
    };
    assert!(reason.contains("3 beams") && reason.contains("found 2"), "{reason}");
    let two_beam = common::example("two_beam_three_springs");
    assert!(matches!(
        seed_booster_options(&two_beam),
        Err(TopologyError::NotSeedBooster { .. })
    ));
    // Three beams but a booster with a single spring.
    let mut v: Value = serde_json::from_str(
        &std::fs::read_to_string(format!(
            "{}/../../examples/models/triple_beam_booster.json",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap(),
    )
    .unwrap();
    v["springs"][3]["b"]["beam"] = json!("booster_a");
    let e = seed_booster_options(&read(&v).unwrap()).unwrap_err();
    assert!(
        matches!(&e, TopologyError::NotSeedBooster { reason } if reason.contains("booster_")),
        "{e:?}"
    );
}

#[test]
fn axial_model_values_and_defaults() {
    use mstmm_elements::ShearEntry;
    use mstmm_topology::AxialModel;
    // Default: inertial, V state on every beam.
    let m = read(&base()).unwrap();
    assert!(m.beams.iter().all(|b| b.axial_model == AxialModel::Inertial));
    assert!(m
        .beams
        .iter()
        .all(|b| b.segments.iter().all(|s| s.shear_entry() == ShearEntry::V)));
    // Model level, and a beam overriding it.
    let mut v = base();
    v["axial_model"] = json!("seed");
    v["beams"][1]["axial_model"] = json!("dead");
    let m = read(&v).unwrap();
    assert_eq!(m.beams[0].axial_model, AxialModel::Seed);
    assert_eq!(m.beams[1].axial_model, AxialModel::Dead);
    assert!(m.beams[0].segments.iter().all(|s| s.shear_entry() == ShearEntry::Q));
    assert!(m.beams[1].segments.iter().all(|s| s.shear_entry() == ShearEntry::V));
    // The follower force exists under the inertial model with a non-zero thrust only.
    for (model, thrust, follower) in [
        ("inertial", 5.0, Some(5.0)),
        ("inertial", 0.0, None),
        ("seed", 5.0, None),
        ("dead", 5.0, None),
    ] {
        let mut v = base();
        v["axial_model"] = json!(model);
        v["beams"][0]["thrust"] = json!(thrust);
        assert_eq!(
            read(&v).unwrap().beams[0].follower_thrust(),
            follower,
            "{model}, T = {thrust}"
        );
    }
    // Explicit axial forces without thrust are dead loads under the inertial model: no follower.
    let mut v = base();
    v["beams"][1]["segments"][0]["axial_force"] = json!(-3.0);
    assert_eq!(read(&v).unwrap().beams[1].follower_thrust(), None);
}

#[test]
fn bad_axial_model_names_the_field_and_the_item() {
    // A beam's: in `refusals_are_the_exact_error_and_message`.
    // At the top level, reported before any beam; the names are case-sensitive.
    let mut v = base();
    v["axial_model"] = json!("Inertial");
    assert_eq!(
        err(&v).to_string(),
        "model: `axial_model` must be `inertial`, `seed` or `dead`, got `Inertial`"
    );
    // A wrong type is a JSON error that names the position.
    let mut v = base();
    v["beams"][0]["axial_model"] = json!(3);
    match err(&v) {
        TopologyError::Json { message, .. } => assert!(message.contains("expected a string"), "{message}"),
        e => panic!("{e:?}"),
    }
    // A bad beam-level value is reported even when the beam is otherwise invalid later on
    // (the axial model is the first thing checked after the name).
    let mut v = base();
    v["beams"][0]["axial_model"] = json!("");
    v["beams"][0]["segments"] = json!([]);
    assert!(matches!(err(&v), TopologyError::InvalidAxialModel { .. }));
}

/// Serde reads a struct from an array of its fields in order; a model file is an object, and
/// so is every beam, segment, spring, mass and attachment in it (issue 18, class 7).
#[test]
fn arrays_where_objects_belong_are_refused() {
    // The issue's reproduction: a whole model as nested arrays.
    let e = Model::from_json(r#"["x", [["b","free","free",[[1.0,166.67,0.78]]]]]"#).unwrap_err();
    assert!(
        matches!(&e, TopologyError::NotAnObject { path, found: "an array" } if path == "(top level)"),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "model file, at `(top level)`: expected a JSON object, found an array"
    );
    for text in ["42", "\"model\"", "null", "true"] {
        let e = Model::from_json(text).unwrap_err();
        assert!(matches!(e, TopologyError::NotAnObject { .. }), "{text}: {e:?}");
    }
    // One segment as an array, inside a valid model.
    let mut v = base();
    v["beams"][1]["segments"][0] = json!([2.0, 100.0, 1.0]);
    let e = err(&v);
    assert_eq!(
        e.to_string(),
        "model file, at `beams[1].segments[0]`: expected a JSON object, found an array"
    );
    // An attachment as an array; a beam as a string.
    let mut v = base();
    v["springs"][0]["a"] = json!(["upper", 0.5]);
    assert!(
        err(&v)
            .to_string()
            .contains("at `springs[0].a`: expected a JSON object"),
        "{}",
        err(&v)
    );
    // A beam as a string is serde's type error (with its line and column).
    let mut v = base();
    v["beams"][0] = json!("upper");
    let e = err(&v);
    assert!(
        matches!(&e, TopologyError::Json { message, .. } if message.contains("invalid type: string")),
        "{e:?}"
    );
    // The base model (objects throughout) still reads.
    assert!(read(&base()).is_ok());
}

/// Names with control characters break CSV rows, SVG (not well-formed XML) and LaTeX; empty
/// names label nothing (issue 18, class 6). Both are refused, naming the item.
#[test]
fn names_no_output_can_hold_are_refused() {
    for (path, kind) in [
        (("beams", 0), "beam"),
        (("springs", 0), "spring"),
        (("masses", 0), "mass"),
        (("rotational_springs", 0), "rotational spring"),
    ] {
        for (name, reason) in [
            ("a\u{1}b", "contains a control character"),
            ("\u{0}", "contains a control character"),
            ("", "is empty"),
            ("x\ny", "contains a control character"),
        ] {
            let mut v = base();
            let old = v[path.0][path.1]["name"].as_str().unwrap().to_string();
            v[path.0][path.1]["name"] = json!(name);
            if kind == "beam" {
                // Keep the references to the renamed beam valid.
                let text = v
                    .to_string()
                    .replace(&format!("\"beam\":\"{old}\""), &format!("\"beam\":{}", json!(name)));
                v = serde_json::from_str(&text).unwrap();
            }
            let e = err(&v);
            match &e {
                TopologyError::InvalidName {
                    kind: k,
                    name: n,
                    reason: r,
                } => {
                    assert_eq!((*k, n.as_str(), *r), (kind, name, reason), "{e}");
                }
                _ => panic!("{kind} named {name:?}: {e:?}"),
            }
            assert!(e.to_string().starts_with(&format!("{kind} name ")), "{e}");
        }
    }
    // The model's own name may be empty (it is optional), but not hold a control character.
    let mut v = base();
    v["name"] = json!("");
    assert!(read(&v).is_ok());
    v["name"] = json!("tab\there");
    assert!(matches!(err(&v), TopologyError::InvalidName { kind: "model", .. }));
    // Unicode that is not a control character is a fine name.
    let mut v = base();
    v["masses"][0]["name"] = json!("m₁ (Δ, ω)");
    assert!(read(&v).is_ok());
}

/// Numbers in messages and labels stay short (issue 18, class 8): `1e308` and `1e-300` in
/// exponent form, not hundreds of digits; `x = -0.0` labels a point `@0`, not `@-0`.
#[test]
fn numbers_in_messages_and_labels_are_compact() {
    let mut v = base();
    v["beams"][0]["segments"][0]["EI"] = json!(-1e308);
    let e = err(&v).to_string();
    assert!(e.ends_with("must be > 0, got -1e308"), "{e}");
    let mut v = base();
    v["masses"][0]["mass"] = json!(-1e-300);
    let e = err(&v).to_string();
    assert!(e.ends_with("must be >= 0, got -1e-300"), "{e}");
    let mut v = base();
    v["springs"][0]["a"]["x"] = json!(1e300);
    let e = err(&v).to_string();
    assert!(e.contains("x = 1e300 is outside beam `upper` (length 2)"), "{e}");
    assert!(e.len() < 100, "{e}");
    // Ordinary magnitudes as written.
    assert_eq!(mstmm_elements::compact(166.67), "166.67");
    assert_eq!(mstmm_elements::compact(2.55e6), "2550000");
    assert_eq!(mstmm_elements::compact(-0.0), "0");
    assert_eq!(mstmm_topology::fmt_x(-0.0), "0");
    // A spring at x = -0.0: its point is labelled like x = 0.
    let mut v = base();
    v["springs"][0]["a"]["x"] = json!(-0.0);
    let a = mstmm_topology::analyse(read(&v).unwrap(), &Default::default()).unwrap();
    let text = a.to_string();
    assert!(!text.contains("@-0"), "{text}");
    assert!(text.contains("upper@0"), "{text}");
}

#[test]
fn timoshenko_fields_name_beam_and_segment() {
    // (Non-physical values: in `non_physical_segment_numbers_name_beam_and_segment`.)
    // Valid: either or both fields (a Timoshenko or a Rayleigh segment).
    let mut v = base();
    v["beams"][0]["segments"][0]["shear_stiffness"] = json!(5.0e4);
    v["beams"][0]["segments"][1]["rotary_inertia"] = json!(0.01);
    let m = read(&v).unwrap();
    assert_eq!(m.beams[0].segments[0].shear_stiffness(), Some(5.0e4));
    assert_eq!(m.beams[0].segments[1].rotary_inertia(), 0.01);
    assert!(m.beams[1].segments[0].is_euler_bernoulli());
    // Shear buckling: a compression that reaches κGA, given or from the thrust, names the
    // segment and both numbers.
    let mut v = base();
    v["beams"][1]["segments"][0]["axial_force"] = json!(-200.0);
    v["beams"][1]["segments"][0]["shear_stiffness"] = json!(150.0);
    let (item, source) = element_error(&v);
    assert_eq!(item, "beam `lower`, segment 1");
    assert_eq!(
        source,
        ElementError::ShearBuckling {
            shear_stiffness: 150.0,
            axial_force: -200.0
        }
    );
    let text = err(&v).to_string();
    assert!(
        text.contains("beam `lower`, segment 1") && text.contains("shear_stiffness"),
        "{text}"
    );
    let mut v = base();
    v["beams"][0]["thrust"] = json!(1000.0);
    v["beams"][0]["segments"][0]["shear_stiffness"] = json!(100.0);
    let (item, source) = element_error(&v);
    assert_eq!(item, "beam `upper`, segment 1");
    assert!(matches!(source, ElementError::ShearBuckling { .. }), "{source:?}");
    // Not a number.
    let mut v = base();
    v["beams"][0]["segments"][0]["shear_stiffness"] = json!("stiff");
    assert!(matches!(err(&v), TopologyError::Json { .. }));
}
