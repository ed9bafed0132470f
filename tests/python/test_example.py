"""The example script of docs/python.md runs from the source tree and writes its figure: a PNG of
the CDF of |dh(T)| of a small campaign against the IQC bound, with no run above the bound."""
import os
import subprocess
import sys

from conftest import ROOT


def test_takeoff_cdf_example_writes_its_figure(tmp_path):
    out = tmp_path / "cdf"
    env = dict(os.environ)
    done = subprocess.run([sys.executable, "examples/python/takeoff_cdf.py", "--runs", "8", "--out", str(out)],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    png = out / "takeoff_cdf.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 10_000
    assert "campaign: 8 of 8 runs ok" in done.stdout, done.stdout
    assert "IQC bound at b = 0.51" in done.stdout, done.stdout
