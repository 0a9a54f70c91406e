//! The subspace iteration (`Modes::Lowest`) finds exactly the lowest eigenvalues of the dense
//! solution (`Modes::All`) — none missed, none spurious, multiplicities kept — on seeded
//! random models: several beams with random boundary conditions, stepped properties and axial
//! forces, springs between them, ground springs and lumped masses.

use mstmm_fem::{frequencies, FeBeam, FeBoundary, FeModel, FeOptions, FeSegment, Mesh, Modes};

fn random_model(rng: &mut fastrand::Rng) -> FeModel {
    let bcs = [
        FeBoundary::Free,
        FeBoundary::Pinned,
        FeBoundary::Clamped,
        FeBoundary::Sliding,
    ];
    let mut model = FeModel::new();
    let nb = 1 + rng.usize(..3);
    for b in 0..nb {
        let segs: Vec<FeSegment> = (0..1 + rng.usize(..3))
            .map(|_| {
                let ei = 50.0 + 100.0 * rng.f64();
                FeSegment::new(0.3 + 0.5 * rng.f64(), ei, 0.5 + rng.f64(), (rng.f64() - 0.6) * 0.5 * ei)
            })
            .collect();
        let (start, end) = (bcs[rng.usize(..4)], bcs[rng.usize(..4)]);
        model.add_beam(FeBeam::new(format!("beam {b}"), start, end, segs));
    }
    let len = |m: &FeModel, b: usize| m.beams[b].length();
    for _ in 0..rng.usize(..4) {
        let (a, b) = (rng.usize(..nb), rng.usize(..nb));
        let (xa, xb) = (len(&model, a) * rng.f64(), len(&model, b) * rng.f64());
        model.add_spring((a, xa), (b, xb), 100.0 + 1e3 * rng.f64());
    }
    if rng.bool() {
        let b = rng.usize(..nb);
        let x = len(&model, b) * rng.f64();
        model.add_ground_spring((b, x), 50.0 * rng.f64());
        model.add_mass((b, x), 0.5 * rng.f64(), 0.05 * rng.f64());
    }
    model
}

#[test]
fn lowest_modes_equal_the_dense_spectrum() {
    let mut rng = fastrand::Rng::with_seed(0xDE75E);
    let mut checked = 0;
    for case in 0..12 {
        let model = random_model(&mut rng);
        let mesh = Mesh::PerPiece(10);
        let all = frequencies(
            &model,
            &FeOptions {
                mesh,
                modes: Modes::All,
            },
        )
        .expect("dense solves");
        let low = frequencies(
            &model,
            &FeOptions {
                mesh,
                modes: Modes::Lowest(8),
            },
        )
        .expect("subspace solves");
        if low.dofs <= 2 * 18 + 20 {
            continue; // solved densely anyway
        }
        assert_eq!(
            low.zero_modes, all.zero_modes,
            "case {case}: {model:?}\n{all:?}\n{low:?}"
        );
        for (i, (&w, &e)) in low.omegas.iter().zip(&low.rounding_errors).enumerate() {
            let d = all.omegas[i];
            assert!(
                (w - d).abs() <= 2.0 * e + 1e-12 * d,
                "case {case}, mode {i}: subspace {w} vs dense {d} (±{e})"
            );
            checked += 1;
        }
        for z in &low.non_real {
            assert!(
                all.non_real.iter().any(|y| (y - z).norm() <= 1e-6 * z.norm()),
                "case {case}: {z} not in {:?}",
                all.non_real
            );
        }
        let found = low.omegas.len() + low.non_real.len();
        assert!(
            found == 8 || found == 9,
            "case {case}: {found} eigenvalues (8, or 9 with a split conjugate pair)"
        );
    }
    assert!(checked > 60);
}
