//! Hand-written SVG figures: a small writer ([`Svg`]), an x–y chart with an optional
//! logarithmic y axis ([`Chart`], used for `|Δ(ω)|` and for frequency sweeps), and the
//! mode-shape figure ([`mode_shapes_figure`]) with one panel per mode.
//!
//! The output is plain SVG 1.1 (valid XML, UTF-8, no scripts, no external resources).

use crate::output::fmt_sig;
use mstmm_elements::PointElement;
use mstmm_solver::{Mode, ModeShape};
use mstmm_topology::{BoundaryCondition, ValidModel};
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
fn c(v: f64) -> String {
    let v = if v.is_finite() { v } else { 0.0 };
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// A minimal SVG document writer.
#[derive(Debug, Clone)]
pub struct Svg {
    width: f64,
    height: f64,
    body: String,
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
        let pts: Vec<String> = points.iter().map(|(x, y)| format!("{},{}", c(*x), c(*y))).collect();
        let style = if style.is_empty() {
            String::new()
        } else {
            format!(r#" style="{}""#, escape(style))
        };
        let _ = writeln!(
            self.body,
            r#"<polyline class="{class}"{style} points="{}"/>"#,
            pts.join(" ")
        );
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
        let style = if style.is_empty() {
            String::new()
        } else {
            format!(r#" style="{}""#, escape(style))
        };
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
        let style = if style.is_empty() {
            String::new()
        } else {
            format!(r#" style="{}""#, escape(style))
        };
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

const STYLE: &str = r#"<style>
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
fn tick_label(v: f64) -> String {
    let s = format!("{:.6}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// Marker drawn at each point of a [`Series`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// No marker.
    None,
    /// Filled circle.
    Circle,
    /// Open circle.
    OpenCircle,
    /// Filled square.
    Square,
    /// Open triangle.
    OpenTriangle,
}

/// One data series of a [`Chart`]. A non-finite `y` breaks the line.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry (empty: not in the legend).
    pub name: String,
    /// CSS colour.
    pub color: String,
    /// `(x, y)`; for a logarithmic chart `y` is `log10` of the value.
    pub points: Vec<(f64, f64)>,
    /// Join the points by a line.
    pub line: bool,
    /// Marker at each point.
    pub marker: Marker,
}

/// A vertical marker line with a label (e.g. a root of `Δ`).
#[derive(Debug, Clone, PartialEq)]
pub struct VLine {
    /// Position on the x axis.
    pub x: f64,
    /// Label drawn at the top.
    pub label: String,
}

/// Where a [`Chart`] draws its legend, inside the plot area.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Legend {
    /// Top right corner.
    #[default]
    TopRight,
    /// Bottom right corner.
    BottomRight,
    /// Bottom left corner.
    BottomLeft,
    /// Top left corner.
    TopLeft,
}

/// An x–y chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// A line of smaller text under the title (may be empty).
    pub caption: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// The `y` values are `log10` of the plotted quantity: decade ticks labelled `10ᵏ`.
    pub log_y: bool,
    /// Data.
    pub series: Vec<Series>,
    /// Vertical marker lines.
    pub vlines: Vec<VLine>,
    /// Fixed x range (default: the data's).
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range (default: the data's, padded).
    pub y_range: Option<(f64, f64)>,
    /// Legend position.
    pub legend: Legend,
    /// Width in pixels.
    pub width: f64,
    /// Height in pixels.
    pub height: f64,
}

impl Default for Chart {
    fn default() -> Self {
        Self {
            title: String::new(),
            caption: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            log_y: false,
            series: Vec::new(),
            vlines: Vec::new(),
            x_range: None,
            y_range: None,
            legend: Legend::TopRight,
            width: 820.0,
            height: 500.0,
        }
    }
}

fn finite_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (lo <= hi).then_some((lo, hi))
}

impl Chart {
    /// Renders the chart as an SVG document.
    pub fn to_svg(&self) -> String {
        let (w, h) = (self.width, self.height);
        let mut svg = Svg::new(w, h);
        let top = if self.caption.is_empty() { 48.0 } else { 64.0 };
        let (left, right, bottom) = (78.0, 24.0, 56.0);
        let (pw, ph) = (w - left - right, h - top - bottom);
        let (x0, x1) = self
            .x_range
            .or_else(|| finite_range(self.series.iter().flat_map(|s| s.points.iter().map(|p| p.0))))
            .unwrap_or((0.0, 1.0));
        let (x0, x1) = if x1 > x0 { (x0, x1) } else { (x0 - 0.5, x0 + 0.5) };
        let (y0, y1) = self
            .y_range
            .or_else(|| {
                finite_range(self.series.iter().flat_map(|s| s.points.iter().map(|p| p.1))).map(|(a, b)| {
                    let pad = 0.05 * (b - a).max(1e-12);
                    (a - pad, b + pad)
                })
            })
            .unwrap_or((0.0, 1.0));
        let (y0, y1) = if y1 > y0 { (y0, y1) } else { (y0 - 0.5, y0 + 0.5) };
        let sx = |x: f64| left + (x - x0) / (x1 - x0) * pw;
        let sy = |y: f64| top + (1.0 - (y.clamp(y0, y1) - y0) / (y1 - y0)) * ph;

        svg.text(w / 2.0, 24.0, "middle", "figure-title", &self.title);
        if !self.caption.is_empty() {
            svg.text(w / 2.0, 42.0, "middle", "caption", &self.caption);
        }
        // Grid and ticks.
        for t in nice_ticks(x0, x1, 8) {
            svg.line(sx(t), top, sx(t), top + ph, "grid");
            svg.line(sx(t), top + ph, sx(t), top + ph + 5.0, "tick");
            svg.text(sx(t), top + ph + 18.0, "middle", "tick-label", &tick_label(t));
        }
        let y_ticks: Vec<f64> = if self.log_y {
            let (a, b) = (y0.ceil() as i64, y1.floor() as i64);
            let n = (b - a + 1).max(1);
            let step = ((n as f64 / 8.0).ceil() as i64).max(1);
            (a..=b).filter(|k| k.rem_euclid(step) == 0).map(|k| k as f64).collect()
        } else {
            nice_ticks(y0, y1, 6)
        };
        for t in y_ticks {
            svg.line(left, sy(t), left + pw, sy(t), "grid");
            svg.line(left - 5.0, sy(t), left, sy(t), "tick");
            if self.log_y {
                let _ = writeln!(
                    svg.body,
                    r#"<text class="tick-label" x="{}" y="{}" text-anchor="end">10<tspan dy="-5" font-size="9">{}</tspan></text>"#,
                    c(left - 8.0),
                    c(sy(t) + 4.0),
                    t as i64
                );
            } else {
                svg.text(left - 8.0, sy(t) + 4.0, "end", "tick-label", &tick_label(t));
            }
        }
        svg.rect(left, top, pw, ph, "axis");
        svg.text(left + pw / 2.0, h - 14.0, "middle", "axis-label", &self.x_label);
        let _ = writeln!(
            svg.body,
            r#"<text class="axis-label" x="18" y="{}" text-anchor="middle" transform="rotate(-90 18 {})">{}</text>"#,
            c(top + ph / 2.0),
            c(top + ph / 2.0),
            escape(&self.y_label)
        );
        // Vertical markers.
        for v in &self.vlines {
            if v.x < x0 || v.x > x1 {
                continue;
            }
            svg.line(sx(v.x), top, sx(v.x), top + ph, "root-line");
            svg.text(sx(v.x), top - 4.0, "middle", "root-label", &v.label);
        }
        // Series.
        for s in &self.series {
            if s.line {
                let mut run: Vec<(f64, f64)> = Vec::new();
                for &(x, y) in &s.points {
                    if x.is_finite() && y.is_finite() {
                        run.push((sx(x), sy(y)));
                    } else {
                        svg.polyline(&run, "curve", &format!("stroke: {}", s.color));
                        run.clear();
                    }
                }
                svg.polyline(&run, "curve", &format!("stroke: {}", s.color));
            }
            for &(x, y) in &s.points {
                if x.is_finite() && y.is_finite() && x >= x0 && x <= x1 {
                    marker(&mut svg, s.marker, sx(x), sy(y), &s.color);
                }
            }
        }
        // Legend.
        let named: Vec<&Series> = self.series.iter().filter(|s| !s.name.is_empty()).collect();
        if !named.is_empty() {
            let lw = 16.0
                + 34.0
                + named
                    .iter()
                    .map(|s| s.name.chars().count() as f64 * 6.6)
                    .fold(0.0, f64::max);
            let lh = 8.0 + 18.0 * named.len() as f64;
            let lx = match self.legend {
                Legend::TopRight | Legend::BottomRight => left + pw - lw - 8.0,
                Legend::TopLeft | Legend::BottomLeft => left + 8.0,
            };
            let ly = match self.legend {
                Legend::TopRight | Legend::TopLeft => top + 8.0,
                Legend::BottomRight | Legend::BottomLeft => top + ph - lh - 8.0,
            };
            svg.rect(lx, ly, lw, lh, "legend-box");
            for (i, s) in named.iter().enumerate() {
                let y = ly + 16.0 + 18.0 * i as f64;
                if s.line {
                    svg.polyline(
                        &[(lx + 8.0, y - 4.0), (lx + 34.0, y - 4.0)],
                        "curve",
                        &format!("stroke: {}", s.color),
                    );
                }
                marker(&mut svg, s.marker, lx + 21.0, y - 4.0, &s.color);
                svg.text(lx + 42.0, y, "start", "tick-label", &s.name);
            }
        }
        svg.finish(&self.title)
    }
}

fn marker(svg: &mut Svg, m: Marker, x: f64, y: f64, color: &str) {
    match m {
        Marker::None => {}
        Marker::Circle => svg.circle(x, y, 3.5, "marker", &format!("fill: {color}; stroke: none")),
        Marker::OpenCircle => svg.circle(
            x,
            y,
            3.5,
            "marker",
            &format!("fill: #ffffff; stroke: {color}; stroke-width: 1.4"),
        ),
        Marker::Square => svg.rect_styled(x - 3.2, y - 3.2, 6.4, 6.4, &format!("fill: {color}; stroke: none")),
        Marker::OpenTriangle => svg.path(
            &format!(
                "M {} {} L {} {} L {} {} Z",
                c(x),
                c(y - 4.5),
                c(x + 4.2),
                c(y + 3.0),
                c(x - 4.2),
                c(y + 3.0)
            ),
            "marker",
            &format!("fill: #ffffff; stroke: {color}; stroke-width: 1.4"),
        ),
    }
}

impl Svg {
    fn rect_styled(&mut self, x: f64, y: f64, w: f64, h: f64, style: &str) {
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

/// The panel title of a mode, e.g. `Mode 3: 2.3456 Hz (14.738 rad/s)` or
/// `Mode 1: rigid body, 0 Hz (0 rad/s)`; frequencies with five significant digits
/// ([`fmt_sig`]).
pub fn mode_title(mode: &Mode) -> String {
    let freq = format!("{} Hz ({} rad/s)", fmt_sig(mode.hz(), 5), fmt_sig(mode.omega, 5));
    if mode.rigid_body {
        format!("Mode {}: rigid body, {freq}", mode.index)
    } else {
        format!("Mode {}: {freq}", mode.index)
    }
}

/// Vertical slots of the beams, top to bottom: two beams in file order; with three or more the
/// first beam (the core) in the middle and the others alternately above and below it, so that
/// springs from the core to each other beam do not cross a third beam.
pub fn beam_slots(n: usize) -> Vec<usize> {
    if n <= 2 {
        return (0..n).collect();
    }
    // order[k] = beam drawn in slot k (top to bottom).
    let mut above = Vec::new();
    let mut below = Vec::new();
    for b in 1..n {
        if b % 2 == 1 {
            above.push(b);
        } else {
            below.push(b);
        }
    }
    let mut order: Vec<usize> = above.into_iter().rev().collect();
    order.push(0);
    order.extend(below);
    // slot_of[beam]
    let mut slot_of = vec![0; n];
    for (slot, &b) in order.iter().enumerate() {
        slot_of[b] = slot;
    }
    slot_of
}

/// A zig-zag from `(x1, y1)` to `(x2, y2)`: straight leads of 20 % at both ends, `teeth`
/// teeth of half-width `amp` between them.
pub fn zigzag(x1: f64, y1: f64, x2: f64, y2: f64, teeth: usize, amp: f64) -> String {
    let (dx, dy) = (x2 - x1, y2 - y1);
    let len = (dx * dx + dy * dy).sqrt();
    if len < 1e-9 {
        return format!("M {} {}", c(x1), c(y1));
    }
    let (ux, uy) = (dx / len, dy / len);
    let (nx, ny) = (-uy, ux);
    let lead = 0.2 * len;
    let body = len - 2.0 * lead;
    let n = 2 * teeth.max(1);
    let mut d = format!("M {} {} L {} {}", c(x1), c(y1), c(x1 + ux * lead), c(y1 + uy * lead));
    for i in 0..n {
        let t = lead + body * (i as f64 + 0.5) / n as f64;
        let s = if i % 2 == 0 { amp } else { -amp };
        let _ = write!(d, " L {} {}", c(x1 + ux * t + nx * s), c(y1 + uy * t + ny * s));
    }
    let _ = write!(
        d,
        " L {} {} L {} {}",
        c(x1 + ux * (len - lead)),
        c(y1 + uy * (len - lead)),
        c(x2),
        c(y2)
    );
    d
}

/// The mode-shape figure: one panel per mode in a grid, every beam on its own baseline (the
/// undeformed axis, dashed) with its name, the deflection `Y(x)` scaled so that the largest
/// deflection of the mode fills about a third of the distance between beams, springs drawn
/// as zig-zags between their (displaced) attachment points, supports at the beam ends, and
/// the frequency in Hz and rad/s in each panel's title ([`mode_title`]).
pub fn mode_shapes_figure(model: &ValidModel, modes: &[(Mode, ModeShape)], title: &str) -> String {
    let nb = model.beams.len().max(1);
    let cols = match modes.len() {
        0..=2 => 1,
        3..=12 => 2,
        _ => 3,
    };
    let rows = modes.len().div_ceil(cols).max(1);
    let (panel_w, slot_h) = (560.0, 74.0);
    let panel_h = 34.0 + slot_h * nb as f64 + 34.0;
    let (margin, gap, head) = (16.0, 14.0, 58.0);
    let width = 2.0 * margin + cols as f64 * panel_w + (cols - 1) as f64 * gap;
    let height = head + rows as f64 * (panel_h + gap) + margin;
    let mut svg = Svg::new(width, height);
    svg.text(width / 2.0, 26.0, "middle", "figure-title", title);
    svg.text(
        width / 2.0,
        44.0,
        "middle",
        "caption",
        "deflection Y(x) of every beam about its undeformed axis (dashed), scaled per panel; springs as zig-zags; x from each beam's start",
    );
    let x_max = model.beams.iter().map(|b| b.length).fold(0.0, f64::max).max(1e-12);
    let slots = beam_slots(nb);
    let label_w = 88.0;
    for (k, (mode, shape)) in modes.iter().enumerate() {
        let (col, row) = (k % cols, k / cols);
        let px = margin + col as f64 * (panel_w + gap);
        let py = head + row as f64 * (panel_h + gap);
        let mode_title = mode_title(mode);
        svg.open_group(&format!("mode-{}", mode.index), &mode_title);
        svg.rect(px, py, panel_w, panel_h, "panel-frame");
        svg.text(px + panel_w / 2.0, py + 20.0, "middle", "panel-title", &mode_title);
        let (ax0, ax1) = (px + label_w, px + panel_w - 18.0);
        let sx = |x: f64| ax0 + x / x_max * (ax1 - ax0);
        let base = |beam: usize| py + 34.0 + slot_h * (slots[beam] as f64 + 0.5);
        let peak = shape
            .beams
            .iter()
            .flat_map(|b| b.y.iter())
            .fold(0.0_f64, |a, &y| a.max(y.abs()));
        let scale = if peak > 0.0 { 0.36 * slot_h / peak } else { 0.0 };
        let deflection = |beam: usize, x: f64| -> f64 {
            shape
                .beams
                .get(beam)
                .map(|b| crate::shapes::interpolate(&b.x, &b.y, x))
                .unwrap_or(0.0)
        };
        let sy = |beam: usize, x: f64| base(beam) - scale * deflection(beam, x);
        // Springs between beams, behind the beams.
        for s in &model.springs {
            let (xa, ya) = (sx(s.a.x), sy(s.a.beam, s.a.x));
            let (xb, yb) = (sx(s.b.x), sy(s.b.beam, s.b.x));
            svg.path(&zigzag(xa, ya, xb, yb, 5, 4.0), "spring", "");
        }
        for (bi, beam) in model.beams.iter().enumerate() {
            let y0 = base(bi);
            let color = PALETTE[bi % PALETTE.len()];
            svg.line(sx(0.0), y0, sx(beam.length), y0, "undeformed");
            svg.text(ax0 - 10.0, y0 + 4.0, "end", "beam-label", &beam.name);
            if let Some(b) = shape.beams.get(bi) {
                let pts: Vec<(f64, f64)> = b.x.iter().zip(&b.y).map(|(&x, &y)| (sx(x), y0 - scale * y)).collect();
                svg.polyline(&pts, "shape", &format!("stroke: {color}"));
            }
            support(&mut svg, beam.start, sx(0.0), y0, -1.0);
            support(&mut svg, beam.end, sx(beam.length), y0, 1.0);
        }
        for s in &model.springs {
            svg.circle(sx(s.a.x), sy(s.a.beam, s.a.x), 2.2, "attach", "");
            svg.circle(sx(s.b.x), sy(s.b.beam, s.b.x), 2.2, "attach", "");
        }
        // Point elements.
        for p in &model.points {
            let (x, y) = (sx(p.at.x), sy(p.at.beam, p.at.x));
            match p.element {
                PointElement::GroundSpring { .. } => {
                    let g = base(p.at.beam) + 0.45 * slot_h;
                    svg.path(&zigzag(x, y, x, g, 4, 3.5), "spring", "");
                    ground(&mut svg, x, g);
                }
                PointElement::RotationalGroundSpring { .. } => {
                    svg.path(
                        &format!("M {} {} A 6 6 0 1 1 {} {}", c(x + 6.0), c(y), c(x), c(y + 6.0)),
                        "spring",
                        "",
                    );
                }
                PointElement::LumpedMass { .. } => svg.circle(x, y, 4.5, "mass", ""),
            }
        }
        // x axis.
        let yb = py + panel_h - 24.0;
        svg.line(sx(0.0), yb, sx(x_max), yb, "axis");
        for t in nice_ticks(0.0, x_max, 6) {
            svg.line(sx(t), yb, sx(t), yb + 4.0, "tick");
            svg.text(sx(t), yb + 15.0, "middle", "tick-label", &tick_label(t));
        }
        svg.text(ax0 - 10.0, yb + 15.0, "end", "tick-label", "x [m]");
        svg.close_group();
    }
    svg.finish(title)
}

/// A support symbol at a beam end (`side` −1 at the start, +1 at the end).
fn support(svg: &mut Svg, bc: BoundaryCondition, x: f64, y: f64, side: f64) {
    match bc {
        BoundaryCondition::Free => {}
        BoundaryCondition::Pinned => {
            svg.path(
                &format!(
                    "M {} {} L {} {} L {} {} Z",
                    c(x),
                    c(y),
                    c(x - 6.0),
                    c(y + 10.0),
                    c(x + 6.0),
                    c(y + 10.0)
                ),
                "support",
                "",
            );
            ground(svg, x, y + 10.0);
        }
        BoundaryCondition::Clamped => {
            svg.line(x, y - 12.0, x, y + 12.0, "ground");
            for i in 0..5 {
                let yy = y - 12.0 + 6.0 * i as f64;
                svg.line(x, yy, x + 5.0 * side, yy + 5.0, "ground");
            }
        }
        BoundaryCondition::Sliding => {
            let xs = x + 5.0 * side;
            svg.circle(x + 2.5 * side, y - 5.0, 2.2, "support", "");
            svg.circle(x + 2.5 * side, y + 5.0, 2.2, "support", "");
            svg.line(xs, y - 12.0, xs, y + 12.0, "ground");
        }
    }
}

/// A hatched ground line under `(x, y)`.
fn ground(svg: &mut Svg, x: f64, y: f64) {
    svg.line(x - 9.0, y, x + 9.0, y, "ground");
    for i in 0..4 {
        let xx = x - 7.0 + 5.0 * i as f64;
        svg.line(xx, y, xx - 4.0, y + 4.0, "ground");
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
    fn slots_put_the_core_in_the_middle() {
        assert_eq!(beam_slots(1), vec![0]);
        assert_eq!(beam_slots(2), vec![0, 1]);
        // core, booster a, booster b: a above, core, b below.
        assert_eq!(beam_slots(3), vec![1, 0, 2]);
        assert_eq!(beam_slots(4), vec![2, 1, 3, 0]);
    }

    #[test]
    fn coordinates_are_short() {
        assert_eq!(c(1.0), "1");
        assert_eq!(c(-0.001), "0");
        assert_eq!(c(2.346), "2.35");
        assert_eq!(c(f64::NAN), "0");
    }
}
