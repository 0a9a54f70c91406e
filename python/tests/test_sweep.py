"""The sweep API through Python gives the documents `mstmm sweep` writes."""

import json

import pytest

import mstmm
from conftest import REPO, run_cli

FIG8B = REPO / "examples" / "models" / "two_beam_fig8b.sweep.json"


def small_sweep():
    return {
        "name": "EI",
        "model": {"beams": [{"name": "b", "start": "pinned", "end": "pinned",
                             "segments": [{"length": 1.0, "EI": 1.0, "mass_per_length": 1.0}]}]},
        "parameters": [{"pointer": "/beams/0/segments/0/EI", "values": [1.0, 2.0, 4.0]}],
        "modes": 2,
    }


def test_sweep_dict_equals_the_cli(cli, tmp_path):
    sweep = small_sweep()
    path = tmp_path / "s.json"
    path.write_text(json.dumps(sweep))
    run_cli(cli, "sweep", path, "--out", tmp_path / "cli")
    expected = json.loads((tmp_path / "cli" / "sweep.json").read_text())
    assert mstmm.run_sweep(sweep) == expected
    got = mstmm.run_sweep(path, tmp_path / "py", threads=1)
    assert got == expected
    assert (tmp_path / "py" / "sweep.json").read_text() == (tmp_path / "cli" / "sweep.json").read_text()


def test_sweep_shards_and_merge(tmp_path):
    sweep = small_sweep()
    assert mstmm.run_sweep(sweep, tmp_path / "s0", shard=(0, 2)) is None
    assert mstmm.run_sweep(sweep, tmp_path / "s1", shard=(1, 2)) is None
    merged = mstmm.merge_sweep(tmp_path / "m", [tmp_path / "s0", tmp_path / "s1"])
    assert merged == mstmm.run_sweep(sweep)


def test_sweep_errors_name_the_parameter():
    sweep = small_sweep()
    sweep["parameters"][0]["pointer"] = "/beams/0/segments/3/EI"
    with pytest.raises(mstmm.SweepError, match="parameter 1") as e:
        mstmm.run_sweep(sweep)
    assert isinstance(e.value, mstmm.MstmmError)
    with pytest.raises(TypeError):
        mstmm.run_sweep(42)
