//! Mass inner products of sampled mode shapes, integrated from the shapes' exact piecewise
//! form rather than from the samples by a low-order rule.
//!
//! Between two attachment stations a mode shape solves the beam's equation exactly, so the
//! state at any `x` is `Z(x) = exp(A·(x − x_k))·Z(x_k)` from the nearest sample `x_k` of the
//! same piece, with the transfer matrices of the model's own segments (mstmm-elements, checked
//! against a Padé matrix exponential by its own tests), crossing segment boundaries as needed.
//! Each segment's part of a piece is integrated by 8-point Gauss–Legendre on chunks with
//! `κh ≤ 1/4` (`κ⁴ = m̄ω²/EI`), whose error is far below 1e-14 for the exponential-trigonometric
//! integrand. The trapezoid rule on the samples that the older tests use (2e-3 there) cannot
//! show cross-products of 1e-10: its error is `O(h²)` and the mass per length jumps between
//! samples.

use mstmm_solver::ModeShape;
use mstmm_topology::ValidModel;
use nalgebra::Vector4;

/// 8-point Gauss–Legendre on `[0, 1]`: (node, weight).
#[allow(clippy::excessive_precision)]
const GAUSS8: [(f64, f64); 8] = [
    (0.019_855_071_751_231_856, 0.050_614_268_145_188_13),
    (0.101_666_761_293_186_63, 0.111_190_517_226_687_24),
    (0.237_233_795_041_835_5, 0.156_853_322_938_943_64),
    (0.408_282_678_752_175_1, 0.181_341_891_689_180_99),
    (0.591_717_321_247_824_9, 0.181_341_891_689_180_99),
    (0.762_766_204_958_164_5, 0.156_853_322_938_943_64),
    (0.898_333_238_706_813_4, 0.111_190_517_226_687_24),
    (0.980_144_928_248_768_1, 0.050_614_268_145_188_13),
];

/// One piece of a sampled beam: the samples between two stations.
struct Piece<'a> {
    x: &'a [f64],
    z: Vec<Vector4<f64>>,
}

/// The pieces of beam `b` of `shape` (a station where `M` or `Q` jumps is sampled twice, as
/// the end of one piece and the start of the next).
fn pieces(shape: &ModeShape, b: usize) -> Vec<Piece<'_>> {
    let s = &shape.beams[b];
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..=s.x.len() {
        if i == s.x.len() || s.x[i] <= s.x[i - 1] {
            if i - start >= 2 {
                out.push(Piece {
                    x: &s.x[start..i],
                    z: (start..i)
                        .map(|k| Vector4::new(s.y[k], s.theta[k], s.m[k], s.q[k]))
                        .collect(),
                });
            }
            start = i;
        }
    }
    out
}

/// The state of `piece` at `x`, transferred exactly from its nearest sample.
fn state_at(model: &ValidModel, beam: usize, piece: &Piece, omega: f64, x: f64) -> Vector4<f64> {
    let k = piece.x.partition_point(|&xs| xs < x).min(piece.x.len() - 1);
    let k = if k > 0 && (x - piece.x[k - 1]).abs() < (piece.x[k] - x).abs() {
        k - 1
    } else {
        k
    };
    let (from, mut z) = (piece.x[k], piece.z[k]);
    let w2 = omega * omega;
    let (lo, hi) = (from.min(x), from.max(x));
    let mut steps = Vec::new();
    let mut s0 = 0.0;
    for seg in &model.beams[beam].segments {
        let s1 = s0 + seg.length();
        let (a, b) = (s0.max(lo), s1.min(hi));
        if b > a {
            steps.push((seg, b - a));
        }
        s0 = s1;
    }
    if x >= from {
        for (seg, l) in steps {
            z = seg.transfer_over(l, w2) * z;
        }
    } else {
        for (seg, l) in steps.into_iter().rev() {
            z = seg.transfer_over(-l, w2) * z;
        }
    }
    z
}

/// Quadrature points for `Σ_beams ∫ m̄ Y_a Y_b dx` over the pieces of a sampled shape (the
/// models of these tests have no lumped masses): per point its beam, piece, `x` and
/// `weight·m̄`, with chunks fine enough for frequencies up to `omega_max`.
pub struct MassQuadrature {
    points: Vec<(usize, usize, f64, f64)>,
}

impl MassQuadrature {
    /// The points for shapes sampled like `template`, up to `omega_max` (rad/s).
    pub fn new(model: &ValidModel, template: &ModeShape, omega_max: f64) -> Self {
        assert!(
            model.points.is_empty(),
            "mass products: lumped masses and ground springs are not handled"
        );
        let mut points = Vec::new();
        for (beam, spec) in model.beams.iter().enumerate() {
            for (p, piece) in pieces(template, beam).iter().enumerate() {
                let (x0, x1) = (piece.x[0], piece.x[piece.x.len() - 1]);
                let mut s0 = 0.0;
                for seg in &spec.segments {
                    let s1 = s0 + seg.length();
                    let (lo, hi) = (s0.max(x0), s1.min(x1));
                    s0 = s1;
                    if hi <= lo {
                        continue;
                    }
                    let kappa = (seg.mass_per_length() * omega_max * omega_max / seg.ei()).sqrt().sqrt();
                    let chunks = ((4.0 * kappa * (hi - lo)).ceil() as usize).max(2);
                    let h = (hi - lo) / chunks as f64;
                    for c in 0..chunks {
                        for (t, wt) in GAUSS8 {
                            points.push((beam, p, lo + (c as f64 + t) * h, wt * h * seg.mass_per_length()));
                        }
                    }
                }
            }
        }
        Self { points }
    }

    /// `Y` of `shape` at every point, each transferred exactly from its nearest sample.
    pub fn values(&self, model: &ValidModel, shape: &ModeShape) -> Vec<f64> {
        let all: Vec<Vec<Piece>> = (0..model.beams.len()).map(|b| pieces(shape, b)).collect();
        self.points
            .iter()
            .map(|&(beam, p, x, _)| state_at(model, beam, &all[beam][p], shape.omega, x)[0])
            .collect()
    }

    /// `Σ ∫ m̄ Y_a Y_b dx` from the values of two shapes.
    pub fn product(&self, a: &[f64], b: &[f64]) -> f64 {
        self.points
            .iter()
            .zip(a.iter().zip(b))
            .map(|(p, (ya, yb))| p.3 * ya * yb)
            .sum()
    }
}

/// The largest `|v|` of one field of every beam.
pub fn peak(shape: &ModeShape, field: fn(&mstmm_solver::BeamShape) -> &Vec<f64>) -> f64 {
    shape.beams.iter().flat_map(field).fold(0.0_f64, |m, v| m.max(v.abs()))
}

/// The centre of mass of all beams along the common axis (every beam's `x` from its rear,
/// which is where the booster files put the origin of every beam).
pub fn centre_of_mass(model: &ValidModel) -> f64 {
    let (mut m, mut mx) = (0.0, 0.0);
    for b in &model.beams {
        let mut x0 = 0.0;
        for s in &b.segments {
            let ms = s.mass_per_length() * s.length();
            m += ms;
            mx += ms * (x0 + 0.5 * s.length());
            x0 += s.length();
        }
    }
    mx / m
}
