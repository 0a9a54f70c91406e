//! What the search needs to know of a part before it evaluates anything: the growth of each
//! path's condensed transfer product (where `Δ` is taken from the stacked matrix), Weyl's
//! length (how many roots to expect below `ω`) and a frequency scale (the first scan).

use super::weyl::{wave_length, Weyl};
use mstmm_compiler::CompiledPart;
use mstmm_elements::PointElement;
use mstmm_topology::ComponentKind;
use std::f64::consts::PI;

/// The growth of one path's condensed transfer product at `|ω|`: `ln` of how far its entries
/// can exceed the result they cancel to, `wave·√ω + static + Σ ln(1 + mass·ω²)`.
///
/// The beams give `Σβl` (`βl = l·(m̄ω²/EI)^{1/4}`, the `cosh βl` of their exponentials) and
/// `Σ l·√(|S|/EI)` (the axial force); each point element and spring gives `ln(1 + κ)` with its
/// dimensionless stiffness against the beam's bending stiffness `EI/L³` (a stiff ground spring
/// or a heavy mass puts `κ·Y` into `Q`, which the next beam turns back into `κ·Y`; a soft
/// spring between beams puts `Q/K` into `Y`).
#[derive(Debug, Clone, Default)]
pub(super) struct PathGrowth {
    wave: f64,
    static_: f64,
    /// `m·L³/EI + J·L/EI` of the lumped masses on the path.
    masses: Vec<f64>,
    /// The Timoshenko segments on the path (their growth is evaluated,
    /// [`BeamSegment::growth_bound`](mstmm_elements::BeamSegment::growth_bound)).
    timoshenko: Vec<mstmm_elements::BeamSegment>,
}

impl PathGrowth {
    pub(super) fn at(&self, omega_abs: f64) -> f64 {
        let w2 = omega_abs * omega_abs;
        let t: f64 = self
            .timoshenko
            .iter()
            .map(|s| s.length() * s.growth_bound(omega_abs))
            .sum();
        self.wave * omega_abs.sqrt() + t + self.static_ + self.masses.iter().map(|m| (m * w2).ln_1p()).sum::<f64>()
    }
}

/// What the growth estimate and the frequency scale need of one beam of a part.
#[derive(Debug, Clone, Copy)]
struct BeamScales {
    /// Length, m.
    length: f64,
    /// Softest `EI` of its segments.
    ei: f64,
    /// Heaviest `m̄` of its segments.
    mass: f64,
    /// Smallest axial force of its segments (tension positive).
    axial: f64,
}

/// The scales of one part.
pub(super) struct Scales {
    /// Growth of the condensed transfer products, per path from a tip to the root.
    pub growth: Vec<PathGrowth>,
    /// Weyl's estimate of the number of roots below `ω`.
    pub weyl: Weyl,
    /// The first free–free frequency of the softest beam (rad/s).
    pub omega_scale: f64,
}

impl Scales {
    /// The scales of `compiled`.
    pub fn of(compiled: &CompiledPart) -> Self {
        // Per beam of the part: its length, softest EI, heaviest m̄ and smallest axial force
        // (tension positive).
        let mut beams: std::collections::BTreeMap<usize, BeamScales> = Default::default();
        for c in &compiled.part.components {
            if let ComponentKind::Piece { beam, x1, segments, .. } = &c.kind {
                let b = beams.entry(*beam).or_insert(BeamScales {
                    length: 0.0,
                    ei: f64::INFINITY,
                    mass: 0.0,
                    axial: f64::INFINITY,
                });
                b.length = b.length.max(*x1);
                for s in segments {
                    b.ei = b.ei.min(s.ei());
                    b.mass = b.mass.max(s.mass_per_length());
                    b.axial = b.axial.min(s.axial_force());
                }
            }
        }
        // The largest bending scale EI/L³ over the beams of the part, each beam with its softest
        // EI (for springs between beams).
        let beam_stiffness = beams
            .values()
            .filter(|b| b.length > 0.0)
            .map(|b| b.ei / b.length.powi(3))
            .fold(0.0_f64, f64::max);
        let growth = compiled
            .equations
            .paths
            .iter()
            .map(|path| {
                let mut g = PathGrowth::default();
                for f in path {
                    match &compiled.part.components[f.component].kind {
                        ComponentKind::Piece { segments, .. } => {
                            for s in segments {
                                if s.is_euler_bernoulli() {
                                    g.wave += wave_length(s);
                                    g.static_ += s.length() * (s.axial_force().abs() / s.ei()).sqrt();
                                } else {
                                    g.timoshenko.push(*s);
                                }
                            }
                        }
                        ComponentKind::Point { beam, element, .. } => {
                            // A point element adds f·Y to Q and c·Θ to M; against the bending
                            // stiffness of its beam, κ = |f|·L³/EI + |c|·L/EI.
                            let (l, ei) = beams.get(beam).map_or((1.0, 1.0), |b| (b.length, b.ei));
                            let term = match *element {
                                PointElement::GroundSpring { stiffness, arm } => {
                                    (stiffness * (l.powi(3) + arm * arm * l) / ei, 0.0)
                                }
                                // |K(ω)| ≤ K(1 + η) + c|ω| ≤ K(1 + η) + c(1 + ω²)/2.
                                PointElement::DampedGroundSpring {
                                    stiffness,
                                    damping,
                                    arm,
                                } => {
                                    let lever = (l.powi(3) + arm * arm * l) / ei;
                                    let c = 0.5 * damping.coefficient;
                                    ((stiffness * (1.0 + damping.loss_factor) + c) * lever, c * lever)
                                }
                                PointElement::RotationalGroundSpring { stiffness } => (stiffness * l / ei, 0.0),
                                PointElement::LumpedMass {
                                    mass,
                                    rotary_inertia,
                                    offset,
                                } => (
                                    0.0,
                                    mass * l.powi(3) / ei + (rotary_inertia + mass * offset * offset) * l / ei,
                                ),
                            };
                            if term.1 > 0.0 {
                                g.masses.push(term.1);
                            }
                            if term.0 > 0.0 {
                                g.static_ += term.0.ln_1p();
                            }
                        }
                        ComponentKind::Spring { element, .. } => {
                            // A spring on the path adds Q/K to Y: κ = (EI/L³)/K. A dashpot alone
                            // (K = 0) has the flexibility 1/(iωc), unbounded near ω = 0: its
                            // paths count as grown past COARSE_GROWTH, so that Δ comes from the
                            // stacked matrix.
                            if element.stiffness() > 0.0 {
                                g.static_ += (beam_stiffness / element.stiffness()).ln_1p();
                            } else {
                                g.static_ += 2.0 * super::COARSE_GROWTH;
                            }
                        }
                        ComponentKind::Body { .. } => {}
                    }
                }
                g
            })
            .collect();
        let mut weyl = Weyl::default();
        for c in &compiled.part.components {
            if let ComponentKind::Piece { segments, .. } = &c.kind {
                let eb: f64 = segments
                    .iter()
                    .filter(|s| s.is_euler_bernoulli())
                    .map(wave_length)
                    .sum();
                if eb.is_finite() {
                    weyl.length += eb;
                }
                weyl.timoshenko
                    .extend(segments.iter().filter(|s| !s.is_euler_bernoulli()).copied());
            }
        }
        // Frequency scale: the first free–free bending frequency 22.37·√(EI/(m̄L⁴)) of each
        // beam, raised by the string term (π/L)·√(S/m̄) of a beam in tension throughout;
        // smallest over beams.
        let mut scale = f64::INFINITY;
        for b in beams.values() {
            let (l, m) = (b.length, b.mass);
            if l > 0.0 && m > 0.0 {
                let bending = 22.37_f64.powi(2) * b.ei / (m * l.powi(4));
                scale = scale.min((bending + PI * PI * b.axial.max(0.0) / (m * l * l)).sqrt());
            }
        }
        if !scale.is_finite() {
            scale = 1.0;
        }
        Scales {
            growth,
            weyl,
            omega_scale: scale,
        }
    }
}
