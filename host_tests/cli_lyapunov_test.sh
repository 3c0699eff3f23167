#!/usr/bin/env bash
# cli_lyapunov_test.sh - checks of `demsim lyapunov`. Usage: bash host_tests/cli_lyapunov_test.sh ./build/demsim
# Prints one line per check and finally "cli_lyapunov: N passed, M failed"; exits 1 on any failure.
set -u
. "$(dirname "$0")/cli_lib.sh" cli_lyapunov "${1:-}"

HEADER='step,t,d_pos,d_vel,d_phase,d_max,log10_d_pos,log10_d_phase,same_state,ke_ref,ke_pert,state_hash_ref'
NCOLS=12
SUMMARY_HEADER='U,seed,n_discs,perturb_disc,perturb_dir,eps,t_perturb,d0,r_mean,tau,shear_time,t_last,fit_d_lo,fit_d_hi,status,fit_t_start,fit_t_end,fit_rows,lambda,lambda_se,lambda_secant,fit_r2,lambda_over_U,horizon_d,t_horizon,U_t_horizon,d_pos_end,d_pos_max,ke_ref_end,ke_pert_end'
OWN_KEYS='perturb_at eps perturb_disc perturb_dir tau fit_from fit_to horizon summary'
# The default packing (seed 1, 58 discs, shear from step 4299) and a short shear.
SHORT='shear_time=2 output_every=50'

csv_shape() { awk -F, -v n="$2" 'NF != n { print FILENAME ":" NR ": " NF " fields"; bad = 1; exit }
                                 END { exit bad }' "$1"; }

# ---- help -------------------------------------------------------------------------------
"$DEMSIM" help >help.out 2>/dev/null; rc=$?
missing=""
for k in $OWN_KEYS; do grep -Eq "^ +$k=" help.out || missing="$missing $k"; done
if [ $rc -eq 0 ] && [ -z "$missing" ] && grep -q 'demsim lyapunov' help.out; then
  ok "help: the subcommand and every lyapunov key"; else bad "help: the subcommand and every lyapunov key" "rc=$rc missing:$missing"; fi
if ! grep -q 'set_discs' help.out; then ok "help: no set_discs (removed)"; else bad "help: no set_discs (removed)"; fi

# ---- eps=0: the twin runs stay bit-identical ---------------------------------------------------
"$DEMSIM" lyapunov eps=0 $SHORT >zero.csv 2>zero.err; rc=$?
if [ $rc -eq 0 ] && [ "$(head -n 1 zero.csv)" = "$HEADER" ] && msg=$(csv_shape zero.csv $NCOLS); then
  ok "eps=0: exit 0, header, $NCOLS fields a row"; else bad "eps=0: exit 0, header, $NCOLS fields a row" "rc=$rc $(head -c 300 zero.err)"; fi
msg=$(awk -F, 'NR > 1 { rows++; if ($3 != 0 || $4 != 0 || $5 != 0 || $6 != 0 || $9 != 1 || $10 != $11) { print "line " NR ": " $0; exit 1 } }
               END { if (rows < 10) { print rows " rows"; exit 1 } }' zero.csv)
if [ $? -eq 0 ]; then ok "eps=0: d_pos = d_vel = d_phase = 0 and same_state = 1 at every row"; else bad "eps=0: separation exactly 0" "$msg"; fi
msg=$(awk -F, 'NR == 2 { first = $1; if ($2 != 0) { print "first t " $2; exit 1 } }
               NR > 1 { rows++; if (($1 - first) % 50 != 0) { print "off-grid step " $1; exit 1 }; t = $2 }
               END { if (t != 2 || rows != 41) { print rows " rows, last t " t; exit 1 } }' zero.csv)
if [ $? -eq 0 ]; then ok "rows from t = 0 (the shear start) every output_every steps to shear_time"; else bad "rows from t = 0 every output_every steps" "$msg"; fi
"$DEMSIM" lyapunov eps=0 perturb_disc=3 perturb_dir=y $SHORT >zero1.csv 2>/dev/null; rc=$?
if [ $rc -eq 0 ] && awk -F, 'NR > 1 && ($3 != 0 || $9 != 1) { exit 1 }' zero1.csv; then
  ok "eps=0 perturb_disc=3 perturb_dir=y: bit-identical too"; else bad "eps=0 perturb_disc=3 perturb_dir=y: bit-identical too" "rc=$rc"; fi

# ---- eps=1e-12: d(0) = eps within rounding, then growth ------------------------------------------
"$DEMSIM" lyapunov shear_time=10 output_every=100 summary=sum.csv >pert.csv 2>pert.err; rc=$?
msg=$(awk -F, 'function abs(x) { return x < 0 ? -x : x }
               NR == 2 { d0 = $3; if (abs(d0 - 1e-12) > 4e-15 || $6 != d0 || $4 != 0 || $9 != 0 || $10 != $11) { print "row 0: " $0; exit 1 } }
               NR > 2 && $9 != 0 { print "same_state 1 at line " NR; exit 1 }
               { last = $3 } END { if (!(last > 1e3 * d0)) { print "d_pos " d0 " -> " last; exit 1 } }' pert.csv)
st=$?
if [ $rc -eq 0 ] && [ $st -eq 0 ]; then ok "eps=1e-12: d(0) = 1e-12 within rounding (one disc, d_vel 0, ke_pert = ke_ref), grows > 1e3 x in 10 s"; else bad "eps=1e-12: d(0) and growth" "rc=$rc $msg"; fi
"$DEMSIM" lyapunov perturb_dir=y perturb_disc=40 $SHORT >pert_y.csv 2>/dev/null; rc=$?
if [ $rc -eq 0 ] && awk -F, 'function abs(x) { return x < 0 ? -x : x } NR == 2 { exit !(abs($3 - 1e-12) <= 4e-15) }' pert_y.csv; then
  ok "perturb_dir=y perturb_disc=40: d(0) = 1e-12 within rounding"; else bad "perturb_dir=y: d(0)" "rc=$rc"; fi
if [ "$(head -n 1 sum.csv 2>/dev/null)" = "$SUMMARY_HEADER" ] && [ "$(wc -l <sum.csv)" -eq 2 ] &&
   msg=$(csv_shape sum.csv 30); then ok "summary=FILE: header and one row of 30 fields"; else bad "summary=FILE: header and one row" "$(head -c 300 sum.csv 2>/dev/null)"; fi
msg=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
               { l = $c["lambda"]; s = $c["status"]
                 if (s != "ok" && s != "unsaturated" && s != "plateau") { print "status " s; exit 1 }
                 if (!(l + 0 > 0) || $c["fit_rows"] < 3 || !($c["fit_t_end"] > $c["fit_t_start"])) { print "lambda " l " rows " $c["fit_rows"]; exit 1 }
                 if ($c["U"] != 5 || $c["seed"] != 1 || $c["perturb_disc"] == "" || $c["eps"] != 1e-12) { print "keys " $0; exit 1 } }' sum.csv)
if [ $? -eq 0 ]; then ok "summary: a positive lambda from a fit window of >= 3 rows"; else bad "summary: a positive lambda" "$msg"; fi
if grep -q '^demsim: lyapunov: lambda = ' pert.err && grep -q '^demsim: lyapunov: horizon' pert.err; then
  ok "summary on stderr"; else bad "summary on stderr" "$(head -c 300 pert.err)"; fi
"$DEMSIM" lyapunov shear_time=10 output_every=100 >pert2.csv 2>/dev/null
if cmp -s pert.csv pert2.csv; then ok "two runs: byte-identical stdout"; else bad "two runs: byte-identical stdout"; fi
"$DEMSIM" lyapunov perturb_at=1 $SHORT >late.csv 2>/dev/null; rc=$?
if [ $rc -eq 0 ] && [ "$(awk -F, 'NR == 2 { print $2 }' late.csv)" = 1 ]; then ok "perturb_at=1: the first row is at t = 1"; else bad "perturb_at=1: the first row is at t = 1" "rc=$rc"; fi

# ---- the reference is exactly demsim run: its state_hash at every row ---------------------------
# state_hash_ref (lyapunov) against state_hash (run, a row at every step) at the same step; the
# last row of both is the last step of the shear. Two perturbations: the reference is the same.
"$DEMSIM" run shear_time=2 output_every=1 >run.csv 2>/dev/null; rc=$?
hash_match() {  # $1: a lyapunov CSV; prints "rows, mismatches, lyapunov's last step, run's last step"
  awk -F, 'NR == FNR { if (FNR == 1) { for (i = 1; i <= NF; i++) if ($i == "state_hash") c = i; next }
                       h[$1] = $c; last = $1; next }
           FNR == 1 { for (i = 1; i <= NF; i++) if ($i == "state_hash_ref") r = i; next }
           { n++; if (!r || !($1 in h) || h[$1] != $r) bad++; l = $1 }
           END { print n + 0, bad + 0, l, last }' run.csv "$1"
}
for spec in "" "perturb_disc=40 perturb_dir=y perturb_at=1"; do
  # shellcheck disable=SC2086
  "$DEMSIM" lyapunov $SHORT $spec >ref.csv 2>/dev/null; rc2=$?
  set -- $(hash_match ref.csv) - - - -
  if [ $rc -eq 0 ] && [ $rc2 -eq 0 ] && [ "$1" -ge 20 ] && [ "$2" -eq 0 ] && [ "$3" = "$4" ]; then
    ok "reference = demsim run${spec:+ ($spec)}: state_hash equal at all $1 rows and the last step ($3)"
  else bad "reference = demsim run${spec:+ ($spec)}: state_hash" "rc=$rc/$rc2 rows=$1 mismatches=$2 last steps $3 $4"; fi
done

# exp= (when this demsim has it): the experiment's keys, as for demsim run.
if grep -Eq '^ +exp=' help.out; then
  "$DEMSIM" lyapunov exp=paper-u0.05 shear_time=1 output_every=100 summary=exp_sum.csv >exp.csv 2>exp.err; rc=$?
  if [ $rc -eq 0 ] && [ "$(awk -F, 'NR == 2 { print $1 }' exp_sum.csv)" = 0.05 ] && [ "$(tail -n 1 exp.csv | cut -d, -f2)" = 1 ]; then
    ok "exp=paper-u0.05 shear_time=1: U from the experiment, shear_time from the command line"
  else bad "exp=paper-u0.05 shear_time=1" "rc=$rc $(head -c 300 exp.err)"; fi
  "$DEMSIM" run exp=paper-u0.05 shear_time=1 >exp_run.csv 2>/dev/null
  if [ "$(tail -n 1 exp.csv | cut -d, -f1,12)" = "$(tail -n 1 exp_run.csv | awk -F, '{ print $1 "," $NF }')" ]; then
    ok "exp=paper-u0.05: the reference's state_hash at the last step is demsim run's"
  else bad "exp=paper-u0.05: the reference's state_hash at the last step" "$(tail -n 1 exp.csv | cut -d, -f1,12) vs $(tail -n 1 exp_run.csv | awk -F, '{ print $1 "," $NF }')"; fi
fi

# ---- bad command lines: exit 2, nothing on stdout ---------------------------------------------
for args in 'eps=-1' 'eps=abc' 'eps=1e-30' 'perturb_dir=z' 'perturb_disc=1000' 'perturb_disc=-1' 'set_discs=all' \
            'fit_from=1' 'fit_to=0' 'horizon=0' 'tau=0' 'eps=1 eps=2' 'bogus=1' 'U=nan' 'discs=d.csv' 'series=s.csv' \
            'checkpoint=c' 'stress=st.csv' 'perturb_at=2' 'summary=nodir/s.csv' 'summary=' 'noequals' \
            'eps=100' 'number=fixed eps=1e-11'; do
  # shellcheck disable=SC2086
  "$DEMSIM" lyapunov $SHORT $args >bad.out 2>bad.err; rc=$?
  if [ $rc -eq 2 ] && [ ! -s bad.out ] && grep -q '^demsim: ' bad.err; then ok "'$args': exit 2, nothing on stdout"
  else bad "'$args': exit 2, nothing on stdout" "rc=$rc out=$(head -c 100 bad.out) err=$(head -c 200 bad.err)"; fi
done
"$DEMSIM" lyapunov $SHORT perturb_disc=1000 summary=gone.csv >/dev/null 2>&1
if [ ! -e gone.csv ]; then ok "a usage error leaves no summary file"; else bad "a usage error leaves no summary file"; fi

cli_finish
