//! CSV renderings: the spectrum (`mstmm solve --csv`, `modes.csv`) and one mode shape
//! (`mode_NN.csv`).

use mstmm_solver::{ModeShape, Spectrum};
use std::fmt::Write;

/// `mstmm solve --csv`: a header
/// `index,omega,hz,rigid_body,part,multiplicity,omega_error,stability,omega_sq_re,omega_sq_im`
/// (for a damped model also `damping_ratio,decay_rate`, `omega` being `|ω|`) and one line per
/// mode (ω and its estimated error in rad/s, `ω²` in rad²/s²).
pub fn spectrum_csv(spectrum: &Spectrum) -> String {
    let damped = spectrum.checks.iter().any(|c| c.damped.is_some());
    let mut s =
        String::from("index,omega,hz,rigid_body,part,multiplicity,omega_error,stability,omega_sq_re,omega_sq_im");
    s.push_str(if damped { ",damping_ratio,decay_rate\n" } else { "\n" });
    for m in &spectrum.modes {
        let _ = write!(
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
        if damped {
            let _ = write!(s, ",{},{}", m.damping_ratio, m.decay_rate);
        }
        s.push('\n');
    }
    s
}

/// One mode shape as CSV: `beam,x,Y,Theta,M,Q`, every beam in model order, `x` from the beam's
/// start in metres (a point where `M` or `Q` jumps appears twice).
pub fn mode_csv(shape: &ModeShape) -> String {
    let mut s = String::from("beam,x,Y,Theta,M,Q\n");
    // The shortest decimal that reads back as the same f64 (`zmij`, as serde_json writes its
    // numbers: five to ten times fewer instructions than `Display`'s, which were most of the
    // cost of writing the shapes' files; an exponent where that is shorter).
    let mut number = zmij::Buffer::new();
    for b in &shape.beams {
        let beam = csv_field(&b.beam);
        for i in 0..b.x.len() {
            s.push_str(&beam);
            for v in [b.x[i], b.y[i], b.theta[i], b.m[i], b.q[i]] {
                s.push(',');
                s.push_str(number.format(v));
            }
            s.push('\n');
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

    /// Every number of a shape's file reads back as the value written (seeded values over
    /// many magnitudes, signs, zeros and integers).
    #[test]
    fn shape_numbers_read_back_exactly() {
        let mut rng = fastrand::Rng::with_seed(5);
        let mut values: Vec<f64> = (0..20_000)
            .map(|_| {
                let v = (rng.f64() - 0.5) * 10f64.powi(rng.i32(-300..300));
                if rng.bool() {
                    v
                } else {
                    v.round()
                }
            })
            .collect();
        values.extend([0.0, -0.0, 1.0, 0.1, 1e-7, 1e21, f64::MIN_POSITIVE, f64::MAX]);
        let mut number = zmij::Buffer::new();
        for v in values {
            let text = number.format(v);
            let back: f64 = text.parse().unwrap();
            assert_eq!(back.to_bits(), v.to_bits(), "{v:e} written as {text}");
        }
    }

    #[test]
    fn csv_fields_are_quoted_when_needed() {
        assert_eq!(csv_field("core"), "core");
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
    }
}
