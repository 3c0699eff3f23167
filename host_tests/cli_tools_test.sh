#!/usr/bin/env bash
# cli_tools_test.sh - demsim in the tools a user already has: make run as a pure CSV,
# analyze as a table on a terminal and CSV in a pipe.
# Usage: bash host_tests/cli_tools_test.sh ./build/demsim
# Prints one line per check and finally "cli_tools: N passed, M failed".
set -u
REPO=$(cd "$(dirname "$0")/.." && pwd)
. "$(dirname "$0")/cli_lib.sh" cli_tools "${1:-}"
BUILD_DIR=$(dirname "$DEMSIM")

# ---- make run > out.csv is a CSV ------------------------------------------------------------
make -s -C "$REPO" BUILD="$BUILD_DIR" run >run.csv 2>run.err; rc=$?
"$DEMSIM" run >direct.csv 2>/dev/null
if [ $rc -eq 0 ] && [ "$(head -c 5 run.csv)" = "step," ] && cmp -s run.csv direct.csv; then
  ok "make run > out.csv: only the CSV (the same bytes as demsim run)"
else bad "make run > out.csv: only the CSV (the same bytes as demsim run)" "rc=$rc $(head -c 100 run.csv)"; fi

# ---- analyze: a table on a terminal, CSV in a pipe ----------------------------------------------
"$DEMSIM" run exp=paper-u0.05 shear_time=3 series=a.csv 2>/dev/null
"$DEMSIM" analyze a.csv >piped.txt 2>&1
"$DEMSIM" analyze a.csv format=csv >csv.txt 2>&1
if [ "$(wc -l <piped.txt)" = 2 ] && cmp -s piped.txt csv.txt && head -n 1 piped.txt | grep -q '^n_rows,t_start,'; then
  ok "analyze in a pipe: the CSV (header and one row), as format=csv"
else bad "analyze in a pipe: the CSV (header and one row), as format=csv" "$(head -c 200 piped.txt)"; fi
if command -v script >/dev/null 2>&1; then
  script -qc "'$DEMSIM' analyze a.csv" /dev/null | tr -d '\r' >tty.txt
  cols=$(head -n 1 csv.txt | tr ',' '\n' | wc -l)
  if [ "$(wc -l <tty.txt)" = "$cols" ] && grep -Eq '^quiet_fraction +[0-9.]+' tty.txt; then
    ok "analyze on a terminal: one figure a line ($cols lines, 6 significant digits)"
  else bad "analyze on a terminal: one figure a line" "$(head -c 200 tty.txt)"; fi
else
  ok "analyze on a terminal: (script(1) absent; format=table below)"
fi
"$DEMSIM" analyze a.csv output=drops format=table >drops.txt 2>&1
"$DEMSIM" analyze a.csv output=drops format=csv >drops.csv 2>&1
if [ "$(wc -l <drops.txt)" = "$(wc -l <drops.csv)" ] && head -n 1 drops.txt | grep -Eq '^drop +start +end'; then
  ok "analyze output=drops format=table: aligned columns, a line per drop"
else bad "analyze output=drops format=table: aligned columns, a line per drop" "$(head -c 200 drops.txt)"; fi

# ---- frames (vtk=, dump=) continue across a resume ------------------------------------------
SHORT='shear_time=0.05 output_every=50 rest_max_time=0.5 compact_speed=5'
"$DEMSIM" run $SHORT dump=full.dump vtk=fullv series=fs.csv 2>/dev/null
"$DEMSIM" run $SHORT dump=r.dump vtk=rv series=rs.csv checkpoint=ck max_steps=700 >/dev/null 2>&1; rc1=$?
"$DEMSIM" resume ck max_steps=10000000 >/dev/null 2>&1; rc2=$?
if [ $rc1 = 1 ] && [ $rc2 = 0 ] && cmp -s full.dump r.dump && diff -r fullv rv >/dev/null && [ -s rv/run.pvd ]; then
  ok "vtk= and dump= after a resume: the files of the uninterrupted run ($(ls rv | wc -l) files)"
else bad "vtk= and dump= after a resume: the files of the uninterrupted run" "rc=$rc1/$rc2"; fi
mkdir -p notadir_parent && touch afile
"$DEMSIM" run $SHORT vtk=afile series=x.csv >/dev/null 2>x.err; rc=$?
if [ $rc = 2 ] && grep -q "not a directory" x.err && [ ! -e x.csv ]; then ok "vtk= a file: refused before any output"
else bad "vtk= a file: refused before any output" "rc=$rc $(head -c 200 x.err)"; fi

# ---- demsim sweep: a 2 x 2 x 2 grid, -j 2, killed and restarted ----------------------------------
GRID='exp=paper-u0.05 shear_time=250 output_every=100 U=0.05,0.5 seed=1:2 friction_law=coulomb,rate_capped'
"$DEMSIM" sweep -j 2 out=sw $GRID >/dev/null 2>sw1.err &
pid=$!
# Up to a minute for two runs to finish: a sanitized build on a loaded machine took more
# than the 6 s this allowed before (the kill then found one run done).
for _ in $(seq 3000); do [ "$(ls sw/*/done 2>/dev/null | wc -l)" -ge 2 ] && break; sleep 0.02; done
kill -TERM $pid; wait $pid; rc1=$?
first=$(ls sw/*/done 2>/dev/null | wc -l)
stamps=$(for f in sw/*/done; do stat -c '%n %Y.%y' "${f%done}series.csv"; done)
"$DEMSIM" sweep -j 2 out=sw $GRID >/dev/null 2>sw2.err; rc2=$?
again=$(for f in $(echo "$stamps" | cut -d' ' -f1); do stat -c '%n %Y.%y' "$f"; done)
rows=$(($(wc -l <sw/summary.csv) - 1))
if [ $rc1 = 143 ] && [ "$first" -ge 2 ] && [ "$first" -lt 8 ] && [ $rc2 = 0 ] && [ $rows = 8 ] &&
   grep -q "($first skipped as finished" sw2.err && [ "$stamps" = "$again" ] &&
   head -n 1 sw/summary.csv | grep -q '^run,U,seed,friction_law,status,n_rows,' &&
   [ "$(cut -d, -f5 sw/summary.csv | grep -c '^ok$')" = 8 ]; then
  ok "sweep -j 2 of 2 x 2 x 2: SIGTERM (exit 143, $first finished), restarted: only the other $((8 - first)) run, 8 summary rows"
else bad "sweep -j 2 of 2 x 2 x 2, killed and restarted" "rc=$rc1/$rc2 first=$first rows=$rows $(tail -c 300 sw2.err)"; fi
v=$("$DEMSIM" verify sw/0006/series.csv 2>&1)
if [ "${v#identical}" != "$v" ] && grep -qx 'U=0.5' sw/0006/series.csv.run && grep -qx 'friction_law=rate_capped' sw/0006/series.csv.run; then
  ok "each sweep run is a replayable series with its sidecar ($v)"
else bad "each sweep run is a replayable series with its sidecar" "$v"; fi
"$DEMSIM" sweep out=bad U=0.05,x >/dev/null 2>bad.err; rc=$?
if [ $rc = 2 ] && grep -q "run 0002" bad.err && [ ! -e bad ]; then ok "sweep: a bad value in any run is refused before any run starts"
else bad "sweep: a bad value in any run is refused before any run starts" "rc=$rc $(head -c 200 bad.err)"; fi

# ---- demsim export-lammps: the deck, from the shear start and from a checkpoint ---------------------
# (The LAMMPS runs themselves: tools/lammps_export/check.py, in make test when lmp is present.)
"$DEMSIM" export-lammps deck exp=paper-sign-u5 steps=100 >/dev/null 2>deck.err; rc=$?
step0=$(head -n 1 deck/in.demsim | sed -n 's/.*from step \([0-9]*\)$/\1/p')
if [ $rc = 0 ] && [ -n "$step0" ] && grep -q "^demsim: export-lammps: 58 discs at step $step0 (shear)" deck.err && grep -q '^58 atoms$' deck/data.demsim &&
   [ "$(($(wc -l <deck/state.csv) - 1))" = 58 ] && grep -q '^run  *100$' deck/in.demsim &&
   grep -Eq 'not carried over: the tangential history: [1-9][0-9]* of [1-9][0-9]* contacts' deck.err &&
   grep -q 'not carried over: cv_rot = 10' deck.err && grep -q '^#   - cv_rot = 10' deck/in.demsim &&
   grep -q 'yplane 3 NULL shear x 5$' deck/in.demsim; then
  ok "export-lammps: the deck at the shear start, what it cannot carry in its header and on stderr"
else bad "export-lammps: the deck at the shear start" "rc=$rc $(head -c 300 deck.err)"; fi
"$DEMSIM" run exp=paper-sign-u5 shear_time=0.05 checkpoint=ck.bin >/dev/null 2>&1
"$DEMSIM" export-lammps deck2 from=ck.bin >/dev/null 2>deck2.err; rc2=$?
[ -e deck2 ] && rc2="$rc2, deck2 made"
"$DEMSIM" export-lammps deck2 from=ck.bin steps=20 >/dev/null 2>deck2.err; rc=$?
if [ $rc2 = 2 ] && [ $rc = 0 ] && head -n 1 deck2/in.demsim | grep -q "from step $((step0 + 50))\$" &&
   ! cmp -s deck/data.demsim deck2/data.demsim && grep -q '^run  *20$' deck2/in.demsim; then
  ok "export-lammps from=CHECKPOINT: the state where the checkpoint left it (its shear over: steps=N asked for)"
else bad "export-lammps from=CHECKPOINT" "rc=$rc2/$rc $(head -c 300 deck2.err)"; fi
# Before the shear (at=now) the deck still shears, and says what it skipped; unequal
# masses go into an atomfile read by one set command.
"$DEMSIM" export-lammps deck4 exp=poly-lognormal at=now steps=10 >/dev/null 2>deck4.err; rc=$?
if [ $rc = 0 ] && grep -q 'shear x -0.5$' deck4/in.demsim && grep -q 'compact phase: the state is exported before the shear' deck4.err &&
   grep -q '^set  *group all mass v_m$' deck4/in.demsim && [ "$(sed -n 2p deck4/masses.demsim)" = "$(grep -c '' deck4/state.csv | awk '{print $1 - 1}')" ]; then
  ok "export-lammps at=now: the deck shears the state at once, the masses as a LAMMPS atomfile"
else bad "export-lammps at=now" "rc=$rc $(head -c 300 deck4.err)"; fi
fails=0
: >afile
for args in "afile" "deck3 nosuch=1" "deck3 from=ck.bin U=1" "deck3 series=x.csv" "deck3 at=later" "deck3 from=nosuch.bin" \
            "deck3 from=ck.bin at=now" "deck3 exp=paper-sign-u5 integrator=euler" "deck3 exp=paper-sign-u5 steps=2147483648"; do
  # shellcheck disable=SC2086
  "$DEMSIM" export-lammps $args >/dev/null 2>e.err; rc=$?
  if [ $rc = 0 ] || [ ! -s e.err ] || [ -e deck3 ]; then fails=$((fails + 1)); echo "  export-lammps $args: rc=$rc $(head -c 200 e.err)"; fi
done
if [ $fails = 0 ]; then ok "export-lammps: a file for DIR, unknown keys, keys or at= with from=, outputs, a bad at=, a missing checkpoint, Euler, a run LAMMPS cannot take: refused, no deck"
else bad "export-lammps: bad arguments refused" "$fails"; fi

# ---- threads=T: the same bytes, faster ---------------------------------------------------------
# 1200 discs in a periodic box: several chunks a stage (the kernel's chunks are >= 256).
TH='periodic_x=1 box0=80 box1=70 shear_time=0.2 rest_max_time=0.2 compact_speed=5 output_every=20'
fails=0
# shellcheck disable=SC2086
"$DEMSIM" run $TH series=t1.csv discs=t1.d.csv checkpoint=t1.ck >/dev/null 2>t1.err || fails=$((fails + 1))
for t in 2 3; do
  # shellcheck disable=SC2086
  "$DEMSIM" run $TH threads=$t series=t$t.csv discs=t$t.d.csv checkpoint=t$t.ck >/dev/null 2>t$t.err || fails=$((fails + 1))
  cmp -s t1.csv t$t.csv && cmp -s t1.d.csv t$t.d.csv || fails=$((fails + 1))
  # The sidecars differ only in the file names: threads is not recorded.
  [ "$(sed "s/t$t\./t1./" t$t.csv.run | diff - t1.csv.run)" = "" ] || fails=$((fails + 1))
done
n=$(awk -F, 'NR == 2 { print $4 }' t1.csv)
if [ $fails = 0 ] && [ "${n:-0}" -gt 900 ]; then ok "threads=2, threads=3: the series and discs of threads=1, byte for byte ($n discs), threads not in the sidecar"
else bad "threads=2, threads=3: the same bytes as threads=1" "fails=$fails n=$n $(head -c 200 t2.err)"; fi
fails=0
for a in threads=0 threads=65 threads=x; do
  # shellcheck disable=SC2086
  "$DEMSIM" run $TH $a series=tb.csv >/dev/null 2>tb.err; rc=$?
  if [ $rc != 2 ] || ! grep -q threads tb.err || [ -e tb.csv ]; then fails=$((fails + 1)); echo "  $a: rc=$rc $(head -c 200 tb.err)"; fi
done
# A resume on two threads continues the one-thread run's files to the same bytes.
"$DEMSIM" run $TH series=tr.csv checkpoint=tr.ck checkpoint_every=100 max_steps=300 >/dev/null 2>&1
"$DEMSIM" resume tr.ck threads=2 max_steps=10000000 >/dev/null 2>tr.err || true
if [ $fails = 0 ] && cmp -s tr.csv t1.csv; then ok "threads=0, 65, x refused (exit 2, nothing written); resume tr.ck threads=2 finishes to threads=1's bytes"
else bad "threads: refusals and resume" "fails=$fails $(head -c 200 tr.err)"; fi

cli_finish
