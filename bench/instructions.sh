#!/usr/bin/env bash
# Instructions per paper flight, counted by valgrind's callgrind: unlike time, the count does not
# depend on what else the machine is doing, so it compares two versions of the step loop exactly.
# Counts Simulation::Execute (the 12,000 steps: controller, ODE3, log, online metrics) of one
# flight per controller, and the share spent inside glibc's libm and libmvec (docs/performance.md).
#
#   bench/instructions.sh [path/to/quadsmc_bench]     (default build/bench/bench/quadsmc_bench)
set -euo pipefail
root=$(git -C "$(dirname "$0")" rev-parse --show-toplevel)
bench=${1:-$root/build/bench/bench/quadsmc_bench}
command -v valgrind >/dev/null || { echo "instructions.sh: valgrind is not installed" >&2; exit 2; }
[ -x "$bench" ] || { echo "instructions.sh: $bench: not built (cmake --build --preset bench)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '%-8s %-6s %14s %10s %14s %8s\n' law log instructions per_step libm_per_step libm
for law in 0 1 2; do
  for log in 1 0; do
    out="$work/cg.$law.$log"
    # The flight's steps from the benchmark's own counters (CSMC stops at 48.02 s).
    steps=$(valgrind --tool=callgrind --callgrind-out-file="$out" \
        --toggle-collect='quadsmc::Simulation::Execute()' "$bench" \
        --benchmark_filter="PaperFlight/law:$law/log:$log\$" --benchmark_min_time=0.0001 \
        --benchmark_format=json 2>/dev/null |
        /usr/bin/python3 -c 'import json, sys; b = json.load(sys.stdin)["benchmarks"][0]
print(round(b["steps_per_s"] / b["items_per_second"]))')
    callgrind_annotate "$out" 2>/dev/null | awk -v law="$law" -v withlog="$log" -v steps="$steps" '
      /PROGRAM TOTALS/ { gsub(",", "", $1); total = $1 }
      /math\/|libm\.so|libmvec|svml/ { gsub(",", "", $1); libm += $1 }
      END {
        name = law == 0 ? "csmc" : law == 1 ? "sosmc" : "asosmc"
        printf "%-8s %-6s %14d %10.0f %14.0f %7.1f%%\n", name, withlog ? "yes" : "no", total,
               total / steps, libm / steps, 100 * libm / total
      }'
  done
done
