#!/usr/bin/env python3
"""Stacks COPIES of a settled packing (granulartriax_bench's CSV: id,x,y,z,radius[,species], metres)
along z, each copy GAP above the top of the one below, for the costs-against-N runs of issue 7
(target 5): the same packing density and contacts per bead at every N, only more of them.

    bench/stack_packing.py IN.csv COPIES OUT.csv [GAP_METRES, default 0.002]

Ids of copy k are the input's plus k times (largest id + 1), so they stay unique. The bottom
layer of each copy above the first hangs GAP above the copy below (in a benchmark's few thousand
steps it falls by nanometres): it lacks the floor contacts of the first copy's bottom layer.
"""
import sys


def main():
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    source, copies, target = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    gap = float(sys.argv[4]) if len(sys.argv) == 5 else 0.002
    if copies < 1:
        sys.exit(f"stack_packing.py: COPIES must be at least 1, got {copies}")
    if not gap > 0:
        sys.exit(f"stack_packing.py: GAP must be positive, got {gap} m")
    header, rows = None, []
    with open(source) as f:
        for number, line in enumerate(f, 1):
            if line.startswith("#") or not line.strip():
                continue
            if header is None:
                header = line.strip().split(",")
                if header[:5] != ["id", "x", "y", "z", "radius"]:
                    sys.exit(f"{source}:{number}: expected the columns id,x,y,z,radius, got {line.strip()}")
                continue
            fields = line.strip().split(",")
            if len(fields) != len(header):
                sys.exit(f"{source}:{number}: {len(fields)} fields, the header has {len(header)}")
            rows.append(fields)
    if not rows:
        sys.exit(f"{source}: no particles")
    z = [float(r[3]) for r in rows]
    radius = [float(r[4]) for r in rows]
    bottom = min(zi - ri for zi, ri in zip(z, radius))
    top = max(zi + ri for zi, ri in zip(z, radius))
    pitch = top - bottom + gap
    id_step = max(int(r[0]) for r in rows) + 1
    with open(target, "w") as out:
        out.write(f"# {copies} copies of {source} stacked along z, {gap} m apart (bench/stack_packing.py)\n")
        out.write(",".join(header) + "\n")
        for k in range(copies):
            for r, zi in zip(rows, z):
                out.write(",".join([str(int(r[0]) + k * id_step), r[1], r[2], repr(zi + k * pitch)] + r[4:]) + "\n")


if __name__ == "__main__":
    main()
