#!/usr/bin/env python3
"""Overlays the mean groove cross-sections of several runs (`jetpick groove` writes the inputs).

Usage: plot_grooves.py GROOVE_PROFILES.csv GROOVES.csv OUT.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    profiles, table = sys.argv[1], sys.argv[2]
    runs = {}
    with open(profiles) as f:
        for row in csv.DictReader(f):
            runs.setdefault(row["run"], ([], []))
            runs[row["run"]][0].append(float(row["y_mm"]))
            runs[row["run"]][1].append(float(row["z_mm"]))
    with open(table) as f:
        info = {row["run"]: row for row in csv.DictReader(f)}
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for name, (y, z) in runs.items():
        r = info.get(name, {})
        mode = r.get("mode", "")
        label = f"{name}: {mode}"
        if mode in ("JFP", "JSP"):
            label += f", l = {float(r['distance_mm']):g} mm"
        label += f" (area {float(r['area_mm2']):.0f} mm², {r['grooves']} groove{'s' if r['grooves'] != '1' else ''})"
        ax.step(y, z, where="mid", label=label, lw=1.6)
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set_xlabel("y across the cut (mm)")
    ax.set_ylabel("mean groove bottom z (mm)")
    ax.set_title("Mean groove cross-sections over the steady part of each cut")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(sys.argv[3], dpi=130)


if __name__ == "__main__":
    main()
