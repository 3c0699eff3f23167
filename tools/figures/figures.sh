#!/usr/bin/env bash
# figures.sh - `make figures`: runs the paper's three named experiments (demsim run
# exp=paper-u5, paper-u0.5, paper-u0.05), checks each with demsim verify, and draws the
# paper's figures with gnuplot into OUT/ (PNG), with the numbers behind them in
# OUT/summary.txt; then copies the PNGs to DOCS/ (the ones the README shows). Beyond the
# paper, it also runs exp=poly-lognormal (polydisperse discs) and draws fig_poly.png.
#
# Usage: bash tools/figures/figures.sh path/to/demsim OUT [DOCS]
# Environment: FIG_TERM=png (default: libgd, 256 colours, a few tens of KB per figure)
#              or pngcairo (antialiased; 3 to 10 times larger files).
set -euo pipefail
DEMSIM=${1:?usage: figures.sh path/to/demsim OUT [DOCS]}
OUT=${2:?usage: figures.sh path/to/demsim OUT [DOCS]}
DOCS=${3:-}
HERE=$(cd "$(dirname "$0")" && pwd)
case $DEMSIM in /*) ;; *) DEMSIM=$PWD/$DEMSIM ;; esac
case $DOCS in /* | '') ;; *) DOCS=$PWD/$DOCS ;; esac
START=$(date +%s.%N)

if ! command -v gnuplot >/dev/null 2>&1; then
  cat >&2 <<'MSG'
make figures: gnuplot is not installed. Install it (Debian, Ubuntu) with
    sudo apt-get install -y gnuplot-nox
(as root without sudo: apt-get install -y gnuplot-nox; or `make deps`), then run make figures again.
MSG
  exit 1
fi
TERMINAL=${FIG_TERM:-png}
if ! gnuplot -e "set terminal $TERMINAL" >/dev/null 2>&1; then
  for t in png pngcairo; do
    if gnuplot -e "set terminal $t" >/dev/null 2>&1; then TERMINAL=$t; break; fi
  done
  if ! gnuplot -e "set terminal $TERMINAL" >/dev/null 2>&1; then
    echo "make figures: this gnuplot has neither the png nor the pngcairo terminal (Debian: gnuplot-nox has both)" >&2
    exit 1
  fi
  echo "figures: terminal ${FIG_TERM:-png} not available, using $TERMINAL" >&2
fi

mkdir -p "$OUT/data"
OUT=$(cd "$OUT" && pwd)
D=$OUT/data
cd "$D"
rm -f ./*.png

gp() {  # gp script.gp 'gnuplot assignments'
  gnuplot -e "term='$TERMINAL'; $2" "$HERE/$1"
}
# col FILE NAME: the value of column NAME in the last row of a CSV.
col() { awk -F, -v name="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i; next } END { print $c }' "$1"; }
# key FILE.run NAME: a setting of a run's sidecar.
key() { grep "^$2=" "$1" | cut -d= -f2-; }

# ---- the runs ----------------------------------------------------------------------------
echo "figures: running the experiments"
"$DEMSIM" run exp=paper-u5 series=u5.csv discs=u5.discs.csv stress=u5.stress.csv contacts=u5.contacts.csv
"$DEMSIM" run exp=paper-u0.5 series=u0.5.csv
"$DEMSIM" run exp=paper-u0.05 series=u0.05.csv contacts=u0.05.contacts.csv
# The sign reading of eq (9) (static = kinetic friction), for Figs 5-7 beside the map's.
"$DEMSIM" run exp=paper-sign-u5 series=s5.csv
"$DEMSIM" run exp=paper-sign-u0.5 series=s0.5.csv
"$DEMSIM" run exp=paper-sign-u0.05 series=s0.05.csv contacts=s0.05.contacts.csv
for r in u5 u0.5 u0.05 s5 s0.5 s0.05; do
  printf 'figures: demsim verify %s.csv: ' "$r"
  "$DEMSIM" verify "$r.csv"
done

# t0: the time shear started (the run ends shear_time after it); s0: its step.
declare -A T0 S0 U DUR
for r in u5 u0.5 u0.05 s5 s0.5 s0.05; do
  U[$r]=$(key "$r.csv.run" U)
  DUR[$r]=$(key "$r.csv.run" shear_time)
  dt=$(key "$r.csv.run" dt)
  T0[$r]=$(awk -F, -v st="${DUR[$r]}" 'END { printf "%.9g", $2 - st }' "$r.csv")
  S0[$r]=$(awk -v t0="${T0[$r]}" -v dt="$dt" 'BEGIN { printf "%d", t0 / dt + 0.5 }')
  awk -F, -v U="${U[$r]}" -v t0="${T0[$r]}" -f "$HERE/series.awk" "$r.csv" >"$r.dat"
done
DT=$(key u5.csv.run dt)
BOX="$(col u5.csv wall_left_x) $(col u5.csv wall_right_x) $(col u5.csv wall_bottom_y) $(col u5.csv wall_top_y)"
read -r XL XR YB YT <<<"$BOX"
# step_at S0 SECONDS EVERY: the first multiple of EVERY at or after S0 + SECONDS/dt.
step_at() { awk -v s0="$1" -v sec="$2" -v dt="$DT" -v e="$3" 'BEGIN { s = s0 + int(sec / dt + 0.5); printf "%d", int((s + e - 1) / e) * e }'; }

# ---- Fig 3 and Fig 4 (U = 5): stresses, force chains, principal compressions -----------------
SE=$(key u5.csv.run stress_every)
CE=$(key u5.csv.run contacts_every)
[ "$SE" = "$CE" ] || { echo "figures: paper-u5 needs stress_every = contacts_every" >&2; exit 1; }
frames=""; chains=""; labels=""
for sec in 0 2 10; do
  s=$(step_at "${S0[u5]}" "$sec" "$SE")
  awk -F, -v step="$s" -f "$HERE/frame.awk" u5.stress.csv >"frame_$sec.dat"
  awk -F, -v step="$s" -f "$HERE/chains.awk" u5.stress.csv u5.contacts.csv >"chains_$sec.dat"
  frames="$frames frame_$sec.dat"; chains="$chains chains_$sec.dat"
  labels="$labels|$(awk -v s="$s" -v s0="${S0[u5]}" -v dt="$DT" 'BEGIN { printf "%.3g s of shear", (s - s0) * dt }')"
done
labels=${labels#|}
gp fig3_stress.gp "frames='${frames# }'; chains='${chains# }'; labels='$labels'; box='$BOX'; U='${U[u5]}'; out='fig3_stress.png'"
gp fig4_compression.gp "frames='frame_0.dat frame_10.dat'; labels='$(echo "$labels" | cut -d'|' -f1)|$(echo "$labels" | cut -d'|' -f3)'; box='$BOX'; U='${U[u5]}'; out='fig4_compression.png'"

# ---- Figs 5-7: dissipation rate per unit U ------------------------------------------------
gp fig5_7_dissipation.gp "files='u5.dat u0.5.dat u0.05.dat'; speeds='${U[u5]} ${U[u0.5]} ${U[u0.05]}'; durations='${DUR[u5]} ${DUR[u0.5]} 20'; reading='eq (9) as printed, capped at the Coulomb limit (friction\\_law=rate\\_capped: exp=paper-u*)'; out='fig5_7_dissipation.png'"
gp fig5_7_dissipation.gp "files='s5.dat s0.5.dat s0.05.dat'; speeds='${U[s5]} ${U[s0.5]} ${U[s0.05]}'; durations='${DUR[s5]} ${DUR[s0.5]} 20'; reading='the sign reading of eq (9), static = kinetic friction (friction\\_law=coulomb: exp=paper-sign-u*)'; out='fig5_7_dissipation_sign.png'"

# ---- Fig 8 (U = 5): displacements, velocity profile, corners ----------------------------------
OE=$(key u5.csv.run output_every)
disps=""; dl=""; k=0
for w in "0 1.5" "1.5 3" "3 4.5" "4.5 6"; do
  read -r a b <<<"$w"; k=$((k + 1))
  awk -F, -v a="$(step_at "${S0[u5]}" "$a" "$OE")" -v b="$(step_at "${S0[u5]}" "$b" "$OE")" \
      -f "$HERE/displacement.awk" u5.discs.csv >"disp_$k.dat"
  disps="$disps disp_$k.dat"; dl="$dl|$a-$b s"
done
dl="displacement ${dl#|}"
NB=$(awk -v a="$YB" -v b="$YT" 'BEGIN { printf "%d", (b - a) / 2 + 0.5 }')  # bins of one diameter
for w in "0 1.5" "1.5 5.5"; do
  read -r a b <<<"$w"
  awk -F, -v t0="${T0[u5]}" -v ta="$a" -v tb="$b" -v U="${U[u5]}" -v ylo="$YB" -v yhi="$YT" -v nb="$NB" \
      -f "$HERE/profile.awk" u5.discs.csv >"profile_$a.dat"
done
SIDE=$(awk -v a="$XL" -v b="$XR" 'BEGIN { printf "%.6g", (b - a) / 3 }')
awk -F, -v t0="${T0[u5]}" -v xl="$XL" -v xr="$XR" -v yb="$YB" -v yt="$YT" -v side="$SIDE" \
    -f "$HERE/corners.awk" u5.discs.csv >corners.dat
gp fig8_motion.gp "disps='${disps# }'; labels='$dl'; profiles='profile_0.dat profile_1.5.dat'; plabels='0-1.5 s|1.5-5.5 s'; corners='corners.dat'; box='$BOX'; U='${U[u5]}'; out='fig8_motion.png'"

# ---- the energy ledger -----------------------------------------------------------------------
gp energy_ledger.gp "files='u5.dat u0.05.dat'; speeds='${U[u5]} ${U[u0.05]}'; t0s='${T0[u5]} ${T0[u0.05]}'; out='energy_ledger.png'"

# ==== beyond the paper: polydisperse discs (fig_poly.png) ====================================
# exp=poly-lognormal (lognormal radii, mass and inertia from the radius; U = 0.5, 300 s of
# shear) next to the paper's packing at the same U for as long (exp=paper-u0.5
# shear_time=300): (a) the polydisperse packing at POLY_AT s of shear, coloured by -sigma22,
# with its force chains; (b) the radius distribution: intended (radius_dist) against the
# radii RSA accepted, in this run and pooled over seeds 1..POLY_SEEDS (fills only,
# shear_time=0); (c) the friction dissipation rate per unit U, 1 s means.
POLY_AT=30
POLY_SEEDS=20
echo "figures: running the polydisperse experiment (exp=poly-lognormal) and the paper's packing at its U"
"$DEMSIM" run exp=poly-lognormal series=poly.csv stress=poly.stress.csv contacts=poly.contacts.csv
"$DEMSIM" run exp=paper-u0.5 shear_time="$(key poly.csv.run shear_time)" series=mono.csv stress=mono.stress.csv
for r in poly mono; do
  printf 'figures: demsim verify %s.csv: ' "$r"
  "$DEMSIM" verify "$r.csv"
  U[$r]=$(key "$r.csv.run" U)
  DUR[$r]=$(key "$r.csv.run" shear_time)
  T0[$r]=$(awk -F, -v st="${DUR[$r]}" 'END { printf "%.9g", $2 - st }' "$r.csv")
  S0[$r]=$(awk -v t0="${T0[$r]}" -v dt="$DT" 'BEGIN { printf "%d", t0 / dt + 0.5 }')
  awk -F, -v U="${U[$r]}" -v t0="${T0[$r]}" -f "$HERE/series.awk" "$r.csv" >"$r.dat"
  awk -v w=1 -f "$HERE/blocks.awk" "$r.dat" >"$r.blocks"
  awk -F, 'NR > 1 && $1 == 0 { print $6 }' "$r.stress.csv" >"$r.radii"   # the RSA discs
done
[ "${U[poly]}" = "${U[mono]}" ] || { echo "figures: poly-lognormal and paper-u0.5 need the same U" >&2; exit 1; }
# LOCK: the time of shear from which every disc stays below 1e-3 U (-1: still moving in the last 0.5 s).
declare -A LOCK
for r in poly mono; do
  LOCK[$r]=$(awk '!/^#/ && $1 > 0 { if ($13 > 1e-3) last = $1; end = $1 } END { printf "%.6g", (last < end - 0.5) ? last : -1 }' "$r.dat")
done
for s in $(seq 1 "$POLY_SEEDS"); do
  "$DEMSIM" run exp=poly-lognormal seed="$s" shear_time=0 output_every=10000000 series=pool_$s.csv discs=pool_$s.discs.csv >/dev/null
  awk -F, 'NR > 1 && $1 == 0 { print $10 }' pool_$s.discs.csv
done >pool.radii
PBOX="$(col poly.csv wall_left_x) $(col poly.csv wall_right_x) $(col poly.csv wall_bottom_y) $(col poly.csv wall_top_y)"
[ "$(key poly.csv.run stress_every)" = "$(key poly.csv.run contacts_every)" ] || { echo "figures: poly-lognormal needs stress_every = contacts_every" >&2; exit 1; }
s=$(step_at "${S0[poly]}" "$POLY_AT" "$(key poly.csv.run stress_every)")
awk -F, -v step="$s" -f "$HERE/frame.awk" poly.stress.csv >poly_frame.dat
awk -F, -v step="$s" -f "$HERE/chains.awk" poly.stress.csv poly.contacts.csv >poly_chains.dat
flabel=$(awk -v s="$s" -v s0="${S0[poly]}" -v dt="$DT" 'BEGIN { printf "%.3g s of shear", (s - s0) * dt }')
awk -v dist="$(key poly.csv.run radius_dist)" -v radius="$(key poly.csv.run radius)" -v sigma="$(key poly.csv.run r_sigma)" \
    -v rmin="$(key poly.csv.run r_min)" -v rmax="$(key poly.csv.run r_max)" -v expo="$(key poly.csv.run r_exponent)" \
    -v lo=0.4 -v hi=2.4 -v w=0.1 -f "$HERE/radius_hist.awk" poly.radii pool.radii >poly_hist.dat
# The legend of (b): counts and mean radii from the comment lines of radius_hist.awk.
hnames=$(awk -v seeds="$POLY_SEEDS" '/^# intended/ { split($0, a, "mean radius "); i = a[2] + 0; d = $3; gsub(/[():]/, "", d) }
  /^# run:/ { nr = $3; split($0, a, "mean radius "); mr = a[2] + 0 }
  /^# pool:/ { np = $3; split($0, a, "mean radius "); mp = a[2] + 0 }
  END { printf "accepted, seeds 1-%d: %d discs, mean r %.3f|accepted, this run: %d discs, mean r %.3f|intended: %s, mean r %.3f", seeds, np, mp, nr, mr, d, i }' poly_hist.dat)
names="polydisperse (exp=poly-lognormal, $(wc -l <poly.radii) discs)|paper (exp=paper-u0.5, $(wc -l <mono.radii) unit discs)"
gp fig_poly.gp "frame='poly_frame.dat'; chains='poly_chains.dat'; flabel='$flabel'; box='$PBOX'; hist='poly_hist.dat'; hnames='$hnames'; blocks='poly.blocks mono.blocks'; names='$names'; locks='${LOCK[poly]} ${LOCK[mono]}'; U='${U[poly]}'; duration='${DUR[poly]}'; bw='1'; out='fig_poly.png'"

# ==== beyond the paper: the spring-slider (fig_slider.png) ====================================
# exp=spring-slider: constant normal stress, spring drive, glued belts, static/kinetic
# friction. (a) mu_top against time with the catalogued drops; (b) the distributions of
# the drop sizes and of the friction-rate events' energies, N(> size).
echo "figures: running the spring-slider experiment (exp=spring-slider)"
"$DEMSIM" run exp=spring-slider series=slider.csv contacts=slider.contacts.csv
printf 'figures: demsim verify slider.csv: '
"$DEMSIM" verify slider.csv
SL_FROM=40  # after the spring first loaded the packing (the first slip)
SL_T0=$(awk -F, 'NR > 1 && $3 == "shear" { print $2; exit }' slider.csv)
"$DEMSIM" analyze slider.csv drop_signal=mu_top drop_min=0.01 t_from="$(awk -v a="$SL_T0" -v b="$SL_FROM" 'BEGIN { printf "%.9g", a + b }')" \
  output=drops >slider.drops.csv
"$DEMSIM" analyze slider.csv drop_signal=mu_top drop_min=0.01 \
  t_from="$(awk -v a="$SL_T0" -v b="$SL_FROM" 'BEGIN { printf "%.9g", a + b }')" events=slider.events.csv contacts=slider.contacts.csv >slider.summary.csv
awk -F, -v t0="$SL_T0" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next } $c["phase"] == "shear" { print $2 - t0, $c["mu_top"], $c["friction_rate"], $c["wall_top_y"], $c["spring_stretch"] }' slider.csv >slider.dat
awk -F, -v t0="$SL_T0" 'NR > 1 { print $2 - t0, $5, $6, $7 }' slider.drops.csv >slider_drops.dat
# N(> size): drops (size = the fall of mu_top) and events (energy), ranked.
awk -F, 'NR > 1 { print $7 }' slider.drops.csv | sort -g -r | awk '{ print $1, NR }' >slider_drop_ccdf.dat
awk -F, 'NR > 1 && $9 == 0 { print $5 }' slider.events.csv | sort -g -r | awk '{ print $1, NR }' >slider_event_ccdf.dat
gp fig_slider.gp "series='slider.dat'; drops='slider_drops.dat'; dccdf='slider_drop_ccdf.dat'; eccdf='slider_event_ccdf.dat'; from='$SL_FROM'; duration='$(key slider.csv.run shear_time)'; out='fig_slider.png'"

# ---- the numbers -----------------------------------------------------------------------------
{
  echo "# make figures: the numbers behind the figures (tools/figures/figures.sh)"
  echo "Figs 5-7, friction_law=rate_capped (exp=paper-u*):"
  for r in u5 u0.5 u0.05; do awk -v U="${U[$r]}" -f "$HERE/summary_series.awk" "$r.dat"; done
  echo "Figs 5-7, the sign reading (exp=paper-sign-u*):"
  for r in s5 s0.5 s0.05; do awk -v U="${U[$r]}" -f "$HERE/summary_series.awk" "$r.dat"; done
  for r in u5 u0.5 u0.05 s5 s0.5 s0.05; do
    "$DEMSIM" analyze "$r.csv" | awk -F, -v r="$r" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
      { printf "demsim analyze %s.csv: quiet_fraction %.3f, window_cv %.2f, wall_share %.2f, mean_quiet %.2f s, longest_quiet %.2f s, n_events %d, jam_time %s\n",
               r, $c["quiet_fraction"], $c["window_cv"], $c["wall_share"], $c["mean_quiet"], $c["longest_quiet"], $c["n_events"], $c["jam_time"] }'
  done
  echo "U = ${U[s0.05]}, sign reading, where the friction goes:"
  awk -F, -v t0="${T0[s0.05]}" -f "$HERE/summary_contacts.awk" s0.05.contacts.csv
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    { printf "spring-slider (from %s s of shear): %d mu_top drops (>= 0.01), mean %.4f, largest %.4f, exponent of N(>drop) %.2f, mean recurrence %.2f s (cv %.2f); quiet_fraction %.3f, %d events, b %.2f +- %.2f, wall_share %s, multi-zone events %s, mean hot-contact share %.2f\n",
             from, $c["n_drops"], $c["mean_drop"], $c["max_drop"], $c["drop_beta"], $c["mean_recurrence"], $c["cv_recurrence"],
             $c["quiet_fraction"], $c["n_events"], $c["b_value"], $c["b_error"], $c["wall_share"], $c["n_multizone"], $c["mean_hot_share"] }' from="$SL_FROM" slider.summary.csv
  echo "Fig 8 (U = ${U[u5]}): mean vx/U by height (bin centre: mean vx/U, mean |vx|/U, mean |v|/U)"
  for a in 0 1.5; do
    printf '  from %s s:' "$a"
    awk '{ printf "  y=%g: %.3f %.3f %.3f;", $1, $2, $3, $4 }' "profile_$a.dat"; echo
  done
  awk 'NR == 1 { printf "Fig 8: discs per corner square (side %s) at the start of shear: BL %d BR %d TL %d TR %d", side, $2, $3, $4, $5 }
       { last = $0 } END { split(last, f, " "); printf "; at the end (%.1f s): BL %d BR %d TL %d TR %d\n", f[1], f[2], f[3], f[4], f[5] }' \
      side="$SIDE" <(awk '$1 >= 0' corners.dat)
  for sec in 0 10; do
    # Mean direction of the principal compressions, weighted by magnitude (doubled angles).
    awk -v sec="$sec" '{ if ($7 > 0) { c += $7 * cos(2 * $8); s += $7 * sin(2 * $8); w += $7 } }
         END { a = atan2(s, c) / 2; if (a < 0) a += atan2(0, -1); printf "Fig 4: at %s s of shear the compressions point on average at %.0f deg (alignment %.2f: 0 random, 1 parallel)\n", sec, a * 180 / atan2(0, -1), sqrt(c * c + s * s) / w }' "frame_$sec.dat"
  done
  echo "U = ${U[u0.05]}, where the friction goes (contacts= every $(key u0.05.csv.run contacts_every) steps):"
  awk -F, -v t0="${T0[u0.05]}" -f "$HERE/summary_contacts.awk" u0.05.contacts.csv
  for r in u5 u0.05; do
    awk -v r="$r" '!/^#/ { last = $0 } END { split(last, f, " "); printf "energy ledger %s: w_walls %.4g, friction disc-disc %.4g, disc-wall %.4g, viscous %.4g, d(kinetic+elastic) %.4g, residual %.3g (%.2g of w_walls)\n", r, f[5], f[7], f[8], f[9], f[6], f[10], f[10] / f[5] }' "$r.dat"
  done
  echo "Beyond the paper, polydisperse discs (fig_poly): exp=poly-lognormal against exp=paper-u0.5 shear_time=${DUR[poly]}, U = ${U[poly]}"
  grep '^#' poly_hist.dat | sed 's/^# /  radii, /'
  for r in poly mono; do
    # Nominal area fraction after consolidation: sum pi r^2 over the box at the end (walls fixed in shear).
    rbox="$(col "$r.csv" wall_left_x) $(col "$r.csv" wall_right_x) $(col "$r.csv" wall_bottom_y) $(col "$r.csv" wall_top_y)"
    awk -v r="$r" -v box="$rbox" '{ a += atan2(0, -1) * $1 * $1; n++ }
         END { split(box, b, " "); printf "  %s: %d discs, nominal area fraction after consolidation (sum pi r^2 / box area) %.4f\n", r, n, a / ((b[2] - b[1]) * (b[4] - b[3])) }' "$r.radii"
    awk -v U="${U[$r]}" -f "$HERE/summary_series.awk" "$r.dat" | sed "s/^  /    /; s/^U=/  $r: U=/"
    printf '    every disc below 1e-3 U from %s s of shear on (-1: not locked)\n' "${LOCK[$r]}"
    # demsim analyze over all of the shear, and (when it locked) until it locked.
    for w in all prelock; do
      tt=""
      if [ $w = prelock ]; then
        [ "${LOCK[$r]}" = -1 ] && continue
        tt="t_to=$(awk -v a="${T0[$r]}" -v b="${LOCK[$r]}" 'BEGIN { printf "%.9g", a + b }')"
      fi
      "$DEMSIM" analyze "$r.csv" $tt | awk -F, -v w="$w" -v U="${U[$r]}" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
        { printf "    demsim analyze (%s): duration %.1f s, mean rate/U %.4g, quiet_fraction %.4f, cv_rate %.3f, n_events %d, b_value %.3f +- %.3f (n_b %d)\n",
                 w == "all" ? "all of the shear" : "until locked", $c["duration"], $c["mean_rate"] / U, $c["quiet_fraction"], $c["cv_rate"], $c["n_events"], $c["b_value"], $c["b_error"], $c["n_b"] }'
    done
  done
} >"$OUT/summary.txt"
cat "$OUT/summary.txt"

mv ./*.png "$OUT/"
if [ -n "$DOCS" ]; then
  mkdir -p "$DOCS"
  cp "$OUT"/fig3_stress.png "$OUT"/fig4_compression.png "$OUT"/fig5_7_dissipation.png "$OUT"/fig5_7_dissipation_sign.png \
     "$OUT"/fig8_motion.png "$OUT"/energy_ledger.png "$OUT"/fig_poly.png "$OUT"/fig_slider.png "$DOCS/"
fi
echo "figures: $(cd "$OUT" && ls ./*.png | sed 's|^\./||' | tr '\n' ' ')in $OUT${DOCS:+ (copied to $DOCS)}"
ls -l "$OUT"/*.png | awk '{ printf "  %s %d KB\n", $NF, ($5 + 512) / 1024 }'
awk -v s="$START" -v e="$(date +%s.%N)" 'BEGIN { printf "figures: done in %.1f s\n", e - s }'
