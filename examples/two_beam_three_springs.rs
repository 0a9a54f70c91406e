//! The seed's Sect. 3: a free–free beam and a pinned–pinned beam under tension
//! (`S = 4·EI/L²`), joined by three springs `K = 100·EI/L³` at `ξ₁`, `0.5` and `1 − ξ₁`.
//!
//! - Fig. 8a: `|Δ|` against `ω̄ = (m̄ω²L⁴/EI)^{1/4}` at `ξ₁ = 0.2`, `ω̄ ∈ [1, 12]`, with the
//!   certified roots marked; the first eight `ω̄` are compared with an independent
//!   finite-element model, and the seed's fMin1D search (`N_x0 = 1000`, `ε = 10⁻⁶`) is run
//!   over the same range.
//! - Fig. 8b: the first eight `ω̄` against `ξ₁ = 0, 0.02, …, 0.5`, run as a sweep
//!   ([`mstmm::sweep`]: four spring positions zipped, the modes tracked into branches by the
//!   MAC of their shapes), each mode classified as symmetric or antisymmetric about `x = L/2`
//!   by the sign of `Σ Y(x)·Y(L−x)` over both beams on the tracking grid
//!   ([`mstmm::sweep::StepMode::symmetry`]); every branch must keep its class (modes of one
//!   class cannot cross, so the symmetric/antisymmetric split comes out of the tracking) and
//!   every crossing joins two classes. The sweep's own folder (step files, `sweep.csv`,
//!   `sweep.json`, `sweep.svg`) is `target/examples/two_beam/fig8b_sweep`, whatever `OUT_DIR`.
//!
//! Writes `two_beam_fig8a.svg`, `two_beam_fig8a.csv`, `two_beam_fig8b.svg` and
//! `two_beam_fig8b.csv` into the folder given as the first argument (default
//! `target/examples/two_beam`; the copies in `docs/figures/` were made with
//! `cargo run --release --example two_beam_three_springs docs/figures`).
//!
//! ```text
//! cargo run --release --example two_beam_three_springs [OUT_DIR]
//! ```

use mstmm::output::fmt_sig;
use mstmm::solver::{Solver, Target};
use mstmm::svg::{Chart, Legend, Marker, Series, VLine};
use mstmm::sweep::{self, Combine, EventKind, Parameter, RunOptions, Sweep, TargetSpec};
use mstmm::topology::{AnalysisOptions, Model};
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

const L: f64 = 1.0;
const EI: f64 = 166.67;
const MASS: f64 = 0.78;

/// First eight `ω̄` at `ξ₁ = 0.2` from an independent Hermite-cubic FE model (Richardson
/// extrapolated), the reference of the seed's Sect. 3 case.
const FE_REFERENCE: [f64; 8] = [
    2.849384, 3.601030, 4.748817, 5.380846, 6.755855, 7.933210, 9.675992, 11.103553,
];

/// `ω` (rad/s) of a dimensionless `ω̄`.
fn omega_of(bar: f64) -> f64 {
    bar * bar * (EI / (MASS * L.powi(4))).sqrt()
}

/// `ω̄ = (m̄ω²L⁴/EI)^{1/4}`.
fn bar_of(omega: f64) -> f64 {
    (MASS * omega * omega * L.powi(4) / EI).powf(0.25)
}

/// The model with springs at `ξ₁`, `0.5`, `1 − ξ₁` (all three at mid-span when `ξ₁ = 0.5`).
fn model_json(xi1: f64) -> String {
    let k = 100.0 * EI / L.powi(3);
    let s = 4.0 * EI / (L * L);
    let spring = |name: &str, xi: f64| {
        format!(
            r#"{{"name": "{name}", "stiffness": {k}, "a": {{"beam": "upper", "x": {x}}}, "b": {{"beam": "lower", "x": {x}}}}}"#,
            x = xi * L
        )
    };
    format!(
        r#"{{"name": "two beams, three springs, xi1 = {xi1}",
  "beams": [
    {{"name": "upper", "start": "free", "end": "free",
     "segments": [{{"length": {L}, "EI": {EI}, "mass_per_length": {MASS}}}]}},
    {{"name": "lower", "start": "pinned", "end": "pinned",
     "segments": [{{"length": {L}, "EI": {EI}, "mass_per_length": {MASS}, "axial_force": {s}}}]}}
  ],
  "springs": [{}, {}, {}]}}"#,
        spring("k1", xi1),
        spring("k2", 0.5),
        spring("k3", 1.0 - xi1)
    )
}

/// `(branch, ω̄, symmetry)` of one mode of one step.
type BranchPoint = (usize, f64, f64);

fn solver(xi1: f64) -> Result<Solver, Box<dyn std::error::Error>> {
    Ok(Solver::new(
        Model::from_json(&model_json(xi1))?,
        &AnalysisOptions::default(),
    )?)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out: PathBuf = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/examples/two_beam"));
    std::fs::create_dir_all(&out)?;
    let start = Instant::now();

    // ---- Fig. 8a: |Δ(ω̄)| at ξ₁ = 0.2. -----------------------------------------------------
    let mut s = solver(0.2)?;
    let sizes = mstmm::compiler::compile(&s.analysis)?.parts[0].sizes;
    println!("two beams, three springs (seed Sect. 3), xi1 = 0.2, K = 100 EI/L^3, S = 4 EI/L^2");
    println!(
        "  loops {}, cuts {}, {sizes}",
        s.analysis.loops(),
        s.analysis.parts[0].cuts.len()
    );
    let (bar_lo, bar_hi) = (1.0, 12.0);
    let spectrum = s.solve(Target::UpTo(omega_of(bar_hi)))?;
    let roots: Vec<f64> = spectrum.modes.iter().map(|m| bar_of(m.omega)).collect();
    println!("\n  mode   omega_bar (MSTMM)   omega_bar (FE)   difference   omega [rad/s]");
    for (i, m) in spectrum.modes.iter().enumerate() {
        let fe = FE_REFERENCE.get(i).copied();
        println!(
            "  {:>4}   {:>17.6}   {:>14}   {:>10}   {:>13.6}",
            m.index,
            bar_of(m.omega),
            fe.map(|v| format!("{v:.6}")).unwrap_or_default(),
            fe.map(|v| format!("{:+.1e}", bar_of(m.omega) - v)).unwrap_or_default(),
            m.omega
        );
    }
    for c in &spectrum.checks {
        println!("  {}", mstmm::output::check_line(c));
    }
    let n = 1000;
    let mut grid: Vec<f64> = (0..n)
        .map(|i| bar_lo + (bar_hi - bar_lo) * i as f64 / (n - 1) as f64)
        .collect();
    let grid_csv = grid.clone();
    grid.extend(roots.iter().copied());
    grid.sort_by(f64::total_cmp);
    let part = &mut s.parts[0];
    let log10_det =
        |part: &mut mstmm::solver::PartSolver, bar: f64| part.det(omega_of(bar)).log_abs / std::f64::consts::LN_10;
    let curve: Vec<(f64, f64)> = grid.iter().map(|&b| (b, log10_det(part, b))).collect();
    let mut csv = String::from("omega_bar,omega,abs_det,log10_abs_det\n");
    for &b in &grid_csv {
        let l = log10_det(part, b);
        csv.push_str(&format!("{b},{},{},{l}\n", omega_of(b), 10f64.powf(l)));
    }
    std::fs::write(out.join("two_beam_fig8a.csv"), csv)?;
    let floor = curve
        .iter()
        .map(|p| p.1)
        .filter(|v| v.is_finite())
        .fold(f64::INFINITY, f64::min)
        .floor();
    let chart = Chart {
        title: "Fig. 8a: |Δ| against ω̄, two beams and three springs (ξ₁ = 0.2, K = 100 EI/L³)".into(),
        caption: format!(
            "scaled determinant of the 12 × 12 reduced matrix, {n} grid points; dashed: the {} certified roots",
            roots.len()
        ),
        x_label: "ω̄ = (m̄ω²L⁴/EI)^¼".into(),
        y_label: "|Δ| (log scale)".into(),
        log_y: true,
        series: vec![
            Series {
                name: String::new(),
                color: "#1f77b4".into(),
                points: curve
                    .iter()
                    .map(|&(b, l)| (b, if l.is_finite() { l } else { floor }))
                    .collect(),
                line: true,
                marker: Marker::None,
            },
            Series {
                name: "roots".into(),
                color: "#c0392b".into(),
                points: roots.iter().map(|&b| (b, floor)).collect(),
                line: false,
                marker: Marker::OpenCircle,
            },
        ],
        vlines: roots
            .iter()
            .map(|&b| VLine {
                x: b,
                label: fmt_sig(b, 4),
            })
            .collect(),
        x_range: Some((bar_lo, bar_hi)),
        ..Chart::default()
    };
    std::fs::write(out.join("two_beam_fig8a.svg"), chart.to_svg())?;

    // The seed's fMin1D over the same range: local minima of |Δ|, told apart by the singular
    // value test.
    let minima = s.fmin1d(1, omega_of(bar_lo), omega_of(bar_hi), 1000, 1e-6);
    let found: Vec<String> = minima
        .iter()
        .map(|m| {
            format!(
                "{}{}",
                fmt_sig(bar_of(m.omega), 7),
                if m.is_root { "" } else { " (near miss)" }
            )
        })
        .collect();
    println!(
        "  fMin1D (N_x0 = 1000, eps = 1e-6): {} minima of |Δ| at omega_bar = {}",
        minima.len(),
        found.join(", ")
    );

    // ---- Fig. 8b: the first eight ω̄ against ξ₁, as a sweep. -------------------------------
    let steps = 26;
    let xi: Vec<f64> = (0..steps).map(|k| 0.5 * k as f64 / (steps - 1) as f64).collect();
    let at = |f: &dyn Fn(f64) -> f64| {
        xi.iter()
            .map(|&x| serde_json::Value::from(f(x) * L))
            .collect::<Vec<_>>()
    };
    let parameter = |pointer: &str, values| Parameter {
        pointer: pointer.into(),
        values,
    };
    let sweep = Sweep {
        name: "Fig. 8b: two beams, three springs at xi1, 0.5, 1 - xi1".into(),
        model: serde_json::from_str(&model_json(0.0))?,
        parameters: vec![
            parameter("/springs/0/a/x", at(&|x| x)),
            parameter("/springs/0/b/x", at(&|x| x)),
            parameter("/springs/2/a/x", at(&|x| 1.0 - x)),
            parameter("/springs/2/b/x", at(&|x| 1.0 - x)),
        ],
        combine: Combine::Zip,
        target: TargetSpec::Modes(8),
        points: sweep::DEFAULT_POINTS,
        labels: None,
    };
    let options = RunOptions {
        progress: std::io::stderr().is_terminal(),
        ..RunOptions::default()
    };
    let report = sweep::run(
        &sweep.plan()?,
        &PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/examples/two_beam/fig8b_sweep"),
        &options,
    )?;
    let (result, _) = report.result.ok_or("a sweep without shards has a result")?;
    // (ξ₁, [(branch, ω̄, symmetry)]) per step.
    let mut rows: Vec<(f64, Vec<BranchPoint>)> = Vec::new();
    let mut class: BTreeMap<usize, bool> = BTreeMap::new();
    let mut class_changes = 0;
    let mut csv = String::from("xi1,mode,branch,omega_bar,omega,symmetry,class\n");
    for ((step, tracked), &xi1) in result.steps.iter().zip(&result.tracking.modes).zip(&xi) {
        let mut modes = Vec::new();
        for (m, t) in step.modes.iter().zip(tracked) {
            let sym = m.symmetry();
            if sym.abs() < 0.9 {
                eprintln!(
                    "warning: xi1 = {xi1:.2}, mode {}: symmetry {sym:.3} is neither clearly symmetric nor antisymmetric",
                    m.index
                );
            }
            if *class.entry(t.branch).or_insert(sym >= 0.0) != (sym >= 0.0) {
                class_changes += 1;
                eprintln!(
                    "warning: xi1 = {xi1:.2}: branch {} changes its symmetry class",
                    t.branch
                );
            }
            let name = if sym >= 0.0 { "symmetric" } else { "antisymmetric" };
            csv.push_str(&format!(
                "{xi1},{},{},{},{},{sym},{name}\n",
                m.index,
                t.branch,
                bar_of(m.omega),
                m.omega
            ));
            modes.push((t.branch, bar_of(m.omega), sym));
        }
        rows.push((xi1, modes));
    }
    std::fs::write(out.join("two_beam_fig8b.csv"), csv)?;
    let events = &result.tracking.events;
    let mixed_crossings = events
        .iter()
        .filter(|e| e.kind == EventKind::Crossing && class[&e.branches[0]] != class[&e.branches[1]])
        .count();
    let crossings = events.iter().filter(|e| e.kind == EventKind::Crossing).count();

    // One curve per branch, coloured by its class; crossings marked.
    let mut series = Vec::new();
    let mut named = [false, false];
    for (&b, &sym) in &class {
        let (name, color, marker) = if sym {
            ("symmetric", "#1f77b4", Marker::Circle)
        } else {
            ("antisymmetric", "#d62728", Marker::OpenTriangle)
        };
        let first = !named[sym as usize];
        named[sym as usize] = true;
        series.push(Series {
            name: if first { name.to_string() } else { String::new() },
            color: color.to_string(),
            points: rows
                .iter()
                .filter_map(|(x, m)| m.iter().find(|p| p.0 == b).map(|p| (*x, p.1)))
                .collect(),
            line: true,
            marker,
        });
    }
    let bar_at = |b: usize, s: usize| rows[s].1.iter().find(|p| p.0 == b).map(|p| p.1);
    let marks: Vec<(f64, f64)> = events
        .iter()
        .filter(|e| e.kind == EventKind::Crossing)
        .filter_map(|e| {
            let [s0, s1] = e.steps;
            let [a, b] = e.branches;
            let (a0, b0, a1, b1) = (bar_at(a, s0)?, bar_at(b, s0)?, bar_at(a, s1)?, bar_at(b, s1)?);
            let t = (a0 - b0) / ((a0 - b0) - (a1 - b1));
            Some((xi[s0] + t * (xi[s1] - xi[s0]), a0 + t * (a1 - a0)))
        })
        .collect();
    series.push(Series {
        name: "crossing".into(),
        color: "#000000".into(),
        points: marks,
        line: false,
        marker: Marker::OpenCircle,
    });
    let veer_marks: Vec<(f64, f64)> = events
        .iter()
        .filter(|e| e.kind == EventKind::Veering)
        .flat_map(|e| e.branches.map(|b| bar_at(b, e.step).map(|w| (xi[e.step], w))))
        .flatten()
        .collect();
    if !veer_marks.is_empty() {
        series.push(Series {
            name: "veering (smallest gap)".into(),
            color: "#000000".into(),
            points: veer_marks,
            line: false,
            marker: Marker::Square,
        });
    }
    let chart = Chart {
        title: "Fig. 8b: the first eight ω̄ against the spring position ξ₁ (springs at ξ₁, 0.5, 1 − ξ₁)".into(),
        caption: "free–free beam over a pinned–pinned beam under tension S = 4EI/L², K = 100 EI/L³; branches tracked by MAC, class from ΣY(x)Y(L−x)"
            .into(),
        x_label: "ξ₁ = x₁/L".into(),
        y_label: "ω̄ = (m̄ω²L⁴/EI)^¼".into(),
        series,
        x_range: Some((0.0, 0.5)),
        y_range: Some((0.0, 12.5)),
        legend: Legend::BottomLeft,
        height: 560.0,
        ..Chart::default()
    };
    std::fs::write(out.join("two_beam_fig8b.svg"), chart.to_svg())?;
    let fmt_row = |m: &[BranchPoint]| {
        m.iter()
            .map(|(_, b, s)| format!("{:.4}{}", b, if *s >= 0.0 { "s" } else { "a" }))
            .collect::<Vec<_>>()
            .join(" ")
    };
    println!(
        "\n  Fig. 8b sweep: {steps} values of xi1 in [0, 0.5], 8 modes each (s symmetric, a antisymmetric), {} branches",
        result.tracking.branches
    );
    println!("    xi1 = 0.0: {}", fmt_row(&rows[0].1));
    println!("    xi1 = 0.5: {}", fmt_row(&rows[rows.len() - 1].1));
    println!(
        "    every branch keeps its class: {}; crossings {crossings}, all between the classes: {}; veerings {}",
        if class_changes == 0 { "yes" } else { "NO" },
        if mixed_crossings == crossings { "yes" } else { "NO" },
        events.iter().filter(|e| e.kind == EventKind::Veering).count()
    );
    println!(
        "\n  wrote two_beam_fig8a.svg, two_beam_fig8a.csv, two_beam_fig8b.svg, two_beam_fig8b.csv into {} ({:.2} s)",
        out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
