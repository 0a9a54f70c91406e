//! `mstmm modes`: the mode shapes, one CSV per mode, the list of modes, optionally JSON, and
//! the figure of all of them, written together into one folder.

use super::{check_points, check_samples, solve_failure, solver, Failure, MAX_SHAPE_POINTS};
use crate::ModesArgs;
use mstmm::files;
use mstmm::output::{self, fmt_sig};
use mstmm::solver::{Mode, ModeShape, Target};
use mstmm::svg;

pub(crate) fn modes(a: &ModesArgs) -> Result<String, Failure> {
    let target = a.target.target()?;
    check_points(a.points, MAX_SHAPE_POINTS)?;
    let mut solver = solver(&a.model)?;
    let path = &a.model.model;
    // The samples held are bounded before the solve where the mode count is asked for, and
    // after it where a frequency limit decides.
    let beams = solver.analysis.model.beams.len();
    if let Target::Lowest(n) = target {
        check_samples(n, beams, a.points)?;
    }
    let spectrum = solver.solve(target).map_err(|e| solve_failure(path, e))?;
    check_samples(spectrum.modes.len(), beams, a.points)?;
    let mut shapes: Vec<(Mode, ModeShape)> = Vec::new();
    for m in &spectrum.modes {
        let shape = solver.mode_shape(m, a.points).map_err(|e| solve_failure(path, e))?;
        shapes.push((*m, shape));
    }
    let model = &solver.analysis.model;
    let name = if model.spec.name.is_empty() {
        path.display().to_string()
    } else {
        model.spec.name.clone()
    };
    let figure = svg::mode_shapes_figure(model, &shapes, &format!("Mode shapes: {name}"));
    // Every file staged first and moved into place together: a failure leaves none of this
    // run's files, and no mode file of an earlier run survives next to them.
    let run_err = |e: files::WriteError| Failure::Run(e.to_string());
    let mut set = files::OutputSet::new(&a.out).map_err(run_err)?;
    let mut report = output::spectrum_table(&model.spec.name, &spectrum);
    let width = spectrum.modes.len().to_string().len().max(2);
    for (m, shape) in &shapes {
        let file = set
            .add(&format!("mode_{:0width$}.csv", m.index), &output::mode_csv(shape))
            .map_err(run_err)?;
        report.push_str(&format!(
            "wrote {} (mode {}, {} Hz)\n",
            file.display(),
            m.index,
            fmt_sig(m.hz(), 5)
        ));
    }
    let list = set
        .add("modes.csv", &output::spectrum_csv(&spectrum))
        .map_err(run_err)?;
    report.push_str(&format!("wrote {}\n", list.display()));
    if a.json {
        let doc = serde_json::json!({
            "model": model.spec.name,
            "modes": shapes.iter().map(|(m, sh)| serde_json::json!({"mode": m, "shape": sh})).collect::<Vec<_>>(),
        });
        let mut text = serde_json::to_string_pretty(&doc).expect("serialises");
        text.push('\n');
        let file = set.add("modes.json", &text).map_err(run_err)?;
        report.push_str(&format!("wrote {}\n", file.display()));
    }
    let fig = set.add("modes.svg", &figure).map_err(run_err)?;
    report.push_str(&format!("wrote {}\n", fig.display()));
    // A modes.json of an earlier `--json` run is stale without `--json`.
    set.commit(|n| files::is_mode_file(n) || (!a.json && n == "modes.json"))
        .map_err(run_err)?;
    Ok(report)
}
