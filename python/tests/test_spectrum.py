"""The booster's spectrum, modal quantities and mode shapes through Python are the Rust
library's bit for bit: compared with `mstmm solve --json` and `mstmm modes --json` (serde_json
prints every f64 in its shortest round-trip form, and Python parses it back exactly)."""

import json
import math
import pickle
import struct

import numpy as np
import pytest

import mstmm
from conftest import BOOSTER, run_cli


def bits(x: float) -> bytes:
    return struct.pack("<d", x)


def assert_same(a, b, path="$"):
    """Equal structure and bit-identical floats (0.0 and -0.0 told apart)."""
    if isinstance(a, float) or isinstance(b, float):
        assert isinstance(a, (int, float)) and isinstance(b, (int, float)), path
        assert bits(float(a)) == bits(float(b)), f"{path}: {a!r} != {b!r}"
    elif isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), f"{path}: keys {a.keys()} != {b.keys()}"
        for k in a:
            assert_same(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), f"{path}: lengths"
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, f"{path}[{i}]")
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


def assert_array_bits(arr: np.ndarray, expected, dtype, name):
    exp = np.array(expected, dtype=dtype)
    assert arr.dtype == exp.dtype, name
    assert arr.tobytes() == exp.tobytes(), f"{name}: {arr} != {exp}"


@pytest.fixture(scope="module")
def cli_spectrum(cli):
    return json.loads(run_cli(cli, "solve", BOOSTER, "--modes", 12, "--json").stdout)


@pytest.fixture(scope="module")
def spectrum():
    return mstmm.Model.from_json(BOOSTER).solve(modes=12)


def test_booster_spectrum_arrays_equal_the_cli_bit_for_bit(spectrum, cli_spectrum):
    modes = cli_spectrum["modes"]
    assert len(spectrum) == len(modes) == 12
    for name, key in [("omega", "omega"), ("hz", "hz"), ("omega_error", "omega_error"),
                      ("omega_sq_re", "omega_sq_re"), ("omega_sq_im", "omega_sq_im")]:
        assert_array_bits(getattr(spectrum, name), [m[key] for m in modes], np.float64, name)
    for name in ["multiplicity", "part", "index"]:
        assert_array_bits(getattr(spectrum, name), [m[name] for m in modes], np.int64, name)
    assert_array_bits(spectrum.rigid_body, [m["rigid_body"] for m in modes], np.bool_, "rigid_body")
    assert list(spectrum.stability) == [m["stability"] for m in modes]
    assert list(spectrum.stable) == [m["stability"] == "stable" for m in modes]
    assert_same(spectrum.checks, cli_spectrum["checks"])
    assert spectrum.complete and all(c["complete"] for c in cli_spectrum["checks"])


def test_booster_modal_quantities_equal_the_cli_bit_for_bit(spectrum, cli_spectrum):
    modes = cli_spectrum["modes"]
    columns = {
        "generalized_mass": lambda m: m["generalized_mass"],
        "generalized_stiffness": lambda m: m["generalized_stiffness"],
        "participation_translation": lambda m: m["participation"]["translation"],
        "participation_rotation": lambda m: m["participation"]["rotation"],
        "effective_mass_translation": lambda m: m["effective_mass"]["translation"],
        "effective_mass_rotation": lambda m: m["effective_mass"]["rotation"],
        "cumulative_translation": lambda m: m["cumulative"]["translation"],
        "cumulative_rotation": lambda m: m["cumulative"]["rotation"],
    }
    for name, get in columns.items():
        assert_array_bits(getattr(spectrum, name), [get(m["modal"]) for m in modes], np.float64, name)
    assert_same(spectrum.modal_reference, cli_spectrum["modal_reference"])
    for p, m in zip(spectrum.modal, modes):
        stations = p.pop("stations")
        assert_same(p, m["modal"])
        assert_same(stations, m["stations"])


def test_spectrum_to_dict_is_the_solve_json_document(spectrum, cli_spectrum):
    assert_same(spectrum.to_dict(), cli_spectrum)


def test_omega_max_and_seed_numbering_equal_the_cli(cli):
    model = mstmm.Model.from_json(BOOSTER)
    for args, kwargs in [(["--omega-max", 100], dict(omega_max=100.0)),
                         (["--modes", 6, "--numbering", "seed"], dict(modes=6, numbering="seed"))]:
        expected = json.loads(run_cli(cli, "solve", BOOSTER, *args, "--json").stdout)
        assert_same(model.solve(**kwargs).to_dict(), expected)


def test_mode_shapes_equal_the_cli_bit_for_bit(cli, tmp_path, spectrum):
    run_cli(cli, "modes", BOOSTER, "--modes", 12, "--points", 41, "--json", "--out", tmp_path)
    doc = json.loads((tmp_path / "modes.json").read_text())
    shapes = spectrum.mode_shapes(points=41)
    assert len(shapes) == len(doc["modes"]) == 12
    for got, rec in zip(shapes, doc["modes"]):
        exp = rec["shape"]
        assert got["index"] == rec["mode"]["index"]
        for key in ["omega", "residual", "modal_mass"]:
            assert bits(got[key]) == bits(exp[key]), key
        assert list(got["beams"]) == [b["beam"] for b in exp["beams"]]
        for b in exp["beams"]:
            arrays = got["beams"][b["beam"]]
            for ours, theirs in [("x", "x"), ("Y", "y"), ("Theta", "theta"), ("M", "m"), ("Q", "q")]:
                assert_array_bits(arrays[ours], b[theirs], np.float64, f"{b['beam']}.{ours}")
    one = spectrum.mode_shape(3, points=41)
    assert one["beams"]["core"]["Y"].tobytes() == shapes[2]["beams"]["core"]["Y"].tobytes()


def test_model_round_trips_through_dict_and_pickle(spectrum):
    model = mstmm.Model.from_json(BOOSTER)
    again = mstmm.Model.from_dict(model.to_dict())
    assert again.solve(modes=12).omega.tobytes() == spectrum.omega.tobytes()
    unpickled = pickle.loads(pickle.dumps(model))
    assert unpickled.solve(modes=12).omega.tobytes() == spectrum.omega.tobytes()
    assert model.beams == ["core", "booster_a", "booster_b"]
    assert model.springs == ["core_x1_a", "core_x1_b", "core_x2_a", "core_x2_b"]
    assert model.name.startswith("core stage")


def test_unstable_modes_have_no_shape_and_nan_modal_quantities(cli, tmp_path):
    # The booster under the `dead` axial model diverges in rotation (README): mode 1 at ω² < 0.
    with open(BOOSTER) as f:
        d = json.load(f)
    d["axial_model"] = "dead"
    path = tmp_path / "dead.json"
    path.write_text(json.dumps(d))
    expected = json.loads(run_cli(cli, "solve", path, "--modes", 4, "--json").stdout)
    s = mstmm.Model.from_dict(d).solve(modes=4)
    assert list(s.stability) == [m["stability"] for m in expected["modes"]]
    assert s.stability[0] == "divergence"
    assert s.mode_shapes(points=11)[0] is None
    assert math.isnan(s.generalized_mass[0])
    assert s.modal[0] is None
    assert_same(s.omega_sq_re.tolist(), [m["omega_sq_re"] for m in expected["modes"]])


def test_help_and_stubs_are_there():
    import importlib.resources
    import pydoc

    text = pydoc.render_doc(mstmm)
    for word in ["Model", "Spectrum", "run_sweep", "ModelError", "GIL"]:
        assert word in text, word
    assert "Natural frequencies" in mstmm.Model.solve.__doc__
    files = {p.name for p in importlib.resources.files("mstmm").iterdir()}
    assert {"__init__.pyi", "py.typed"} <= files


def test_damped_booster_through_python_is_the_solve_json_document(cli):
    """A damped model (loss factors and dashpots): `omega` is |ω|, `damping_ratio` and
    `decay_rate` give the rest; no modal quantities (complex shapes); the same document as
    `mstmm solve --json`."""
    damped = BOOSTER.parent / "triple_beam_booster_damped.json"
    spectrum = mstmm.Model.from_json(damped).solve(modes=6)
    expected = json.loads(run_cli(cli, "solve", damped, "--modes", 6, "--json").stdout)
    assert_same(spectrum.to_dict(), expected)
    modes = expected["modes"]
    for name in ["omega", "damping_ratio", "decay_rate"]:
        assert_array_bits(getattr(spectrum, name), [m[name] for m in modes], np.float64, name)
    rigid = spectrum.rigid_body
    assert np.all(spectrum.damping_ratio[~rigid] > 0.0)
    assert np.all(spectrum.damping_ratio[rigid] == 0.0)
    assert all(m["modal"] is None for m in modes)
    assert all(s is None for s in spectrum.mode_shapes(points=11))
