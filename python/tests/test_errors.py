"""Every class of model error raises `mstmm.ModelError` (a `mstmm.MstmmError`) with the
command line's message, which names the offending item; solve failures raise
`mstmm.SolveError`, arguments out of range `ValueError`, unreadable files `OSError`."""

import copy
import json

import pytest

import mstmm
from conftest import BOOSTER, run_cli

with open(BOOSTER) as f:
    BASE = json.load(f)


def variant(edit):
    d = copy.deepcopy(BASE)
    edit(d)
    return d


def seg(d, beam, k):
    return d["beams"][beam]["segments"][k]


# (case, edit of the booster model, text the message must contain: the item's name)
CASES = [
    ("unknown field", lambda d: seg(d, 0, 1).update(stiffnes=1.0), "stiffnes"),
    ("bad segment field", lambda d: seg(d, 0, 1).update(EI=-4e9), "beam `core`, segment 2"),
    ("bad segment length", lambda d: seg(d, 1, 0).update(length=0.0), "beam `booster_a`, segment 1"),
    ("segment not an object", lambda d: d["beams"][2]["segments"].__setitem__(0, [8, 1.2e9, 2200]),
     "beams[2].segments[0]"),
    ("model not an object", None, "(top level)"),
    ("wrong type", lambda d: seg(d, 0, 0).update(length="ten"), "line"),
    ("no beams", lambda d: d.update(beams=[]), "no beams"),
    ("empty segments", lambda d: d["beams"][1].update(segments=[]), "beam `booster_a` has no segments"),
    ("spring to an unknown beam", lambda d: d["springs"][2]["b"].update(beam="booster_c"),
     "spring `core_x2_a`: unknown beam `booster_c`"),
    ("spring outside its beam", lambda d: d["springs"][1]["b"].update(x=30.0), "spring `core_x1_b`"),
    ("bad spring stiffness", lambda d: d["springs"][3].update(stiffness=-1.0), "spring `core_x2_b`"),
    ("spring to the same point", lambda d: d["springs"][0]["b"].update(beam="core"), "spring `core_x1_a`"),
    ("duplicate name", lambda d: d["springs"][1].update(name="core_x1_a"), "duplicate name `core_x1_a`"),
    ("thrust and axial force", lambda d: seg(d, 1, 1).update(axial_force=1.0),
     "beam `booster_a`: `thrust` and `axial_force` (segment 2)"),
    ("bad axial model", lambda d: d["beams"][2].update(axial_model="follower"), "beam `booster_b`"),
    ("bad name", lambda d: d["beams"][0].update(name=""), "beam name"),
]


def model_of(case):
    _, edit, _ = case
    return [1, 2] if edit is None else variant(edit)


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_model_error_names_the_item_as_the_cli_does(case, cli, tmp_path):
    d = model_of(case)
    path = tmp_path / "model.json"
    path.write_text(json.dumps(d))
    r = run_cli(cli, "solve", path, check=False)
    assert r.returncode == 2, r.stderr
    cli_message = r.stderr.strip().removeprefix("error: ")
    with pytest.raises(mstmm.ModelError) as file_error:
        mstmm.Model.from_json(path)
    assert str(file_error.value) == cli_message
    assert case[2] in str(file_error.value)
    with pytest.raises(mstmm.ModelError) as dict_error:
        mstmm.Model.from_dict(d)
    assert isinstance(dict_error.value, mstmm.MstmmError)
    assert case[2] in str(dict_error.value)
    if case[0] != "wrong type":  # a JSON error's line and column are those of the text
        assert cli_message == f"{path}: {dict_error.value}"


def test_not_json_data_is_a_model_error():
    with pytest.raises(mstmm.ModelError, match="not JSON data"):
        mstmm.Model.from_dict({"beams": [object()]})
    with pytest.raises(mstmm.ModelError, match="not JSON data"):
        mstmm.Model.from_dict({"beams": [{"name": "b", "segments": [{"length": float("nan")}]}]})


def test_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(OSError, match="nope.json"):
        mstmm.Model.from_json(tmp_path / "nope.json")


def test_too_few_roots_is_a_solve_error():
    model = mstmm.Model.from_json(BOOSTER)
    with pytest.raises(mstmm.SolveError, match=r"part 1: only \d+ natural frequencies found below") as e:
        model.solve(modes=12, omega_limit=60.0)
    assert isinstance(e.value, mstmm.MstmmError)
    assert str(BOOSTER) in str(e.value)


@pytest.mark.parametrize(
    "kwargs, text",
    [
        (dict(modes=0), "modes"),
        (dict(omega_max=-1.0), "omega_max"),
        (dict(modes=3, omega_max=10.0), "not both"),
        (dict(reference="core:99"), "reference"),
        (dict(reference="nowhere:1"), "reference"),
        (dict(numbering="other"), "numbering"),
    ],
)
def test_bad_arguments_are_value_errors(kwargs, text):
    with pytest.raises(ValueError, match=text):
        mstmm.Model.from_json(BOOSTER).solve(**kwargs)


def test_bad_points_are_value_errors():
    s = mstmm.Model.from_json(BOOSTER).solve(modes=3)
    with pytest.raises(ValueError, match="points"):
        s.mode_shapes(points=1)
    with pytest.raises(ValueError, match="index"):
        s.mode_shape(4)
