//! The readable text of `mstmm solve`: the spectrum table, the completeness lines, the modal
//! summary and the stability warnings; [`fmt_sig`] for numbers in every report.

use super::records::CheckRecord;
use mstmm_solver::modal::ModalAnalysis;
use mstmm_solver::{CompletenessCheck, Spectrum, Stability};
use mstmm_topology::ValidModel;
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
    if let Some(d) = &c.damped {
        return format!(
            "check part {}: the argument principle counts {} root(s) of Δ̃(ω) in Re ω ∈ [0, {}], Im ω ∈ [{}, {}] rad/s \
             (every root with |ω| ≤ {} rad/s), found {}: {}",
            r.part,
            r.counted,
            fmt_sig(d.omega_right, 6),
            fmt_sig(d.im_low, 6),
            fmt_sig(d.im_high, 6),
            fmt_sig(d.omega_right, 6),
            r.found,
            if r.complete { "complete" } else { "INCOMPLETE" }
        );
    }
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

/// The readable table of `mstmm solve`: index, ω, f, rigid-body flag (for a damped model `|ω|`,
/// then the damping ratio `ζ` and the decay rate `Im ω`; the part when the model has several),
/// then one completeness line per part.
pub fn spectrum_table(model: &str, spectrum: &Spectrum) -> String {
    let parts = spectrum.checks.len();
    let mut s = String::new();
    if !model.is_empty() {
        let _ = writeln!(s, "model: {model}");
    }
    let unstable = spectrum.modes.iter().any(|m| m.stability != Stability::Stable);
    let damped = spectrum.checks.iter().any(|c| c.damped.is_some());
    let _ = write!(
        s,
        "{:>5}  {:>18}  {:>16}  {:<10}  {:>10}",
        "mode",
        if damped { "|omega| [rad/s]" } else { "omega [rad/s]" },
        "f [Hz]",
        "rigid body",
        "± [rad/s]"
    );
    if damped {
        let _ = write!(s, "  {:>12}  {:>14}", "zeta", "Im ω [1/s]");
    }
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
        if damped {
            let _ = write!(s, "  {:>12.6e}  {:>14.6e}", m.damping_ratio, m.decay_rate);
        }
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
}
