//! Stations: read and named in every error (unknown beam, outside the beam, duplicate names in
//! the one namespace of the model's items, bad items), and no part of the analysed tree.

use super::*;

/// The base model with two stations.
pub(crate) fn with_stations() -> Value {
    let mut v = base();
    v["stations"] = json!([
        {"name": "gimbal", "beam": "upper", "x": 0.0},
        {"name": "imu", "beam": "lower", "x": 1.25}
    ]);
    v
}

#[test]
fn stations_are_read_and_leave_the_tree_alone() {
    let m = read(&with_stations()).unwrap();
    assert_eq!(m.stations.len(), 2);
    assert_eq!(
        (m.stations[1].name.as_str(), m.stations[1].at.beam, m.stations[1].at.x),
        ("imu", 1, 1.25)
    );
    assert_eq!(m.station_index("imu"), Some(1));
    // A station is no attachment: the analysis (bodies, boundaries, unknowns) is unchanged.
    let opts = mstmm_topology::AnalysisOptions::default();
    let a = mstmm_topology::analyse(read(&base()).unwrap(), &opts).unwrap();
    let b = mstmm_topology::analyse(m, &opts).unwrap();
    assert_eq!(
        (a.boundaries(), a.unknowns(), a.loops()),
        (b.boundaries(), b.unknowns(), b.loops())
    );
    assert_eq!(a.parts[0].components.len(), b.parts[0].components.len());
}

#[test]
fn station_outside_its_beam_is_named() {
    // `lower` is 2 m long.
    for x in [2.0 * (1.0 + 1e-8), -0.01, f64::NAN] {
        let mut v = with_stations();
        v["stations"][1]["x"] = json!(x);
        let e = err(&v);
        if x.is_nan() {
            // JSON has no NaN: serde_json writes null, a type error naming the field.
            assert!(
                matches!(&e, TopologyError::Json { message, .. } if message.contains("invalid type")),
                "{e}"
            );
            continue;
        }
        let TopologyError::OutsideBeam { item, beam, length, .. } = &e else {
            panic!("{e:?}")
        };
        assert_eq!((item.as_str(), beam.as_str(), *length), ("station `imu`", "lower", 2.0));
    }
    // Within the tolerance: accepted and clamped onto the beam.
    let mut v = with_stations();
    v["stations"][1]["x"] = json!(2.0 * (1.0 + 0.5e-9));
    assert_eq!(read(&v).unwrap().stations[1].at.x, 2.0);
}

#[test]
fn bad_station_items_are_refused() {
    // An empty name, an unknown field, a missing field, an array for the object.
    let mut v = with_stations();
    v["stations"][0]["name"] = json!("");
    assert!(matches!(err(&v), TopologyError::InvalidName { kind: "station", .. }));
    let mut v = with_stations();
    v["stations"][0]["y"] = json!(1.0);
    assert!(matches!(err(&v), TopologyError::Json { message, .. } if message.contains("unknown field `y`")));
    let mut v = with_stations();
    v["stations"][0] = json!({"name": "gimbal", "beam": "upper"});
    assert!(matches!(err(&v), TopologyError::Json { message, .. } if message.contains("missing field `x`")));
    let mut v = with_stations();
    v["stations"][1] = json!(["imu", "lower", 1.0]);
    assert!(
        matches!(err(&v), TopologyError::NotAnObject { path, .. } if path == "stations[1]"),
        "{:?}",
        err(&v)
    );
}
