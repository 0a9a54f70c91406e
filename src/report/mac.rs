//! The MAC matrix of [`crate::mac::mac_matrix`] as CSV ([`mac_csv`]) and as an SVG heat map
//! ([`mac_svg`]), as `mstmm mac` writes them.

use crate::mac::ModeSet;
use std::fmt::Write;

/// The matrix as CSV: a header `mode,B1,B2,…` (B's mode indices) and one row per mode of A
/// (`A1,…`), the values with 12 decimals.
pub fn mac_csv(a: &ModeSet, b: &ModeSet, m: &[Vec<f64>]) -> String {
    let mut s = String::from("mode");
    for (j, _) in &b.modes {
        let _ = write!(s, ",B{j}");
    }
    s.push('\n');
    for ((i, _), row) in a.modes.iter().zip(m) {
        let _ = write!(s, "A{i}");
        for v in row {
            let _ = write!(s, ",{v:.12}");
        }
        s.push('\n');
    }
    s
}

/// The matrix as an SVG heat map: one square per entry, white (0) to black (1), the value
/// printed in each square, A's modes down, B's across.
pub fn mac_svg(a: &ModeSet, b: &ModeSet, m: &[Vec<f64>], title: &str) -> String {
    let cell = 36.0;
    let (left, top) = (60.0, 60.0);
    let (w, h) = (
        left + cell * b.modes.len() as f64 + 20.0,
        top + cell * a.modes.len() as f64 + 20.0,
    );
    let esc = |t: &str| t.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\" font-size=\"10\">\n"
    );
    let _ = writeln!(
        s,
        "<text class=\"title\" x=\"{left}\" y=\"20\" font-size=\"13\">{}</text>",
        esc(title)
    );
    for (j, (jb, _)) in b.modes.iter().enumerate() {
        let _ = writeln!(
            s,
            "<text class=\"col-label\" x=\"{}\" y=\"{}\" text-anchor=\"middle\">B{jb}</text>",
            left + cell * (j as f64 + 0.5),
            top - 6.0
        );
    }
    for (i, ((ia, _), row)) in a.modes.iter().zip(m).enumerate() {
        let y = top + cell * i as f64;
        let _ = writeln!(
            s,
            "<text class=\"row-label\" x=\"{}\" y=\"{}\" text-anchor=\"end\">A{ia}</text>",
            left - 6.0,
            y + cell / 2.0 + 3.0
        );
        for (j, v) in row.iter().enumerate() {
            let g = (255.0 * (1.0 - v.clamp(0.0, 1.0))).round() as u8;
            let x = left + cell * j as f64;
            let ink = if g < 128 { "#ffffff" } else { "#000000" };
            let _ = writeln!(
                s,
                "<rect class=\"cell\" x=\"{x}\" y=\"{y}\" width=\"{cell}\" height=\"{cell}\" fill=\"rgb({g},{g},{g})\" stroke=\"#888888\" stroke-width=\"0.5\"/>"
            );
            let _ = writeln!(
                s,
                "<text class=\"value\" x=\"{}\" y=\"{}\" text-anchor=\"middle\" fill=\"{ink}\">{:.2}</text>",
                x + cell / 2.0,
                y + cell / 2.0 + 3.0,
                v
            );
        }
    }
    s.push_str("</svg>\n");
    s
}
