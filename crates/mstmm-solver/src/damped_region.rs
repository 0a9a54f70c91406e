//! A region of the complex `ω` plane that provably holds every root of a damped part with
//! `0 ≤ Re ω ≤ W` (derivation in `docs/theory.md` §10, "Dampers").
//!
//! For an eigenpair `(ω, Y)` (time dependence `e^{iωt}`) the weak form gives
//! `ω²·m − iω·c − (k + i·l) = 0` with `m = M(Y, Y) > 0` (kinetic), `c = Σ c_d|Δy_d|² ≥ 0`
//! (dashpots), `k = a(Y, Y) + f(Y, Y)` (the undamped stiffness form, followers included) and
//! `l = Σ η_s K_s|Δy_s|² ≥ 0` (loss factors, `Re ω > 0`). With `r = c/m`, `μ = (k + i·l)/m`,
//! `p = Re μ` and `ω = u + iv`:
//!
//! * `u² − v² + v·r = p` and `u·(2v − r) = Im μ` (real and imaginary parts);
//! * `p ≥ −C` (the floor of the undamped region, `bounds`), `|Im μ| ≤ J` with `J` the undamped
//!   height plus `η_max·(p + C)` (the springs' energy is at most `m·(p + C)`);
//! * `r ≤ A_R + K_R·((p + C)/(1 − δ))^{1/4}`: at each dashpot end `x₀` of an Euler–Bernoulli
//!   beam the trace and interpolation inequalities on a piece `[x₀, x₀ ± h]` give
//!   `|Y(x₀)|² ≤ 26/h·‖Y‖² + C₁h³‖Y''‖² ≤ m·(α/h + β·h³·P)`, `α = 26/m̄_min`, `β = C₁/EI_min`,
//!   `P = (p + C)/(1 − δ)` bounding the bending energy over `m` (`δ = ½`, the fractions of the
//!   floor); its minimum over `h` up to the longer side `L_e` of the beam is at most
//!   `α/L_e + (4/3)·α^{3/4}(3β)^{1/4}·P^{1/4}`.
//!
//! Since `p ≤ u² + r²/4`, `r ≤ a + b·√r` with `a = A_R + K̃·(W² + C)^{1/4}`, `b = K̃/√2`,
//! `K̃ = K_R·(1 − δ)^{−1/4}`: `r ≤ r* = ((b + √(b² + 4a))/2)²`. Then
//! `v ≤ min((r* + √(r*² + 4(u² + C)))/2, r*/2 + J/(2u))` and
//! `v ≥ max(−√(u² + C), −J/(2u))`, maximised and minimised over `u ∈ (0, W]`.

use crate::bounds::{SpectrumBounds, C1};

/// A dashpot of a part: its coefficient and its ends on beams (one end: to ground).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DashpotEnds {
    /// The damper's name (for errors).
    pub name: String,
    /// `c`, N·s/m.
    pub coefficient: f64,
    /// `(beam, x)` of each end on a beam (one or two).
    pub ends: Vec<(usize, f64)>,
}

/// The provable box `0 ≤ Re ω ≤ W`, `v_lo ≤ Im ω ≤ v_hi` of a damped part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct DampedBox {
    /// Lower bound of `Im ω`.
    pub v_lo: f64,
    /// Upper bound of `Im ω`.
    pub v_hi: f64,
    /// The bound `r*` of `c/m`.
    pub r_max: f64,
}

/// Why no region could be bounded.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum RegionRefusal {
    /// A dashpot end lies on a beam with shear deformation (no `H²` trace inequality).
    DashpotOnTimoshenko { damper: String },
    /// The undamped region itself is unbounded (a massless loaded stretch).
    Unbounded,
}

/// The box of the roots with `0 ≤ Re ω ≤ w` of the part with the undamped `bounds`, the
/// dashpots `dashpots` and the largest loss factor `eta_max`.
pub(crate) fn damped_box(
    bounds: &SpectrumBounds,
    dashpots: &[DashpotEnds],
    eta_max: f64,
    w: f64,
) -> Result<DampedBox, RegionRefusal> {
    let floor = 1.05 * bounds.floor();
    if !floor.is_finite() {
        return Err(RegionRefusal::Unbounded);
    }
    let c = (-floor).max(0.0);
    let delta: f64 = 0.5;
    let (mut a_r, mut k_r) = (0.0, 0.0);
    for d in dashpots {
        if bounds.has_shear() {
            return Err(RegionRefusal::DashpotOnTimoshenko { damper: d.name.clone() });
        }
        // |y_a − y_b|² ≤ 2|y_a|² + 2|y_b|².
        let weight = if d.ends.len() == 2 { 2.0 } else { 1.0 } * d.coefficient;
        for &(beam, x) in &d.ends {
            let Some((length, ei, mass, euler_bernoulli)) = bounds.beam(beam) else {
                return Err(RegionRefusal::Unbounded);
            };
            if !euler_bernoulli {
                return Err(RegionRefusal::DashpotOnTimoshenko { damper: d.name.clone() });
            }
            if !(mass > 0.0 && ei > 0.0 && length > 0.0) {
                return Err(RegionRefusal::Unbounded);
            }
            let side = x.max(length - x);
            let alpha = 26.0 / mass;
            let beta = C1 / ei;
            a_r += weight * alpha / side;
            k_r += weight * (4.0 / 3.0) * alpha.powf(0.75) * (3.0 * beta).powf(0.25);
        }
    }
    let k_t = k_r * (1.0 - delta).powf(-0.25);
    let a = a_r + k_t * (w * w + c).powf(0.25);
    let b = k_t / std::f64::consts::SQRT_2;
    let r = if dashpots.is_empty() {
        0.0
    } else {
        (0.5 * (b + (b * b + 4.0 * a).sqrt())).powi(2)
    };
    let p_max = w * w + 0.25 * r * r;
    let height = if bounds.has_followers() {
        1.05 * bounds.height(p_max)
    } else {
        0.0
    };
    let j = height + eta_max * (p_max + c);
    if !(j.is_finite() && r.is_finite()) {
        return Err(RegionRefusal::Unbounded);
    }
    let upper = |u: f64| 0.5 * (r + (r * r + 4.0 * (u * u + c)).sqrt());
    let lower = |u: f64| -(u * u + c).sqrt();
    let (v_hi, v_lo) = if j == 0.0 {
        (upper(0.0), lower(0.0))
    } else {
        // min(upper, r/2 + J/2u) is largest where the increasing and the decreasing bounds
        // cross (or at W); max(lower, −J/2u) is smallest there too.
        let hi = crossing(w, |u| 0.5 * r + 0.5 * j / u - upper(u));
        let lo = crossing(w, |u| lower(u) + 0.5 * j / u);
        (upper(hi), lower(lo))
    };
    // A margin: roots may sit on the bounds themselves.
    let margin = 1e-3 * w.max(r).max(c.sqrt());
    Ok(DampedBox {
        v_lo: v_lo - margin,
        v_hi: v_hi + margin,
        r_max: r,
    })
}

/// The right end of a bracket of the root in `(0, w]` of the decreasing `g` (`w` if `g(w) ≥ 0`).
fn crossing(w: f64, g: impl Fn(f64) -> f64) -> f64 {
    if g(w) >= 0.0 {
        return w;
    }
    let (mut lo, mut hi) = (0.0, w);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if g(mid) >= 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}
