//! Benchmark (not a test): how the cost of `Solver::solve` grows with the modes asked, the
//! segments per beam and the boosters on the core, each point against a sparse shift-invert
//! Lanczos/Arnoldi FE solve of the same model (`mstmm-fem` on faer, Richardson pair) at equal
//! accuracy, measured in the same run. Prints Markdown tables; with `MSTMM_BENCH_SVG=DIR`
//! also writes the three scaling plots as SVG into `DIR`. Asserts nothing about speed.
//!
//! Run (release profile): `cargo bench -p mstmm-solver --bench scaling`.
//! `MSTMM_BENCH_QUICK=1` skips the FE baselines (MSTMM only); `MSTMM_BENCH_ONLY=modes,segments`
//! runs only the tables named (`modes`, `segments`, `boosters`, `shapes`: the booster's lowest
//! 20 with and without their mode shapes).

use mstmm_fem::{frequencies_with_error, FeOptions, Mesh, Modes};
use mstmm_solver::{Solver, Spectrum, Target};
use mstmm_testkit::bench::time;
use mstmm_testkit::boosters::core_with_boosters;
use mstmm_testkit::fe::fe_model;
use mstmm_testkit::models::BOOSTER_JSON;
use mstmm_topology::model::SegmentSpec;
use mstmm_topology::{AnalysisOptions, Model, ValidModel};
use std::time::Duration;

/// The accuracy the FE baseline is refined to (relative, worst flexible mode against MSTMM).
const GOAL: f64 = 1e-8;

/// One measured point.
struct Point {
    label: String,
    /// The abscissa of the plot (modes, segments per beam, boosters).
    x: f64,
    modes: usize,
    flexible_roots: usize,
    /// Median wall time of `solve` (s).
    t_solve: f64,
    reps: usize,
    real_per_root: f64,
    complex_per_root: f64,
    worst_error: f64,
    /// FE baseline: time (s), DOFs of the fine mesh, worst relative difference from MSTMM.
    fe: Option<(f64, usize, f64)>,
}

fn valid(json: &str) -> ValidModel {
    Model::from_json(json).expect("a valid model")
}

/// `model` with every segment split into `k` equal sub-segments.
fn split(model: &ValidModel, k: usize) -> ValidModel {
    let mut spec: Model = model.spec.clone();
    for beam in &mut spec.beams {
        beam.segments = beam
            .segments
            .iter()
            .flat_map(|s| {
                (0..k).map(move |_| SegmentSpec {
                    length: s.length / k as f64,
                    ..s.clone()
                })
            })
            .collect();
    }
    spec.validate().expect("the split model is valid")
}

fn solve(model: &ValidModel, modes: usize) -> Spectrum {
    let mut solver = Solver::new(model.clone(), &AnalysisOptions::default()).expect("compiles");
    solver.solve(Target::Lowest(modes)).expect("solves")
}

/// The FE baseline: the Richardson pair `h, h/2` with `h` halved from 1 m until the worst
/// flexible mode agrees with `reference` to [`GOAL`] (or has stopped improving); the time of
/// the first mesh that does.
fn fe_baseline(model: &ValidModel, reference: &Spectrum) -> (f64, usize, f64) {
    let fe = fe_model(model);
    let n = reference.modes.len();
    let mut h = 1.0;
    let mut best = (f64::INFINITY, 0, f64::INFINITY);
    for _ in 0..6 {
        let opts = FeOptions {
            mesh: Mesh::MaxElementLength(h),
            modes: Modes::Lowest(n),
        };
        let (t, _, out) = time(3, Duration::from_millis(300), || frequencies_with_error(&fe, &opts));
        let Ok(est) = out else {
            h *= 0.5;
            continue;
        };
        let worst = reference
            .modes
            .iter()
            .zip(&est.omegas())
            .filter(|(m, _)| !m.rigid_body)
            .map(|(m, w)| (m.omega - w).abs() / m.omega)
            .fold(0.0_f64, f64::max);
        let dofs = est.fine.dofs;
        if worst <= GOAL {
            return (t, dofs, worst);
        }
        if worst >= best.2 {
            return best;
        }
        best = (t, dofs, worst);
        h *= 0.5;
    }
    best
}

fn measure(label: String, x: f64, model: &ValidModel, modes: usize, with_fe: bool) -> Point {
    let (t_solve, reps, spectrum) = time(5, Duration::from_millis(1500), || solve(model, modes));
    let flexible_roots = spectrum.modes.iter().filter(|m| !m.rigid_body && m.copy == 0).count();
    let worst_error = spectrum
        .modes
        .iter()
        .filter(|m| !m.rigid_body)
        .map(|m| m.error / m.omega)
        .fold(0.0_f64, f64::max);
    let fe = with_fe.then(|| fe_baseline(model, &spectrum));
    Point {
        label,
        x,
        modes,
        flexible_roots,
        t_solve,
        reps,
        real_per_root: spectrum.real_evaluations as f64 / flexible_roots.max(1) as f64,
        complex_per_root: spectrum.complex_evaluations as f64 / flexible_roots.max(1) as f64,
        worst_error,
        fe,
    }
}

/// The booster's lowest 20: `solve` alone against `solve` and every mode's shape at 201 points
/// per beam (what `mstmm modes --modes 20 --points 201` computes, without writing the files).
fn shapes_against_solve(booster: &ValidModel) {
    let (t_solve, reps_solve, _) = time(10, Duration::from_millis(1500), || solve(booster, 20));
    let (t_both, reps_both, shapes) = time(5, Duration::from_millis(3000), || {
        let mut solver = Solver::new(booster.clone(), &AnalysisOptions::default()).expect("compiles");
        let spectrum = solver.solve(Target::Lowest(20)).expect("solves");
        spectrum
            .modes
            .iter()
            .map(|m| solver.mode_shape(m, 201).expect("a shape"))
            .count()
    });
    println!("\n### Mode shapes (the booster's lowest 20, 201 points per beam)\n");
    println!("| `solve` (median, reps) | `solve` + {shapes} shapes (median, reps) | ratio |");
    println!("|---|---|---|");
    println!(
        "| {:.2} ms ({reps_solve}) | {:.2} ms ({reps_both}) | {:.1} |",
        t_solve * 1e3,
        t_both * 1e3,
        t_both / t_solve
    );
}

fn table(title: &str, points: &[Point]) {
    if points.is_empty() {
        return;
    }
    println!("\n### {title}\n");
    println!("| model | modes | distinct flexible roots | `solve` (median, reps) | real Δ / root | complex Δ / root | largest own error | FE pair at 1e-8: time, DOFs, worst | FE / MSTMM |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for p in points {
        let (fe, ratio) = match p.fe {
            Some((t, dofs, w)) => (
                format!("{:.1} ms, {dofs}, {w:.1e}", t * 1e3),
                format!("{:.1}", t / p.t_solve),
            ),
            None => ("—".into(), "—".into()),
        };
        println!(
            "| {} | {} | {} | {:.2} ms ({}) | {:.1} | {:.1} | {:.1e} | {fe} | {ratio} |",
            p.label,
            p.modes,
            p.flexible_roots,
            p.t_solve * 1e3,
            p.reps,
            p.real_per_root,
            p.complex_per_root,
            p.worst_error
        );
    }
}

fn main() {
    let quick = std::env::var_os("MSTMM_BENCH_QUICK").is_some();
    let only = std::env::var("MSTMM_BENCH_ONLY").unwrap_or_default();
    let run = |table: &str| only.is_empty() || only.split(',').any(|t| t == table);
    let booster = valid(BOOSTER_JSON);

    let mut by_modes = Vec::new();
    for n in [10, 20, 50, 100, 200].into_iter().filter(|_| run("modes")) {
        by_modes.push(measure(
            format!("booster, lowest {n}"),
            n as f64,
            &booster,
            n,
            !quick && n <= 100,
        ));
    }
    table("Modes asked (the seed's booster)", &by_modes);

    let mut by_segments = Vec::new();
    for k in [1, 3, 10, 30].into_iter().filter(|_| run("segments")) {
        let m = split(&booster, k);
        let per_beam = m.spec.beams.iter().map(|b| b.segments.len()).sum::<usize>() as f64 / 3.0;
        by_segments.push(measure(
            format!("booster, segments × {k}"),
            per_beam,
            &m,
            20,
            !quick && k <= 10,
        ));
    }
    table(
        "Segments per beam (the booster, every segment split; lowest 20)",
        &by_segments,
    );

    let mut by_boosters = Vec::new();
    for n in [2, 4, 8, 16].into_iter().filter(|_| run("boosters")) {
        let m = valid(&core_with_boosters(n, true, 0.0));
        by_boosters.push(measure(
            format!("core + {n} identical boosters"),
            n as f64,
            &m,
            50,
            !quick,
        ));
    }
    table("Boosters on the core (identical, thrust; lowest 50)", &by_boosters);

    if run("shapes") {
        shapes_against_solve(&booster);
    }

    if let Some(dir) = std::env::var_os("MSTMM_BENCH_SVG") {
        let dir = std::path::PathBuf::from(dir);
        std::fs::create_dir_all(&dir).expect("the SVG directory");
        for (file, label, points) in [
            ("time-vs-modes.svg", "modes asked (booster)", &by_modes),
            (
                "time-vs-segments.svg",
                "segments per beam (booster, lowest 20)",
                &by_segments,
            ),
            ("time-vs-boosters.svg", "boosters on the core (lowest 50)", &by_boosters),
        ] {
            // A table not run (`MSTMM_BENCH_ONLY`) keeps its plot.
            if !points.is_empty() {
                plot::write(&dir.join(file), label, points);
            }
        }
        println!("\nplots written to {}", dir.display());
    }
}

mod plot {
    use super::Point;
    use plotters::prelude::*;
    use std::path::Path;

    /// Log-log plot of MSTMM's and the FE baseline's times against `p.x`.
    pub fn write(path: &Path, x_label: &str, points: &[Point]) {
        let ms = |t: f64| t * 1e3;
        let xs: Vec<f64> = points.iter().map(|p| p.x).collect();
        let mut ys: Vec<f64> = points.iter().map(|p| ms(p.t_solve)).collect();
        ys.extend(points.iter().filter_map(|p| p.fe.map(|f| ms(f.0))));
        let (x0, x1) = (
            xs.iter().copied().fold(f64::INFINITY, f64::min),
            xs.iter().copied().fold(0.0, f64::max),
        );
        let (y0, y1) = (
            ys.iter().copied().fold(f64::INFINITY, f64::min),
            ys.iter().copied().fold(0.0, f64::max),
        );
        let root = SVGBackend::new(path, (640, 420)).into_drawing_area();
        root.fill(&WHITE).expect("draw");
        let mut chart = ChartBuilder::on(&root)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d((0.8 * x0..1.25 * x1).log_scale(), (0.5 * y0..2.0 * y1).log_scale())
            .expect("chart");
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc("time (ms)")
            .draw()
            .expect("mesh");
        let mstmm: Vec<(f64, f64)> = points.iter().map(|p| (p.x, ms(p.t_solve))).collect();
        chart
            .draw_series(LineSeries::new(mstmm.clone(), BLUE.stroke_width(2)))
            .expect("series")
            .label("MSTMM Solver::solve")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        chart
            .draw_series(mstmm.iter().map(|&p| Circle::new(p, 3, BLUE.filled())))
            .expect("points");
        let fe: Vec<(f64, f64)> = points.iter().filter_map(|p| p.fe.map(|f| (p.x, ms(f.0)))).collect();
        if !fe.is_empty() {
            chart
                .draw_series(LineSeries::new(fe.clone(), RED.stroke_width(2)))
                .expect("series")
                .label("FE shift-invert Lanczos pair at 1e-8")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
            chart
                .draw_series(fe.iter().map(|&p| Circle::new(p, 3, RED.filled())))
                .expect("points");
        }
        chart
            .configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE)
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .expect("legend");
        root.present().expect("write the SVG");
    }
}
