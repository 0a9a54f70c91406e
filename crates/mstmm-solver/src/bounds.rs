//! A region of the `λ = ω²` plane that provably holds every root with `Re λ ≤ λ_max`: a floor
//! of `Re λ` and a bound of `|Im λ|`, from the weak form of the beam equations (derivation in
//! `docs/theory.md`, "The certified region").
//!
//! For an eigenpair `(λ, Y)` (complex `Y`), `λ·m(Y,Y) = a(Y,Y) + f(Y,Y)`: `m ≥ Σ∫m̄|Y|²` (lumped
//! masses only add), `a = Σ∫EI|Y''|² + Σ∫S|Y'|² + springs` is Hermitian (springs ≥ 0 are dropped
//! from below, tension `S > 0` too), and `f` holds the follower terms.
//! Under the seed's convention (`Q = EI·Y'''` continuous) they are a point term
//! `c·Y'(x)·conj Y(x)` wherever `S` jumps (`c = ΔS`) and at the beam ends (`c = S`). In the `V`
//! state (inertial and dead models, `V = EI·Y''' − S·Y'` continuous) the weak form of
//! `(EI·Y'')'' − (S·Y')'` has no such terms (its boundary terms `[V·Ȳ − M·Ȳ']` vanish at free
//! ends and are symmetric at springs); the one follower term is the thrust `T` of the inertial
//! model at its beam's start (`c = T`, the force `T·Θ` of `FollowerForce`). On every slice (a piece of constant properties) two inequalities
//! with explicit constants hold for any `h` up to its length:
//!
//! * `‖Y'‖² ≤ C₁h²‖Y''‖² + 24h⁻²‖Y‖²` on `[0, h]`, `C₁ = 1/π² + 24/π⁴` (interpolation);
//! * `|Y(0)|² ≤ (2/h)‖Y‖² + h‖Y'‖²` (trace).
//!
//! With them the compression costs a fraction `δ_c` of a beam's `EI‖Y''‖²` plus
//! `24|S|/h²·‖Y‖²`, and its follower terms `c` together a fraction `δ_F` plus `Σ 37|c|/h²·‖Y‖²`.
//! Summed: `Re λ ≥ −C` and `|Im λ| ≤ δ_F(Re λ + C)/(1 − δ_c − δ_F) + C_f`, `C` and `C_f` the
//! largest per-beam sums divided by `m̄`.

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
    /// `κGA` (`+∞` without shear deformation).
    shear: f64,
    /// Whether the slice's state is the seed's (`Q` continuous): jumps of `S` and the ends are
    /// then follower terms.
    seed_state: bool,
}

/// The provable region of one part's spectrum: per beam, its worst-case properties and its
/// follower coefficients.
#[derive(Debug, Clone, Default)]
pub(crate) struct SpectrumBounds {
    /// Per beam: `(length, EI_min, m̄_min, largest compression |S|, follower coefficients)`.
    beams: Vec<Group>,
    /// The same per slice (a piece of constant properties), each follower term on one slice
    /// next to its point (a jump split in halves, one to each side).
    slices: Vec<Group>,
}

/// A stretch of beam bounded as one: `(length, EI_min, m̄_min, largest compression |S|,
/// follower coefficients, κGA_min)` (`κGA_min = +∞` where no segment deforms in shear).
type Group = (f64, f64, f64, f64, Vec<f64>, f64);

impl SpectrumBounds {
    /// The bounds of the part made of `components`, with the follower forces `followers` of the
    /// inertial model (each beam's state, `Q` or `V`, read from its segments).
    ///
    /// Each beam is bounded as a whole with its softest `EI`, lightest `m̄` and largest
    /// compression (`∫EI|Y''|² ≥ EI_min∫|Y''|²`, `∫m̄|Y|² ≥ m̄_min∫|Y|²`): `Y` is in `H²` along the
    /// whole beam, so the pieces of the inequalities may cross segment and attachment points
    /// (short slices between attachments would otherwise make the constants huge).
    pub fn new(
        components: &[mstmm_topology::Component],
        boundaries: &[mstmm_topology::Boundary],
        followers: &[mstmm_topology::Follower],
    ) -> Self {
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
                        shear: s.shear_stiffness().unwrap_or(f64::INFINITY),
                        seed_state: s.shear_entry() == mstmm_elements::ShearEntry::Q,
                    });
                    x += s.length();
                }
            }
        }
        slices.sort_by(|a, b| a.beam.cmp(&b.beam).then(a.x0.total_cmp(&b.x0)));
        let mut beams = Vec::new();
        let mut per_slice: Vec<Group> = Vec::new();
        let mut i = 0;
        while i < slices.len() {
            let beam = slices[i].beam;
            let mut j = i;
            while j < slices.len() && slices[j].beam == beam {
                j += 1;
            }
            let run = &slices[i..j];
            let length: f64 = run.iter().map(|s| s.length).sum();
            let ei = run.iter().map(|s| s.ei).fold(f64::INFINITY, f64::min);
            let mass = run.iter().map(|s| s.mass).fold(f64::INFINITY, f64::min);
            let compression = run.iter().map(|s| (-s.axial).max(0.0)).fold(0.0, f64::max);
            let shear = run.iter().map(|s| s.shear).fold(f64::INFINITY, f64::min);
            // Follower terms of the seed's state: the axial force at a free end, every jump
            // between slices (a beam's slices share one state). In the `V` state: none but the
            // thrust of the inertial model.
            let seed = |k: usize| run[k].seed_state;
            // (At a start where `Y` or `Θ` is held the term `T·Y'·conj Y` vanishes.)
            let start = run[0].x0;
            let thrusts: Vec<(f64, f64)> = followers
                .iter()
                .filter(|f| f.beam == beam && f.thrust != 0.0)
                .filter(|f| !(f.x <= start && held(beam, BeamEnd::Start)))
                .map(|f| (f.x, f.thrust.abs()))
                .collect();
            let mut beam_followers = Vec::new();
            if seed(0) && !held(beam, BeamEnd::Start) {
                beam_followers.push(run[0].axial.abs());
            }
            if seed(run.len() - 1) && !held(beam, BeamEnd::End) {
                beam_followers.push(run[run.len() - 1].axial.abs());
            }
            for (k, w) in run.windows(2).enumerate() {
                if seed(k) && seed(k + 1) {
                    beam_followers.push((w[1].axial - w[0].axial).abs());
                }
            }
            beam_followers.extend(thrusts.iter().map(|t| t.1));
            beam_followers.retain(|&c| c > 0.0);
            beams.push((length, ei, mass, compression, beam_followers, shear));
            for (k, s) in run.iter().enumerate() {
                let mut f = Vec::new();
                if seed(k) {
                    if k == 0 && !held(beam, BeamEnd::Start) {
                        f.push(s.axial.abs());
                    }
                    if k + 1 == run.len() && !held(beam, BeamEnd::End) {
                        f.push(s.axial.abs());
                    }
                    if k > 0 && seed(k - 1) {
                        f.push(0.5 * (s.axial - run[k - 1].axial).abs());
                    }
                    if k + 1 < run.len() && seed(k + 1) {
                        f.push(0.5 * (run[k + 1].axial - s.axial).abs());
                    }
                }
                // The thrust on the slice holding its point (the first one at or after it, the
                // last if it lies beyond): its piece of the inequalities lies within the slice.
                let last = k + 1 == run.len();
                let end = s.x0 + s.length;
                for &(x, t) in &thrusts {
                    let inside = x >= s.x0 && x < end;
                    if inside || (k == 0 && x < s.x0) || (last && x >= end) {
                        f.push(t);
                    }
                }
                f.retain(|&c| c > 0.0);
                per_slice.push((s.length, s.ei, s.mass, (-s.axial).max(0.0), f, s.shear));
            }
            i = j;
        }
        Self {
            beams,
            slices: per_slice,
        }
    }

    /// The partitions bounded (each gives a valid bound; the best is taken).
    fn partitions(&self) -> [&[Group]; 2] {
        [&self.beams, &self.slices]
    }

    /// A lower bound of `Re λ` over every root (`≤ 0`).
    pub fn floor(&self) -> f64 {
        // Any fractions with δ_c + δ_F ≤ 1 bound the floor; with shear deformation the
        // compression's share of the shear energy may need more than a quarter.
        let fractions: &[(f64, f64)] = if self.has_shear() {
            &[(0.25, 0.25), (0.6, 0.3), (0.85, 0.1)]
        } else {
            &[(0.25, 0.25)]
        };
        self.partitions()
            .iter()
            .flat_map(|g| {
                fractions
                    .iter()
                    .flat_map(move |&(c, f)| self.shear_sets().iter().map(move |k| -group_constants(g, c, f, k).0))
            })
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Whether a beam of the part deforms in shear (Timoshenko segments).
    fn has_shear(&self) -> bool {
        self.beams.iter().any(|b| b.5.is_finite())
    }

    /// The constants of the inequalities with shear deformation to try (each gives a valid
    /// bound): one set without Timoshenko segments (it is not used), else every set of
    /// [`ShearConstants::all`].
    fn shear_sets(&self) -> &'static [ShearConstants] {
        if self.has_shear() {
            ShearConstants::all()
        } else {
            &ShearConstants::all()[..1]
        }
    }

    /// Whether the part has follower terms (a non-self-adjoint problem: complex roots possible).
    pub fn has_followers(&self) -> bool {
        self.beams.iter().any(|b| !b.4.is_empty())
    }

    /// An upper bound of `|Im λ|` over the roots with `Re λ ≤ lambda_max` (`0` without follower
    /// terms: the spectrum is real), the best over a few follower fractions `δ_F`.
    pub fn height(&self, lambda_max: f64) -> f64 {
        if !self.has_followers() {
            return 0.0;
        }
        let compression_fractions: &[f64] = if self.has_shear() { &[0.25, 0.5] } else { &[0.25] };
        let mut best = f64::INFINITY;
        for g in self.partitions() {
            for &delta_c in compression_fractions {
                for u in [0.25, 1.0 / 16.0, 1.0 / 64.0, 1.0 / 256.0, 1.0 / 1024.0, 1.0 / 4096.0] {
                    for k in self.shear_sets() {
                        let (c, cf) = group_constants(g, delta_c, u, k);
                        best = best.min(u * (lambda_max.max(-c) + c) / (1.0 - delta_c - u) + cf);
                    }
                }
            }
        }
        best
    }
}

/// `(C, C_f)` of a partition into groups: the largest per-group `(compression + follower)` and
/// `follower` constants (rad²/s²), the compression costing the fraction `δ_c` of a group's
/// bending energy and its follower terms `δ_F` together (each piece of the inequalities lies
/// within its group, at most half of it for a follower term).
/// The constants of the two inequalities on a piece `[0, h]` of a beam that deforms in shear
/// (`Y' = ψ + γ`, `ψ` the section rotation; docs/theory.md §9.8):
/// `‖Y'‖² ≤ c_bend·h²‖ψ'‖² + c_y·h⁻²‖Y‖² + c_gamma·‖γ‖²` and
/// `|ψ(0)·Y(0)| ≤ f_bend·h²‖ψ'‖² + f_y·h⁻²‖Y‖² + f_gamma·‖γ‖²`.
#[derive(Debug, Clone, Copy)]
struct ShearConstants {
    c_bend: f64,
    c_y: f64,
    c_gamma: f64,
    f_bend: f64,
    f_y: f64,
    f_gamma: f64,
}

impl ShearConstants {
    /// The constants for the free parameters of the derivation: `β` (and `1 − β`) and `ε`
    /// split the mean and the oscillation of `Y'`, `(α, b, χ)` (summing to 1) those of `ψ`,
    /// `t` weighs `|ψ(0)|²` against `|Y(0)|²`.
    fn new(beta: f64, eps: f64, (alpha, b, chi): (f64, f64, f64), t: f64) -> Self {
        let pi2 = PI * PI;
        // ‖Y'‖²: the mean by the weight x(h − x) (‖w‖²·h/(∫w)² = 1.2, ‖w'‖²/(∫w)²·h³ = 12),
        // the oscillation by Wirtinger on ψ.
        let k = 1.0 + 1.2 / beta;
        let (c_bend, c_y, c_gamma) = (k * (1.0 + eps) / pi2, 12.0 / (1.0 - beta), k * (1.0 + 1.0 / eps));
        // ‖ψ‖² the same way, then the traces |f(0)|² ≤ (2/h)‖f‖² + h‖f'‖².
        let (a_bend, a_y, a_gamma) = ((1.0 + 1.2 / chi) / pi2, 12.0 / alpha, 1.2 / b);
        Self {
            c_bend,
            c_y,
            c_gamma,
            f_bend: 0.5 * t * (2.0 * a_bend + 1.0) + c_bend / (2.0 * t),
            f_y: t * a_y + (2.0 + c_y) / (2.0 * t),
            f_gamma: t * a_gamma + c_gamma / (2.0 * t),
        }
    }

    /// The sets tried: a grid of the free parameters.
    fn all() -> &'static [ShearConstants] {
        static SETS: std::sync::OnceLock<Vec<ShearConstants>> = std::sync::OnceLock::new();
        SETS.get_or_init(|| {
            let mut v = Vec::new();
            for beta in [0.9, 0.5, 0.2] {
                for eps in [9.0, 1.0, 0.25] {
                    for split in [(0.05, 0.9, 0.05), (0.3, 0.4, 0.3), (0.6, 0.2, 0.2)] {
                        for t in [1.0, 0.3, 3.0] {
                            v.push(ShearConstants::new(beta, eps, split, t));
                        }
                    }
                }
            }
            v
        })
    }
}

fn group_constants(groups: &[Group], delta_c: f64, delta_followers: f64, k: &ShearConstants) -> (f64, f64) {
    let mut total = 0.0_f64;
    let mut follower = 0.0_f64;
    for (length, ei, mass, compression, followers, shear) in groups {
        let (length, ei, mass, compression, shear) = (*length, *ei, *mass, *compression, *shear);
        if !(mass > 0.0 && length > 0.0 && ei > 0.0) {
            if compression > 0.0 || !followers.is_empty() {
                // A massless loaded stretch: no bound from it.
                return (f64::INFINITY, f64::INFINITY);
            }
            continue;
        }
        // The constants of the interpolation and trace inequalities, Euler–Bernoulli or with
        // shear deformation (`Y' = ψ + γ`, docs/theory.md §9.8): `(C_bend, C_Y, C_γ)` of
        // `‖Y'‖² ≤ C_bend·h²‖ψ'‖² + C_Y·h⁻²‖Y‖² + C_γ‖γ‖²` and `(F_bend, F_Y, F_γ)` of
        // `|ψ(0)·Y(0)| ≤ F_bend·h²‖ψ'‖² + F_Y·h⁻²‖Y‖² + F_γ‖γ‖²` on a piece `[0, h]`.
        let timoshenko = shear.is_finite();
        let (c_bend, c_y, c_gamma) = if timoshenko {
            (k.c_bend, k.c_y, k.c_gamma)
        } else {
            (C1, 24.0, 0.0)
        };
        let (f_bend, f_y, f_gamma) = if timoshenko {
            (k.f_bend, k.f_y, k.f_gamma)
        } else {
            (0.0, 37.0, 0.0)
        };
        let mut c = 0.0;
        if compression > 0.0 {
            // The shear energy pays for the compression's `C_γ·‖γ‖²`: at most its fraction δ_c.
            if c_gamma * compression > delta_c * shear {
                return (f64::INFINITY, f64::INFINITY);
            }
            // Pieces of length h with |S|·C_bend·h² ≤ δ_c·EI.
            let h_max = (delta_c * ei / (c_bend * compression)).sqrt();
            let pieces = (length / h_max).ceil().max(1.0);
            let h = length / pieces;
            c += c_y * compression / (h * h * mass);
        }
        let mut f = 0.0;
        let delta_f = delta_followers / followers.len().max(1) as f64;
        for &coefficient in followers {
            if f_gamma * coefficient > delta_f * shear {
                return (f64::INFINITY, f64::INFINITY);
            }
            // |c|·h²·F_bend ≤ δ_f·EI on a piece at the point.
            let h = if timoshenko {
                (delta_f * ei / (coefficient * f_bend)).sqrt()
            } else {
                (2.0 * delta_f * ei / (coefficient * (3.0 * C1 + 1.0))).sqrt()
            }
            .min(0.5 * length);
            f += f_y * coefficient / (h * h * mass);
        }
        total = total.max(c + f);
        follower = follower.max(f);
    }
    (total, follower)
}
