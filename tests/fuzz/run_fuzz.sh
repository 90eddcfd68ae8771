#!/usr/bin/env bash
# Runs one libFuzzer target for SECONDS (or, given runs:N, for N executions) on a fresh corpus grown
# from its seeds; fails on a crash, a leak, an input slower than 1 s or above 2 GB (libFuzzer exits
# non-zero and leaves the input in WORK).
#   run_fuzz.sh TARGET WORK SECONDS|runs:N SEED...
# A SEED is dir:DIR (its files), lines:FILE (each line one input) or self: (the target writes its
# own, SWARM_FUZZ_SEED_DIR). Long run: tests/fuzz/run_fuzz.sh build-fuzz/bin/fuzz_scenario /tmp/f 3600 dir:scenarios
set -euo pipefail
target=$1 work=$2 seconds=$3
shift 3
rm -rf "$work"
mkdir -p "$work/corpus" "$work/seeds" "$work/artifacts"
n=0
for seed in "$@"; do
  case $seed in
    dir:*) for f in "${seed#dir:}"/*; do [[ -f $f ]] && cp "$f" "$work/seeds/$((n++))"; done ;;
    lines:*) while IFS= read -r line; do printf '%s' "$line" > "$work/seeds/$((n++))"; done < "${seed#lines:}" ;;
    self:) SWARM_FUZZ_SEED_DIR=$work/seeds "$target" -runs=0 "$work/seeds" > /dev/null 2>&1 ;;
    *) echo "run_fuzz.sh: unknown seed $seed" >&2; exit 2 ;;
  esac
done
if [[ $seconds == runs:* ]]; then budget=(-runs="${seconds#runs:}"); else budget=(-max_total_time="$seconds"); fi
echo "run_fuzz.sh: $(basename "$target"): $(ls "$work/seeds" | wc -l) seeds, ${budget[*]}"
"$target" "${budget[@]}" -timeout=1 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$work/artifacts/" "$work/corpus" "$work/seeds" > "$work/fuzz.log" 2>&1 || { tail -60 "$work/fuzz.log"; exit 1; }
grep -E '^(stat::|Done|#[0-9]+ +DONE)' "$work/fuzz.log" || tail -5 "$work/fuzz.log"
