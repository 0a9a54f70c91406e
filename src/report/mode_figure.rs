//! The mode-shape figure ([`mode_shapes_figure`]): one panel per mode, every beam at its
//! slot with its supports, springs, point elements and deformed shape.

use super::svg::{c, nice_ticks, tick_label, Svg, PALETTE};
use super::text::fmt_sig;
use mstmm_elements::PointElement;
use mstmm_solver::{Mode, ModeShape};
use mstmm_topology::{BoundaryCondition, ValidModel};
use std::fmt::Write;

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
                PointElement::GroundSpring { .. } | PointElement::DampedGroundSpring { .. } => {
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
    fn slots_put_the_core_in_the_middle() {
        assert_eq!(beam_slots(1), vec![0]);
        assert_eq!(beam_slots(2), vec![0, 1]);
        // core, booster a, booster b: a above, core, b below.
        assert_eq!(beam_slots(3), vec![1, 0, 2]);
        assert_eq!(beam_slots(4), vec![2, 1, 3, 0]);
    }
}
