#!/usr/bin/env bash
# cli_test.sh - checks of the demsim command line. Usage: bash host_tests/cli_test.sh ./build/demsim
# Prints one line per check and finally "cli: N passed, M failed"; exits 1 on any failure.
set -u
DEMSIM=${1:?usage: cli_test.sh path/to/demsim}
case $DEMSIM in /*) ;; *) DEMSIM=$PWD/$DEMSIM ;; esac
TMP=$(mktemp -d "${TMPDIR:-/tmp}/cli_test.XXXXXX") || exit 1
trap 'rm -rf "$TMP"' EXIT
cd "$TMP" || exit 1

passed=0
failed=0
ok()  { echo "ok   $1"; passed=$((passed + 1)); }
bad() { echo "FAIL $1${2:+: $2}"; failed=$((failed + 1)); }

HEADER='step,t,phase,n_discs,n_contacts,n_wall_contacts,n_sliding,kinetic_energy,max_speed,wall_left_x,wall_right_x,wall_bottom_y,wall_top_y,fx_left,fy_left,fx_right,fy_right,fx_bottom,fy_bottom,fx_top,fy_top'
DISCS_HEADER='step,t,id,x,y,theta,vx,vy,omega,r'
KEYS='seed U dt cn cs ck cv cv_rot box0 box1 radius mass inertia rsa_failures compact_speed
      rest_speed rest_max_time shear_time periodic_x output_every integrator normal_law lever
      skin cell_size init discs max_steps'
SHORT='shear_time=0.05 output_every=50 rest_max_time=0.5 compact_speed=5'

# csv_shape FILE NCOLS: every line has NCOLS comma-separated fields.
csv_shape() { awk -F, -v n="$2" 'NF != n { print FILENAME ":" NR ": " NF " fields"; bad = 1; exit }
                                 END { exit bad }' "$1"; }
# phase_order FILE: the phase column (3) never goes back in compact -> rest -> shear;
# prints the distinct phases in order of appearance.
phase_order() { awk -F, 'NR > 1 { r = ($3 == "compact") ? 1 : ($3 == "rest") ? 2 : ($3 == "shear") ? 3 : 99
                                  if (r == 99 || r < last) { print "bad phase " $3 " at line " NR; exit 1 }
                                  if (r != last) printf "%s ", $3; last = r }' "$1"; }
# only_warnings FILE: stderr holds nothing but "demsim: warning:" lines.
only_warnings() { ! grep -qv '^demsim: warning: ' "$1"; }

# ---- help -------------------------------------------------------------------------------
"$DEMSIM" help >help.out 2>help.err; rc=$?
missing=""
for k in $KEYS; do grep -Eq "^ +$k=" help.out || missing="$missing $k"; done
if [ $rc -eq 0 ] && [ -z "$missing" ]; then ok "help lists every key"; else bad "help lists every key" "rc=$rc missing:$missing"; fi
"$DEMSIM" --help >help2.out 2>/dev/null; rc=$?
if [ $rc -eq 0 ] && cmp -s help.out help2.out; then ok "--help is help"; else bad "--help is help" "rc=$rc"; fi
"$DEMSIM" >none.out 2>none.err; rc=$?
if [ $rc -eq 2 ] && [ ! -s none.out ] && grep -q usage none.err; then ok "no subcommand: usage, exit 2"; else bad "no subcommand: usage, exit 2" "rc=$rc"; fi

# ---- short run ----------------------------------------------------------------------------
"$DEMSIM" run $SHORT discs=discs.csv >run.csv 2>run.err; rc=$?
if [ $rc -eq 0 ]; then ok "short run exits 0"; else bad "short run exits 0" "rc=$rc: $(head -c 300 run.err)"; fi
if [ "$(head -n 1 run.csv)" = "$HEADER" ] && [ "$(grep -c '^step,' run.csv)" = 1 ]; then
  ok "series header"; else bad "series header" "$(head -n 1 run.csv)"; fi
if msg=$(csv_shape run.csv 21) && [ "$(wc -l <run.csv)" -gt 3 ]; then ok "every series row has 21 fields"; else bad "every series row has 21 fields" "$msg"; fi
order=$(phase_order run.csv)
if [ $? -eq 0 ] && [ "$order" = "compact rest shear " ]; then ok "phases compact -> rest -> shear"; else bad "phases compact -> rest -> shear" "$order"; fi
steps=$(awk -F, 'NR == 2 { first = $1 } NR > 1 { if (prev != "" && $1 <= prev) bad = 1; prev = $1
                 if ($1 % 50 != 0) off++ } END { print first, off + 0, bad + 0 }' run.csv)
if [ "$steps" = "0 0 0" ] || [ "$steps" = "0 1 0" ]; then ok "rows at step 0, every 50 steps and the last step"; else bad "rows at step 0, every 50 steps and the last step" "$steps"; fi
if only_warnings run.err; then ok "stderr (not a terminal): warnings only"; else bad "stderr (not a terminal): warnings only" "$(head -c 300 run.err)"; fi

# ---- discs=FILE ---------------------------------------------------------------------------
if [ "$(head -n 1 discs.csv 2>/dev/null)" = "$DISCS_HEADER" ]; then ok "discs header"; else bad "discs header"; fi
if msg=$(csv_shape discs.csv 10); then ok "every discs row has 10 fields"; else bad "every discs row has 10 fields" "$msg"; fi
# For every series row: the discs file has n_discs rows of that step, ids 0..n-1 in order.
msg=$(awk -F, 'BEGIN { cur = "none" }
               FNR == 1 { next }
               NR == FNR { n[$1] = $4; order[++rows] = $1; next }
               { if ($1 != cur) { if (cur != "none" && got != n[cur]) { print "step " cur ": " got " rows"; exit 1 }
                                  if ($1 != order[++k]) { print "unexpected step " $1; exit 1 }
                                  cur = $1; got = 0 }
                 if ($3 != got) { print "step " cur ": id " $3 " at position " got; exit 1 }
                 got++ }
               END { if (got != n[cur] || k != rows) { print "rows " k "/" rows ", last step " got "/" n[cur]; exit 1 } }' run.csv discs.csv)
if [ $? -eq 0 ] && [ "$(awk -F, 'NR == 2 { print $4 }' run.csv)" -gt 0 ]; then ok "discs: n_discs rows per output step"; else bad "discs: n_discs rows per output step" "$msg"; fi

# ---- determinism --------------------------------------------------------------------------
"$DEMSIM" run $SHORT >run2.csv 2>/dev/null
if cmp -s run.csv run2.csv; then ok "same arguments, byte-identical stdout"; else bad "same arguments, byte-identical stdout"; fi
"$DEMSIM" run $SHORT seed=2 >run3.csv 2>/dev/null
if ! cmp -s run.csv run3.csv; then ok "another seed, another run"; else bad "another seed, another run"; fi

# ---- periodic x ---------------------------------------------------------------------------
"$DEMSIM" run $SHORT periodic_x=1 >per.csv 2>per.err; rc=$?
order=$(phase_order per.csv)
if [ $rc -eq 0 ] && csv_shape per.csv 21 >/dev/null && [ "$order" = "compact rest shear " ]; then
  ok "periodic_x=1 runs"; else bad "periodic_x=1 runs" "rc=$rc $order $(head -c 200 per.err)"; fi

# ---- bad arguments: exit 2, empty stdout, the key named, no output file --------------------
expect_usage() {  # name word-in-message args...
  local name=$1 word=$2; shift 2
  rm -f err_discs.csv
  "$DEMSIM" run "$@" discs=err_discs.csv >err.out 2>err.err; local rc=$?
  if [ $rc -eq 2 ] && [ ! -s err.out ] && [ ! -e err_discs.csv ] && grep -qF -- "$word" err.err; then
    ok "$name: exit 2, names $word"
  else
    bad "$name: exit 2, names $word" "rc=$rc stdout=$(wc -c <err.out)B stderr=$(head -c 200 err.err)"
  fi
}
expect_usage "unknown key" "foo" foo=1
expect_usage "malformed argument" "U5" U5
expect_usage "non-numeric value" "U" U=abc
expect_usage "NaN" "dt" dt=nan
expect_usage "negative radius" "radius" radius=-1
expect_usage "unknown enum word" "integrator" integrator=foo
expect_usage "fractional integer" "output_every" output_every=1.5
expect_usage "zero output_every" "output_every" output_every=0
expect_usage "key given twice" "seed" seed=1 seed=2
expect_usage "box1 > box0" "box1" box1=30
expect_usage "missing init file" "init" init=does_not_exist.csv

# ---- init=FILE ------------------------------------------------------------------------------
cat >init.csv <<'CSV'
y, x, r, vx
1, 1, 1, 0
1, 3, 1, 0.5
3, 2, 1, 0
CSV
"$DEMSIM" run init=init.csv box0=6 box1=6 shear_time=0.05 output_every=10 rest_max_time=0.2 \
  discs=init_discs.csv >init.out 2>init.err; rc=$?
first=$(awk -F, 'NR == 2 { print $3 "," $4 }' init.out)
order=$(phase_order init.out)
if [ $rc -eq 0 ] && [ "$first" = "rest,3" ] && [ "$order" = "rest shear " ]; then
  ok "init=FILE, box1=box0: starts at rest, 3 discs"; else bad "init=FILE, box1=box0: starts at rest, 3 discs" "rc=$rc first=$first order=$order $(head -c 200 init.err)"; fi
row=$(awk -F, 'NR == 3 { print $4 "," $5 "," $7 }' init_discs.csv)  # disc 1 at step 0: x, y, vx
if [ "$row" = "3,1,0.5" ]; then ok "init columns in any order"; else bad "init columns in any order" "$row"; fi

expect_init_error() {  # name file-content file:line
  local name=$1 where=$3
  printf '%s' "$2" >bad.csv
  "$DEMSIM" run init=bad.csv box0=6 box1=6 >bad.out 2>bad.err; local rc=$?
  if [ $rc -eq 2 ] && [ ! -s bad.out ] && grep -qF "$where" bad.err; then ok "corrupt init ($name): exit 2, $where"
  else bad "corrupt init ($name): exit 2, $where" "rc=$rc $(head -c 200 bad.err)"; fi
}
expect_init_error "bad number" $'x,y,r\n1,1,1\n3,1x,1\n' "bad.csv:3"
expect_init_error "missing column" $'x,r\n1,1\n' "bad.csv:1"
expect_init_error "unknown column" $'x,y,r,q\n1,1,1,0\n' "bad.csv:1"
expect_init_error "NaN" $'x,y,r\n1,1,1\n3,1,1\n3,3,nan\n' "bad.csv:4"
expect_init_error "field count" $'x,y,r\n1,1,1\n3,1\n' "bad.csv:3"
expect_init_error "disc outside the box" $'x,y,r\n1,1,1\n30,1,1\n' "bad.csv:3"

echo "cli: $passed passed, $failed failed"
[ $failed -eq 0 ]
