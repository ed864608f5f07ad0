#!/usr/bin/env bash
# The main job: install what is missing, build (Release), run the paper's comparison.
# Writes out/paper/ (CSV time series, metrics, manifest, the interactive report.html, report.md and
# the PNG figures in out/paper/figures/). Extra arguments go to `quadsmc run` (e.g. --no-plot,
# --out DIR, --formats png,pdf,svg: the last --formats wins).
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh
# Configure once: a build re-runs CMake by itself when a CMakeLists.txt changes. Again when no
# plotting Python was found last time (install-deps may just have installed it).
if ! grep -qE '^QUADSMC_PLOT_PYTHON:FILEPATH=.+' build/release/CMakeCache.txt 2>/dev/null; then
  cmake --preset release >/dev/null
fi
cmake --build --preset release --target quadsmc_cli
# quadsmc exits 3 when a flight diverged, all outputs still written. In the paper's comparison
# that is the expected result (CSMC with the Table 2 gains leaves the position bound at 48.02 s,
# as docs/model.md §12 predicts), so the job itself succeeded: say so and exit 0. Any other failure
# (exit 1 or 2: nothing or not everything written) is the job's failure.
status=0
./build/release/app/quadsmc run scenarios/paper.toml --formats png "$@" || status=$?
if [ "$status" -eq 3 ]; then
  echo "run-paper: a flight diverged (reported above, its data kept): a result of the comparison," \
       "not a failure of the job; the outputs are complete."
  exit 0
fi
exit "$status"
