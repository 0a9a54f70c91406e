//! The main job: the seed's launch-vehicle core with two strap-on boosters
//! (`examples/models/triple_beam_booster.json`): three free–free beams under thrust, joined by
//! four springs that close two loops.
//!
//! Prints the sizes of the overall transfer equation in the seed's numbering
//! (`U_all: 16x32 -> 16x28 -> 16x16`), the lowest 12 natural frequencies with the completeness
//! check, and writes the mode-shape figure `booster_modes.svg` (and `booster_modes.csv`, the
//! frequencies) into the folder given as the first argument (default
//! `target/examples/booster`; the copies in `docs/figures/` were made with
//! `cargo run --release --example triple_beam_booster docs/figures`).
//!
//! ```text
//! cargo run --release --example triple_beam_booster [OUT_DIR]
//! ```

use mstmm::compiler::compile;
use mstmm::output::{check_line, spectrum_csv, spectrum_table};
use mstmm::solver::{Mode, ModeShape, Solver, Target};
use mstmm::topology::{analyse, seed_booster_options, AnalysisOptions};
use std::path::PathBuf;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let out: PathBuf = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target/examples/booster"));
    let start = Instant::now();
    let model = mstmm::read_model(root.join("examples/models/triple_beam_booster.json"))?;

    // The seed's numbering (its Fig. 6): root Z_{1,0}, cuts at bodies 9 and 2.
    let seed = analyse(model.clone(), &seed_booster_options(&model)?)?;
    let compiled = compile(&seed)?;
    let summary = seed.summary();
    println!("{}", model.spec.name);
    println!(
        "seed numbering: root {}, {} loops, cuts {}, {} boundaries, {} unknowns",
        summary.root,
        summary.loops,
        summary.cuts.join(" and "),
        summary.boundaries,
        summary.unknowns
    );
    for p in &compiled.parts {
        println!("seed numbering: {}", p.sizes);
    }

    // The spectrum (default analysis rule; the spectrum does not depend on the numbering).
    let mut solver = Solver::new(model, &AnalysisOptions::default())?;
    let spectrum = solver.solve(Target::Lowest(12))?;
    let solved = start.elapsed();
    print!("\n{}", spectrum_table("", &spectrum));
    let complete = spectrum
        .checks
        .iter()
        .all(|c| c.counted >= 0 && c.counted as usize == c.found);
    if !complete {
        for c in &spectrum.checks {
            eprintln!("{}", check_line(c));
        }
        return Err("completeness check failed".into());
    }

    let mut shapes: Vec<(Mode, ModeShape)> = Vec::new();
    for m in &spectrum.modes {
        shapes.push((*m, solver.mode_shape(m, 201)?));
    }
    let figure = mstmm::svg::mode_shapes_figure(
        &solver.analysis.model,
        &shapes,
        "Core stage with two strap-on boosters: the lowest 12 modes (MSTMM, virtual cutting)",
    );
    std::fs::create_dir_all(&out)?;
    std::fs::write(out.join("booster_modes.svg"), figure)?;
    std::fs::write(out.join("booster_modes.csv"), spectrum_csv(&spectrum))?;
    println!(
        "\nsolved in {:.1} ms ({} real and {} complex determinant evaluations); total {:.1} ms",
        solved.as_secs_f64() * 1e3,
        spectrum.real_evaluations,
        spectrum.complex_evaluations,
        start.elapsed().as_secs_f64() * 1e3
    );
    println!("wrote {}", out.join("booster_modes.svg").display());
    Ok(())
}
