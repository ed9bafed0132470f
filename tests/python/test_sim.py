"""simulate, trim, modes and margins against the verbs' outputs."""
import json

import numpy as np

from conftest import SCENARIO, read_csv, run_cli


def test_simulate_equals_hale_sim_bit_for_bit(hale_module, hale_exe, tmp_path):
    run_cli(hale_exe, "sim", "--scenario", SCENARIO, "--out", tmp_path / "cli")
    r = hale_module.simulate(SCENARIO, out=tmp_path / "py")
    names, rows = read_csv(tmp_path / "cli" / "timeseries.csv")
    cli = np.array(rows)
    assert r["status"] == "ok" and r["ok"] and r["reason"] == ""
    assert r["names"] == names
    assert r["history"].shape == cli.shape
    # Every sample of every channel is the same double.
    assert np.array_equal(r["history"], cli)
    for k, name in enumerate(names):
        assert np.array_equal(r["channels"][name], cli[:, k]), name
    assert np.array_equal(r["time_s"], cli[:, names.index("time_s")])
    # The files the module writes are those of the verb, byte for byte.
    assert (tmp_path / "py" / "timeseries.csv").read_bytes() == (tmp_path / "cli" / "timeseries.csv").read_bytes()
    summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    for key in ("status", "end_time_s", "events", "trim", "final", "solver", "min_altitude_after_release_m"):
        assert r["summary"][key] == summary[key], key
    assert [e["name"] for e in r["events"]] == [e["name"] for e in summary["events"]]
    assert [e["time_s"] for e in r["events"]] == [e["time_s"] for e in summary["events"]]
    units = dict(zip(r["names"], r["units"]))
    assert units["altitude_m"] == "m" and units["veas_mps"] == "m/s" and units["alpha_deg"] == "deg"
    assert units["throttle"] == ""


def test_overrides_are_the_paths_of_set(hale_module, hale_exe, tmp_path):
    run_cli(hale_exe, "sim", "--scenario", SCENARIO, "--out", tmp_path / "cli",
            "--set", "aircraft.uncertainty.cm_q_factor=0.85", "--set", "scenario.sensors.noise=false")
    overrides = {"aircraft.uncertainty.cm_q_factor": 0.85, "scenario.sensors.noise": False}
    scenario = hale_module.load_scenario(SCENARIO, overrides)
    assert scenario.end_s == 15.0 and not scenario.sensor_noise
    r = hale_module.simulate(scenario)
    _, rows = read_csv(tmp_path / "cli" / "timeseries.csv")
    assert np.array_equal(r["history"], np.array(rows))
    nominal = hale_module.simulate(SCENARIO)
    assert not np.array_equal(r["channels"]["altitude_m"], nominal["channels"]["altitude_m"])


def test_numerical_failure_is_a_status(hale_module, hale_exe, tmp_path):
    # Below the stall speed there is no trim: a result with a reason, not an exception.
    done = run_cli(hale_exe, "sim", "--scenario", SCENARIO, "--out", tmp_path / "cli",
                   "--set", "scenario.initial.veas_mps=4", check=False)
    assert done.returncode == 4
    r = hale_module.simulate(SCENARIO, overrides={"scenario.initial.veas_mps": 4})
    summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert not r["ok"]
    assert r["status"] == summary["status"] != "ok"
    assert r["reason"] == summary["reason"] != ""


def test_trim_equals_hale_trim(hale_module, hale_exe):
    cli = json.loads(run_cli(hale_exe, "trim", "--aircraft", "data/hale/aircraft.yaml", "--veas", 10,
                             "--altitude", 5, "--gamma-deg", 2, "--json").stdout)
    t = hale_module.trim("data/hale/aircraft.yaml", veas_mps=10, altitude_m=5, gamma_deg=2)
    assert t == cli and t["converged"]


def test_modes_equal_hale_modes(hale_module, hale_exe):
    cli = json.loads(run_cli(hale_exe, "modes", "--aircraft", "data/hale/aircraft.yaml", "--json").stdout)
    m = hale_module.modes("data/hale/aircraft.yaml")
    assert m["aircraft"] == cli["aircraft"] and m["modes"] == cli["modes"]
    assert np.array_equal(m["frequency_hz"], [x["frequency_hz"] for x in cli["modes"]])
    assert m["labels"] == [x["label"] for x in cli["modes"]]


def test_margins_equal_hale_margins(hale_module, hale_exe):
    cli = json.loads(run_cli(hale_exe, "margins", "--scenario", SCENARIO, "--json").stdout)
    m = hale_module.margins(SCENARIO)
    assert m == cli and m["ok"]
