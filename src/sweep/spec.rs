//! The sweep file and its expansion into steps ([`Sweep`], [`Plan`]).

use super::SweepError;
use mstmm_solver::Target;
use mstmm_topology::Model;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Largest number of steps of one sweep (the product of long lists grows fast).
pub const MAX_STEPS: usize = 1_000_000;

/// Largest number of shape samples (modes × beams × points) of one step.
pub const MAX_SAMPLES: usize = 2_000_000;

/// Default shape samples per beam of the tracking grid.
pub const DEFAULT_POINTS: usize = 101;

/// How the parameters' value lists combine into steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Combine {
    /// Every combination; the first parameter varies slowest (nested loops, first outermost).
    #[default]
    Product,
    /// Step `k` takes the `k`-th value of every parameter (a table: all lists of one length).
    Zip,
}

/// One swept parameter: a JSON Pointer (RFC 6901) into the model and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// The location in the model's JSON, e.g. `/springs/0/a/x` (it must exist in the model).
    pub pointer: String,
    /// The values it takes, in order (at least one).
    pub values: Vec<Value>,
}

/// What each step solves for: the lowest `modes` or every mode up to `omega_max` (rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TargetSpec {
    /// The lowest `n` modes ([`Target::Lowest`]).
    Modes(usize),
    /// Every mode up to `ω` rad/s ([`Target::UpTo`]).
    OmegaMax(f64),
}

impl TargetSpec {
    /// The solver's target.
    pub fn target(self) -> Target {
        match self {
            TargetSpec::Modes(n) => Target::Lowest(n),
            TargetSpec::OmegaMax(w) => Target::UpTo(w),
        }
    }
}

/// A sweep as read from a sweep file (or built in code).
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// Free-text name (default: the model's name).
    pub name: String,
    /// The model's JSON, before any parameter is applied.
    pub model: Value,
    /// The swept parameters.
    pub parameters: Vec<Parameter>,
    /// How their values combine.
    pub combine: Combine,
    /// What each step solves for.
    pub target: TargetSpec,
    /// Shape samples per beam of the tracking grid (2 to 10,001).
    pub points: usize,
    /// One label per step (a flight table's events: ignition, max q, …), or none.
    pub labels: Option<Vec<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    #[serde(default)]
    name: Option<String>,
    model: Value,
    parameters: Vec<ParameterFile>,
    #[serde(default)]
    combine: Option<Combine>,
    #[serde(default)]
    modes: Option<usize>,
    #[serde(default)]
    omega_max: Option<f64>,
    #[serde(default)]
    points: Option<usize>,
    #[serde(default)]
    labels: Option<Vec<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ParameterFile {
    pointer: String,
    values: Value,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RangeFile {
    from: f64,
    to: f64,
    steps: usize,
    #[serde(default)]
    scale: Option<String>,
}

/// The values of a range `{"from", "to", "steps", "scale"}`: both ends exactly, `steps` values.
fn range_values(r: &RangeFile) -> Result<Vec<Value>, String> {
    if !(r.from.is_finite() && r.to.is_finite()) {
        return Err("`from` and `to` must be finite numbers".into());
    }
    if r.steps == 0 || r.steps > MAX_STEPS {
        return Err(format!("`steps` must be from 1 to {MAX_STEPS}, got {}", r.steps));
    }
    let log = match r.scale.as_deref() {
        None | Some("linear") => false,
        Some("log") => true,
        Some(other) => return Err(format!("`scale` must be `linear` or `log`, got `{other}`")),
    };
    if log && !(r.from > 0.0 && r.to > 0.0) {
        return Err(format!(
            "a log range needs `from` and `to` > 0, got {} and {}",
            r.from, r.to
        ));
    }
    let n = r.steps;
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let t = if n == 1 { 0.0 } else { i as f64 / (n - 1) as f64 };
        let v = if i == 0 {
            r.from
        } else if i == n - 1 {
            r.to
        } else if log {
            r.from * (r.to / r.from).powf(t)
        } else {
            r.from + (r.to - r.from) * t
        };
        out.push(Value::from(v));
    }
    Ok(out)
}

impl Sweep {
    /// Reads a sweep file; a `"model"` path is relative to the sweep file's folder.
    ///
    /// # Errors
    /// [`SweepError::Io`] if a file cannot be read, [`SweepError::File`] for a malformed sweep
    /// file (naming the field or parameter).
    pub fn read(path: &Path) -> Result<Sweep, SweepError> {
        let text = std::fs::read_to_string(path).map_err(|source| SweepError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Self::from_json(&text, dir).map_err(|e| e.in_file(path))
    }

    /// Parses the text of a sweep file; a `"model"` path is relative to `dir`.
    ///
    /// # Errors
    /// As [`read`](Self::read) (the file named `sweep`).
    pub fn from_json(text: &str, dir: &Path) -> Result<Sweep, SweepError> {
        let bad = |message: String| SweepError::File {
            path: PathBuf::from("sweep"),
            message,
        };
        let file: SweepFile = serde_json::from_str(text).map_err(|e| bad(e.to_string()))?;
        let model = match file.model {
            Value::String(p) => {
                let path = dir.join(&p);
                let text = std::fs::read_to_string(&path).map_err(|source| SweepError::Io {
                    path: path.clone(),
                    source,
                })?;
                let v: Value = serde_json::from_str(&text).map_err(|e| SweepError::File {
                    path: path.clone(),
                    message: format!("the model is not JSON: {e}"),
                })?;
                // The model as given must be valid on its own.
                Model::from_json(&text).map_err(|e| SweepError::File {
                    path,
                    message: e.to_string(),
                })?;
                v
            }
            v @ Value::Object(_) => {
                Model::from_json(&v.to_string()).map_err(|e| bad(format!("`model`: {e}")))?;
                v
            }
            _ => {
                return Err(bad(
                    "`model` must be a path (string) or the model itself (object)".into()
                ))
            }
        };
        let target = match (file.modes, file.omega_max) {
            (Some(_), Some(_)) => return Err(bad("give `modes` or `omega_max`, not both".into())),
            (Some(0), None) => return Err(bad("`modes` must be at least 1".into())),
            (Some(n), None) => TargetSpec::Modes(n),
            (None, Some(w)) if !(w.is_finite() && w > 0.0) => {
                return Err(bad(format!("`omega_max` must be a finite number > 0, got {w}")))
            }
            (None, Some(w)) => TargetSpec::OmegaMax(w),
            (None, None) => TargetSpec::Modes(10),
        };
        let mut parameters = Vec::new();
        for (i, p) in file.parameters.into_iter().enumerate() {
            let name = format!("parameter {} `{}`", i + 1, p.pointer);
            let values = match p.values {
                Value::Array(a) => a,
                Value::Object(_) => {
                    let r: RangeFile =
                        serde_json::from_value(p.values).map_err(|e| bad(format!("{name}: `values`: {e}")))?;
                    range_values(&r).map_err(|e| bad(format!("{name}: `values`: {e}")))?
                }
                _ => {
                    return Err(bad(format!(
                        "{name}: `values` must be a list or a range {{\"from\", \"to\", \"steps\", \"scale\"}}"
                    )))
                }
            };
            parameters.push(Parameter {
                pointer: p.pointer,
                values,
            });
        }
        let name = file.name.unwrap_or_else(|| {
            model
                .get("name")
                .and_then(Value::as_str)
                .unwrap_or_default()
                .to_string()
        });
        Ok(Sweep {
            name,
            model,
            parameters,
            combine: file.combine.unwrap_or_default(),
            target,
            points: file.points.unwrap_or(DEFAULT_POINTS),
            labels: file.labels,
        })
    }

    /// Expands the sweep into its steps and checks every one of them: each pointer exists in
    /// the model, and every step's model is valid and analyses. Nothing is solved.
    ///
    /// # Errors
    /// [`SweepError::File`] (no parameter, an empty value list, `zip` lists of unequal
    /// lengths, a wrong number of labels, too many steps, bad `points`),
    /// [`SweepError::Pointer`] (a location not in the model), [`SweepError::InvalidStep`] (a
    /// step's model is invalid: the error names the step and the parameter).
    pub fn plan(&self) -> Result<Plan, SweepError> {
        let bad = |message: String| SweepError::File {
            path: PathBuf::from("sweep"),
            message,
        };
        if self.parameters.is_empty() {
            return Err(bad("`parameters` is empty: a sweep needs at least one".into()));
        }
        if !(2..=10_001).contains(&self.points) {
            return Err(bad(format!("`points` must be from 2 to 10001, got {}", self.points)));
        }
        for (i, p) in self.parameters.iter().enumerate() {
            if let Some(j) = self.parameters[..i].iter().position(|q| q.pointer == p.pointer) {
                return Err(bad(format!(
                    "parameter {} `{}`: the same pointer as parameter {}",
                    i + 1,
                    p.pointer,
                    j + 1
                )));
            }
            if p.values.is_empty() {
                return Err(bad(format!("parameter {} `{}`: `values` is empty", i + 1, p.pointer)));
            }
            let mut probe = self.model.clone();
            if probe.pointer_mut(&p.pointer).is_none() {
                return Err(SweepError::Pointer {
                    parameter: i + 1,
                    pointer: p.pointer.clone(),
                    step: 0,
                });
            }
        }
        if let TargetSpec::Modes(n) = self.target {
            let beams = self.model.get("beams").and_then(Value::as_array).map_or(1, Vec::len);
            let samples = n.saturating_mul(beams).saturating_mul(self.points);
            if samples > MAX_SAMPLES {
                return Err(bad(format!(
                    "`modes` {n} × {beams} beams × `points` {}: {samples} shape samples per step, more than {MAX_SAMPLES}; ask for fewer modes or points",
                    self.points
                )));
            }
        }
        let lens: Vec<usize> = self.parameters.iter().map(|p| p.values.len()).collect();
        let indices: Vec<Vec<usize>> = match self.combine {
            Combine::Zip => {
                if lens.iter().any(|&l| l != lens[0]) {
                    let list: Vec<String> = self
                        .parameters
                        .iter()
                        .enumerate()
                        .map(|(i, p)| format!("parameter {} `{}` has {}", i + 1, p.pointer, p.values.len()))
                        .collect();
                    return Err(bad(format!(
                        "`combine: zip` needs value lists of one length: {}",
                        list.join(", ")
                    )));
                }
                (0..lens[0]).map(|k| vec![k; lens.len()]).collect()
            }
            Combine::Product => {
                let total = lens
                    .iter()
                    .try_fold(1usize, |a, &l| a.checked_mul(l).filter(|&t| t <= MAX_STEPS));
                if total.is_none() {
                    return Err(bad(format!(
                        "the product of the value lists has more than {MAX_STEPS} steps"
                    )));
                }
                let total = total.unwrap_or(0);
                (0..total)
                    .map(|mut k| {
                        let mut idx = vec![0; lens.len()];
                        for j in (0..lens.len()).rev() {
                            idx[j] = k % lens[j];
                            k /= lens[j];
                        }
                        idx
                    })
                    .collect()
            }
        };
        if indices.len() > MAX_STEPS {
            return Err(bad(format!("more than {MAX_STEPS} steps")));
        }
        if let Some(l) = &self.labels {
            if l.len() != indices.len() {
                return Err(bad(format!(
                    "`labels` has {} entries for {} steps: give one per step",
                    l.len(),
                    indices.len()
                )));
            }
        }
        let steps: Vec<PlanStep> = indices
            .into_iter()
            .enumerate()
            .map(|(k, idx)| PlanStep {
                step: k,
                label: self.labels.as_ref().map(|l| l[k].clone()).unwrap_or_default(),
                values: idx
                    .iter()
                    .zip(&self.parameters)
                    .map(|(&i, p)| p.values[i].clone())
                    .collect(),
            })
            .collect();
        let plan = Plan {
            name: self.name.clone(),
            parameters: self.parameters.iter().map(|p| p.pointer.clone()).collect(),
            target: self.target,
            points: self.points,
            model: self.model.clone(),
            steps,
        };
        plan.check()?;
        Ok(plan)
    }
}

/// One step of a plan: its number (0-based), label and the value of every parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanStep {
    /// 0-based step number.
    pub step: usize,
    /// Its label (empty without `labels`).
    pub label: String,
    /// One value per parameter, in parameter order.
    pub values: Vec<Value>,
}

/// A sweep expanded into steps: what `DIR/plan.json` holds, and all that the steps, the
/// tracking and the outputs are computed from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    /// Free-text name.
    pub name: String,
    /// The pointers, in parameter order.
    pub parameters: Vec<String>,
    /// What each step solves for.
    pub target: TargetSpec,
    /// Shape samples per beam of the tracking grid.
    pub points: usize,
    /// The model before any parameter is applied.
    pub model: Value,
    /// The steps, in order.
    pub steps: Vec<PlanStep>,
}

impl Plan {
    /// The model JSON of step `k` (every parameter applied), or `None` for a pointer not in
    /// the model.
    fn edited(&self, values: &[(usize, &Value)]) -> Result<Value, usize> {
        let mut m = self.model.clone();
        for &(i, v) in values {
            match m.pointer_mut(&self.parameters[i]) {
                Some(slot) => *slot = v.clone(),
                None => return Err(i),
            }
        }
        Ok(m)
    }

    /// The model text of step `k` (every parameter applied), as the step's solve reads it.
    ///
    /// # Errors
    /// [`SweepError::Pointer`] if a pointer is not in the model (a pointer into a value that
    /// an earlier parameter replaced).
    pub fn model_text(&self, k: usize) -> Result<String, SweepError> {
        let step = &self.steps[k];
        let values: Vec<(usize, &Value)> = step.values.iter().enumerate().collect();
        self.edited(&values)
            .map(|m| m.to_string())
            .map_err(|i| SweepError::Pointer {
                parameter: i + 1,
                pointer: self.parameters[i].clone(),
                step: k,
            })
    }

    /// Checks that a plan read back from a file is one that [`Sweep::plan`] could have made:
    /// at least one parameter, steps numbered `0, 1, …` with one value per parameter, `points`
    /// in range.
    ///
    /// # Errors
    /// A message saying what is wrong.
    pub fn check_form(&self) -> Result<(), String> {
        if self.parameters.is_empty() {
            return Err("no parameters".into());
        }
        if !(2..=10_001).contains(&self.points) {
            return Err(format!("`points` {} out of range", self.points));
        }
        if self.steps.is_empty() || self.steps.len() > MAX_STEPS {
            return Err(format!("{} steps", self.steps.len()));
        }
        for (k, s) in self.steps.iter().enumerate() {
            if s.step != k || s.values.len() != self.parameters.len() {
                return Err(format!("step {k} is malformed"));
            }
        }
        Ok(())
    }

    /// Checks every step's model: valid, and analysed without error.
    fn check(&self) -> Result<(), SweepError> {
        use rayon::prelude::*;
        let first_error = self
            .steps
            .par_iter()
            .map(|s| self.check_step(s.step))
            .find_first(Result::is_err);
        first_error.unwrap_or(Ok(()))
    }

    fn check_step(&self, k: usize) -> Result<(), SweepError> {
        let text = self.model_text(k)?;
        let Err(message) = validate(&text) else {
            return Ok(());
        };
        // Name the parameter: the first whose value alone (the others as in the model) makes
        // the model invalid; else all of them together.
        let step = &self.steps[k];
        let single = (0..self.parameters.len()).find(|&i| {
            self.edited(&[(i, &step.values[i])])
                .map_or(true, |m| validate(&m.to_string()).is_err())
        });
        let describe = |i: usize| format!("parameter {} `{}` = {}", i + 1, self.parameters[i], step.values[i]);
        let parameters = match single {
            Some(i) => describe(i),
            None => (0..self.parameters.len()).map(describe).collect::<Vec<_>>().join(", "),
        };
        Err(SweepError::InvalidStep {
            step: k,
            label: step.label.clone(),
            parameters,
            message,
        })
    }
}

/// Whether a model text is a valid model that analyses and compiles.
fn validate(text: &str) -> Result<(), String> {
    let model = Model::from_json(text).map_err(|e| e.to_string())?;
    mstmm_solver::Solver::new(model, &mstmm_topology::AnalysisOptions::default()).map_err(|e| e.to_string())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_hit_both_ends_exactly() {
        let r = RangeFile {
            from: 0.1,
            to: 0.7,
            steps: 4,
            scale: None,
        };
        let v: Vec<f64> = range_values(&r).unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        assert_eq!(v[0], 0.1);
        assert_eq!(v[3], 0.7);
        assert!((v[1] - 0.3).abs() < 1e-15 && (v[2] - 0.5).abs() < 1e-15);
        let r = RangeFile {
            from: 1.0,
            to: 100.0,
            steps: 3,
            scale: Some("log".into()),
        };
        let v: Vec<f64> = range_values(&r).unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        assert_eq!(v[0], 1.0);
        assert!((v[1] - 10.0).abs() < 1e-12);
        assert_eq!(v[2], 100.0);
        for (from, to, steps, scale) in [(0.0, 1.0, 3, "log"), (1.0, 2.0, 0, "linear"), (1.0, 2.0, 3, "cubic")] {
            let r = RangeFile {
                from,
                to,
                steps,
                scale: Some(scale.into()),
            };
            assert!(range_values(&r).is_err(), "{from} {to} {steps} {scale}");
        }
    }
}
