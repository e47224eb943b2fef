#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Figures of triaxial tests from their record.csv files (granulartriax run / paper).

    plot_triaxial.py DIR [--out OUTDIR]

DIR holds one folder per specimen, each with record.csv (as `granulartriax paper` writes).
Writes OUTDIR/load_response.png (deviatoric load against stroke, every specimen on one plot: the
paper's load-response figure), OUTDIR/confinement.png (applied confinement and axial stress
against time) and OUTDIR/volumetric_strain.png. OUTDIR defaults to DIR.
"""
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figure_support import finish, specimen_folders  # noqa: E402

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


def main():
    root, out, found = specimen_folders(__doc__, "record.csv")
    records = {d: read_record(os.path.join(root, d, "record.csv")) for d in found}

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for d, r in records.items():
        s = [i for i, st in enumerate(r["stage"]) if st == "shear"]
        ax.plot([1e3 * r["stroke"][i] for i in s], [r["deviatoric_load"][i] for i in s], label=NAMES.get(d, d))
    finish(fig, ax, os.path.join(out, "load_response.png"), "stroke [mm]", "deviatoric load  F_top - P A  [N]",
           "Load response at 100 kPa confinement")

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k, (d, r) in enumerate(records.items()):
        c = f"C{k}"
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
    for d, r in records.items():
        s = [i for i, st in enumerate(r["stage"]) if st == "shear"]
        ax.plot([100 * r["axial_strain"][i] for i in s], [100 * r["volumetric_strain"][i] for i in s], label=NAMES.get(d, d))
    finish(fig, ax, os.path.join(out, "volumetric_strain.png"), "axial strain [%]",
           "volumetric strain (from the membrane) [%], compression > 0")
    for f in ("load_response.png", "confinement.png", "volumetric_strain.png"):
        print(os.path.join(out, f))


if __name__ == "__main__":
    main()
