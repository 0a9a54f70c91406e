//! Post-processing of mode shapes: interpolation along a beam and the symmetry of a mode about
//! the beams' mid-span (to tell the symmetric and antisymmetric modes of a symmetric structure
//! apart, as in the seed's Fig. 8b).

use mstmm_solver::{BeamShape, ModeShape};

/// Linear interpolation of `ys` sampled at ascending `xs` (repeated abscissae allowed), clamped
/// to the end values outside `[xs[0], xs[n−1]]`.
pub fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len().min(ys.len());
    if n == 0 {
        return 0.0;
    }
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    // First index with xs[i] > x.
    let i = xs[..n].partition_point(|&v| v <= x);
    let (x0, x1, y0, y1) = (xs[i - 1], xs[i], ys[i - 1], ys[i]);
    if x1 > x0 {
        y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    } else {
        y1
    }
}

/// `(∫ Y(x)·Y(L−x) dx, ∫ Y(x)² dx)` over one beam of length `L` (the largest sampled `x`), by
/// the trapezoidal rule on the samples.
pub fn mirror_integrals(beam: &BeamShape) -> (f64, f64) {
    let n = beam.x.len().min(beam.y.len());
    if n < 2 {
        return (0.0, 0.0);
    }
    let (x0, l) = (beam.x[0], beam.x[n - 1]);
    let mirror = |x: f64| interpolate(&beam.x, &beam.y, x0 + l - x);
    let (mut cross, mut square) = (0.0, 0.0);
    for i in 1..n {
        let h = beam.x[i] - beam.x[i - 1];
        if h <= 0.0 {
            continue;
        }
        let (ya, yb) = (beam.y[i - 1], beam.y[i]);
        cross += 0.5 * h * (ya * mirror(beam.x[i - 1]) + yb * mirror(beam.x[i]));
        square += 0.5 * h * (ya * ya + yb * yb);
    }
    (cross, square)
}

/// Symmetry of a mode about mid-span, summed over all beams:
/// `s = Σ∫ Y(x)·Y(L−x) dx / Σ∫ Y(x)² dx ∈ [−1, 1]`, about `+1` for a symmetric mode and `−1`
/// for an antisymmetric one (meaningful when the structure itself is symmetric about the
/// mid-span of its beams). `0` for a shape at rest.
pub fn symmetry(shape: &ModeShape) -> f64 {
    let (c, s) = shape
        .beams
        .iter()
        .map(mirror_integrals)
        .fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
    if s > 0.0 {
        c / s
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn beam(f: impl Fn(f64) -> f64) -> BeamShape {
        let x: Vec<f64> = (0..=200).map(|i| i as f64 / 200.0 * 2.0).collect();
        let y: Vec<f64> = x.iter().map(|&x| f(x)).collect();
        BeamShape {
            beam: "b".into(),
            theta: vec![0.0; x.len()],
            m: vec![0.0; x.len()],
            q: vec![0.0; x.len()],
            x,
            y,
        }
    }

    #[test]
    fn interpolation_hits_samples_and_handles_repeated_abscissae() {
        let xs = [0.0, 1.0, 1.0, 2.0];
        let ys = [0.0, 1.0, 1.0, 3.0];
        assert_eq!(interpolate(&xs, &ys, 0.5), 0.5);
        assert_eq!(interpolate(&xs, &ys, 1.0), 1.0);
        assert_eq!(interpolate(&xs, &ys, 1.5), 2.0);
        assert_eq!(interpolate(&xs, &ys, -1.0), 0.0);
        assert_eq!(interpolate(&xs, &ys, 9.0), 3.0);
    }

    #[test]
    fn symmetric_and_antisymmetric_sines() {
        let shape = |f: fn(f64) -> f64| ModeShape {
            omega: 1.0,
            beams: vec![beam(f)],
            residual: 0.0,
            modal_mass: 1.0,
        };
        let s1 = symmetry(&shape(|x| (std::f64::consts::PI * x / 2.0).sin()));
        let s2 = symmetry(&shape(|x| (std::f64::consts::PI * x).sin()));
        assert!((s1 - 1.0).abs() < 1e-9, "{s1}");
        assert!((s2 + 1.0).abs() < 1e-9, "{s2}");
    }
}
