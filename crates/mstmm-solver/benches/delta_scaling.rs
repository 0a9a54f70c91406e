//! Benchmark (not a test): the cost of one characteristic-determinant evaluation `Δ(ω)` of the
//! booster (`examples/models/triple_beam_booster.json`) and of refined copies of it, for the
//! condensed `Ū_all` ([`PartSolver::det_condensed`]) and the stacked matrix
//! ([`PartSolver::det_stacked`]) separately, with the slope of cost against model size.
//!
//! The refined models split every segment of the booster into equal sub-segments so that each
//! beam has `N` segments (the sub-segments of a beam are shared among its segments in
//! proportion to their lengths); the thrust is applied to the refined segments by the same
//! Eq. (6), so the axial-force staircase is finer, otherwise the model is the booster.
//!
//! Reports only; asserts nothing about speed. Run (release profile):
//! `cargo bench -p mstmm-solver --bench delta_scaling`. Set `MSTMM_BENCH_MAX_STACKED` (default
//! 1000) to the largest `N` whose stacked matrix is timed.

use mstmm_compiler::Stage;
use mstmm_elements::Complex;
use mstmm_solver::{DetWorkspace, PartSolver, Solver};
use mstmm_topology::model::SegmentSpec;
use mstmm_topology::{AnalysisOptions, ComponentKind, Model, ValidModel};
use std::time::{Duration, Instant};

/// Frequencies (rad/s) cycled through by the timed evaluations: inside the booster's lowest
/// 20 modes (about 8 to 270 rad/s).
const OMEGAS: [f64; 8] = [7.0, 23.0, 41.0, 66.0, 97.0, 131.0, 178.0, 240.0];

fn booster() -> ValidModel {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/models/triple_beam_booster.json"
    ))
    .expect("booster model");
    Model::from_json(&text).expect("valid booster")
}

/// The booster with every beam's segments split into `n` equal-per-segment sub-segments in
/// total (each segment keeps at least one; counts by largest remainder of the length share).
fn refined(base: &ValidModel, n: usize) -> ValidModel {
    let mut spec: Model = base.spec.clone();
    for beam in &mut spec.beams {
        let total: f64 = beam.segments.iter().map(|s| s.length).sum();
        let k = beam.segments.len();
        let n = n.max(k);
        let shares: Vec<f64> = beam.segments.iter().map(|s| s.length / total * n as f64).collect();
        let mut counts: Vec<usize> = shares.iter().map(|s| (s.floor() as usize).max(1)).collect();
        while counts.iter().sum::<usize>() < n {
            let i = (0..k)
                .max_by(|&a, &b| (shares[a] - counts[a] as f64).total_cmp(&(shares[b] - counts[b] as f64)))
                .expect("a segment");
            counts[i] += 1;
        }
        while counts.iter().sum::<usize>() > n {
            let i = (0..k)
                .filter(|&i| counts[i] > 1)
                .min_by(|&a, &b| (shares[a] - counts[a] as f64).total_cmp(&(shares[b] - counts[b] as f64)))
                .expect("a splittable segment");
            counts[i] -= 1;
        }
        beam.segments = beam
            .segments
            .iter()
            .zip(&counts)
            .flat_map(|(s, &c)| {
                (0..c).map(move |_| SegmentSpec {
                    length: s.length / c as f64,
                    ..s.clone()
                })
            })
            .collect();
    }
    spec.validate().expect("refined booster is valid")
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median over `reps` batches of the time per call of `f`, each batch at least `min_batch`
/// long (the batch size is set by a first, untimed call).
fn per_call(reps: usize, min_batch: Duration, mut f: impl FnMut(usize) -> f64) -> (f64, f64) {
    let t = Instant::now();
    let mut sink = f(0);
    let first = t.elapsed().max(Duration::from_nanos(50));
    let batch = ((min_batch.as_secs_f64() / first.as_secs_f64()).ceil() as usize).clamp(1, 1_000_000);
    let mut times = Vec::with_capacity(reps);
    for _ in 0..reps {
        let t = Instant::now();
        for i in 0..batch {
            sink += f(i);
        }
        times.push(t.elapsed().as_secs_f64() / batch as f64);
    }
    (median(times), sink)
}

/// Least-squares slope and intercept of `y` on `x`.
fn fit(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let slope = sxy / sxx;
    (slope, my - slope * mx)
}

fn log_log_slope(x: &[f64], y: &[f64]) -> f64 {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    fit(&lx, &ly).0
}

struct Row {
    label: String,
    per_beam: String,
    components: usize,
    elements: usize,
    condensed_n: usize,
    stacked_n: usize,
    t_condensed: f64,
    t_complex: f64,
    t_stacked: Option<f64>,
    agree: Option<(usize, usize)>,
}

fn elements_of(part: &PartSolver) -> usize {
    part.compiled
        .part
        .components
        .iter()
        .map(|c| match &c.kind {
            ComponentKind::Piece { segments, .. } => segments.len(),
            _ => 1,
        })
        .sum()
}

fn measure(label: &str, model: ValidModel, time_stacked: bool, design: Option<f64>) -> Row {
    let per_beam = model
        .beams
        .iter()
        .map(|b| b.segments.len().to_string())
        .collect::<Vec<_>>()
        .join("/");
    let mut solver = Solver::new(model, &AnalysisOptions::default()).expect("compiles");
    assert_eq!(solver.parts.len(), 1, "the booster is one connected part");
    let part = &mut solver.parts[0];
    if let Some(w) = design {
        part.design_for(w);
    }
    let components = part.compiled.part.components.len();
    let elements = elements_of(part);
    let condensed_n = part.reduced_matrix(1.0).nrows();
    let stacked_n = part.stacked_matrix(1.0).nrows();
    let (t_condensed, _) = per_call(15, Duration::from_millis(40), |i| {
        part.det_condensed(OMEGAS[i % OMEGAS.len()]).log_abs
    });
    // The complex condensed evaluation of the completeness count (`PartSolver::det_complex`
    // switches to the stacked matrix above a growth threshold, so the condensed branch is
    // driven directly here).
    let mut complex = part.compiled.evaluator::<Complex<f64>>();
    let mut complex_ws = DetWorkspace::<Complex<f64>>::new(condensed_n);
    let (t_complex, _) = per_call(15, Duration::from_millis(40), |i| {
        let w = OMEGAS[i % OMEGAS.len()];
        complex_ws
            .scaled_det(complex.evaluate(Complex::new(w * w, 0.05 * w * w), Stage::Reduced))
            .log_abs
    });
    let (t_stacked, agree) = if time_stacked {
        let accurate: Vec<f64> = OMEGAS.iter().copied().filter(|&w| !part.uses_stacked(w)).collect();
        if stacked_n > 4000 {
            // Tens of seconds per call: one timed call, which also checks the sign.
            let w = accurate.first().copied().unwrap_or(OMEGAS[0]);
            let t = Instant::now();
            let s = part.det_stacked(w).phase;
            let t = t.elapsed().as_secs_f64();
            let same = usize::from(part.det_condensed(w).phase == s);
            (Some(t), Some((same, 1)))
        } else {
            let (t, _) = per_call(7, Duration::from_millis(40), |i| {
                part.det_stacked(OMEGAS[i % OMEGAS.len()]).log_abs
            });
            // Same roots and sign (the scalings differ, so |Δ_scaled| does not compare): the
            // signs agree where the condensed Δ is accurate.
            let same = accurate
                .iter()
                .filter(|&&w| part.det_condensed(w).phase == part.det_stacked(w).phase)
                .count();
            (Some(t), Some((same, accurate.len())))
        }
    } else {
        (None, None)
    };
    Row {
        label: label.to_string(),
        per_beam,
        components,
        elements,
        condensed_n,
        stacked_n,
        t_condensed,
        t_complex,
        t_stacked,
        agree,
    }
}

fn main() {
    let max_stacked: usize = std::env::var("MSTMM_BENCH_MAX_STACKED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1000);
    let base = booster();
    let mut rows = vec![
        measure("booster", base.clone(), true, None),
        // The stacked matrix as the lowest-20 solve sizes it (its count reaches about 390 rad/s;
        // sub-pieces are sized for 1.5 times that).
        measure(
            "booster, stacked designed for 400 rad/s",
            base.clone(),
            true,
            Some(400.0),
        ),
    ];
    for n in [10, 30, 100, 300, 1000] {
        let t = Instant::now();
        let m = refined(&base, n);
        rows.push(measure(&format!("N = {n}"), m, n <= max_stacked, None));
        eprintln!("  (N = {n} done in {:.1} s)", t.elapsed().as_secs_f64());
    }

    println!("One Δ(ω) evaluation (median time per call; ω cycled over {OMEGAS:?} rad/s)");
    println!(
        "| model | segments per beam | components | transfer elements | condensed Ū | real condensed | complex condensed | stacked size | real stacked | sign agrees (condensed accurate) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for r in &rows {
        println!(
            "| {} | {} | {} | {} | {}×{} | {:.2} µs | {:.2} µs | {}×{} | {} | {} |",
            r.label,
            r.per_beam,
            r.components,
            r.elements,
            r.condensed_n,
            r.condensed_n,
            r.t_condensed * 1e6,
            r.t_complex * 1e6,
            r.stacked_n,
            r.stacked_n,
            r.t_stacked.map_or("not timed".to_string(), |t| if t > 0.1 {
                format!("{t:.2} s")
            } else {
                format!("{:.1} µs", t * 1e6)
            }),
            r.agree.map_or("–".to_string(), |(a, b)| format!("{a}/{b}")),
        );
    }
    let base_t = rows[0].t_condensed;
    println!();
    println!(
        "Ratios against the booster's condensed real evaluation ({:.2} µs):",
        base_t * 1e6
    );
    for r in &rows {
        println!(
            "  {:>10}: condensed ×{:.1}, stacked ×{}",
            r.label,
            r.t_condensed / base_t,
            r.t_stacked.map_or("–".to_string(), |t| format!("{:.1}", t / base_t))
        );
    }

    // Slopes over the refined models (N = 10 … 1000).
    let refined_rows: Vec<&Row> = rows[2..].iter().collect();
    let x: Vec<f64> = refined_rows.iter().map(|r| r.elements as f64).collect();
    let y: Vec<f64> = refined_rows.iter().map(|r| r.t_condensed).collect();
    let (b, a) = fit(&x, &y);
    let yc: Vec<f64> = refined_rows.iter().map(|r| r.t_complex).collect();
    let (bc, ac) = fit(&x, &yc);
    println!();
    println!("Condensed, against transfer elements E (N = 10 … 1000):");
    println!(
        "  linear least squares: real t = {:.2} µs + {:.1} ns · E; complex t = {:.2} µs + {:.1} ns · E",
        a * 1e6,
        b * 1e9,
        ac * 1e6,
        bc * 1e9
    );
    println!(
        "  log-log slope: real {:.3} (N = 10 … 1000), {:.3} (N = 100 … 1000); complex {:.3}, {:.3}",
        log_log_slope(&x, &y),
        log_log_slope(&x[2..], &y[2..]),
        log_log_slope(&x, &yc),
        log_log_slope(&x[2..], &yc[2..]),
    );
    let st: Vec<(f64, f64)> = refined_rows
        .iter()
        .filter_map(|r| r.t_stacked.map(|t| (r.stacked_n as f64, t)))
        .collect();
    if st.len() >= 2 {
        let (sx, sy): (Vec<f64>, Vec<f64>) = st.iter().copied().unzip();
        let se: Vec<f64> = refined_rows
            .iter()
            .filter(|r| r.t_stacked.is_some())
            .map(|r| r.elements as f64)
            .collect();
        println!("Stacked (dense LU of the whole matrix), N = 10 … {max_stacked}:");
        println!(
            "  log-log slope against matrix size n: {:.3} (all), {:.3} (last two); against elements E: {:.3}",
            log_log_slope(&sx, &sy),
            log_log_slope(&sx[sx.len() - 2..], &sy[sy.len() - 2..]),
            log_log_slope(&se, &sy)
        );
    }
}
