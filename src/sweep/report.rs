//! The outputs of a sweep: `sweep.csv`, `sweep.json` and `sweep.svg`.

use super::track::EventKind;
use super::SweepResult;
use crate::report::chart::{Chart, Legend, Marker, Series, VLine};
use crate::report::csv::csv_field;
use crate::report::svg::PALETTE;
use crate::report::text::fmt_sig;
use serde_json::{json, Value};
use std::fmt::Write;

/// A parameter value as a CSV field: a number in its shortest exact form, a string as it is,
/// anything else as JSON text.
fn value_field(v: &Value) -> String {
    match v {
        Value::String(s) => csv_field(s),
        v => csv_field(&v.to_string()),
    }
}

/// `sweep.csv`: `step,label,<one column per pointer>,branch,mode,omega,hz,mac_prev`, one row
/// per mode of every step (steps in order, modes ascending); `mac_prev` empty at a branch's
/// first step and for unstable modes.
pub fn csv(r: &SweepResult) -> String {
    let mut s = String::from("step,label");
    for p in &r.plan.parameters {
        s.push(',');
        s.push_str(&csv_field(p));
    }
    s.push_str(",branch,mode,omega,hz,mac_prev\n");
    for (step, row) in r.steps.iter().zip(&r.tracking.modes) {
        let values: String = step.values.iter().map(|v| format!(",{}", value_field(v))).collect();
        for (m, t) in step.modes.iter().zip(row) {
            let _ = writeln!(
                s,
                "{},{}{values},{},{},{},{},{}",
                step.step,
                csv_field(&step.label),
                t.branch,
                m.index,
                m.omega,
                m.hz(),
                t.mac_prev.map(|v| v.to_string()).unwrap_or_default()
            );
        }
    }
    s
}

/// `sweep.json`: `{"name", "parameters", "target", "steps": [{"step", "label", "values":
/// {pointer: value}, "modes": [{"branch", "mode", "omega", "hz", "mac_prev", "multiplicity",
/// "stability"}]}], "branches": [{"branch", "first_step", "last_step", "steps"}], "events":
/// [{"kind", "branches", "steps", "step", "gap", "exchange"}]}`.
pub fn json(r: &SweepResult) -> String {
    let steps: Vec<Value> = r
        .steps
        .iter()
        .zip(&r.tracking.modes)
        .map(|(step, row)| {
            let values: serde_json::Map<String, Value> = r
                .plan
                .parameters
                .iter()
                .cloned()
                .zip(step.values.iter().cloned())
                .collect();
            let modes: Vec<Value> = step
                .modes
                .iter()
                .zip(row)
                .map(|(m, t)| {
                    json!({"branch": t.branch, "mode": m.index, "omega": m.omega, "hz": m.hz(),
                        "mac_prev": t.mac_prev, "multiplicity": m.multiplicity, "stability": m.stability})
                })
                .collect();
            json!({"step": step.step, "label": step.label, "values": values, "modes": modes})
        })
        .collect();
    let mut branches: Vec<(usize, usize, usize)> = vec![(usize::MAX, 0, 0); r.tracking.branches];
    for (s, row) in r.tracking.modes.iter().enumerate() {
        for t in row {
            let b = &mut branches[t.branch - 1];
            b.0 = b.0.min(s);
            b.1 = b.1.max(s);
            b.2 += 1;
        }
    }
    let branches: Vec<Value> = branches
        .iter()
        .enumerate()
        .map(|(i, b)| json!({"branch": i + 1, "first_step": b.0, "last_step": b.1, "steps": b.2}))
        .collect();
    let doc = json!({
        "name": r.plan.name,
        "parameters": r.plan.parameters,
        "target": r.plan.target,
        "steps": steps,
        "branches": branches,
        "events": r.tracking.events,
    });
    let mut s = serde_json::to_string_pretty(&doc).expect("serialises");
    s.push('\n');
    s
}

/// The x coordinate of every step: the first parameter's value where every step's is a
/// number and no step is labelled, else the step number.
fn x_axis(r: &SweepResult) -> (Vec<f64>, String) {
    let labelled = r.steps.iter().any(|s| !s.label.is_empty());
    let first: Option<Vec<f64>> = r
        .steps
        .iter()
        .map(|s| s.values.first().and_then(Value::as_f64))
        .collect();
    match first {
        Some(x) if !labelled => (x, r.plan.parameters[0].clone()),
        _ => (r.steps.iter().map(|s| s.step as f64).collect(), "step".into()),
    }
}

/// `sweep.svg`: the frequency (Hz) of every branch against the first parameter (or the step
/// number, labelled, for a labelled table), one colour per branch; crossings marked by open
/// circles at the interpolated crossing point, veerings by open triangles on both branches at
/// the smallest gap.
pub fn svg(r: &SweepResult) -> String {
    let (xs, x_label) = x_axis(r);
    let n = r.tracking.branches;
    let mut points: Vec<Vec<(f64, f64)>> = vec![Vec::new(); n];
    for (s, (step, row)) in r.steps.iter().zip(&r.tracking.modes).enumerate() {
        for (m, t) in step.modes.iter().zip(row) {
            points[t.branch - 1].push((xs[s], m.hz()));
        }
    }
    let named = n <= 12;
    let mut series: Vec<Series> = points
        .into_iter()
        .enumerate()
        .map(|(i, mut p)| {
            // A branch that meets one x twice (two steps at one value of the first parameter)
            // is drawn in step order all the same.
            p.dedup();
            Series {
                name: if named {
                    format!("branch {}", i + 1)
                } else {
                    String::new()
                },
                color: PALETTE[i % PALETTE.len()].to_string(),
                points: p,
                line: true,
                marker: Marker::Circle,
            }
        })
        .collect();
    let hz = |b: usize, s: usize| {
        r.tracking.modes[s]
            .iter()
            .position(|t| t.branch == b)
            .map(|i| r.steps[s].modes[i].hz())
    };
    let (mut crossings, mut veerings) = (Vec::new(), Vec::new());
    for e in &r.tracking.events {
        let [a, b] = e.branches;
        match e.kind {
            EventKind::Crossing => {
                let [s0, s1] = e.steps;
                if let (Some(a0), Some(b0), Some(a1), Some(b1)) = (hz(a, s0), hz(b, s0), hz(a, s1), hz(b, s1)) {
                    let (d0, d1) = (a0 - b0, a1 - b1);
                    let t = if d0 != d1 { d0 / (d0 - d1) } else { 0.5 };
                    crossings.push((xs[s0] + t * (xs[s1] - xs[s0]), a0 + t * (a1 - a0)));
                }
            }
            EventKind::Veering => {
                for br in [a, b] {
                    if let Some(f) = hz(br, e.step) {
                        veerings.push((xs[e.step], f));
                    }
                }
            }
        }
    }
    for (name, color, marker, pts) in [
        ("crossing", "#000000", Marker::OpenCircle, crossings),
        ("veering", "#000000", Marker::OpenTriangle, veerings),
    ] {
        if !pts.is_empty() {
            series.push(Series {
                name: name.into(),
                color: color.into(),
                points: pts,
                line: false,
                marker,
            });
        }
    }
    let vlines = r
        .steps
        .iter()
        .filter(|s| !s.label.is_empty())
        .map(|s| VLine {
            x: xs[s.step],
            label: s.label.clone(),
        })
        .collect();
    let (lo, hi) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    let name = if r.plan.name.is_empty() { "sweep" } else { &r.plan.name };
    let chart = Chart {
        title: format!("Sweep: {name}"),
        caption: format!(
            "{} steps, {} branches (tracked by MAC), {} crossing(s), {} veering(s); x from {} to {}",
            r.steps.len(),
            n,
            r.tracking
                .events
                .iter()
                .filter(|e| e.kind == EventKind::Crossing)
                .count(),
            r.tracking
                .events
                .iter()
                .filter(|e| e.kind == EventKind::Veering)
                .count(),
            fmt_sig(lo, 5),
            fmt_sig(hi, 5)
        ),
        x_label,
        y_label: "f [Hz]".into(),
        series,
        vlines,
        legend: Legend::TopLeft,
        height: 560.0,
        ..Chart::default()
    };
    chart.to_svg()
}
