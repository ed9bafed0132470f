#!/usr/bin/python3
"""V-g / V-f figure of a flutter sweep written by `hale flutter --out CSV`.

Usage: scripts/plot-flutter.py SWEEP.csv FIGURE.png [--title TEXT] [--flutter-mps V]

The CSV has a column airspeed_mps and, per tracked mode k, modek_frequency_radps and
modek_damping_ratio; comment lines "# modek: label" name the modes. The upper panel shows the
damping ratio against airspeed (zero crossing = instability), the lower the frequency.
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_sweep(path):
    labels = {}
    rows = []
    with open(path, newline="") as f:
        lines = []
        for line in f:
            if line.startswith("#"):
                key, _, label = line[1:].partition(":")
                labels[key.strip()] = label.strip()
            elif line.strip():
                lines.append(line)
    reader = csv.reader(lines)
    header = next(reader)
    for r in reader:
        rows.append([float(x) for x in r])
    columns = {name: [row[i] for row in rows] for i, name in enumerate(header)}
    if "airspeed_mps" not in columns:
        sys.exit(f"{path}: no column airspeed_mps (expected the CSV of hale flutter --out)")
    modes = sorted({name.split("_")[0] for name in header if name.startswith("mode")},
                   key=lambda m: int(m[4:]))
    return columns, modes, labels


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("csv")
    p.add_argument("figure")
    p.add_argument("--title", default="")
    p.add_argument("--flutter-mps", type=float, default=None,
                   help="mark this airspeed (the flutter speed hale flutter printed)")
    a = p.parse_args()
    columns, modes, labels = read_sweep(a.csv)
    v = columns["airspeed_mps"]
    fig, (ax_g, ax_f) = plt.subplots(2, 1, sharex=True, figsize=(7.0, 7.0))
    for m in modes:
        label = f"{m[4:]}: {labels.get(m, m)}"
        ax_g.plot(v, columns[f"{m}_damping_ratio"], label=label)
        ax_f.plot(v, columns[f"{m}_frequency_radps"], label=label)
    ax_g.axhline(0.0, color="k", linewidth=0.8)
    ax_g.set_ylabel("damping ratio zeta = -Re(lambda)/|lambda|")
    ax_f.set_ylabel("frequency |Im(lambda)| (rad/s)")
    ax_f.set_xlabel("airspeed V (m/s)")
    if a.flutter_mps is not None:
        for ax in (ax_g, ax_f):
            ax.axvline(a.flutter_mps, color="r", linestyle="--", linewidth=0.8)
        ax_g.annotate(f"flutter {a.flutter_mps:.1f} m/s", (a.flutter_mps, 0.0),
                      textcoords="offset points", xytext=(5, 8), color="r")
    ax_g.legend(fontsize="small", loc="best")
    ax_g.grid(True, alpha=0.3)
    ax_f.grid(True, alpha=0.3)
    if a.title:
        ax_g.set_title(a.title)
    fig.tight_layout()
    fig.savefig(a.figure, dpi=120)
    print(f"wrote {a.figure}")


if __name__ == "__main__":
    main()
