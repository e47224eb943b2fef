#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Strain figures and the paper's Table 2 from `granulartriax strain` outputs.

    plot_strain.py DIR [--out OUTDIR]

DIR holds one folder per specimen with strain.csv (per-particle Green strain), and optionally
strain_zx_histogram.csv and strain_zx_slice.csv, as the main job writes them. Writes
OUTDIR/strain_histograms.png (E_zx histograms, one panel per specimen, per layer),
OUTDIR/strain_slices.png (E_zx on the plane through the axis, the paper's slice maps) and
OUTDIR/table2.csv and table2.md (mean +- standard error of E_zz, E_zx and |E_zx| per specimen and
layer, the paper's Table 2). Reads the snapshot's species through the strain file's ids when
particles_stroke_00.00mm.csv is beside it.
"""
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figure_support import specimen_folders  # noqa: E402

LAYERS = {
    "mono3": ["3 mm"],
    "mono5": ["5 mm"],
    "seg4-3": ["4 mm (bottom)", "3 mm (top)"],
    "seg4.5-3": ["4.5 mm (bottom)", "3 mm (top)"],
    "seg5-3": ["5 mm (bottom)", "3 mm (top)"],
}


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def species_of(folder):
    snap = os.path.join(folder, "particles_stroke_00.00mm.csv")
    if not os.path.isfile(snap):
        return {}
    return {r["id"]: int(r["species"]) for r in rows(snap)}


def mean_se(v):
    n = len(v)
    if n == 0:
        return float("nan"), float("nan"), 0
    m = sum(v) / n
    if n < 2:
        return m, float("nan"), n
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1))
    return m, sd / math.sqrt(n), n


def main():
    root, out, found = specimen_folders(__doc__, "strain.csv")

    table = []
    for d in found:
        folder = os.path.join(root, d)
        sp = species_of(folder)
        by_layer = {}
        for r in rows(os.path.join(folder, "strain.csv")):
            if int(r["elements"]) == 0:
                continue  # no estimate: never counted as zero strain
            by_layer.setdefault(sp.get(r["id"], 0), []).append(r)
        for layer in sorted(by_layer):
            rs = by_layer[layer]
            names = LAYERS.get(d, [])
            entry = {"specimen": d, "layer": names[layer] if layer < len(names) else str(layer)}
            for key, f in (("E_zz", lambda r: float(r["E_zz"])), ("E_zx", lambda r: float(r["E_zx"])),
                           ("|E_zx|", lambda r: abs(float(r["E_zx"])))):
                m, se, n = mean_se([f(r) for r in rs])
                entry[key] = (m, se)
                entry["n"] = n
            table.append(entry)
    with open(os.path.join(out, "table2.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["specimen", "layer", "particles", "E_zz_mean", "E_zz_se", "E_zx_mean", "E_zx_se", "abs_E_zx_mean", "abs_E_zx_se"])
        for e in table:
            w.writerow([e["specimen"], e["layer"], e["n"], *e["E_zz"], *e["E_zx"], *e["|E_zx|"]])
    with open(os.path.join(out, "table2.md"), "w") as f:
        f.write("| specimen | layer | particles | E_zz | E_zx | abs(E_zx) |\n|---|---|---|---|---|---|\n")
        for e in table:
            f.write("| {} | {} | {} | {:.4f} ± {:.4f} | {:.4f} ± {:.4f} | {:.4f} ± {:.4f} |\n".format(
                e["specimen"], e["layer"], e["n"], *e["E_zz"], *e["E_zx"], *e["|E_zx|"]))

    hist = [d for d in found if os.path.isfile(os.path.join(root, d, "strain_zx_histogram.csv"))]
    if hist:
        fig, axes = plt.subplots(1, len(hist), figsize=(3.2 * len(hist), 3.2), squeeze=False)
        for ax, d in zip(axes[0], hist):
            h = rows(os.path.join(root, d, "strain_zx_histogram.csv"))
            mids = [0.5 * (float(r["bin_lo"]) + float(r["bin_hi"])) for r in h]
            width = float(h[0]["bin_hi"]) - float(h[0]["bin_lo"])
            cols = [c for c in h[0] if c.startswith("fraction_")]
            for c in cols:
                layer = int(c.split("_")[1])
                names = LAYERS.get(d, [])
                ax.bar(mids, [float(r[c]) for r in h], width=width, alpha=0.6,
                       label=names[layer] if layer < len(names) else c)
            ax.set_title(d)
            ax.set_xlabel("E_zx")
            ax.legend(fontsize=7)
        axes[0][0].set_ylabel("fraction of particles")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "strain_histograms.png"), dpi=150)
        plt.close(fig)

    sl = [d for d in found if os.path.isfile(os.path.join(root, d, "strain_zx_slice.csv"))]
    if sl:
        fig, axes = plt.subplots(1, len(sl), figsize=(2.6 * len(sl) + 1.2, 4.2), squeeze=False, constrained_layout=True)
        for ax, d in zip(axes[0], sl):
            s = rows(os.path.join(root, d, "strain_zx_slice.csv"))
            x = [1e3 * float(r["x"]) for r in s]
            z = [1e3 * float(r["z"]) for r in s]
            v = [float(r["E_zx"]) for r in s]
            im = ax.scatter(x, z, c=v, s=2, cmap="coolwarm", vmin=-0.1, vmax=0.1, marker="s")
            ax.set_aspect("equal")
            ax.set_title(d)
            ax.set_xlabel("x [mm]")
        axes[0][0].set_ylabel("z [mm]")
        fig.colorbar(im, ax=axes[0].tolist(), label="E_zx", shrink=0.8)
        fig.savefig(os.path.join(out, "strain_slices.png"), dpi=150)
        plt.close(fig)
    for f in ("table2.csv", "table2.md", "strain_histograms.png", "strain_slices.png"):
        if os.path.isfile(os.path.join(out, f)):
            print(os.path.join(out, f))


if __name__ == "__main__":
    main()
