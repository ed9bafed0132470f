"""Bad input raises hale.InputError (a ValueError) with the message of the verb, naming the key."""
import pytest

from conftest import CAMPAIGN, SCENARIO, run_cli


def cli_error(exe, *args):
    done = run_cli(exe, *args, check=False)
    assert done.returncode == 2, done.stderr
    # "hale <verb>: error: <message>"
    return done.stderr.strip().split(": error: ", 1)[1]


def test_unknown_override_key(hale_module, hale_exe, tmp_path):
    key = "aircraft.uncertainty.cm_q_factr"
    message = cli_error(hale_exe, "sim", "--scenario", SCENARIO, "--out", tmp_path / "cli", "--set", f"{key}=0.9")
    with pytest.raises(hale_module.InputError) as e:
        hale_module.simulate(SCENARIO, overrides={key: 0.9})
    assert isinstance(e.value, ValueError)
    assert str(e.value) == message
    assert "cm_q_factr" in str(e.value) and "cm_q_factr" in e.value.key


def test_bad_value(hale_module, hale_exe, tmp_path):
    message = cli_error(hale_exe, "sim", "--scenario", SCENARIO, "--out", tmp_path / "cli",
                        "--set", "scenario.timeline.end_s=soon")
    with pytest.raises(hale_module.InputError, match="end_s") as e:
        hale_module.load_scenario(SCENARIO, {"scenario.timeline.end_s": "soon"})
    assert str(e.value) == message and "soon" in message


def test_trim_out_of_envelope(hale_module, hale_exe):
    message = cli_error(hale_exe, "trim", "--aircraft", "data/hale/aircraft.yaml", "--veas", 500)
    with pytest.raises(hale_module.InputError) as e:
        hale_module.trim("data/hale/aircraft.yaml", veas_mps=500)
    assert str(e.value) == message and "--veas" in message


def test_campaign_runs(hale_module, hale_exe, tmp_path):
    message = cli_error(hale_exe, "mc", "--campaign", CAMPAIGN, "--runs", 0, "--out", tmp_path / "cli")
    with pytest.raises(hale_module.InputError) as e:
        hale_module.monte_carlo(CAMPAIGN, out=tmp_path / "py", runs=0)
    assert str(e.value) == message and "--runs" in message


def test_study_setting(hale_module, hale_exe, tmp_path):
    message = cli_error(hale_exe, "study", "--out", tmp_path / "cli", "--set", "monte_carlo.runs=-3")
    with pytest.raises(hale_module.InputError) as e:
        hale_module.study(out=tmp_path / "py", overrides={"monte_carlo.runs": -3})
    assert str(e.value) == message and "runs" in message


def test_system_arrays(hale_module):
    import numpy as np

    system = {"t": [0.0, 1.0], "A": np.zeros((2, 2, 2)), "B": np.zeros((2, 3, 2)), "C": np.zeros((2, 2, 2)),
              "D": np.zeros((2, 2, 2))}
    with pytest.raises(hale_module.InputError, match="B"):
        hale_module.iqc(problem={"channels": {"nw": 1, "nv": 1}, "horizon_s": [0, 1]}, system=system)
