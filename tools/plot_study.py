#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Figures of a study (granulartriax study) from its strength.csv, envelope.csv and each run's record.csv.

    plot_study.py DIR

Writes DIR/mohr_circles.png (per specimen: the Mohr circles at the peak, each seed's thin, and
the envelope of the seeds' mean friction angle and cohesion), DIR/stress_paths.png (q against
p = sigma_3 + q / 3 over the shear, every run) and DIR/volumetric_paths.png (volumetric strain
against axial strain, every run).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figure_support import ORDER  # noqa: E402


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def number(text):
    return float(text) if text not in ("", None) else float("nan")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    root = sys.argv[1]
    runs = rows(os.path.join(root, "strength.csv"))
    envelopes = rows(os.path.join(root, "envelope.csv"))
    specimens = []
    for r in runs:
        if r["specimen"] not in specimens:
            specimens.append(r["specimen"])
    specimens.sort(key=lambda s: ORDER.index(s) if s in ORDER else len(ORDER))
    pressures = sorted({number(r["confining_pressure"]) for r in runs})
    colour = {p: f"C{k}" for k, p in enumerate(pressures)}

    # Mohr circles and the mean envelope, one panel per specimen.
    n = len(specimens)
    fig, axes = plt.subplots(1, n, figsize=(4.6 * n, 4.2), squeeze=False)
    for ax, specimen in zip(axes[0], specimens):
        top = 0
        for r in runs:
            if r["specimen"] != specimen:
                continue
            s3, q = number(r["sigma_3_at_peak"]), number(r["peak_deviatoric_stress"])
            if math.isnan(q):
                continue
            c, rad = 1e-3 * (s3 + q / 2), 1e-3 * q / 2
            t = [math.pi * k / 90 for k in range(91)]
            ax.plot([c + rad * math.cos(a) for a in t], [rad * math.sin(a) for a in t],
                    color=colour[number(r["confining_pressure"])], lw=0.8)
            top = max(top, c + rad)
        mean = [e for e in envelopes if e["specimen"] == specimen and e["seed"] == "mean"]
        if mean and not math.isnan(number(mean[0]["friction_angle_peak_deg"])):
            phi = math.radians(number(mean[0]["friction_angle_peak_deg"]))
            coh = 1e-3 * number(mean[0]["cohesion_peak"])
            xs = [0, 1.1 * top]
            ax.plot(xs, [coh + x * math.tan(phi) for x in xs], "k--", lw=1,
                    label=f"mean envelope: phi = {math.degrees(phi):.1f} deg, c = {coh:.1f} kPa")
        for p in pressures:
            ax.plot([], [], color=colour[p], label=f"sigma_3 = {1e-3 * p:g} kPa (each seed)")
        ax.legend(fontsize=8, loc="upper left")
        ax.set_aspect("equal")
        ax.set_xlim(0, 1.1 * top if top > 0 else 1)
        ax.set_ylim(0, 0.6 * top if top > 0 else 1)
        ax.set_xlabel("normal stress [kPa]")
        ax.set_ylabel("shear stress [kPa]")
        ax.set_title(f"{specimen}: Mohr circles at the peak")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(root, "mohr_circles.png"), dpi=150)
    plt.close(fig)

    # Stress paths and volumetric response, every run.
    paths = [("stress_paths.png", "p = sigma_3 + q / 3 [kPa]", "q [kPa]", "Stress paths (drained, constant sigma_3)"),
             ("volumetric_paths.png", "axial strain [%]", "volumetric strain [%], contraction > 0",
              "Volumetric response")]
    for name, xlabel, ylabel, title in paths:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        drawn = set()
        for k, specimen in enumerate(specimens):
            for r in runs:
                if r["specimen"] != specimen:
                    continue
                rec = rows(os.path.join(root, r["run"], "record.csv"))
                shear = [x for x in rec if x["stage"] == "shear"]
                q = [float(x["deviatoric_stress"]) for x in shear]
                if name == "stress_paths.png":
                    xs = [1e-3 * (float(x["applied_pressure"]) + qq / 3) for x, qq in zip(shear, q)]
                    ys = [1e-3 * qq for qq in q]
                else:
                    xs = [100 * float(x["axial_strain"]) for x in shear]
                    ys = [100 * float(x["volumetric_strain"]) for x in shear]
                ax.plot(xs, ys, color=f"C{k}", lw=0.8, label=None if specimen in drawn else specimen)
                drawn.add(specimen)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(root, name), dpi=150)
        plt.close(fig)
    for f in ["mohr_circles.png", "stress_paths.png", "volumetric_paths.png"]:
        print(os.path.join(root, f))


if __name__ == "__main__":
    main()
