//! `mstmm solve --json` and `--summary` with modal quantities and stations, against the
//! closed-form cantilever (effective masses `4σ²/(βL)²·mL` and `12/(βL)⁴·mL³/3` about the
//! clamp, the mode shape at a station), and the errors of a bad `--reference`.

mod common;

use common::{fails, ok, scratch};
use mstmm_testkit::spectra::{cantilever_beta as beta, cantilever_sigma as sigma};
use serde_json::Value;

const L: f64 = 2.0;
const EI: f64 = 3.0e4;
const M: f64 = 5.0;

/// A uniform cantilever in two segments with two stations, written to test `test`'s scratch file.
fn cantilever(test: &str) -> String {
    // One folder per test: the tests run in parallel and `scratch` empties its folder.
    let dir = scratch(&format!("modal_cantilever_{test}"));
    let text = format!(
        r#"{{"name": "cantilever", "beams": [{{"name": "b", "start": "clamped", "end": "free",
            "segments": [{{"length": {h}, "EI": {EI}, "mass_per_length": {M}}},
                         {{"length": {h}, "EI": {EI}, "mass_per_length": {M}}}]}}],
            "stations": [{{"name": "mid", "beam": "b", "x": 0.61}}, {{"name": "tip", "beam": "b", "x": {L}}}]}}"#,
        h = L / 2.0
    );
    let path = dir.join("cantilever.json");
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn solve_json_reports_the_closed_form_cantilevers_modal_quantities() {
    let p = cantilever("json");
    let v: Value = serde_json::from_str(&ok(&["solve", &p, "--modes", "5", "--json", "--reference", "b:0"])).unwrap();
    let r = &v["modal_reference"];
    assert_eq!(r["reference"], "b:0");
    assert!((r["total_mass"].as_f64().unwrap() - M * L).abs() < 1e-12);
    assert!((r["inertia"].as_f64().unwrap() - M * L.powi(3) / 3.0).abs() < 1e-9);
    assert!((r["centre_of_mass"].as_f64().unwrap() - L / 2.0).abs() < 1e-12);
    assert_eq!(r["consistent"], true);
    let mut cum = 0.0;
    for (i, mode) in v["modes"].as_array().unwrap().iter().enumerate() {
        let n = i + 1;
        let bl = beta(n);
        let modal = &mode["modal"];
        let f = |k: &str, q: &str| modal[k][q].as_f64().unwrap();
        let eff_t = 4.0 * sigma(bl).powi(2) / (bl * bl) * M * L;
        let eff_r = 12.0 / bl.powi(4) * M * L.powi(3) / 3.0;
        assert!(
            (f("effective_mass", "translation") - eff_t).abs() < 1e-9 * M * L,
            "mode {n}"
        );
        assert!((f("effective_mass", "rotation") - eff_r).abs() < 1e-9 * M * L.powi(3));
        cum += eff_t / (M * L);
        assert!((f("cumulative", "translation") - cum).abs() < 1e-9);
        assert!((modal["generalized_mass"].as_f64().unwrap() - 1.0).abs() < 1e-9);
        let w = mode["omega"].as_f64().unwrap();
        assert!((modal["generalized_stiffness"].as_f64().unwrap() / (w * w) - 1.0).abs() < 1e-8);
        assert!((modal["energy"]["kinetic"]["b"].as_f64().unwrap() - 1.0).abs() < 1e-15);
        // The tip station: |φ(L)| = 2/√(mL) for every cantilever mode (closed form).
        let tip = &mode["stations"]["tip"];
        assert!(
            (tip["Y"].as_f64().unwrap().abs() - 2.0 / (M * L).sqrt()).abs() < 1e-8,
            "mode {n}: {tip}"
        );
        assert!(tip["M"].as_f64().unwrap().abs() < 1e-6 * EI && tip["Q"].as_f64().unwrap().abs() < 1e-6 * EI);
        for k in ["Y", "Theta", "M", "Q"] {
            assert!(mode["stations"]["mid"][k].is_f64());
        }
    }
}

#[test]
fn summary_prints_effective_masses_cumulative_percentages_and_station_slopes() {
    let p = cantilever("summary");
    let s = ok(&["solve", &p, "--modes", "3", "--summary", "--reference", "b:0"]);
    assert!(
        s.contains("effective masses: translation of 10.0000 kg, rotation about b:0 (z = 0 m) of 13.3333 kg·m²"),
        "{s}"
    );
    assert!(s.contains("Θ mid") && s.contains("Θ tip"), "{s}");
    // Mode 1's row: cum % of the translation is 100·4σ²/(βL)² = 61.3076 %.
    let b1 = beta(1);
    let pct = 100.0 * 4.0 * sigma(b1).powi(2) / (b1 * b1);
    let row = s
        .lines()
        .skip_while(|l| !l.contains("m_t [kg]"))
        .nth(1)
        .unwrap_or_else(|| panic!("{s}"));
    let cols: Vec<f64> = row.split_whitespace().map(|c| c.parse().unwrap()).collect();
    assert_eq!(cols[0], 1.0);
    assert!((cols[3] - pct).abs() < 1e-4, "{row}: {pct}");
    assert!((cols[6] - 1.0).abs() < 1e-8, "{row}: K/ω²m");
    // The tip slope: |φ'(L)| closed form.
    let bl = b1;
    let (b, sg) = (bl / L, sigma(bl));
    let slope = (b * (bl.sinh() + bl.sin() - sg * (bl.cosh() - bl.cos()))).abs() / (M * L).sqrt();
    assert!((cols[8].abs() - slope).abs() < 2e-6 * slope, "{row}: {slope}"); // 7 digits printed
}

#[test]
fn a_bad_reference_is_refused_naming_it() {
    let p = cantilever("reference");
    for (output, reference, says) in [
        ("--json", "b", "BEAM:X"),
        ("--json", "b:far", "`far`"),
        ("--summary", "c:0", "unknown beam `c`"),
        ("--summary", "b:3", "outside beam `b`"),
    ] {
        fails(
            &["solve", &p, output, "--reference", reference],
            2,
            &["--reference", says],
        );
    }
    fails(&["solve", &p, "--summary", "--json"], 2, &["--json"]);
}

#[test]
fn an_unstable_mode_has_no_modal_quantities() {
    // A pinned column at 1.5 times its Euler load: mode 1 diverges.
    let s = -1.5 * std::f64::consts::PI.powi(2);
    let dir = scratch("modal_unstable");
    let path = dir.join("column.json");
    std::fs::write(
        &path,
        format!(
            r#"{{"beams": [{{"name": "c", "start": "pinned", "end": "pinned",
            "segments": [{{"length": 1.0, "EI": 1.0, "mass_per_length": 1.0, "axial_force": {s}}}]}}]}}"#
        ),
    )
    .unwrap();
    let r = common::mstmm(&["solve", path.to_str().unwrap(), "--modes", "2", "--json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["modes"][0]["stability"], "divergence");
    assert!(v["modes"][0]["modal"].is_null() && v["modes"][0]["stations"].is_null());
    // Mode 2, stable: a unit generalised mass.
    assert!((v["modes"][1]["modal"]["generalized_mass"].as_f64().unwrap() - 1.0).abs() < 1e-9);
}
