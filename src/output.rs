//! Text, CSV and JSON renderings of a spectrum and of mode shapes (what `mstmm solve` and
//! `mstmm modes` print or write).

use mstmm_solver::modal::{ModalAnalysis, StationState};
use mstmm_solver::{CompletenessCheck, ModeShape, Spectrum, Stability};
use mstmm_topology::ValidModel;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write;

/// `v` with `digits` significant digits, in plain notation for moderate magnitudes and in
/// scientific notation otherwise (`0` prints as `0`).
pub fn fmt_sig(v: f64, digits: usize) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = digits.max(1);
    let exp = v.abs().log10().floor() as i32;
    if (-4..9).contains(&exp) {
        let decimals = (digits as i32 - 1 - exp).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{:.*e}", digits - 1, v)
    }
}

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

/// The `mstmm solve --summary` table: per mode its frequency, translational effective mass
/// (kg) and cumulative percentage, rotational effective mass (kg·m²) about the reference and
/// cumulative percentage, generalised stiffness over `ω²` (1 for an exact mode of unit
/// generalised mass), then the slope `Θ` at every station; a header line names the reference,
/// the total mass and the inertia.
pub fn modal_summary(model: &ValidModel, spectrum: &Spectrum, modal: &ModalAnalysis) -> String {
    let g = &modal.geometry;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "effective masses: translation of {} kg, rotation about {} (z = {} m) of {} kg·m²{}",
        fmt_sig(g.total_mass, 6),
        if g.reference_label == "centre of mass" {
            "the centre of mass"
        } else {
            &g.reference_label
        },
        fmt_sig(g.reference, 6),
        fmt_sig(g.inertia, 6),
        if g.consistent {
            ""
        } else {
            " (springs at different axial positions: no rigid rotation)"
        }
    );
    let _ = write!(
        s,
        "{:>5}  {:>12}  {:>13}  {:>8}  {:>13}  {:>8}  {:>10}",
        "mode", "f [Hz]", "m_t [kg]", "cum %", "m_r [kg m²]", "cum %", "K/ω²m"
    );
    for st in &model.stations {
        let _ = write!(s, "  {:>13}", format!("Θ {}", st.name));
    }
    s.push('\n');
    for (m, p) in spectrum.modes.iter().zip(&modal.modes) {
        let _ = write!(s, "{:>5}  {:>12.6}", m.index, m.hz());
        let Some(p) = p else {
            let _ = writeln!(s, "  ({}: no shape)", m.stability.name());
            continue;
        };
        let ratio = if m.omega > 0.0 {
            format!(
                "{:.9}",
                p.generalized_stiffness / (m.omega * m.omega * p.generalized_mass)
            )
        } else {
            "-".to_string()
        };
        let _ = write!(
            s,
            "  {:>13.6e}  {:>8.4}  {:>13.6e}  {:>8.4}  {:>10}",
            p.effective_mass.translation,
            100.0 * p.cumulative.translation,
            p.effective_mass.rotation,
            100.0 * p.cumulative.rotation,
            ratio
        );
        for st in &model.stations {
            let _ = write!(
                s,
                "  {:>13.6e}",
                p.stations.get(&st.name).map_or(f64::NAN, |z| z.theta + 0.0)
            );
        }
        s.push('\n');
    }
    s
}

/// The completeness line of one part, e.g.
/// `check part 1: argument principle counts 12 root(s) with ω < 1.95e2 rad/s, found 12: complete`.
pub fn check_line(c: &CompletenessCheck) -> String {
    let r = CheckRecord::from(c);
    format!(
        "check part {}: the argument principle counts {} root(s) of Δ(ω²) with ω < {} rad/s (box ω² ∈ [{}, {}] ± {}i), found {}: {}",
        r.part,
        r.counted,
        fmt_sig(r.omega_limit, 6),
        fmt_sig(r.omega_sq_left, 4),
        fmt_sig(r.omega_sq_right, 4),
        fmt_sig(r.omega_sq_height, 3),
        r.found,
        if r.complete { "complete" } else { "INCOMPLETE" }
    )
}

/// The readable table of `mstmm solve`: index, ω, f, rigid-body flag (and the part when the
/// model has several), then one completeness line per part.
pub fn spectrum_table(model: &str, spectrum: &Spectrum) -> String {
    let parts = spectrum.checks.len();
    let mut s = String::new();
    if !model.is_empty() {
        let _ = writeln!(s, "model: {model}");
    }
    let unstable = spectrum.modes.iter().any(|m| m.stability != Stability::Stable);
    let _ = write!(
        s,
        "{:>5}  {:>18}  {:>16}  {:<10}  {:>10}",
        "mode", "omega [rad/s]", "f [Hz]", "rigid body", "± [rad/s]"
    );
    if unstable {
        let _ = write!(
            s,
            "  {:<10}  {:>14}  {:>14}",
            "stability", "Re ω² [1/s²]", "Im ω² [1/s²]"
        );
    }
    if parts > 1 {
        let _ = write!(s, "  part");
    }
    s.push('\n');
    for m in &spectrum.modes {
        let _ = write!(
            s,
            "{:>5}  {:>18.6}  {:>16.6}  {:<10}  {:>10.1e}",
            m.index,
            m.omega,
            m.hz(),
            if m.rigid_body { "yes" } else { "no" },
            m.error
        );
        if unstable {
            let _ = write!(
                s,
                "  {:<10}  {:>14.6e}  {:>14.6e}",
                m.stability.name(),
                m.omega_sq_re,
                m.omega_sq_im
            );
        }
        if parts > 1 {
            let _ = write!(s, "  {:>4}", m.part);
        }
        s.push('\n');
    }
    for c in &spectrum.checks {
        let _ = writeln!(s, "{}", check_line(c));
    }
    s
}

/// `mstmm solve --csv`: a header
/// `index,omega,hz,rigid_body,part,multiplicity,omega_error,stability,omega_sq_re,omega_sq_im`
/// and one line per mode (ω and its estimated error in rad/s, `ω²` in rad²/s²).
pub fn spectrum_csv(spectrum: &Spectrum) -> String {
    let mut s =
        String::from("index,omega,hz,rigid_body,part,multiplicity,omega_error,stability,omega_sq_re,omega_sq_im\n");
    for m in &spectrum.modes {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{}",
            m.index,
            m.omega,
            m.hz(),
            m.rigid_body,
            m.part,
            m.multiplicity,
            m.error,
            m.stability.name(),
            m.omega_sq_re,
            m.omega_sq_im
        );
    }
    s
}

/// One warning line per unstable mode (for standard error), empty when every mode is stable.
pub fn stability_warnings(spectrum: &Spectrum) -> String {
    let mut s = String::new();
    for m in spectrum.modes.iter().filter(|m| m.stability != Stability::Stable) {
        let _ = writeln!(
            s,
            "warning: mode {} is unstable ({}): ω² = {} {:+e}i rad²/s²",
            m.index,
            m.stability.name(),
            fmt_sig(m.omega_sq_re, 10),
            m.omega_sq_im
        );
    }
    s
}

/// One mode shape as CSV: `beam,x,Y,Theta,M,Q`, every beam in model order, `x` from the beam's
/// start in metres (a point where `M` or `Q` jumps appears twice).
pub fn mode_csv(shape: &ModeShape) -> String {
    let mut s = String::from("beam,x,Y,Theta,M,Q\n");
    for b in &shape.beams {
        for i in 0..b.x.len() {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{}",
                csv_field(&b.beam),
                b.x[i],
                b.y[i],
                b.theta[i],
                b.m[i],
                b.q[i]
            );
        }
    }
    s
}

/// Quotes a CSV field when it contains a comma, a quote or a line break.
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(fmt_sig(0.0, 5), "0");
        assert_eq!(fmt_sig(2.849384, 5), "2.8494");
        assert_eq!(fmt_sig(123.456, 4), "123.5");
        assert_eq!(fmt_sig(1.5e-7, 3), "1.50e-7");
        assert_eq!(fmt_sig(-42.0, 3), "-42.0");
    }

    #[test]
    fn csv_fields_are_quoted_when_needed() {
        assert_eq!(csv_field("core"), "core");
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
    }
}
