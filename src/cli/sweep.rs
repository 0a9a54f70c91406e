//! `mstmm sweep`: run a sweep (resumable, in shards) or merge shards, then report its steps,
//! branches and files.

use super::Failure;
use crate::{SweepArgs, SweepCommand};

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

pub(crate) fn sweep(a: &SweepArgs) -> Result<String, Failure> {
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
