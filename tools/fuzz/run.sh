#!/usr/bin/env bash
# run.sh - runs each fuzz target for SECONDS (make fuzz): the committed seeds
# (tools/fuzz/corpus/TARGET) and the corpus grown so far (BUILD/corpus/TARGET, where new
# inputs go); a crash, a sanitizer report, a timeout or a broken promise leaves its input
# in BUILD/crashes/ and fails. Prints runs, time and corpus size per target.
# Usage: bash tools/fuzz/run.sh BUILD SECONDS TARGET...
set -u
BUILD=${1:?usage: run.sh BUILD SECONDS TARGET...}
SECONDS_EACH=${2:?usage: run.sh BUILD SECONDS TARGET...}
shift 2
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$BUILD/crashes"
status=0
printf '%-18s %10s %8s %8s  %s\n' target runs seconds corpus result
for t in "$@"; do
  bin="$BUILD/fuzz/fuzz_$t"
  mkdir -p "$BUILD/corpus/$t"
  log="$BUILD/fuzz_$t.log"
  start=$(date +%s)
  "$bin" -max_total_time="$SECONDS_EACH" -timeout=20 -rss_limit_mb=4096 -print_final_stats=1 \
    -artifact_prefix="$BUILD/crashes/$t-" "$BUILD/corpus/$t" "$here/corpus/$t" >"$log" 2>&1
  rc=$?
  took=$(($(date +%s) - start))
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  corpus=$(find "$BUILD/corpus/$t" "$here/corpus/$t" -type f | wc -l)
  if [ $rc -eq 0 ]; then result=ok; else result="FAILED (exit $rc; see $log)"; status=1; fi
  printf '%-18s %10s %8s %8s  %s\n' "$t" "${runs:-?}" "$took" "$corpus" "$result"
  if [ $rc -ne 0 ]; then grep -E "ERROR|SUMMARY|broken promise|runtime error" "$log" | head -n 5; fi
done
exit $status
