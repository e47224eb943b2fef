# SPDX-License-Identifier: MIT
"""What the figure scripts of the triaxial runs share: the command line, the specimen folders in
the paper's order, and the finishing of a plot."""
import argparse
import os
import sys

# The paper's five specimens, in the order its figures list them (granulartriax paper's names).
ORDER = ["mono3", "mono5", "seg4-3", "seg4.5-3", "seg5-3"]


def specimen_folders(doc, marker):
    """Parses `SCRIPT DIR [--out OUTDIR]` (usage from `doc`) and returns (dir, out, folders): the
    sub-folders of DIR holding `marker`, the paper's specimens first and in its order."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = a.out or a.dir
    os.makedirs(out, exist_ok=True)
    found = sorted(d for d in os.listdir(a.dir) if os.path.isfile(os.path.join(a.dir, d, marker)))
    if not found:
        sys.exit(f"{os.path.basename(sys.argv[0])}: no */{marker} under {a.dir}")
    found.sort(key=lambda d: ORDER.index(d) if d in ORDER else len(ORDER))
    return a.dir, out, found


def finish(fig, ax, path, xlabel, ylabel, title=None, legend_size=None):
    """Labels, grid and legend, then writes the figure to `path` (PNG, 150 dpi) and closes it."""
    import matplotlib.pyplot as plt

    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=legend_size)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)
