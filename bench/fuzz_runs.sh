#!/usr/bin/env bash
# Fuzzes every target of tools/fuzz --list, one after another (niced, one core), until it has
# executed RUNS inputs (default 1,000,000) or MAX_SECONDS passed (default 1800), and writes what
# libFuzzer reported per target to docs/results/fuzz.txt.
#   bench/fuzz_runs.sh [RUNS [MAX_SECONDS [TARGET...]]]
# With TARGETs, only their rows are run and replaced; the others stay as they were.
set -euo pipefail
PLAN3D_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$PLAN3D_ROOT"
runs=${1:-1000000}
max_seconds=${2:-1800}
shift $(( $# < 2 ? $# : 2 ))
out=docs/results/fuzz.txt
mkdir -p docs/results build-fuzz/logs
if [ $# -gt 0 ]; then
  targets=("$@")
else
  mapfile -t targets < <(tools/fuzz --list | awk '{print $1}')
fi
declare -A row
if [ -f "$out" ]; then
  while IFS= read -r line; do
    [[ "$line" =~ ^#|^target ]] && continue
    name=${line%% *}
    [ -n "$name" ] && row[$name]=$line
  done < "$out"
fi
write_results() {
  {
    echo "# libFuzzer runs of plan3d's parsers (bench/fuzz_runs.sh $runs $max_seconds; clang 14,"
    echo "# -fsanitize=fuzzer,address,undefined; seeds tests/fuzz/corpus). Last written $(date -u +%Y-%m-%dT%H:%MZ)"
    echo "# on $(nproc) vCPUs shared with other builds (exec/s are indicative only)."
    printf '%-22s %12s %8s %10s %8s %9s  %s\n' target executions seconds exec/s new_units peak_rss_mb result
    for t in $(tools/fuzz --list | awk '{print $1}'); do
      [ -n "${row[$t]:-}" ] && echo "${row[$t]}"
    done
  } > "$out.tmp"
  mv "$out.tmp" "$out"
}
for t in "${targets[@]}"; do
  log=build-fuzz/logs/$t.log
  echo "fuzzing $t ..." >&2
  start=$(date +%s)
  status=ok
  tools/fuzz "$t" "$max_seconds" -runs="$runs" >"$log" 2>&1 || status=FAILED
  seconds=$(( $(date +%s) - start ))
  stat() { grep -m1 "^stat::$1:" "$log" | awk '{print $2}'; }
  execs=$(stat number_of_executed_units)
  if [ "$status" = ok ] && [ "${execs:-0}" -lt "$runs" ]; then status="stopped at ${max_seconds}s"; fi
  if [ "$status" = FAILED ]; then
    crash=$(grep -m1 -o "Test unit written to [^ ]*" "$log" | awk '{print $5}')
    status="FAILED ${crash:-see $log}"
  fi
  row[$t]=$(printf '%-22s %12s %8s %10s %8s %9s  %s' "$t" "${execs:-?}" "$seconds" "$(stat average_exec_per_sec)" \
    "$(stat new_units_added)" "$(stat peak_rss_mb)" "$status")
  echo "${row[$t]}" >&2
  write_results  # after each target: an interrupted campaign keeps what it ran
done
cat "$out"
