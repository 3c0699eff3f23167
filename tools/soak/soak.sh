#!/usr/bin/env bash
# soak.sh - make soak (not in CI): the paper's case for STEPS steps (1e7) with
# checkpoints, killed KILLS times (10) at random moments, alternately SIGKILL and
# SIGTERM, and resumed each time (from the last checkpoint; from the start when none was
# written yet); the final series and discs files must be byte-identical to those of an
# uninterrupted run, and demsim verify must say the same of both.
# Usage: bash tools/soak/soak.sh path/to/demsim [OUT]   (env: STEPS, KILLS, SOAK_SEED)
set -u
DEMSIM=${1:?usage: soak.sh path/to/demsim [OUT]}
case $DEMSIM in /*) ;; *) DEMSIM=$PWD/$DEMSIM ;; esac
OUT=${2:-build/soak}
STEPS=${STEPS:-10000000}
KILLS=${KILLS:-10}
RANDOM=${SOAK_SEED:-1}
rm -rf "$OUT" && mkdir -p "$OUT" && cd "$OUT" || exit 2
# dt = 1e-3: the shear phase takes STEPS minus the consolidation (about 1100 steps).
shear=$(awk -v s="$STEPS" 'BEGIN { printf "%.17g", (s - 1200) * 1e-3 }')
KEYS="shear_time=$shear output_every=5000 max_steps=$((STEPS + 10000))"
t0=$(date +%s)
# shellcheck disable=SC2086
"$DEMSIM" run $KEYS series=full.csv discs=full.discs.csv 2>full.err || { echo "soak: the uninterrupted run failed"; cat full.err; exit 1; }
t_full=$(($(date +%s) - t0))
echo "soak: uninterrupted run: $(($(wc -l <full.csv) - 1)) rows in ${t_full} s"
CK="checkpoint=ck checkpoint_every=250000"
kills=0 resumes=0 restarts=0
start() {
  if [ -e ck ]; then "$DEMSIM" resume ck 2>>soak.err & resumes=$((resumes + 1))
  # shellcheck disable=SC2086
  else "$DEMSIM" run $KEYS series=s.csv discs=s.discs.csv $CK 2>>soak.err & restarts=$((restarts + 1)); fi
  pid=$!
}
start
while [ $kills -lt "$KILLS" ]; do
  # A random moment: on average the kills spread over about 60% of the run's length.
  sleep "$(awk -v r=$RANDOM -v t="$t_full" -v k="$KILLS" 'BEGIN { printf "%.2f", 0.1 + (r / 32768.0) * 1.2 * (t + 1) / k }')"
  if ! kill -0 $pid 2>/dev/null; then wait $pid; break; fi  # it finished first
  if [ $((kills % 2)) -eq 0 ]; then sig=KILL; else sig=TERM; fi
  kill -$sig $pid 2>/dev/null
  wait $pid 2>/dev/null; rc=$?
  kills=$((kills + 1))
  echo "soak: kill $kills: SIG$sig, exit $rc, $(($(wc -l <s.csv 2>/dev/null || echo 1) - 1)) rows on disk"
  start
done
wait $pid; rc=$?
while [ $rc -ne 0 ]; do  # the last kill's resume may itself have been the one killed
  start; wait $pid; rc=$?
done
status=0
for f in csv discs.csv; do
  if cmp -s "full.$f" "s.$f"; then echo "soak: $f byte-identical ($(stat -c %s "s.$f") bytes)"
  else echo "soak: FAILED: $f differs from the uninterrupted run's"; status=1; fi
done
v1=$("$DEMSIM" verify full.csv 2>&1); v2=$("$DEMSIM" verify s.csv 2>&1)
echo "soak: verify full.csv: $v1"
echo "soak: verify s.csv:    $v2"
[ "$v1" = "$v2" ] && [ "${v1#identical}" != "$v1" ] || { echo "soak: FAILED: verify"; status=1; }
echo "soak: $kills kills, $resumes resumes, $restarts starts, $(($(date +%s) - t0)) s in all"
exit $status
