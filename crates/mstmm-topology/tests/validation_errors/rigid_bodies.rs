//! Rigid bodies (`"rigid_bodies"`) and springs at their points: every refusal is the exact
//! error, naming the body, the point, the spring (and its end) or the field; valid bodies are
//! read into a point element at the mount and springs with arms.

use super::*;
use mstmm_elements::PointElement;

/// The base model with an engine on `upper` at 0.4 (its centre of mass 0.1 m behind the
/// mount), spring `k1` from its point `gimbal` to `lower` and a ground spring at its point
/// `aft`.
pub fn with_body() -> Value {
    changed(
        base(),
        &[
            (
                "/rigid_bodies",
                json!([{"name": "engine", "mass": 20.0, "inertia": 3.0,
                        "mount": {"beam": "upper", "x": 0.4}, "mount_offset": 0.1,
                        "points": [{"name": "gimbal", "offset": 0.6}, {"name": "aft", "offset": -0.5}]}]),
            ),
            ("/springs/0/a", json!({"body": "engine", "point": "gimbal"})),
            ("/springs/1/a", json!({"body": "engine", "point": "aft"})),
        ],
    )
}

#[test]
fn a_body_is_a_point_element_at_its_mount_and_its_points_are_arms() {
    let m = read(&with_body()).unwrap();
    assert_eq!(m.rigid_bodies.len(), 1);
    let rb = &m.rigid_bodies[0];
    assert_eq!((rb.mount.beam, rb.mount.x, rb.centre_offset), (0, 0.4, -0.1));
    assert_eq!(rb.points, vec![("gimbal".to_string(), 0.5), ("aft".to_string(), -0.6)]);
    // The body's inertia is the last point element, at the mount, with its centre of mass.
    let p = &m.points[rb.item];
    assert_eq!(p.name, "engine");
    assert_eq!(p.element, PointElement::offset_mass(20.0, 3.0, -0.1).unwrap());
    assert_eq!(rb.item, m.points.len() - 1);
    // k1 from the gimbal (arm 0.6 − 0.1) to the lower beam; g1 to ground at the aft point.
    assert_eq!(
        (m.springs[0].a, m.springs[0].arm_a, m.springs[0].arm_b),
        (rb.mount, 0.5, 0.0)
    );
    assert_eq!(
        m.points[0].element,
        PointElement::ground_spring_with_arm(10.0, -0.6).unwrap()
    );
    // Beam-point attachments keep reading as before; a massless body is allowed (a rigid
    // lever), so is a body without points.
    let lever = changed(
        with_body(),
        &[
            ("/rigid_bodies/0/mass", json!(0.0)),
            ("/rigid_bodies/0/inertia", json!(0.0)),
        ],
    );
    assert!(read(&lever).is_ok());
    let bare = changed(
        base(),
        &[(
            "/rigid_bodies",
            json!([{"name": "e", "mass": 1.0, "mount": {"beam": "lower", "x": 2.0}}]),
        )],
    );
    let m = read(&bare).unwrap();
    assert_eq!(
        m.points.last().unwrap().element,
        PointElement::lumped_mass(1.0, 0.0).unwrap()
    );
    // The model writes back the fields it read.
    let text = serde_json::to_string(&read(&with_body()).unwrap().spec).unwrap();
    assert!(text.contains(r#""a":{"body":"engine","point":"gimbal"}"#), "{text}");
    assert!(text.contains(r#""mount_offset":0.1"#), "{text}");
}

#[test]
fn body_refusals_are_the_exact_error_and_message() {
    use TopologyError::*;
    #[rustfmt::skip]
    let cases = [
        (changed(with_body(), &[("/rigid_bodies/0/name", json!("k1"))]),
         DuplicateName { name: "k1".into(), first: "rigid body", second: "spring" },
         "duplicate name `k1`: used by a rigid body and a spring"),
        (changed(with_body(), &[("/rigid_bodies/0/name", json!("lower"))]),
         DuplicateName { name: "lower".into(), first: "beam", second: "rigid body" },
         "duplicate name `lower`: used by a beam and a rigid body"),
        (changed(with_body(), &[("/masses/0/name", json!("engine"))]),
         DuplicateName { name: "engine".into(), first: "rigid body", second: "mass" },
         "duplicate name `engine`: used by a rigid body and a mass"),
        (changed(with_body(), &[("/rigid_bodies/0/points/1/name", json!("gimbal"))]),
         DuplicateBodyPoint { body: "engine".into(), point: "gimbal".into() },
         "rigid body `engine`: duplicate point name `gimbal`"),
        (changed(with_body(), &[("/springs/0/a/body", json!("payload"))]),
         UnknownBody { item: "spring `k1`, end `a`".into(), body: "payload".into() },
         "spring `k1`, end `a`: unknown rigid body `payload`"),
        (changed(with_body(), &[("/springs/1/a/point", json!("nozzle"))]),
         UnknownBodyPoint { item: "spring `g1`, end `a`".into(), body: "engine".into(), point: "nozzle".into() },
         "spring `g1`, end `a`: rigid body `engine` has no point `nozzle`"),
        (changed(with_body(), &[("/rigid_bodies/0/mass", json!(-1.0))]),
         InvalidBody { body: "engine".into(), field: "mass".into(), requirement: "finite and >= 0", value: -1.0 },
         "rigid body `engine`: `mass` must be finite and >= 0, got -1"),
        (changed(with_body(), &[("/rigid_bodies/0/inertia", json!(-0.5))]),
         InvalidBody { body: "engine".into(), field: "inertia".into(), requirement: "finite and >= 0", value: -0.5 },
         "rigid body `engine`: `inertia` must be finite and >= 0, got -0.5"),
        (changed(with_body(), &[("/rigid_bodies/0/mount/x", json!(2.5))]),
         OutsideBeam { item: "rigid body `engine`, mount".into(), beam: "upper".into(), x: 2.5, length: 2.0 },
         "rigid body `engine`, mount: x = 2.5 is outside beam `upper` (length 2)"),
        (changed(with_body(), &[("/rigid_bodies/0/mount/beam", json!("middle"))]),
         UnknownBeam { item: "rigid body `engine`, mount".into(), beam: "middle".into() },
         "rigid body `engine`, mount: unknown beam `middle`"),
        (changed(with_body(), &[("/springs/0/a", json!({"body": "engine", "point": "gimbal", "beam": "upper", "x": 0.4}))]),
         InvalidAttachment { item: "spring `k1`, end `a`".into(),
             reason: "give either `beam` and `x` (a beam point) or `body` and `point` (a rigid body's point), got both".into() },
         "spring `k1`, end `a`: give either `beam` and `x` (a beam point) or `body` and `point` (a rigid body's point), got both"),
        (changed(with_body(), &[("/springs/0/b", json!({}))]),
         InvalidAttachment { item: "spring `k1`, end `b`".into(),
             reason: "give either `beam` and `x` (a beam point) or `body` and `point` (a rigid body's point), got neither".into() },
         "spring `k1`, end `b`: give either `beam` and `x` (a beam point) or `body` and `point` (a rigid body's point), got neither"),
        (changed(with_body(), &[("/springs/0/a", json!({"body": "engine"}))]),
         InvalidAttachment { item: "spring `k1`, end `a`".into(), reason: "`body` without `point`".into() },
         "spring `k1`, end `a`: `body` without `point`"),
        (changed(with_body(), &[("/springs/0/a", json!({"point": "gimbal"}))]),
         InvalidAttachment { item: "spring `k1`, end `a`".into(), reason: "`point` without `body`".into() },
         "spring `k1`, end `a`: `point` without `body`"),
        (changed(with_body(), &[("/springs/0/b", json!({"beam": "lower"}))]),
         InvalidAttachment { item: "spring `k1`, end `b`".into(), reason: "`beam` without `x`".into() },
         "spring `k1`, end `b`: `beam` without `x`"),
        (changed(with_body(), &[("/springs/0/b", json!({"x": 0.5}))]),
         InvalidAttachment { item: "spring `k1`, end `b`".into(), reason: "`x` without `beam`".into() },
         "spring `k1`, end `b`: `x` without `beam`"),
        (changed(with_body(), &[("/springs/0/b", json!({"body": "engine", "point": "aft"}))]),
         SpringWithinBody { spring: "k1".into(), body: "engine".into() },
         "spring `k1` joins rigid body `engine` to itself or to its own mount point"),
        (changed(with_body(), &[("/springs/0/b", json!({"beam": "upper", "x": 0.4}))]),
         SpringWithinBody { spring: "k1".into(), body: "engine".into() },
         "spring `k1` joins rigid body `engine` to itself or to its own mount point"),
        (changed(with_body(), &[("/rigid_bodies/0/points/0/name", json!(""))]),
         InvalidName { kind: "rigid body point", name: "".into(), reason: "is empty" },
         "rigid body point name \"\": is empty"),
    ];
    for (v, expected, message) in cases {
        let e = err(&v);
        assert_eq!(e, expected, "{v}");
        assert_eq!(e.to_string(), message);
    }
}

/// Non-finite numbers cannot be written in JSON; a model built in code is validated the same.
#[test]
fn non_finite_body_numbers_are_refused() {
    use mstmm_topology::model::Model as M;
    let spec: M = serde_json::from_value(with_body()).unwrap();
    type Edit = fn(&mut M);
    let cases: [(Edit, &str); 4] = [
        (|m| m.rigid_bodies[0].mass = f64::NAN, "mass"),
        (|m| m.rigid_bodies[0].inertia = f64::INFINITY, "inertia"),
        (|m| m.rigid_bodies[0].mount_offset = f64::NEG_INFINITY, "mount_offset"),
        (|m| m.rigid_bodies[0].points[1].offset = f64::NAN, "points[1].offset"),
    ];
    for (edit, field) in cases {
        let mut m = spec.clone();
        edit(&mut m);
        match m.validate() {
            Err(TopologyError::InvalidBody { body, field: f, .. }) => {
                assert_eq!((body.as_str(), f.as_str()), ("engine", field))
            }
            other => panic!("{field}: {other:?}"),
        }
    }
}

/// A body has exactly one mount: a list of mounts, a second `mount` key or a mount given as
/// something else than a beam point is refused by the reader, naming the place.
#[test]
fn one_mount_per_body() {
    let two = changed(
        with_body(),
        &[(
            "/rigid_bodies/0/mount",
            json!([{"beam": "upper", "x": 0.4}, {"beam": "lower", "x": 1.0}]),
        )],
    );
    let e = err(&two);
    assert_eq!(
        e.to_string(),
        "rigid body `engine`, mount: a rigid body is mounted at exactly one beam point, \
         `{\"beam\": …, \"x\": …}`; several mounts (also on two beams) are not supported"
    );
    let text = with_body()
        .to_string()
        .replace(r#""mount":{"#, r#""mount":{"beam":"lower","x":1.0},"mount":{"#);
    let e = Model::from_json(&text).unwrap_err();
    assert!(
        matches!(&e, TopologyError::Json { message, .. } if message.contains("duplicate field `mount`")),
        "{e}"
    );
    let e = err(&changed(
        with_body(),
        &[("/rigid_bodies/0/mount", json!({"body": "engine", "point": "aft"}))],
    ));
    assert!(
        matches!(&e, TopologyError::Json { message, .. } if message.contains("unknown field `body`")),
        "{e}"
    );
    let e = err(&changed(with_body(), &[("/rigid_bodies/0/offset", json!(1.0))]));
    assert!(
        matches!(&e, TopologyError::Json { message, .. } if message.contains("unknown field `offset`")),
        "{e}"
    );
}
