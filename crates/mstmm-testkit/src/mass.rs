//! Mass integrals of sampled mode shapes, independent of the solver's own normalisation: the
//! distributed mass of every beam as a table of segments, and `Σ_beams ∫ m̄ Y_a Y_b dx` by the
//! trapezoid rule on the samples (models without lumped masses).

use mstmm_topology::ValidModel;

/// `(x0, x1, m̄)` of every segment of every beam, in order along the beam.
pub fn segment_masses(model: &ValidModel) -> Vec<Vec<(f64, f64, f64)>> {
    model
        .beams
        .iter()
        .map(|b| {
            let mut x0 = 0.0;
            b.segments
                .iter()
                .map(|s| {
                    x0 += s.length();
                    (x0 - s.length(), x0, s.mass_per_length())
                })
                .collect()
        })
        .collect()
}

/// `Σ_beams ∫ m̄ Y_a Y_b dx` by the trapezoid rule: per beam its samples `(x, Y_a, Y_b)` (the
/// same `x` for both shapes), `m̄` of the segment holding each interval's midpoint.
pub fn mass_product<'a>(
    masses: &[Vec<(f64, f64, f64)>],
    beams: impl IntoIterator<Item = (&'a [f64], &'a [f64], &'a [f64])>,
) -> f64 {
    let mut sum = 0.0;
    for ((x, a, b), segs) in beams.into_iter().zip(masses) {
        for i in 1..x.len() {
            let xm = 0.5 * (x[i] + x[i - 1]);
            let mbar = segs.iter().find(|s| xm >= s.0 && xm <= s.1).map(|s| s.2).unwrap();
            sum += 0.5 * mbar * (a[i] * b[i] + a[i - 1] * b[i - 1]) * (x[i] - x[i - 1]);
        }
    }
    sum
}
