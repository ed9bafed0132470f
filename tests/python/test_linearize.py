"""linearize against `hale linearize`'s export (analysis.mat, plant.mat, problem.yaml, summary.json)."""
import json

import numpy as np
import pytest
import scipy.io

from conftest import SCENARIO, run_cli

ARGS = {"order": 12, "grid_s": 0.1}


def names(mat, key):
    return [str(x[0]) for x in mat[key].ravel()]


@pytest.fixture(scope="module")
def exports(hale_module, hale_exe, tmp_path_factory):
    d = tmp_path_factory.mktemp("linearize")
    run_cli(hale_exe, "linearize", "--scenario", SCENARIO, "--out", d / "cli", "--order", ARGS["order"],
            "--grid-s", ARGS["grid_s"])
    return d, hale_module.linearize(SCENARIO, out=d / "py", **ARGS)


def test_analysis_model_equals_hale_linearize(exports):
    d, r = exports
    assert r["ok"], r["reason"]
    mat = scipy.io.loadmat(d / "cli" / "analysis.mat")
    a = r["analysis"]
    assert np.array_equal(a["time_s"], mat["t"].ravel())
    for key in ("A", "B", "C", "D"):
        assert np.array_equal(a[key], mat[key].transpose(2, 0, 1)), key
    assert a["A"].shape[0] == len(a["time_s"]) > 1
    for key in ("state_names", "input_names", "output_names"):
        assert a[key] == names(mat, key), key


def test_plant_equals_hale_linearize(exports):
    d, r = exports
    mat = scipy.io.loadmat(d / "cli" / "plant.mat")
    p = r["plant"]
    assert np.array_equal(p["time_s"], mat["t"].ravel())
    for key in ("A", "B", "C", "D"):
        assert np.array_equal(p[key], mat[key].transpose(2, 0, 1)), key
    for key in ("state_names", "input_names", "output_names"):
        assert p[key] == names(mat, key), key


def test_summary_and_problem_file(exports):
    d, r = exports
    cli = json.loads((d / "cli" / "summary.json").read_text())
    timing = {"timing_s"}  # wall times
    assert {k: v for k, v in r["summary"].items() if k not in timing} == {
        k: v for k, v in cli.items() if k not in timing}
    assert (d / "py" / "problem.yaml").read_text() == (d / "cli" / "problem.yaml").read_text()
    assert r["problem_file"] == str(d / "py" / "problem.yaml")
    assert r["nominal_bound_m"] == pytest.approx(r["nominal_gain"] * r["wind"]["l2_norm"])


def test_balanced_reduction_equals_hale_linearize(hale_module, hale_exe, tmp_path):
    run_cli(hale_exe, "linearize", "--scenario", SCENARIO, "--out", tmp_path / "cli", "--order", ARGS["order"],
            "--grid-s", ARGS["grid_s"], "--reduction", "balanced")
    r = hale_module.linearize(SCENARIO, out=tmp_path / "py", reduction="balanced", **ARGS)
    assert r["ok"], r["reason"]
    assert r["summary"]["reduction"]["method"] == "balanced"
    assert (tmp_path / "py" / "problem.yaml").read_text() == (tmp_path / "cli" / "problem.yaml").read_text()
    mat = scipy.io.loadmat(tmp_path / "cli" / "analysis.mat")
    assert np.array_equal(r["analysis"]["A"], mat["A"].transpose(2, 0, 1))


def test_unknown_reduction_is_bad_input(hale_module):
    with pytest.raises(hale_module.InputError, match="reduction"):
        hale_module.linearize(SCENARIO, order=12, reduction="modal")
