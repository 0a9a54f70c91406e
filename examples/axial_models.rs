//! The three axial-load models (`"axial_model"`: `inertial`, `seed`, `dead`; issue 19) side by
//! side:
//!
//! - the booster (`examples/models/triple_beam_booster.json`, which sets `"seed"`) under each
//!   model: the solver's result (or its refusal), the MSTMM frequencies as the sign changes of
//!   the reduced determinant (condensed evaluator, a 0.005 rad/s grid, bisection), the FE
//!   oracle's (Richardson, 16 elements per piece), and the roots at `ω² < 0`;
//! - the uniform free–free beam (`EI = m̄ = L = 1`, 200 equal segments) under a follower thrust
//!   `P` at its tail (Beal 1965): its two lowest flexible frequencies against `P` under the
//!   inertial and the seed's model, with the continuous solution (power series) as markers.
//!
//! Writes `beal_follower.svg` into the folder given as the first argument (default
//! `target/examples/axial_models`; the copy in `docs/figures/` was made with
//! `cargo run --release --example axial_models docs/figures`).

use mstmm::compiler::{compile, Stage};
use mstmm::elements::Complex;
use mstmm::solver::{Solver, Target};
use mstmm::svg::{Chart, Legend, Marker, Series};
use mstmm::topology::{analyse, AnalysisOptions, Model, ValidModel};
use mstmm_fem::{frequencies_with_error, FeOptions};
use mstmm_testkit::fe::fe_model;
use mstmm_testkit::roots::sign_changes;
use mstmm_testkit::spectra::beal_determinant;
use std::path::PathBuf;

/// The MSTMM frequencies of a single-part model below `omega_max` (sign changes of the reduced
/// determinant), and its roots at `ω² ∈ (−z_max, 0)` (the determinant on the negative axis).
fn mstmm_roots(model: &ValidModel, omega_max: f64, steps: usize, z_max: f64) -> (Vec<f64>, Vec<f64>) {
    let a = analyse(model.clone(), &AnalysisOptions::default()).expect("valid model");
    let c = compile(&a).expect("compiles");
    let mut ev = c.parts[0].evaluator::<f64>();
    let mut det = |w: f64| {
        let mut u = ev.evaluate(w * w, Stage::Reduced).clone();
        for mut r in u.row_iter_mut() {
            let n = r.norm();
            r /= n;
        }
        u.determinant()
    };
    let positive = sign_changes(&mut det, 1e-3 * omega_max, omega_max, steps, usize::MAX);
    let mut evc = c.parts[0].evaluator::<Complex<f64>>();
    let mut neg = |t: f64| {
        let mut u = evc.evaluate(Complex::new(-t.exp(), 0.0), Stage::Reduced).clone();
        for mut r in u.row_iter_mut() {
            let n = r.norm();
            r /= Complex::new(n, 0.0);
        }
        u.determinant().re
    };
    let negative = sign_changes(&mut neg, (1e-8 * z_max).ln(), z_max.ln(), 2000, usize::MAX)
        .into_iter()
        .map(|t| -t.exp())
        .collect();
    (positive, negative)
}

/// The free–free Beal beam: `n` equal segments, thrust `p`.
fn beal(p: f64, n: usize, axial_model: &str) -> ValidModel {
    let seg = format!(r#"{{"length": {}, "EI": 1.0, "mass_per_length": 1.0}}"#, 1.0 / n as f64);
    let segs = vec![seg; n].join(", ");
    Model::from_json(&format!(
        r#"{{"axial_model": "{axial_model}", "beams": [{{"name": "beam", "start": "free", "end": "free",
            "thrust": {p}, "segments": [{segs}]}}]}}"#
    ))
    .expect("valid model")
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "target/examples/axial_models".into()),
    );
    std::fs::create_dir_all(&out)?;

    // ---- The booster under the three models.
    let text = std::fs::read_to_string("examples/models/triple_beam_booster.json")?;
    let n_modes = 12;
    let mut columns = Vec::new();
    for axial in ["seed", "inertial", "dead"] {
        let json = text.replace(r#""axial_model": "seed""#, &format!(r#""axial_model": "{axial}""#));
        let model = Model::from_json(&json)?;
        let solver = Solver::new(model.clone(), &AnalysisOptions::default())?.solve(Target::Lowest(n_modes));
        let (pos, neg) = mstmm_roots(&model, 180.0, 36_000, 100.0);
        let fe = frequencies_with_error(&fe_model(&model), &FeOptions::lowest(n_modes + 2, 12))?;
        println!("booster, axial model {axial}:");
        match &solver {
            Ok(sp) => println!(
                "  solver: {} modes, {} rigid-body",
                sp.modes.len(),
                sp.modes.iter().filter(|m| m.rigid_body).count()
            ),
            Err(e) => println!("  solver: refused: {e}"),
        }
        println!(
            "  MSTMM roots at ω² < 0: {neg:?}; FE non-real or negative eigenvalues: {:?}",
            fe.non_real
        );
        columns.push((axial, solver.ok(), pos, neg, fe));
    }
    println!("\n| flexible mode | seed: solver | inertial: MSTMM | inertial: FE | dead: MSTMM | dead: FE |");
    println!("|---:|---:|---:|---:|---:|---:|");
    let fmt = |v: Option<f64>| v.map_or("–".to_string(), |w| format!("{w:.4}"));
    let seed = columns[0].1.as_ref().expect("the seed's booster is solved");
    let seed_flex: Vec<f64> = seed.modes.iter().filter(|m| !m.rigid_body).map(|m| m.omega).collect();
    let fe_flex = |c: usize| -> Vec<f64> {
        columns[c]
            .4
            .modes
            .iter()
            .map(|m| m.omega)
            .filter(|&w| w > 0.0)
            .collect()
    };
    let (fi, fd) = (fe_flex(1), fe_flex(2));
    for k in 0..n_modes - 2 {
        println!(
            "| {} | {} | {} | {} | {} | {} |",
            k + 1,
            fmt(seed_flex.get(k).copied()),
            fmt(columns[1].2.get(k).copied()),
            fmt(fi.get(k).copied()),
            fmt(columns[2].2.get(k).copied()),
            fmt(fd.get(k).copied())
        );
    }

    // ---- Beal's beam: ω₁, ω₂ against P.
    let n = 200;
    let mut series = Vec::new();
    for (axial, color, pmax) in [("inertial", "#1f77b4", 108.0), ("seed", "#c0392b", 108.0)] {
        let mut m1 = Vec::new();
        let mut m2 = Vec::new();
        let mut p = 0.0;
        while p <= pmax + 1e-9 {
            let (pos, _) = mstmm_roots(&beal(p, n, axial), 80.0, 1600, 1.0);
            if pos.len() >= 2 {
                m1.push((p, pos[0]));
                m2.push((p, pos[1]));
            }
            p += 2.0;
        }
        println!(
            "\nBeal beam, {axial}, {n} segments: P = 0: {:.4}, {:.4}; P = {}: {:.4}, {:.4}",
            m1[0].1,
            m2[0].1,
            m1.last().unwrap().0,
            m1.last().unwrap().1,
            m2.last().unwrap().1
        );
        for (name, pts) in [(format!("{axial}, mode 1"), m1), (format!("{axial}, mode 2"), m2)] {
            series.push(Series {
                name,
                color: color.into(),
                points: pts,
                line: true,
                marker: Marker::None,
            });
        }
    }
    let mut cont = Vec::new();
    for i in 0..=10 {
        let p = 10.0 * i as f64;
        for w in sign_changes(&mut |w| beal_determinant(w, p), 1.0, 80.0, 1600, 2) {
            cont.push((p, w));
        }
    }
    series.push(Series {
        name: "continuous (power series)".into(),
        color: "#222222".into(),
        points: cont,
        line: false,
        marker: Marker::OpenCircle,
    });
    let chart = Chart {
        title: "Free–free beam under follower thrust P (Beal): the two lowest flexible frequencies".into(),
        caption: format!(
            "EI = m̄ = L = 1, {n} equal segments, S per Eq. 6; inertial: V continuous, follower at the tail; seed: Q continuous"
        ),
        x_label: "P·L²/EI".into(),
        y_label: "ω·√(m̄L⁴/EI)".into(),
        series,
        x_range: Some((0.0, 110.0)),
        y_range: Some((0.0, 65.0)),
        legend: Legend::BottomLeft,
        ..Chart::default()
    };
    std::fs::write(out.join("beal_follower.svg"), chart.to_svg())?;
    println!("\nwrote {}", out.join("beal_follower.svg").display());
    Ok(())
}
