"""iqc on numpy arrays against `hale iqc` on the same data in a .mat file."""
import json

import numpy as np
import pytest
import scipy.io

from conftest import read_csv, run_cli

# A small LTV system: inputs [w; d], outputs [v; e], no feedthrough to e.
T = np.linspace(0.0, 2.0, 11)
A = np.stack([[[-1.0, 1.0 + 0.2 * t, 0.0], [-2.0, -0.5, 0.3], [0.0, 0.5 - 0.1 * t, -1.5]] for t in T])
B = np.stack([[[0.0, 1.0], [1.0, 0.5], [0.2, 0.1 * t]] for t in T])
C = np.stack([[[1.0, 0.0, 0.0], [0.0, 1.0, 0.5]] for _ in T])
D = np.zeros((len(T), 2, 2))
SYSTEM = {"t": T, "A": A, "B": B, "C": C, "D": D}
PROBLEM = {
    "channels": {"nw": 1, "nv": 1},
    "horizon_s": [0.0, 2.0],
    "metric": "l2_to_euclidean",
    "disturbance_norm": 1.5,
    "uncertainty": [{"class": "dynamic_lti", "bound": 0.3, "basis": "all_pass", "nu": 1, "rho": -1.0}],
    "optimizer": {"seed": 1, "threads": 1, "max_evaluations": 60},
    "worst_case": {"samples": 51},
}
# Wall times and the paths differ between the two runs; everything else is the same number.
VARYING = {"seconds", "seconds_per_riccati_solve", "problem", "worst_case_out", "worst_case"}


@pytest.fixture(scope="module")
def cli_result(hale_exe, tmp_path_factory):
    d = tmp_path_factory.mktemp("iqc")
    # The same data through another writer: SciPy's .mat (rows x cols x pages) and a YAML file.
    scipy.io.savemat(d / "system.mat", {"t": T[None, :], "A": A.transpose(1, 2, 0), "B": B.transpose(1, 2, 0),
                                        "C": C.transpose(1, 2, 0), "D": D.transpose(1, 2, 0)})
    (d / "problem.yaml").write_text(json.dumps({**PROBLEM, "system": "system.mat"}) + "\n")
    done = run_cli(hale_exe, "iqc", "--problem", d / "problem.yaml", "--json", "--worst-case-out", d / "wc.csv")
    return d, json.loads(done.stdout)


def same_record(py, cli):
    assert {k for k in py if k not in VARYING} == {k for k in cli if k not in VARYING}
    for key in py:
        if key not in VARYING:
            assert py[key] == cli[key], key


def test_numpy_system_equals_hale_iqc(hale_module, cli_result):
    d, cli = cli_result
    r = hale_module.iqc(problem=PROBLEM, system=SYSTEM)
    assert cli["feasible"] and r["feasible"]
    assert r["bound"] == cli["bound"] and r["gamma"] == cli["gamma"]
    assert r["bound"] == pytest.approx(1.5 * r["gamma"])
    same_record(r, cli)
    names, rows = read_csv(d / "wc.csv")
    wc = np.array(rows)
    assert r["worst_case"]["names"] == names[1:]
    assert np.array_equal(r["worst_case"]["time_s"], wc[:, 0])
    assert np.array_equal(r["worst_case"]["values"], wc[:, 1:])


def test_problem_file_and_bound(hale_module, hale_exe, cli_result):
    d, _ = cli_result
    cli = json.loads(run_cli(hale_exe, "iqc", "--problem", d / "problem.yaml", "--bound", 0.1, "--json").stdout)
    r = hale_module.iqc(problem=d / "problem.yaml", bound=0.1)
    same_record(r, cli)
    assert r["problem"] == str(d / "problem.yaml")
    # The same file with its system given as arrays instead.
    same_record(hale_module.iqc(problem=d / "problem.yaml", system=SYSTEM, bound=0.1), cli)


def test_nominal_equals_hale_iqc_nominal(hale_module, hale_exe, cli_result):
    d, robust = cli_result
    # SciPy writes a Python integer as int64: an extra count variable in the system file is read.
    scipy.io.savemat(d / "system_counts.mat", {"t": T[None, :], "A": A.transpose(1, 2, 0), "B": B.transpose(1, 2, 0),
                                               "C": C.transpose(1, 2, 0), "D": D.transpose(1, 2, 0), "nw": 1,
                                               "meta": {"by": "scipy"}})
    (d / "counts.yaml").write_text(json.dumps({**PROBLEM, "system": "system_counts.mat"}) + "\n")
    cli = json.loads(run_cli(hale_exe, "iqc", "--problem", d / "counts.yaml", "--nominal", "--json").stdout)
    r = hale_module.iqc(problem=d / "counts.yaml", nominal=True)
    same_record(r, cli)
    # Delta = 0: the nominal gain, below the robust bound of the same system.
    assert r["feasible"] and r["gamma"] == pytest.approx(robust["nominal_gamma"], rel=1e-4)
    assert r["gamma"] < robust["gamma"]
    with pytest.raises(hale_module.InputError, match="nominal"):
        hale_module.iqc(problem=d / "counts.yaml", nominal=True, bound=0.1)


def test_read_system(hale_module, cli_result):
    d, _ = cli_result
    s = hale_module.read_system(d / "system.mat")
    for key in ("A", "B", "C", "D"):
        assert np.array_equal(s[key], SYSTEM[key]), key
    assert np.array_equal(s["time_s"], T)
