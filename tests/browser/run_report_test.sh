#!/usr/bin/env bash
# Makes the paper's report.html with the CLI, then checks it in headless chromium
# (report_test.mjs). Screenshots: WORKDIR/artifacts/*.png.
# usage: run_report_test.sh QUADSMC_CLI SCENARIO WORKDIR
# Exit 77 (CTest: skipped) when chromium, node or the npm packages are missing.
set -euo pipefail
cli=$1 scenario=$2 work=$3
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
status=0
"$cli" run "$scenario" --out "$work/paper" --quiet || status=$?
# 3: a flight diverged (CSMC in the paper's comparison), every output written.
if [ "$status" -ne 0 ] && [ "$status" -ne 3 ]; then
  echo "quadsmc run exited with $status" >&2
  exit 1
fi
node "$here/report_test.mjs" "$work/paper/report.html" "$work/artifacts"
echo "screenshots: $work/artifacts"
