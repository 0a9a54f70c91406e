//! `mstmm solve`: the natural frequencies as a table, CSV or JSON, with the modal summary.

use super::{solve_failure, solver, Failure};
use crate::SolveArgs;
use mstmm::output::{self, SpectrumRecord};
use mstmm::solver::modal::{self, Reference};
use mstmm::solver::SolveError;

/// Sample points per beam of the mode shapes behind the modal quantities.
pub(crate) const MODAL_POINTS: usize = 201;

pub(crate) fn solve(a: &SolveArgs) -> Result<String, Failure> {
    let target = a.target.target()?;
    let reference = Reference::parse(&a.reference).map_err(|e| match e {
        SolveError::InvalidOption { reason, .. } => Failure::Input(format!("--reference: {reason}")),
        e => Failure::Input(format!("--reference: {e}")),
    })?;
    let mut solver = solver(&a.model)?;
    let path = &a.model.model;
    // The reference point is checked before the solve: a bad one is a bad argument.
    if a.json || a.summary {
        modal::geometry(&solver.analysis.model, &reference)
            .map_err(|e| Failure::Input(format!("{}: --reference {}: {e}", path.display(), a.reference)))?;
    }
    let spectrum = solver.solve(target).map_err(|e| solve_failure(path, e))?;
    let name = solver.analysis.model.spec.name.clone();
    eprint!("{}", output::stability_warnings(&spectrum));
    // A damped model's modes are complex: no real shapes, no modal quantities (`null` in the
    // JSON, as for an unstable mode; a note under the table).
    let damped = spectrum.checks.iter().any(|c| c.damped.is_some());
    let analysis = if a.json || (a.summary && !damped) {
        Some(
            modal::analyse_modes(&mut solver, &spectrum.modes, &reference, MODAL_POINTS)
                .map_err(|e| solve_failure(path, e))?,
        )
    } else {
        None
    };
    let model = &solver.analysis.model;
    Ok(if a.json {
        let record = match &analysis {
            Some(m) => SpectrumRecord::with_modal(model, &spectrum, m),
            None => SpectrumRecord::new(&name, &spectrum),
        };
        let mut s = serde_json::to_string_pretty(&record).expect("serialises");
        s.push('\n');
        s
    } else if a.csv {
        output::spectrum_csv(&spectrum)
    } else {
        let mut s = output::spectrum_table(&name, &spectrum);
        if let Some(m) = &analysis {
            s.push_str(&output::modal_summary(model, &spectrum, m));
        } else if a.summary {
            s.push_str("modal quantities: not computed for a damped model (its mode shapes are complex)\n");
        }
        s
    })
}
