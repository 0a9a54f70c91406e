//! The stacked evaluator's triplet list against its dense matrix: summing the
//! `(row, column, value)` contributions of `evaluate_triplets` in list order reproduces the
//! matrix of `evaluate` bit for bit, at real and complex `ω²`, with sub-pieces sized for low
//! and high design frequencies, on the example models and seeded random models; and reused
//! evaluators (condensed and stacked, whose element matrices are kept while `(ω², ω)` repeats)
//! against fresh ones.

mod common;

use common::*;
use mstmm_compiler::{compile, CompiledPart};
use mstmm_elements::{Complex, Scalar};
use mstmm_topology::Analysis;
use nalgebra::DMatrix;

/// Checks one evaluator at `omega_sq`; returns the number of triplets.
#[track_caller]
fn check<T: Scalar>(p: &CompiledPart, omega_design: f64, omega_sq: T, what: &str) -> usize {
    let mut eval = p.stacked_evaluator::<T>(omega_design);
    let n = eval.size();
    // Twice: the reused list must not keep stale entries.
    for _ in 0..2 {
        let dense: DMatrix<T> = eval.evaluate(omega_sq).clone();
        assert_eq!(dense.shape(), (n, n));
        let triplets = eval.evaluate_triplets(omega_sq);
        let mut sum = DMatrix::<T>::zeros(n, n);
        for &(r, c, v) in triplets {
            assert!(r < n && c < n, "{what}: ({r}, {c}) outside {n}×{n}");
            sum[(r, c)] += v;
        }
        for j in 0..n {
            for i in 0..n {
                assert!(
                    sum[(i, j)] == dense[(i, j)],
                    "{what}: entry ({i}, {j}) at ω² = {omega_sq:?}: {:?} ≠ {:?}",
                    sum[(i, j)],
                    dense[(i, j)]
                );
            }
        }
    }
    eval.evaluate_triplets(omega_sq).len()
}

fn check_analysis(a: &Analysis, label: &str, rng: &mut fastrand::Rng) {
    let compiled = compile(a).expect("compiles");
    for (pi, p) in compiled.parts.iter().enumerate() {
        for design in [0.0, 300.0, 5000.0] {
            for &w in &[0.0, 1.0, 37.0, 250.0, 4000.0] {
                let what = format!("{label} part {pi} design {design}");
                let len = check::<f64>(p, design, w * w, &what);
                let z = Complex::new(w * w * (1.0 + rng.f64()), w * w * (rng.f64() - 0.5) + rng.f64());
                check::<Complex<f64>>(p, design, z, &what);
                // A few per row: sparse.
                let n = p.stacked_evaluator::<f64>(design).size();
                assert!(len <= 8 * n.max(1), "{what}: {len} triplets for n = {n}");
            }
        }
    }
}

#[test]
fn triplets_sum_to_the_dense_matrix_on_the_examples() {
    let mut rng = fastrand::Rng::with_seed(0x5eed_0001);
    for name in ["triple_beam_booster", "two_beam_three_springs", "core_three_boosters"] {
        check_analysis(&analyse_default(example(name)), name, &mut rng);
    }
    check_analysis(&booster_seed(), "booster (seed numbering)", &mut rng);
}

#[test]
fn triplets_sum_to_the_dense_matrix_on_random_models() {
    let mut rng = fastrand::Rng::with_seed(0x5eed_0002);
    for i in 0..25 {
        let a = analyse_default(random_model(&mut rng));
        check_analysis(&a, &format!("random model {i}"), &mut rng);
    }
}

/// The evaluators keep their element matrices while `(ω², ω)` repeats, and identical pieces
/// and sub-pieces share one computation: at every frequency of a sequence that returns to
/// earlier ones (and to `−ω`, the same `ω²`, on the damped booster whose dampers depend on `ω`
/// itself), a reused evaluator gives a fresh one's matrix bit for bit.
#[test]
fn reused_evaluators_give_a_fresh_evaluators_matrices() {
    use mstmm_compiler::Stage;
    let names = [
        "triple_beam_booster",
        "core_three_boosters",
        "triple_beam_booster_damped",
        "two_beam_three_springs",
    ];
    for name in names {
        let compiled = compile(&analyse_default(example(name))).expect("compiles");
        for p in &compiled.parts {
            let mut condensed = p.evaluator::<Complex<f64>>();
            let mut stacked = p.stacked_evaluator::<Complex<f64>>(900.0);
            let mut real = p.stacked_evaluator::<f64>(900.0);
            for w in [40.0, 300.0, 40.0, 40.0, -40.0, 300.0, -300.0, -300.0, 700.0] {
                let z = Complex::new(w, 0.1 * w);
                let what = format!("{name}, ω = {z}");
                let fresh = p.evaluator::<Complex<f64>>().evaluate_at(z, Stage::Reduced).clone();
                assert_eq!(condensed.evaluate_at(z, Stage::Reduced), &fresh, "{what}: condensed");
                let fresh = p
                    .stacked_evaluator::<Complex<f64>>(900.0)
                    .evaluate_triplets_at(z)
                    .to_vec();
                assert_eq!(stacked.evaluate_triplets_at(z), &fresh[..], "{what}: stacked");
                let fresh = p.stacked_evaluator::<f64>(900.0).evaluate(w * w).clone();
                assert_eq!(real.evaluate(w * w), &fresh, "{what}: real stacked");
            }
        }
    }
}
