//! Wall-time measurement for the bench binaries (`harness = false`).

use std::time::{Duration, Instant};

/// The median of `v` (the upper one of an even count).
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median wall time (s) of `f` over repetitions: at least `min_reps`, more while the total
/// stays under `budget` (at most 51); returns the number of repetitions and the last result.
pub fn time<T>(min_reps: usize, budget: Duration, mut f: impl FnMut() -> T) -> (f64, usize, T) {
    let mut times = Vec::new();
    let start = Instant::now();
    loop {
        let t = Instant::now();
        let out = f();
        times.push(t.elapsed().as_secs_f64());
        if times.len() >= min_reps.max(1) && (start.elapsed() > budget || times.len() >= 51) {
            let n = times.len();
            return (median(times), n, out);
        }
    }
}
