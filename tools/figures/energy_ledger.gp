# energy_ledger.gp - the energy ledger of runs (README "Energy ledger"): the work of the
# walls on the discs (line) against the stacked terms it went into: the change of
# kinetic + elastic energy, viscous dissipation, friction in disc-disc contacts and in
# disc-wall contacts; below, the residual (the integrator's error) on its own scale.
# Called by figures.sh with: files="a.dat b.dat" (series.awk), speeds="5 0.05",
# t0s="4.299 4.299" (start of shear, for the marker), out="file.png"
if (!exists("term")) { term = "png" }
set encoding utf8
if (term eq "pngcairo") { set terminal pngcairo size 800,560 font "sans,9" } else { set terminal png size 800,560 font "sans,9" }
set output out
n = words(files)
set multiplot title "Energy ledger: wall work = Δ(kinetic + elastic) + viscous + friction (disc-disc, disc-wall) + residual" font "sans,10"
w = 1.0 / n
set lmargin 11
set rmargin 2
do for [k = 1:n] {
  f = word(files, k)
  t0 = real(word(t0s, k))
  # Top: the stack.
  set origin (k - 1) * w, 0.34
  set size w, 0.62
  set title sprintf("U = %s", word(speeds, k)) offset 0, -0.5
  unset xlabel
  set format x ""
  set ylabel "energy (cumulative)"
  set format y "%.1t·10^{%T}"
  set key top left font "sans,8" samplen 2 reverse Left
  set grid lc rgb "#e8e8e8"
  set xrange [0:*]
  set autoscale xfixmax
  set yrange [0:*]
  set arrow 1 from t0, graph 0 to t0, graph 1 nohead dt 2 lc rgb "#808080"
  set label 1 "shear starts" at t0, graph 0.04 offset 0.5, 0 font "sans,8" tc rgb "#606060" front
  # 11: t; 6: dE; 9: d_viscous; 7: d_dd; 8: d_dw; 5: w_walls
  plot f using 11:($6 + $9 + $7 + $8):($6 + $9 + $7) with filledcurves lc rgb "#92c5de" title "friction disc-wall", \
       f using 11:($6 + $9 + $7):($6 + $9) with filledcurves lc rgb "#f4a582" title "friction disc-disc", \
       f using 11:($6 + $9):6 with filledcurves lc rgb "#d9d9d9" title "viscous", \
       f using 11:6:(0) with filledcurves lc rgb "#b8e186" title "Δ(kinetic + elastic)", \
       f using 11:5 with lines lw 2 lc rgb "black" title "work of the walls"
  unset arrow 1; unset label 1
  # Bottom: the residual, relative to the wall work.
  set origin (k - 1) * w, 0.0
  set size w, 0.36
  unset title
  set xlabel "time since the start of the run"
  set format x "%g"
  set ylabel "residual"
  set format y "%g"
  set yrange [*:*]
  set key top left font "sans,8"
  set arrow 1 from t0, graph 0 to t0, graph 1 nohead dt 2 lc rgb "#808080"
  stats f using (rlast = $10, wlast = $5) nooutput   # the last row's residual and wall work
  plot f using 11:10 with lines lw 1.5 lc rgb "#b2182b" \
       title sprintf("e\\_residual (at the end: %.2g of the wall work)", rlast / wlast)
  unset arrow 1
}
unset multiplot
