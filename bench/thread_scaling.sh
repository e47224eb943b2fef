#!/bin/bash
# The thread-scaling curve of granulartriax_bench's dense packing (issue 7, target 2): the same
# packing run for STEPS steps on 1, 2, ... threads, interleaved for ROUNDS rounds so that the
# host's load falls on every thread count alike. The 1-thread run is made once on each core
# (taskset): the cores of a shared host need not run alike (on the machine of bench/README.md
# one is 20 % slower), and a run with T threads uses them all. Prints, per thread count, the
# median of the particle-steps per second and the median over rounds of its ratio to the
# fastest core's 1-thread run of the same round (the conservative figure) and to the mean of
# the cores' 1-thread runs.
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

cores=$(nproc)
run() {  # run LABEL THREADS [taskset prefix...]
  local label=$1 t=$2 line rate cpu
  shift 2
  line=$("$@" "$bench" --packing="$packing" --cylinder-radius="$radius" --profile-steps="$steps" --threads="$t")
  rate=$(grep -o 'particle_steps_per_second=[0-9]*' <<<"$line" | cut -d= -f2)
  cpu=$(grep -o 'cpu/wall=[0-9.]*' <<<"$line" | cut -d= -f2)
  [ -n "$rate" ] || { echo "$0: no rate in the benchmark's output: $line" >&2; exit 1; }
  echo "$r $label $t $rate $cpu"
}
for r in $(seq "$rounds"); do
  for t in $counts; do
    if [ "$t" = 1 ]; then
      for c in $(seq 0 $((cores - 1))); do run "core$c" 1 taskset -c "$c"; done
    else
      run all "$t"
    fi
  done
done | python3 -c '
import sys, statistics as st
ones, runs = {}, {}
for line in sys.stdin:
    r, label, t, rate, cpu = line.split()
    r, t, rate = int(r), int(t), float(rate) / 1e6
    if t == 1:
        ones.setdefault(r, {})[label] = rate
        runs.setdefault("1 (" + label + ")", {})[r] = (rate, float(cpu))
    else:
        runs.setdefault(str(t), {})[r] = (rate, float(cpu))
best = {r: max(v.values()) for r, v in ones.items()}
mean = {r: st.mean(v.values()) for r, v in ones.items()}
print("threads      median [1e6 particle-steps/s]  ratio to fastest core  to mean core  (per round: rate/cpu-per-wall)")
for key in sorted(runs, key=lambda k: (int(k.split()[0]), k)):
    rs = sorted(runs[key])
    rates = [runs[key][r][0] for r in rs]
    to_best = st.median([runs[key][r][0] / best[r] for r in rs])
    to_mean = st.median([runs[key][r][0] / mean[r] for r in rs])
    per_round = " ".join("%.2f/%.2f" % runs[key][r] for r in rs)
    print("%-12s %30.2f  %21.3f  %12.3f  (%s)" % (key, st.median(rates), to_best, to_mean, per_round))
'
