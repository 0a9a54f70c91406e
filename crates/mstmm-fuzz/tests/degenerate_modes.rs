//! Exactly repeated natural frequencies. The core with three identical strap-on boosters
//! (examples/models/core_three_boosters.json) has modes in which the boosters move against each
//! other with no net spring force on the core: the core stays at rest, the space of such booster
//! motions is two-dimensional, and each of these frequencies is a double root. In them every
//! booster vibrates as if its two springs were attached to ground, so the double roots are the
//! natural frequencies of one booster on two ground springs — a different, smaller model, checked
//! here against the FE oracle. (Eq. 6 gives each beam's axial force from its own thrust and mass,
//! so the single booster carries the same compression.)

mod common;

use common::{agrees_with_fe, model, solved};
use mstmm_fem::Mesh;

#[test]
fn three_boosters_have_double_roots_at_the_booster_on_ground_springs() {
    let text = include_str!("../../../examples/models/core_three_boosters.json");
    let three = model(text);
    let (sp, t) = solved("three boosters", &three, 24);
    println!("three boosters, lowest 24: solved in {t:.3} s");

    let v: serde_json::Value = serde_json::from_str(text).unwrap();
    let booster = &v["beams"][1];
    assert_eq!(booster["name"], "booster_a");
    let springs: Vec<serde_json::Value> = v["springs"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["b"]["beam"] == "booster_a")
        .map(|s| serde_json::json!({"stiffness": s["stiffness"], "a": s["b"]}))
        .collect();
    assert_eq!(springs.len(), 2);
    // The same axial model as the file (the seed's).
    let single = model(
        &serde_json::json!({"axial_model": v["axial_model"], "beams": [booster], "springs": springs}).to_string(),
    );
    let (alone, _) = solved("one booster on ground springs", &single, 8);
    let w = agrees_with_fe("one booster on ground springs", &single, &alone, Mesh::PerPiece(16));
    println!("one booster on ground springs: worst relative difference to FE {w:.1e}");

    // Every double root of the three-booster model is a frequency of the single booster, and
    // every frequency of the single booster up to the top of the three-booster list is one.
    let top = sp.modes.last().unwrap().omega;
    let doubles: Vec<f64> = sp
        .modes
        .iter()
        .filter(|m| m.multiplicity == 2 && m.copy == 0 && !m.rigid_body)
        .map(|m| m.omega)
        .collect();
    assert!(doubles.len() >= 4, "double roots: {doubles:?}");
    assert!(sp.modes.iter().all(|m| m.multiplicity <= 2 || m.rigid_body));
    let expected: Vec<f64> = alone
        .modes
        .iter()
        .map(|m| m.omega)
        .filter(|&w| w <= top * (1.0 + 1e-9))
        .collect();
    assert_eq!(doubles.len(), expected.len(), "{doubles:?} vs {:?}", alone.modes);
    for (d, e) in doubles.iter().zip(&expected) {
        assert!((d - e).abs() <= 1e-9 * e, "double root {d} vs single booster {e}");
    }
}
