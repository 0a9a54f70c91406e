//! `mstmm det`: the scaled characteristic determinant `|Δ(ω)|` of one part or all on a grid,
//! with the certified roots; computed here ([`scan`]), written as CSV or drawn as a chart by
//! [`mstmm::report::det`].

use super::{check_points, solve_failure, solver, write_file, Failure, MAX_GRID_POINTS};
use crate::DetArgs;
use mstmm::output::fmt_sig;
use mstmm::report::det::{det_csv, det_figure, DetRoot, DetSample, DetScan};
use mstmm::solver::{Solver, Target};
use std::path::Path;

/// The output format, from the file name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Svg,
    Csv,
}

pub(crate) fn det(a: &DetArgs) -> Result<String, Failure> {
    let (lo, hi) = (a.omega_min, a.omega_max);
    if !(lo.is_finite() && lo >= 0.0) {
        return Err(Failure::Input(format!(
            "--omega-min: must be a finite number >= 0, got {lo}"
        )));
    }
    if !(hi.is_finite() && hi > lo) {
        return Err(Failure::Input(format!(
            "--omega-max: must be a finite number > --omega-min ({lo}), got {hi}"
        )));
    }
    check_points(a.points, MAX_GRID_POINTS)?;
    let format = format(&a.out)?;
    let mut solver = solver(&a.model)?;
    let parts = parse_parts(&a.part, solver.parts.len())?;
    let scan = scan(
        &mut solver,
        &a.model.model,
        &parts,
        (lo, hi),
        a.points,
        format == Format::Svg,
    )?;
    let contents = match format {
        Format::Svg => det_figure(&scan),
        Format::Csv => det_csv(&scan),
    };
    write_file(&a.out, &contents)?;
    let root_list: Vec<String> = scan
        .roots
        .iter()
        .map(|r| format!("{} rad/s", fmt_sig(r.omega, 8)))
        .collect();
    Ok(format!(
        "wrote {} ({} points, parts {}); roots in [{}, {}] rad/s: {}\n",
        a.out.display(),
        scan.points,
        scan.part_list(),
        fmt_sig(lo, 5),
        fmt_sig(hi, 5),
        if root_list.is_empty() {
            "none".to_string()
        } else {
            root_list.join(", ")
        }
    ))
}

/// `.svg` (figure) or `.csv`, case-insensitive.
fn format(out: &Path) -> Result<Format, Failure> {
    let ext = out.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase());
    match ext.as_deref() {
        Some("svg") => Ok(Format::Svg),
        Some("csv") => Ok(Format::Csv),
        _ => Err(Failure::Input(format!(
            "--out {}: the file name must end in .svg or .csv",
            out.display()
        ))),
    }
}

/// `--part`: `all` or a part number from 1 to `n_parts`.
fn parse_parts(part: &str, n_parts: usize) -> Result<Vec<usize>, Failure> {
    if part.eq_ignore_ascii_case("all") {
        return Ok((1..=n_parts).collect());
    }
    match part.parse::<usize>() {
        Ok(p) if (1..=n_parts).contains(&p) => Ok(vec![p]),
        _ => Err(Failure::Input(format!(
            "--part {part}: must be `all` or a part number from 1 to {n_parts}"
        ))),
    }
}

/// `|Δ(ω)|` of `parts` at `points` equally spaced `ω` on `[lo, hi]`, and the roots there from
/// the certified solve. With `at_roots` the samples also include every root, so that each dip
/// of a figure reaches its root.
fn scan(
    solver: &mut Solver,
    path: &Path,
    parts: &[usize],
    (lo, hi): (f64, f64),
    points: usize,
    at_roots: bool,
) -> Result<DetScan, Failure> {
    let spectrum = solver.solve(Target::UpTo(hi)).map_err(|e| solve_failure(path, e))?;
    let roots: Vec<DetRoot> = spectrum
        .modes
        .iter()
        .filter(|m| parts.contains(&m.part) && m.copy == 0 && m.omega >= lo && m.omega <= hi)
        .map(|m| DetRoot {
            omega: m.omega,
            index: m.index,
        })
        .collect();
    let n = points;
    let mut plotted: Vec<f64> = (0..n).map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64).collect();
    if at_roots {
        plotted.extend(roots.iter().map(|r| r.omega));
        plotted.sort_by(f64::total_cmp);
    }
    let mut samples: Vec<(usize, Vec<DetSample>)> = Vec::new();
    for &p in parts {
        let ps = &mut solver.parts[p - 1];
        let v: Vec<DetSample> = plotted
            .iter()
            .map(|&w| {
                let d = ps.det(w);
                (w, d.log_abs / std::f64::consts::LN_10, d.phase)
            })
            .collect();
        samples.push((p, v));
    }
    Ok(DetScan {
        name: solver.analysis.model.spec.name.clone(),
        lo,
        hi,
        points,
        samples,
        roots,
    })
}
