#!/usr/bin/env bash
# seeds.sh - regenerates the committed seed corpora (tools/fuzz/corpus/) from demsim:
# checkpoints of short runs (the paper's case in double and fixed point, and one with the
# spring drive, stress confinement and glued belts), their snapshots raw and as payloads
# (fuzz_snapshot_payload's form: a number-type byte, then the payload), init CSV files,
# argument lists and the embedded experiments.
# Usage: bash tools/fuzz/seeds.sh path/to/demsim
set -eu
DEMSIM=${1:?usage: seeds.sh path/to/demsim}
case $DEMSIM in /*) ;; *) DEMSIM=$PWD/$DEMSIM ;; esac
here=$(cd "$(dirname "$0")" && pwd)
c="$here/corpus"
rm -rf "$c" && mkdir -p "$c"/{checkpoint,snapshot_raw,snapshot_payload,init_csv,keys,exp}
tmp=$(mktemp -d) && trap 'rm -rf "$tmp"' EXIT
short='shear_time=0.05 output_every=50 rest_max_time=0.5 compact_speed=5'
run() { (cd "$tmp" && "$DEMSIM" run $short "$@" series=s.csv checkpoint=ck >/dev/null 2>&1); }
i=0
for keys in "" "number=fixed" "drive=spring confine=stress wall_rough=glued friction_law=static_kinetic" \
            "friction_law=rate_capped periodic_x=1"; do
  # shellcheck disable=SC2086
  run $keys
  i=$((i + 1))
  cp "$tmp/ck" "$c/checkpoint/ck$i"
  at=$(grep -obUa DEMSNAP1 "$tmp/ck" | head -n 1 | cut -d: -f1)
  tail -c +"$((at + 1))" "$tmp/ck" >"$c/snapshot_raw/snap$i"
  len=$(stat -c %s "$c/snapshot_raw/snap$i")
  num=0; [ "$keys" = number=fixed ] && num=1
  { printf "\\$(printf %03o $num)"; head -c $((len - 8)) "$c/snapshot_raw/snap$i" | tail -c +25; } >"$c/snapshot_payload/payload$i"
done
printf 'x,y,r\n5,5,1\n8,5,1\n' >"$c/init_csv/plain.csv"
printf '\xEF\xBB\xBFy,x,r,m,I,theta,vx,vy,omega\r\n5,5,1,2,1,0.1,0.5,-0.5,3\r\n\r\n9,9,0.5,1,0,0,0,0,0\r\n' >"$c/init_csv/all_columns.csv"
printf 'x,y,r\n1e300,nan,-1\n' >"$c/init_csv/bad.csv"
printf 'U=0.05\nfriction_law=rate_capped\nseed=3\n' >"$c/keys/paper"
printf 'exp=paper-u5\nshear_time=1\noutput_every=7\n' >"$c/keys/exp"
printf 'radius_dist=lognormal\nr_sigma=0.3\nbox0=30\nbox1=20\nperiodic_x=1\n' >"$c/keys/poly"
printf 'drive=spring\nconfine=stress\nwall_rough=glued\nk_drive=1e4\np_normal=500\n' >"$c/keys/slider"
cp "$here"/../../port/host/experiments/*.exp "$c/exp/"
echo "seeds.sh: $(find "$c" -type f | wc -l) seeds in $c"
