//! Solves per second through the Rust API, the reference of `examples/python/bench_python.py`:
//! every model of a JSON-lines file (one model per line) read, compiled and solved for its
//! lowest `--modes` natural frequencies — what `mstmm.Model.from_dict(d).solve(modes=…)` does
//! per call — on one thread, `--repeat` times; prints `{"solves", "seconds", "per_second"}`.
//!
//! ```sh
//! cargo run --release --example solve_rate -- MODELS.jsonl --modes 12 --repeat 1
//! ```

use mstmm::solver::{Solver, Target};
use mstmm::topology::{AnalysisOptions, Model};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .ok_or("usage: solve_rate MODELS.jsonl [--modes N] [--repeat R]")?;
    let (mut modes, mut repeat) = (12usize, 1usize);
    while let Some(a) = args.next() {
        let v = args.next().ok_or(format!("{a}: needs a value"))?;
        match a.as_str() {
            "--modes" => modes = v.parse()?,
            "--repeat" => repeat = v.parse()?,
            _ => return Err(format!("unknown argument {a}").into()),
        }
    }
    let text = std::fs::read_to_string(&path)?;
    let models: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    let mut checksum = 0.0;
    let start = Instant::now();
    for _ in 0..repeat {
        for m in &models {
            let model = Model::from_json(m)?;
            let mut solver = Solver::new(model, &AnalysisOptions::default())?;
            let spectrum = solver.solve(Target::Lowest(modes))?;
            checksum += spectrum.modes.iter().map(|m| m.omega).sum::<f64>();
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    let solves = models.len() * repeat;
    println!(
        "{}",
        serde_json::json!({"solves": solves, "seconds": seconds, "per_second": solves as f64 / seconds,
                           "checksum": checksum})
    );
    Ok(())
}
