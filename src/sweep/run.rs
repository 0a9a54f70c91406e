//! Running the steps of a plan (in parallel, resumable, sharded), merging shards, and the
//! final tracking and outputs.

use super::report;
use super::track::track;
use super::{Plan, StepMode, StepRecord, SweepError, SweepResult};
use crate::files::{self, WriteError};
use crate::shapes::interpolate;
use mstmm_solver::{Solver, Stability};
use mstmm_topology::{AnalysisOptions, Model, ValidModel};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// How to run a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RunOptions {
    /// Worker threads (`None`: one per core).
    pub threads: Option<usize>,
    /// Keep the step files already in `DIR/steps` (of the same plan) and solve only the others.
    pub resume: bool,
    /// `Some((i, n))`: solve only the steps `k` with `k mod n = i` (0 ≤ i < n) and write no
    /// final outputs (join the shards with [`merge`]).
    pub shard: Option<(usize, usize)>,
    /// Draw a progress bar on stderr (the command line: when stderr is a terminal).
    pub progress: bool,
}

/// What a run did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunReport {
    /// Steps solved by this run.
    pub solved: usize,
    /// Steps skipped because their files were already there (`resume`).
    pub skipped: usize,
    /// The tracked result and the files written (`None` for a shard).
    pub result: Option<(SweepResult, Vec<PathBuf>)>,
}

fn write_err(e: WriteError) -> SweepError {
    SweepError::Write(e)
}

/// Creates `dir` and its parents.
fn create_dir(dir: &Path) -> Result<(), SweepError> {
    std::fs::create_dir_all(dir).map_err(|source| {
        write_err(WriteError {
            path: dir.to_path_buf(),
            creating: true,
            source,
        })
    })
}

/// The file of step `k` in `dir`: `dir/steps/NNNNN.json`.
pub fn step_path(dir: &Path, k: usize) -> PathBuf {
    dir.join("steps").join(format!("{k:05}.json"))
}

/// The `m̄` of a beam at `x` (the segment holding `x`; at a joint, the one after it).
fn mass_at(model: &ValidModel, beam: usize, x: f64) -> f64 {
    let segs = &model.spec.beams[beam].segments;
    let mut start = 0.0;
    for s in segs {
        if x < start + s.length {
            return s.mass_per_length;
        }
        start += s.length;
    }
    segs.last().map_or(0.0, |s| s.mass_per_length)
}

/// Solves step `k` of `plan`: the model of the step read as a model file is, the solve of
/// [`Solver::solve`] and, per stable mode, its mass-normalised shape on the tracking grid.
///
/// # Errors
/// [`SweepError::InvalidStep`] for a model that does not read (checked by [`super::Sweep::plan`]
/// already), [`SweepError::Solve`] if the solve or a shape fails.
pub fn solve_step(plan: &Plan, k: usize) -> Result<StepRecord, SweepError> {
    let step = &plan.steps[k];
    let invalid = |message: String| SweepError::InvalidStep {
        step: k,
        label: step.label.clone(),
        parameters: "the parameters together".into(),
        message,
    };
    let model = Model::from_json(&plan.model_text(k)?).map_err(|e| invalid(e.to_string()))?;
    let mut solver = Solver::new(model, &AnalysisOptions::default()).map_err(|e| invalid(e.to_string()))?;
    let solve_err = |source| SweepError::Solve {
        step: k,
        label: step.label.clone(),
        source,
    };
    let spectrum = solver.solve(plan.target.target()).map_err(solve_err)?;
    let g = plan.points;
    let samples = spectrum.modes.len() * solver.analysis.model.beams.len() * g;
    if samples > super::spec::MAX_SAMPLES {
        return Err(SweepError::File {
            path: PathBuf::from("sweep"),
            message: format!(
                "step {k}: {} modes up to `omega_max` × {} beams × `points` {g} = {samples} shape samples, more than {}; lower `omega_max` or `points`",
                spectrum.modes.len(),
                solver.analysis.model.beams.len(),
                super::spec::MAX_SAMPLES
            ),
        });
    }
    let mut modes = Vec::with_capacity(spectrum.modes.len());
    for m in &spectrum.modes {
        let shape = if m.stability == Stability::Stable {
            let s = solver.mode_shape(m, g).map_err(solve_err)?;
            let model = &solver.analysis.model;
            model
                .beams
                .iter()
                .enumerate()
                .map(|(b, beam)| {
                    let l = beam.length;
                    let h = l / (g - 1) as f64;
                    let sampled = s.beams.iter().find(|bs| bs.beam == beam.name);
                    (0..g)
                        .map(|i| {
                            let x = if i == g - 1 { l } else { h * i as f64 };
                            let y = sampled.map_or(0.0, |bs| interpolate(&bs.x, &bs.y, x));
                            let w = if i == 0 || i == g - 1 { 0.5 * h } else { h };
                            (mass_at(model, b, x) * w).sqrt() * y
                        })
                        .collect()
                })
                .collect()
        } else {
            Vec::new()
        };
        modes.push(StepMode {
            index: m.index,
            omega: m.omega,
            omega_sq_re: m.omega_sq_re,
            omega_sq_im: m.omega_sq_im,
            stability: m.stability.name().to_string(),
            rigid_body: m.rigid_body,
            part: m.part,
            multiplicity: m.multiplicity,
            copy: m.copy,
            error: m.error,
            shape,
        });
    }
    Ok(StepRecord {
        step: k,
        label: step.label.clone(),
        values: step.values.clone(),
        modes,
    })
}

fn to_text<T: serde::Serialize>(v: &T) -> String {
    let mut s = serde_json::to_string(v).expect("serialises");
    s.push('\n');
    s
}

/// The step file of `k` in `dir` if it is there and belongs to `plan`.
fn read_step(dir: &Path, plan: &Plan, k: usize) -> Option<StepRecord> {
    let text = std::fs::read_to_string(step_path(dir, k)).ok()?;
    let r: StepRecord = serde_json::from_str(&text).ok()?;
    let s = &plan.steps[k];
    (r.step == k && r.values == s.values && r.label == s.label).then_some(r)
}

fn read_plan(dir: &Path) -> Result<Option<Plan>, SweepError> {
    let path = dir.join("plan.json");
    match std::fs::read_to_string(&path) {
        Ok(text) => {
            let plan: Plan = serde_json::from_str(&text).map_err(|e| SweepError::Folder {
                path: path.clone(),
                message: format!("not a sweep plan: {e}"),
            })?;
            plan.check_form().map_err(|e| SweepError::Folder {
                path,
                message: format!("not a sweep plan: {e}"),
            })?;
            Ok(Some(plan))
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(source) => Err(SweepError::Io { path, source }),
    }
}

/// Runs `plan` into `dir`: writes `dir/plan.json`, solves the steps (in parallel, each
/// stored atomically as `dir/steps/NNNNN.json` when done), and, unless a shard, tracks the
/// modes over all step files and writes `sweep.csv`, `sweep.json` and `sweep.svg`
/// ([`finalize`]). A failed step does not stop the others: they are all stored, then the
/// failure of the first failed step is returned (`resume` solves the rest later).
///
/// # Errors
/// [`SweepError::Folder`] when `resume` finds another sweep's plan in `dir`,
/// [`SweepError::Write`], [`SweepError::Solve`], [`SweepError::Threads`].
pub fn run(plan: &Plan, dir: &Path, options: &RunOptions) -> Result<RunReport, SweepError> {
    if let Some((i, n)) = options.shard {
        if n == 0 || i >= n {
            return Err(SweepError::Shard(format!("{i}/{n}: need 0 <= i < n")));
        }
    }
    let steps_dir = dir.join("steps");
    let existing = read_plan(dir);
    if options.resume {
        if let Some(old) = existing? {
            if old != *plan {
                return Err(SweepError::Folder {
                    path: dir.join("plan.json"),
                    message: "holds another sweep (its plan differs from this one): use another --out, or run without --resume to start over".into(),
                });
            }
        }
    }
    create_dir(&steps_dir)?;
    // A fresh run: step files of an earlier run are not this one's. Either way, the temporary
    // files of steps that a killed run was writing go.
    if let Ok(entries) = std::fs::read_dir(&steps_dir) {
        for e in entries.flatten() {
            if !options.resume || e.file_name().to_string_lossy().starts_with(files::STAGING_PREFIX) {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
    files::write_atomic(&dir.join("plan.json"), &to_text(plan)).map_err(write_err)?;
    let mine: Vec<usize> = (0..plan.steps.len()).filter(|&k| in_shard(options.shard, k)).collect();
    let todo: Vec<usize> = mine
        .iter()
        .copied()
        .filter(|&k| !(options.resume && read_step(dir, plan, k).is_some()))
        .collect();
    let skipped = mine.len() - todo.len();
    let bar = if options.progress {
        let b = indicatif::ProgressBar::new(todo.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:30} {pos}/{len} steps  {per_sec}  elapsed {elapsed_precise}  ETA {eta_precise}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let failures: Mutex<Vec<(usize, SweepError)>> = Mutex::new(Vec::new());
    let work = || {
        todo.par_iter().for_each(|&k| {
            let r = solve_step(plan, k)
                .and_then(|rec| files::write_atomic(&step_path(dir, k), &to_text(&rec)).map_err(write_err));
            if let Err(e) = r {
                failures.lock().unwrap_or_else(|p| p.into_inner()).push((k, e));
            }
            bar.inc(1);
        })
    };
    match options.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| SweepError::Threads(e.to_string()))?
            .install(work),
        None => work(),
    }
    bar.finish_and_clear();
    let mut failures = failures.into_inner().unwrap_or_else(|p| p.into_inner());
    failures.sort_by_key(|f| f.0);
    if let Some((_, e)) = failures.into_iter().next() {
        return Err(e);
    }
    let result = if options.shard.is_some() {
        None
    } else {
        Some(finalize(plan, dir)?)
    };
    Ok(RunReport {
        solved: todo.len(),
        skipped,
        result,
    })
}

/// Whether step `k` belongs to `shard` (every step without one).
fn in_shard(shard: Option<(usize, usize)>, k: usize) -> bool {
    match shard {
        Some((i, n)) => k % n == i,
        None => true,
    }
}

/// Reads every step file of `plan` from `dir`, tracks the modes and writes `sweep.csv`,
/// `sweep.json` and `sweep.svg` into `dir` (as one set: all or none). The outputs depend on
/// the plan and the step files only, so any order of solving, an interrupted run resumed, or
/// shards merged give the same bytes.
///
/// # Errors
/// [`SweepError::Missing`] naming the steps without a file, [`SweepError::Write`].
pub fn finalize(plan: &Plan, dir: &Path) -> Result<(SweepResult, Vec<PathBuf>), SweepError> {
    let mut steps = Vec::with_capacity(plan.steps.len());
    let mut missing = Vec::new();
    for k in 0..plan.steps.len() {
        match read_step(dir, plan, k) {
            Some(r) => steps.push(r),
            None => missing.push(k),
        }
    }
    if !missing.is_empty() {
        return Err(SweepError::Missing {
            dir: dir.to_path_buf(),
            steps: missing,
        });
    }
    let tracking = track(&steps);
    let result = SweepResult {
        plan: plan.clone(),
        steps,
        tracking,
    };
    let mut set = files::OutputSet::new(dir).map_err(write_err)?;
    let written = vec![
        set.add("sweep.csv", &report::csv(&result)).map_err(write_err)?,
        set.add("sweep.json", &report::json(&result)).map_err(write_err)?,
        set.add("sweep.svg", &report::svg(&result)).map_err(write_err)?,
    ];
    set.commit(|_| false).map_err(write_err)?;
    Ok((result, written))
}

/// Joins the step files of shard folders (each written by [`run`] with a `shard`, of one and
/// the same plan) into `out`, then [`finalize`]s there.
///
/// # Errors
/// [`SweepError::Folder`] for a folder without a plan, or with another plan than the first,
/// or a step whose files in two shards differ; [`SweepError::Missing`] for steps in no shard;
/// [`SweepError::Write`].
pub fn merge(out: &Path, shards: &[PathBuf]) -> Result<RunReport, SweepError> {
    let Some(first) = shards.first() else {
        return Err(SweepError::Shard("merge needs at least one shard folder".into()));
    };
    let mut plan: Option<Plan> = None;
    for d in shards {
        let p = read_plan(d)?.ok_or_else(|| SweepError::Folder {
            path: d.clone(),
            message: "no plan.json: not a sweep folder".into(),
        })?;
        match &plan {
            None => plan = Some(p),
            Some(q) if *q != p => {
                return Err(SweepError::Folder {
                    path: d.clone(),
                    message: format!("holds another sweep than {} (the plans differ)", first.display()),
                })
            }
            Some(_) => {}
        }
    }
    let plan = plan.unwrap_or_else(|| unreachable!("at least one shard"));
    // Every step found, checked against the plan, and byte-equal where two shards hold it.
    let mut found: Vec<Option<(PathBuf, String)>> = vec![None; plan.steps.len()];
    for d in shards {
        for k in 0..plan.steps.len() {
            if read_step(d, &plan, k).is_none() {
                continue;
            }
            let path = step_path(d, k);
            let text = std::fs::read_to_string(&path).map_err(|source| SweepError::Io {
                path: path.clone(),
                source,
            })?;
            match &found[k] {
                Some((p, t)) if *t != text => {
                    return Err(SweepError::Folder {
                        path,
                        message: format!("differs from {}: the same step solved differently", p.display()),
                    })
                }
                Some(_) => {}
                None => found[k] = Some((path, text)),
            }
        }
    }
    let missing: Vec<usize> = (0..found.len()).filter(|&k| found[k].is_none()).collect();
    if !missing.is_empty() {
        return Err(SweepError::Missing {
            dir: out.to_path_buf(),
            steps: missing,
        });
    }
    let steps_dir = out.join("steps");
    create_dir(&steps_dir)?;
    files::write_atomic(&out.join("plan.json"), &to_text(&plan)).map_err(write_err)?;
    for (k, f) in found.iter().enumerate() {
        if let Some((_, text)) = f {
            let to = step_path(out, k);
            if std::fs::read_to_string(&to).ok().as_deref() != Some(text) {
                files::write_atomic(&to, text).map_err(write_err)?;
            }
        }
    }
    let result = finalize(&plan, out)?;
    Ok(RunReport {
        solved: 0,
        skipped: plan.steps.len(),
        result: Some(result),
    })
}
