"""Shared fixtures: the repository, the release `mstmm` command line (the independent source
of every expected number: the Rust library's own output, not the binding layer's)."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
BOOSTER = REPO / "examples" / "models" / "triple_beam_booster.json"
sys.path.insert(0, str(REPO / "examples" / "python"))


def _target_dir() -> Path:
    meta = subprocess.run(
        ["cargo", "metadata", "--format-version", "1", "--no-deps"],
        cwd=REPO, check=True, capture_output=True, text=True,
    )
    return Path(json.loads(meta.stdout)["target_directory"])


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `mstmm` binary: $MSTMM_CLI, else built with `cargo build --release --bin mstmm` (the
    wheel's profile)."""
    if os.environ.get("MSTMM_CLI"):
        return Path(os.environ["MSTMM_CLI"])
    subprocess.run(["cargo", "build", "--release", "--quiet", "--bin", "mstmm"], cwd=REPO, check=True)
    return _target_dir() / "release" / "mstmm"


def run_cli(cli: Path, *args, check: bool = True) -> subprocess.CompletedProcess:
    r = subprocess.run([str(cli), *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"mstmm {' '.join(map(str, args))} failed ({r.returncode}): {r.stderr}")
    return r
