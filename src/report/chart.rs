//! The x–y chart ([`Chart`]) with an optional logarithmic y axis: `|Δ(ω)|` of `mstmm det`
//! and the frequency curves of sweeps.

use super::svg::{c, escape, nice_ticks, tick_label, Svg};
use std::fmt::Write;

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
