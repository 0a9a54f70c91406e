//! `mstmm mac`: the modal assurance criterion of a mode set with itself (1 on the diagonal,
//! symmetric), of our modes against the FE oracle's at shared stations (> 0.9999 on the
//! diagonal), the SVG heat map, and the refusals (different kinds, nothing shared).

mod common;

use common::{fails, mstmm, ok, scratch};
use mstmm_fem::{assemble, DofKind, FeBeam, FeBoundary, FeModel, FePoint, FeSegment, Mesh};
use nalgebra::DVector;
use serde_json::{json, Value};
use std::path::PathBuf;

/// The booster without thrust, its core clamped, with stations every 2 m on every beam (FE
/// nodes of a 0.25 m mesh: every piece has an integer length).
fn model() -> (Value, Vec<(String, usize, f64)>) {
    let mut v: Value = serde_json::from_str(include_str!("../examples/models/triple_beam_booster.json")).unwrap();
    for b in v["beams"].as_array_mut().unwrap() {
        b.as_object_mut().unwrap().remove("thrust");
    }
    v["beams"][0]["start"] = json!("clamped");
    let mut stations = Vec::new();
    for (b, name, len) in [(0, "core", 40), (1, "booster_a", 24), (2, "booster_b", 24)] {
        for x in (2..=len).step_by(2) {
            stations.push((format!("{name}_{x}"), b, x as f64));
        }
    }
    v["stations"] = stations
        .iter()
        .map(|(n, b, x)| {
            let beam = ["core", "booster_a", "booster_b"][*b];
            json!({"name": n, "beam": beam, "x": x})
        })
        .collect();
    (v, stations)
}

/// The FE's lowest `n` modes' `Y` at the stations, as a `stations` document.
fn fe_document(v: &Value, stations: &[(String, usize, f64)], n: usize) -> Value {
    let mut fe = FeModel::new();
    for b in v["beams"].as_array().unwrap() {
        let segs = b["segments"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| {
                FeSegment::new(
                    s["length"].as_f64().unwrap(),
                    s["EI"].as_f64().unwrap(),
                    s["mass_per_length"].as_f64().unwrap(),
                    0.0,
                )
            })
            .collect();
        let bc = if b["start"] == "clamped" {
            FeBoundary::Clamped
        } else {
            FeBoundary::Free
        };
        fe.add_beam(FeBeam::new(b["name"].as_str().unwrap(), bc, FeBoundary::Free, segs));
    }
    for s in v["springs"].as_array().unwrap() {
        let beam = |a: &Value| {
            ["core", "booster_a", "booster_b"]
                .iter()
                .position(|n| a["beam"] == *n)
                .unwrap()
        };
        fe.add_spring(
            FePoint::new(beam(&s["a"]), s["a"]["x"].as_f64().unwrap()),
            FePoint::new(beam(&s["b"]), s["b"]["x"].as_f64().unwrap()),
            s["stiffness"].as_f64().unwrap(),
        );
    }
    let sys = assemble(&fe, Mesh::MaxElementLength(0.25)).unwrap();
    let (k, m) = (sys.stiffness(), sys.mass());
    let linv = m.cholesky().unwrap().l().try_inverse().unwrap();
    let c = &linv * &k * linv.transpose();
    let eig = ((&c + c.transpose()) * 0.5).symmetric_eigen();
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let modes: Vec<Value> = order[..n]
        .iter()
        .enumerate()
        .map(|(i, &c)| {
            let phi: DVector<f64> = linv.transpose() * eig.eigenvectors.column(c);
            let st: serde_json::Map<String, Value> = stations
                .iter()
                .map(|(name, b, x)| {
                    let j = sys
                        .dof_index(*b, *x, DofKind::Deflection)
                        .expect("a station at an FE node");
                    (name.clone(), json!({"Y": phi[j]}))
                })
                .collect();
            json!({"index": i + 1, "stations": st})
        })
        .collect();
    json!({"modes": modes})
}

/// The model and its stations written to `dir/booster.json`, its lowest `modes` solved into
/// `dir/a.json` (`mstmm solve --json`): the model, the stations and the two paths.
fn solved_model(dir: &std::path::Path, modes: &str) -> (Value, Vec<(String, usize, f64)>, PathBuf, PathBuf) {
    let (v, stations) = model();
    let path = dir.join("booster.json");
    std::fs::write(&path, v.to_string()).unwrap();
    let a = dir.join("a.json");
    std::fs::write(&a, ok(&["solve", path.to_str().unwrap(), "--modes", modes, "--json"])).unwrap();
    (v, stations, path, a)
}

#[test]
fn mac_against_itself_and_against_the_fe_oracle() {
    let dir = scratch("mac");
    let (v, stations, _, a) = solved_model(&dir, "10");
    let b = dir.join("fe.json");
    std::fs::write(&b, fe_document(&v, &stations, 10).to_string()).unwrap();
    let parse = |csv: &str| -> Vec<Vec<f64>> {
        csv.lines()
            .skip(1)
            .map(|l| l.split(',').skip(1).map(|x| x.parse().unwrap()).collect())
            .collect()
    };
    let svg = dir.join("mac.svg");
    let out = ok(&[
        "mac",
        a.to_str().unwrap(),
        a.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(out.starts_with("mode,B1,B2,"), "{out}");
    let own = parse(&out);
    assert_eq!(own.len(), 10);
    for i in 0..10 {
        assert!((own[i][i] - 1.0).abs() < 1e-12);
        for j in 0..10 {
            assert!((own[i][j] - own[j][i]).abs() < 1e-12 && (0.0..=1.0 + 1e-12).contains(&own[i][j]));
        }
    }
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&svg_text).unwrap();
    let cells = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("cell"))
        .count();
    assert_eq!(cells, 100);
    let fe = parse(&ok(&["mac", a.to_str().unwrap(), b.to_str().unwrap()]));
    let worst = (0..10).map(|i| fe[i][i]).fold(1.0, f64::min);
    println!("MAC against the FE: smallest diagonal entry {worst}");
    assert!(worst > 0.9999, "{fe:?}");
    // The symmetric and antisymmetric booster modes are told apart: their MAC is 0.
    assert!(fe[2][1] < 1e-6 && fe[1][2] < 1e-6, "{:?}", fe[1]);
}

#[test]
fn mac_refuses_what_it_cannot_compare() {
    let dir = scratch("mac_refusals");
    let (_, _, path, a) = solved_model(&dir, "3");
    let out = dir.join("modes");
    ok(&[
        "modes",
        path.to_str().unwrap(),
        "--modes",
        "3",
        "--points",
        "11",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    let m = out.join("modes.json");
    let (ap, mp) = (a.to_str().unwrap(), m.to_str().unwrap());
    fails(
        &["mac", ap, mp],
        2,
        &["one document gives stations and the other shapes"],
    );
    let other = dir.join("other.json");
    std::fs::write(
        &other,
        r#"{"modes": [{"index": 1, "stations": {"nowhere": {"Y": 1.0}}}]}"#,
    )
    .unwrap();
    fails(&["mac", ap, other.to_str().unwrap()], 2, &["share no station"]);
    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"{"model": "x"}"#).unwrap();
    fails(
        &["mac", ap, bad.to_str().unwrap()],
        2,
        &["bad.json", "no `modes` array"],
    );
    // Shapes against shapes: the common sample grid.
    let r = mstmm(&["mac", mp, mp]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(r.stdout.lines().count(), 4);
}
