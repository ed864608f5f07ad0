#!/usr/bin/env bash
# Installs the Debian 12 packages quadsmc needs, only those that are missing.
# Usage: scripts/install-deps.sh            (build, run, plot and test)
set -euo pipefail

packages=(
  build-essential cmake git pkg-config
  libeigen3-dev libfftw3-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev  # library, CLI
  libgtest-dev libgmock-dev libbenchmark-dev                          # tests and benchmarks
  python3 python3-matplotlib python3-numpy                            # figures and the report
  clang libclang-rt-14-dev                                            # the libFuzzer target
  libpagmo-dev libnlopt-cxx-dev                                       # quadsmc tune's optimisers
  pybind11-dev python3-pytest                                         # the Python module, its tests
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: every package is present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
