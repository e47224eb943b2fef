#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# compare_liggghts.sh PACKING.csv CYLINDER_RADIUS_M [LIGGGHTS_STEPS] [REPEATS]
#
# Runs granulartriax_bench and LIGGGHTS 3.8 (bench/liggghts/run_liggghts.sh) on one core on the
# same snapshot (floor z = 0, cylinder of the given radius, dt = 3.0e-7 s, Hertz-Mindlin with
# restitution damping and constant-torque rolling friction, gravity), REPEATS times each
# (default 3), interleaved: ours, [baseline,] LIGGGHTS, ours, ... Every run prints one line with
# its particle-steps/s and its cpu/wall ratio (< 0.9: the run shared its core with other load).
# At the end: the median of each code and the ratios.
#
# Environment:
#   BENCH=path       granulartriax_bench to measure (default: build/bench/bench/granulartriax_bench)
#   BASELINE=path    a second granulartriax_bench (e.g. built from an older commit), measured in
#                    the same interleaved rounds; its median and the speed-up are printed too
#   CORE=k           the CPU every run is pinned to (taskset; default: the last one). The cores
#                    of a shared host need not run alike: on the 2-core machine of bench/README.md
#                    one core runs our benchmark 20 % slower than the other, so runs left to
#                    the scheduler fall on either and a ratio of medians is a lottery. CORE= (empty)
#                    leaves the choice to the scheduler.
#
# Both codes warm up for 200 steps first; the figures count only the timed steps (granulartriax:
# at least 3 s of steps, Google Benchmark's MinTime; LIGGGHTS: LIGGGHTS_STEPS steps, default 2000).
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
[[ $# -ge 2 && $# -le 4 ]] || { echo "usage: $0 PACKING.csv CYLINDER_RADIUS_M [LIGGGHTS_STEPS] [REPEATS]" >&2; exit 2; }
PACKING=$1; RCYL=$2; STEPS=${3:-2000}; REPEATS=${4:-3}
BENCH=${BENCH:-$HERE/../build/bench/bench/granulartriax_bench}
BASELINE=${BASELINE:-}
CORE=${CORE-$(($(nproc) - 1))}
PIN=()
[[ -z $CORE ]] || PIN=(taskset -c "$CORE")
PY=/usr/bin/python3
[[ -x $BENCH ]] || { echo "error: $BENCH not found (cmake --preset bench && cmake --build build/bench --target granulartriax_bench)" >&2; exit 2; }
[[ -z $BASELINE || -x $BASELINE ]] || { echo "error: BASELINE=$BASELINE is not executable" >&2; exit 2; }

# One granulartriax run: prints "<label> N=.. steps=.. seconds=.. particle_steps_per_second=.. cpu/wall=..".
run_ours() {
    local label=$1 exe=$2 json
    json=$(mktemp)
    OMP_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE "${PIN[@]}" "$exe" --packing="$PACKING" --cylinder-radius="$RCYL" \
        --benchmark_filter='^dense_packing/.*/threads:1(/|$)' \
        --benchmark_format=json --benchmark_out="$json" --benchmark_out_format=json >/dev/null 2>&1 \
        || { echo "error: $exe failed" >&2; rm -f "$json"; exit 1; }
    "$PY" - "$json" "$label" <<'EOF'
import json, sys
b = [x for x in json.load(open(sys.argv[1]))["benchmarks"] if x.get("run_type", "iteration") == "iteration"][-1]
scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
step = b["real_time"] * scale  # wall time of one step [s]
n = int(b["N"])
print(f"{sys.argv[2]} N={n} steps={b['iterations']} seconds={step * b['iterations']:.6g} "
      f"particle_steps_per_second={n / step:.0f} cpu/wall={b['cpu_time'] / b['real_time']:.2f} "
      f"contacts_per_particle={b.get('contacts_per_particle', 0):.2f} rebuilds={b.get('rebuilds', 0):.0f}")
EOF
    rm -f "$json"
}

run_liggghts() {
    local err line ratio
    err=$(mktemp)
    line=$("${PIN[@]}" "$HERE/liggghts/run_liggghts.sh" "$PACKING" "$RCYL" "$STEPS" 2>"$err") || { cat "$err" >&2; rm -f "$err"; exit 1; }
    ratio=$(sed -n 's/.*cpu\/wall \([0-9.]*\).*/\1/p' "$err")
    rm -f "$err"
    echo "$line cpu/wall=${ratio:-NA}"
}

echo "# $(date -u +%FT%TZ) load average $(cut -d' ' -f1-3 /proc/loadavg) packing $PACKING cylinder $RCYL m core ${CORE:-any}"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
for ((k = 1; k <= REPEATS; k++)); do
    run_ours granulartriax "$BENCH" | tee -a "$log"
    [[ -z $BASELINE ]] || run_ours baseline "$BASELINE" | tee -a "$log"
    run_liggghts | tee -a "$log"
done
awk '
{ for (i = 2; i <= NF; i++) { split($i, kv, "="); v[kv[1]] = kv[2] }
  c = $1; k[c]++; p[c, k[c]] = v["particle_steps_per_second"] + 0; r[c] = r[c] " " v["cpu/wall"]; n[c] = v["N"] }
function median(c,   a, m, i, j, t) {
    m = k[c]; for (i = 1; i <= m; i++) a[i] = p[c, i]
    for (i = 2; i <= m; i++) { t = a[i]; for (j = i - 1; j >= 1 && a[j] > t; j--) a[j + 1] = a[j]; a[j + 1] = t }
    return (m % 2) ? a[(m + 1) / 2] : 0.5 * (a[m / 2] + a[m / 2 + 1]) }
END {
    for (c in k) { med[c] = median(c); printf "median %s N=%s runs=%d particle_steps_per_second=%.4g cpu/wall:%s\n", c, n[c], k[c], med[c], r[c] }
    printf "ratio granulartriax/liggghts = %.2f\n", med["granulartriax"] / med["liggghts"]
    if ("baseline" in k) {
        printf "ratio baseline/liggghts = %.2f\n", med["baseline"] / med["liggghts"]
        printf "speed-up granulartriax/baseline = %.2f\n", med["granulartriax"] / med["baseline"]
    }
}' "$log"
