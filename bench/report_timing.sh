#!/usr/bin/env bash
# The cost of the report step, measured as the issue asks: on one machine, in one script, the
# paper's run with --no-plot against the same run with its default output (the interactive
# report.html) and against scripts/run-paper.sh on a warm build (which also draws the PNG
# figures). The three commands alternate, REPEATS times each; the medians and their ratios to
# --no-plot are printed (docs/performance.md, "The interactive report").
# usage: bench/report_timing.sh [REPEATS]   (default 7; needs a built build/release)
set -euo pipefail
cd "$(dirname "$0")/.."
repeats=${1:-7}
cli=./build/release/app/quadsmc
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[ -x "$cli" ] || { echo "report_timing: build first: bash scripts/run-paper.sh --no-plot" >&2; exit 2; }

now() { date +%s.%N; }
declare -A times
run_one() {  # name, command...
  local name=$1 t0 t1 status=0
  shift
  t0=$(now)
  "$@" >/dev/null 2>&1 || status=$?
  t1=$(now)
  # 3: a flight diverged (CSMC in the paper's comparison), every output written.
  if [ "$status" -ne 0 ] && [ "$status" -ne 3 ]; then
    echo "report_timing: '$*' exited with $status" >&2
    exit 1
  fi
  times[$name]+="$(echo "$t1 - $t0" | bc -l) "
}
median() { tr ' ' '\n' | grep -v '^$' | sort -g | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR+1)/2] : (v[NR/2] + v[NR/2+1]) / 2}'; }

bash scripts/run-paper.sh --out "$work/warm" --quiet >/dev/null 2>&1 || true  # warm build, caches
for ((i = 0; i < repeats; i++)); do
  run_one no_plot "$cli" run scenarios/paper.toml --out "$work/a" --quiet --no-plot
  run_one report "$cli" run scenarios/paper.toml --out "$work/b" --quiet
  run_one run_paper bash scripts/run-paper.sh --out "$work/c" --quiet
done
base=$(echo "${times[no_plot]}" | median)
printf "%-44s %8s %8s\n" "command (median of $repeats, $(nproc) CPUs)" "s" "x no-plot"
for name in no_plot report run_paper; do
  m=$(echo "${times[$name]}" | median)
  case $name in
    no_plot) label="quadsmc run scenarios/paper.toml --no-plot" ;;
    report) label="quadsmc run scenarios/paper.toml" ;;
    run_paper) label="bash scripts/run-paper.sh (PNG figures)" ;;
  esac
  printf "%-44s %8.3f %8.2f\n" "$label" "$m" "$(echo "$m / $base" | bc -l)"
done
