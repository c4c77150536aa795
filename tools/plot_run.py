#!/usr/bin/env python3
"""Pictures of one cut run from its files alone: the force history with the chips' releases, the
force spectrum and the chips' sizes.

Usage: plot_run.py RUN_DIR   (writes RUN_DIR/force.png, RUN_DIR/spectrum.png and, when the cut
released chips, RUN_DIR/chips.png)
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def columns(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}


def thin(xs, n=20000):
    step = max(1, len(xs) // n)
    return xs[::step]


def main():
    run = sys.argv[1]
    summary = json.load(open(os.path.join(run, "summary.json")))
    force = columns(os.path.join(run, "force.csv"))
    title = f"{summary.get('mode', '')} at {summary.get('pressure_MPa', 0):g} MPa, d = {summary.get('depth_mm', 0):g} mm"
    if summary.get("mode") in ("JFP", "JSP"):
        title += f", l = {summary.get('distance_mm', 0):g} mm"
    title += f" ({summary.get('fidelity', 'custom')})"
    f = summary.get("force", {})

    fig, ax = plt.subplots(figsize=(10, 4.2))
    x = thin(force["travel_mm"])
    for key, label in (("Fc_N", "Fc (cutting)"), ("Fn_N", "Fn (normal)"), ("Fs_N", "Fs (lateral)")):
        ax.plot(x, thin(force[key]), lw=0.6, label=label)
    if "Fc_water_N" in force:
        ax.plot(x, thin(force["Fc_water_N"]), lw=0.6, label="water's part of Fc")
    if f:
        ax.axvspan(f["steady_from_mm"], f["steady_to_mm"], color="0.9", zorder=0, label="steady part")
        ax.axhline(f["cutting_mean_N"], color="k", lw=1.0, ls="--", label=f"mean Fc {f['cutting_mean_N']:.0f} N")
    chips_path = os.path.join(run, "chips.csv")
    chips = columns(chips_path) if os.path.exists(chips_path) else {}
    sieve = summary.get("chips", {}).get("sieve_mm")
    if chips and sieve:
        # A mark at each release of a chip (at least the sieve's cube), the fines not marked.
        released = [t for t, v in zip(chips["travel_mm"], chips["volume_mm3"]) if v >= sieve ** 3]
        for i, t in enumerate(released):
            ax.axvline(t, color="tab:red", lw=0.5, alpha=0.6, label="chip released" if i == 0 else None)
    ax.set_xlabel("pick travel (mm)")
    ax.set_ylabel("force on the pick (N)")
    ax.set_title(title)
    ax.legend(fontsize=8, loc="upper left", ncol=3)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "force.png"), dpi=130)
    plt.close(fig)

    spectrum_path = os.path.join(run, "spectrum.csv")
    if os.path.exists(spectrum_path):
        s = columns(spectrum_path)
        fig, ax = plt.subplots(figsize=(8, 4.2))
        for key, label in (("psd_Fc_N2mm", "Fc"), ("psd_Fn_N2mm", "Fn"), ("psd_Fs_N2mm", "Fs")):
            ax.semilogy(s["freq_per_mm"][1:], s[key][1:], lw=1.0, label=label)
        sp = summary.get("spectrum", {})
        if sp.get("chip_band_per_mm"):
            lo, hi = sp["chip_band_per_mm"]
            ax.axvspan(lo, hi, color="tab:orange", alpha=0.15, label="chip band 1/(3d)..1/d")
        if sp.get("dominant_freq_per_mm"):
            ax.axvline(sp["dominant_freq_per_mm"], color="k", lw=0.8, ls=":",
                       label=f"dominant {sp['dominant_freq_per_mm']:.3g}/mm = {sp['dominant_freq_Hz']:.3g} Hz")
        fmax = min(2.0, s["freq_per_mm"][-1])
        ax.set_xlim(0, fmax)
        visible = [v for key in ("psd_Fc_N2mm", "psd_Fn_N2mm", "psd_Fs_N2mm")
                   for fq, v in zip(s["freq_per_mm"][1:], s[key][1:]) if fq <= fmax and v > 0]
        if visible:
            ax.set_ylim(0.5 * min(visible), 2.0 * max(visible))
        ax.set_xlabel("spatial frequency (1/mm)")
        ax.set_ylabel("PSD (N² mm)")
        ax.set_title("Welch spectrum of the steady part: " + title)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(run, "spectrum.png"), dpi=130)
        plt.close(fig)

    if chips and chips.get("volume_mm3"):
        volumes = sorted(chips["volume_mm3"])
        fig, ax = plt.subplots(figsize=(8, 4.2))
        lo, hi = max(min(volumes), 1e-3), max(volumes)
        bins = [lo * (hi / lo) ** (i / 24) for i in range(25)] if hi > lo else 10
        ax.hist(volumes, bins=bins, color="tab:blue", alpha=0.8, label=f"{len(volumes)} fragments")
        ax.set_xscale("log")
        if sieve:
            ax.axvline(sieve ** 3, color="k", ls="--", lw=1.0,
                       label=f"sieve ({sieve:.3g} mm)$^3$: chips right, fines left")
        c = summary.get("chips", {})
        ax.set_xlabel("fragment volume (mm³)")
        ax.set_ylabel("count")
        ax.set_title(f"Chips: {c.get('count', 0)} chips, {c.get('mean_spacing_mm', 0):.3g} mm apart; " + title,
                     fontsize=9)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(run, "chips.png"), dpi=130)
        plt.close(fig)


if __name__ == "__main__":
    main()
