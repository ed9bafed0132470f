"""Shared fixtures: the module, the `hale` executable (the second method of every test) and the
source tree. ctest sets PYTHONPATH to the module's folder and HALE_EXE to the executable."""
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIO = "data/scenarios/takeoff.yaml"
CAMPAIGN = "data/campaigns/takeoff.yaml"


@pytest.fixture(scope="session")
def hale_module():
    import hale

    return hale


@pytest.fixture(scope="session")
def hale_exe():
    exe = os.environ.get("HALE_EXE", str(ROOT / "build" / "bin" / "hale"))
    if not os.path.exists(exe):
        pytest.fail(f"the hale executable {exe} is missing (set HALE_EXE)")
    return exe


@pytest.fixture(scope="session", autouse=True)
def source_dir():
    # The data paths are relative to the source tree, as for the CLI tests.
    os.chdir(ROOT)
    return ROOT


def run_cli(exe, *args, check=True):
    """Runs `hale ARGS`; returns the CompletedProcess (text)."""
    done = subprocess.run([exe, *map(str, args)], cwd=ROOT, capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError(f"hale {' '.join(map(str, args))} exited {done.returncode}: {done.stderr}")
    return done


def read_csv(path):
    """A numeric CSV with a header row as (names, rows of floats): Python's float() reads the
    17-digit text back to the very double that was written."""
    lines = pathlib.Path(path).read_text().splitlines()
    names = lines[0].split(",")
    rows = [[float(v) for v in line.split(",")] for line in lines[1:] if line]
    return names, rows
