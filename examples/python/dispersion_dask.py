"""Monte Carlo dispersion of the booster's natural frequencies on Dask distributed.

N samples (default 10,000) of the core stage with two strap-on boosters
(examples/models/triple_beam_booster.json): every connecting spring's stiffness is scaled by
its own log-normal factor (median 1, sigma of the log 0.2) and every booster's mass per length
by its own normal factor (mean 1, coefficient of variation 0.05). Each sample's lowest ten
flexible frequencies (Hz) are computed by mstmm on a Dask LocalCluster (one thread per worker
process; samples batched per task so that scheduling does not dominate) and gathered into one
CSV; the first flexible frequency's histogram is written as a hand-made SVG. The same code runs
on a cluster by giving `--scheduler ADDRESS` instead of a local cluster.

    python examples/python/dispersion_dask.py --samples 1000 --workers 2 --out target/dispersion

A sample whose solve fails is kept, with empty frequencies and the error in the CSV's `error`
column, and counted in the report: a failure is never dropped silently.
"""

from __future__ import annotations

import argparse
import copy
import csv
import logging
import math
import os
import sys
import time
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

import mstmm

HERE = os.path.dirname(os.path.abspath(__file__))
MODEL = os.path.join(HERE, "..", "models", "triple_beam_booster.json")
BOOSTERS = ("booster_a", "booster_b")
N_FREQ = 10
STIFFNESS_SIGMA = 0.2
MASS_CV = 0.05


def load_base(path: str = MODEL) -> dict:
    """The nominal model as plain data."""
    return mstmm.Model.from_json(path).to_dict()


def make_samples(base: dict, n: int, seed: int = 1) -> np.ndarray:
    """`n` rows of factors: one log-normal stiffness factor per spring, then one normal mass
    factor per booster (columns in `factor_names` order)."""
    rng = np.random.default_rng(seed)
    k = rng.lognormal(mean=0.0, sigma=STIFFNESS_SIGMA, size=(n, len(base["springs"])))
    m = rng.normal(1.0, MASS_CV, size=(n, len(BOOSTERS)))
    return np.hstack([k, m])


def factor_names(base: dict) -> List[str]:
    """Column names of the factors of `make_samples`."""
    return [f"k_{s['name']}" for s in base["springs"]] + [f"m_{b}" for b in BOOSTERS]


def sample_model(base: dict, factors: Sequence[float]) -> dict:
    """The model of one sample: the base with its springs' stiffnesses and the boosters'
    masses per length scaled."""
    d = copy.deepcopy(base)
    ns = len(d["springs"])
    for spring, f in zip(d["springs"], factors[:ns]):
        spring["stiffness"] = spring["stiffness"] * float(f)
    scale = dict(zip(BOOSTERS, factors[ns:]))
    for beam in d["beams"]:
        if beam["name"] in scale:
            for seg in beam["segments"]:
                seg["mass_per_length"] = seg["mass_per_length"] * float(scale[beam["name"]])
    return d


def flexible_frequencies(model_dict: dict, n: int = N_FREQ) -> np.ndarray:
    """The lowest `n` flexible (not rigid-body) natural frequencies of a model, Hz."""
    model = mstmm.Model.from_dict(model_dict)
    asked = n + 2
    while True:
        spectrum = model.solve(modes=asked)
        flexible = spectrum.hz[~spectrum.rigid_body]
        if len(flexible) >= n:
            return flexible[:n]
        asked += n - len(flexible)


def solve_batch(base: dict, rows: np.ndarray) -> Tuple[np.ndarray, List[str]]:
    """The flexible frequencies of a batch of samples (one Dask task): an array
    `len(rows) x N_FREQ` (NaN for a failed sample) and the error message of each sample
    (`""` when it solved)."""
    out = np.full((len(rows), N_FREQ), np.nan)
    errors = []
    for i, row in enumerate(rows):
        try:
            out[i] = flexible_frequencies(sample_model(base, row))
            errors.append("")
        except mstmm.MstmmError as e:
            errors.append(f"{type(e).__name__}: {e}")
    return out, errors


def run_dask(
    base: dict,
    samples: np.ndarray,
    workers: int = 2,
    batch: int = 100,
    scheduler: Optional[str] = None,
) -> Tuple[np.ndarray, List[str], float]:
    """Solves every sample on Dask: returns the frequencies, the errors and the wall time of
    the solves (cluster start-up excluded)."""
    from dask.distributed import Client, LocalCluster

    if scheduler:
        cluster = None
        client = Client(scheduler)
    else:
        cluster = LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=logging.ERROR,
        )
        client = Client(cluster)
    try:
        # This file's functions travel by value, so that the workers need not import it (as
        # they need not when it runs as a script).
        if __name__ != "__main__":
            import cloudpickle

            cloudpickle.register_pickle_by_value(sys.modules[__name__])
        base_f = client.scatter(base, broadcast=True)
        chunks = [samples[i : i + batch] for i in range(0, len(samples), batch)]
        t0 = time.perf_counter()
        futures = client.map(solve_batch, [base_f] * len(chunks), chunks, pure=False)
        results = client.gather(futures)
        elapsed = time.perf_counter() - t0
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    freqs = np.vstack([r[0] for r in results]) if results else np.empty((0, N_FREQ))
    errors = [e for r in results for e in r[1]]
    return freqs, errors, elapsed


def write_csv(path: str, base: dict, samples: np.ndarray, freqs: np.ndarray, errors: List[str]) -> None:
    """One row per sample: its factors, its ten flexible frequencies (Hz, full precision) and
    the error of a failed sample."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["sample"] + factor_names(base) + [f"f{i + 1}_hz" for i in range(N_FREQ)] + ["error"])
        for i, (row, fr, err) in enumerate(zip(samples, freqs, errors)):
            w.writerow(
                [i]
                + [repr(float(v)) for v in row]
                + ["" if math.isnan(v) else repr(float(v)) for v in fr]
                + [err]
            )


def histogram_svg(values: np.ndarray, title: str, x_label: str, bins: int = 40) -> str:
    """A histogram as a self-contained SVG (no plotting library)."""
    values = values[np.isfinite(values)]
    width, height, left, right, top, bottom = 720, 420, 70, 20, 50, 60
    pw, ph = width - left - right, height - top - bottom
    esc = lambda s: s.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">',
        f'<rect width="{width}" height="{height}" fill="white"/>',
        f'<text x="{width / 2}" y="24" text-anchor="middle" font-size="15">{esc(title)}</text>',
    ]
    if len(values) == 0:
        parts.append(f'<text x="{width / 2}" y="{height / 2}" text-anchor="middle">no data</text></svg>')
        return "\n".join(parts)
    lo, hi = float(values.min()), float(values.max())
    if hi <= lo:
        lo, hi = lo - 0.5, hi + 0.5
    counts, edges = np.histogram(values, bins=bins, range=(lo, hi))
    cmax = max(int(counts.max()), 1)
    sx = lambda v: left + (v - lo) / (hi - lo) * pw
    sy = lambda c: top + ph - c / cmax * ph
    for c, a, b in zip(counts, edges[:-1], edges[1:]):
        x0, x1 = sx(a), sx(b)
        parts.append(
            f'<rect x="{x0:.2f}" y="{sy(c):.2f}" width="{max(x1 - x0 - 1, 0.5):.2f}" '
            f'height="{top + ph - sy(c):.2f}" fill="#2e86c1"/>'
        )
    # Axes, ticks and labels.
    parts.append(f'<line x1="{left}" y1="{top + ph}" x2="{left + pw}" y2="{top + ph}" stroke="black"/>')
    parts.append(f'<line x1="{left}" y1="{top}" x2="{left}" y2="{top + ph}" stroke="black"/>')
    for i in range(6):
        v = lo + (hi - lo) * i / 5
        x = sx(v)
        parts.append(f'<line x1="{x:.2f}" y1="{top + ph}" x2="{x:.2f}" y2="{top + ph + 5}" stroke="black"/>')
        parts.append(f'<text x="{x:.2f}" y="{top + ph + 18}" text-anchor="middle">{v:.4g}</text>')
        c = cmax * i / 5
        y = sy(c)
        parts.append(f'<line x1="{left - 5}" y1="{y:.2f}" x2="{left}" y2="{y:.2f}" stroke="black"/>')
        parts.append(f'<text x="{left - 8}" y="{y + 4:.2f}" text-anchor="end">{c:.0f}</text>')
    parts.append(f'<text x="{left + pw / 2}" y="{height - 15}" text-anchor="middle">{esc(x_label)}</text>')
    parts.append(
        f'<text x="18" y="{top + ph / 2}" text-anchor="middle" transform="rotate(-90 18 {top + ph / 2})">samples</text>'
    )
    mean, std = float(values.mean()), float(values.std())
    parts.append(
        f'<text x="{left + pw - 5}" y="{top + 15}" text-anchor="end">n = {len(values)}, mean = {mean:.5g}, '
        f"std = {std:.3g}</text>"
    )
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


def main(argv: Optional[Sequence[str]] = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--samples", type=int, default=10_000, help="number of samples (default 10000)")
    p.add_argument("--workers", type=int, default=2, help="Dask worker processes (default 2)")
    p.add_argument("--batch", type=int, default=100, help="samples per Dask task (default 100)")
    p.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    p.add_argument("--out", default="target/dispersion", help="output folder (default target/dispersion)")
    p.add_argument("--scheduler", default=None, help="address of a running Dask scheduler instead of a LocalCluster")
    a = p.parse_args(argv)
    if a.samples < 1 or a.workers < 1 or a.batch < 1:
        p.error("--samples, --workers and --batch must be at least 1")
    base = load_base()
    samples = make_samples(base, a.samples, a.seed)
    freqs, errors, elapsed = run_dask(base, samples, a.workers, a.batch, a.scheduler)
    os.makedirs(a.out, exist_ok=True)
    csv_path = os.path.join(a.out, "dispersion.csv")
    svg_path = os.path.join(a.out, "first_flexible_hz.svg")
    write_csv(csv_path, base, samples, freqs, errors)
    title = f"First flexible frequency, {a.samples} samples (spring stiffness log-normal, booster mass normal)"
    with open(svg_path, "w") as f:
        f.write(histogram_svg(freqs[:, 0], title, "f1 (flexible) [Hz]"))
    failed = sum(1 for e in errors if e)
    f1 = freqs[:, 0][np.isfinite(freqs[:, 0])]
    where = a.scheduler or f"LocalCluster, {a.workers} worker(s) x 1 thread"
    print(f"{a.samples} samples in {elapsed:.2f} s on {where}: {a.samples / elapsed:.1f} samples/s")
    if len(f1):
        print(f"first flexible frequency: mean {f1.mean():.6f} Hz, std {f1.std():.6f} Hz, "
              f"range [{f1.min():.6f}, {f1.max():.6f}] Hz")
    print(f"failed samples: {failed}")
    for i, e in enumerate(errors):
        if e:
            print(f"  sample {i}: {e}", file=sys.stderr)
    print(f"wrote {csv_path}")
    print(f"wrote {svg_path}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
