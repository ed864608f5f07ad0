#!/usr/bin/env bash
# Flights per second of `quadsmc sweep scenarios/paper-robustness.toml --no-plot --threads 1` for
# --lanes 1, 2, 4, 8 and auto, and (given) another quadsmc binary's default, run alternately in
# one script so that every figure sees the same machine; prints the medians and the ratios, and
# checks that every --lanes value wrote the same samples.csv and summary.json.
#   bash bench/lanes_timing.sh [REPS] [SAMPLES] [OTHER_QUADSMC]
# e.g. OTHER_QUADSMC = a build of the main branch before the lanes (docs/performance.md).
set -euo pipefail
cd "$(dirname "$0")/.."
reps=${1:-5}
samples=${2:-200}
other=${3:-}
cli=build/release/app/quadsmc
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
declare -A rates
run() {  # label binary args...
  local label=$1 bin=$2
  shift 2
  rm -rf "$work/$label"
  local line
  line=$("$bin" sweep scenarios/paper-robustness.toml --no-plot --threads 1 \
           --set "sweep.samples=$samples" --out "$work/$label" "$@" | grep 'flights/s')
  rates[$label]+="$(sed -E 's/.*\(([0-9.]+) flights\/s\).*/\1/' <<<"$line") "
}
for ((r = 0; r < reps; ++r)); do
  for l in 1 2 4 8 auto; do run "lanes-$l" "$cli" --lanes "$l"; done
  if [[ -n "$other" ]]; then run other "$other"; fi
done
median() { tr ' ' '\n' <<<"$1" | grep . | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
echo "load: $(cut -d' ' -f1-3 /proc/loadavg); $reps repetitions of $samples samples (x3 flights)"
base=$(median "${rates[lanes-1]}")
for l in 1 2 4 8 auto; do
  m=$(median "${rates[lanes-$l]}")
  printf '%-12s %8s flights/s  %5.2fx lanes 1\n' "--lanes $l" "$m" "$(awk -v a="$m" -v b="$base" 'BEGIN { print a / b }')"
done
if [[ -n "$other" ]]; then
  o=$(median "${rates[other]}")
  a=$(median "${rates[lanes-auto]}")
  printf '%-12s %8s flights/s  (--lanes auto: %.2fx, --lanes 1: %.2fx)\n' "other" "$o" \
    "$(awk -v a="$a" -v b="$o" 'BEGIN { print a / b }')" "$(awk -v a="$base" -v b="$o" 'BEGIN { print a / b }')"
fi
for l in 2 4 8 auto; do
  for f in samples.csv summary.json; do
    cmp -s "$work/lanes-1/$f" "$work/lanes-$l/$f" || { echo "DIFFERENT: --lanes $l $f"; exit 1; }
  done
done
echo "samples.csv and summary.json: identical for every --lanes value"
