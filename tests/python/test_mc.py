"""monte_carlo against `hale mc`, and Ctrl-C (KeyboardInterrupt) with resume."""
import json
import os
import signal
import threading
import time

import numpy as np
import pytest

from conftest import CAMPAIGN, run_cli

RUNS = 8


@pytest.fixture(scope="module")
def cli_campaign(hale_exe, tmp_path_factory):
    out = tmp_path_factory.mktemp("mc") / "cli"
    run_cli(hale_exe, "mc", "--campaign", CAMPAIGN, "--runs", RUNS, "--threads", 2, "--out", out, "--quiet")
    return out


def records_csv(path):
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:] if line]
    return header, rows


def check_records(r, out_dir):
    """The arrays of the module equal the verb's records.csv and records.jsonl."""
    header, rows = records_csv(out_dir / "records.csv")
    col = {name: k for k, name in enumerate(header)}
    rec = r["records"]
    assert list(rec["index"]) == [int(row[col["run_index"]]) for row in rows]
    assert rec["status"] == [row[col["status"]] for row in rows]
    for k, key in enumerate(rec["sample_names"]):
        assert np.array_equal(rec["samples"][:, k], [float(row[col[key]]) for row in rows]), key
    for name, values in rec["metrics"].items():
        assert np.array_equal(values, [float(row[col[name]]) for row in rows]), name
    channel = rec["channel"]
    assert np.array_equal(rec["deviation_end"], [float(row[col[f"dev_{channel}_end"]]) for row in rows])
    assert np.array_equal(rec["deviation_max_abs"], [float(row[col[f"dev_{channel}_max_abs"]]) for row in rows])
    lines = [json.loads(line) for line in (out_dir / "records.jsonl").read_text().splitlines()]
    assert len(lines) == rec["deviation"].shape[0]
    for i, line in enumerate(lines):
        assert np.array_equal(rec["deviation"][i], line["deviation"])
    assert rec["deviation"].shape[1] == len(rec["time_s"])


def test_campaign_equals_hale_mc(hale_module, cli_campaign, tmp_path):
    r = hale_module.monte_carlo(CAMPAIGN, out=tmp_path / "py", runs=RUNS, threads=2)
    assert r["state"] == "complete" and r["runs"] == RUNS and r["ran"] == RUNS and r["resumed"] == 0
    check_records(r, cli_campaign)
    for name in ("records.jsonl", "records.csv", "cdf.csv", "envelope.csv", "reference.json"):
        assert (tmp_path / "py" / name).read_bytes() == (cli_campaign / name).read_bytes(), name
    summary = json.loads((cli_campaign / "summary.json").read_text())
    assert r["summary"] == summary
    assert r["summary"]["ok"] == RUNS


def test_keyboard_interrupt_keeps_the_journal_and_resume_finishes(hale_module, cli_campaign, tmp_path):
    out = tmp_path / "interrupted"
    journal = out / "journal.jsonl"

    def interrupt_after_first_record():
        # The header line, then one line per finished run: Ctrl-C once a run is on disk.
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if journal.exists() and len(journal.read_text().splitlines()) >= 2:
                os.kill(os.getpid(), signal.SIGINT)
                return
            time.sleep(0.01)

    timer = threading.Thread(target=interrupt_after_first_record)
    timer.start()
    with pytest.raises(KeyboardInterrupt, match="resume"):
        hale_module.monte_carlo(CAMPAIGN, out=out, runs=RUNS, threads=1)
    timer.join()
    kept = len(journal.read_text().splitlines()) - 1
    assert 1 <= kept < RUNS
    assert not (out / "records.jsonl").exists()
    # Without resume the journal is never overwritten.
    with pytest.raises(hale_module.InputError):
        hale_module.monte_carlo(CAMPAIGN, out=out, runs=RUNS, threads=1)
    r = hale_module.monte_carlo(CAMPAIGN, out=out, runs=RUNS, threads=2, resume=True)
    assert r["state"] == "complete" and r["resumed"] == kept and r["ran"] == RUNS - kept
    check_records(r, cli_campaign)
    assert (out / "records.jsonl").read_bytes() == (cli_campaign / "records.jsonl").read_bytes()
