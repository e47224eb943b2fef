#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The packing study behind the paper-size presets' densification (docs/triaxial.md, "Packing"):
# the five specimens poured and consolidated (`paper --size paper --until consolidate`) at
# consolidate.pour_friction_scale 1 (Table 1), 0.35 (the presets') and 0.1 (nearly frictionless: a
# frictionless pour need not come to rest within consolidate.max_time), three
# seeds at 0.35 and one at the others, then studies/packing_table.py writes OUT/packing.md (the
# packing fractions, overall and in the bulk, and the stresses the pour leaves, with the commit)
# and OUT/packing.png, and copies both into docs/ (docs/triaxial.md, docs/figures/packing.png).
# About 15 minutes on 2 cores.
#
#   bash studies/packing.sh [OUT] [TOOL]     (defaults: build/studies/packing, the main preset's tool)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/studies/packing}
tool=${2:-build/main/tools/granulartriax}
[ -x "$tool" ] || { echo "studies/packing.sh: no tool at $tool (cmake --workflow --preset main)" >&2; exit 1; }
mkdir -p "$out"
pour() {  # SCALE SEED
  local dir="$out/scale_$1/seed_$2"
  mkdir -p "$out/scale_$1"
  # Done by an earlier call when its summary has no failed specimen (`paper` run again would
  # also skip the finished ones and retry the rest).
  if [ -f "$dir/summary.csv" ] && ! grep -q ',failed$' "$dir/summary.csv"; then return; fi
  "$tool" paper --size paper --until consolidate --jobs 2 --output "$dir" \
    --set consolidate.pour_friction_scale="$1" --set specimen.seed="$2" > "$dir.log" 2>&1 ||
    { echo "studies/packing.sh: the pour at scale $1, seed $2 failed; see $dir.log" >&2; exit 1; }
  echo "scale $1, seed $2: done"
}
for seed in 1 2 3; do pour 0.35 "$seed"; done
pour 1 1
pour 0.1 1
# Debian's python3, with python3-matplotlib (tools/install-debian-deps.sh), not whatever comes first on PATH.
python=${PYTHON:-/usr/bin/python3}
[ -x "$python" ] || python=python3
"$python" studies/packing_table.py "$out" --docs
