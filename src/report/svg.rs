//! A minimal SVG 1.1 writer ([`Svg`]) and what every figure shares: the style sheet, the
//! palette ([`PALETTE`]), tick positions ([`nice_ticks`]) and XML escaping ([`escape`]).
//!
//! The output is plain SVG 1.1 (valid XML, UTF-8, no scripts, no external resources). The
//! figures themselves are [`Chart`](super::chart::Chart) and
//! [`mode_shapes_figure`](super::mode_figure::mode_shapes_figure).

use std::fmt::Write;

/// Escapes `&`, `<`, `>`, `"` and `'` for use in XML text and attributes.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// A coordinate with two decimals (enough for a screen, and keeps files small).
pub(super) fn c(v: f64) -> String {
    let mut s = String::new();
    push_c(&mut s, v);
    s
}

/// Appends [`c`]`(v)` to `out` (no allocation: a polyline has thousands of coordinates).
pub(super) fn push_c(out: &mut String, v: f64) {
    let v = if v.is_finite() { v } else { 0.0 };
    // In hundredths as an integer (a figure's coordinates are far below 2⁵³/100), its digits
    // written directly: several times faster than `{:.2}`.
    let hundredths = (v * 100.0).round();
    if hundredths.abs() >= 1e15 {
        let s = format!("{v:.2}");
        out.push_str(s.trim_end_matches('0').trim_end_matches('.'));
        return;
    }
    let h = hundredths as i64;
    let (whole, frac) = (h.unsigned_abs() / 100, h.unsigned_abs() % 100);
    if h < 0 {
        out.push('-');
    }
    let mut digits = [0u8; 20];
    let mut k = digits.len();
    let mut w = whole;
    loop {
        k -= 1;
        digits[k] = b'0' + (w % 10) as u8;
        w /= 10;
        if w == 0 {
            break;
        }
    }
    out.extend(digits[k..].iter().map(|&d| char::from(d)));
    if frac != 0 {
        out.push('.');
        out.push(char::from(b'0' + (frac / 10) as u8));
        if frac % 10 != 0 {
            out.push(char::from(b'0' + (frac % 10) as u8));
        }
    }
}

/// A minimal SVG document writer.
#[derive(Debug, Clone)]
pub struct Svg {
    width: f64,
    height: f64,
    /// The markup written so far (figures may append their own elements).
    pub(super) body: String,
}

impl Svg {
    /// An empty document of `width × height` user units (pixels).
    pub fn new(width: f64, height: f64) -> Self {
        Self {
            width,
            height,
            body: String::new(),
        }
    }

    /// Appends raw markup (must be well-formed).
    pub fn raw(&mut self, s: &str) {
        self.body.push_str(s);
        self.body.push('\n');
    }

    /// A straight line.
    pub fn line(&mut self, x1: f64, y1: f64, x2: f64, y2: f64, class: &str) {
        let _ = writeln!(
            self.body,
            r#"<line class="{class}" x1="{}" y1="{}" x2="{}" y2="{}"/>"#,
            c(x1),
            c(y1),
            c(x2),
            c(y2)
        );
    }

    /// A polyline through `points` (nothing for fewer than two points).
    pub fn polyline(&mut self, points: &[(f64, f64)], class: &str, style: &str) {
        if points.len() < 2 {
            return;
        }
        let style = style_attribute(style);
        let _ = write!(self.body, r#"<polyline class="{class}"{style} points=""#);
        for (k, (x, y)) in points.iter().enumerate() {
            if k > 0 {
                self.body.push(' ');
            }
            push_c(&mut self.body, *x);
            self.body.push(',');
            push_c(&mut self.body, *y);
        }
        self.body.push_str("\"/>\n");
    }

    /// A rectangle.
    pub fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, class: &str) {
        let _ = writeln!(
            self.body,
            r#"<rect class="{class}" x="{}" y="{}" width="{}" height="{}"/>"#,
            c(x),
            c(y),
            c(w.max(0.0)),
            c(h.max(0.0))
        );
    }

    /// A circle.
    pub fn circle(&mut self, x: f64, y: f64, r: f64, class: &str, style: &str) {
        let style = style_attribute(style);
        let _ = writeln!(
            self.body,
            r#"<circle class="{class}"{style} cx="{}" cy="{}" r="{}"/>"#,
            c(x),
            c(y),
            c(r)
        );
    }

    /// A path with data `d`.
    pub fn path(&mut self, d: &str, class: &str, style: &str) {
        let style = style_attribute(style);
        let _ = writeln!(self.body, r#"<path class="{class}"{style} d="{}"/>"#, escape(d));
    }

    /// Text at `(x, y)` with `anchor` `start`, `middle` or `end`; `text` is escaped.
    pub fn text(&mut self, x: f64, y: f64, anchor: &str, class: &str, text: &str) {
        let _ = writeln!(
            self.body,
            r#"<text class="{class}" x="{}" y="{}" text-anchor="{anchor}">{}</text>"#,
            c(x),
            c(y),
            escape(text)
        );
    }

    /// Opens a group with an id and a tooltip title (escaped).
    pub fn open_group(&mut self, id: &str, title: &str) {
        let _ = writeln!(self.body, r#"<g id="{}">"#, escape(id));
        if !title.is_empty() {
            let _ = writeln!(self.body, "<title>{}</title>", escape(title));
        }
    }

    /// Closes the last group.
    pub fn close_group(&mut self) {
        self.body.push_str("</g>\n");
    }

    /// The complete document, with the figure's `title` as its `<title>` and a shared style
    /// sheet.
    pub fn finish(self, title: &str) -> String {
        let mut s = String::new();
        s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#,
            w = c(self.width),
            h = c(self.height)
        );
        let _ = writeln!(s, "<title>{}</title>", escape(title));
        s.push_str(STYLE);
        let _ = writeln!(
            s,
            r#"<rect class="background" x="0" y="0" width="{}" height="{}"/>"#,
            c(self.width),
            c(self.height)
        );
        s.push_str(&self.body);
        s.push_str("</svg>\n");
        s
    }
}

pub(super) const STYLE: &str = r#"<style>
text { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; font-size: 12px; fill: #222; }
.background { fill: #ffffff; }
.figure-title { font-size: 16px; font-weight: bold; }
.panel-title { font-size: 13px; font-weight: bold; }
.panel-frame { fill: none; stroke: #d0d0d0; stroke-width: 1; }
.axis { stroke: #444; stroke-width: 1; fill: none; }
.grid { stroke: #e6e6e6; stroke-width: 1; }
.tick { stroke: #444; stroke-width: 1; }
.tick-label { font-size: 11px; fill: #444; }
.axis-label { font-size: 12px; fill: #222; }
.undeformed { stroke: #9a9a9a; stroke-width: 0.8; stroke-dasharray: 4 3; fill: none; }
.shape { stroke-width: 2.2; fill: none; stroke-linejoin: round; }
.beam-label { font-size: 12px; font-weight: bold; }
.spring { stroke: #555; stroke-width: 1.1; fill: none; }
.attach { fill: #555; stroke: none; }
.support { fill: #ffffff; stroke: #444; stroke-width: 1; }
.ground { stroke: #444; stroke-width: 1; fill: none; }
.mass { fill: #444; stroke: none; }
.curve { stroke-width: 1.6; fill: none; stroke-linejoin: round; }
.root-line { stroke: #c0392b; stroke-width: 1; stroke-dasharray: 3 3; }
.root-label { font-size: 10px; fill: #c0392b; }
.legend-box { fill: #ffffff; stroke: #cccccc; stroke-width: 1; }
.caption { font-size: 11px; fill: #555; }
</style>
"#;

/// Colours for successive beams or series (colour-blind friendly).
pub const PALETTE: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2",
];

/// ` style="…"` for a non-empty `style` (escaped), nothing for an empty one.
fn style_attribute(style: &str) -> String {
    if style.is_empty() {
        String::new()
    } else {
        format!(r#" style="{}""#, escape(style))
    }
}

/// About `target` "nice" tick positions (steps 1, 2, 5 × 10ᵏ) covering `[lo, hi]`.
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return vec![lo];
    }
    let raw = (hi - lo) / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|f| f * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A tick label without float noise (`0.30000000000000004` prints as `0.3`).
pub(super) fn tick_label(v: f64) -> String {
    let s = format!("{:.6}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

impl Svg {
    /// A rectangle with an inline style (a chart marker).
    pub(super) fn rect_styled(&mut self, x: f64, y: f64, w: f64, h: f64, style: &str) {
        let _ = writeln!(
            self.body,
            r#"<rect class="marker" style="{}" x="{}" y="{}" width="{}" height="{}"/>"#,
            escape(style),
            c(x),
            c(y),
            c(w),
            c(h)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping() {
        assert_eq!(
            escape(r#"a<b & "c" 'd'>"#),
            "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;"
        );
    }

    #[test]
    fn ticks_are_nice_and_inside() {
        assert_eq!(
            nice_ticks(0.0, 1.0, 5),
            vec![0.0, 0.2, 0.4, 0.6000000000000001, 0.8, 1.0]
        );
        let t = nice_ticks(1.0, 12.0, 6);
        assert_eq!(t.first().copied(), Some(2.0));
        assert_eq!(t.last().copied(), Some(12.0));
        assert_eq!(tick_label(0.6000000000000001), "0.6");
    }

    #[test]
    fn coordinates_are_short() {
        assert_eq!(c(1.0), "1");
        assert_eq!(c(-0.001), "0");
        assert_eq!(c(2.346), "2.35");
        assert_eq!(c(f64::NAN), "0");
        assert_eq!(c(-0.5), "-0.5");
        assert_eq!(c(-12.07), "-12.07");
        assert_eq!(c(3e20), "300000000000000000000");
    }

    /// The integer formatting agrees with `{:.2}` with its trailing zeros cut, on seeded random
    /// coordinates of every magnitude a figure has (ties of the last digit aside: there the
    /// two roundings may differ by a hundredth).
    #[test]
    fn coordinates_agree_with_the_decimal_formatting() {
        let reference = |v: f64| {
            let s = format!("{v:.2}");
            let s = s.trim_end_matches('0').trim_end_matches('.');
            if s == "-0" {
                "0".to_string()
            } else {
                s.to_string()
            }
        };
        let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..20_000 {
            let v = (next() - 0.5) * 10f64.powf(6.0 * next() - 2.0);
            let tie = ((v * 100.0).abs().fract() - 0.5).abs() < 1e-6;
            if !tie {
                assert_eq!(c(v), reference(v), "{v}");
            }
        }
    }
}
