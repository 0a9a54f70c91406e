//! Modal quantities of mass-normalised mode shapes: generalised mass and stiffness,
//! participation factors and effective masses for lateral translation and for rotation about a
//! reference point, cumulative effective-mass fractions, kinetic and strain energy fractions,
//! and `Y, Θ, M, Q` at the model's stations (`docs/theory.md` §9.10).
//!
//! Everything here is computed from a [`ModeShape`] and the model alone: the state at any
//! point of a beam is transferred from the nearest sample of the same beam piece (samples are
//! exact states, not an interpolation basis) with the segment's transfer matrix
//! [`BeamSegment::transfer_over`](mstmm_elements::BeamSegment::transfer_over), and the
//! integrals use 5-point Gauss–Legendre on sub-intervals no longer than one wavelength
//! parameter (`βh ≤ 1`).
//!
//! **Axial geometry.** The model gives each beam its own `x`; the rigid rotation needs one
//! axial coordinate `z` for all of them. A spring is transverse, so its two ends lie at the
//! same `z`: the offsets `z = offset + x` follow from the springs between beams (the first beam
//! of every group of beams joined by springs starts at `z = 0`). When the springs disagree (a
//! spring between two points of one beam, or a loop whose positions do not close), no rigid
//! rotation exists that leaves every spring unstretched; [`ModalGeometry::consistent`] is then
//! `false` and the rotational quantities use the offsets of the first springs met.
//!
//! **Axial loads.** The generalised stiffness is the Rayleigh numerator of the weak form,
//! `∫EI·Y''² + ∫S·Y'² + Σ springs` plus the work of the non-conservative terms (the seed's
//! follower steps `−S_k·[Y·Θ]` at the ends of every segment, the inertial model's follower
//! thrust `−T·Y(0)·Θ(0)`). Since `K·φ = ω²·M·φ` for every eigenpair, `φᵀKφ = ω²·φᵀMφ` holds
//! for the non-symmetric problems too, so the equality with `ω²·m_gen` is a check under every
//! axial model. Mass orthogonality of the modes, and with it the sum rules of the effective
//! masses and the zero participation of elastic modes in rigid motions, only hold for the
//! self-adjoint problems: no thrust, or the `dead` model.

use crate::error::SolveError;
use crate::modes::{transfer_along, BeamShape, ModeShape, GAUSS5};
use crate::{Mode, Solver, Stability};
use mstmm_elements::{Direction, FollowerForce, PointElement};
use mstmm_topology::model::POSITION_TOLERANCE;
use mstmm_topology::{AxialModel, TopologyError, ValidModel};
use nalgebra::Vector4;
use serde::Serialize;
use std::collections::{BTreeMap, VecDeque};

/// The point about which rotational quantities are taken.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Reference {
    /// The centre of mass of the whole model (the default).
    #[default]
    CentreOfMass,
    /// A point of a beam: `(beam name, x from its start)`.
    Point(String, f64),
}

impl Reference {
    /// Reads `beam:x` (as the CLI's `--reference`); `cg` or `com` is the centre of mass.
    ///
    /// # Errors
    /// [`SolveError::InvalidOption`] naming `reference` when the text has no `:` or `x` is
    /// not a number.
    pub fn parse(text: &str) -> Result<Reference, SolveError> {
        if text == "cg" || text == "com" {
            return Ok(Reference::CentreOfMass);
        }
        let bad = |reason: String| SolveError::InvalidOption {
            option: "reference",
            reason,
        };
        let (beam, x) = text
            .rsplit_once(':')
            .ok_or_else(|| bad(format!("expected BEAM:X (or cg), got `{text}`")))?;
        let x: f64 = x
            .trim()
            .parse()
            .map_err(|_| bad(format!("`{x}` in `{text}` is not a number")))?;
        Ok(Reference::Point(beam.to_string(), x))
    }
}

/// The mass data of the model and the axial geometry of the rotational quantities.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModalGeometry {
    /// Axial position `z` of every beam's start (`z = offset + x`), in model order.
    pub offsets: Vec<f64>,
    /// Whether every spring between beams joins two points at the same `z` (a rigid rotation
    /// of the whole model then stretches no spring).
    pub consistent: bool,
    /// Total mass, kg: `Σ∫m̄ dx + Σ m`.
    pub total_mass: f64,
    /// Axial position of the centre of mass, m.
    pub centre_of_mass: f64,
    /// Axial position `z_ref` of the reference point, m.
    pub reference: f64,
    /// The reference as given: `"centre of mass"` or `"beam:x"`.
    pub reference_label: String,
    /// Moment of inertia about the reference point, kg·m²:
    /// `Σ∫m̄·(z − z_ref)² dx + Σ (m·(z − z_ref)² + J)`.
    pub inertia: f64,
}

/// A pair of quantities for lateral translation and for rotation about the reference point.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Pair {
    /// Lateral translation.
    pub translation: f64,
    /// Rotation about the reference point.
    pub rotation: f64,
}

/// The terms of the generalised stiffness.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct StiffnessTerms {
    /// Bending, `Σ∫M²/EI dx = Σ∫EI·Y''² dx`.
    pub bending: f64,
    /// Springs: `K·(Y_a − Y_b)²`, `K·Y²` to ground, `k·Θ²` rotational.
    pub springs: f64,
    /// Axial (geometric) term `Σ∫S·Y'² dx` (tension positive: negative under compression).
    pub axial: f64,
    /// Work of the non-conservative (follower) terms: `−Σ S_k·[Y·Θ]` over the segments of
    /// beams under the seed's model, `−T·Y(0)·Θ(0)` for an inertial follower thrust.
    pub follower: f64,
}

/// Kinetic and strain energy fractions of one mode.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct EnergyFractions {
    /// Kinetic energy per beam (its distributed mass and its lumped masses), as a fraction of
    /// the mode's total (sums to 1).
    pub kinetic: BTreeMap<String, f64>,
    /// Elastic strain energy per beam (bending) and per spring (between beams, to ground,
    /// rotational), as a fraction of their total (sums to 1); empty for a rigid-body mode.
    /// The axial and follower terms are not strain energy and are left out (see
    /// [`StiffnessTerms`]).
    pub strain: BTreeMap<String, f64>,
}

/// The state `Y, Θ, M, Q` of a mode at a station.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StationState {
    /// Displacement.
    #[serde(rename = "Y")]
    pub y: f64,
    /// Rotation (slope), rad per unit of the mass-normalised displacement.
    #[serde(rename = "Theta")]
    pub theta: f64,
    /// Bending moment.
    #[serde(rename = "M")]
    pub m: f64,
    /// Shear force: `Q = EI·Y'''` under the seed's model, `V = EI·Y''' − S·Y'` otherwise.
    #[serde(rename = "Q")]
    pub q: f64,
}

/// The modal quantities of one mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModalProperties {
    /// Generalised mass `Σ∫m̄Y² dx + Σ(mY² + JΘ²)`, recomputed from the shape: 1 for the
    /// mass-normalised shapes of [`Solver::mode_shape`](crate::Solver::mode_shape) up to the
    /// quadrature error.
    pub generalized_mass: f64,
    /// Generalised stiffness from the strain energy and the axial terms
    /// ([`StiffnessTerms`]); equals `ω²·generalized_mass` for an exact mode.
    pub generalized_stiffness: f64,
    /// Its terms.
    pub stiffness_terms: StiffnessTerms,
    /// Participation factors `Γ = φᵀ·M·r / m_gen` for the rigid translation `r` (`Y = 1`)
    /// and the rigid rotation about the reference (`Y = z − z_ref`, `Θ = 1`).
    pub participation: Pair,
    /// Effective masses `Γ²·m_gen`: kg for translation, kg·m² for rotation.
    pub effective_mass: Pair,
    /// Cumulative effective-mass fractions up to and including this mode (of the total mass
    /// and of the inertia about the reference), filled by [`accumulate`].
    pub cumulative: Pair,
    /// Energy fractions.
    pub energy: EnergyFractions,
    /// `Y, Θ, M, Q` at every station of the model, by name.
    pub stations: BTreeMap<String, StationState>,
}

/// Relative tolerance of the mode-sign rule: displacements within this fraction of the
/// largest one count as ties.
pub const SIGN_TIE_TOLERANCE: f64 = 1e-6;

/// The deterministic sign rule of every mode shape: the first sample, in model order (beams in
/// file order, then ascending `x`), whose `|Y|` is within [`SIGN_TIE_TOLERANCE`] of the largest
/// `|Y|` is made positive. Where two displacements tie (the antisymmetric modes of identical
/// boosters) rounding does not decide which one is largest, so the rule does not depend on it.
/// Applied by [`Solver::mode_shape`](crate::Solver::mode_shape).
pub fn apply_sign_rule(shape: &mut ModeShape) {
    let peak = shape
        .beams
        .iter()
        .flat_map(|b| b.y.iter())
        .fold(0.0_f64, |a, y| a.max(y.abs()));
    let Some(lead) = shape
        .beams
        .iter()
        .flat_map(|b| b.y.iter())
        .find(|y| y.abs() >= (1.0 - SIGN_TIE_TOLERANCE) * peak)
        .copied()
    else {
        return;
    };
    if lead < 0.0 {
        for b in shape.beams.iter_mut() {
            for v in
                b.y.iter_mut()
                    .chain(b.theta.iter_mut())
                    .chain(b.m.iter_mut())
                    .chain(b.q.iter_mut())
            {
                *v = -*v;
            }
        }
    }
}

/// The axial geometry and the mass data of `model` with the rotational reference `reference`.
///
/// # Errors
/// [`SolveError::Topology`] with [`TopologyError::UnknownBeam`] or
/// [`TopologyError::OutsideBeam`] naming `reference` for a reference point that is not on a
/// beam; [`SolveError::InvalidOption`] for a model without mass.
pub fn geometry(model: &ValidModel, reference: &Reference) -> Result<ModalGeometry, SolveError> {
    let nb = model.beams.len();
    let scale = model.beams.iter().map(|b| b.length).fold(0.0_f64, f64::max);
    // Offsets from the springs, breadth first from the first beam of each group.
    let mut offsets: Vec<Option<f64>> = vec![None; nb];
    let mut consistent = true;
    for start in 0..nb {
        if offsets[start].is_some() {
            continue;
        }
        offsets[start] = Some(0.0);
        let mut queue = VecDeque::from([start]);
        while let Some(b) = queue.pop_front() {
            for s in &model.springs {
                for (p, q) in [(s.a, s.b), (s.b, s.a)] {
                    if p.beam != b {
                        continue;
                    }
                    let z = offsets[b].unwrap_or(0.0) + p.x - q.x;
                    match offsets[q.beam] {
                        None => {
                            offsets[q.beam] = Some(z);
                            queue.push_back(q.beam);
                        }
                        Some(o) => {
                            if (o - z).abs() > POSITION_TOLERANCE * scale.max(1.0) * 10.0 {
                                consistent = false;
                            }
                        }
                    }
                }
            }
        }
    }
    let offsets: Vec<f64> = offsets.into_iter().map(|o| o.unwrap_or(0.0)).collect();
    // Mass and first moment.
    let (mut mass, mut first) = (0.0, 0.0);
    for (b, beam) in model.beams.iter().enumerate() {
        let mut x = 0.0;
        for s in &beam.segments {
            let (za, zb) = (offsets[b] + x, offsets[b] + x + s.length());
            mass += s.mass_per_length() * s.length();
            first += s.mass_per_length() * (zb * zb - za * za) / 2.0;
            x += s.length();
        }
    }
    for p in &model.points {
        if let PointElement::LumpedMass { mass: m, offset, .. } = p.element {
            mass += m;
            first += m * (offsets[p.at.beam] + p.at.x + offset);
        }
    }
    if mass.is_nan() || mass <= 0.0 {
        return Err(SolveError::InvalidOption {
            option: "reference",
            reason: "the model has no mass: no centre of mass and no effective masses".into(),
        });
    }
    let centre = first / mass;
    let (z_ref, label) = match reference {
        Reference::CentreOfMass => (centre, "centre of mass".to_string()),
        Reference::Point(beam, x) => {
            let b = model.beam_index(beam).ok_or_else(|| TopologyError::UnknownBeam {
                item: "reference".into(),
                beam: beam.clone(),
            })?;
            let len = model.beams[b].length;
            if !x.is_finite() || *x < -POSITION_TOLERANCE * len || *x > len * (1.0 + POSITION_TOLERANCE) {
                return Err(TopologyError::OutsideBeam {
                    item: "reference".into(),
                    beam: beam.clone(),
                    x: *x,
                    length: len,
                }
                .into());
            }
            (offsets[b] + x.clamp(0.0, len), format!("{beam}:{x}"))
        }
    };
    let mut inertia = 0.0;
    for (b, beam) in model.beams.iter().enumerate() {
        let mut x = 0.0;
        for s in &beam.segments {
            let (za, zb) = (offsets[b] + x - z_ref, offsets[b] + x + s.length() - z_ref);
            inertia += s.mass_per_length() * (zb.powi(3) - za.powi(3)) / 3.0;
            x += s.length();
        }
    }
    for p in &model.points {
        if let PointElement::LumpedMass {
            mass: m,
            rotary_inertia,
            offset,
        } = p.element
        {
            // A rigid body's centre of mass sits at `offset` from its mount point.
            let d = offsets[p.at.beam] + p.at.x + offset - z_ref;
            inertia += m * d * d + rotary_inertia;
        }
    }
    Ok(ModalGeometry {
        offsets,
        consistent,
        total_mass: mass,
        centre_of_mass: centre,
        reference: z_ref,
        reference_label: label,
        inertia,
    })
}

/// The samples of one beam of a shape, with the transfer from a sample to any point of its
/// piece.
struct BeamSamples<'a> {
    model: &'a ValidModel,
    beam: usize,
    shape: &'a BeamShape,
    omega_sq: f64,
}

impl BeamSamples<'_> {
    /// The state of sample `i`, and the follower thrust applied when it is the sample at the
    /// start of a beam under an inertial follower (that sample is the state before it).
    fn sample(&self, i: usize) -> Vector4<f64> {
        let s = self.shape;
        let z = Vector4::new(s.y[i], s.theta[i], s.m[i], s.q[i]);
        match self.model.beams[self.beam].follower_thrust() {
            Some(t) if i == 0 && s.x[0] == 0.0 => match FollowerForce::new(t) {
                Ok(f) => f.transfer::<f64>(Direction::Along) * z,
                Err(_) => z,
            },
            _ => z,
        }
    }

    /// The sample intervals `[x_i, x_{i+1}]` with `x_i < x_{i+1}`: each lies in one piece.
    fn intervals(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.shape.x.len().saturating_sub(1)).filter(|&i| self.shape.x[i] < self.shape.x[i + 1])
    }

    /// The interval that holds `x`: the last one, i.e. the side towards larger `x` where a
    /// state jumps.
    fn interval_of(&self, x: f64) -> Option<usize> {
        let xs = &self.shape.x;
        self.intervals().filter(|&i| xs[i] <= x && x <= xs[i + 1]).last()
    }

    /// The state at `x` in interval `i`, transferred from the nearer of its two samples.
    fn state_in(&self, i: usize, x: f64) -> Vector4<f64> {
        let xs = &self.shape.x;
        let from = if (x - xs[i]).abs() <= (xs[i + 1] - x).abs() {
            i
        } else {
            i + 1
        };
        // (No point element or body lies between a sample and `x` in its interval.)
        let segments = &self.model.beams[self.beam].segments;
        transfer_along(segments, 0.0, xs[from], x, self.omega_sq, self.sample(from))
    }

    /// The state at `x` (side towards larger `x` at a jump).
    fn state_at(&self, x: f64) -> Option<Vector4<f64>> {
        self.interval_of(x).map(|i| self.state_in(i, x))
    }
}

/// The state of `shape` at `x` on beam `beam` (the side towards larger `x` where `M` or `Q`
/// jumps, except at the beam's end), transferred from the nearest sample of the same piece.
/// `None` for an unknown beam or a point outside it.
pub fn state_at(model: &ValidModel, shape: &ModeShape, beam: usize, x: f64) -> Option<[f64; 4]> {
    let samples = BeamSamples {
        model,
        beam,
        shape: shape.beams.get(beam)?,
        omega_sq: shape.omega * shape.omega,
    };
    samples.state_at(x).map(|z| [z[0], z[1], z[2], z[3]])
}

/// The modal quantities of one mass-normalised shape (cumulative fractions zero: see
/// [`accumulate`]).
pub fn properties(model: &ValidModel, geometry: &ModalGeometry, shape: &ModeShape) -> ModalProperties {
    let w2 = shape.omega * shape.omega;
    let mut terms = StiffnessTerms::default();
    let (mut m_gen, mut g_t, mut g_r) = (0.0, 0.0, 0.0);
    let mut kinetic: BTreeMap<String, f64> = BTreeMap::new();
    let mut strain: BTreeMap<String, f64> = BTreeMap::new();
    let samplers: Vec<BeamSamples> = (0..model.beams.len())
        .map(|b| BeamSamples {
            model,
            beam: b,
            shape: &shape.beams[b],
            omega_sq: w2,
        })
        .collect();
    let at = |b: usize, x: f64| samplers[b].state_at(x).unwrap_or_else(Vector4::zeros);
    for (b, beam) in model.beams.iter().enumerate() {
        let smp = &samplers[b];
        let offsets = beam.segment_offsets();
        let z0 = geometry.offsets[b];
        let (mut kin, mut bend) = (0.0, 0.0);
        for i in smp.intervals() {
            let (xa, xb) = (smp.shape.x[i], smp.shape.x[i + 1]);
            for (k, s) in beam.segments.iter().enumerate() {
                let (a, c) = (offsets[k].max(xa), offsets[k + 1].min(xb));
                if c <= a {
                    continue;
                }
                let kk = s.wavenumber(w2.max(0.0).sqrt());
                let chunks = ((kk * (c - a)).ceil() as usize + 1).clamp(1, 10_000);
                let h = (c - a) / chunks as f64;
                for ch in 0..chunks {
                    for (t, wt) in GAUSS5 {
                        let x = a + (ch as f64 + t) * h;
                        let z = smp.state_in(i, x);
                        let w = wt * h;
                        // Timoshenko (theory §2.7): ρI·ψ² in the kinetic energy and the
                        // rotation about the reference, κGA·γ² in the strain energy, S·Y'²
                        // with the slope Y' = ψ + γ (all zero or ψ = Y' for Euler–Bernoulli).
                        let (j, gamma) = (s.rotary_inertia(), s.shear_angle(&z));
                        kin += w * (s.mass_per_length() * z[0] * z[0] + j * z[1] * z[1]);
                        g_t += w * s.mass_per_length() * z[0];
                        g_r += w * (s.mass_per_length() * z[0] * (z0 + x - geometry.reference) + j * z[1]);
                        bend += w * z[2] * z[2] / s.ei();
                        if let Some(g) = s.shear_stiffness() {
                            bend += w * g * gamma * gamma;
                        }
                        let slope = z[1] + gamma;
                        terms.axial += w * s.axial_force() * slope * slope;
                    }
                }
            }
        }
        // Non-conservative terms (see the module documentation).
        if beam.axial_model == AxialModel::Seed {
            for (k, s) in beam.segments.iter().enumerate() {
                let (za, zb) = (at(b, offsets[k]), at(b, offsets[k + 1]));
                terms.follower -= s.axial_force() * (zb[0] * zb[1] - za[0] * za[1]);
            }
        }
        if let Some(t) = beam.follower_thrust() {
            let z = at(b, 0.0);
            terms.follower -= t * z[0] * z[1];
        }
        m_gen += kin;
        terms.bending += bend;
        *kinetic.entry(beam.name.clone()).or_default() += kin;
        *strain.entry(beam.name.clone()).or_default() += bend;
    }
    for p in &model.points {
        let z = at(p.at.beam, p.at.x);
        let d = geometry.offsets[p.at.beam] + p.at.x - geometry.reference;
        match p.element {
            PointElement::LumpedMass {
                mass,
                rotary_inertia,
                offset,
            } => {
                // The centre of mass of a rigid body at `offset` moves by `Y + offset·Θ`.
                let yc = z[0] + offset * z[1];
                let t = mass * yc * yc + rotary_inertia * z[1] * z[1];
                m_gen += t;
                g_t += mass * yc;
                g_r += mass * yc * (d + offset) + rotary_inertia * z[1];
                *kinetic.entry(model.beams[p.at.beam].name.clone()).or_default() += t;
            }
            // A damped spring's elastic part (the modal quantities are those of the undamped
            // modes).
            PointElement::GroundSpring { stiffness, arm } | PointElement::DampedGroundSpring { stiffness, arm, .. } => {
                let ys = z[0] + arm * z[1];
                let e = stiffness * ys * ys;
                terms.springs += e;
                strain.insert(p.name.clone(), e);
            }
            PointElement::RotationalGroundSpring { stiffness } => {
                let e = stiffness * z[1] * z[1];
                terms.springs += e;
                strain.insert(p.name.clone(), e);
            }
        }
    }
    for s in &model.springs {
        let (za, zb) = (at(s.a.beam, s.a.x), at(s.b.beam, s.b.x));
        // A spring end at a rigid body's point moves by `Y + arm·Θ` of the mount.
        let (ya, yb) = (za[0] + s.arm_a * za[1], zb[0] + s.arm_b * zb[1]);
        let e = s.element.stiffness() * (ya - yb).powi(2);
        terms.springs += e;
        strain.insert(s.name.clone(), e);
    }
    let fractions = |map: BTreeMap<String, f64>| {
        let total: f64 = map.values().sum();
        if total > 0.0 {
            map.into_iter().map(|(k, v)| (k, v / total)).collect()
        } else {
            BTreeMap::new()
        }
    };
    // A rigid-body mode has no strain energy: only rounding noise, no fractions.
    let elastic = terms.bending + terms.springs;
    let strain = if shape.omega > 0.0 && elastic > 0.0 {
        fractions(strain)
    } else {
        BTreeMap::new()
    };
    let participation = if m_gen > 0.0 {
        Pair {
            translation: g_t / m_gen,
            rotation: g_r / m_gen,
        }
    } else {
        Pair::default()
    };
    let stations = model
        .stations
        .iter()
        .map(|st| {
            let z = at(st.at.beam, st.at.x);
            (
                st.name.clone(),
                StationState {
                    y: z[0],
                    theta: z[1],
                    m: z[2],
                    q: z[3],
                },
            )
        })
        .collect();
    ModalProperties {
        generalized_mass: m_gen,
        generalized_stiffness: terms.bending + terms.springs + terms.axial + terms.follower,
        stiffness_terms: terms,
        participation,
        effective_mass: Pair {
            translation: participation.translation.powi(2) * m_gen,
            rotation: participation.rotation.powi(2) * m_gen,
        },
        cumulative: Pair::default(),
        energy: EnergyFractions {
            kinetic: fractions(kinetic),
            strain,
        },
        stations,
    }
}

/// Fills the cumulative effective-mass fractions of `modes` (in spectrum order): the sums of
/// the effective masses up to each mode over the total mass and over the inertia about the
/// reference point.
pub fn accumulate<'a>(geometry: &ModalGeometry, modes: impl IntoIterator<Item = &'a mut ModalProperties>) {
    let mut sum = Pair::default();
    for m in modes {
        sum.translation += m.effective_mass.translation;
        sum.rotation += m.effective_mass.rotation;
        m.cumulative = Pair {
            translation: sum.translation / geometry.total_mass,
            rotation: if geometry.inertia > 0.0 {
                sum.rotation / geometry.inertia
            } else {
                0.0
            },
        };
    }
}

/// The modal quantities of a set of modes, with the geometry they refer to.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModalAnalysis {
    /// Mass data and the axial geometry.
    pub geometry: ModalGeometry,
    /// Per mode, in the order given; `None` for an unstable mode (no shape is computed).
    pub modes: Vec<Option<ModalProperties>>,
}

/// The modal quantities of `modes` (a spectrum's, in its order): each stable mode's
/// mass-normalised shape sampled with `points` per beam, its [`properties`], and the
/// cumulative fractions over the stable modes ([`accumulate`]).
///
/// # Errors
/// Those of [`geometry`] and of [`Solver::mode_shape`].
pub fn analyse_modes(
    solver: &mut Solver,
    modes: &[Mode],
    reference: &Reference,
    points: usize,
) -> Result<ModalAnalysis, SolveError> {
    let model = solver.analysis.model.clone();
    let geo = geometry(&model, reference)?;
    let mut out = Vec::with_capacity(modes.len());
    for m in modes {
        // An unstable mode, or a mode of a damped part (its shape is complex): none.
        let damped = solver.parts.get(m.part.wrapping_sub(1)).is_some_and(|p| p.is_damped());
        if m.stability != Stability::Stable || damped {
            out.push(None);
            continue;
        }
        let shape = solver.mode_shape(m, points)?;
        out.push(Some(properties(&model, &geo, &shape)));
    }
    accumulate(&geo, out.iter_mut().flatten());
    Ok(ModalAnalysis {
        geometry: geo,
        modes: out,
    })
}
