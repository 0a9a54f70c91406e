//! The fast evaluator against a naive evaluation of the printed symbolic products.
//!
//! The naive side walks `PartEquations.rows`: every term's `sign · [H or E] · Π U` is multiplied
//! out in true block sizes (a size mismatch panics) from element matrices computed here from the
//! topology data (beam pieces as the product of their segments' `transfer` / `reverse_transfer`
//! in the transfer direction, springs, point elements, the bodies' `U_{j,Ik}`); `U_all` is
//! assembled with the columns in `Z_all` order (tips, then the root, `−I` in the transfer rows),
//! the cut relations `Z_body = C·Z_spring`, `C = diag(1, −1)` (the seed's Eq. 11) and the
//! boundary conditions of the seed's Table 1 are applied as explicit column maps. Before that,
//! every term's factors, sign and selector are checked against the tree walked here and the
//! element library's body equations. The two must agree at all three stages to 1e-12 relative
//! (norm-wise per block row), at seeded random real and complex `ω²`, on the booster (seed
//! numbering and default choices), the seed's two-beam example, the three-booster core, and 60
//! seeded random models.

mod common;

use common::*;
use mstmm_compiler::{compile, CompiledPart, Stage};
use mstmm_elements::{Complex, Scalar};
use mstmm_topology::Analysis;
use nalgebra::DMatrix;

const TOL: f64 = 1e-12;

/// A random `ω²` where the longest path's `k·L` is at most ~`kl_max` (so that the products stay
/// in a range where 1e-12 is meaningful; the growth `cosh kL` is still up to ~1e4).
fn random_omega_sq(rng: &mut fastrand::Rng, a: &Analysis, kl_max: f64) -> f64 {
    let beam = &a.model.beams[rng.usize(0..a.model.beams.len())];
    let seg = beam.segments[0];
    let kl = uniform(rng, 0.0, kl_max);
    let k = kl / beam.length;
    k.powi(4) * seg.ei() / seg.mass_per_length().max(1e-3)
}

#[track_caller]
fn compare<T: Scalar>(p: &CompiledPart, omega_sq: T, what: &str) -> f64 {
    let naive = naive_full(&p.part, &p.equations, omega_sq);
    let after = times_real(&naive, &fold_cuts(&p.part));
    let reduced = times_real(&after, &drop_known(&p.part));
    let mut eval = p.evaluator::<T>();
    let mut worst: f64 = 0.0;
    for (stage, expected) in [
        (Stage::Full, &naive),
        (Stage::AfterCuts, &after),
        (Stage::Reduced, &reduced),
    ] {
        let fast: DMatrix<T> = eval.evaluate(omega_sq, stage).clone();
        assert_eq!(fast.shape(), expected.shape(), "{what}: shape at {stage:?}");
        assert_eq!(eval.rows(), expected.nrows());
        assert_eq!(eval.columns(stage), expected.ncols());
        let e = worst_row_error(&p.equations, &fast, expected);
        assert!(e <= TOL, "{what}: {stage:?} differs by {e:e} at ω² = {omega_sq:?}");
        worst = worst.max(e);
    }
    // The sizes the compiler reports are those of the matrices.
    assert_eq!(p.sizes.rows, naive.nrows());
    assert_eq!(p.sizes.columns, naive.ncols());
    assert_eq!(p.sizes.columns_after_cuts, after.ncols());
    assert_eq!(p.sizes.unknowns, reduced.ncols());
    worst
}

/// Checks every part of `a` at `n` random real and two complex `ω²` (and at `ω = 0`).
fn check_analysis(a: &Analysis, rng: &mut fastrand::Rng, n: usize, what: &str) -> f64 {
    let c = compile(a).unwrap_or_else(|e| panic!("{what}: {e}"));
    let mut worst: f64 = 0.0;
    for (i, p) in c.parts.iter().enumerate() {
        check_rows_against_tree(&p.part, &p.equations);
        let what = format!("{what}, part {}", i + 1);
        worst = worst.max(compare(p, 0.0, &what));
        for _ in 0..n {
            let w2 = random_omega_sq(rng, a, 8.0);
            worst = worst.max(compare(p, w2, &what));
        }
        for _ in 0..2 {
            let w2 = random_omega_sq(rng, a, 6.0);
            let z = Complex::new(w2 * uniform(rng, -1.0, 1.0), w2 * uniform(rng, -1.0, 1.0));
            worst = worst.max(compare(p, z, &what));
        }
    }
    worst
}

#[test]
fn booster_in_seed_numbering() {
    let mut rng = fastrand::Rng::with_seed(1);
    let w = check_analysis(&booster_seed(), &mut rng, 8, "booster (seed)");
    eprintln!("booster (seed numbering): worst {w:e}");
}

#[test]
fn booster_with_default_choices() {
    let mut rng = fastrand::Rng::with_seed(2);
    let a = analyse_default(example("triple_beam_booster"));
    let w = check_analysis(&a, &mut rng, 8, "booster (default)");
    eprintln!("booster (default): worst {w:e}");
}

#[test]
fn two_beam_example() {
    let mut rng = fastrand::Rng::with_seed(3);
    let a = analyse_default(example("two_beam_three_springs"));
    let w = check_analysis(&a, &mut rng, 8, "two-beam example");
    eprintln!("two-beam example: worst {w:e}");
}

#[test]
fn three_boosters() {
    let mut rng = fastrand::Rng::with_seed(4);
    let a = analyse_default(common::three_boosters());
    let w = check_analysis(&a, &mut rng, 4, "three boosters");
    eprintln!("three boosters: worst {w:e}");
}

#[test]
fn seeded_random_models() {
    let mut rng = fastrand::Rng::with_seed(20240605);
    let (mut parts, mut cuts, mut bodies, mut points) = (0, 0, 0, 0);
    let mut worst: f64 = 0.0;
    for m in 0..60 {
        let model = random_model(&mut rng);
        let a = analyse_default(model);
        for p in &a.parts {
            parts += 1;
            cuts += p.cuts.len();
            bodies += p.bodies.len();
            points += p
                .components
                .iter()
                .filter(|c| matches!(c.kind, mstmm_topology::ComponentKind::Point { .. }))
                .count();
        }
        worst = worst.max(check_analysis(&a, &mut rng, 3, &format!("random model {m}")));
    }
    eprintln!(
        "60 random models: {parts} parts, {cuts} cuts, {bodies} bodies, {points} point elements; worst {worst:e}"
    );
    // The sample exercises what it should.
    assert!(
        cuts >= 20 && bodies >= 60 && points >= 30,
        "{cuts} cuts, {bodies} bodies, {points} points"
    );
}
