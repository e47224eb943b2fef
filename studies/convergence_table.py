# SPDX-License-Identifier: MIT
"""The convergence study's tables and figure (studies/convergence.sh). Reads every finished run
OUT/NAME (run_summary.toml, record.csv, pressure_evolution.csv and strain.csv, which `report`
wrote) and writes OUT/convergence.md: per run its settings and what it measured (the load
response, the confinement validation, the mean strain magnitude, the steps), then per setting
how far its other values moved from the base run of the same specimen, beside the spread of the
base seeds; and OUT/convergence.png (the load response and the volumetric strain of every run,
the base seeds as a band). With --docs, the tables go into docs/convergence.md between its
markers and the figure to docs/figures/convergence.png.
Usage: convergence_table.py OUT --base RAMP RATE FRACTION [--docs]"""
import csv
import glob
import math
import os
import re
import sys
import tomllib

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from figure_support import replace_between_markers  # noqa: E402


def interpolate(xs, ys, x):
    """ys at x on the polyline (xs increasing); None beyond its ends."""
    for k in range(1, len(xs)):
        if xs[k - 1] <= x <= xs[k]:
            if xs[k] == xs[k - 1]:
                return ys[k]
            w = (x - xs[k - 1]) / (xs[k] - xs[k - 1])
            return ys[k - 1] + w * (ys[k] - ys[k - 1])
    return None


def setting(settings, dotted):
    """A value of run_summary.toml's [settings] by its dotted key (TOML nests them)."""
    for part in dotted.split("."):
        settings = settings[part]
    return settings


def seed_of(settings):
    """The realisation: the seed of the pour whose consolidated.csv the run started from
    (OUT/pour_seedN/, as studies/convergence.sh names them), else specimen.seed."""
    m = re.search(r"pour_seed(\d+)/consolidated\.csv$", setting(settings, "specimen.consolidated"))
    return int(m.group(1)) if m else setting(settings, "specimen.seed")


def read_run(folder):
    """What one finished run measured, or None when it has not finished or has no report."""
    summary = os.path.join(folder, "run_summary.toml")
    if not os.path.isfile(summary):
        return None
    with open(summary, "rb") as f:
        t = tomllib.load(f)
    if t["result"].get("last_stage") != "shear":
        return None
    s, r = t["settings"], t["result"]
    run = {
        "name": os.path.basename(folder),
        "provenance": t["provenance"],
        "specimen": s["label"],
        "seed": seed_of(s),
        "ramp": setting(s, "confine.ramp_time"),
        "rate": setting(s, "shear.rate_scale"),
        "fraction": setting(s, "time.time_step_fraction"),
        "dt": r["time_step"],
        "peak_load": r["peak_deviatoric_load"],
        "q_end": r["final_deviatoric_stress"],
        "ev_end": r["final_volumetric_strain"],
        "inertial": r["max_inertial_number"],
        "overlap": r["peak_overlap_ratio"],
        "limit": setting(s, "checks.max_overlap"),
    }
    stroke, load, ev, steps = [], [], [], 0
    with open(os.path.join(folder, "record.csv")) as f:
        for row in csv.DictReader(f):
            steps = int(row["step"])
            if row["stage"] == "shear":
                stroke.append(1e3 * float(row["stroke"]))
                load.append(float(row["deviatoric_load"]))
                ev.append(float(row["volumetric_strain"]))
    run.update(stroke=stroke, load=load, ev=ev, steps=steps)
    # Window means: a point of the load curve carries its fluctuations (about 10 N here).
    end = 1e3 * setting(s, "shear.stroke")
    window = lambda a, b: [f for x, f in zip(stroke, load) if a * end <= x <= b * end]
    first, second = window(0.1, 0.5), window(0.5, 1.0)
    run["load_early"] = sum(first) / len(first) if first else None
    run["load_late"] = sum(second) / len(second) if second else None
    deviation = os.path.join(folder, "pressure_evolution.csv")
    strain = os.path.join(folder, "strain.csv")
    if not (os.path.isfile(deviation) and os.path.isfile(strain)):
        return None
    with open(deviation) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    run["pressure_start"] = float(rows[0]["deviation_percent"])
    run["pressure_worst"] = max((float(x["deviation_percent"]) for x in rows), key=abs)
    values = []
    with open(strain) as f:
        for row in csv.DictReader(line for line in f if not line.startswith("#")):
            e = float(row["E_zx"])
            if int(row["elements"]) > 0 and math.isfinite(e):
                values.append(abs(e))
    if len(values) < 2:
        sys.exit(f"convergence_table.py: {strain}: fewer than two grains with a strain estimate")
    mean = sum(values) / len(values)
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (len(values) - 1))
    run["ezx"], run["ezx_se"] = mean, sd / math.sqrt(len(values))
    return run


# What the study compares: (key, column head, format, scale).
MEASURES = [
    ("peak_load", "peak load [N]", "%.1f", 1),
    ("load_early", "mean load, 0.1-0.5 stroke [N]", "%.1f", 1),
    ("load_late", "mean load, 0.5-1 stroke [N]", "%.1f", 1),
    ("q_end", "q at the end [kPa]", "%.1f", 1e-3),
    ("ev_end", "ε_v at the end [%]", "%.2f", 100),
    ("pressure_start", "pressure, start [%]", "%+.1f", 1),
    ("pressure_worst", "pressure, worst [%]", "%+.1f", 1),
    ("ezx", "mean abs(E_zx) [1e-3]", "%.2f", 1e3),
]


def tables(runs, base):
    """The per-run table and the comparison of each setting with the base."""
    ramp, rate, fraction = base
    first = runs[0]["provenance"]
    commits = sorted({r["provenance"]["commit"] for r in runs})
    limits = sorted({r["limit"] for r in runs})
    limit_note = (f" The runs' overlap limit (checks.max_overlap) was {', '.join('%g' % x for x in limits)}: "
                  "it stops a run and does not change its trajectory." if len(limits) > 1 else "")
    lines = [
        f"Made by granulartriax `{first['version']}` at commit {', '.join('`%s`' % c for c in commits)}: "
        f"`bash studies/convergence.sh` (the {runs[0]['specimen']} specimen at the paper's size, Table 1's "
        f"stiffness, one thread per run). The base: confinement ramp {ramp:g} s, rate scale {rate:g}, "
        f"time-step fraction {fraction:g}; every other run changes one of them on seed 1's specimen. "
        "Mean load: the deviatoric load averaged over the record rows of that part of the stroke. "
        "Pressure: the reconstructed membrane pressure's deviation from the applied one (§3.4) at the "
        "start of shearing and the largest over the snapshots; abs(E_zx): the mean magnitude of the "
        "Green strain's zx component over the grains, from the start of shearing to the end of the stroke. "
        "Peak overlap: the largest overlap over the smaller radius (the run stops at checks.max_overlap)."
        + limit_note,
        "",
        "| run | seed | ramp [s] | rate scale | dt fraction | dt [µs] | steps | max I | peak overlap | "
        + " | ".join(m[1] for m in MEASURES) + " |",
        "|---" * (9 + len(MEASURES)) + "|",
    ]
    for r in runs:
        cells = [r["name"], "%d" % r["seed"], "%g" % r["ramp"], "%g" % r["rate"], "%g" % r["fraction"],
                 "%.3f" % (1e6 * r["dt"]), "{:,}".format(r["steps"]), "%.1e" % r["inertial"],
                 "%.2f" % r["overlap"]]
        cells += [fmt % (r[key] * scale) if r[key] is not None else "-" for key, _, fmt, scale in MEASURES]
        lines.append("| " + " | ".join(cells) + " |")

    seeds = [r for r in runs if (r["ramp"], r["rate"], r["fraction"]) == (ramp, rate, fraction)]
    reference = next((r for r in seeds if r["seed"] == 1), None)
    if reference is None or len(seeds) < 2:
        lines += ["", "(The comparison needs the base run of seed 1 and at least one other seed.)"]
        return "\n".join(lines) + "\n"
    lines += [
        "",
        f"Each setting against the base run of seed 1: the change of each measure, and in the last "
        f"row the spread of the {len(seeds)} base seeds (largest minus smallest). A change smaller "
        "than the spread is marked ✓: that setting moves the result less than drawing another "
        "realisation does.",
        "",
        "| run | " + " | ".join(m[1] for m in MEASURES) + " |",
        "|---" * (1 + len(MEASURES)) + "|",
    ]
    spread, beyond = {}, []
    for key, _, _, _ in MEASURES:
        values = [r[key] for r in seeds if r[key] is not None]
        spread[key] = max(values) - min(values) if len(values) > 1 else None
    for r in runs:
        if r in seeds:
            continue
        cells = [r["name"]]
        for key, _, fmt, scale in MEASURES:
            if r[key] is None or reference[key] is None:
                cells.append("-")
                continue
            change = r[key] - reference[key]
            if spread[key] is None:  # fewer than two seeds with a value: nothing to compare with
                cells.append((fmt.replace("%", "%+") if "+" not in fmt else fmt) % (change * scale))
                continue
            within = abs(change) <= spread[key]
            mark = " ✓" if within else " ✗"
            if not within:
                beyond.append(f"{r['name']} ({MEASURES[[m[0] for m in MEASURES].index(key)][1]})")
            cells.append((fmt.replace("%", "%+") if "+" not in fmt else fmt) % (change * scale) + mark)
        lines.append("| " + " | ".join(cells) + " |")
    lines.append("| spread of the seeds | " + " | ".join(
        (fmt.replace("+", "") % (spread[key] * scale)) if spread[key] is not None else "-"
        for key, _, fmt, scale in MEASURES) + " |")
    lines.append("")
    if beyond:
        lines.append("Beyond the spread of the seeds: " + ", ".join(beyond) + ".")
    else:
        lines.append("Every setting moved every measure less than the spread of the seeds.")
    return "\n".join(lines) + "\n"


def figure(runs, base, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    seeds = [r for r in runs if (r["ramp"], r["rate"], r["fraction"]) == tuple(base)]
    others = [r for r in runs if r not in seeds]
    for ax, key, label in ((axes[0], "load", "deviatoric load [N]"), (axes[1], "ev", "volumetric strain [-]")):
        if len(seeds) > 1:
            grid = [0.1 * k for k in range(101)]
            curves = [[interpolate(r["stroke"], r[key], x) for x in grid] for r in seeds]
            ok = [k for k in range(len(grid)) if all(c[k] is not None for c in curves)]
            ax.fill_between([grid[k] for k in ok], [min(c[k] for c in curves) for k in ok],
                            [max(c[k] for c in curves) for k in ok], color="0.8",
                            label=f"base, {len(seeds)} seeds (range)")
        for r in seeds:
            ax.plot(r["stroke"], r[key], color="0.4", lw=0.8)
        for k, r in enumerate(others):
            ax.plot(r["stroke"], r[key], color=f"C{k}", lw=1.1, label=r["name"])
        ax.set_xlabel("stroke [mm]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_title(f"{runs[0]['specimen']} at the paper's size: one setting changed at a time", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)


def main():
    args = sys.argv[1:]
    docs = "--docs" in args
    args = [a for a in args if a != "--docs"]
    if len(args) != 5 or args[1] != "--base":
        sys.exit(__doc__.splitlines()[-1].strip())
    out = args[0]
    base = [float(x) for x in args[2:5]]
    folders = [d for d in sorted(glob.glob(os.path.join(out, "*")))
               if os.path.isdir(d) and not os.path.basename(d).startswith("pour_")]
    runs = []
    for d in folders:
        try:
            r = read_run(d)
        except (KeyError, IndexError, ValueError) as e:
            sys.exit(f"convergence_table.py: {d}: {e!r}")
        if r:
            runs.append(r)
        else:
            print(f"convergence_table.py: {d} left out: not finished, or no report", file=sys.stderr)
    if not runs:
        sys.exit(f"convergence_table.py: no finished run with its report under {out}")
    order = lambda r: (not r["name"].startswith("base"), r["name"])
    runs.sort(key=order)
    text = tables(runs, base)
    with open(os.path.join(out, "convergence.md"), "w") as f:
        f.write(text)
    png = os.path.join(out, "convergence.png")
    figure(runs, base, png)
    if docs:
        import shutil

        root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
        replace_between_markers(os.path.join(root, "docs", "convergence.md"), "convergence", text,
                                "studies/convergence.sh")
        shutil.copyfile(png, os.path.join(root, "docs", "figures", "convergence.png"))
    print(f"convergence study: {len(runs)} runs, {os.path.join(out, 'convergence.md')} and convergence.png"
          + (", docs updated" if docs else ""))


if __name__ == "__main__":
    main()
