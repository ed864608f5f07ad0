#!/usr/bin/env bash
# The test job: install what is missing, build the Debug+ASan/UBSan and Release presets, and run
# the whole test suite under both (the Python plot tests, which drive the CLI, under Release only:
# CMakePresets.json).
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh
for preset in debug-asan release; do
  echo "=== ${preset}: configure and build"
  cmake --preset "${preset}" >/dev/null
  cmake --build --preset "${preset}"
  echo "=== ${preset}: test"
  ctest --preset "${preset}" -j2
done
