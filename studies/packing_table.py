# SPDX-License-Identifier: MIT
"""The packing study's table and figure (studies/packing.sh): reads OUT/scale_S/seed_N/NAME/
run_summary.toml of every pour and writes OUT/packing.md (per specimen and friction scale: the
grains, the height and the packing fractions overall and in the bulk, mean and range over the
seeds, and the stresses the consolidation leaves on the mould and the bottom platen) and
OUT/packing.png (the packing fractions against the friction scale); with --docs also the table
into docs/triaxial.md between its packing markers and the figure to docs/figures/packing.png.
Usage: packing_table.py OUT [--docs]"""
import glob
import os
import sys
import tomllib

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from figure_support import ORDER, finish, replace_between_markers  # noqa: E402


def read(out):
    """{(specimen, scale): [result tables]} and the provenance of one run."""
    runs, provenance = {}, None
    for path in sorted(glob.glob(os.path.join(out, "scale_*", "seed_*", "*", "run_summary.toml"))):
        with open(path, "rb") as f:
            t = tomllib.load(f)
        if t["result"].get("last_stage") != "consolidate":
            sys.exit(f"packing_table.py: {path} is not a run stopped after consolidate")
        scale = t["settings"]["consolidate"]["pour_friction_scale"]
        runs.setdefault((t["settings"]["label"], scale), []).append(t["result"])
        provenance = provenance or t["provenance"]
    if not runs:
        sys.exit(f"packing_table.py: no run_summary.toml under {out}/scale_*/seed_*/")
    return runs, provenance


def spread(values, fmt):
    """The mean, and the range over the seeds where there are several."""
    mean = sum(values) / len(values)
    if len(values) == 1 or min(values) == max(values):
        return fmt % mean
    return (fmt + " (" + fmt + "–" + fmt + ")") % (mean, min(values), max(values))


def table(runs, provenance):
    lines = [
        f"Made by granulartriax `{provenance['version']}` at commit `{provenance['commit']}`: "
        "`granulartriax paper --size paper --until consolidate --set consolidate.pour_friction_scale=S "
        "--set specimen.seed=N` (studies/packing.sh). Mean over the seeds, their range in brackets. "
        "The bulk: 2 mean diameters inside the mould and the platens. The stresses: the grains' mean "
        "normal stress on the mould's wall (σ_r) and on the bottom platen (σ_a) at the end of "
        "consolidation, before any confinement.",
        "",
        "| specimen | friction scale | seeds | grains | h0 [mm] | packing fraction | in the bulk "
        "| σ_r [Pa] | σ_a [Pa] |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    order = lambda k: (ORDER.index(k[0]) if k[0] in ORDER else len(ORDER), -k[1])
    for (name, scale) in sorted(runs, key=order):
        r = runs[(name, scale)]
        col = lambda key: [x[key] for x in r]
        lines.append(
            f"| {name} | {scale:g} | {len(r)} | {spread(col('grains'), '%.0f')} | "
            f"{spread([1e3 * h for h in col('initial_height')], '%.1f')} | "
            f"{spread(col('packing_fraction'), '%.3f')} | {spread(col('bulk_packing_fraction'), '%.3f')} | "
            f"{spread(col('consolidated_radial_stress'), '%.0f')} | "
            f"{spread(col('consolidated_axial_stress'), '%.0f')} |")
    return "\n".join(lines) + "\n"


def figure(runs, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.axhspan(0.59, 0.61, color="0.85", label="the paper's 60 % ± 0.01")
    names = sorted({n for n, _ in runs}, key=lambda n: ORDER.index(n) if n in ORDER else len(ORDER))
    for k, name in enumerate(names):
        scales = sorted(s for n, s in runs if n == name)
        mean = lambda key, s: sum(x[key] for x in runs[(name, s)]) / len(runs[(name, s)])
        colour = f"C{k}"
        ax.plot(scales, [mean("bulk_packing_fraction", s) for s in scales], "o-", color=colour,
                label=f"{name}, in the bulk")
        ax.plot(scales, [mean("packing_fraction", s) for s in scales], "s--", color=colour, mfc="none",
                label=f"{name}, overall")
    finish(fig, ax, path, "friction during the pour / Table 1's", "packing fraction",
           "Densified pour: the five specimens at the paper's size", legend_size=7)


def update_docs(text, png):
    """The table into docs/triaxial.md between its packing markers, the figure into docs/figures."""
    import shutil

    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    replace_between_markers(os.path.join(root, "docs", "triaxial.md"), "packing", text, "studies/packing.sh")
    shutil.copyfile(png, os.path.join(root, "docs", "figures", "packing.png"))


def main():
    args = sys.argv[1:]
    docs = "--docs" in args
    args = [a for a in args if a != "--docs"]
    if len(args) != 1:
        sys.exit(__doc__.splitlines()[-1].strip())
    out = args[0]
    runs, provenance = read(out)
    text = table(runs, provenance)
    with open(os.path.join(out, "packing.md"), "w") as f:
        f.write(text)
    png = os.path.join(out, "packing.png")
    figure(runs, png)
    if docs:
        update_docs(text, png)
    print(f"packing study: {os.path.join(out, 'packing.md')} and packing.png" + (", docs updated" if docs else ""))


if __name__ == "__main__":
    main()
