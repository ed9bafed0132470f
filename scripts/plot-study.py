#!/usr/bin/env python3
"""Figures of a takeoff study (hale study --out DIR): Fig. 7, 8, 9a and 9b of the reference paper
as PNG and SVG in DIR/figures, from the files the study's steps wrote. Usage: plot-study.py DIR"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    head, body = rows[0], rows[1:]
    return {h: [float(r[i]) if r[i] not in ("", "nan") else float("nan") for r in body] for i, h in enumerate(head)}


def save(fig, out, name):
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"{name}.{ext}"), dpi=130, bbox_inches="tight")
    plt.close(fig)


def main(study):
    out = os.path.join(study, "figures")
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(study, "study.json")) as f:
        steps = json.load(f)["steps"]
    bounds = steps["3-bounds"]
    design = bounds["design"]

    # Fig. 7: worst-case bound against b.
    sweep = [r for r in bounds["sweep"] if r["feasible"]]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogy([r["b"] for r in sweep], [r["bound_m"] for r in sweep], "o-", color="C0", label="IQC bound")
    ax.axvline(design["b"], color="red", label=f"design margin b = {design['b']:g}")
    if design["feasible"]:
        ax.plot([design["b"]], [design["bound_m"]], "s", color="red")
    lower = steps.get("7-lower-bounds", {}).get("rows", [])
    if lower:
        ax.semilogy([r["b"] for r in lower], [r["linear_lower_m"] for r in lower], "v", color="C2",
                    label="linear lower bound (analysis model)")
        nl = [r for r in lower if r.get("nonlinear_lower_m") is not None]
        ax.semilogy([r["b"] for r in nl], [r["nonlinear_lower_m"] for r in nl], "^", color="C1",
                    label="nonlinear lower bound (trajectory found)")
    ax.axhline(bounds["clearance_m"], color="k", ls="--", label="clearance at the end")
    if bounds.get("first_infeasible_b") is not None:
        ax.axvline(bounds["first_infeasible_b"], color="gray", ls=":", label="first infeasible b")
    ax.set_xlabel("uncertainty bound b")
    ax.set_ylabel("worst-case |dh(T)| [m] (log scale)")
    ax.set_title("Fig. 7: worst-case altitude deviation against b")
    ax.grid(True)
    ax.legend()
    save(fig, out, "fig7_bound_vs_b")

    # Fig. 8: nominal takeoff and the worst-case wind replayed.
    nominal = read_csv(os.path.join(study, "1-nominal", "timeseries.csv"))
    wc = steps["5-worst-case"]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6, 6), sharex=True)
    a1.plot(nominal["time_s"], nominal["altitude_m"], color="k", label="nominal")
    if "down" in wc:
        tag = "plus" if wc["down"]["sign"] > 0 else "minus"
        replay = read_csv(os.path.join(study, "5-worst-case", f"replay_{tag}", "timeseries.csv"))
        wind = read_csv(os.path.join(study, "5-worst-case", f"wind_{tag}.csv"))
        a1.plot(replay["time_s"], replay["altitude_m"], color="red", label="worst-case wind")
        col = [k for k in wind if k != "time_s"][0]
        a2.plot(wind["time_s"], wind[col], color="red")
        a2.set_ylabel(f"{col}")
    a1.set_ylabel("altitude [m]")
    a1.set_title(f"Fig. 8: worst-case wind (b = {wc['b']:g}) in the nonlinear simulation")
    a1.grid(True)
    a1.legend()
    a2.set_xlabel("time [s]")
    a2.grid(True)
    save(fig, out, "fig8_worst_case_replay")

    # Fig. 9a: CDF of dh(t_end) against the bound.
    mc = os.path.join(study, "6-montecarlo")
    cdf = read_csv(os.path.join(mc, "cdf.csv"))
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.step(cdf["dev_altitude_m_end"], cdf["cdf"], where="post", color="C0", label="Monte-Carlo")
    ax.fill_between(cdf["dev_altitude_m_end"], cdf["cdf_lower"], cdf["cdf_upper"], step="post", alpha=0.25,
                    color="C0", label="DKW 95 % band")
    b = design["bound_m"]
    lo, hi = ax.get_xlim()
    ax.axvspan(b, max(hi, 1.1 * b), color="red", alpha=0.2, label=f"beyond the bound {b:.3g} m")
    ax.axvspan(min(lo, -1.1 * b), -b, color="red", alpha=0.2)
    ax.set_xlabel("dh(t_end) [m]")
    ax.set_ylabel("CDF")
    ax.set_title("Fig. 9a: Monte-Carlo altitude deviation at the end")
    ax.grid(True)
    ax.legend()
    save(fig, out, "fig9a_cdf")

    # Fig. 9b: every run's dh(t) against the envelope of the bounds over horizons.
    hz = steps["4-horizons"]
    fig, ax = plt.subplots(figsize=(6, 4))
    with open(os.path.join(mc, "reference.json")) as f:
        t = json.load(f)["time_s"]
    with open(os.path.join(mc, "records.jsonl")) as f:
        for line in f:
            r = json.loads(line)
            if r.get("status") == "ok" and "deviation" in r:
                ax.plot(t, r["deviation"], color="0.6", lw=0.3)
    et = [hz["release_s"]] + [r["final_time_s"] for r in hz["records"] if r["feasible"]]
    eb = [0.0] + [r["bound_m"] for r in hz["records"] if r["feasible"]]
    ax.plot(et, eb, "o-", color="red", label=f"IQC envelope (b = {hz['b']:g})")
    ax.plot(et, [-v for v in eb], "o-", color="red")
    cover = hz.get("cover", {})
    if cover.get("dispersed") and cover.get("ok"):
        # The envelope that covers the dispersed trajectory value: the largest bound about the
        # trajectories plus the nonlinear trajectory term, on the term's time grid.
        term = read_csv(os.path.join(study, "4-horizons", "trajectory_term.csv"))
        ct = [hz["release_s"]] + [r["final_time_s"] for r in cover["records"]]
        cb = [0.0] + [r["bound_m"] if r["feasible"] else float("inf") for r in cover["records"]]
        tt = [x for x in term["time_s"] if x >= hz["release_s"]]
        env = []
        for x, d in zip(term["time_s"], term["max_abs_dev_altitude_m"]):
            if x < hz["release_s"]:
                continue
            k = next((i for i in range(1, len(ct)) if x <= ct[i]), None)
            b = cb[-1] if k is None else cb[k - 1] + (cb[k] - cb[k - 1]) * (x - ct[k - 1]) / (ct[k] - ct[k - 1])
            env.append(b + d)
        label = f"envelope covering {cover['key'].split('.')[-1]} in [{cover['low']:g}, {cover['high']:g}]"
        ax.plot(tt, env, "--", color="darkred", label=label)
        ax.plot(tt, [-v for v in env], "--", color="darkred")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("dh(t) [m]")
    ax.set_title("Fig. 9b: Monte-Carlo dh(t) and the worst-case envelope")
    ax.grid(True)
    ax.legend()
    save(fig, out, "fig9b_envelope")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
