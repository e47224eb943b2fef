#!/bin/bash
# The thread-scaling curve of granulartriax_bench's dense packing (issue 7, target 2): the same
# packing run for STEPS steps on 1, 2, ... threads, interleaved for ROUNDS rounds so that the
# host's load falls on every thread count alike. Prints, per thread count, the median of the
# particle-steps per second and the median over rounds of its ratio to the 1-thread run of the
# same round (on a shared, noisy machine the ratio within a round is the figure to trust).
#
#   bench/thread_scaling.sh PACKING.csv CYLINDER_RADIUS STEPS ROUNDS [THREAD_COUNTS]
#   e.g. bench/thread_scaling.sh build/bench/granulartriax_bench_packing_20000.csv 0.038 1000 7 "1 2"
#
# BENCH=path overrides the benchmark binary (default: build/bench/bench/granulartriax_bench).
set -euo pipefail
if [ $# -lt 4 ]; then
  echo "usage: $0 PACKING.csv CYLINDER_RADIUS STEPS ROUNDS [THREAD_COUNTS, default \"1 2\"]" >&2
  exit 2
fi
packing=$1; radius=$2; steps=$3; rounds=$4; counts=${5:-"1 2"}
bench=${BENCH:-build/bench/bench/granulartriax_bench}
[ -x "$bench" ] || { echo "$0: no benchmark binary at $bench (cmake --preset bench && cmake --build build/bench)" >&2; exit 1; }
[ -r "$packing" ] || { echo "$0: cannot read the packing $packing" >&2; exit 1; }
case " $counts " in *" 1 "*) ;; *) echo "$0: the thread counts must include 1 (the baseline)" >&2; exit 2;; esac

for r in $(seq "$rounds"); do
  for t in $counts; do
    line=$("$bench" --packing="$packing" --cylinder-radius="$radius" --profile-steps="$steps" --threads="$t")
    rate=$(grep -o 'particle_steps_per_second=[0-9]*' <<<"$line" | cut -d= -f2)
    cpu=$(grep -o 'cpu/wall=[0-9.]*' <<<"$line" | cut -d= -f2)
    [ -n "$rate" ] || { echo "$0: no rate in the benchmark's output: $line" >&2; exit 1; }
    echo "$r $t $rate $cpu"
  done
done | python3 -c '
import sys, statistics as st
runs = {}
for line in sys.stdin:
    r, t, rate, cpu = line.split()
    runs.setdefault(int(t), {})[int(r)] = (float(rate) / 1e6, float(cpu))
base = runs[1]
print("threads  median [1e6 particle-steps/s]  median ratio to 1 thread  (per round: rate, cpu/wall)")
for t in sorted(runs):
    rates = [runs[t][r][0] for r in sorted(runs[t])]
    ratios = [runs[t][r][0] / base[r][0] for r in sorted(runs[t])]
    per_round = " ".join("%.2f/%.2f" % runs[t][r] for r in sorted(runs[t]))
    print("%7d  %30.2f  %24.3f  (%s)" % (t, st.median(rates), st.median(ratios), per_round))
'
