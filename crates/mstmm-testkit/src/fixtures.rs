//! Models the tests and benches of more than one crate share: the example models of the
//! repository, and small hand-written ones that several crates snapshot or count (the
//! topology's dump and the compiler's equations of the same model).

use mstmm_topology::{Model, ValidModel};

/// The example model `examples/models/<name>.json`, read and validated.
#[track_caller]
pub fn example(name: &str) -> ValidModel {
    let path = format!("{}/../../examples/models/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    Model::from_json(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Two beams joined by one spring, no loop: a pinned–free beam and a free–clamped one (4 beam
/// ends, 8 unknowns).
pub const TWO_BEAMS_ONE_SPRING: &str = r#"{
          "name": "two beams, one spring",
          "beams": [
            {"name": "left", "start": "pinned", "end": "free",
             "segments": [{"length": 2.0, "EI": 1.0e4, "mass_per_length": 2.0}]},
            {"name": "right", "start": "free", "end": "clamped",
             "segments": [{"length": 3.0, "EI": 2.0e4, "mass_per_length": 3.0}]}],
          "springs": [{"name": "k", "stiffness": 1.0e3, "a": {"beam": "left", "x": 1.2}, "b": {"beam": "right", "x": 0.7}}]
        }"#;
