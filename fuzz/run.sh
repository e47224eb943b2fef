#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Runs every fuzz target for SECONDS seconds each on a copy of its seed corpus (the seeds in the
# repository are not modified) and fails on any crash, sanitizer report, timeout (5 s per input)
# or memory blow-up (2 GB). Crashing inputs are kept in $GRANULARTRIAX_FUZZ_WORK/artifacts/.
#   usage: fuzz/run.sh [SECONDS [TARGET...]]        (default 30 s, every target that is built)
#   SECONDS = 0 replays each seed corpus once without mutating it (deterministic: what CI runs).
# The targets are looked for in $GRANULARTRIAX_FUZZ_BIN (default build/fuzz/fuzz, the `fuzz` preset).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
seconds="${1:-30}"
shift || true
bin="${GRANULARTRIAX_FUZZ_BIN:-$here/../build/fuzz/fuzz}"
work="${GRANULARTRIAX_FUZZ_WORK:-$(dirname "$bin")/fuzz-work}"
targets=("$@")
if ((${#targets[@]} == 0)); then
  for d in "$here"/corpus/*/; do
    t="$(basename "$d")"
    [ -x "$bin/fuzz_$t" ] && targets+=("$t")
  done
fi
if ((${#targets[@]} == 0)); then
  echo "fuzz/run.sh: no fuzz target in $bin (build the fuzz preset first)" >&2
  exit 1
fi
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
failed=()
for t in "${targets[@]}"; do
  exe="$bin/fuzz_$t"
  [ -x "$exe" ] || { echo "fuzz/run.sh: $exe not built" >&2; failed+=("$t"); continue; }
  corpus="$work/corpus/$t"
  artifacts="$work/artifacts/$t/"
  rm -rf "$corpus" && mkdir -p "$corpus" "$artifacts"
  cp "$here/corpus/$t"/* "$corpus"/
  dict=()
  [ -f "$here/dict/$t.dict" ] && dict=(-dict="$here/dict/$t.dict")
  budget=(-max_total_time="$seconds")
  ((seconds == 0)) && budget=(-runs=0)
  echo "== fuzz_$t: $( ((seconds == 0)) && echo "its seed corpus" || echo "${seconds} s")"
  if "$exe" "${dict[@]}" "${budget[@]}" -timeout=5 -rss_limit_mb=2048 -max_len=4096 \
       -print_final_stats=1 -artifact_prefix="$artifacts" "$corpus" >"$work/$t.log" 2>&1; then
    grep -E "^stat::number_of_executed_units|^#[0-9]+.*DONE" "$work/$t.log" | tail -n 2 || true
  else
    tail -n 40 "$work/$t.log"
    echo "== fuzz_$t FAILED: input in $artifacts, log in $work/$t.log" >&2
    failed+=("$t")
  fi
done
if ((${#failed[@]})); then
  echo "fuzz/run.sh: findings in: ${failed[*]}" >&2
  exit 1
fi
echo "== fuzz/run.sh: ${#targets[@]} targets, $( ((seconds == 0)) && echo "their seed corpora" || echo "${seconds} s each"), no finding"
