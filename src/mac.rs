//! The modal assurance criterion between two mode sets (`mstmm mac`): the mode vectors are
//! the displacements `Y` at the stations both sets share (documents of `mstmm solve --json`
//! with `"stations"`), or, when a document has no stations, at the sample points of the shapes
//! both sets share (documents of `mstmm modes --json`: the same beam names and positions).
//!
//! `MAC_ij = (a_iᵀ·b_j)² / ((a_iᵀ·a_i)·(b_jᵀ·b_j))`: 1 for proportional vectors whatever their
//! scale and sign, 0 for orthogonal ones. It is the plain (unweighted) criterion of the test
//! and FE tools; its off-diagonal terms are not 0 for mass-orthogonal modes in general.

pub use crate::report::mac::{mac_csv, mac_svg};
use serde_json::Value;
use std::collections::BTreeMap;

/// One mode set read from a document: each mode's index and its `Y` by point key.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeSet {
    /// How the points are named: `"stations"` or `"shapes"`.
    pub kind: &'static str,
    /// `(mode index, Y by point)` in document order; modes without values (unstable) are
    /// left out.
    pub modes: Vec<(u64, BTreeMap<String, f64>)>,
}

/// The key of a shape sample: the beam and `x` to 9 significant digits.
fn sample_key(beam: &str, x: f64) -> String {
    format!("{beam} @ {x:.9e}")
}

/// Reads a mode set from the text of a `mstmm solve --json` or `mstmm modes --json` document.
///
/// # Errors
/// A message saying what is missing (the caller names the file).
pub fn read_mode_set(text: &str) -> Result<ModeSet, String> {
    let v: Value = serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
    let modes = v
        .get("modes")
        .and_then(Value::as_array)
        .ok_or("no `modes` array (expected the output of `mstmm solve --json` or `mstmm modes --json`)")?;
    let index = |m: &Value, i: usize| {
        m.get("index")
            .or_else(|| m.get("mode").and_then(|x| x.get("index")))
            .and_then(Value::as_u64)
            .unwrap_or(i as u64 + 1)
    };
    let has_stations = modes.iter().any(|m| {
        m.get("stations")
            .is_some_and(|s| s.as_object().is_some_and(|o| !o.is_empty()))
    });
    let mut out = Vec::new();
    if has_stations {
        for (i, m) in modes.iter().enumerate() {
            let Some(st) = m.get("stations").and_then(Value::as_object) else {
                continue;
            };
            let mut ys = BTreeMap::new();
            for (name, s) in st {
                let y = s
                    .get("Y")
                    .and_then(Value::as_f64)
                    .ok_or_else(|| format!("mode {}: station `{name}` has no number `Y`", index(m, i)))?;
                ys.insert(name.clone(), y);
            }
            out.push((index(m, i), ys));
        }
        return Ok(ModeSet {
            kind: "stations",
            modes: out,
        });
    }
    for (i, m) in modes.iter().enumerate() {
        let Some(beams) = m.get("shape").and_then(|s| s.get("beams")).and_then(Value::as_array) else {
            return Err(format!(
                "mode {}: neither `stations` nor `shape.beams` (run `mstmm solve --json` on a model with stations, or `mstmm modes --json`)",
                index(m, i)
            ));
        };
        let mut ys = BTreeMap::new();
        for b in beams {
            let name = b.get("beam").and_then(Value::as_str).unwrap_or("");
            let nums = |k: &str| -> Result<Vec<f64>, String> {
                b.get(k)
                    .and_then(Value::as_array)
                    .map(|a| a.iter().filter_map(Value::as_f64).collect())
                    .ok_or_else(|| format!("mode {}: beam `{name}` has no `{k}` array", index(m, i)))
            };
            let (x, y) = (nums("x")?, nums("y")?);
            for (x, y) in x.iter().zip(&y) {
                // A point where M or Q jumps appears twice, with the same Y.
                ys.entry(sample_key(name, *x)).or_insert(*y);
            }
        }
        out.push((index(m, i), ys));
    }
    Ok(ModeSet {
        kind: "shapes",
        modes: out,
    })
}

/// The MAC matrix of `a` against `b` (rows: modes of `a`) over the points both share, and those
/// points.
///
/// # Errors
/// When the two sets are of different kinds, share no point, or a mode is zero at every
/// shared point.
pub fn mac_matrix(a: &ModeSet, b: &ModeSet) -> Result<(Vec<Vec<f64>>, Vec<String>), String> {
    if a.kind != b.kind {
        return Err(format!(
            "one document gives {} and the other {}: both must be `mstmm solve --json` with stations, or both `mstmm modes --json`",
            a.kind, b.kind
        ));
    }
    let (Some(first_a), Some(first_b)) = (a.modes.first(), b.modes.first()) else {
        return Err("a document has no mode with values".into());
    };
    let shared: Vec<String> = first_a
        .1
        .keys()
        .filter(|k| first_b.1.contains_key(*k) && a.modes.iter().chain(&b.modes).all(|(_, m)| m.contains_key(*k)))
        .cloned()
        .collect();
    if shared.is_empty() {
        return Err(format!(
            "the two mode sets share no {}",
            if a.kind == "stations" {
                "station"
            } else {
                "sample point"
            }
        ));
    }
    let vectors = |s: &ModeSet| -> Result<Vec<Vec<f64>>, String> {
        s.modes
            .iter()
            .map(|(i, m)| {
                let v: Vec<f64> = shared.iter().map(|k| m[k]).collect();
                if v.iter().all(|y| *y == 0.0) {
                    Err(format!("mode {i} is zero at every shared point: no MAC"))
                } else {
                    Ok(v)
                }
            })
            .collect()
    };
    let (va, vb) = (vectors(a)?, vectors(b)?);
    let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(p, q)| p * q).sum::<f64>();
    let m = va
        .iter()
        .map(|x| vb.iter().map(|y| dot(x, y).powi(2) / (dot(x, x) * dot(y, y))).collect())
        .collect();
    Ok((m, shared))
}
