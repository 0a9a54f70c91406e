//! Sweep throughput: the seed's Fig. 8b sweep (26 steps of the two-beam model, 8 modes and
//! their shapes each) and a booster flight table (5 steps, 8 modes), solved with 1 and with
//! 2 worker threads; prints steps per second (best of three runs, each into a fresh folder).
//!
//! ```text
//! cargo bench --bench sweep
//! ```

use mstmm::sweep::{self, RunOptions, Sweep};
use std::path::Path;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scratch = std::env::temp_dir().join(format!("mstmm-bench-sweep-{}", std::process::id()));
    println!(
        "{:<28} {:>7} {:>7} {:>12} {:>10}",
        "sweep", "steps", "threads", "best [s]", "steps/s"
    );
    for name in ["two_beam_fig8b", "booster_flight"] {
        let plan = Sweep::read(&root.join(format!("examples/models/{name}.sweep.json")))?.plan()?;
        let steps = plan.steps.len();
        let mut rates = Vec::new();
        for threads in [1, 2] {
            let mut best = f64::INFINITY;
            for run in 0..3 {
                let dir = scratch.join(format!("{name}-{threads}-{run}"));
                let _ = std::fs::remove_dir_all(&dir);
                let options = RunOptions {
                    threads: Some(threads),
                    ..RunOptions::default()
                };
                let t = Instant::now();
                sweep::run(&plan, &dir, &options)?;
                best = best.min(t.elapsed().as_secs_f64());
            }
            let rate = steps as f64 / best;
            rates.push(rate);
            println!("{name:<28} {steps:>7} {threads:>7} {best:>12.3} {rate:>10.1}");
        }
        println!("{name:<28} speed-up with 2 threads: {:.2}", rates[1] / rates[0]);
    }
    let _ = std::fs::remove_dir_all(&scratch);
    Ok(())
}
