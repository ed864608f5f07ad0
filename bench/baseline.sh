#!/usr/bin/env bash
# A "before" column: the whole-flight benchmark (flight_bench.cpp, public API only) built against
# the core of an earlier commit with the flags of the bench preset (Release: -O3 -DNDEBUG), then
# run like the suite. docs/performance.md quotes it beside the current build's, measured in one
# run (interleave the two binaries; quote medians of repetitions).
#
#   QUADSMC_BASELINE=<commit> bench/baseline.sh [work-dir] [benchmark options...]
#
# The default commit, 2b5fadd, is the pre-optimisation core of docs/performance.md.
set -euo pipefail
root=$(git -C "$(dirname "$0")" rev-parse --show-toplevel)
commit=${QUADSMC_BASELINE:-2b5fadd}
work=${1:-/tmp/quadsmc_baseline}
shift || true
rm -rf "$work"
mkdir -p "$work/tree"
git -C "$root" archive "$commit" src include | tar -x -C "$work/tree"
sources=()
for concern in common model control integration trajectory disturbance simulation metrics; do
  sources+=("$work"/tree/src/"$concern"/*.cpp)
done
g++ -O3 -DNDEBUG -std=c++20 -I"$work/tree/include" -isystem /usr/include/eigen3 \
    "$root/bench/flight_bench.cpp" "${sources[@]}" \
    -lbenchmark -lbenchmark_main -lfftw3 -lpthread -o "$work/quadsmc_bench_baseline"
"$work/quadsmc_bench_baseline" "$@"
