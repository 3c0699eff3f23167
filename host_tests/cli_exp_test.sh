#!/usr/bin/env bash
# cli_exp_test.sh - checks of demsim run exp=NAME|FILE (port/host/exp_file.h): the named
# experiments embedded in the binary, experiment files, override order, errors, and
# replay (verify, resume) of a run started from an experiment.
# Usage: bash host_tests/cli_exp_test.sh ./build/demsim
# Prints one line per check and finally "cli_exp: N passed, M failed"; exits 1 on any failure.
set -u
. "$(dirname "$0")/cli_lib.sh" cli_exp "${1:-}"
# (in a temporary directory, not the repository: named experiments must not need its files)

NAMES='paper-u5 paper-u0.5 paper-u0.05'
# A short protocol (as cli_test.sh's): about 0.7 s of simulated time.
SHORT='shear_time=0.05 output_every=50 rest_max_time=0.5 compact_speed=5'

# ---- help ---------------------------------------------------------------------------------
"$DEMSIM" help >help.out 2>&1; rc=$?
missing=""
for n in $NAMES; do grep -Eq "^ +$n +[^ ]" help.out || missing="$missing $n"; done
if [ $rc -eq 0 ] && [ -z "$missing" ] && grep -Eq '^ +exp=' help.out; then
  ok "help lists the exp key and the named experiments with a description"
else bad "help lists the exp key and the named experiments with a description" "rc=$rc missing:$missing"; fi

# ---- named experiments ------------------------------------------------------------------------
# paper-sign-u5 is the kernel's default case (the sign reading of eq 9): with the default
# intervals and 3 s of shear its stdout is byte-identical to a plain `demsim run`;
# paper-u5 is the same with friction_law=rate_capped (the regime map's reading).
"$DEMSIM" run >plain.csv 2>/dev/null
"$DEMSIM" run exp=paper-sign-u5 shear_time=3 output_every=10 stress_every=10 contacts_every=10 >named.csv 2>named.err; rc=$?
if [ $rc -eq 0 ] && cmp -s plain.csv named.csv; then ok "exp=paper-sign-u5 shear_time=3 (default intervals): byte-identical to demsim run"
else bad "exp=paper-sign-u5 shear_time=3 (default intervals): byte-identical to demsim run" "rc=$rc $(head -c 200 named.err)"; fi
"$DEMSIM" run friction_law=rate_capped >plain_rc.csv 2>/dev/null
"$DEMSIM" run exp=paper-u5 shear_time=3 output_every=10 stress_every=10 contacts_every=10 >named_rc.csv 2>named_rc.err; rc=$?
if [ $rc -eq 0 ] && cmp -s plain_rc.csv named_rc.csv && ! cmp -s plain.csv plain_rc.csv; then
  ok "exp=paper-u5 shear_time=3: byte-identical to demsim run friction_law=rate_capped (and not to the sign reading)"
else bad "exp=paper-u5 shear_time=3: byte-identical to demsim run friction_law=rate_capped" "rc=$rc $(head -c 200 named_rc.err)"; fi
# Every named experiment runs; all three prepare the same packing (seed 1, 20 -> 14, rest):
# stopped at the shear start, their discs files are identical; their U and shear_time are
# those of the paper's cases.
for n in $NAMES; do
  "$DEMSIM" run exp=$n shear_time=0 output_every=100 discs=pack_$n.csv series=pack_$n.ts >/dev/null 2>pack_$n.err
  echo $? >pack_$n.rc
done
allrc=$(cat pack_*.rc | sort -u | tr '\n' ' ')
if [ "$allrc" = "0 " ] && cmp -s pack_paper-u5.csv pack_paper-u0.5.csv && cmp -s pack_paper-u5.csv pack_paper-u0.05.csv &&
   [ "$(awk -F, 'NR == 2 { print $4 }' pack_paper-u5.ts)" -gt 50 ] && grep -qx 'seed=1' pack_paper-u5.ts.run &&
   grep -qx 'box0=20' pack_paper-u5.ts.run && grep -qx 'box1=14' pack_paper-u5.ts.run; then
  ok "paper-u5, -u0.5, -u0.05: the same consolidated packing (seed 1, 20 -> 14)"
else bad "paper-u5, -u0.5, -u0.05: the same consolidated packing (seed 1, 20 -> 14)" "rc=$allrc $(cat pack_*.err | head -c 200)"; fi
"$DEMSIM" run exp=paper-u5 shear_time=0 series=s5.csv >/dev/null 2>&1
"$DEMSIM" run exp=paper-u0.5 shear_time=0 series=s05.csv >/dev/null 2>&1
"$DEMSIM" run exp=paper-u0.05 shear_time=0 series=s005.csv >/dev/null 2>&1
u=$(for f in s5 s05 s005; do grep '^U=' $f.csv.run; done | tr '\n' ' ')
if [ "$u" = "U=5 U=0.5 U=0.05 " ]; then ok "named experiments: U = 5, 0.5, 0.05"; else bad "named experiments: U = 5, 0.5, 0.05" "$u"; fi
# Their shear durations: a run with max_steps=1 is refused before it starts, naming its
# shear_time (the shear alone takes more steps).
durs=""
for n in $NAMES; do
  durs="$durs$("$DEMSIM" run exp=$n max_steps=1 series=cap_$n.csv 2>&1 >/dev/null | sed -n 's/.*shear_time=\([^ ]*\) at dt.*/\1/p') "
done
if [ "$durs" = "20 60 200 " ]; then ok "named experiments: shear_time 20, 60, 200 s"; else bad "named experiments: shear_time 20, 60, 200 s" "$durs"; fi
# From an installed binary in another directory, with no repository around.
mkdir -p inst/bin other && cp "$DEMSIM" inst/bin/demsim
(cd other && ../inst/bin/demsim run exp=paper-u0.05 $SHORT >inst.csv 2>inst.err; echo $? >inst.rc)
"$DEMSIM" run exp=paper-u0.05 $SHORT >here.csv 2>/dev/null
if [ "$(cat other/inst.rc)" = 0 ] && cmp -s other/inst.csv here.csv && [ "$(wc -l <here.csv)" -gt 5 ]; then
  ok "exp=NAME from a copied binary in another directory"; else bad "exp=NAME from a copied binary in another directory" "rc=$(cat other/inst.rc) $(head -c 200 other/inst.err)"; fi

# ---- experiment files and override order --------------------------------------------------------
mkdir -p sub
printf '%s\n' '# a test experiment' '' 'U=2            # trailing comment' '  shear_time = 0.05  ' \
              'output_every=50' 'rest_max_time=0.5' "compact_speed=5"$'\r' '# the end' >sub/my.exp
"$DEMSIM" run exp=sub/my.exp series=f.csv >f.out 2>f.err; rc=$?
if [ $rc -eq 0 ] && grep -qx 'U=2' f.csv.run && grep -qx 'shear_time=0.05' f.csv.run && grep -qx 'compact_speed=5' f.csv.run &&
   grep -qx 'output_every=50' f.csv.run && grep -qx 'exp=sub/my.exp' f.csv.run; then
  ok "exp=path: comments, blank lines, blanks around '=', CRLF; the sidecar records exp= and the keys"
else bad "exp=path: comments, blank lines, blanks around '=', CRLF; the sidecar records exp= and the keys" "rc=$rc $(head -c 200 f.err)"; fi
# The same settings on the command line: the same series.
"$DEMSIM" run U=2 $SHORT series=g.csv >/dev/null 2>&1
if cmp -s f.csv g.csv; then ok "exp=file gives the series of the same keys on the command line"; else bad "exp=file gives the series of the same keys on the command line"; fi
cp sub/my.exp my.exp
"$DEMSIM" run U=3 exp=my.exp series=o1.csv >/dev/null 2>o1.err; rc1=$?
"$DEMSIM" run exp=my.exp U=3 series=o2.csv >/dev/null 2>o2.err; rc2=$?
"$DEMSIM" run U=3 $SHORT series=o3.csv >/dev/null 2>&1
if [ $rc1 -eq 0 ] && [ $rc2 -eq 0 ] && grep -qx 'U=3' o1.csv.run && grep -qx 'U=3' o2.csv.run && cmp -s o1.csv o2.csv &&
   cmp -s o1.csv o3.csv && grep -qx 'shear_time=0.05' o1.csv.run; then
  ok "a key on the command line wins over the file, before or after exp= (a name with .exp is a file)"
else bad "a key on the command line wins over the file, before or after exp=" "rc=$rc1,$rc2 $(head -c 200 o1.err)"; fi
"$DEMSIM" run exp=paper-u5 $SHORT U=0.5 series=o4.csv >/dev/null 2>&1
if grep -qx 'U=0.5' o4.csv.run && grep -qx 'exp=paper-u5' o4.csv.run; then ok "a key on the command line wins over a named experiment"
else bad "a key on the command line wins over a named experiment"; fi

# ---- errors: exit 2, nothing written, the file and line named ---------------------------------
expect_exp_error() {  # name word file-content-or-- args...
  local name=$1 word=$2 content=$3; shift 3
  [ "$content" = -- ] || printf '%s' "$content" >bad.exp
  rm -f e_series.csv e_series.csv.run e_discs.csv
  "$DEMSIM" run "$@" series=e_series.csv discs=e_discs.csv >e.out 2>e.err; local rc=$?
  if [ $rc -eq 2 ] && [ ! -s e.out ] && [ ! -e e_series.csv ] && [ ! -e e_series.csv.run ] && [ ! -e e_discs.csv ] &&
     grep -qF -- "$word" e.err; then
    ok "$name: exit 2, names $word, nothing written"
  else bad "$name: exit 2, names $word, nothing written" "rc=$rc $(head -c 200 e.err)"; fi
}
expect_exp_error "unknown key in the file" "bad.exp:3: unknown key 'foo'" $'U=1\n# c\nfoo=1\n' exp=bad.exp
expect_exp_error "bad value in the file" "bad.exp:2: bad value for key 'U'" $'seed=3\nU=abc\n' exp=bad.exp
expect_exp_error "bad value in the file, the key also given" "bad.exp:1: bad value for key 'dt'" $'dt=-1\n' exp=bad.exp dt=1e-3
expect_exp_error "a line without '='" "bad.exp:2: expected key=value" $'U=1\nshear_time 3\n' exp=bad.exp
expect_exp_error "a key twice in the file" "bad.exp:3: key 'U' given twice" $'U=1\n\nU=2\n' exp=bad.exp
expect_exp_error "exp= inside a file" "bad.exp:1: exp= cannot be used" $'exp=paper-u5\n' exp=bad.exp
expect_exp_error "cross-key check (box1 > box0) from a file" "box1" $'box1=30\n' exp=bad.exp
expect_exp_error "missing file" "no_such.exp" -- exp=no_such.exp
expect_exp_error "missing file in a directory" "no_dir/x" -- exp=no_dir/x
expect_exp_error "unknown name" "paper-u5" -- exp=paper-u7
expect_exp_error "empty value" "exp" -- exp=
expect_exp_error "exp given twice" "'exp' given twice" -- exp=paper-u5 exp=paper-u0.5
expect_exp_error "a key twice on the command line" "'U' given twice" -- exp=paper-u5 U=1 U=2

# ---- replay of a run started from an experiment -------------------------------------------------
# verify re-runs the sidecar's effective keys: it does not read the experiment again, so it
# still says identical after the file was changed or removed.
printf 'U=0.7\nshear_time=0.05\noutput_every=25\nrest_max_time=0.5\ncompact_speed=5\n' >rep.exp
"$DEMSIM" run exp=rep.exp seed=2 series=rep.csv >/dev/null 2>&1
"$DEMSIM" verify rep.csv >v1.out 2>&1; rc1=$?
printf 'U=9\n' >rep.exp
"$DEMSIM" verify rep.csv >v2.out 2>&1; rc2=$?
rm -f rep.exp
"$DEMSIM" verify rep.csv >v3.out 2>&1; rc3=$?
if [ $rc1 -eq 0 ] && [ $rc2 -eq 0 ] && [ $rc3 -eq 0 ] && grep -q '^identical' v1.out && grep -q '^identical' v2.out &&
   grep -q '^identical' v3.out && grep -qx 'seed=2' rep.csv.run && grep -qx 'U=0.7' rep.csv.run; then
  ok "verify of an exp= run: identical, also after its file was changed or removed"
else bad "verify of an exp= run: identical, also after its file was changed or removed" "rc=$rc1,$rc2,$rc3 $(cat v1.out v2.out v3.out | head -c 300)"; fi
"$DEMSIM" run exp=paper-u0.5 $SHORT series=rn.csv >/dev/null 2>&1
"$DEMSIM" verify rn.csv >v4.out 2>&1; rc=$?
if [ $rc -eq 0 ] && grep -q '^identical' v4.out; then ok "verify of an exp=NAME run: identical"; else bad "verify of an exp=NAME run: identical" "rc=$rc $(cat v4.out)"; fi
# A changed key in the sidecar of an exp= run: verify sees it.
cp rn.csv rn2.csv; sed 's/^U=0.5$/U=0.4/' rn.csv.run >rn2.csv.run
"$DEMSIM" verify rn2.csv >v5.out 2>&1; rc=$?
if [ $rc -eq 1 ] && grep -q '^differs at step ' v5.out; then ok "verify of an exp= run with U changed in its sidecar: differs"; else bad "verify of an exp= run with U changed in its sidecar: differs" "rc=$rc $(cat v5.out)"; fi
# Checkpoint and resume of an exp= run: the series is the uninterrupted run's.
mkdir -p ck && (cd ck && "$DEMSIM" run exp=paper-u0.05 $SHORT series=ts.csv checkpoint=ck max_steps=600 >/dev/null 2>&1
                "$DEMSIM" resume ck max_steps=10000000 >/dev/null 2>err; echo $? >rc; "$DEMSIM" verify ts.csv >v.out 2>&1)
"$DEMSIM" run exp=paper-u0.05 $SHORT series=full.csv >/dev/null 2>&1
if [ "$(cat ck/rc)" = 0 ] && cmp -s ck/ts.csv full.csv && grep -q '^identical' ck/v.out; then
  ok "checkpoint and resume of an exp= run: the uninterrupted series, verify identical"
else bad "checkpoint and resume of an exp= run: the uninterrupted series, verify identical" "rc=$(cat ck/rc) $(head -c 200 ck/err) $(cat ck/v.out)"; fi

cli_finish
