#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The convergence study behind the main job's numerical accelerations (docs/convergence.md): one
# paper-size specimen (SPECIMEN, default mono5) at the main job's settings (the base: confine
# ramp RAMP s, shear rate scale RATE, time-step fraction FRACTION) on seeds 1-3, which give the
# spread between realisations, and seed 1 at half and twice the rate scale and the ramp time and
# at two smaller time-step fractions, each from the same consolidated specimen as seed 1's base.
# Table 1's stiffness throughout (no stiffness scaling). Each run is a `granulartriax run` in
# OUT/NAME on one thread, JOBS at a time, longest first; run again, the study resumes every run
# from its checkpoint and skips the finished ones (a run that failed on its physics and left
# checkpoints fails again: remove its folder). Then `report` on each run and
# studies/convergence_table.py writes OUT/convergence.md and OUT/convergence.png (with --docs, into
# docs/convergence.md and docs/figures/convergence.png).
#
#   bash studies/convergence.sh [OUT] [TOOL] [--docs]   (--docs only as the third argument)
#       (defaults: build/studies/convergence, the main preset's tool; JOBS=2)
set -euo pipefail
self=$(realpath "$0")
out=$(realpath -m "${1:-$(dirname "$self")/../build/studies/convergence}")
tool=$(realpath -m "${2:-$(dirname "$self")/../build/main/tools/granulartriax}")
docs=${3:-}
cd "$(dirname "$self")/.."
specimen=${SPECIMEN:-mono5}
ramp=${RAMP:-0.2}
rate=${RATE:-500}
fraction=${FRACTION:-0.4}
jobs=${JOBS:-2}
[ -x "$tool" ] || { echo "studies/convergence.sh: no tool at $tool (cmake --workflow --preset main)" >&2; exit 1; }
mkdir -p "$out"

# The settings every run shares: the paper's size, one thread, the paper-size preset's overlap
# limit, above what the membrane folding under its clamped top ring reaches late in the stroke
# (0.53 in seed 2's base run; docs/triaxial.md). The limit stops a run; below it the trajectory
# does not depend on it.
common=(--specimen "$specimen" --size paper --set threads=1 --set checks.max_overlap=0.6)

# NAME SEED RAMP RATE FRACTION, longest first (steps grow with ramp + stroke / rate and 1 / fraction).
number() { python3 -c "print('%g' % ($1))"; }
half_rate=$(number "$rate / 2")
twice_rate=$(number "$rate * 2")
half_ramp=$(number "$ramp / 2")
twice_ramp=$(number "$ramp * 2")
runs="fraction_0.2 1 $ramp $rate 0.2
rate_$half_rate 1 $ramp $half_rate $fraction
ramp_$twice_ramp 1 $twice_ramp $rate $fraction
fraction_0.3 1 $ramp $rate 0.3
base_seed2 2 $ramp $rate $fraction
base_seed3 3 $ramp $rate $fraction
base_seed1 1 $ramp $rate $fraction
ramp_$half_ramp 1 $half_ramp $rate $fraction
rate_$twice_rate 1 $ramp $twice_rate $fraction"

finished() { [ -f "$1/run_summary.toml" ] && grep -q '^last_stage = "shear"' "$1/run_summary.toml"; }

# The pours: one consolidated specimen per seed, shared by that seed's runs.
pour() {  # SEED
  local dir="$out/pour_seed$1"
  [ -f "$dir/run_summary.toml" ] && grep -q '^last_stage = "consolidate"' "$dir/run_summary.toml" && return
  "$tool" run "${common[@]}" --set specimen.seed="$1" --until consolidate --output "$dir" --overwrite \
    > "$dir.log" 2>&1 || { echo "studies/convergence.sh: the pour of seed $1 failed; see $dir.log" >&2; exit 1; }
  echo "pour, seed $1: done"
}

one() {  # NAME SEED RAMP RATE FRACTION
  local dir="$out/$1"
  if finished "$dir" && [ -f "$dir/pressure_evolution.csv" ] && [ -f "$dir/strain.csv" ]; then return; fi
  if finished "$dir"; then
    :  # finished, its report not yet made
  elif compgen -G "$dir/checkpoints/*.gtxc" > /dev/null; then
    "$tool" run --resume "$dir" --checkpoint-minutes 5 >> "$dir.log" 2>&1
  else
    "$tool" run "${common[@]}" --output "$dir" --overwrite --checkpoint-minutes 5 \
      --set specimen.seed="$2" --set "specimen.consolidated='$out/pour_seed$2/consolidated.csv'" \
      --set confine.ramp_time="$3" --set shear.rate_scale="$4" --set time.time_step_fraction="$5" \
      > "$dir.log" 2>&1
  fi || { echo "studies/convergence.sh: run $1 failed; see $dir.log" >&2; return 1; }
  "$tool" report "$dir" --no-figures > "$dir.report.log" 2>&1 ||
    { echo "studies/convergence.sh: the report of $1 failed; see $dir.report.log" >&2; return 1; }
  echo "$1: done"
}

if [ "${CONVERGENCE_ONE:-}" = 1 ]; then  # one queue entry (xargs below)
  shift 3 2> /dev/null || true
  one "$@"
  exit
fi

for seed in 1 2 3; do pour "$seed" & done
wait
for seed in 1 2 3; do [ -f "$out/pour_seed$seed/consolidated.csv" ] || exit 1; done
echo "$runs" | CONVERGENCE_ONE=1 xargs -P "$jobs" -L 1 bash "$self" "$out" "$tool" - || status=$?
python=${PYTHON:-/usr/bin/python3}
[ -x "$python" ] || python=python3
# The docs only from a whole study: a table with runs missing would pass for it.
[ "${status:-0}" = 0 ] || docs=
"$python" studies/convergence_table.py "$out" --base "$ramp" "$rate" "$fraction" ${docs:+--docs}
exit "${status:-0}"
