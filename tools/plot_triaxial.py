#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Figures of triaxial tests from their record.csv files (granulartriax run / paper).

    plot_triaxial.py DIR [--out OUTDIR]

DIR is a test folder with record.csv (as `granulartriax run` writes) or holds one such folder per
specimen (as `granulartriax paper` writes). Writes OUTDIR/load_response.png (deviatoric load
against stroke, every specimen on one plot: the paper's load-response figure; a specimen run with
several seeds, `paper --seeds`, as their mean with their range shaded),
OUTDIR/confinement.png (applied confinement and axial stress against time),
OUTDIR/volumetric_strain.png and, where `granulartriax report` wrote pressure_evolution.csv,
OUTDIR/confinement_pressure.png (the membrane pressure reconstructed from the contacts against
stroke: the paper's confinement-validation figure). OUTDIR defaults to DIR.
"""
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figure_support import finish, plot_mean_band, realisation_groups, specimen_folders  # noqa: E402

NAMES = {
    "mono3": "3 mm",
    "mono5": "5 mm",
    "seg4-3": "4 mm (bottom) / 3 mm (top)",
    "seg4.5-3": "4.5 mm (bottom) / 3 mm (top)",
    "seg5-3": "5 mm (bottom) / 3 mm (top)",
}


def read_record(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no rows")
    out = {}
    for key in rows[0]:
        if key == "stage":
            out[key] = [r[key] for r in rows]
        else:
            out[key] = [float(r[key]) for r in rows]
    return out


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def main():
    root, out, found, _ = specimen_folders(__doc__, "record.csv")
    records = {d: read_record(os.path.join(root, d, "record.csv")) for d in found}

    groups = realisation_groups(found)

    def shear_curves(folders, x_of, y_of):
        curves = []
        for d in folders:
            r = records[d]
            s = [i for i, st in enumerate(r["stage"]) if st == "shear"]
            curves.append(([x_of(r, i) for i in s], [y_of(r, i) for i in s]))
        return curves

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k, (name, folders) in enumerate(groups.items()):
        plot_mean_band(ax, shear_curves(folders, lambda r, i: 1e3 * r["stroke"][i], lambda r, i: r["deviatoric_load"][i]),
                       NAMES.get(name, name), f"C{k}")
    finish(fig, ax, os.path.join(out, "load_response.png"), "stroke [mm]", "deviatoric load  F_top - P A  [N]",
           "Load response at 100 kPa confinement")

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k, d in enumerate(folders[0] for folders in groups.values()):  # each specimen's first seed
        r, c = records[d], f"C{k}"
        ax.plot(r["time"], [1e-3 * p for p in r["applied_pressure"]], color=c, label=NAMES.get(d, d) + ": applied")
        A = None
        # axial stress = top force / A; A from deviatoric_load = top - P A
        sig = []
        for f, q, p in zip(r["top_force"], r["deviatoric_load"], r["applied_pressure"]):
            if p > 0 and A is None and abs(f - q) > 0:
                A = (f - q) / p
            sig.append(1e-3 * f / A if A else float("nan"))
        ax.plot(r["time"], sig, color=c, ls=":", lw=0.8)
    finish(fig, ax, os.path.join(out, "confinement.png"), "time [s]", "pressure [kPa]",
           "Applied confinement (solid) and axial stress on the top platen (dotted)", legend_size=8)

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k, (name, folders) in enumerate(groups.items()):
        plot_mean_band(ax, shear_curves(folders, lambda r, i: 100 * r["axial_strain"][i],
                                        lambda r, i: 100 * r["volumetric_strain"][i]), NAMES.get(name, name), f"C{k}")
    finish(fig, ax, os.path.join(out, "volumetric_strain.png"), "axial strain [%]",
           "volumetric strain (from the membrane) [%], compression > 0")
    names = ["load_response.png", "confinement.png", "volumetric_strain.png"]

    evolution = {d: read_rows(os.path.join(root, d, "pressure_evolution.csv")) for d in found
                 if os.path.isfile(os.path.join(root, d, "pressure_evolution.csv"))}
    if evolution:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        target = None
        for k, (name, folders) in enumerate(realisation_groups(list(evolution)).items()):
            curves = [([float(r["stroke_mm"]) for r in evolution[d]], [1e-3 * float(r["mean_pressure"]) for r in evolution[d]])
                      for d in folders]
            plot_mean_band(ax, curves, NAMES.get(name, name), f"C{k}", marker="o")
            target = float(evolution[folders[0]][0]["target_pressure"])
        if target:
            ax.axhline(1e-3 * target, color="k", lw=0.8)
            ax.axhspan(0.95e-3 * target, 1.05e-3 * target, color="0.85", zorder=0, label="target ± 5 %")
        finish(fig, ax, os.path.join(out, "confinement_pressure.png"), "stroke [mm]",
               "membrane pressure from the contacts [kPa]", "Confinement validation (membrane reconstruction)")
        names.append("confinement_pressure.png")
    for f in names:
        print(os.path.join(out, f))


if __name__ == "__main__":
    main()
