#!/usr/bin/env bash
# cli_test.sh - checks of the demsim command line. Usage: bash host_tests/cli_test.sh ./build/demsim
# Prints one line per check and finally "cli: N passed, M failed"; exits 1 on any failure.
set -u
. "$(dirname "$0")/cli_lib.sh" cli "${1:-}"

HEADER='step,t,phase,n_discs,n_contacts,n_wall_contacts,n_sliding,kinetic_energy,max_speed,wall_left_x,wall_right_x,wall_bottom_y,wall_top_y,fx_left,fy_left,fx_right,fy_right,fx_bottom,fy_bottom,fx_top,fy_top,sxx_box,sxy_box,syx_box,syy_box,w_walls,e_kinetic,e_elastic,d_friction_dd,d_friction_dw,d_viscous,e_residual,friction_rate,e_initial,mu,mu_top,spring_stretch,belt_velocity,n_glued,state_hash'
NCOLS=40
DISCS_HEADER='step,t,id,x,y,theta,vx,vy,omega,r'
STRESS_HEADER='step,t,id,x,y,r,s11,s12,s21,s22,p1,p2,compression_angle'
CONTACTS_HEADER='step,t,i,j,kind,cx,cy,nx,ny,overlap,fn,fs,sliding,dissipation'
KEYS='seed U dt cn cs ck cv cv_rot box0 box1 radius mass inertia rsa_failures compact_speed
      rest_speed rest_max_time shear_time periodic_x output_every stress_every contacts_every
      integrator normal_law lever skin cell_size init discs stress contacts series checkpoint
      checkpoint_every max_steps'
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
expect_usage "checkpoint_every without checkpoint=" "checkpoint_every" checkpoint_every=100
expect_usage "negative checkpoint_every" "checkpoint_every" checkpoint=ck.bin checkpoint_every=-1
expect_usage "series= over discs=" "same file" series=err_discs.csv
expect_usage "unwritable checkpoint=" "checkpoint=" checkpoint=no_such_dir/ck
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

# ---- state_hash column ------------------------------------------------------------------------
# run.csv is the short run above (stdout redirected to a file).
msg=$(awk -F, 'NR == 1 { if ($NF != "state_hash") { print "last column " $NF; exit 1 }; next }
               length($NF) != 16 || $NF !~ /^[0-9a-f]+$/ { print "line " NR ": " $NF; exit 1 }
               $3 == "shear" { shear++; if (prev_shear && $NF == prev) { print "line " NR ": same hash as the row before"; exit 1 } }
               { prev_shear = ($3 == "shear"); prev = $NF; seen[$NF]++ }
               END { if (shear < 2) { print "only " shear + 0 " shear rows"; exit 1 }
                     for (h in seen) if (seen[h] > 1) { print "hash " h " on " seen[h] " rows"; exit 1 } }' run.csv)
if [ $? -eq 0 ]; then ok "state_hash: 16 lowercase hex digits on every row, changing from row to row in shear"; else bad "state_hash: 16 lowercase hex digits on every row, changing from row to row in shear" "$msg"; fi
# The first 34 columns are those of the demsim before state_hash, byte for byte (cksum of
# that demsim's stdout). A kernel change that alters the trajectory on purpose updates these.
"$DEMSIM" run >plain.csv 2>/dev/null
got_def=$(cut -d, -f1-34 plain.csv | cksum); got_short=$(cut -d, -f1-34 run2.csv | cksum)
if [ "$got_def" = "831481935 343979" ] && [ "$got_short" = "3548532221 11940" ]; then
  ok "default and short runs: columns 1-34 byte-identical to before state_hash"
else bad "default and short runs: columns 1-34 byte-identical to before state_hash" "default: $got_def, short: $got_short"; fi

# ---- replay sidecar and series= --------------------------------------------------------------
# stdout redirected to a file: FILE.run next to it, a version comment first, then every
# key but the unset file keys, defaults included.
missing=""
for k in $KEYS; do
  case $k in init|discs|stress|contacts|series|checkpoint) continue ;; esac
  grep -q "^$k=" run.csv.run 2>/dev/null || missing="$missing $k"
done
if [ -z "$missing" ] && head -n 1 run.csv.run | grep -q '^# demsim ' && grep -qx 'discs=discs.csv' run.csv.run &&
   grep -qx 'shear_time=0.05' run.csv.run && grep -qx 'seed=1' run.csv.run; then
  ok "sidecar of a redirected stdout: version comment, every effective key"; else bad "sidecar of a redirected stdout: version comment, every effective key" "missing:$missing"; fi
"$DEMSIM" run $SHORT 2>/dev/null | cat >piped.csv
if [ -s piped.csv ] && [ ! -e piped.csv.run ]; then ok "stdout to a pipe: no sidecar"; else bad "stdout to a pipe: no sidecar"; fi
"$DEMSIM" run $SHORT series=ser.csv >ser.out 2>/dev/null; rc=$?
if [ $rc -eq 0 ] && [ ! -s ser.out ] && cmp -s ser.csv run2.csv && grep -qx 'series=ser.csv' ser.csv.run &&
   [ "$(grep -v '^series=' ser.csv.run)" = "$(cat run2.csv.run)" ]; then
  ok "series=FILE: the series there (not on stdout), sidecar FILE.run"; else bad "series=FILE: the series there (not on stdout), sidecar FILE.run" "rc=$rc"; fi

# ---- demsim verify ------------------------------------------------------------------------------
"$DEMSIM" verify run2.csv >v.out 2>v.err; rc=$?
want="identical ($(($(wc -l <run2.csv) - 1)) rows, last step $(tail -n 1 run2.csv | cut -d, -f1), hash $(tail -n 1 run2.csv | cut -d, -f40))"
if [ $rc -eq 0 ] && [ "$(cat v.out)" = "$want" ]; then ok "verify an unmodified run: identical, exit 0"; else bad "verify an unmodified run: identical, exit 0" "rc=$rc $(cat v.out) $(head -c 200 v.err) (wanted: $want)"; fi
# One hash edited (the 6th row): that step is reported, with both hashes.
cp run2.csv.run ed.csv.run
sed '7s/,[0-9a-f]\{16\}$/,0123456789abcdef/' run2.csv >ed.csv
step6=$(sed -n 7p run2.csv | cut -d, -f1); hash6=$(sed -n 7p run2.csv | cut -d, -f40)
"$DEMSIM" verify ed.csv >v.out 2>v.err; rc=$?
if [ $rc -eq 1 ] && ! cmp -s ed.csv run2.csv && [ "$(cat v.out)" = "differs at step $step6: expected 0123456789abcdef, got $hash6" ]; then
  ok "verify after editing one hash: that step, exit 1"; else bad "verify after editing one hash: that step, exit 1" "rc=$rc $(cat v.out) $(head -c 200 v.err)"; fi
# A parameter changed in the sidecar: a difference.
cp run2.csv par.csv; sed 's/^U=5$/U=4/' run2.csv.run >par.csv.run
"$DEMSIM" verify par.csv >v.out 2>v.err; rc=$?
if [ $rc -eq 1 ] && grep -qx 'U=4' par.csv.run && grep -q '^differs at step ' v.out; then ok "verify after U=5 -> U=4 in the sidecar: differs, exit 1"; else bad "verify after U=5 -> U=4 in the sidecar: differs, exit 1" "rc=$rc $(cat v.out) $(head -c 200 v.err)"; fi
# A row fewer (the last one): a difference at that step.
sed '$d' run2.csv >short.csv; cp run2.csv.run short.csv.run
"$DEMSIM" verify short.csv >v.out 2>v.err; rc=$?
if [ $rc -eq 1 ] && grep -q "^differs at step $(tail -n 1 run2.csv | cut -d, -f1): " v.out; then ok "verify with the last row missing: differs, exit 1"; else bad "verify with the last row missing: differs, exit 1" "rc=$rc $(cat v.out)"; fi
expect_verify_error() {  # name csv-file word
  "$DEMSIM" verify "$2" >v.out 2>v.err; local rc=$?
  if [ $rc -eq 2 ] && [ ! -s v.out ] && grep -qF -- "$3" v.err; then ok "verify $1: exit 2, names $3"; else bad "verify $1: exit 2, names $3" "rc=$rc $(cat v.out) $(head -c 200 v.err)"; fi
}
cp run2.csv nosc.csv
expect_verify_error "without a sidecar" nosc.csv "nosc.csv.run"
sed '5s/,[^,]*$//' run2.csv >mal.csv; cp run2.csv.run mal.csv.run
expect_verify_error "of a row with a field missing" mal.csv "mal.csv:5"
sed '5s/,[0-9a-f]\{16\}$/,xyz/' run2.csv >mal2.csv; cp run2.csv.run mal2.csv.run
expect_verify_error "of a bad hash" mal2.csv "mal2.csv:5"
cut -d, -f1-34 run2.csv >old.csv; cp run2.csv.run old.csv.run
expect_verify_error "of a series without state_hash" old.csv "state_hash"
expect_verify_error "of a missing file" no_such.csv "no_such.csv"

# ---- checkpoint= and demsim resume ---------------------------------------------------------------
OUTS="discs=d.csv stress=s.csv contacts=c.csv"
mkdir -p full && (cd full && "$DEMSIM" run $SHORT series=ts.csv $OUTS >/dev/null 2>&1)
# verify replays with every output off: it writes none of the run's files.
mkdir -p vk && (cd vk && "$DEMSIM" run $SHORT series=ts.csv $OUTS checkpoint=ck checkpoint_every=200 >/dev/null 2>&1 &&
                cp -p ts.csv d.csv s.csv c.csv ck ../ && "$DEMSIM" verify ts.csv >v.out 2>&1); rc=$?
same=1; for f in ts.csv d.csv s.csv c.csv ck; do cmp -s "vk/$f" "$f" && [ ! "vk/$f" -nt "$f" ] || same=0; done
if [ $rc -eq 0 ] && [ $same -eq 1 ] && grep -q '^identical' vk/v.out && cmp -s vk/ts.csv full/ts.csv; then
  ok "verify of a run with every output: identical, the run's files untouched"; else bad "verify of a run with every output: identical, the run's files untouched" "rc=$rc same=$same $(cat vk/v.out)"; fi
# Stopped by max_steps at 777 (the final checkpoint; 777 is no row step, so the stopped run
# wrote an extra last row), a torn line and more bytes than the rest of the run appended;
# resume with the cap raised: every file byte-identical to the uninterrupted run's, and
# verify says identical.
mkdir -p cap && (cd cap && "$DEMSIM" run $SHORT series=ts.csv $OUTS checkpoint=ck checkpoint_every=300 max_steps=777 >/dev/null 2>err1
                 echo $? >rc1; grep -a -m1 '^step ' ck >ckstep; printf '1234,0.5,she' >>ts.csv; head -c 300000 /dev/zero | tr '\0' 9 >>d.csv
                 "$DEMSIM" resume ck max_steps=10000000 >out2 2>err2; echo $? >rc2
                 "$DEMSIM" verify ts.csv >v.out 2>&1)
same=1; for f in ts.csv d.csv s.csv c.csv; do cmp -s "cap/$f" "full/$f" || same=0; done
if [ "$(cat cap/rc1)" = 1 ] && grep -q max_steps cap/err1 && [ "$(cat cap/ckstep)" = "step 777" ] && [ "$(cat cap/rc2)" = 0 ] && [ ! -s cap/out2 ] &&
   [ $same -eq 1 ] && grep -q '^identical' cap/v.out; then
  ok "checkpoint at 777 (max_steps), resume max_steps=...: all four files byte-identical, verify identical"
else bad "checkpoint at 777 (max_steps), resume max_steps=...: all four files byte-identical, verify identical" "rc=$(cat cap/rc1),$(cat cap/rc2) same=$same $(head -c 200 cap/err2)"; fi
# Killed mid-run (SIGXFSZ: ulimit -f stops it when a file reaches 800 KB, part of a line out):
# the last checkpoint_every checkpoint survives; resume continues every file.
mkdir -p kill && (cd kill && (ulimit -f 800; exec "$DEMSIM" run $SHORT series=ts.csv $OUTS checkpoint=ck checkpoint_every=100) >/dev/null 2>&1
                  echo $? >rc1; grep -a -m1 '^step ' ck >ckstep; "$DEMSIM" resume ck >out2 2>err2; echo $? >rc2) 2>/dev/null
ckstep=$(cut -d' ' -f2 kill/ckstep)
same=1; for f in ts.csv d.csv s.csv c.csv; do cmp -s "kill/$f" "full/$f" || same=0; done
if [ "$(cat kill/rc1)" -gt 128 ] && [ -n "$ckstep" ] && [ "$ckstep" -lt "$LAST" ] && [ $((ckstep % 100)) -eq 0 ] &&
   [ "$(cat kill/rc2)" = 0 ] && [ $same -eq 1 ]; then
  ok "killed mid-run, checkpoint at step $ckstep: resume makes all four files byte-identical"
else bad "killed mid-run: resume makes all four files byte-identical" "rc=$(cat kill/rc1),$(cat kill/rc2) step=$ckstep same=$same $(head -c 200 kill/err2)"; fi
# Series on stdout, stopped at 600 (a row step): resume writes a CSV of its own on stdout,
# the header, then the rows from step 600 on, byte-identical to the uninterrupted run's.
mkdir -p so && (cd so && "$DEMSIM" run $SHORT checkpoint=ck max_steps=600 >head.csv 2>/dev/null
                "$DEMSIM" resume ck max_steps=10000000 >tail.csv 2>err2; echo $? >rc2)
first=$(sed -n 2p so/tail.csv | cut -d, -f1)
if [ "$(cat so/rc2)" = 0 ] && [ "$(head -n 1 so/tail.csv)" = "$HEADER" ] && [ "$first" = 600 ] &&
   awk -F, 'NR > 1 && $1 >= 600' run2.csv | cmp -s - <(tail -n +2 so/tail.csv) &&
   [ "$(awk -F, 'NR > 1 && $1 >= 600' run2.csv | wc -l)" -gt 3 ]; then
  ok "checkpoint at 600, resume to stdout: header, then rows from 600 on byte-identical"
else bad "checkpoint at 600, resume to stdout: header, then rows from 600 on byte-identical" "rc=$(cat so/rc2) first=$first $(head -c 200 so/err2)"; fi
# The final checkpoint of a finished run: nothing to continue, nothing written.
(cd full && "$DEMSIM" run $SHORT series=ts2.csv checkpoint=ck >/dev/null 2>&1 && cp ts2.csv ts2.bak &&
            "$DEMSIM" resume ck >out3 2>err3; echo $? >rc3)
if [ "$(cat full/rc3)" = 0 ] && [ ! -s full/out3 ] && cmp -s full/ts2.csv full/ts2.bak && grep -q 'nothing to continue' full/err3; then
  ok "resume at the end of a finished run: nothing to continue, exit 0"; else bad "resume at the end of a finished run: nothing to continue, exit 0" "rc=$(cat full/rc3) $(head -c 200 full/err3)"; fi
# Bad checkpoints: exit 2, the reason (the kernel's for the snapshot), nothing written.
KMSG='the snapshot is truncated, padded or fails its checksum'
mkdir -p bad && (cd bad && "$DEMSIM" run $SHORT series=ts.csv discs=d.csv checkpoint=ck max_steps=500 >/dev/null 2>&1; cp ts.csv ts.bak; cp d.csv d.bak)
size=$(wc -c <bad/ck)
head -c $((size / 2)) bad/ck >bad/trunc
cp bad/ck bad/flip; printf '\377' | dd of=bad/flip bs=1 seek=$((size - 100)) conv=notrunc 2>/dev/null
cp bad/ck bad/hflip; printf 'X' | dd of=bad/hflip bs=1 seek=40 conv=notrunc 2>/dev/null
sed '1s/^demsim-checkpoint 1$/demsim-checkpoint 9/' bad/ck >bad/v9
printf 'demsim-checkpoint 1\nstep 5\n' >bad/tiny
expect_resume_error() {  # name word args...
  local name=$1 word=$2; shift 2
  (cd bad && "$DEMSIM" resume "$@" >r.out 2>r.err); local rc=$?
  if [ $rc -eq 2 ] && [ ! -s bad/r.out ] && cmp -s bad/ts.csv bad/ts.bak && cmp -s bad/d.csv bad/d.bak && grep -qF -- "$word" bad/r.err; then
    ok "resume $name: exit 2, $word, nothing written"
  else bad "resume $name: exit 2, $word, nothing written" "rc=$rc $(head -c 200 bad/r.err)"; fi
}
R=max_steps=10000000
expect_resume_error "of a truncated checkpoint" "$KMSG" trunc $R
expect_resume_error "of a checkpoint with a flipped byte" "$KMSG" flip $R
expect_resume_error "of a flipped byte in the header" "checksum" hflip $R
expect_resume_error "of another format version" "format version 9" v9 $R
expect_resume_error "of a truncated header" "truncated" tiny $R
expect_resume_error "of a missing checkpoint" "no_such" no_such $R
expect_resume_error "with a key other than max_steps" "max_steps" ck U=3
cp bad/d.csv bad/d.keep; printf 'X' | dd of=bad/d.csv bs=1 seek=100 conv=notrunc 2>/dev/null; cp bad/d.csv bad/d.bak
expect_resume_error "after its discs= file was changed" "discs=d.csv" ck $R
cp bad/d.keep bad/d.csv; cp bad/d.keep bad/d.bak

# ---- floating-point environment ------------------------------------------------------------------
# FTZ/DAZ set before main (LD_PRELOAD): a warning on stderr at the start.
if [ "$(uname -m)" = x86_64 ] && printf '#include <xmmintrin.h>\n__attribute__((constructor)) static void f(void) { _mm_setcsr(_mm_getcsr() | 0x8040); }\n' >ftz.c &&
   ${CC:-cc} -shared -fPIC -o ftz.so ftz.c 2>/dev/null; then
  LD_PRELOAD=$PWD/ftz.so "$DEMSIM" run $SHORT >ftz.csv 2>ftz.err; rc=$?
  "$DEMSIM" run $SHORT >noftz.csv 2>noftz.err
  if [ $rc -eq 0 ] && grep -q '^demsim: warning: .*FTZ/DAZ.*not be bit-reproducible' ftz.err && ! grep -q FTZ noftz.err; then
    ok "FTZ/DAZ on: warning that results will not be bit-reproducible"; else bad "FTZ/DAZ on: warning that results will not be bit-reproducible" "rc=$rc $(head -c 200 ftz.err)"; fi
else
  echo "skip FTZ/DAZ warning (needs x86_64 and a C compiler)"
fi

# ==== demsim analyze (stick-slip statistics) ==================================================
# A synthetic series (columns reordered, an extra one): rest rows, then shear rows every 0.1
# at friction_rate 1 but for the rows at t = 1.0 and 1.1 (rate 100). Shear intervals: 15 over
# (0.5, 2.0]; mean rate 14.2; quiet (<= 1.42) 13 of them; one event (0.9, 1.1], energy 20.
AN_SUMMARY='n_rows,t_start,t_end,duration,energy,mean_rate,median_rate,cv_rate,ref_rate,quiet_threshold,quiet_fraction,on_rate,off_rate,n_events,n_complete,event_time_fraction,event_energy_fraction,emin,n_b,b_value,b_error,b_error_shi_bolt,beta,n_waits,mean_wait,std_wait,cv_wait,n_multizone,mean_hot_share,window_cv,n_quiet,mean_quiet,longest_quiet,wall_share,jam_time,n_drops,mean_drop,max_drop,drop_beta,mean_recurrence,cv_recurrence'
AN_EVENTS='event,start,end,duration,energy,excess,peak_rate,t_peak,truncated,n_blocks,contact_energy,hot_i,hot_j,hot_wall,hot_x,hot_y,hot_share,n_hot,n_zones'
mkdir -p an && (cd an && {
  echo "extra,friction_rate,phase,t"
  for t in 0 0.1 0.2 0.3 0.4; do echo "x,7,rest,$t"; done
  for t in 0.5 0.6 0.7 0.8 0.9 1.0 1.1 1.2 1.3 1.4 1.5 1.6 1.7 1.8 1.9 2.0; do
    case $t in 1.0|1.1) r=100 ;; *) r=1 ;; esac; echo "x,$r,shear,$t"; done
} >syn.csv)
# an_val FILE COLUMN: the value of COLUMN in the first data row.
an_val() { awk -F, -v name="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i } NR == 2 && c { print $c }' "$1"; }
"$DEMSIM" analyze an/syn.csv >an/syn.out 2>an/syn.err; rc=$?
if [ $rc -eq 0 ] && [ "$(head -n 1 an/syn.out)" = "$AN_SUMMARY" ] && [ "$(wc -l <an/syn.out)" = 2 ] && [ ! -s an/syn.err ] &&
   csv_shape an/syn.out 41 >/dev/null; then ok "analyze: summary is one header row and one value row"; else bad "analyze: summary is one header row and one value row" "rc=$rc $(head -c 300 an/syn.err)"; fi
got="$(an_val an/syn.out n_rows) $(an_val an/syn.out n_events) $(an_val an/syn.out n_complete)"
if [ "$got" = "16 1 1" ] && awk -v q="$(an_val an/syn.out quiet_fraction)" -v m="$(an_val an/syn.out mean_rate)" "$AWK_FUNCS"'
     BEGIN { exit !(rel_ok(q, 13 / 15, 1e-9) && rel_ok(m, 14.2, 1e-9)) }'; then
  ok "analyze: shear rows only, quiet fraction 13/15, mean rate 14.2, one event"; else bad "analyze: shear rows only, quiet fraction 13/15, mean rate 14.2, one event" "$got"; fi
"$DEMSIM" analyze an/syn.csv output=events events=an/syn_events.csv >an/ev.out 2>an/ev.err; rc=$?
ev=$(awk -F, "$AWK_FUNCS"'NR == 2 { print (rel_ok($2, 0.9, 1e-12) && rel_ok($3, 1.1, 1e-12) && rel_ok($5, 20, 1e-9) && $7 == 100 && rel_ok($8, 1.0, 1e-12) && $9 == 0 && $19 == "nan") }' an/ev.out)
if [ $rc -eq 0 ] && [ "$(head -n 1 an/ev.out)" = "$AN_EVENTS" ] && [ "$(wc -l <an/ev.out)" = 2 ] && [ "$ev" = 1 ] && cmp -s an/ev.out an/syn_events.csv; then
  ok "analyze output=events: the planted event (0.9, 1.1], energy 20, peak 100 at 1.0; events=FILE the same"; else bad "analyze output=events: the planted event (0.9, 1.1], energy 20, peak 100 at 1.0; events=FILE the same" "rc=$rc ev=$ev $(head -c 300 an/ev.err)"; fi
"$DEMSIM" analyze an/syn.csv phase=all >an/all.out 2>/dev/null
if [ "$(an_val an/all.out n_rows)" = 21 ]; then ok "analyze phase=all: every row"; else bad "analyze phase=all: every row" "$(an_val an/all.out n_rows)"; fi
"$DEMSIM" analyze an/syn.csv t_to=1.05 >an/to.out 2>/dev/null
if [ "$(an_val an/to.out n_rows) $(an_val an/to.out n_complete)" = "6 0" ]; then ok "analyze t_to: window cut, the event at its end is truncated"; else bad "analyze t_to: window cut, the event at its end is truncated" "$(cat an/to.out)"; fi

# A real short run with its contacts file.
AN_RUN='shear_time=0.5 output_every=10 contacts_every=10 rest_max_time=0.5 compact_speed=5'
(cd an && "$DEMSIM" run $AN_RUN series=run.csv contacts=run_c.csv >/dev/null 2>&1)
"$DEMSIM" analyze an/run.csv contacts=an/run_c.csv output=events event_on=1 event_off=0.5 >an/run_ev.out 2>an/run_ev.err; rc=$?
if [ $rc -eq 0 ] && [ "$(head -n 1 an/run_ev.out)" = "$AN_EVENTS" ] && csv_shape an/run_ev.out 19 >/dev/null && [ "$(wc -l <an/run_ev.out)" -ge 2 ] &&
   awk -F, 'NR > 1 && !($10 > 0 && $11 > 0 && $19 >= 1) { exit 1 }' an/run_ev.out; then
  ok "analyze a real run with contacts=: events with blocks, contact energy, zones"; else bad "analyze a real run with contacts=: events with blocks, contact energy, zones" "rc=$rc $(head -c 300 an/run_ev.err)"; fi

# Bad input: a message on stderr, exit 2, nothing on stdout.
printf 't,phase,friction_rate\n0,shear,1\n0.1,shear,abc\n' >an/nan.csv
printf 't,phase\n0,shear\n0.1,shear\n' >an/nocol.csv
printf 't,phase,friction_rate\n0,rest,1\n0.1,rest,1\n' >an/norows.csv
printf 't,phase,friction_rate\n0,shear,1\n0.1,shear,1\n0.1,shear,1\n' >an/flat.csv
printf 't,phase,friction_rate\n0,shear,1\n0.1,shear\n' >an/short.csv
printf 'step,t,i,j,kind,cx,cy,nx,ny,overlap,fn,fs,sliding,dissipation\n10,1,0,1,rod,0,0,1,0,0.1,1,0,0,0.5\n' >an/badc.csv
expect_analyze_error() {  # name word args...
  local name=$1 word=$2; shift 2
  "$DEMSIM" analyze "$@" >an/e.out 2>an/e.err; local rc=$?
  if [ $rc -eq 2 ] && [ ! -s an/e.out ] && grep -qF -- "$word" an/e.err; then ok "analyze $name: exit 2, '$word', nothing on stdout"
  else bad "analyze $name: exit 2, '$word', nothing on stdout" "rc=$rc $(head -c 200 an/e.err)"; fi
}
expect_analyze_error "without a file" "usage: demsim analyze" 
expect_analyze_error "of a missing file" "an/no_such.csv: cannot read" an/no_such.csv
expect_analyze_error "of a file without friction_rate" "no column 'friction_rate'" an/nocol.csv
expect_analyze_error "of a non-numeric value" "an/nan.csv:3: friction_rate 'abc'" an/nan.csv
expect_analyze_error "of a short row" "an/short.csv:3: 2 fields" an/short.csv
expect_analyze_error "of t not increasing" "an/flat.csv:4: t does not increase" an/flat.csv
expect_analyze_error "without shear rows" "phase=all" an/norows.csv
expect_analyze_error "with an unknown key" "unknown key 'nosuch'" an/syn.csv nosuch=1
expect_analyze_error "with a bad value" "bad value for key 'quiet'" an/syn.csv quiet=-1
expect_analyze_error "with a bad ref" "bad value for key 'ref'" an/syn.csv ref=mode
expect_analyze_error "with event_off above event_on" "event_off" an/syn.csv event_on=1 event_off=2
expect_analyze_error "with a key twice" "given twice" an/syn.csv quiet=0.1 quiet=0.2
expect_analyze_error "with a missing contacts file" "an/no_such_c.csv: cannot read" an/syn.csv contacts=an/no_such_c.csv
expect_analyze_error "with a bad contacts row" "an/badc.csv:2: kind 'rod'" an/syn.csv contacts=an/badc.csv
expect_analyze_error "with an unwritable events=FILE" "events=an/no_dir/e.csv" an/syn.csv events=an/no_dir/e.csv
"$DEMSIM" help >an/help.out 2>/dev/null
missing=""
for k in contacts output events phase t_from t_to ref quiet event_on event_off merge_gap min_duration size emin zone_share zone_dist period_x; do
  grep -Eq "^ +$k=" an/help.out || missing="$missing $k"; done
if [ -z "$missing" ] && grep -q 'demsim analyze FILE.csv' an/help.out && grep -qF "$AN_EVENTS" <(tr -d ' \n' <an/help.out); then
  ok "help: analyze, its keys and columns"; else bad "help: analyze, its keys and columns" "missing:$missing"; fi
# ==== end of demsim analyze ===================================================================

cli_finish
