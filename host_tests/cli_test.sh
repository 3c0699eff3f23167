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

HEADER='step,t,phase,n_discs,n_contacts,n_wall_contacts,n_sliding,kinetic_energy,max_speed,wall_left_x,wall_right_x,wall_bottom_y,wall_top_y,fx_left,fy_left,fx_right,fy_right,fx_bottom,fy_bottom,fx_top,fy_top,sxx_box,sxy_box,syx_box,syy_box,w_walls,e_kinetic,e_elastic,d_friction_dd,d_friction_dw,d_viscous,e_residual,friction_rate,e_initial'
NCOLS=34
DISCS_HEADER='step,t,id,x,y,theta,vx,vy,omega,r'
STRESS_HEADER='step,t,id,x,y,r,s11,s12,s21,s22,p1,p2,compression_angle'
CONTACTS_HEADER='step,t,i,j,kind,cx,cy,nx,ny,overlap,fn,fs,sliding,dissipation'
KEYS='seed U dt cn cs ck cv cv_rot box0 box1 radius mass inertia rsa_failures compact_speed
      rest_speed rest_max_time shear_time periodic_x output_every stress_every contacts_every
      integrator normal_law lever skin cell_size init discs stress contacts max_steps'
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
# Series columns by name: awk programs below start with  NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i }
# rel_ok(a, b, tol): |a - b| <= tol |b| (awk reads the shortest round-trip numbers exactly).
AWK_FUNCS='function abs(x) { return x < 0 ? -x : x }
           function rel_ok(a, b, tol) { return abs(a - b) <= tol * abs(b) }'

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
if msg=$(csv_shape run.csv $NCOLS) && [ "$(wc -l <run.csv)" -gt 3 ]; then ok "every series row has $NCOLS fields"; else bad "every series row has $NCOLS fields" "$msg"; fi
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

# ---- energy ledger and box stress columns (stdout) --------------------------------------------
# friction_rate: 0 on the first row, then the finite difference of d_friction_dd + d_friction_dw.
msg=$(awk -F, "$AWK_FUNCS"'
  NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  { f = $c["d_friction_dd"] + $c["d_friction_dw"]; r = $c["friction_rate"]
    if (NR == 2) { if (r != 0) { print "row 2: " r; exit 1 } }
    else { e = (f - pf) / ($c["t"] - pt); if (!rel_ok(r, e, 1e-9)) { print "line " NR ": " r " vs " e; exit 1 }
           if (r != 0) moved = 1 }
    pf = f; pt = $c["t"] }
  END { if (!moved) { print "friction_rate is 0 everywhere"; exit 1 } }' run.csv)
if [ $? -eq 0 ]; then ok "friction_rate = finite difference of d_friction_dd + d_friction_dw"; else bad "friction_rate = finite difference of d_friction_dd + d_friction_dw" "$msg"; fi
# e_residual = w_walls - (e_kinetic + e_elastic - e_initial) - d_friction_dd - d_friction_dw - d_viscous,
# e_initial (its own column) = e_kinetic + e_elastic of the step-0 row: the ledger starts there.
msg=$(awk -F, "$AWK_FUNCS"'
  NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  { ek = $c["e_kinetic"]; ee = $c["e_elastic"]; w = $c["w_walls"]
    if (NR == 2 && !rel_ok($c["e_initial"], ek + ee, 1e-12)) { print "e_initial " $c["e_initial"] " is not the step-0 energy " ek + ee; exit 1 }
    e = w - (ek + ee - $c["e_initial"]) - $c["d_friction_dd"] - $c["d_friction_dw"] - $c["d_viscous"]
    if (abs($c["e_residual"] - e) > 1e-9 * abs(w) && abs($c["e_residual"] - e) > 1e-9) {
      print "line " NR ": " $c["e_residual"] " vs " e; exit 1 }
    if (!rel_ok($c["kinetic_energy"], ek, 1e-12)) { print "line " NR ": kinetic_energy " $c["kinetic_energy"] " e_kinetic " ek; exit 1 }
    if (w != 0) nonzero = 1 }
  END { if (!nonzero) { print "w_walls is 0 everywhere"; exit 1 } }' run.csv)
if [ $? -eq 0 ]; then ok "e_residual = its formula, kinetic_energy = e_kinetic"; else bad "e_residual = its formula, kinetic_energy = e_kinetic" "$msg"; fi
# The default run (about 7300 steps): the ledger closes to 1 % of the wall work; compression
# is negative in the box stress.
"$DEMSIM" run output_every=500 >def.csv 2>def.err; rc=$?
msg=$(awk -F, "$AWK_FUNCS"'
  NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  { last = $0 }
  END { $0 = last; w = $c["w_walls"]; res = $c["e_residual"]
        print $c["phase"], "w_walls=" w, "e_residual=" res, "sxx_box=" $c["sxx_box"], "syy_box=" $c["syy_box"]
        exit !($c["phase"] == "shear" && w > 0 && abs(res) < 0.01 * w && $c["sxx_box"] < 0 && $c["syy_box"] < 0) }' def.csv)
st=$?
if [ $rc -eq 0 ] && [ $st -eq 0 ]; then ok "default run: |e_residual| < 1% of w_walls, box compressed"; else bad "default run: |e_residual| < 1% of w_walls, box compressed" "rc=$rc $msg"; fi

# ---- stress=FILE and contacts=FILE ----------------------------------------------------------
"$DEMSIM" run $SHORT stress=stress.csv contacts=contacts.csv stress_every=30 contacts_every=50 >sc.csv 2>sc.err; rc=$?
if [ $rc -eq 0 ] && cmp -s sc.csv run.csv; then ok "stress= and contacts= leave stdout byte-identical"; else bad "stress= and contacts= leave stdout byte-identical" "rc=$rc $(head -c 200 sc.err)"; fi
LAST=$(tail -n 1 run.csv | cut -d, -f1)
N=$(awk -F, 'NR == 2 { print $4 }' run.csv)
if [ "$(head -n 1 stress.csv 2>/dev/null)" = "$STRESS_HEADER" ]; then ok "stress header"; else bad "stress header" "$(head -n 1 stress.csv 2>/dev/null)"; fi
if msg=$(csv_shape stress.csv 13); then ok "every stress row has 13 fields"; else bad "every stress row has 13 fields" "$msg"; fi
# Blocks at steps 0, 30, 60, ... <= LAST, each with ids 0 .. N-1 in order.
msg=$(awk -F, -v n="$N" -v last="$LAST" -v every=30 '
  NR == 1 { next }
  { if ($1 != cur) { if (NR > 2 && got != n) { print "step " cur ": " got " rows"; exit 1 }
                     want = (NR == 2) ? 0 : cur + every
                     if ($1 != want) { print "step " $1 " where " want " was expected"; exit 1 }
                     cur = $1; got = 0 }
    if ($3 != got) { print "step " cur ": id " $3 " at position " got; exit 1 }
    got++ }
  END { if (got != n || cur + every <= last) { print "last block at " cur " (" got " rows), last step " last; exit 1 } }' stress.csv)
if [ $? -eq 0 ] && [ "$N" -gt 0 ]; then ok "stress: n_discs rows at step 0 and every 30 steps"; else bad "stress: n_discs rows at step 0 and every 30 steps" "$msg"; fi
# p1 >= p2, angle in [0, pi); where a discs row exists (steps 0, 150, ...): same x, y, r, and
# s12 - s21 = -cv_rot omega / (pi r^2) (viscous torque, cv_rot = 10).
msg=$(awk -F, "$AWK_FUNCS"'
  BEGIN { pi = atan2(0, -1) }
  FNR == 1 { next }
  NR == FNR { x[$1 "," $3] = $4; y[$1 "," $3] = $5; om[$1 "," $3] = $9; r[$1 "," $3] = $10; next }
  { if (!($11 >= $12)) { print "line " FNR ": p1 < p2"; exit 1 }
    if (!($13 >= 0 && $13 < pi)) { print "line " FNR ": angle " $13; exit 1 }
    k = $1 "," $3
    if (!(k in x)) next
    joined++
    if ($4 != x[k] || $5 != y[k] || $6 != r[k]) { print "line " FNR ": x,y,r differ from discs.csv"; exit 1 }
    e = -10 * om[k] / (pi * r[k] * r[k])
    if (abs(($8 - $9) - e) > 1e-9 * (abs($8) + abs($9)) + 1e-12) { print "line " FNR ": s12-s21 " ($8 - $9) " vs " e; exit 1 }
    if (abs(e) > 1e-6) spinning++
    if ($12 < 0) compressed++ }
  END { if (!joined || !spinning || !compressed) { print "vacuous: " joined + 0 " joined, " spinning + 0 " spinning, " compressed + 0 " compressed"; exit 1 } }' discs.csv stress.csv)
if [ $? -eq 0 ]; then ok "stress: p1 >= p2, angle in [0,pi), s12 - s21 = -cv_rot omega / V"; else bad "stress: p1 >= p2, angle in [0,pi), s12 - s21 = -cv_rot omega / V" "$msg"; fi
if [ "$(head -n 1 contacts.csv 2>/dev/null)" = "$CONTACTS_HEADER" ]; then ok "contacts header"; else bad "contacts header" "$(head -n 1 contacts.csv 2>/dev/null)"; fi
if msg=$(csv_shape contacts.csv 14); then ok "every contacts row has 14 fields"; else bad "every contacts row has 14 fields" "$msg"; fi
# Every row: kind, j, fn >= 0, |fs| <= ck fn (= ck fn when sliding), sliding 0/1, dissipation >= 0.
msg=$(awk -F, -v n="$N" "$AWK_FUNCS"'
  NR == 1 { next }
  { if ($5 == "disc") { if (!($3 < $4 && $4 < n)) { print "line " NR ": disc pair " $3 "," $4; exit 1 }; discs++ }
    else if ($5 == "wall") { if ($4 !~ /^[0-3]$/ || !($3 < n)) { print "line " NR ": wall " $4; exit 1 }; walls++ }
    else { print "line " NR ": kind " $5; exit 1 }
    if (!($11 >= 0) || !($10 > 0)) { print "line " NR ": fn " $11 " overlap " $10; exit 1 }
    if (!(abs($12) <= 0.5 * $11 * (1 + 1e-12))) { print "line " NR ": |fs| > ck fn"; exit 1 }
    if ($13 != "0" && $13 != "1") { print "line " NR ": sliding " $13; exit 1 }
    if ($13 == "1") { sliding++; if (!(abs($12) >= 0.5 * $11 * (1 - 1e-12))) { print "line " NR ": sliding below ck fn"; exit 1 } }
    if (!($14 >= 0)) { print "line " NR ": dissipation " $14; exit 1 }
    if ($14 > 0) dissipating++
    if (abs($8 * $8 + $9 * $9 - 1) > 1e-12) { print "line " NR ": |n| != 1"; exit 1 } }
  END { if (!discs || !walls || !sliding || !dissipating) { print "vacuous: " discs + 0 " disc " walls + 0 " wall " sliding + 0 " sliding " dissipating + 0 " dissipating"; exit 1 } }' contacts.csv)
if [ $? -eq 0 ]; then ok "contacts: kind, j, fn >= 0, |fs| <= ck fn, sliding 0/1, dissipation >= 0"; else bad "contacts: kind, j, fn >= 0, |fs| <= ck fn, sliding 0/1, dissipation >= 0" "$msg"; fi
# Blocks at multiples of 50 (= output_every): as many disc and wall contacts as the series row,
# and their dissipation sums to at most the friction of the interval (contacts that opened are
# missing from the block, not from d_friction_*).
msg=$(awk -F, "$AWK_FUNCS"'
  FNR == 1 { if (NR == 1) for (i = 1; i <= NF; i++) c[$i] = i; next }
  NR == FNR { if ($1 % 50) next
              nd[$1] = $c["n_contacts"]; nw[$1] = $c["n_wall_contacts"]
              f = $c["d_friction_dd"] + $c["d_friction_dw"]; df[$1] = f - pf; pf = f; next }
  { if (!($1 in nd)) { print "contacts at step " $1; exit 1 }
    if ($5 == "disc") gd[$1]++; else gw[$1]++
    sum[$1] += $14 }
  END { for (s in nd) {
          if (gd[s] + 0 != nd[s] || gw[s] + 0 != nw[s]) { print "step " s ": " gd[s] + 0 "/" nd[s] " disc, " gw[s] + 0 "/" nw[s] " wall"; exit 1 }
          if (sum[s] > df[s] * (1 + 1e-9) + 1e-12) { print "step " s ": dissipation " sum[s] " > friction " df[s]; exit 1 }
          total += sum[s] }
        if (!(total > 0)) { print "no dissipation"; exit 1 } }' run.csv contacts.csv)
if [ $? -eq 0 ]; then ok "contacts: counts match the series, dissipation <= friction of the interval"; else bad "contacts: counts match the series, dissipation <= friction of the interval" "$msg"; fi

# ---- determinism --------------------------------------------------------------------------
"$DEMSIM" run $SHORT >run2.csv 2>/dev/null
if cmp -s run.csv run2.csv; then ok "same arguments, byte-identical stdout"; else bad "same arguments, byte-identical stdout"; fi
"$DEMSIM" run $SHORT seed=2 >run3.csv 2>/dev/null
if ! cmp -s run.csv run3.csv; then ok "another seed, another run"; else bad "another seed, another run"; fi

# ---- periodic x ---------------------------------------------------------------------------
"$DEMSIM" run $SHORT periodic_x=1 >per.csv 2>per.err; rc=$?
order=$(phase_order per.csv)
if [ $rc -eq 0 ] && csv_shape per.csv $NCOLS >/dev/null && [ "$order" = "compact rest shear " ]; then
  ok "periodic_x=1 runs"; else bad "periodic_x=1 runs" "rc=$rc $order $(head -c 200 per.err)"; fi

# ---- bad arguments: exit 2, empty stdout, the key named, no output file --------------------
expect_usage() {  # name word-in-message args...
  local name=$1 word=$2; shift 2
  rm -f err_discs.csv err_stress.csv err_contacts.csv
  "$DEMSIM" run "$@" discs=err_discs.csv stress=err_stress.csv contacts=err_contacts.csv >err.out 2>err.err; local rc=$?
  if [ $rc -eq 2 ] && [ ! -s err.out ] && [ ! -e err_discs.csv ] && [ ! -e err_stress.csv ] && [ ! -e err_contacts.csv ] &&
     grep -qF -- "$word" err.err; then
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
expect_usage "zero stress_every" "stress_every" stress_every=0
expect_usage "fractional stress_every" "stress_every" stress_every=2.5
expect_usage "zero contacts_every" "contacts_every" contacts_every=0
expect_usage "negative contacts_every" "contacts_every" contacts_every=-10
expect_usage "non-numeric contacts_every" "contacts_every" contacts_every=ten
expect_usage "huge stress_every" "stress_every" stress_every=1e10
# An output that cannot be opened: exit 2, and the outputs opened before it are removed.
rm -f err_discs.csv err_stress.csv
"$DEMSIM" run discs=err_discs.csv stress=err_stress.csv contacts=no_such_dir/c.csv >err.out 2>err.err; rc=$?
if [ $rc -eq 2 ] && [ ! -s err.out ] && [ ! -e err_discs.csv ] && [ ! -e err_stress.csv ] && grep -qF contacts= err.err; then
  ok "unwritable contacts=: exit 2, no output files left"; else bad "unwritable contacts=: exit 2, no output files left" "rc=$rc $(head -c 200 err.err)"; fi
"$DEMSIM" run discs=same.csv stress=same.csv >err.out 2>err.err; rc=$?
if [ $rc -eq 2 ] && [ ! -s err.out ] && [ ! -e same.csv ] && grep -q "same file" err.err; then
  ok "two outputs in one file: exit 2"; else bad "two outputs in one file: exit 2" "rc=$rc $(head -c 200 err.err)"; fi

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
