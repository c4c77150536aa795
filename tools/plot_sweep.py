#!/usr/bin/env python3
"""Pictures of a sweep from its results.csv and the runs' spectrum.csv files alone.

Usage: plot_sweep.py SWEEP_DIR
Writes, when the sweep has what they need:
  decrease_vs_pressure.png  decrease rate against jet pressure, one line per mode, one panel per depth
  decrease_vs_distance.png  decrease rate against distance l for JFP and JSP, per pressure and depth
  spectra.png               Fc spectrum of each pick-alone run with the jet runs it is the baseline of
"""
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MODES = ["JCP", "JRP", "JFP", "JSP"]


def num(row, key):
    try:
        return float(row[key])
    except (KeyError, ValueError):
        return None


def save(fig, folder, name, written):
    """Lays out, writes and closes a figure, and notes its name."""
    fig.tight_layout()
    fig.savefig(os.path.join(folder, name), dpi=120)
    plt.close(fig)
    written.append(name)


def main():
    sweep = sys.argv[1]
    with open(os.path.join(sweep, "results.csv")) as f:
        rows = [r for r in csv.DictReader(f) if r["status"] == "completed"]
    jets = [r for r in rows if r["mode"] in MODES and num(r, "decrease_rate_pct") is not None]
    written = []

    depths = sorted({num(r, "depth_mm") for r in jets})
    by = defaultdict(list)
    for r in jets:
        key = (num(r, "depth_mm"), r["mode"], num(r, "distance_mm") if r["mode"] in ("JFP", "JSP") else None)
        by[key].append((num(r, "pressure_MPa"), num(r, "decrease_rate_pct")))
    if any(len(v) > 1 for v in by.values()):
        fig, axes = plt.subplots(1, len(depths), figsize=(4.5 * len(depths), 4), squeeze=False)
        for ax, d in zip(axes[0], depths):
            for (dd, mode, l), pts in sorted(by.items(), key=lambda kv: (MODES.index(kv[0][1]), kv[0][2] or 0)):
                if dd != d or len(pts) < 2:
                    continue
                pts.sort()
                label = mode + (f", l = {l:g} mm" if l is not None else "")
                ax.plot([p for p, _ in pts], [q for _, q in pts], "o-", label=label)
            ax.axhline(0, color="0.6", lw=0.8)
            ax.set_title(f"d = {d:g} mm")
            ax.set_xlabel("jet pressure (MPa)")
            ax.set_ylabel("decrease of mean Fc (%)")
            ax.legend(fontsize=7)
        save(fig, sweep, "decrease_vs_pressure.png", written)

    dist = defaultdict(list)
    for r in jets:
        if r["mode"] in ("JFP", "JSP"):
            dist[(r["mode"], num(r, "pressure_MPa"), num(r, "depth_mm"))].append(
                (num(r, "distance_mm"), num(r, "decrease_rate_pct")))
    if any(len(v) > 1 for v in dist.values()):
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for (mode, p, d), pts in sorted(dist.items()):
            if len(pts) < 2:
                continue
            pts.sort()
            ax.plot([a for a, _ in pts], [b for _, b in pts], "o-" if mode == "JFP" else "s--",
                    label=f"{mode}, {p:g} MPa, d = {d:g} mm")
        ax.axhline(0, color="0.6", lw=0.8)
        ax.set_xlabel("jet-to-tip distance l (mm)")
        ax.set_ylabel("decrease of mean Fc (%)")
        ax.legend(fontsize=7)
        save(fig, sweep, "decrease_vs_distance.png", written)

    groups = defaultdict(list)
    for r in rows:
        if r.get("baseline"):
            groups[r["baseline"]].append(r["run"])
    panels = [(b, runs) for b, runs in groups.items()
              if os.path.exists(os.path.join(sweep, "runs", b, "spectrum.csv"))]
    if panels:
        fig, axes = plt.subplots(1, len(panels[:4]), figsize=(5 * len(panels[:4]), 4), squeeze=False)
        info = {r["run"]: r for r in rows}
        for ax, (b, runs) in zip(axes[0], panels[:4]):
            for name in [b] + runs[:6]:
                path = os.path.join(sweep, "runs", name, "spectrum.csv")
                if not os.path.exists(path):
                    continue
                with open(path) as f:
                    s = list(csv.DictReader(f))
                # Up to 1.5 per mm (chips and their harmonics), and at least 20 bins of a short cut.
                top = max(1.5, float(s[min(20, len(s) - 1)]["freq_per_mm"]))
                fq = [float(x["freq_per_mm"]) for x in s[1:] if float(x["freq_per_mm"]) <= top]
                ps = [float(x["psd_Fc_N2mm"]) for x in s[1:len(fq) + 1]]
                r = info.get(name, {})
                label = "pick alone" if name == b else f"{r.get('mode')} {float(r.get('pressure_MPa') or 0):g} MPa"
                ax.semilogy(fq, ps, lw=1.8 if name == b else 1.0, color="k" if name == b else None, label=label)
            ax.set_title(f"Fc spectra, d = {float(info.get(b, {}).get('depth_mm') or 0):g} mm")
            ax.set_xlabel("spatial frequency (1/mm)")
            ax.set_ylabel("PSD of Fc (N² mm)")
            ax.legend(fontsize=7)
        save(fig, sweep, "spectra.png", written)
    print("pictures: " + (", ".join(written) if written else "none (the sweep has no completed jet runs)"))


if __name__ == "__main__":
    main()
