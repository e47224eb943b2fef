#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Figures of triaxial tests from their record.csv files (granulartriax run / paper).

    plot_triaxial.py DIR [--out OUTDIR]

DIR holds one folder per specimen, each with record.csv (as `granulartriax paper` writes).
Writes OUTDIR/load_response.png (deviatoric load against stroke, every specimen on one plot: the
paper's load-response figure), OUTDIR/confinement.png (applied confinement and axial stress
against time) and OUTDIR/volumetric_strain.png. OUTDIR defaults to DIR.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ORDER = ["mono3", "mono5", "seg4-3", "seg4.5-3", "seg5-3"]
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
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = a.out or a.dir
    os.makedirs(out, exist_ok=True)
    found = sorted(d for d in os.listdir(a.dir) if os.path.isfile(os.path.join(a.dir, d, "record.csv")))
    if not found:
        sys.exit(f"plot_triaxial.py: no */record.csv under {a.dir}")
    found.sort(key=lambda d: ORDER.index(d) if d in ORDER else len(ORDER))
    records = {d: read_record(os.path.join(a.dir, d, "record.csv")) for d in found}

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for d, r in records.items():
        s = [i for i, st in enumerate(r["stage"]) if st == "shear"]
        ax.plot([1e3 * r["stroke"][i] for i in s], [r["deviatoric_load"][i] for i in s], label=NAMES.get(d, d))
    ax.set_xlabel("stroke [mm]")
    ax.set_ylabel("deviatoric load  F_top - P A  [N]")
    ax.set_title("Load response at 100 kPa confinement")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "load_response.png"), dpi=150)
    plt.close(fig)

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
    ax.set_xlabel("time [s]")
    ax.set_ylabel("pressure [kPa]")
    ax.set_title("Applied confinement (solid) and axial stress on the top platen (dotted)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "confinement.png"), dpi=150)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for d, r in records.items():
        s = [i for i, st in enumerate(r["stage"]) if st == "shear"]
        ax.plot([100 * r["axial_strain"][i] for i in s], [100 * r["volumetric_strain"][i] for i in s], label=NAMES.get(d, d))
    ax.set_xlabel("axial strain [%]")
    ax.set_ylabel("volumetric strain (from the membrane) [%], compression > 0")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "volumetric_strain.png"), dpi=150)
    plt.close(fig)
    for f in ("load_response.png", "confinement.png", "volumetric_strain.png"):
        print(os.path.join(out, f))


if __name__ == "__main__":
    main()
