#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Strain figures from `granulartriax strain` / `granulartriax report` outputs.

    plot_strain.py DIR [--out OUTDIR] [--component zx]

DIR is a test folder or holds one folder per specimen, each with strain_<c>_histogram.csv and
strain_<c>_slice.csv (c the component, zx by default) as `granulartriax report` writes them.
Writes OUTDIR/strain_histograms.png (histograms per specimen and layer, normalised by each layer's
particle count: the paper's histogram figure) and OUTDIR/strain_slices.png (the component on the
plane through the axis: the paper's slice maps). Table 2 is written by `granulartriax report`.
"""
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figure_support import realisation_groups, specimen_folders  # noqa: E402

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


def main():
    root, out, found, comp = specimen_folders(__doc__, "strain.csv")
    # One realisation per specimen (its first seed): the maps and histograms of one pour each.
    found = [folders[0] for folders in realisation_groups(found).values()]
    hist_name, slice_name, label = f"strain_{comp}_histogram.csv", f"strain_{comp}_slice.csv", f"E_{comp}"

    hist = [d for d in found if os.path.isfile(os.path.join(root, d, hist_name))]
    if hist:
        fig, axes = plt.subplots(1, len(hist), figsize=(3.2 * len(hist), 3.2), squeeze=False)
        for ax, d in zip(axes[0], hist):
            h = rows(os.path.join(root, d, hist_name))
            mids = [0.5 * (float(r["bin_lo"]) + float(r["bin_hi"])) for r in h]
            width = float(h[0]["bin_hi"]) - float(h[0]["bin_lo"])
            cols = [c for c in h[0] if c.startswith("fraction_")]
            for c in cols:
                layer = int(c.split("_")[1])
                names = LAYERS.get(d, [])
                ax.bar(mids, [float(r[c]) for r in h], width=width, alpha=0.6,
                       label=names[layer] if layer < len(names) else c)
            ax.set_title(d)
            ax.set_xlabel(label)
            ax.legend(fontsize=7)
        axes[0][0].set_ylabel("fraction of particles")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "strain_histograms.png"), dpi=150)
        plt.close(fig)

    sl = [d for d in found if os.path.isfile(os.path.join(root, d, slice_name))]
    if sl:
        fig, axes = plt.subplots(1, len(sl), figsize=(2.6 * len(sl) + 1.2, 4.2), squeeze=False, constrained_layout=True)
        for ax, d in zip(axes[0], sl):
            s = rows(os.path.join(root, d, slice_name))
            x = [1e3 * float(r["x"]) for r in s]
            z = [1e3 * float(r["z"]) for r in s]
            v = [float(r[label]) for r in s]
            im = ax.scatter(x, z, c=v, s=2, cmap="coolwarm", vmin=-0.1, vmax=0.1, marker="s")
            ax.set_aspect("equal")
            ax.set_title(d)
            ax.set_xlabel("x [mm]")
        axes[0][0].set_ylabel("z [mm]")
        fig.colorbar(im, ax=axes[0].tolist(), label=label, shrink=0.8)
        fig.savefig(os.path.join(out, "strain_slices.png"), dpi=150)
        plt.close(fig)
    for f in ("strain_histograms.png", "strain_slices.png"):
        if os.path.isfile(os.path.join(out, f)):
            print(os.path.join(out, f))


if __name__ == "__main__":
    main()
