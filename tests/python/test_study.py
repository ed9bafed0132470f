"""Ctrl-C during the study, from Python (KeyboardInterrupt) and in `hale study` (exit 130): it
ends between steps, keeps the steps finished before it and discards the step it came in."""
import json
import os
import signal
import subprocess
import threading
import time

import pytest

from conftest import ROOT

STUDY = "data/studies/takeoff.yaml"


def wait_for_step_two(out, send):
    """Calls send() once the study has begun its second step (linearisation, about 10 s)."""
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if (out / "2-linearize").is_dir():
            send()
            return
        time.sleep(0.01)


def check_interrupted(out):
    marker = json.loads((out / "study.json").read_text())
    assert marker["state"] == "interrupted"
    assert marker["stopped"] == "interrupted in 2-linearize"
    assert (out / "1-nominal" / "step.json").exists()
    assert not (out / "2-linearize" / "step.json").exists(), "the interrupted step was kept"
    assert not (out / "report.md").exists()


def test_keyboard_interrupt_ends_the_study_between_steps(hale_module, tmp_path):
    out = tmp_path / "py"
    timer = threading.Thread(target=wait_for_step_two, args=(out, lambda: os.kill(os.getpid(), signal.SIGINT)))
    timer.start()
    with pytest.raises(KeyboardInterrupt, match="resume=True"):
        hale_module.study(STUDY, out=out, threads=2)
    timer.join()
    check_interrupted(out)


def test_ctrl_c_ends_hale_study_with_exit_130(hale_exe, tmp_path):
    out = tmp_path / "cli"
    proc = subprocess.Popen([hale_exe, "study", "--config", STUDY, "--out", str(out), "--no-figures",
                             "--quiet", "--threads", "2"], cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    wait_for_step_two(out, lambda: proc.send_signal(signal.SIGINT))
    output, _ = proc.communicate(timeout=300)
    assert proc.returncode == 130, output
    assert "continue with --resume" in output
    check_interrupted(out)
