//! The `mstmm` command line: topology dump, equations, natural frequencies, mode shapes and
//! the characteristic determinant of a model file.
//!
//! Exit codes: 0 on success; 2 for bad arguments or a bad model (the message on stderr names
//! the offending item; nothing is printed on stdout); 1 when the solve itself fails (for
//! example when the completeness check cannot be passed) or an output file cannot be
//! written. Nothing partial is printed on stdout on failure.

use clap::{Args, Parser, Subcommand, ValueEnum};
use mstmm::compiler::{compile, Flavour};
use mstmm::files;
use mstmm::output::{self, fmt_sig, SpectrumRecord};
use mstmm::solver::modal::{self, Reference};
use mstmm::solver::{Mode, ModeShape, SolveError, Solver, Target};
use mstmm::svg::{self, Chart, Marker, Series, VLine};
use mstmm::topology::{analyse, seed_booster_options, AnalysisOptions, ValidModel};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Debug, Parser)]
#[command(
    name = "mstmm",
    version,
    about = "Natural vibration of coupled Euler–Bernoulli beams by the transfer matrix method of linear multibody systems (MSTMM) with virtual cutting of closed loops",
    after_help = "Exit codes: 0 success; 2 bad arguments or bad model file; 1 the solve failed or an output could not be written."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The analysed topology: parts, components, root, loops, virtual cuts, boundaries.
    Topology(TopologyArgs),
    /// The overall transfer equation: T, G and S block rows, cut relations, sizes of U_all.
    Equations(EquationsArgs),
    /// Natural frequencies, ascending, with the completeness check of every part.
    Solve(SolveArgs),
    /// Mode shapes: one CSV per mode and one SVG figure of all of them.
    Modes(ModesArgs),
    /// The scaled characteristic determinant |Δ(ω)| on a grid, with the roots marked.
    Det(DetArgs),
    /// The modal assurance criterion between two mode sets: at shared stations (`solve --json`)
    /// or shared sample points (`modes --json`); CSV on stdout, optionally an SVG heat map.
    Mac(MacArgs),
    /// A parameter sweep or flight table: every step solved (in parallel, resumable, in
    /// shards), the modes tracked by MAC into branches; writes DIR/sweep.csv, sweep.json,
    /// sweep.svg. `mstmm sweep merge --out DIR SHARD_DIR...` joins shards.
    Sweep(SweepArgs),
}

#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
struct SweepArgs {
    #[command(subcommand)]
    merge: Option<SweepCommand>,
    /// Sweep file (JSON; docs/sweeps.md).
    #[arg(value_name = "SWEEP.json", required = true)]
    sweep: Option<PathBuf>,
    /// Output folder (created if missing): plan.json, steps/NNNNN.json, sweep.csv, sweep.json,
    /// sweep.svg.
    #[arg(long, value_name = "DIR", required = true)]
    out: Option<PathBuf>,
    /// Worker threads (default: one per core).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Keep the step files of an interrupted run of the same sweep and solve only the rest.
    #[arg(long)]
    resume: bool,
    /// Solve only every n-th step, from step i (0 <= i < n), for a job array; no final outputs
    /// (join the shards with `mstmm sweep merge`).
    #[arg(long, value_name = "i/n")]
    shard: Option<String>,
}

#[derive(Debug, Subcommand)]
enum SweepCommand {
    /// Join the shard folders of one sweep into DIR, then track and write the outputs.
    Merge {
        /// Output folder.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// The shard folders (`--out` of each `--shard` run).
        #[arg(value_name = "SHARD_DIR", required = true)]
        shards: Vec<PathBuf>,
    },
}

#[derive(Debug, Args)]
struct MacArgs {
    /// First mode set (rows): `mstmm solve --json` output with stations, or `mstmm modes --json`'s
    /// modes.json.
    a: PathBuf,
    /// Second mode set (columns), of the same kind.
    b: PathBuf,
    /// Also write the matrix as an SVG heat map.
    #[arg(long, value_name = "FILE.svg")]
    svg: Option<PathBuf>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum NumberingArg {
    /// Components named after beams, positions and springs (the default rule).
    Names,
    /// The seed paper's numbering 1–19 of the core with two boosters (its Fig. 6).
    Seed,
}

#[derive(Debug, Args)]
struct ModelArgs {
    /// Model file (JSON, model format v1).
    model: PathBuf,
    /// Component numbering, root, cuts and input orders: the default rule or the seed's.
    #[arg(long, value_enum, default_value_t = NumberingArg::Names)]
    numbering: NumberingArg,
}

#[derive(Debug, Args)]
struct TopologyArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Print a JSON summary {root, loops, cuts, boundaries, unknowns, parts}.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
struct EquationsArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// LaTeX instead of plain text.
    #[arg(long)]
    latex: bool,
}

#[derive(Debug, Args)]
struct TargetArgs {
    /// The lowest N natural frequencies, rigid-body modes included (default 10; at most 500
    /// per part).
    #[arg(long, value_name = "N", conflicts_with = "omega_max")]
    modes: Option<usize>,
    /// Every natural frequency up to W rad/s.
    #[arg(long, value_name = "W", allow_negative_numbers = true)]
    omega_max: Option<f64>,
}

impl TargetArgs {
    fn target(&self) -> Result<Target, Failure> {
        match (self.modes, self.omega_max) {
            (Some(0), _) => Err(Failure::Input("--modes: must be at least 1".into())),
            (Some(n), _) => Ok(Target::Lowest(n)),
            (None, Some(w)) if !(w.is_finite() && w > 0.0) => Err(Failure::Input(format!(
                "--omega-max: must be a finite number > 0, got {w}"
            ))),
            (None, Some(w)) => Ok(Target::UpTo(w)),
            (None, None) => Ok(Target::Lowest(10)),
        }
    }
}

#[derive(Debug, Args)]
struct SolveArgs {
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    target: TargetArgs,
    /// JSON: {"model", "modes": [{index, omega, hz, rigid_body, part, multiplicity, ..., "modal",
    /// "stations"}], "checks", "modal_reference"}.
    #[arg(long, conflicts_with = "csv")]
    json: bool,
    /// CSV: index,omega,hz,rigid_body,part,multiplicity,omega_error.
    #[arg(long)]
    csv: bool,
    /// After the table, the modal summary: effective masses with cumulative percentages, the
    /// generalised stiffness check and the slope at every station.
    #[arg(long, conflicts_with_all = ["csv", "json"])]
    summary: bool,
    /// Reference point of the rotational participation: BEAM:X (m from the beam's start) or
    /// `cg` (the centre of mass, the default).
    #[arg(long, value_name = "BEAM:X", default_value = "cg")]
    reference: String,
}

#[derive(Debug, Args)]
struct ModesArgs {
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    target: TargetArgs,
    /// Output folder (created if missing): mode_NN.csv per mode, modes.csv, modes.svg.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Sample points per beam (2 to 100,001).
    #[arg(long, value_name = "P", default_value_t = 201)]
    points: usize,
    /// Also write DIR/modes.json: {"model", "modes": [{"mode": {...}, "shape": {"omega",
    /// "beams": [{"beam", "x", "y", "theta", "m", "q"}], "residual", "modal_mass"}}]}.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
struct DetArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Lower end of the ω grid, rad/s.
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    omega_min: f64,
    /// Upper end of the ω grid, rad/s.
    #[arg(long, value_name = "B", allow_negative_numbers = true)]
    omega_max: f64,
    /// Grid points (2 to 1,000,000).
    #[arg(long, value_name = "P", default_value_t = 1000)]
    points: usize,
    /// Which connected part: a 1-based number or `all`.
    #[arg(long, value_name = "N|all", default_value = "1")]
    part: String,
    /// Output file: .svg (figure) or .csv (part,omega,abs_det,log10_abs_det,sign).
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
}

/// Why a command failed, with its exit code.
#[derive(Debug)]
enum Failure {
    /// Bad arguments or a bad model: exit 2.
    Input(String),
    /// The solve failed or an output could not be written: exit 1.
    Run(String),
}

impl From<mstmm::Error> for Failure {
    fn from(e: mstmm::Error) -> Self {
        Failure::Input(e.to_string())
    }
}

fn solve_failure(path: &Path, e: SolveError) -> Failure {
    let msg = format!("{}: {e}", path.display());
    match e {
        SolveError::Topology(_)
        | SolveError::Compile(_)
        | SolveError::InvalidOption { .. }
        | SolveError::TooManyRoots { .. } => Failure::Input(msg),
        _ => Failure::Run(msg),
    }
}

fn options(model: &ValidModel, args: &ModelArgs) -> Result<AnalysisOptions, Failure> {
    match args.numbering {
        NumberingArg::Names => Ok(AnalysisOptions::default()),
        NumberingArg::Seed => seed_booster_options(model)
            .map_err(|e| Failure::Input(format!("{}: --numbering seed: {e}", args.model.display()))),
    }
}

fn solver(args: &ModelArgs) -> Result<Solver, Failure> {
    let model = mstmm::read_model(&args.model)?;
    let opts = options(&model, args)?;
    Solver::new(model, &opts).map_err(|e| solve_failure(&args.model, e))
}

/// Largest `--points` of `mstmm modes` (per beam): every sample of every mode is held until
/// the files are written (about 40 bytes each).
const MAX_SHAPE_POINTS: usize = 100_001;

/// Largest number of shape samples (modes × beams × points) of one `mstmm modes` run (about
/// 1 GB).
const MAX_SAMPLES: usize = 25_000_000;

/// Largest `--points` of `mstmm det`: one `Δ` evaluation each.
const MAX_GRID_POINTS: usize = 1_000_000;

/// `--points` within `[2, max]` (memory and time stay bounded).
fn check_points(points: usize, max: usize) -> Result<(), Failure> {
    if (2..=max).contains(&points) {
        Ok(())
    } else {
        Err(Failure::Input(format!(
            "--points: must be from 2 to {max}, got {points}"
        )))
    }
}

/// At most [`MAX_SAMPLES`] shape samples for `modes` modes of `beams` beams at `points` each.
fn check_samples(modes: usize, beams: usize, points: usize) -> Result<(), Failure> {
    let samples = modes.saturating_mul(beams).saturating_mul(points);
    if samples > MAX_SAMPLES {
        return Err(Failure::Input(format!(
            "--points {points} for {modes} modes of {beams} beams: {samples} samples, more than the \
             {MAX_SAMPLES} a run holds; ask for fewer points or modes"
        )));
    }
    Ok(())
}

fn write_file(path: &Path, contents: &str) -> Result<(), Failure> {
    files::write_atomic(path, contents).map_err(|e| Failure::Run(e.to_string()))
}

fn topology(a: &TopologyArgs) -> Result<String, Failure> {
    let model = mstmm::read_model(&a.model.model)?;
    let opts = options(&model, &a.model)?;
    let analysis = analyse(model, &opts).map_err(|e| Failure::Input(format!("{}: {e}", a.model.model.display())))?;
    if a.json {
        let mut s = serde_json::to_string_pretty(&analysis.summary()).expect("the summary serialises");
        s.push('\n');
        Ok(s)
    } else {
        Ok(analysis.to_string())
    }
}

fn equations(a: &EquationsArgs) -> Result<String, Failure> {
    let model = mstmm::read_model(&a.model.model)?;
    let opts = options(&model, &a.model)?;
    let path = a.model.model.display();
    let analysis = analyse(model, &opts).map_err(|e| Failure::Input(format!("{path}: {e}")))?;
    let compiled = compile(&analysis).map_err(|e| Failure::Input(format!("{path}: {e}")))?;
    let mut s = compiled.dump(if a.latex { Flavour::Latex } else { Flavour::Text });
    if !s.ends_with('\n') {
        s.push('\n');
    }
    Ok(s)
}

/// Sample points per beam of the mode shapes behind the modal quantities.
const MODAL_POINTS: usize = 201;

fn solve(a: &SolveArgs) -> Result<String, Failure> {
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
    let analysis = if a.json || a.summary {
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
        }
        s
    })
}

fn modes(a: &ModesArgs) -> Result<String, Failure> {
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

/// `(ω, log10 |Δ_scaled|, sign of Δ)`.
type DetSample = (f64, f64, f64);

fn det(a: &DetArgs) -> Result<String, Failure> {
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
    let ext = a
        .out
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    let svg_out = match ext.as_deref() {
        Some("svg") => true,
        Some("csv") => false,
        _ => {
            return Err(Failure::Input(format!(
                "--out {}: the file name must end in .svg or .csv",
                a.out.display()
            )))
        }
    };
    let mut solver = solver(&a.model)?;
    let n_parts = solver.parts.len();
    let parts: Vec<usize> = if a.part.eq_ignore_ascii_case("all") {
        (1..=n_parts).collect()
    } else {
        match a.part.parse::<usize>() {
            Ok(p) if (1..=n_parts).contains(&p) => vec![p],
            _ => {
                return Err(Failure::Input(format!(
                    "--part {}: must be `all` or a part number from 1 to {n_parts}",
                    a.part
                )))
            }
        }
    };
    let path = &a.model.model;
    // Roots in [lo, hi] of the chosen parts, from the certified solve.
    let spectrum = solver.solve(Target::UpTo(hi)).map_err(|e| solve_failure(path, e))?;
    let roots: Vec<&Mode> = spectrum
        .modes
        .iter()
        .filter(|m| parts.contains(&m.part) && m.copy == 0 && m.omega >= lo && m.omega <= hi)
        .collect();
    let n = a.points;
    let omegas: Vec<f64> = (0..n).map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64).collect();
    // The figure also samples every root, so that each dip reaches its root.
    let mut plotted = omegas.clone();
    if svg_out {
        plotted.extend(roots.iter().map(|r| r.omega));
        plotted.sort_by(f64::total_cmp);
    }
    let mut samples: Vec<(usize, Vec<DetSample>)> = Vec::new();
    for &p in &parts {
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
    let contents = if svg_out {
        let finite_min = samples
            .iter()
            .flat_map(|(_, v)| v.iter().map(|s| s.1))
            .filter(|v| v.is_finite())
            .fold(f64::INFINITY, f64::min);
        let floor = if finite_min.is_finite() {
            finite_min.floor()
        } else {
            -16.0
        };
        let series = samples
            .iter()
            .enumerate()
            .map(|(i, (p, v))| Series {
                name: if parts.len() > 1 {
                    format!("part {p}")
                } else {
                    String::new()
                },
                color: svg::PALETTE[i % svg::PALETTE.len()].to_string(),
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
        for r in &roots {
            root_series.points.push((r.omega, floor));
            vlines.push(VLine {
                x: r.omega,
                label: format!("{}", r.index),
            });
        }
        let mut series: Vec<Series> = series;
        series.push(root_series);
        let name = &solver.analysis.model.spec.name;
        let chart = Chart {
            title: "Scaled characteristic determinant |Δ(ω)|".to_string(),
            caption: format!(
                "{name}: {} grid points, ω ∈ [{}, {}] rad/s; dashed lines: roots found (mode index); part(s) {}",
                n,
                fmt_sig(lo, 5),
                fmt_sig(hi, 5),
                parts.iter().map(|p| p.to_string()).collect::<Vec<_>>().join(", ")
            ),
            x_label: "ω [rad/s]".into(),
            y_label: "|Δ| (log scale)".into(),
            log_y: true,
            series,
            vlines,
            x_range: Some((lo, hi)),
            y_range: None,
            ..Chart::default()
        };
        chart.to_svg()
    } else {
        let mut s = String::from("part,omega,abs_det,log10_abs_det,sign\n");
        for (p, v) in &samples {
            for &(w, l, sign) in v {
                s.push_str(&format!("{p},{w},{},{l},{sign}\n", 10f64.powf(l)));
            }
        }
        s
    };
    write_file(&a.out, &contents)?;
    let root_list: Vec<String> = roots.iter().map(|r| format!("{} rad/s", fmt_sig(r.omega, 8))).collect();
    Ok(format!(
        "wrote {} ({} points, parts {}); roots in [{}, {}] rad/s: {}\n",
        a.out.display(),
        n,
        parts.iter().map(|p| p.to_string()).collect::<Vec<_>>().join(", "),
        fmt_sig(lo, 5),
        fmt_sig(hi, 5),
        if root_list.is_empty() {
            "none".to_string()
        } else {
            root_list.join(", ")
        }
    ))
}

fn mac(a: &MacArgs) -> Result<String, Failure> {
    let read = |p: &Path| -> Result<mstmm::mac::ModeSet, Failure> {
        let text = if p.as_os_str() == "-" {
            let mut t = String::new();
            std::io::Read::read_to_string(&mut std::io::stdin(), &mut t)
                .map_err(|e| Failure::Input(format!("-: {e}")))?;
            t
        } else {
            std::fs::read_to_string(p).map_err(|e| Failure::Input(format!("{}: {e}", p.display())))?
        };
        mstmm::mac::read_mode_set(&text).map_err(|e| Failure::Input(format!("{}: {e}", p.display())))
    };
    let (sa, sb) = (read(&a.a)?, read(&a.b)?);
    let (m, shared) = mstmm::mac::mac_matrix(&sa, &sb)
        .map_err(|e| Failure::Input(format!("{} and {}: {e}", a.a.display(), a.b.display())))?;
    if shared.len() < sa.modes.len().max(sb.modes.len()) {
        eprintln!(
            "warning: {} shared {} for {} and {} modes: the MAC cannot tell every mode apart",
            shared.len(),
            sa.kind,
            sa.modes.len(),
            sb.modes.len()
        );
    }
    if let Some(svg) = &a.svg {
        let title = format!(
            "MAC: {} (rows) against {} (columns), {} shared {}",
            a.a.display(),
            a.b.display(),
            shared.len(),
            sa.kind
        );
        write_file(svg, &mstmm::mac::mac_svg(&sa, &sb, &m, &title))?;
    }
    Ok(mstmm::mac::mac_csv(&sa, &sb, &m))
}

fn sweep_failure(e: mstmm::sweep::SweepError) -> Failure {
    if e.is_input() {
        Failure::Input(e.to_string())
    } else {
        Failure::Run(e.to_string())
    }
}

/// `i/n` with `0 <= i < n`.
fn parse_shard(text: &str) -> Result<(usize, usize), Failure> {
    let bad = || Failure::Input(format!("--shard {text}: must be i/n with 0 <= i < n, e.g. 0/4"));
    let (i, n) = text.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

fn sweep(a: &SweepArgs) -> Result<String, Failure> {
    use mstmm::sweep::{self, EventKind, RunOptions, RunReport, Sweep};
    use std::io::IsTerminal;
    let summary = |r: RunReport, what: String| -> String {
        let mut s = what;
        if let Some((result, files)) = r.result {
            let count = |k: EventKind| result.tracking.events.iter().filter(|e| e.kind == k).count();
            s.push_str(&format!(
                "{} steps, {} branches, {} crossing(s), {} veering(s)\n",
                result.steps.len(),
                result.tracking.branches,
                count(EventKind::Crossing),
                count(EventKind::Veering)
            ));
            for f in files {
                s.push_str(&format!("wrote {}\n", f.display()));
            }
        }
        s
    };
    if let Some(SweepCommand::Merge { out, shards }) = &a.merge {
        let r = sweep::merge(out, shards).map_err(sweep_failure)?;
        return Ok(summary(
            r,
            format!("merged {} shard folder(s) into {}\n", shards.len(), out.display()),
        ));
    }
    let (Some(path), Some(out)) = (&a.sweep, &a.out) else {
        return Err(Failure::Input("sweep: SWEEP.json and --out DIR are required".into()));
    };
    if a.threads == Some(0) {
        return Err(Failure::Input("--threads: must be at least 1".into()));
    }
    let shard = a.shard.as_deref().map(parse_shard).transpose()?;
    if let Some(n) = a.threads {
        // The checks of the plan run on the same number of threads as the steps.
        let _ = rayon::ThreadPoolBuilder::new().num_threads(n).build_global();
    }
    let plan = Sweep::read(path).and_then(|s| s.plan()).map_err(sweep_failure)?;
    let options = RunOptions {
        threads: a.threads,
        resume: a.resume,
        shard,
        progress: std::io::stderr().is_terminal(),
    };
    let r = sweep::run(&plan, out, &options).map_err(sweep_failure)?;
    let what = format!(
        "{}: solved {} step(s), {} already done{}\n",
        path.display(),
        r.solved,
        r.skipped,
        shard
            .map(|(i, n)| format!(" (shard {i}/{n}: merge the shards with `mstmm sweep merge`)"))
            .unwrap_or_default()
    );
    Ok(summary(r, what))
}

fn run(cli: &Cli) -> Result<String, Failure> {
    match &cli.command {
        Command::Topology(a) => topology(a),
        Command::Equations(a) => equations(a),
        Command::Solve(a) => solve(a),
        Command::Modes(a) => modes(a),
        Command::Det(a) => det(a),
        Command::Mac(a) => mac(a),
        Command::Sweep(a) => sweep(a),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(out) => {
            let mut stdout = std::io::stdout().lock();
            match stdout.write_all(out.as_bytes()).and_then(|_| stdout.flush()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("error: cannot write to stdout: {e}");
                    ExitCode::from(1)
                }
            }
        }
        Err(Failure::Input(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
        Err(Failure::Run(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(1)
        }
    }
}
