#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Draws a particle snapshot CSV (id,x,y,z,radius,...) as a PNG: the sections of the packing by the
vertical plane y = 0 and the horizontal plane at mid-height (each sphere cut by a plane is drawn as
its circle of intersection), coloured by species.

    plot_snapshot.py SNAPSHOT.csv OUTPUT.png [--title TEXT]
"""
import argparse
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402


def read_snapshot(path):
    rows = []
    with open(path, newline="") as f:
        lines = (line for line in f if line.strip() and not line.lstrip().startswith("#"))
        reader = csv.DictReader(lines)
        for need in ("x", "y", "z", "radius"):
            if need not in (reader.fieldnames or []):
                sys.exit(f"{path}: missing column '{need}'")
        for n, r in enumerate(reader, start=2):
            try:
                rows.append((float(r["x"]), float(r["y"]), float(r["z"]), float(r["radius"]),
                             int(r.get("species") or 0)))
            except ValueError as e:
                sys.exit(f"{path}: line {n}: {e}")
    if not rows:
        sys.exit(f"{path}: no particles")
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("snapshot")
    ap.add_argument("output")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    rows = read_snapshot(a.snapshot)
    colours = plt.get_cmap("tab10")
    fig, (side, top) = plt.subplots(1, 2, figsize=(9, 6), gridspec_kw={"width_ratios": [1, 1]})
    z_mid = 0.5 * (min(z for _, _, z, _, _ in rows) + max(z for _, _, z, _, _ in rows))
    section, plan = [], []
    for x, y, z, r, s in rows:
        if abs(y) < r:  # cut by the plane y = 0
            section.append(Circle((x * 1e3, z * 1e3), math.sqrt(r * r - y * y) * 1e3, color=colours(s % 10)))
        if abs(z - z_mid) < r:  # cut by the plane z = z_mid
            plan.append(Circle((x * 1e3, y * 1e3), math.sqrt(r * r - (z - z_mid) ** 2) * 1e3, color=colours(s % 10)))
    for ax, patches, label in ((side, section, "section y = 0"), (top, plan, f"section z = {z_mid * 1e3:.1f} mm")):
        ax.add_collection(PatchCollection(patches, match_original=True, edgecolor="k", linewidth=0.2))
        ax.set_aspect("equal")
        ax.autoscale_view()
        ax.set_title(label)
        ax.set_xlabel("x [mm]")
    side.set_ylabel("z [mm]")
    top.set_ylabel("y [mm]")
    if a.title:
        fig.suptitle(a.title)
    fig.tight_layout()
    fig.savefig(a.output, dpi=120)
    print(f"wrote {a.output}")


if __name__ == "__main__":
    main()
