#!/usr/bin/env bash
# cli_hardening_test.sh - demsim against inputs a user or an attacker may give it: boxes
# too large to fill, outputs that are devices, symlinks, pipes or directories, Ctrl-C and
# SIGTERM during a run, exploded runs, inputs that are directories or endless, huge
# fields, runs that cannot end within max_steps, and make with an absolute BUILD.
# Usage: bash host_tests/cli_hardening_test.sh ./build/demsim
# Prints one line per check and finally "cli_hardening: N passed, M failed".
set -u
REPO=$(cd "$(dirname "$0")/.." && pwd)
. "$(dirname "$0")/cli_lib.sh" cli_hardening "${1:-}"

# rc and stderr of a command with a time limit (124: it did not end).
run_limited() { timeout "$1" "${@:2}" >out.txt 2>err.txt; echo $?; }

# ---- 1. a box too large for any world: refused, not a segfault --------------------------------
for b in 1e10 1e20 1e300; do
  rc=$(run_limited 20 "$DEMSIM" run box0=$b)
  if [ "$rc" = 2 ] && grep -q "more than a world can hold" err.txt && [ ! -s out.txt ]; then
    ok "box0=$b: exit 2, the room it needs named, nothing on stdout"
  else bad "box0=$b: exit 2, the room it needs named, nothing on stdout" "rc=$rc $(head -c 200 err.txt)"; fi
done

# ---- 3. outputs only to what they can be ---------------------------------------------------------
SHORT='shear_time=0.05 output_every=50 rest_max_time=0.5 compact_speed=5'
ln -s /dev/null nul
ln -s "$TMP/elsewhere" dangling
mkdir adir
mkfifo fifo
for target in nul dangling adir fifo; do
  rc=$(run_limited 20 "$DEMSIM" run $SHORT series=s.csv checkpoint=$target)
  kind=$(stat -c %F "$target" 2>/dev/null || echo gone)
  if [ "$rc" = 2 ] && [ ! -e s.csv ] && [ ! -e "$target.tmp" ] && [ ! -e elsewhere ] &&
     { [ -L "$target" ] || [ -d "$target" ] || [ -p "$target" ]; }; then
    ok "checkpoint=$target ($kind): refused before any output, left as it was"
  else bad "checkpoint=$target ($kind): refused before any output, left as it was" "rc=$rc now $kind; $(head -c 200 err.txt)"; fi
done
# A time series into a device or a pipe: no sidecar beside it.
rc=$(run_limited 20 "$DEMSIM" run $SHORT series=nul)
if [ "$rc" = 0 ] && [ ! -e nul.run ] && [ -L nul ]; then ok "series= a symlink to /dev/null: runs, no nul.run sidecar"
else bad "series= a symlink to /dev/null: runs, no nul.run sidecar" "rc=$rc $(ls)"; fi
cat fifo >from_fifo.csv &
rc=$(run_limited 20 "$DEMSIM" run $SHORT series=fifo)
wait
if [ "$rc" = 0 ] && [ ! -e fifo.run ] && [ "$(head -c 5 from_fifo.csv)" = "step," ]; then
  ok "series= a named pipe: the rows go through it, no fifo.run sidecar"
else bad "series= a named pipe: the rows go through it, no fifo.run sidecar" "rc=$rc"; fi
rc=$(run_limited 20 "$DEMSIM" run $SHORT series=s.csv discs=adir)
if [ "$rc" = 2 ] && grep -q "is a directory" err.txt && [ ! -e s.csv ]; then ok "discs= a directory: refused, nothing written"
else bad "discs= a directory: refused, nothing written" "rc=$rc $(head -c 200 err.txt)"; fi
rc=$(run_limited 20 "$DEMSIM" run $SHORT series=s.csv discs=nul checkpoint=ck)
if [ "$rc" = 2 ] && grep -q "regular files" err.txt && [ ! -e ck ]; then ok "checkpoint= with an output into a device: refused (a resume could not continue it)"
else bad "checkpoint= with an output into a device: refused (a resume could not continue it)" "rc=$rc $(head -c 200 err.txt)"; fi
ln -s "$TMP/elsewhere" s2.csv.run
rc=$(run_limited 20 "$DEMSIM" run $SHORT series=s2.csv)
if [ "$rc" = 2 ] && [ -L s2.csv.run ] && [ ! -e elsewhere ]; then ok "a symlink where the sidecar goes: refused, not replaced"
else bad "a symlink where the sidecar goes: refused, not replaced" "rc=$rc $(head -c 200 err.txt)"; fi

# ---- 5. SIGINT and SIGTERM: whole rows, a checkpoint, exit 130/143, resume byte for byte -----------
LONG='shear_time=800 output_every=1000'
"$DEMSIM" run $LONG series=full.csv discs=full.d.csv >/dev/null 2>&1
# Whole rows: every line has the header's field count and the file ends with a newline.
whole_rows() {
  [ -s "$1" ] && [ "$(tail -c 1 "$1" | od -An -c | tr -d ' ')" = '\n' ] &&
    awk -F, 'NR == 1 { n = NF; next } NF != n { bad = 1 } END { exit bad }' "$1"
}
for sig in INT TERM; do
  want=130; [ $sig = TERM ] && want=143
  rm -f i.csv i.d.csv ck
  "$DEMSIM" run $LONG series=i.csv discs=i.d.csv checkpoint=ck checkpoint_every=200000 >/dev/null 2>i.err &
  pid=$!
  for _ in $(seq 200); do [ "$(stat -c %s i.csv 2>/dev/null || echo 0)" -gt 200000 ] && break; sleep 0.02; done
  kill -$sig $pid
  wait $pid; rc=$?
  rows=$(($(wc -l <i.csv) - 1)); all=$(($(wc -l <full.csv) - 1))
  if [ $rc = $want ] && whole_rows i.csv && whole_rows i.d.csv && grep -q "demsim resume ck" i.err &&
     [ $rows -gt 0 ] && [ $rows -lt $all ]; then
    ok "SIG$sig: exit $want, whole rows only ($rows of $all), a checkpoint and the line to resume"
  else bad "SIG$sig: exit $want, whole rows only ($rows of $all), a checkpoint and the line to resume" "rc=$rc $(head -c 300 i.err)"; fi
  "$DEMSIM" resume ck >/dev/null 2>r.err; rc=$?
  if [ $rc = 0 ] && cmp -s i.csv full.csv && cmp -s i.d.csv full.d.csv; then
    ok "SIG$sig, then demsim resume: both files byte-identical to the uninterrupted run's"
  else bad "SIG$sig, then demsim resume: both files byte-identical to the uninterrupted run's" "rc=$rc $(head -c 300 r.err)"; fi
done
v1=$("$DEMSIM" verify full.csv 2>/dev/null); v2=$("$DEMSIM" verify i.csv 2>/dev/null)
if [ -n "$v1" ] && [ "$v1" = "$v2" ] && [ "${v1#identical}" != "$v1" ]; then ok "verify: the resumed series replays as the uninterrupted one ($v1)"
else bad "verify: the resumed series replays as the uninterrupted one" "$v1 / $v2"; fi
# Without checkpoint=: still whole rows and 130, and the message says it cannot resume.
rm -f j.csv
"$DEMSIM" run $LONG series=j.csv >/dev/null 2>j.err &
pid=$!
for _ in $(seq 200); do [ "$(stat -c %s j.csv 2>/dev/null || echo 0)" -gt 200000 ] && break; sleep 0.02; done
kill -INT $pid; wait $pid; rc=$?
if [ $rc = 130 ] && whole_rows j.csv && grep -q "cannot be resumed" j.err; then ok "SIGINT without checkpoint=: exit 130, whole rows, says it cannot be resumed"
else bad "SIGINT without checkpoint=: exit 130, whole rows, says it cannot be resumed" "rc=$rc $(head -c 300 j.err)"; fi

# ---- 6. an exploded run fails, its outputs kept -------------------------------------------------
rc=$(run_limited 60 "$DEMSIM" run dt=1e10 series=x.csv)
if [ "$rc" = 1 ] && grep -q "overlap exceeded a disc radius" err.txt && whole_rows x.csv && [ "$(wc -l <x.csv)" -gt 1 ]; then
  ok "dt=1e10: exit 1, says the overlap passed a radius, the rows kept"
else bad "dt=1e10: exit 1, says the overlap passed a radius, the rows kept" "rc=$rc $(head -c 300 err.txt)"; fi
# Soft discs (cn=10) squeezed beyond a radius by the compaction: stopped, or with
# on_deep_overlap=warn run to the end with a warning.
rc=$(run_limited 60 "$DEMSIM" run cn=10 shear_time=1 series=x2.csv)
if [ "$rc" = 1 ] && grep -q "stopped at step" err.txt && whole_rows x2.csv; then ok "cn=10: stopped where an overlap passed a radius (exit 1)"
else bad "cn=10: stopped where an overlap passed a radius (exit 1)" "rc=$rc $(head -c 300 err.txt)"; fi
rc=$(run_limited 60 "$DEMSIM" run cn=10 shear_time=1 on_deep_overlap=warn series=x3.csv)
if [ "$rc" = 0 ] && grep -q "warning: an overlap exceeded" err.txt && [ "$(wc -l <x3.csv)" -gt "$(wc -l <x2.csv)" ]; then
  ok "cn=10 on_deep_overlap=warn: the run goes on to its end (exit 0, a warning)"
else bad "cn=10 on_deep_overlap=warn: the run goes on to its end (exit 0, a warning)" "rc=$rc $(head -c 300 err.txt)"; fi

# ---- 7. errors that say what is wrong, before any output ----------------------------------------
rc=$(run_limited 20 "$DEMSIM" run radius=0.001 series=t.csv)
if [ "$rc" = 2 ] && grep -q "near pairs" err.txt && [ ! -e t.csv ]; then ok "radius=0.001: exit 2 before any output, naming the near pairs it would need"
else bad "radius=0.001: exit 2 before any output, naming the near pairs it would need" "rc=$rc $(head -c 300 err.txt)"; fi
rc=$(run_limited 20 "$DEMSIM" run init=adir)
if [ "$rc" = 2 ] && grep -q "is a directory" err.txt; then ok "init= a directory: 'is a directory'"
else bad "init= a directory: 'is a directory'" "rc=$rc $(head -c 300 err.txt)"; fi
rc=$(run_limited 20 "$DEMSIM" run init=/dev/zero)
if [ "$rc" = 2 ] && grep -q "NUL byte" err.txt; then ok "init=/dev/zero: refused at once (not a text file)"
else bad "init=/dev/zero: refused at once (not a text file)" "rc=$rc $(head -c 300 err.txt)"; fi
# (A command-line argument holds at most 128 KiB: the 10 MB value comes in an .exp file.)
big=$(head -c 10485760 /dev/zero | tr '\0' 7)
rc=$(run_limited 20 "$DEMSIM" run "radius=${big:0:100000}")
n=$(wc -c <err.txt)
if [ "$rc" = 2 ] && [ "$n" -lt 400 ] && grep -q "100000 characters" err.txt; then ok "a 100 kB argument: the message quotes its start and its length ($n bytes)"
else bad "a 100 kB argument: the message quotes its start and its length" "rc=$rc, $n bytes"; fi
printf 'radius=%s\n' "$big" >big.exp
rc=$(run_limited 20 "$DEMSIM" run exp=big.exp)
n=$(wc -c <err.txt)
if [ "$rc" = 2 ] && [ "$n" -lt 400 ] && grep -q "10485760 characters" err.txt; then ok "a 10 MB value in an .exp file: a short message ($n bytes)"
else bad "a 10 MB value in an .exp file: a short message" "rc=$rc, $n bytes"; fi
printf 'x,y,r\n1,1,%s\n' "$big" >bigfield.csv
rc=$(run_limited 20 "$DEMSIM" run init=bigfield.csv)
n=$(wc -c <err.txt)
if [ "$rc" = 2 ] && [ "$n" -lt 400 ]; then ok "a 10 MB field in init=: a short message ($n bytes)"
else bad "a 10 MB field in init=: a short message" "rc=$rc, $n bytes"; fi

# ---- 8. make with an absolute BUILD -------------------------------------------------------------
cmd=$(make -s -n -C "$REPO" BUILD="$TMP/b" run 2>/dev/null | grep ' run$' | tail -n 1)
if [ "$cmd" = "$TMP/b/demsim run" ]; then ok "make BUILD=/abs run runs /abs/demsim"
else bad "make BUILD=/abs run runs /abs/demsim" "'$cmd'"; fi

# ---- 9. runs that cannot end within max_steps: refused before they start -------------------------
for kv in shear_time=1e30 dt=1e-300; do
  rc=$(run_limited 20 "$DEMSIM" run $kv series=m.csv)
  if [ "$rc" = 2 ] && grep -q "more than max_steps" err.txt && [ ! -e m.csv ]; then ok "$kv: refused at once (more steps than max_steps)"
  else bad "$kv: refused at once (more steps than max_steps)" "rc=$rc $(head -c 300 err.txt)"; fi
done

# ---- found by make fuzz (tools/fuzz) ----------------------------------------------------------
rc=$(run_limited 20 "$DEMSIM" run exp)
if [ "$rc" = 2 ] && grep -q "malformed argument 'exp'" err.txt; then ok "a bare 'exp': a malformed argument (exit 2), not an exception"
else bad "a bare 'exp': a malformed argument (exit 2), not an exception" "rc=$rc $(head -c 300 err.txt)"; fi

cli_finish
