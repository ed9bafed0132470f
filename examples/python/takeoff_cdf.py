#!/usr/bin/env python3
"""The takeoff in a few lines of Python: a small Monte-Carlo campaign of the shipped takeoff, the
IQC bound on the altitude deviation over the campaign's set, and the CDF of |dh(T)| of the runs
against the bound (the paper's Fig. 9a), written as a PNG.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/takeoff_cdf.py --runs 40 --out results/python-cdf

Run from the source tree (the data paths are relative to it). docs/python.md describes the module.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hale  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--campaign", default="data/campaigns/takeoff.yaml")
    parser.add_argument("--scenario", default="data/scenarios/takeoff.yaml")
    parser.add_argument("--runs", type=int, default=40, help="Monte-Carlo runs")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--bound", type=float, default=0.51, help="disk bound b at the elevator")
    parser.add_argument("--out", default="results/python-cdf", help="output folder (campaign, model, figure)")
    parser.add_argument("--resume", action="store_true", help="continue an interrupted campaign in --out")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)

    # The campaign: dispersed airspeed, pitch derivatives and gusts of one energy, up and down.
    mc = hale.monte_carlo(args.campaign, out=os.path.join(args.out, "mc"), runs=args.runs,
                          threads=args.threads, resume=args.resume)
    if mc["state"] != "complete":
        raise SystemExit(f"campaign: {mc['state']}: {mc.get('reason', '')}")
    records = mc["records"]
    ok = np.array([s == "ok" for s in records["status"]])
    dh_end = np.abs(records["deviation_end"][ok])  # m
    print(f"campaign: {ok.sum()} of {len(ok)} runs ok, max |dh(T)| = {dh_end.max():.3f} m")

    # The bound: the LTV model along the nominal takeoff with the disk and the campaign's parameter
    # channels, and the IQC analysis over winds of the campaign's largest gust norm.
    lin = hale.linearize(args.scenario, out=os.path.join(args.out, "linearize"), order=12, bound=args.bound)
    if not lin["ok"]:
        raise SystemExit(f"linearize: {lin['reason']}")
    iqc = hale.iqc(problem=lin["problem_file"], threads=args.threads)
    if not iqc["feasible"]:
        raise SystemExit(f"iqc at b = {args.bound}: infeasible: {iqc['reason']}")
    bound_m = iqc["bound"]
    print(f"IQC bound at b = {args.bound}: {bound_m:.3f} m (nominal, Gramian: {lin['nominal_bound_m']:.3f} m)")

    # Empirical CDF of |dh(T)| against the bound.
    x = np.sort(dh_end)
    p = np.arange(1, len(x) + 1) / len(x)
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    ax.step(x, p, where="post", label=f"Monte-Carlo, {len(x)} runs")
    ax.axvline(bound_m, color="C3", linestyle="--", label=f"IQC bound, b = {args.bound}: {bound_m:.2f} m")
    ax.axvline(lin["nominal_bound_m"], color="C2", linestyle=":",
               label=f"nominal bound (no uncertainty): {lin['nominal_bound_m']:.2f} m")
    ax.set_xlabel("|dh(T)| [m]")
    ax.set_ylabel("P(|dh(T)| <= x)")
    ax.set_xlim(0.0, 1.1 * max(bound_m, x.max()))
    ax.set_ylim(0.0, 1.02)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left")
    ax.set_title("Altitude deviation at the end of the takeoff")
    fig.tight_layout()
    png = os.path.join(args.out, "takeoff_cdf.png")
    fig.savefig(png, dpi=120)
    print(f"wrote {png}")
    if x.max() > bound_m:
        raise SystemExit(f"a run exceeds the bound: {x.max():.3f} m > {bound_m:.3f} m")


if __name__ == "__main__":
    main()
