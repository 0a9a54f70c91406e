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
//! A last section times, in the same run, the stacked determinant by the dense path
//! (`DetWorkspace::scaled_det` of `StackedEvaluator::evaluate`) and by the sparse one
//! (`SparseDetWorkspace::scaled_det` of `StackedEvaluator::evaluate_triplets`), assembly
//! included, for the booster with sub-pieces sized for stacked sizes of about 100, 300 and 600
//! and for refined (many-segment) boosters.
//!
//! Reports only; asserts nothing about speed. Run (release profile):
//! `cargo bench -p mstmm-solver --bench delta_scaling`. Set `MSTMM_BENCH_MAX_STACKED` (default
//! 1000) to the largest `N` whose stacked matrix is timed, and `MSTMM_BENCH_SPARSE_ONLY=1` to
//! run the dense-against-sparse section only.

use mstmm_compiler::{CompiledPart, Stage};
use mstmm_elements::Complex;
use mstmm_solver::{DetWorkspace, PartSolver, Solver, SparseDetWorkspace};
use mstmm_testkit::fixtures::example;
use mstmm_topology::model::SegmentSpec;
use mstmm_topology::{AnalysisOptions, ComponentKind, Model, ValidModel};
use std::time::{Duration, Instant};

/// Frequencies (rad/s) cycled through by the timed evaluations: inside the booster's lowest
/// 20 modes (about 8 to 270 rad/s).
const OMEGAS: [f64; 8] = [7.0, 23.0, 41.0, 66.0, 97.0, 131.0, 178.0, 240.0];

fn booster() -> ValidModel {
    example("triple_beam_booster")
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

/// The smallest design frequency (to 1 %) whose stacked matrix has at least `size` rows, or
/// the largest reachable size's design.
fn design_for_size(p: &CompiledPart, size: usize) -> f64 {
    let n_at = |w: f64| p.stacked_evaluator::<f64>(w).size();
    let (mut lo, mut hi) = (1.0, 1.0);
    while n_at(hi) < size {
        if hi > 1e9 {
            return hi;
        }
        lo = hi;
        hi *= 2.0;
    }
    while hi > 1.01 * lo {
        let mid = (lo * hi).sqrt();
        if n_at(mid) < size {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

struct SparseRow {
    label: String,
    n: usize,
    nnz: usize,
    t_dense: f64,
    t_sparse: f64,
    t_eval_dense: f64,
    t_eval_triplets: f64,
    bitwise: usize,
}

/// Dense against sparse stacked determinant of the single part of `model` with sub-pieces
/// sized for `design` rad/s.
fn measure_sparse(label: &str, model: ValidModel, design: f64) -> SparseRow {
    let analysis = mstmm_topology::analyse(model, &AnalysisOptions::default()).expect("analyses");
    let compiled = mstmm_compiler::compile(&analysis).expect("compiles");
    let p = &compiled.parts[0];
    let mut dense_eval = p.stacked_evaluator::<f64>(design);
    let mut sparse_eval = p.stacked_evaluator::<f64>(design);
    let n = dense_eval.size();
    let nnz = dense_eval.evaluate(1.0).iter().filter(|v| **v != 0.0).count();
    let mut dense_ws = DetWorkspace::<f64>::new(n);
    let mut sparse_ws = SparseDetWorkspace::<f64>::new(n);
    let reps = 9;
    let batch = Duration::from_millis(60);
    let (t_dense, _) = per_call(reps, batch, |i| {
        let w = OMEGAS[i % OMEGAS.len()];
        dense_ws.scaled_det(dense_eval.evaluate(w * w)).log_abs
    });
    let (t_sparse, _) = per_call(reps, batch, |i| {
        let w = OMEGAS[i % OMEGAS.len()];
        sparse_ws.scaled_det(n, sparse_eval.evaluate_triplets(w * w)).log_abs
    });
    let (t_eval_dense, _) = per_call(reps, batch, |i| {
        let w = OMEGAS[i % OMEGAS.len()];
        dense_eval.evaluate(w * w)[(0, 0)]
    });
    let (t_eval_triplets, _) = per_call(reps, batch, |i| {
        let w = OMEGAS[i % OMEGAS.len()];
        sparse_eval.evaluate_triplets(w * w).len() as f64
    });
    let bitwise = OMEGAS
        .iter()
        .filter(|&&w| {
            let d = dense_ws.scaled_det(dense_eval.evaluate(w * w));
            let s = sparse_ws.scaled_det(n, sparse_eval.evaluate_triplets(w * w));
            d == s
        })
        .count();
    SparseRow {
        label: label.to_string(),
        n,
        nnz,
        t_dense,
        t_sparse,
        t_eval_dense,
        t_eval_triplets,
        bitwise,
    }
}

fn sparse_section(base: &ValidModel) {
    let analysis = mstmm_topology::analyse(base.clone(), &AnalysisOptions::default()).expect("analyses");
    let compiled = mstmm_compiler::compile(&analysis).expect("compiles");
    let mut rows = Vec::new();
    for size in [100, 300, 600] {
        let w = design_for_size(&compiled.parts[0], size);
        rows.push(measure_sparse(
            &format!("booster, designed for {w:.0} rad/s"),
            base.clone(),
            w,
        ));
    }
    for (n_seg, design) in [(100, 0.0), (300, 0.0), (1000, 0.0), (1000, 400.0), (1000, 3000.0)] {
        rows.push(measure_sparse(
            &format!("N = {n_seg}, designed for {design:.0} rad/s"),
            refined(base, n_seg),
            design,
        ));
    }
    println!();
    println!("Stacked Δ(ω), dense against sparse LU (median time per call, assembly included; ω cycled over {OMEGAS:?} rad/s)");
    println!("| model | n | nonzeros | dense | sparse | dense / sparse | assembly: dense | triplets | bit-identical |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for r in &rows {
        println!(
            "| {} | {} | {} | {:.1} µs | {:.1} µs | {:.1} | {:.1} µs | {:.1} µs | {}/{} |",
            r.label,
            r.n,
            r.nnz,
            r.t_dense * 1e6,
            r.t_sparse * 1e6,
            r.t_dense / r.t_sparse,
            r.t_eval_dense * 1e6,
            r.t_eval_triplets * 1e6,
            r.bitwise,
            OMEGAS.len()
        );
    }
    let booster: Vec<&SparseRow> = rows[..3].iter().collect();
    let x: Vec<f64> = booster.iter().map(|r| r.n as f64).collect();
    let yd: Vec<f64> = booster.iter().map(|r| r.t_dense).collect();
    let ys: Vec<f64> = booster.iter().map(|r| r.t_sparse).collect();
    println!(
        "  log-log slope against n (booster rows): dense {:.2}, sparse {:.2}",
        log_log_slope(&x, &yd),
        log_log_slope(&x, &ys)
    );
}

fn main() {
    if std::env::var("MSTMM_BENCH_SPARSE_ONLY").is_ok_and(|v| v == "1") {
        sparse_section(&booster());
        return;
    }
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
        println!("Stacked (PartSolver::det_stacked: sparse LU), N = 10 … {max_stacked}:");
        if sx.iter().all(|&n| n == sx[0]) {
            // Sub-pieces follow the growth β₁l, not the segment count: every refined model has
            // the same stacked size at this design, so there is no slope in n to fit.
            println!(
                "  every size n = {} (sub-pieces follow β₁l, not the segments); log-log slope against elements E: {:.3}",
                sx[0],
                log_log_slope(&se, &sy)
            );
        } else {
            println!(
                "  log-log slope against matrix size n: {:.3} (all), {:.3} (last two); against elements E: {:.3}",
                log_log_slope(&sx, &sy),
                log_log_slope(&sx[sx.len() - 2..], &sy[sy.len() - 2..]),
                log_log_slope(&se, &sy)
            );
        }
    }
    sparse_section(&base);
}
