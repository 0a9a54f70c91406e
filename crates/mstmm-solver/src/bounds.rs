//! A region of the `λ = ω²` plane that provably holds every root with `Re λ ≤ λ_max`: a floor
//! of `Re λ` and a bound of `|Im λ|`, from the weak form of the beam equations (derivation in
//! `docs/theory.md`, "The certified region").
//!
//! For an eigenpair `(λ, Y)` (complex `Y`), `λ·m(Y,Y) = a(Y,Y) + f(Y,Y)`: `m ≥ Σ∫m̄|Y|²` (lumped
//! masses only add), `a = Σ∫EI|Y''|² + Σ∫S|Y'|² + springs` is Hermitian (springs ≥ 0 are dropped
//! from below, tension `S > 0` too), and `f` holds the follower terms of the seed's convention
//! (`Q = EI·Y'''` continuous): a point term `c·Y'(x)·conj Y(x)` wherever `S` jumps (`c = ΔS`) and
//! at the beam ends (`c = S`). On every slice (a piece of constant properties) two inequalities
//! with explicit constants hold for any `h` up to its length:
//!
//! * `‖Y'‖² ≤ C₁h²‖Y''‖² + 24h⁻²‖Y‖²` on `[0, h]`, `C₁ = 1/π² + 24/π⁴` (interpolation);
//! * `|Y(0)|² ≤ (2/h)‖Y‖² + h‖Y'‖²` (trace).
//!
//! With them each compression term costs a fraction `δ_c` of the slice's `EI‖Y''‖²` plus
//! `24|S|/h²·‖Y‖²`, and each follower term `c` a fraction `δ_f` plus `37|c|/h²·‖Y‖²`. Summed:
//! `Re λ ≥ −C` and `|Im λ| ≤ u_f(Re λ + C)/(1 − δ_c − u_f) + C_f` (`u_f = 2δ_f`), `C` and `C_f`
//! the largest per-slice sums divided by `m̄`.

use mstmm_topology::{BeamEnd, BoundaryKind, ComponentKind};
use std::f64::consts::PI;

/// `C₁ = 1/π² + 24/π⁴` of the interpolation inequality.
const C1: f64 = 1.0 / (PI * PI) + 24.0 / (PI * PI * PI * PI);

/// One slice of constant properties of a beam.
#[derive(Debug, Clone, Copy)]
struct Slice {
    beam: usize,
    x0: f64,
    length: f64,
    ei: f64,
    mass: f64,
    axial: f64,
}

/// The provable region of one part's spectrum.
#[derive(Debug, Clone, Default)]
pub(crate) struct SpectrumBounds {
    /// Per slice: `(EI, m̄, length, |S| if compressed else 0, follower coefficients at its ends)`.
    slices: Vec<(f64, f64, f64, f64, f64, f64)>,
}

impl SpectrumBounds {
    /// The bounds of the part made of `components` under the seed's convention.
    pub fn new(components: &[mstmm_topology::Component], boundaries: &[mstmm_topology::Boundary]) -> Self {
        // Beam ends where `Y` or `Θ` is held: the end term `S·Y'·conj Y` vanishes there.
        let held = |beam: usize, end: BeamEnd| {
            boundaries.iter().any(|b| match b.kind {
                BoundaryKind::BeamEnd {
                    beam: bb,
                    end: e,
                    condition,
                } => {
                    let z = condition.known_zero();
                    bb == beam && e == end && (z[0] || z[1])
                }
                _ => false,
            })
        };
        let mut slices = Vec::new();
        for c in components {
            if let ComponentKind::Piece { beam, x0, segments, .. } = &c.kind {
                let mut x = *x0;
                for s in segments {
                    slices.push(Slice {
                        beam: *beam,
                        x0: x,
                        length: s.length(),
                        ei: s.ei(),
                        mass: s.mass_per_length(),
                        axial: s.axial_force(),
                    });
                    x += s.length();
                }
            }
        }
        slices.sort_by(|a, b| a.beam.cmp(&b.beam).then(a.x0.total_cmp(&b.x0)));
        // Follower coefficients at each slice's start and end: half of a jump to each side, the
        // whole axial force at a beam's ends.
        let n = slices.len();
        let mut left = vec![0.0; n];
        let mut right = vec![0.0; n];
        for i in 0..n {
            let first = i == 0 || slices[i - 1].beam != slices[i].beam;
            let last = i + 1 == n || slices[i + 1].beam != slices[i].beam;
            if first && !held(slices[i].beam, BeamEnd::Start) {
                left[i] += slices[i].axial.abs();
            }
            if last {
                if !held(slices[i].beam, BeamEnd::End) {
                    right[i] += slices[i].axial.abs();
                }
            } else {
                let jump = 0.5 * (slices[i + 1].axial - slices[i].axial).abs();
                right[i] += jump;
                left[i + 1] += jump;
            }
        }
        Self {
            slices: slices
                .iter()
                .enumerate()
                .map(|(i, s)| (s.ei, s.mass, s.length, (-s.axial).max(0.0), left[i], right[i]))
                .collect(),
        }
    }

    /// `(C, C_f)`: the largest per-slice `(compression + follower)` and `follower` constants
    /// (rad²/s²) for the fractions `δ_c` (compression) and `δ_f` (each follower term).
    fn constants(&self, delta_c: f64, delta_f: f64) -> (f64, f64) {
        let mut total = 0.0_f64;
        let mut follower = 0.0_f64;
        for &(ei, mass, length, compression, cl, cr) in &self.slices {
            if !(mass > 0.0 && length > 0.0 && ei > 0.0) {
                continue;
            }
            let mut c = 0.0;
            if compression > 0.0 {
                // Pieces of length h with |S|·C₁·h² ≤ δ_c·EI.
                let h_max = (delta_c * ei / (C1 * compression)).sqrt();
                let pieces = (length / h_max).ceil().max(1.0);
                let h = length / pieces;
                c += 24.0 * compression / (h * h * mass);
            }
            let mut f = 0.0;
            for coefficient in [cl, cr] {
                if coefficient > 0.0 {
                    // |c|·h²·(3C₁ + 1)/2 ≤ δ_f·EI on a piece at most half the slice.
                    let h = (2.0 * delta_f * ei / (coefficient * (3.0 * C1 + 1.0)))
                        .sqrt()
                        .min(0.5 * length);
                    f += 37.0 * coefficient / (h * h * mass);
                }
            }
            total = total.max(c + f);
            follower = follower.max(f);
        }
        (total, follower)
    }

    /// A lower bound of `Re λ` over every root (`≤ 0`).
    pub fn floor(&self) -> f64 {
        -self.constants(0.25, 0.125).0
    }

    /// Whether the part has follower terms (a non-self-adjoint problem: complex roots possible).
    pub fn has_followers(&self) -> bool {
        self.slices.iter().any(|s| s.4 > 0.0 || s.5 > 0.0)
    }

    /// An upper bound of `|Im λ|` over the roots with `Re λ ≤ lambda_max` (`0` without follower
    /// terms: the spectrum is real), the best over a few follower fractions `δ_f`.
    pub fn height(&self, lambda_max: f64) -> f64 {
        if !self.has_followers() {
            return 0.0;
        }
        let delta_c = 0.25;
        [0.125, 1.0 / 32.0, 1.0 / 128.0, 1.0 / 512.0, 1.0 / 2048.0, 1.0 / 8192.0]
            .iter()
            .map(|&delta_f| {
                let (c, cf) = self.constants(delta_c, delta_f);
                let u = 2.0 * delta_f;
                u * (lambda_max.max(-c) + c) / (1.0 - delta_c - u) + cf
            })
            .fold(f64::INFINITY, f64::min)
    }
}
