//! `mstmm modes`: one CSV per mode (beam,x,Y,Theta,M,Q) matching the library's mode shapes,
//! and one SVG figure that parses as SVG, has one panel per mode whose title carries the
//! frequency in Hz and rad/s, labels every beam and draws every spring.

mod common;

use common::{close, library_spectrum, model, ok, scratch, svg_count, svg_texts, MODELS};
use mstmm::output::fmt_sig;
use mstmm::solver::Target;

/// `mstmm modes <example model> --out <dir> <rest>`: its standard output.
fn modes(name: &str, dir: &std::path::Path, rest: &[&str]) -> String {
    let (model, dir) = (model(name), dir.to_str().unwrap());
    let args: Vec<&str> = ["modes", &model, "--out", dir].iter().chain(rest).copied().collect();
    ok(&args)
}

#[test]
fn csv_and_svg_for_both_models() {
    for name in MODELS {
        let dir = scratch(&format!("modes_{name}"));
        let out = modes(name, &dir, &["--modes", "5", "--points", "41"]);
        let (mut solver, lib) = library_spectrum(name, Target::Lowest(5));
        assert!(out.contains("modes.svg"), "{out}");
        for m in &lib.modes {
            let file = dir.join(format!("mode_{:02}.csv", m.index));
            assert!(out.contains(&file.display().to_string()), "{out}");
            let csv = std::fs::read_to_string(&file).unwrap();
            let mut lines = csv.lines();
            assert_eq!(lines.next(), Some("beam,x,Y,Theta,M,Q"));
            let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
            let shape = solver.mode_shape(m, 41).unwrap();
            let expected: Vec<(String, f64, f64)> = shape
                .beams
                .iter()
                .flat_map(|b| b.x.iter().zip(&b.y).map(|(&x, &y)| (b.beam.clone(), x, y)))
                .collect();
            assert_eq!(rows.len(), expected.len(), "{name} mode {}", m.index);
            let peak = expected.iter().map(|e| e.2.abs()).fold(0.0, f64::max);
            for (r, (beam, x, y)) in rows.iter().zip(&expected) {
                assert_eq!(r.len(), 6);
                assert_eq!(r[0], beam);
                close(r[1].parse().unwrap(), *x, 1e-12);
                let got: f64 = r[2].parse().unwrap();
                assert!(
                    (got - y).abs() <= 1e-9 * peak,
                    "{name} mode {} {beam} x={x}: {got} vs {y}",
                    m.index
                );
            }
        }
        // The figure.
        let svg = std::fs::read_to_string(dir.join("modes.svg")).unwrap();
        let titles = svg_texts(&svg, "panel-title");
        assert_eq!(titles.len(), lib.modes.len());
        for (t, m) in titles.iter().zip(&lib.modes) {
            assert!(t.starts_with(&format!("Mode {}", m.index)), "{t}");
            assert!(t.contains(&format!("{} Hz", fmt_sig(m.hz(), 5))), "{t}");
            assert!(t.contains(&format!("{} rad/s", fmt_sig(m.omega, 5))), "{t}");
            assert_eq!(t.contains("rigid body"), m.rigid_body, "{t}");
        }
        let labels = svg_texts(&svg, "beam-label");
        let model_beams = &solver.analysis.model.beams;
        assert_eq!(labels.len(), model_beams.len() * lib.modes.len());
        for b in model_beams {
            assert!(labels.contains(&b.name), "label {}", b.name);
        }
        assert_eq!(
            svg_count(&svg, "spring"),
            solver.analysis.model.springs.len() * lib.modes.len()
        );
        assert_eq!(svg_count(&svg, "undeformed"), model_beams.len() * lib.modes.len());
        // The frequency list.
        let list = std::fs::read_to_string(dir.join("modes.csv")).unwrap();
        assert_eq!(list.lines().count(), 1 + lib.modes.len());
    }
}

#[test]
fn booster_figure_has_twelve_panels() {
    let dir = scratch("modes_booster_12");
    modes("triple_beam_booster", &dir, &["--modes", "12"]);
    let svg = std::fs::read_to_string(dir.join("modes.svg")).unwrap();
    let titles = svg_texts(&svg, "panel-title");
    assert_eq!(titles.len(), 12);
    assert!(titles[0].contains("rigid body") && titles[1].contains("rigid body") && !titles[2].contains("rigid"));
    assert!(dir.join("mode_12.csv").exists());
}

#[test]
fn json_holds_the_same_shapes_as_the_csv_files() {
    let name = "two_beam_three_springs";
    let dir = scratch("modes_json");
    let out = modes(name, &dir, &["--modes", "3", "--points", "21", "--json"]);
    assert!(out.contains("modes.json"), "{out}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("modes.json")).unwrap()).unwrap();
    let (_, lib) = library_spectrum(name, Target::Lowest(3));
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 3);
    for (j, m) in modes.iter().zip(&lib.modes) {
        assert_eq!(j["mode"]["index"].as_u64().unwrap() as usize, m.index);
        close(j["mode"]["omega"].as_f64().unwrap(), m.omega, 1e-14);
        assert_eq!(j["mode"]["stability"], "stable");
        // The CSV of the same run, row by row.
        let csv = std::fs::read_to_string(dir.join(format!("mode_{:02}.csv", m.index))).unwrap();
        let rows: Vec<Vec<f64>> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').skip(1).map(|c| c.parse().unwrap()).collect())
            .collect();
        let beams = j["shape"]["beams"].as_array().unwrap();
        let mut k = 0;
        for b in beams {
            let col = |c: &str| {
                b[c].as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect::<Vec<_>>()
            };
            let (x, y, t, mm, q) = (col("x"), col("y"), col("theta"), col("m"), col("q"));
            for i in 0..x.len() {
                assert_eq!(rows[k], vec![x[i], y[i], t[i], mm[i], q[i]]);
                k += 1;
            }
        }
        assert_eq!(k, rows.len());
    }
}
