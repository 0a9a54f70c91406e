//! The JSON documents of `mstmm solve --json` ([`SpectrumRecord`] and its parts), as serde
//! records.

use mstmm_solver::modal::{ModalAnalysis, StationState};
use mstmm_solver::{CompletenessCheck, Spectrum};
use mstmm_topology::ValidModel;
use serde::Serialize;
use std::collections::BTreeMap;

/// One mode as printed by `mstmm solve --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeRecord {
    /// 1-based index in the merged spectrum.
    pub index: usize,
    /// Angular frequency, rad/s.
    pub omega: f64,
    /// Frequency, Hz.
    pub hz: f64,
    /// Whether it is a rigid-body mode (`ω = 0`).
    pub rigid_body: bool,
    /// 1-based connected part.
    pub part: usize,
    /// Multiplicity of its root (the mode is listed that many times).
    pub multiplicity: usize,
    /// Estimated error of `omega` (rad/s) from the rounding noise of Δ at the root.
    pub omega_error: f64,
    /// `"stable"`, `"divergence"` (real `ω² < 0`) or `"flutter"` (complex `ω²`).
    pub stability: &'static str,
    /// `Re ω²` (rad²/s²).
    pub omega_sq_re: f64,
    /// `Im ω²` (rad²/s²).
    pub omega_sq_im: f64,
    /// Damping ratio `ζ = Im ω/|ω|` (a damped model only; `omega` is then `|ω|`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping_ratio: Option<f64>,
    /// Decay rate `Im ω`, 1/s (a damped model only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub decay_rate: Option<f64>,
    /// The modal quantities (`generalized_mass`, `generalized_stiffness`, `stiffness_terms`,
    /// `participation`, `effective_mass`, `cumulative`, `energy`; see
    /// [`mstmm_solver::modal::ModalProperties`]); `null` for an unstable mode, absent when
    /// not computed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modal: Option<serde_json::Value>,
    /// `{NAME: {Y, Theta, M, Q}}` at the model's stations; `null` for an unstable mode,
    /// absent when not computed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stations: Option<Option<BTreeMap<String, StationState>>>,
}

/// The mass data and the axial geometry the modal quantities of `mstmm solve --json` refer to.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModalReferenceRecord {
    /// `"centre of mass"` or `"beam:x"`.
    pub reference: String,
    /// Axial position of the reference point, m.
    pub z: f64,
    /// Axial position of the centre of mass, m.
    pub centre_of_mass: f64,
    /// Total mass, kg (the 100 % of the translational effective masses).
    pub total_mass: f64,
    /// Moment of inertia about the reference point, kg·m² (the 100 % of the rotational ones).
    pub inertia: f64,
    /// Axial position `z` of every beam's start, from the springs (a spring is transverse).
    pub axial_offsets: BTreeMap<String, f64>,
    /// Whether every spring joins two points at the same `z` (else no rigid rotation leaves
    /// every spring unstretched and the rotational quantities are not those of one).
    pub consistent: bool,
}

/// One part's completeness check as printed by `mstmm solve --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckRecord {
    /// 1-based connected part.
    pub part: usize,
    /// Zeros of `Δ(ω²)` counted by the argument principle in the box.
    pub counted: i64,
    /// Roots found in the box, with multiplicity.
    pub found: usize,
    /// Whether the two agree.
    pub complete: bool,
    /// Left edge of the box in `ω²` (rad²/s²).
    pub omega_sq_left: f64,
    /// Right edge of the box in `ω²` (rad²/s²).
    pub omega_sq_right: f64,
    /// Half height of the box in `ω²`.
    pub omega_sq_height: f64,
    /// `√(right edge)`: every root with `ω` below this is accounted for (rad/s).
    pub omega_limit: f64,
    /// Largest distance of a sub-box winding number from an integer.
    pub worst_rounding: f64,
}

impl From<&CompletenessCheck> for CheckRecord {
    fn from(c: &CompletenessCheck) -> Self {
        Self {
            part: c.part,
            counted: c.counted,
            found: c.found,
            complete: c.counted >= 0 && c.counted as usize == c.found,
            omega_sq_left: c.z_left,
            omega_sq_right: c.z_right,
            omega_sq_height: c.height,
            omega_limit: c.z_right.max(0.0).sqrt(),
            worst_rounding: c.worst_rounding,
        }
    }
}

/// The whole `mstmm solve --json` document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpectrumRecord {
    /// The model's name.
    pub model: String,
    /// Modes, ascending.
    pub modes: Vec<ModeRecord>,
    /// One completeness check per connected part.
    pub checks: Vec<CheckRecord>,
    /// What the modal quantities refer to; absent when they are not computed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modal_reference: Option<ModalReferenceRecord>,
}

impl SpectrumRecord {
    /// Builds the record of `spectrum` for the model called `model`.
    pub fn new(model: &str, spectrum: &Spectrum) -> Self {
        let damped = spectrum.checks.iter().any(|c| c.damped.is_some());
        Self {
            model: model.to_string(),
            modes: spectrum
                .modes
                .iter()
                .map(|m| ModeRecord {
                    index: m.index,
                    omega: m.omega,
                    hz: m.hz(),
                    rigid_body: m.rigid_body,
                    part: m.part,
                    multiplicity: m.multiplicity,
                    omega_error: m.error,
                    stability: m.stability.name(),
                    omega_sq_re: m.omega_sq_re,
                    omega_sq_im: m.omega_sq_im,
                    damping_ratio: damped.then_some(m.damping_ratio),
                    decay_rate: damped.then_some(m.decay_rate),
                    modal: None,
                    stations: None,
                })
                .collect(),
            checks: spectrum.checks.iter().map(CheckRecord::from).collect(),
            modal_reference: None,
        }
    }

    /// [`new`](Self::new) with the modal quantities of every mode (`modal.modes` in the
    /// spectrum's order) and their reference.
    pub fn with_modal(model: &ValidModel, spectrum: &Spectrum, modal: &ModalAnalysis) -> Self {
        let mut r = Self::new(&model.spec.name, spectrum);
        for (rec, p) in r.modes.iter_mut().zip(&modal.modes) {
            match p {
                Some(p) => {
                    let mut v = serde_json::to_value(p).expect("serialises");
                    if let Some(o) = v.as_object_mut() {
                        o.remove("stations");
                    }
                    rec.modal = Some(v);
                    rec.stations = Some(Some(p.stations.clone()));
                }
                None => {
                    rec.modal = Some(serde_json::Value::Null);
                    rec.stations = Some(None);
                }
            }
        }
        let g = &modal.geometry;
        r.modal_reference = Some(ModalReferenceRecord {
            reference: g.reference_label.clone(),
            z: g.reference,
            centre_of_mass: g.centre_of_mass,
            total_mass: g.total_mass,
            inertia: g.inertia,
            axial_offsets: model
                .beams
                .iter()
                .map(|b| b.name.clone())
                .zip(g.offsets.iter().copied())
                .collect(),
            consistent: g.consistent,
        });
        r
    }
}
