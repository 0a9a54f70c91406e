//! A bounded fuzz loop: cases run one after another on a worker thread, each under
//! `catch_unwind`; the calling thread watches the progress and reports a case that runs longer
//! than the per-case limit as a hang (the worker is then abandoned, and the test fails).

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Limits of a fuzz loop.
#[derive(Debug, Clone, Copy)]
pub struct Budget {
    /// Stop starting new cases after this long.
    pub total: Duration,
    /// At most this many cases.
    pub max_cases: usize,
    /// A case running longer than this is a hang.
    pub per_case: Duration,
}

impl Budget {
    /// At most `max_cases` cases, none started after `total_s` seconds, a case running longer
    /// than `per_case_s` seconds a hang.
    pub fn new(total_s: u64, max_cases: usize, per_case_s: u64) -> Self {
        Budget {
            total: Duration::from_secs(total_s),
            max_cases,
            per_case: Duration::from_secs(per_case_s),
        }
    }
}

/// The outcome category of a typed error: the name of its variant (the first word of its
/// `Debug` form).
pub fn variant<T: std::fmt::Debug>(e: &T) -> String {
    let s = format!("{e:?}");
    s.split(|c: char| !c.is_alphanumeric() && c != '_')
        .next()
        .unwrap_or("")
        .to_string()
}

/// How a fuzz loop ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// The code under test panicked.
    Panic {
        /// The case (as text).
        case: String,
        /// The panic message.
        message: String,
    },
    /// A case ran longer than the per-case limit.
    Hang {
        /// The case.
        case: String,
        /// How long it had run.
        seconds: f64,
    },
    /// The checker found a violated property.
    Violation {
        /// The case.
        case: String,
        /// What is wrong.
        what: String,
    },
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Panic { case, message } => write!(f, "panic: {message}\ncase: {case}"),
            Failure::Hang { case, seconds } => write!(f, "no result after {seconds:.1} s\ncase: {case}"),
            Failure::Violation { case, what } => write!(f, "{what}\ncase: {case}"),
        }
    }
}

/// What a fuzz loop did.
#[derive(Debug, Clone, Default)]
pub struct Stats {
    /// Cases run.
    pub cases: usize,
    /// Wall time, s.
    pub seconds: f64,
    /// Outcome categories (as the checker names them) with their counts, sorted by name.
    pub outcomes: Vec<(String, usize)>,
    /// The slowest case: seconds and the case.
    pub slowest: (f64, String),
    /// Cases that took longer than a second: seconds and outcome category.
    pub slow: Vec<(f64, String)>,
}

impl std::fmt::Display for Stats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "{} cases in {:.2} s", self.cases, self.seconds)?;
        for (k, v) in &self.outcomes {
            writeln!(f, "  {v:6}  {k}")?;
        }
        write!(f, "  slowest case {:.3} s", self.slowest.0)?;
        if !self.slow.is_empty() {
            write!(f, "; cases over 1 s:")?;
            for (t, k) in &self.slow {
                write!(f, " {t:.1} s ({k});")?;
            }
        }
        Ok(())
    }
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "non-string panic payload".into()
    }
}

/// Runs `check(case)` on the cases `next()` produces until a limit of `budget` is reached.
/// `describe(case)` is the text reported with a failure; `check` returns an outcome category
/// or a violated property.
pub fn fuzz<C, N, D, F>(budget: Budget, mut next: N, describe: D, check: F) -> Result<Stats, Failure>
where
    C: 'static,
    N: FnMut() -> C + Send + 'static,
    D: Fn(&C) -> String + Send + 'static,
    F: Fn(&C) -> Result<String, String> + Send + 'static,
{
    let progress = Arc::new(AtomicUsize::new(0));
    let current = Arc::new(Mutex::new(String::new()));
    let (tx, rx) = std::sync::mpsc::channel::<Result<Stats, Failure>>();
    let (p2, c2) = (progress.clone(), current.clone());
    let start = Instant::now();
    std::thread::spawn(move || {
        let mut stats = Stats::default();
        let mut outcomes: std::collections::BTreeMap<String, usize> = Default::default();
        while stats.cases < budget.max_cases && start.elapsed() < budget.total {
            let case = next();
            let text = describe(&case);
            if let Ok(mut c) = c2.lock() {
                c.clone_from(&text);
            }
            let t0 = Instant::now();
            let result = catch_unwind(AssertUnwindSafe(|| check(&case)));
            let dt = t0.elapsed().as_secs_f64();
            stats.cases += 1;
            p2.fetch_add(1, Ordering::SeqCst);
            if dt > stats.slowest.0 {
                stats.slowest = (dt, text.clone());
            }
            match result {
                Ok(Ok(cat)) => {
                    if dt > 1.0 {
                        stats.slow.push((dt, cat.clone()));
                        if std::env::var("FUZZ_SHOW_SLOW").is_ok() {
                            eprintln!("slow case ({dt:.1} s, {cat}): {text}");
                        }
                    }
                    *outcomes.entry(cat).or_default() += 1
                }
                Ok(Err(what)) => {
                    let _ = tx.send(Err(Failure::Violation { case: text, what }));
                    return;
                }
                Err(p) => {
                    let _ = tx.send(Err(Failure::Panic {
                        case: text,
                        message: panic_message(p.as_ref()),
                    }));
                    return;
                }
            }
        }
        stats.seconds = start.elapsed().as_secs_f64();
        stats.outcomes = outcomes.into_iter().collect();
        let _ = tx.send(Ok(stats));
    });
    let mut seen = 0;
    let mut since = Instant::now();
    loop {
        match rx.recv_timeout(Duration::from_millis(50)) {
            Ok(r) => return r,
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                return Err(Failure::Panic {
                    case: current.lock().map(|c| c.clone()).unwrap_or_default(),
                    message: "the worker thread died".into(),
                })
            }
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                let now = progress.load(Ordering::SeqCst);
                if now != seen {
                    seen = now;
                    since = Instant::now();
                } else if since.elapsed() > budget.per_case {
                    return Err(Failure::Hang {
                        case: current.lock().map(|c| c.clone()).unwrap_or_default(),
                        seconds: since.elapsed().as_secs_f64(),
                    });
                }
            }
        }
    }
}
