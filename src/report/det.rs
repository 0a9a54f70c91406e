//! The scan of the characteristic determinant that `mstmm det` writes: `|Δ(ω)|` of each chosen
//! part on a grid ([`DetScan`]), as CSV ([`det_csv`]) or as a chart with the certified roots
//! marked ([`det_figure`]).

use super::chart::{Chart, Marker, Series, VLine};
use super::svg::PALETTE;
use super::text::fmt_sig;
use std::fmt::Write;

/// One sample of the scan: `(ω, log10 |Δ_scaled|, sign of Δ)`.
pub type DetSample = (f64, f64, f64);

/// A root of `Δ` inside the scanned range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetRoot {
    /// The root, rad/s.
    pub omega: f64,
    /// Its mode index in the merged spectrum.
    pub index: usize,
}

/// `|Δ(ω)|` of some parts of a model on `[lo, hi]`.
#[derive(Debug, Clone, PartialEq)]
pub struct DetScan {
    /// The model's name.
    pub name: String,
    /// The grid, rad/s: lower end.
    pub lo: f64,
    /// Upper end, rad/s.
    pub hi: f64,
    /// Grid points.
    pub points: usize,
    /// The scanned parts (1-based) with their samples.
    pub samples: Vec<(usize, Vec<DetSample>)>,
    /// The certified roots of those parts in `[lo, hi]`.
    pub roots: Vec<DetRoot>,
}

impl DetScan {
    /// The scanned part numbers, comma-separated.
    pub fn part_list(&self) -> String {
        self.samples
            .iter()
            .map(|(p, _)| p.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// `part,omega,abs_det,log10_abs_det,sign`, one line per sample.
pub fn det_csv(scan: &DetScan) -> String {
    let mut s = String::from("part,omega,abs_det,log10_abs_det,sign\n");
    for (p, v) in &scan.samples {
        for &(w, l, sign) in v {
            let _ = writeln!(s, "{p},{w},{},{l},{sign}", 10f64.powf(l));
        }
    }
    s
}

/// `|Δ(ω)|` on a logarithmic axis, one curve per part, every root marked by a circle on the
/// floor of the plot and a dashed line labelled with its mode index. A sample where `Δ`
/// vanishes exactly is drawn at the floor (the largest power of ten below every finite
/// sample).
pub fn det_figure(scan: &DetScan) -> String {
    let finite_min = scan
        .samples
        .iter()
        .flat_map(|(_, v)| v.iter().map(|s| s.1))
        .filter(|v| v.is_finite())
        .fold(f64::INFINITY, f64::min);
    let floor = if finite_min.is_finite() {
        finite_min.floor()
    } else {
        -16.0
    };
    let mut series: Vec<Series> = scan
        .samples
        .iter()
        .enumerate()
        .map(|(i, (p, v))| Series {
            name: if scan.samples.len() > 1 {
                format!("part {p}")
            } else {
                String::new()
            },
            color: PALETTE[i % PALETTE.len()].to_string(),
            points: v
                .iter()
                .map(|&(w, l, _)| (w, if l.is_finite() { l } else { floor }))
                .collect(),
            line: true,
            marker: Marker::None,
        })
        .collect();
    let mut root_series = Series {
        name: "roots (certified)".into(),
        color: "#c0392b".into(),
        points: Vec::new(),
        line: false,
        marker: Marker::OpenCircle,
    };
    let mut vlines = Vec::new();
    for r in &scan.roots {
        root_series.points.push((r.omega, floor));
        vlines.push(VLine {
            x: r.omega,
            label: format!("{}", r.index),
        });
    }
    series.push(root_series);
    let chart = Chart {
        title: "Scaled characteristic determinant |Δ(ω)|".to_string(),
        caption: format!(
            "{}: {} grid points, ω ∈ [{}, {}] rad/s; dashed lines: roots found (mode index); part(s) {}",
            scan.name,
            scan.points,
            fmt_sig(scan.lo, 5),
            fmt_sig(scan.hi, 5),
            scan.part_list()
        ),
        x_label: "ω [rad/s]".into(),
        y_label: "|Δ| (log scale)".into(),
        log_y: true,
        series,
        vlines,
        x_range: Some((scan.lo, scan.hi)),
        y_range: None,
        ..Chart::default()
    };
    chart.to_svg()
}
