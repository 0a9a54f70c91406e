"""Samples per second of the booster's dispersion solves: the Rust API (examples/solve_rate.rs,
one thread), direct Python calls (one thread), and Dask with 1 and 2 worker processes, on the
same samples in the same run; and the per-call overhead of the Python layer (JSON round trip of
the model dict, conversion to numpy), measured on the booster and on a one-beam model whose
solve is short enough for the overhead to show.

    python examples/python/bench_python.py --samples 400

Results are printed as a table (and as JSON with --json). docs/python.md quotes a run.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

import mstmm

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dispersion_dask as dd  # noqa: E402

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BEAM = {"name": "one free-free beam", "beams": [{"name": "b", "start": "free", "end": "free",
        "segments": [{"length": 1.0, "EI": 1.0, "mass_per_length": 1.0}]}]}


def rust_rate(models, modes: int, repeat: int) -> dict:
    """Solves per second of examples/solve_rate.rs on `models` (built with cargo)."""
    with tempfile.NamedTemporaryFile("w", suffix=".jsonl", delete=False) as f:
        for m in models:
            f.write(json.dumps(m) + "\n")
        path = f.name
    try:
        out = subprocess.run(
            ["cargo", "run", "--release", "--quiet", "--example", "solve_rate", "--",
             path, "--modes", str(modes), "--repeat", str(repeat)],
            cwd=REPO, check=True, capture_output=True, text=True,
        ).stdout
    finally:
        os.unlink(path)
    return json.loads(out)


def python_rate(models, modes: int, repeat: int) -> dict:
    """Solves per second of `Model.from_dict(d).solve(modes=...)` plus reading `hz`."""
    t0 = time.perf_counter()
    for _ in range(repeat):
        for m in models:
            mstmm.Model.from_dict(m).solve(modes=modes).hz
    seconds = time.perf_counter() - t0
    n = len(models) * repeat
    return {"solves": n, "seconds": seconds, "per_second": n / seconds}


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--samples", type=int, default=400)
    p.add_argument("--batch", type=int, default=50)
    p.add_argument("--json", action="store_true")
    a = p.parse_args()
    base = dd.load_base()
    samples = dd.make_samples(base, a.samples, seed=3)
    models = [dd.sample_model(base, row) for row in samples]
    res = {}
    # The booster, 12 modes per solve (the dispersion script's solve).
    res["rust_booster"] = rust_rate(models, 12, 1)
    res["python_booster"] = python_rate(models, 12, 1)
    # The per-call overhead on a solve short enough for it to show.
    res["rust_beam"] = rust_rate([BEAM], 4, 2000)
    res["python_beam"] = python_rate([BEAM], 4, 2000)
    for workers in (1, 2):
        _, errors, seconds = dd.run_dask(base, samples, workers=workers, batch=a.batch)
        assert not any(errors), errors
        res[f"dask_{workers}"] = {"solves": a.samples, "seconds": seconds, "per_second": a.samples / seconds}
    over = lambda k: (res[f"python_{k}"]["seconds"] / res[f"python_{k}"]["solves"]
                      - res[f"rust_{k}"]["seconds"] / res[f"rust_{k}"]["solves"])
    res["overhead_per_call_s"] = {"booster": over("booster"), "beam": over("beam")}
    if a.json:
        print(json.dumps(res, indent=2))
        return 0
    print(f"{'what':<44}{'solves':>8}{'seconds':>10}{'solves/s':>11}{'ms/solve':>10}")
    labels = {
        "rust_booster": "Rust API, booster (12 modes), 1 thread",
        "python_booster": "Python, booster (12 modes), 1 thread",
        "dask_1": "Dask, booster, 1 worker x 1 thread",
        "dask_2": "Dask, booster, 2 workers x 1 thread",
        "rust_beam": "Rust API, one beam (4 modes), 1 thread",
        "python_beam": "Python, one beam (4 modes), 1 thread",
    }
    for k, label in labels.items():
        r = res[k]
        print(f"{label:<44}{r['solves']:>8}{r['seconds']:>10.3f}{r['per_second']:>11.1f}"
              f"{1e3 * r['seconds'] / r['solves']:>10.3f}")
    o = res["overhead_per_call_s"]
    print(f"Python overhead per call: booster {1e6 * o['booster']:.0f} us, one beam {1e6 * o['beam']:.0f} us")
    return 0


if __name__ == "__main__":
    sys.exit(main())
