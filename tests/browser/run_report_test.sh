#!/usr/bin/env bash
# Makes three report.html pages with the CLI, then checks them in headless chromium
# (report_test.mjs): the paper's run, a small sweep (16 samples of 4 s flights) and a small tuning
# (20 evaluations per controller of 4 s flights), each under a second to compute.
# Screenshots: WORKDIR/artifacts/<kind>-*.png.
# usage: run_report_test.sh QUADSMC_CLI SCENARIO WORKDIR SWEEP_SCENARIO TUNE_SCENARIO
# Exit 77 (CTest: skipped) when chromium, node or the npm packages are missing.
set -euo pipefail
cli=$1 scenario=$2 work=$3 sweep=$4 tune=$5
here=$(cd "$(dirname "$0")" && pwd)
modules=$here/../../tools/report/node_modules
chromium=${QUADSMC_CHROMIUM:-/usr/bin/chromium}

skip() {
  echo "skipped: $1 (bash scripts/install-deps.sh installs it)"
  exit 77
}
[ -x "$chromium" ] || skip "no browser at $chromium: apt-get install chromium"
command -v node >/dev/null || skip "no node: apt-get install nodejs npm"
[ -f "$modules/playwright-core/package.json" ] && [ -f "$modules/uplot/dist/uPlot.iife.min.js" ] ||
  skip "tools/report/node_modules incomplete: npm ci --prefix tools/report"

rm -rf "$work"
mkdir -p "$work"
run_cli() {  # 3: a flight diverged (CSMC in the paper's comparison), every output written
  local status=0
  "$cli" "$@" --quiet || status=$?
  if [ "$status" -ne 0 ] && [ "$status" -ne 3 ]; then
    echo "quadsmc $1 exited with $status" >&2
    exit 1
  fi
}
run_cli run "$scenario" --out "$work/paper"
run_cli sweep "$sweep" --out "$work/sweep"
run_cli tune "$tune" --out "$work/tune" --set tune.budget=20 --set simulation.duration=4.0 \
  --set disturbance.onset=2.0
node "$here/report_test.mjs" "$work/artifacts" run:"$work/paper/report.html" \
  sweep:"$work/sweep/report.html" tune:"$work/tune/report.html"
echo "screenshots: $work/artifacts"
