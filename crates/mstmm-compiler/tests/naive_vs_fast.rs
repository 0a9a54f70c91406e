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

/// [`check_analysis`] with its random points seeded with `seed`; prints the worst difference.
fn seeded_check(a: &Analysis, seed: u64, n: usize, what: &str) {
    let w = check_analysis(a, &mut fastrand::Rng::with_seed(seed), n, what);
    eprintln!("{what}: worst {w:e}");
}

#[test]
fn booster_in_seed_numbering() {
    seeded_check(&booster_seed(), 1, 8, "booster (seed)");
}

#[test]
fn booster_with_default_choices() {
    seeded_check(
        &analyse_default(example("triple_beam_booster")),
        2,
        8,
        "booster (default)",
    );
}

#[test]
fn two_beam_example() {
    seeded_check(
        &analyse_default(example("two_beam_three_springs")),
        3,
        8,
        "two-beam example",
    );
}

#[test]
fn three_boosters() {
    seeded_check(&analyse_default(common::three_boosters()), 4, 4, "three boosters");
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

#[test]
fn booster_under_the_inertial_and_dead_models() {
    for (seed, axial) in [(7, "inertial"), (8, "dead")] {
        let mut rng = fastrand::Rng::with_seed(seed);
        let mut model = example("triple_beam_booster");
        model.spec.axial_model = Some(axial.into());
        let a = seed_numbered(model.spec.validate().unwrap());
        let w = check_analysis(&a, &mut rng, 8, axial);
        eprintln!("booster ({axial}): worst {w:e}");
    }
}

/// The stacked matrix (followers as zero-length sub-pieces with their own node) has the
/// determinant of the condensed one up to the sign `(−1)^n_conn`, under every axial model.
#[test]
fn stacked_and_condensed_determinants_agree_under_every_axial_model() {
    for axial in ["inertial", "seed", "dead"] {
        let json = format!(
            r#"{{"axial_model": "{axial}", "beams": [{{"name": "b", "start": "free", "end": "free", "thrust": 30.0,
                "segments": [{{"length": 0.3, "EI": 1.0, "mass_per_length": 1.0}},
                             {{"length": 0.3, "EI": 1.5, "mass_per_length": 2.0}},
                             {{"length": 0.4, "EI": 1.0, "mass_per_length": 1.0}}]}}],
              "springs": [{{"stiffness": 50.0, "a": {{"beam": "b", "x": 0.0}}}}],
              "rotational_springs": [{{"beam": "b", "x": 0.5, "stiffness": 5.0}}]}}"#
        );
        let a = analyse_default(from_json(&json));
        for root in ["start", "end"] {
            let a = if root == "start" {
                a.clone()
            } else {
                let mut m = a.model.spec.clone();
                m.analysis = Some(mstmm_topology::model::AnalysisSpec {
                    root: Some(mstmm_topology::EndRef {
                        beam: "b".into(),
                        end: mstmm_topology::BeamEnd::End,
                    }),
                    cuts: None,
                });
                analyse_default(m.validate().unwrap())
            };
            let c = compile(&a).unwrap();
            let p2 = &c.parts[0];
            assert_eq!(p2.part.followers.len(), usize::from(axial == "inertial"), "{axial}");
            for w in [3.0_f64, 20.0, 70.0] {
                let mut cond = p2.evaluator::<f64>();
                let d1 = cond.evaluate(w * w, Stage::Reduced).clone().determinant();
                let mut st = p2.stacked_evaluator::<f64>(150.0);
                let n_conn = st.connections();
                let d2 = st.evaluate(w * w).clone().determinant();
                let sign = if n_conn % 2 == 0 { 1.0 } else { -1.0 };
                let e = (d2 - sign * d1).abs() / d1.abs();
                assert!(
                    e <= 1e-9,
                    "{axial}, root at the {root}, ω = {w}: {d2:e} vs {d1:e} ({e:e})"
                );
            }
        }
    }
}
