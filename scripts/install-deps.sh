#!/usr/bin/env bash
# Installs the Debian 12 packages quadsmc needs, only those that are missing.
# Usage: scripts/install-deps.sh            (build, run, plot and test)
set -euo pipefail

packages=(
  build-essential cmake git pkg-config
  libeigen3-dev libsleef-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev  # library, CLI
  libgtest-dev libgmock-dev libbenchmark-dev libfftw3-dev             # tests and benchmarks
  python3 python3-matplotlib python3-numpy                            # figures and the report
  clang libclang-rt-14-dev                                            # the libFuzzer target
  libpagmo-dev libnlopt-cxx-dev                                       # quadsmc tune's optimisers
  pybind11-dev python3-pytest                                         # the Python module, its tests
  chromium                                                            # report.html's browser test
)
# node and npm install the charting library of report.html (tools/report/package-lock.json).
# NodeSource's nodejs bundles npm and conflicts with Debian's npm: take Debian's only when no
# npm is on PATH.
command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)

# One dpkg-query for every package (one call per package costs half a second); it exits 1
# when a package is unknown to dpkg, which is what the loop below finds out.
installed=" $( (dpkg-query -W -f='${Package}\t${Status}\n' "${packages[@]}" 2>/dev/null || true) |
              awk -F'\t' '$2 == "install ok installed" { printf "%s ", $1 }') "
missing=()
for p in "${packages[@]}"; do
  [[ $installed == *" $p "* ]] || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: every package is present"
else
  echo "install-deps: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The npm packages of tools/report (uPlot, inlined into report.html; playwright-core, the browser
# test's driver), exactly as the lockfile pins them. A stamp of the lockfile skips the step when
# node_modules already matches it.
report_dir="$(cd "$(dirname "$0")/.." && pwd)/tools/report"
stamp="$report_dir/node_modules/.quadsmc-lock"
if ! cmp -s "$report_dir/package-lock.json" "$stamp"; then
  echo "install-deps: npm ci in tools/report"
  npm ci --prefix "$report_dir" --no-audit --no-fund --loglevel=error
  cp "$report_dir/package-lock.json" "$stamp"
fi
