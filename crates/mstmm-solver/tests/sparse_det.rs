//! [`SparseDetWorkspace`] against the dense [`DetWorkspace`] on the summed matrix: seeded
//! random sparse and dense matrices (real and complex, n = 1 … 200, duplicates and explicit
//! zeros in the triplets, zero rows and columns, exactly rank-deficient ones, zero diagonals
//! that need pivoting, entries of equal modulus that make pivot ties), and the stacked matrices
//! of the example models at several `ω` and design frequencies.

use mstmm_compiler::compile;
use mstmm_elements::{Complex, Scalar};
use mstmm_solver::{column_order, DetWorkspace, ScaledDet, SparseDetWorkspace};
use mstmm_topology::{analyse, AnalysisOptions, Model};
use nalgebra::DMatrix;

/// The dense matrix of `triplets`, summed in list order from zero.
fn dense<T: Scalar>(n: usize, triplets: &[(usize, usize, T)]) -> DMatrix<T> {
    let mut a = DMatrix::zeros(n, n);
    for &(r, c, v) in triplets {
        a[(r, c)] += v;
    }
    a
}

/// Phases and log-magnitudes agree; returns whether bit for bit.
#[track_caller]
fn agree<T: Scalar>(n: usize, d: ScaledDet<T>, s: ScaledDet<T>, exact_phase: bool, what: &str) -> bool {
    if d.log_abs.is_nan() || s.log_abs.is_nan() {
        // Both codes divide by the pivot the same way (a complex pivot below ~1e-154 makes
        // `a / pivot` NaN in both).
        assert!(
            d.log_abs.is_nan() && s.log_abs.is_nan(),
            "{what}: NaN in one only: dense {d:?}, sparse {s:?}"
        );
        return false;
    }
    if d.phase == T::zero() || s.phase == T::zero() {
        assert!(
            d.phase == s.phase && s.log_abs == f64::NEG_INFINITY && d.log_abs == f64::NEG_INFINITY,
            "{what}: singular in one only: dense {d:?}, sparse {s:?}"
        );
        return true;
    }
    if exact_phase {
        assert!(d.phase == s.phase, "{what}: sign differs: dense {d:?}, sparse {s:?}");
    } else {
        assert!(
            (d.phase - s.phase).modulus() <= 1e-9,
            "{what}: phase differs: dense {d:?}, sparse {s:?}"
        );
    }
    let tol = 1e-10 * (1.0 + d.log_abs.abs()) * n as f64;
    assert!(
        (d.log_abs - s.log_abs).abs() <= tol,
        "{what}: log|Δ| differs: dense {d:?}, sparse {s:?}"
    );
    d == s
}

/// A factorisation in another column order against the dense code's: the same determinant
/// to rounding amplified by the conditioning (the stacked matrices far above their design
/// frequency, `|Δ_scaled| ~ e^−590`, differ in the phase by `3·10⁻⁹`): phases within `10⁻⁶`,
/// log-magnitudes as in [`agree`], both singular or neither.
#[track_caller]
fn close<T: Scalar>(n: usize, d: ScaledDet<T>, s: ScaledDet<T>, what: &str) {
    if d.phase == T::zero() || s.phase == T::zero() {
        assert!(
            d.phase == s.phase || d.log_abs < -30.0 || s.log_abs < -30.0,
            "{what}: singular in one only: dense {d:?}, ordered {s:?}"
        );
        return;
    }
    assert!(
        (d.phase - s.phase).modulus() <= 1e-6,
        "{what}: phase differs: dense {d:?}, ordered {s:?}"
    );
    let tol = 1e-10 * (1.0 + d.log_abs.abs()) * n as f64;
    assert!(
        (d.log_abs - s.log_abs).abs() <= tol,
        "{what}: log|Δ| differs: dense {d:?}, ordered {s:?}"
    );
}

/// Compares the two on `triplets`, with fresh and with reused workspaces.
#[track_caller]
fn compare<T: Scalar>(
    n: usize,
    triplets: &[(usize, usize, T)],
    sparse: &mut SparseDetWorkspace<T>,
    exact_phase: bool,
    what: &str,
) -> (bool, ScaledDet<T>) {
    let a = dense(n, triplets);
    let d = DetWorkspace::new(n).scaled_det(&a);
    let s = sparse.scaled_det(n, triplets);
    let fresh = SparseDetWorkspace::new(n).scaled_det(n, triplets);
    assert!(
        fresh == s || (fresh.log_abs.is_nan() && s.log_abs.is_nan()),
        "{what}: reuse changes the result"
    );
    (agree(n, d, s, exact_phase, what), d)
}

/// A random value of `T`: uniform in `[−1, 1]` (both parts for complex), or `±1` (`±1`, `±i`)
/// when `unit` (ties in the pivot search).
trait Random: Scalar {
    /// Decades of the entries of [`Kind::Wide`] either side of 1: a naive complex division
    /// underflows for pivots below ~1e-154, so complex entries stay in a narrower range.
    const WIDE: f64;
    fn random(rng: &mut fastrand::Rng, unit: bool) -> Self;
}

impl Random for f64 {
    const WIDE: f64 = 150.0;
    fn random(rng: &mut fastrand::Rng, unit: bool) -> f64 {
        if unit {
            if rng.bool() {
                1.0
            } else {
                -1.0
            }
        } else {
            2.0 * rng.f64() - 1.0
        }
    }
}

impl Random for Complex<f64> {
    const WIDE: f64 = 60.0;
    fn random(rng: &mut fastrand::Rng, unit: bool) -> Self {
        if unit {
            [
                Complex::new(1.0, 0.0),
                Complex::new(-1.0, 0.0),
                Complex::new(0.0, 1.0),
                Complex::new(0.0, -1.0),
            ][rng.usize(0..4)]
        } else {
            Complex::new(2.0 * rng.f64() - 1.0, 2.0 * rng.f64() - 1.0)
        }
    }
}

/// The kinds of random matrix.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    /// Every entry nonzero.
    Dense,
    /// About three nonzeros per row, plus the diagonal.
    Sparse,
    /// About three per row and a zero diagonal: every step pivots off the diagonal.
    ZeroDiagonal,
    /// A random permutation times a sparse band: pivoting everywhere.
    Permuted,
    /// Entries of modulus 1 only, about four per row (many ties).
    Ties,
    /// Entries spread over `10^±WIDE` (the equilibration matters).
    Wide,
}

/// Entries `(row, column, value)` of a random `n × n` matrix of `kind` (each position once).
fn entries<T: Random>(rng: &mut fastrand::Rng, n: usize, kind: Kind) -> Vec<(usize, usize, T)> {
    let mut out = Vec::new();
    match kind {
        Kind::Dense => {
            for i in 0..n {
                for j in 0..n {
                    out.push((i, j, T::random(rng, false)));
                }
            }
        }
        Kind::Sparse | Kind::ZeroDiagonal | Kind::Ties | Kind::Wide => {
            let mut seen = std::collections::HashSet::new();
            for i in 0..n {
                let k = if kind == Kind::Ties { 4 } else { 3 };
                let cols: Vec<usize> = (0..k)
                    .map(|_| rng.usize(0..n))
                    .chain((kind != Kind::ZeroDiagonal).then_some(i))
                    .collect();
                for j in cols {
                    if (kind == Kind::ZeroDiagonal && i == j && n > 1) || !seen.insert((i, j)) {
                        continue;
                    }
                    let mut v = T::random(rng, kind == Kind::Ties);
                    if kind == Kind::Wide {
                        v = v.scale(10f64.powf(T::WIDE * (2.0 * rng.f64() - 1.0)));
                    }
                    out.push((i, j, v));
                }
            }
        }
        Kind::Permuted => {
            let mut perm: Vec<usize> = (0..n).collect();
            rng.shuffle(&mut perm);
            for i in 0..n {
                for d in 0..3.min(n) {
                    let j = (i + d) % n;
                    out.push((perm[i], j, T::random(rng, false)));
                }
            }
        }
    }
    out
}

/// Triplets of the entries, shuffled, with some entries split into two or three contributions
/// and some explicit zeros added.
fn triplets<T: Random>(rng: &mut fastrand::Rng, n: usize, e: &[(usize, usize, T)]) -> Vec<(usize, usize, T)> {
    let mut out = Vec::new();
    for &(r, c, v) in e {
        match rng.u8(0..8) {
            0 => {
                let a = T::random(rng, false);
                out.push((r, c, a));
                out.push((r, c, v - a));
            }
            1 => {
                out.push((r, c, T::zero()));
                out.push((r, c, v));
            }
            _ => out.push((r, c, v)),
        }
    }
    for _ in 0..rng.usize(0..=n) {
        out.push((rng.usize(0..n), rng.usize(0..n), T::zero()));
    }
    rng.shuffle(&mut out);
    out
}

/// Makes the entries exactly singular in one of several ways.
fn make_singular<T: Random>(rng: &mut fastrand::Rng, n: usize, e: &mut Vec<(usize, usize, T)>) {
    match rng.u8(0..4) {
        // A zero row.
        0 => {
            let i = rng.usize(0..n);
            e.retain(|t| t.0 != i);
        }
        // A zero column.
        1 => {
            let j = rng.usize(0..n);
            e.retain(|t| t.1 != j);
        }
        // Row i a multiple (a power of 2, exact) of row j.
        2 if n >= 2 => {
            let j = rng.usize(0..n);
            let i = (j + 1 + rng.usize(0..n - 1)) % n;
            let f = [0.5, -2.0, 4.0][rng.usize(0..3)];
            e.retain(|t| t.0 != i);
            let copy: Vec<_> = e
                .iter()
                .filter(|t| t.0 == j)
                .map(|&(_, c, v)| (i, c, v.scale(f)))
                .collect();
            e.extend(copy);
        }
        // Structural rank deficiency: m + 1 rows with nonzeros in m columns only.
        _ => {
            let m = rng.usize(0..n);
            let rows: Vec<usize> = (0..n).filter(|_| rng.bool()).take(m + 1).collect();
            if rows.len() == m + 1 {
                let cols: Vec<usize> = (0..m).map(|k| (k * 7 + 3) % n).collect();
                e.retain(|t| !rows.contains(&t.0));
                for &r in &rows {
                    for &c in &cols {
                        e.push((r, c, T::random(rng, false)));
                    }
                }
            } else {
                let i = rng.usize(0..n);
                e.retain(|t| t.0 != i);
            }
        }
    }
}

/// Every kind of random matrix.
const KINDS: [Kind; 6] = [
    Kind::Dense,
    Kind::Sparse,
    Kind::ZeroDiagonal,
    Kind::Permuted,
    Kind::Ties,
    Kind::Wide,
];

const SIZES: [usize; 14] = [1, 2, 3, 4, 5, 7, 10, 16, 25, 40, 64, 100, 150, 200];

fn random_cases<T: Random>(seed: u64, exact_phase: bool) {
    let mut rng = fastrand::Rng::with_seed(seed);
    let mut ws = SparseDetWorkspace::<T>::new(8);
    let (mut total, mut bitwise, mut singular, mut pivoted) = (0, 0, 0, 0);
    for &n in &SIZES {
        for kind in KINDS {
            let reps = if kind == Kind::Dense && n > 64 { 1 } else { 4 };
            for rep in 0..reps {
                for sing in [false, true] {
                    let mut e = entries::<T>(&mut rng, n, kind);
                    if sing {
                        make_singular(&mut rng, n, &mut e);
                    }
                    let t = triplets(&mut rng, n, &e);
                    let what = format!("n = {n}, {kind:?} #{rep}, singular {sing}");
                    let (bits, d) = compare(n, &t, &mut ws, exact_phase, &what);
                    total += 1;
                    bitwise += usize::from(bits);
                    if d.phase == T::zero() {
                        singular += 1;
                    }
                    if kind == Kind::ZeroDiagonal || kind == Kind::Permuted {
                        pivoted += 1;
                    }
                    if sing && kind != Kind::Wide && kind != Kind::Ties {
                        // Exactly singular by construction: the dense code sees it too, with
                        // rounding at most (a multiple row cancels exactly).
                        assert!(
                            d.phase == T::zero() || d.log_abs < -20.0,
                            "{what}: singular by construction, dense {d:?}"
                        );
                    }
                }
            }
        }
    }
    eprintln!("{total} matrices ({singular} singular, {pivoted} pivoting-heavy): {bitwise} agree bit for bit");
    assert!(singular > total / 5, "the singular cases are singular");
    assert!(total - singular > total / 4, "enough regular cases");
}

#[test]
fn random_real_matrices_agree_with_the_dense_code() {
    random_cases::<f64>(0x51a7_0001, true);
}

#[test]
fn random_complex_matrices_agree_with_the_dense_code() {
    random_cases::<Complex<f64>>(0x51a7_0002, false);
}

#[test]
fn small_cases() {
    // The empty matrix: the empty determinant, as the dense code.
    let d = DetWorkspace::<f64>::new(0).scaled_det(&DMatrix::zeros(0, 0));
    let s = SparseDetWorkspace::<f64>::new(0).scaled_det(0, &[]);
    assert_eq!(d, s);
    assert_eq!((s.phase, s.log_abs), (1.0, 0.0));
    let mut ws = SparseDetWorkspace::<f64>::new(0);
    // 1×1: zero (no triplet, an explicit zero, a cancelling pair) and nonzero.
    for t in [vec![], vec![(0, 0, 0.0)], vec![(0, 0, 1.5), (0, 0, -1.5)]] {
        let s = ws.scaled_det(1, &t);
        assert_eq!((s.phase, s.log_abs), (0.0, f64::NEG_INFINITY));
    }
    let s = ws.scaled_det(1, &[(0, 0, -3.0)]);
    assert_eq!((s.phase, s.log_abs), (-1.0, 0.0));
    // A swap: [[0, 1], [1, 0]] has determinant −1; [[0, 2], [3, 0]] likewise −1 after scaling.
    for t in [vec![(0, 1, 1.0), (1, 0, 1.0)], vec![(1, 0, 3.0), (0, 1, 2.0)]] {
        let s = ws.scaled_det(2, &t);
        assert_eq!((s.phase, s.log_abs), (-1.0, 0.0), "{t:?}");
    }
    // A 3-cycle is even, a 4-cycle odd.
    let cyc = |n: usize| (0..n).map(|i| (i, (i + 1) % n, 1.0)).collect::<Vec<_>>();
    assert_eq!(ws.scaled_det(3, &cyc(3)).phase, 1.0);
    assert_eq!(ws.scaled_det(4, &cyc(4)).phase, -1.0);
    // Smaller after larger (reused buffers hold stale rows beyond n).
    let s = ws.scaled_det(1, &[(0, 0, 2.0)]);
    assert_eq!((s.phase, s.log_abs), (1.0, 0.0));
}

#[test]
#[should_panic(expected = "outside")]
fn an_index_out_of_range_panics() {
    SparseDetWorkspace::<f64>::new(2).scaled_det(2, &[(0, 2, 1.0)]);
}

fn example(name: &str) -> mstmm_topology::ValidModel {
    let path = format!("{}/../../examples/models/{name}.json", env!("CARGO_MANIFEST_DIR"));
    Model::from_json(&std::fs::read_to_string(&path).expect("model file")).expect("valid model")
}

#[test]
fn stacked_matrices_of_the_examples_agree_with_the_dense_code() {
    let mut rng = fastrand::Rng::with_seed(0x51a7_0003);
    let (mut total, mut bitwise) = (0, 0);
    for name in ["triple_beam_booster", "two_beam_three_springs", "core_three_boosters"] {
        let analysis = analyse(example(name), &AnalysisOptions::default()).expect("analyses");
        let compiled = compile(&analysis).expect("compiles");
        for (pi, p) in compiled.parts.iter().enumerate() {
            for design in [0.0, 400.0, 3000.0, 20000.0] {
                let mut real = p.stacked_evaluator::<f64>(design);
                let mut complex = p.stacked_evaluator::<Complex<f64>>(design);
                let n = real.size();
                let mut ws = SparseDetWorkspace::<f64>::new(n);
                let mut wc = SparseDetWorkspace::<Complex<f64>>::new(n);
                // The solver's workspaces: the fill-reducing column order of the pattern.
                let mut ws_ordered = SparseDetWorkspace::<f64>::new(n);
                ws_ordered.set_column_order(Some(&column_order(n, real.evaluate_triplets(1.0))));
                let mut wc_ordered = SparseDetWorkspace::<Complex<f64>>::new(n);
                wc_ordered.set_column_order(Some(&column_order(
                    n,
                    complex.evaluate_triplets(Complex::new(1.0, 0.0)),
                )));
                for w in [
                    0.0,
                    1.0,
                    8.3,
                    55.0,
                    240.0,
                    1000.0,
                    design.max(1.0),
                    4.0 * design.max(10.0),
                ] {
                    let what = format!("{name} part {pi}, design {design}, ω = {w}, n = {n}");
                    let d = DetWorkspace::new(n).scaled_det(real.evaluate(w * w));
                    let s = ws.scaled_det(n, real.evaluate_triplets(w * w));
                    total += 1;
                    bitwise += usize::from(agree(n, d, s, true, &what));
                    let o = ws_ordered.scaled_det(n, real.evaluate_triplets(w * w));
                    close(n, d, o, &format!("{what}, column order"));
                    let z = Complex::new(w * w * (0.5 + rng.f64()), w * w * (rng.f64() - 0.5) + 1.0);
                    let d = DetWorkspace::new(n).scaled_det(complex.evaluate(z));
                    let s = wc.scaled_det(n, complex.evaluate_triplets(z));
                    total += 1;
                    bitwise += usize::from(agree(n, d, s, false, &format!("{what}, ω² = {z}")));
                    let o = wc_ordered.scaled_det(n, complex.evaluate_triplets(z));
                    close(n, d, o, &format!("{what}, ω² = {z}, column order"));
                }
            }
        }
    }
    eprintln!("{total} stacked determinants: {bitwise} agree bit for bit");
}

/// `det(stacked) = (−1)^n_conn · det(Ū_all)` whatever the sub-pieces: the unscaled
/// determinant (`log_abs − log_scale`) and the phase of the stacked matrix in sub-pieces of
/// growth 4 (the solver's complex layout) agree with those in sub-pieces of growth 2, and
/// with the condensed `Ū_all` where its growth is small, at real and complex `ω²` up to the
/// design frequency of the examples.
#[test]
fn stacked_determinants_do_not_depend_on_the_sub_pieces() {
    let mut rng = fastrand::Rng::with_seed(0x51a7_0004);
    let mut compared = 0;
    for name in ["triple_beam_booster", "two_beam_three_springs", "core_three_boosters"] {
        let analysis = analyse(example(name), &AnalysisOptions::default()).expect("analyses");
        let compiled = compile(&analysis).expect("compiles");
        for (pi, p) in compiled.parts.iter().enumerate() {
            let condensed = p.evaluator::<f64>();
            for design in [400.0, 3000.0, 20000.0] {
                let fine = p.stacked_evaluator_with_growth::<Complex<f64>, f64>(design, 2.0, &condensed);
                let coarse = p.stacked_evaluator_with_growth::<Complex<f64>, f64>(design, 4.0, &condensed);
                assert_eq!(fine.sub_piece_growth(), 2.0);
                assert_eq!(coarse.sub_piece_growth(), 4.0);
                assert_eq!(
                    fine.connections() % 2,
                    coarse.connections() % 2,
                    "{name} part {pi}: the sign (−1)^n_conn"
                );
                if design >= 3000.0 {
                    assert!(
                        coarse.size() < fine.size(),
                        "{name} part {pi}, design {design}: no fewer unknowns"
                    );
                }
                let mut evaluators = [fine, coarse];
                let unscaled = |e: &mut mstmm_compiler::StackedEvaluator<Complex<f64>>, z: Complex<f64>| {
                    let n = e.size();
                    let mut ws = SparseDetWorkspace::<Complex<f64>>::new(n);
                    ws.track_scale(true);
                    let d = ws.scaled_det(n, e.evaluate_triplets(z));
                    (d.phase, d.log_abs - ws.log_scale())
                };
                for _ in 0..6 {
                    let w = design * rng.f64();
                    let z = if rng.bool() {
                        Complex::new(w * w, 0.0)
                    } else {
                        Complex::new(w * w, w * w * (rng.f64() - 0.5))
                    };
                    let what = format!("{name} part {pi}, design {design}, ω² = {z}");
                    let (p2, l2) = unscaled(&mut evaluators[0], z);
                    let (p4, l4) = unscaled(&mut evaluators[1], z);
                    assert!(
                        (l2 - l4).abs() <= 1e-8 * (1.0 + l2.abs()),
                        "{what}: ln|Δ| {l2} against {l4}"
                    );
                    assert!((p2 - p4).norm() <= 1e-8, "{what}: phase {p2} against {p4}");
                    compared += 1;
                }
            }
            // The condensed Ū_all where its growth is small (the first free–free modes).
            let mut coarse = p.stacked_evaluator_with_growth::<f64, f64>(400.0, 4.0, &condensed);
            let sign = if coarse.connections() % 2 == 0 { 1.0 } else { -1.0 };
            let mut dense = DetWorkspace::<f64>::new(condensed.columns(mstmm_compiler::Stage::Reduced));
            dense.track_scale(true);
            let mut condensed = condensed;
            for w in [1.0, 8.3, 21.0, 55.0] {
                let d = dense.scaled_det(condensed.evaluate(w * w, mstmm_compiler::Stage::Reduced));
                let lc = d.log_abs - dense.log_scale();
                let n = coarse.size();
                let mut ws = SparseDetWorkspace::<f64>::new(n);
                ws.track_scale(true);
                let s = ws.scaled_det(n, coarse.evaluate_triplets(w * w));
                let ls = s.log_abs - ws.log_scale();
                let what = format!("{name} part {pi}, ω = {w}");
                assert!(
                    (lc - ls).abs() <= 1e-8 * (1.0 + lc.abs()),
                    "{what}: ln|Δ| {lc} against {ls}"
                );
                assert_eq!(d.phase, sign * s.phase, "{what}: sign");
                compared += 1;
            }
        }
    }
    assert!(compared > 50);
}

/// `‖A·X − B‖ / (‖A‖·‖X‖ + ‖B‖)` of a solve, in the dense matrix.
fn solve_residual<T: Scalar>(a: &DMatrix<T>, x: &DMatrix<T>, b: &DMatrix<T>) -> f64 {
    (a * x - b).norm() / (a.norm() * x.norm() + b.norm())
}

#[test]
fn sparse_solves_have_backward_error_near_rounding() {
    // Random regular matrices of every kind, and the stacked matrices of the examples at real
    // and complex ω²: the solve's relative residual is at rounding level, and an exactly
    // singular matrix gives None.
    let mut rng = fastrand::Rng::with_seed(0x51a7_0004);
    let mut wc = SparseDetWorkspace::<Complex<f64>>::new(8);
    let mut worst = 0.0_f64;
    for &n in &SIZES {
        for kind in KINDS.into_iter().filter(|&k| k != Kind::Ties) {
            let e = entries::<Complex<f64>>(&mut rng, n, kind);
            let t = triplets(&mut rng, n, &e);
            let a = dense(n, &t);
            let b = DMatrix::from_fn(n, 3, |_, _| Complex::new(rng.f64() - 0.5, rng.f64() - 0.5));
            let d = DetWorkspace::new(n).scaled_det(&a);
            match wc.solve(n, &t, &b) {
                Some(x) => {
                    let r = solve_residual(&a, &x, &b);
                    if d.log_abs > -30.0 {
                        worst = worst.max(r);
                        assert!(r < 1e-12, "n = {n}, {kind:?}: residual {r:e}");
                    }
                }
                None => assert!(
                    d.phase == Complex::new(0.0, 0.0),
                    "n = {n}, {kind:?}: None for a regular matrix"
                ),
            }
        }
    }
    let mut e = entries::<f64>(&mut rng, 12, Kind::Sparse);
    e.retain(|&(r, _, _)| r != 5);
    let t = triplets(&mut rng, 12, &e);
    assert!(SparseDetWorkspace::<f64>::new(12)
        .solve(12, &t, &DMatrix::from_element(12, 1, 1.0))
        .is_none());
    for name in ["triple_beam_booster", "core_three_boosters"] {
        let analysis = analyse(example(name), &AnalysisOptions::default()).expect("analyses");
        let compiled = compile(&analysis).expect("compiles");
        let p = &compiled.parts[0];
        for design in [400.0, 3000.0] {
            let mut complex = p.stacked_evaluator::<Complex<f64>>(design);
            let n = complex.size();
            for w in [8.3, 55.0, 240.0, design] {
                let z = Complex::new(w * w * (0.5 + rng.f64()), w * w * (rng.f64() - 0.5) + 1.0);
                let t = complex.evaluate_triplets(z).to_vec();
                let a = complex.evaluate(z).clone();
                let b = DMatrix::from_fn(n, 4, |_, _| Complex::new(rng.f64() - 0.5, 0.0));
                let x = wc.solve(n, &t, &b).expect("regular");
                let r = solve_residual(&a, &x, &b);
                worst = worst.max(r);
                assert!(r < 1e-12, "{name}, ω² = {z}: residual {r:e}");
            }
        }
    }
    eprintln!("worst relative residual of a sparse solve: {worst:.1e}");
}

#[test]
fn column_orders_keep_the_determinant_and_the_solution() {
    // Random regular and singular matrices of every kind, factorised with a random column
    // order and with `column_order`: the determinant agrees with the dense code's (its sign
    // carried by the permutation's parity), and solves keep a rounding-level residual.
    let mut rng = fastrand::Rng::with_seed(0x51a7_0005);
    let mut checked = 0;
    for &n in &SIZES {
        for kind in KINDS.into_iter().filter(|&k| k != Kind::Ties && k != Kind::Wide) {
            for sing in [false, true] {
                let mut e = entries::<f64>(&mut rng, n, kind);
                if sing {
                    make_singular(&mut rng, n, &mut e);
                }
                let t = triplets(&mut rng, n, &e);
                let a = dense(n, &t);
                let d = DetWorkspace::new(n).scaled_det(&a);
                let mut shuffled: Vec<usize> = (0..n).collect();
                rng.shuffle(&mut shuffled);
                for order in [shuffled, column_order(n, &t)] {
                    let mut ws = SparseDetWorkspace::<f64>::new(n);
                    ws.set_column_order(Some(&order));
                    let s = ws.scaled_det(n, &t);
                    let what = format!("n = {n}, {kind:?}, singular {sing}, order {order:?}");
                    if d.log_abs > -20.0 && s.log_abs > -20.0 {
                        agree(n, d, s, true, &what);
                        let b = DMatrix::from_fn(n, 2, |_, _| rng.f64() - 0.5);
                        let x = ws.solve(n, &t, &b).expect("regular");
                        let r = solve_residual(&a, &x, &b);
                        assert!(r < 1e-12, "{what}: residual {r:e}");
                        checked += 1;
                    } else {
                        // Singular (or nearly): both see it.
                        assert!(
                            d.log_abs < -20.0 && s.log_abs < -10.0,
                            "{what}: dense {d:?}, ordered {s:?}"
                        );
                    }
                }
            }
        }
    }
    assert!(checked > 20, "enough regular cases: {checked}");
    // The parity: a 3-cycle is even, a swap odd; the order of a permutation matrix's columns
    // that makes it the identity gives determinant 1 from the workspace's sign alone.
    let p: Vec<(usize, usize, f64)> = vec![(0, 1, 1.0), (1, 2, 1.0), (2, 0, 1.0), (3, 4, 1.0), (4, 3, 1.0)];
    let dense_det = DetWorkspace::new(5).scaled_det(&dense(5, &p));
    assert_eq!(dense_det.phase, -1.0, "a 3-cycle times a swap is odd");
    let mut ws = SparseDetWorkspace::<f64>::new(5);
    ws.set_column_order(Some(&[1, 2, 0, 4, 3]));
    let s = ws.scaled_det(5, &p);
    assert_eq!((s.phase, s.log_abs), (-1.0, 0.0));
}

#[test]
fn column_order_is_a_permutation_that_sparsifies_a_chain() {
    // An arrow matrix (a dense first row and column on a diagonal) eliminated from its dense
    // column first fills in completely; `column_order` takes that column last.
    let n = 40;
    let mut t = Vec::new();
    for i in 0..n {
        t.push((i, i, 4.0));
        if i > 0 {
            t.push((0, i, 1.0));
            t.push((i, 0, 1.0));
        }
    }
    let order = column_order(n, &t);
    let mut sorted = order.clone();
    sorted.sort_unstable();
    assert_eq!(sorted, (0..n).collect::<Vec<_>>(), "a permutation");
    assert!(
        order[n - 2..].contains(&0),
        "the dense column among the last two: {order:?}"
    );
}
