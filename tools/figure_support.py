# SPDX-License-Identifier: MIT
"""What the figure scripts of the triaxial runs share: the command line, the specimen folders in
the paper's order, and the finishing of a plot."""
import argparse
import os
import re
import sys

# The paper's five specimens, in the order its figures list them (granulartriax paper's names).
ORDER = ["mono3", "mono5", "seg4-3", "seg4.5-3", "seg5-3"]


def specimen_folders(doc, marker):
    """Parses `SCRIPT DIR [--out OUTDIR] [--component zx]` (usage from `doc`) and returns (root,
    out, folders, component): the folders under root holding `marker` (DIR itself when it holds
    it, else its sub-folders), the paper's specimens first and in its order."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--out", default=None)
    ap.add_argument("--component", default="zx", choices=["xx", "yy", "zz", "xy", "yz", "zx"])
    a = ap.parse_args()
    out = a.out or a.dir
    os.makedirs(out, exist_ok=True)
    if os.path.isfile(os.path.join(a.dir, marker)):  # one test folder
        root = os.path.dirname(os.path.abspath(a.dir))
        return root, out, [os.path.basename(os.path.abspath(a.dir))], a.component
    found = sorted(d for d in os.listdir(a.dir)
                   if os.path.isfile(os.path.join(a.dir, d, marker)) and finished(os.path.join(a.dir, d)))
    if not found:
        sys.exit(f"{os.path.basename(sys.argv[0])}: no {marker} in {a.dir} or its sub-folders")

    def rank(d):
        specimen, seed = realisation(d)
        return (ORDER.index(specimen) if specimen in ORDER else len(ORDER), specimen, seed)

    found.sort(key=rank)
    return a.dir, out, found, a.component


def finished(folder):
    """Whether a test folder holds a whole test, as `granulartriax report` decides: not a run
    still going or stopped (no run_summary.toml, but its invocation or checkpoints) nor one that
    stopped after an earlier stage than the shear (`run --until`)."""
    summary = os.path.join(folder, "run_summary.toml")
    if not os.path.isfile(summary):  # a run going or stopped (it wrote its invocation first), or an earlier tool's
        checkpoints = os.path.join(folder, "checkpoints")
        started = os.path.isfile(os.path.join(folder, ".granulartriax-invocation"))
        return not (started or (os.path.isdir(checkpoints) and os.listdir(checkpoints)))
    with open(summary) as f:
        for line in f:
            if line.startswith('last_stage = "'):
                return line.split('"')[1] == "shear"
    return True


def realisation(folder):
    """(specimen, seed) of a folder name: `paper --seeds` names seed K of NAME `NAME-seedK`, and
    seed 1 `NAME`."""
    m = re.fullmatch(r"(.+)-seed([0-9]{1,15})", folder)
    return (m.group(1), int(m.group(2))) if m else (folder, 1)


def realisation_groups(found):
    """The folders of `found` by specimen, in the order of `found`: {specimen: [folders by seed]}."""
    groups = {}
    for d in found:
        groups.setdefault(realisation(d)[0], []).append(d)
    return groups


def plot_mean_band(ax, curves, label, color, marker=None):
    """One specimen's realisations: each curve (xs, ys) as a thin line, their mean on the x range
    they share as a thick one and the band between their lowest and highest values shaded; one
    curve alone is drawn as it is."""
    import numpy as np

    if len(curves) == 1:
        ax.plot(*curves[0], color=color, label=label, marker=marker)
        return
    lo = max(min(x) for x, _ in curves)
    hi = min(max(x) for x, _ in curves)
    grid = np.linspace(lo, hi, 200)
    ys = np.array([np.interp(grid, x, y) for x, y in curves])
    ax.fill_between(grid, ys.min(axis=0), ys.max(axis=0), color=color, alpha=0.2, lw=0)
    ax.plot(grid, ys.mean(axis=0), color=color, lw=1.8, label=f"{label}: mean of {len(curves)} seeds, range shaded")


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


def replace_between_markers(doc, name, text, script):
    """Replaces what lies between `<!-- NAME:begin -->` and `<!-- NAME:end -->` in the file `doc`
    by `text`, with a note that `script` wrote it (a generated table in a hand-written page)."""
    begin, end = f"<!-- {name}:begin -->", f"<!-- {name}:end -->"
    with open(doc) as f:
        old = f.read()
    if old.count(begin) != 1 or old.count(end) != 1:
        sys.exit(f"{os.path.basename(sys.argv[0])}: {doc} needs one {begin} and one {end}")
    head, rest = old.split(begin)
    tail = rest.split(end)[1]
    note = f"<!-- Written by {script}; run it again rather than edit this. -->\n\n"
    with open(doc, "w") as f:
        f.write(head + begin + "\n" + note + text + end + tail)
