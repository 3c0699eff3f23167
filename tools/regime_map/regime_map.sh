#!/usr/bin/env bash
# regime_map.sh - which reading of eq (9) reproduces which of the paper's three regimes:
# the paper's packing (exp=paper-u0.05's constants and protocol, seeds SEEDS) sheared at
# every U of US with every friction law of LAWS for SHEAR_TIME seconds, JOBS processes at
# a time; one CSV row per run (docs/paper.md "The regime map" explains the columns), and
# the map drawn by regime_map.gp when gnuplot is there.
#
# Usage: tools/regime_map/regime_map.sh [DEMSIM [OUT_DIR]]   (make regime-map)
#   DEMSIM   default build/demsim;  OUT_DIR  default build/regime_map
# Environment: SEEDS (1..8), US (0.005 0.015 0.05 0.15 0.5 1.5 5), LAWS (coulomb rate
#   rate_capped static_kinetic), SHEAR_TIME (60), JOBS (2), EXTRA (more demsim keys, e.g.
#   "wall_rough=glued"), FIGURE (default OUT_DIR/regime_map.png; "" for none).
# Writes OUT_DIR/regime_map.csv; the runs (demsim sweep) in OUT_DIR/sweep/NNNN/, a row
# each in OUT_DIR/runs/. The sweep skips finished runs, so an interrupted map resumes
# where it stopped.
set -u
HERE=$(cd "$(dirname "$0")" && pwd)
DEMSIM=${1:-build/demsim}
OUT=${2:-build/regime_map}
SEEDS=${SEEDS:-"1 2 3 4 5 6 7 8"}
US=${US:-"0.005 0.015 0.05 0.15 0.5 1.5 5"}
LAWS=${LAWS:-"coulomb rate rate_capped static_kinetic"}
SHEAR_TIME=${SHEAR_TIME:-60}
JOBS=${JOBS:-2}
EXTRA=${EXTRA:-}
FIGURE=${FIGURE-$OUT/regime_map.png}
[ -x "$DEMSIM" ] || { echo "regime_map: no demsim at $DEMSIM (make first)" >&2; exit 2; }
DEMSIM=$(cd "$(dirname "$DEMSIM")" && pwd)/$(basename "$DEMSIM")
mkdir -p "$OUT/runs"

# The runs: one demsim sweep (resumable: finished runs are skipped) over a runs file, a
# line per (law, U, seed) in that order. The rate law (eq 9 as printed, uncapped) runs
# at the dt its stability error names for overlaps up to a radius, 2/(ck cs r / v0 * 6)
# = 6.667e-5 for the paper's discs; rows every 0.1 s. A run whose overlaps pass a disc
# radius goes on (on_deep_overlap=warn) and is marked so.
jobs_list() { for law in $LAWS; do for u in $US; do for s in $SEEDS; do echo "$law $u $s"; done; done; done; }
total=$(jobs_list | wc -l)
jobs_list | while read -r law u s; do
  dt=1e-3 every=100
  if [ "$law" = rate ]; then dt=6.666666666666667e-05; every=1500; fi
  echo "friction_law=$law U=$u seed=$s dt=$dt output_every=$every"
done >"$OUT/runs.txt"
t0=$(date +%s)
# shellcheck disable=SC2086
"$DEMSIM" sweep -j "$JOBS" out="$OUT/sweep" runs="$OUT/runs.txt" exp=paper-u0.05 shear_time="$SHEAR_TIME" \
  stress_every=1000000000 contacts_every=1000000000 on_deep_overlap=warn $EXTRA
[ -s "$OUT/sweep/summary.csv" ] || { echo "regime_map: the sweep wrote no summary" >&2; exit 1; }

# One run's row: law U seed DIR -> OUT/runs/<law>_<U>_<seed>.sum.
post_one() {
  local law=$1 u=$2 seed=$3 dir=$4
  local base="$OUT/runs/${law}_${u}_${seed}"
  local status=ok
  if [ "$(cat "$dir/done" 2>/dev/null)" != ok ]; then status=failed; grep -q "stability limit" "$dir/run.err" && status=timestep; fi
  grep -q "overlap exceeded a disc radius" "$dir/run.err" && status=deep_overlap
  local sum jam cv
  sum=$(tail -n +2 "$dir/summary.csv" 2>/dev/null | tail -n 1)
  if [ -z "$sum" ]; then
    echo "$law,$u,$seed,$status$(printf ',nan%.0s' $(seq 15))" >"$base.sum"
    return 0
  fi
  # Before a jam: the coefficient of variation of the rate over 0.5 s windows up to it.
  jam=$(echo "$sum" | cut -d, -f35)
  cv=$(echo "$sum" | cut -d, -f30)
  if [ "$jam" != nan ]; then
    cv=$("$DEMSIM" analyze "$dir/series.csv" t_to="$jam" format=csv 2>/dev/null | tail -n 1 | cut -d, -f30)
    [ -n "$cv" ] || cv=nan
  fi
  # quiet_fraction cv_rate window_cv(before a jam) wall_share jam_time n_events b_value
  # mean_quiet longest_quiet mean_rate n_drops mean_drop
  local mu
  mu=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "mu") c = i; if ($i == "phase") p = i }; next }
               $p == "shear" { s += $c; n++ } END { if (n) printf "%.6g", s / n; else printf "nan" }' "$dir/series.csv")
  echo "$sum" | awk -F, -v law="$law" -v u="$u" -v seed="$seed" -v st="$status" -v cv="$cv" -v mu="$mu" \
    '{ jam = $35; printf "%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s\n", law, u, seed, st,
       $11, $8, cv, $34, $35, (jam == "nan" ? 0 : 1), $14, $20, $32, $33, $6, mu, $36, $37, $31 }' >"$base.sum"
}
k=0
jobs_list | while read -r law u s; do
  k=$((k + 1))
  post_one "$law" "$u" "$s" "$OUT/sweep/$(printf %04d $k)"
done

CSV="$OUT/regime_map.csv"
echo "law,U,seed,status,quiet_fraction,cv_rate,window_cv,wall_share,jam_time,jammed,n_events,b_value,mean_quiet,longest_quiet,mean_rate,mean_mu,n_drops,mean_drop,n_quiet" >"$CSV"
for law in $LAWS; do for u in $US; do for s in $SEEDS; do cat "$OUT/runs/${law}_${u}_${s}.sum"; done; done; done >>"$CSV"
echo "regime_map: $total runs in $(($(date +%s) - t0)) s -> $CSV" >&2

# Per law and U: the median quiet fraction and its range, the largest window cv.
awk -F, 'NR > 1 { k = $1 " " $2; q[k] = q[k] " " $5; c[k] = c[k] " " $7; w[k] = w[k] " " $8; j[k] += $10; st[k] = st[k] ($4 == "ok" ? "" : " " $4); n[k]++ }
  END { for (k in q) print k, q[k], "|", c[k], "|", w[k], "|", j[k], n[k], st[k] }' "$CSV" >"$OUT/groups.txt"
/usr/bin/env python3 - "$CSV" "$OUT/regime_map.dat" >"$OUT/summary.txt" <<'PY'
import csv, sys, statistics as st
rows = list(csv.DictReader(open(sys.argv[1])))
dat = open(sys.argv[2], 'w')
def f(x):
    try: return float(x)
    except ValueError: return float('nan')
laws = []; us = []
for r in rows:
    if r['law'] not in laws: laws.append(r['law'])
    if r['U'] not in us: us.append(r['U'])
print('law            U      quiet median [range]     window_cv max  wall share  jammed  status')
for law in laws:
    for u in us:
        g = [r for r in rows if r['law'] == law and r['U'] == u]
        q = [f(r['quiet_fraction']) for r in g if f(r['quiet_fraction']) == f(r['quiet_fraction'])]
        c = [f(r['window_cv']) for r in g if f(r['window_cv']) == f(r['window_cv'])]
        w = [f(r['wall_share']) for r in g if f(r['wall_share']) == f(r['wall_share'])]
        bad = sorted(set(r['status'] for r in g if r['status'] != 'ok'))
        nan = float('nan')
        dat.write('%s %g %g %g %g %g %g\n' % (u, st.median(q) if q else nan, min(q) if q else nan, max(q) if q else nan,
                  st.median(c) if c else nan, max(c) if c else nan, st.median(w) if w else nan))
        print('%-14s %-6s %5.3f [%5.3f, %5.3f]   %6.2f      %5.2f      %d/%d   %s' % (
            law, u, st.median(q) if q else float('nan'), min(q) if q else float('nan'), max(q) if q else float('nan'),
            max(c) if c else float('nan'), st.median(w) if w else float('nan'),
            sum(int(r['jammed']) for r in g if r['jammed'] in ('0', '1')), len(g), ' '.join(bad) or 'ok'))
    dat.write('\n\n')  # one gnuplot index per law
print('laws (gnuplot index order): ' + ' '.join(laws))
PY
cat "$OUT/summary.txt"
if [ -n "$FIGURE" ]; then
  if command -v gnuplot >/dev/null 2>&1; then
    gnuplot -e "dat='$OUT/regime_map.dat'; out='$FIGURE'; laws='$LAWS'" "$HERE/regime_map.gp" &&
      echo "regime_map: figure $FIGURE" >&2
  else
    echo "regime_map: no gnuplot (make deps): no figure" >&2
  fi
fi
