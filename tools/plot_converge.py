#!/usr/bin/env python3
"""The picture of a converge ladder from its files alone: each quantity's relative error against the
finest level, against wall time, on log-log axes.

Usage: plot_converge.py CONVERGE_DIR   (reads converge.json, writes CONVERGE_DIR/converge.png)

Each point is a level (the mean over its repeats); the bar is the error's standard error from the
repeats' scatter (the level's and the reference's). The grey band under the dashed line is the
reference's own standard error: errors inside it are not resolved by the repeats.
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LABELS = {
    "Fc_mean_N": "mean cutting force",
    "decrease_rate_pct": "decrease rate by the jet",
    "groove_area_mm2": "groove area",
    "dominant_freq_per_mm": "dominant frequency",
}


def main():
    folder = sys.argv[1]
    doc = json.load(open(os.path.join(folder, "converge.json")))
    levels = doc["levels"]
    ref = doc["reference"]
    names = list(levels[0]["quantities"].keys())
    cols = 2
    rows = math.ceil(len(names) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(10, 3.8 * rows), squeeze=False)
    for ax, name in zip(axes.flat, names):
        xs, ys, es, labels = [], [], [], []
        floor = None
        for L in levels:
            q = L["quantities"][name]
            if L["level"] == ref:
                if q.get("err_se") is not None and q["err_se"] > 0:
                    floor = q["err_se"]
                continue
            if L.get("wall_s") is None or q.get("err_rel") is None:
                continue
            xs.append(L["wall_s"])
            ys.append(max(q["err_rel"], 1e-4))
            es.append(q["err_se"] if q.get("err_se") is not None else 0.0)
            labels.append(L["level"])
        if not xs:
            ax.set_visible(False)
            continue
        lower = [min(e, y * 0.999) for y, e in zip(ys, es)]  # a log axis has no room below zero
        ax.errorbar(xs, ys, yerr=[lower, es], fmt="o-", capsize=3, color="C0")
        for x, y, t in zip(xs, ys, labels):
            ax.annotate(t, (x, y), textcoords="offset points", xytext=(6, 4), fontsize=8)
        if floor:
            ax.axhspan(1e-4, floor, color="0.9", zorder=0)
            ax.axhline(floor, color="0.5", ls="--", lw=0.8, label=f"{ref}'s own standard error")
            ax.legend(fontsize=8, loc="lower left")
        ref_wall = next(L for L in levels if L["level"] == ref).get("wall_s")
        if ref_wall:
            ax.axvline(ref_wall, color="C3", ls=":", lw=1.0)
            ax.annotate(f"{ref} run", (ref_wall, 1), xycoords=("data", "axes fraction"), xytext=(-4, -12),
                        textcoords="offset points", ha="right", fontsize=8, color="C3")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ref_level = next(L for L in levels if L["level"] == ref)
        ref_mean = ref_level["quantities"][name]["mean"]
        ax.set_title(f"{LABELS.get(name, name)} ({ref}: {ref_mean:.4g})", fontsize=10)
        ax.set_xlabel("wall time per run (s)")
        ax.set_ylabel(f"relative error against {ref}")
        ax.grid(True, which="both", lw=0.3)
        top = max(y + e for y, e in zip(ys, es))
        ax.set_ylim(min(min(ys) * 0.5, floor or 1.0, 0.01), max(top * 1.5, (floor or 0) * 2, 0.1))
    for ax in list(axes.flat)[len(names):]:
        ax.set_visible(False)
    scene = doc.get("scene", "")
    sets = " ".join(doc.get("sets", []))
    fig.suptitle(f"converge: {scene} {sets}, {doc['repeats']} repeat(s) per level", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "converge.png"), dpi=130)
    plt.close(fig)
    print(f"pictures: {os.path.join(folder, 'converge.png')}")


if __name__ == "__main__":
    main()
