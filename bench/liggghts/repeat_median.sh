#!/usr/bin/env bash
# repeat_median.sh PACKING.csv CYLINDER_RADIUS_M [STEPS] [REPEATS]
#
# Calls run_liggghts.sh REPEATS times (default 3) and prints every result line,
# the cpu/wall ratio of each liggghts process (a contention indicator: < 0.9
# means another process took CPU time away from LIGGGHTS), and finally one
# line with the median:
#   liggghts-median N=<atoms> steps=<steps> runs=<k> seconds=<median loop time> particle_steps_per_second=<median>
#
# With MIN_CPU_RATIO=0.9 (say), disturbed runs are discarded and repeated,
# up to 4*REPEATS attempts in total.
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
[[ $# -ge 2 && $# -le 4 ]] || { echo "usage: $0 PACKING.csv CYLINDER_RADIUS_M [STEPS] [REPEATS]" >&2; exit 2; }
PACKING=$1; RCYL=$2; STEPS=${3:-2000}; REPEATS=${4:-3}
MIN_CPU_RATIO=${MIN_CPU_RATIO:-0}

results=()
attempts=0
while (( ${#results[@]} < REPEATS && attempts < 4 * REPEATS )); do
    attempts=$((attempts + 1))
    err=$(mktemp)
    line=$("$HERE/run_liggghts.sh" "$PACKING" "$RCYL" "$STEPS" 2>"$err") || { cat "$err" >&2; rm -f "$err"; exit 1; }
    ratio=$(sed -n 's/.*cpu\/wall \([0-9.]*\).*/\1/p' "$err")
    load=$(sed -n 's/^load average before the run: \([0-9.]*\).*/\1/p' "$err")
    rm -f "$err"
    ratio=${ratio:-NA}   # not reported for timed runs shorter than 0.5 s: accept those
    if [[ $ratio == NA ]] || awk -v r="$ratio" -v m="$MIN_CPU_RATIO" 'BEGIN{exit !(r + 0 >= m + 0)}'; then
        echo "$line  cpu/wall=$ratio load1=$load"
        results+=("$line")
    else
        echo "$line  cpu/wall=$ratio load1=$load  (discarded: cpu/wall < $MIN_CPU_RATIO)"
    fi
done
(( ${#results[@]} > 0 )) || { echo "error: no undisturbed run" >&2; exit 1; }
printf '%s\n' "${results[@]}" | awk '
{ for (i = 2; i <= NF; i++) { split($i, kv, "="); v[kv[1]] = kv[2] }
  n = v["N"]; st = v["steps"]; k++; s[k] = v["seconds"] + 0; p[k] = v["particle_steps_per_second"] + 0 }
function median(a, m,   i, j, t) {
    for (i = 2; i <= m; i++) { t = a[i]; for (j = i - 1; j >= 1 && a[j] > t; j--) a[j + 1] = a[j]; a[j + 1] = t }
    return (m % 2) ? a[(m + 1) / 2] : 0.5 * (a[m / 2] + a[m / 2 + 1]) }
END { printf "liggghts-median N=%s steps=%s runs=%d seconds=%.6g particle_steps_per_second=%.0f\n",
      n, st, k, median(s, k), median(p, k) }'
