//! `mstmm solve`: the table, `--json` and `--csv` outputs of both example models against the
//! solver's numbers computed here through the library; the seed's two-beam case against the
//! independent finite-element reference; `--omega-max`; the seed numbering gives the same
//! spectrum.

mod common;

use common::{close, library_spectrum, model, ok, MODELS};
use mstmm::solver::Target;
use serde_json::Value;

/// The first eight `ω̄ = (m̄ω²L⁴/EI)^{1/4}` of the seed's Sect. 3 case from an independent FE
/// model (Hermite cubics, Richardson-extrapolated), quoted in the issue.
const FE_OMEGA_BAR: [f64; 8] = [
    2.849384, 3.601030, 4.748817, 5.380846, 6.755855, 7.933210, 9.675992, 11.103553,
];

fn json(args: &[&str]) -> Value {
    serde_json::from_str(&ok(args)).expect("valid JSON")
}

#[test]
fn json_matches_the_library_for_both_models() {
    for name in MODELS {
        let v = json(&["solve", &model(name), "--json"]);
        let (_, lib) = library_spectrum(name, Target::Lowest(10));
        let modes = v["modes"].as_array().unwrap();
        assert_eq!(modes.len(), 10, "{name}: default is the lowest 10");
        for (j, m) in modes.iter().zip(&lib.modes) {
            assert_eq!(j["index"].as_u64().unwrap() as usize, m.index);
            close(j["omega"].as_f64().unwrap(), m.omega, 1e-14);
            close(j["hz"].as_f64().unwrap(), m.hz(), 1e-14);
            assert_eq!(j["rigid_body"].as_bool().unwrap(), m.rigid_body);
            // The error estimate is printed, and for these well-conditioned models it is far
            // below the distance to the FE reference (2e-6 in ω̄).
            let err = j["omega_error"].as_f64().unwrap();
            close(err, m.error, 1e-12);
            assert!(err >= 0.0 && err <= 1e-9 * m.omega.max(1.0), "{name}: ω error {err}");
        }
        let checks = v["checks"].as_array().unwrap();
        assert_eq!(checks.len(), lib.checks.len());
        for (j, c) in checks.iter().zip(&lib.checks) {
            assert_eq!(j["counted"].as_i64().unwrap(), c.counted);
            assert_eq!(j["found"].as_u64().unwrap() as usize, c.found);
            assert_eq!(j["complete"], true);
        }
    }
}

#[test]
fn two_beam_against_the_finite_element_reference() {
    let v = json(&["solve", &model("two_beam_three_springs"), "--modes", "8", "--json"]);
    let (ei, m, l) = (166.67_f64, 0.78_f64, 1.0_f64);
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 8);
    for (j, fe) in modes.iter().zip(FE_OMEGA_BAR) {
        let w = j["omega"].as_f64().unwrap();
        let bar = (m * w * w * l.powi(4) / ei).powf(0.25);
        assert!((bar - fe).abs() < 2e-6, "mode {}: ω̄ = {bar}, FE {fe}", j["index"]);
        assert_eq!(j["rigid_body"], false);
    }
}

#[test]
fn booster_rigid_body_modes_are_listed_once_per_multiplicity() {
    let v = json(&["solve", &model("triple_beam_booster"), "--modes", "12", "--json"]);
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 12);
    let rigid: Vec<bool> = modes.iter().map(|m| m["rigid_body"].as_bool().unwrap()).collect();
    assert_eq!(&rigid[..3], &[true, true, false]);
    assert!(rigid[2..].iter().all(|r| !r));
    assert_eq!(modes[0]["omega"], 0.0);
    assert_eq!(modes[0]["hz"], 0.0);
    let omegas: Vec<f64> = modes.iter().map(|m| m["omega"].as_f64().unwrap()).collect();
    assert!(omegas.windows(2).all(|w| w[0] <= w[1]), "ascending: {omegas:?}");
    // The seed's numbering changes labels, not frequencies.
    let seed = json(&[
        "solve",
        &model("triple_beam_booster"),
        "--modes",
        "12",
        "--json",
        "--numbering",
        "seed",
    ]);
    for (a, b) in modes.iter().zip(seed["modes"].as_array().unwrap()) {
        let (a, b) = (a["omega"].as_f64().unwrap(), b["omega"].as_f64().unwrap());
        assert!((a - b).abs() <= 1e-9 * a.max(1.0), "{a} vs {b}");
    }
}

#[test]
fn omega_max_gives_every_mode_below_it() {
    let w = 100.0;
    let v = json(&["solve", &model("triple_beam_booster"), "--omega-max", "100", "--json"]);
    let (_, lib) = library_spectrum("triple_beam_booster", Target::UpTo(w));
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), lib.modes.len());
    assert!(modes.iter().all(|m| m["omega"].as_f64().unwrap() <= w));
    assert!(modes.len() >= 9, "{} modes below 100 rad/s", modes.len());
}

#[test]
fn csv_has_the_same_columns_as_json() {
    for name in MODELS {
        let csv = ok(&["solve", &model(name), "--csv", "--modes", "6"]);
        let v = json(&["solve", &model(name), "--json", "--modes", "6"]);
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(&header[..4], &["index", "omega", "hz", "rigid_body"]);
        let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
        assert_eq!(rows.len(), 6);
        for (r, j) in rows.iter().zip(v["modes"].as_array().unwrap()) {
            assert_eq!(r[0].parse::<u64>().unwrap(), j["index"].as_u64().unwrap());
            close(r[1].parse().unwrap(), j["omega"].as_f64().unwrap(), 1e-14);
            close(r[2].parse().unwrap(), j["hz"].as_f64().unwrap(), 1e-14);
            assert_eq!(r[3].parse::<bool>().unwrap(), j["rigid_body"].as_bool().unwrap());
        }
    }
}

#[test]
fn table_shows_every_mode_and_the_completeness_check() {
    let out = ok(&["solve", &model("triple_beam_booster"), "--modes", "12"]);
    let (_, lib) = library_spectrum("triple_beam_booster", Target::Lowest(12));
    assert!(
        out.contains("omega [rad/s]") && out.contains("f [Hz]") && out.contains("rigid body"),
        "{out}"
    );
    for m in &lib.modes {
        let row = out
            .lines()
            .find(|l| l.split_whitespace().next() == Some(&m.index.to_string()))
            .unwrap_or_else(|| panic!("no row for mode {}:\n{out}", m.index));
        assert!(row.contains(&format!("{:.6}", m.omega)), "{row}");
        assert!(row.contains(&format!("{:.6}", m.hz())), "{row}");
        assert!(row.contains(if m.rigid_body { "yes" } else { "no" }), "{row}");
    }
    let check = out
        .lines()
        .find(|l| l.starts_with("check part 1"))
        .expect("a check line");
    assert!(
        check.contains("counts 12 root(s)") && check.contains("found 12: complete"),
        "{check}"
    );
}
