#!/usr/bin/env bash
# The long fuzz run of docs/testing.md: every libFuzzer target for N executions (default 1e6) on the same
# seeds as its ctest, one after the other, then a table: executions, wall time, rate, the slowest
# input, peak RSS. Fails if any target fails (a crash, a leak, an input slower than 1 s, > 2 GB).
#   tests/fuzz/fuzz_campaign.sh [BIN_DIR [WORK [RUNS]]]   (defaults: build-asan/bin /tmp/swarm-fuzz 1000000)
# TARGETS="fuzz_measurement" picks some (two campaigns with disjoint TARGETS use both cores). The
# machine must be otherwise idle: -timeout=1 counts wall time, and a starved input looks slow.
set -uo pipefail
cd "$(dirname "$0")/../.."
bin=${1:-build-asan/bin} work=${2:-/tmp/swarm-fuzz} runs=${3:-1000000}
declare -A seeds=(
  [fuzz_locate_line]="lines:scenarios/locate/fy00-fy01-fy04.jsonl"
  [fuzz_scenario]="dir:scenarios dir:bench/scenarios"
  [fuzz_recording]="self:"
  [fuzz_measurement]="self: dir:tests/fuzz/regressions/measurement"
)
for target in ${TARGETS:-}; do
  [[ -n ${seeds[$target]+x} ]] || { echo "fuzz_campaign.sh: no target $target (${!seeds[*]})" >&2; exit 2; }
done
failed=0
rows=()
for target in ${TARGETS:-fuzz_locate_line fuzz_scenario fuzz_recording fuzz_measurement}; do
  start=$EPOCHREALTIME
  # shellcheck disable=SC2086
  if ! tests/fuzz/run_fuzz.sh "$bin/$target" "$work/$target" "runs:$runs" ${seeds[$target]} > "$work-$target.out" 2>&1; then
    failed=1
    tail -20 "$work-$target.out"
  fi
  log=$work/$target/fuzz.log
  stat() { grep -o "^stat::$1: *[0-9.]*" "$log" | awk '{print $2}'; }
  slowest=$(grep -o "Slowest unit: [0-9]* s" "$log" | tail -1 | awk '{print $3}')
  rows+=("$(printf '%-18s %10s %8.0f %8s %10s %8s' "$target" "$(stat number_of_executed_units)" \
    "$(awk -v a="$start" -v b="$EPOCHREALTIME" 'BEGIN { print b - a }')" "$(stat average_exec_per_sec)" \
    "${slowest:-<1}" "$(stat peak_rss_mb)")")
done
printf '%-18s %10s %8s %8s %10s %8s\n' target executions wall_s exec/s slowest_s rss_mb
printf '%s\n' "${rows[@]}"
((failed)) && { echo "a target failed: see $work-*.out and $work/*/artifacts"; exit 1; }
exit 0
