# fig5_7_dissipation.gp - the paper's Figs 5-7: friction dissipation rate against the time
# since the start of shear, for U = 5, 0.5 and 0.05, each per unit wall speed
# (friction_rate / U) on the same logarithmic scale: the total, and its disc-disc part
# (the rest is the sliding of discs on the walls; values below the axis are drawn on it). Called by figures.sh with:
#   files="a.dat b.dat c.dat" (series.awk), speeds="5 0.5 0.05", durations="20 60 200",
#   reading="the friction law's name (the subtitle)", out="file.png"
if (!exists("term")) { term = "pngcairo" }
set encoding utf8
if (term eq "pngcairo") { set terminal pngcairo size 800,640 font "sans,9" } else { set terminal png size 800,640 font "sans,9" }
set output out
ymax = 0
do for [k = 1:3] {
  stats word(files, k) using 1:2 nooutput
  if (STATS_max_y > ymax) { ymax = STATS_max_y }
}
# A log scale: the quiet stretches and the bursts differ by four decades or more.
set logscale y
set format y "10^{%T}"
ymin = ymax * 1e-5
set yrange [ymin : ymax * 2]
set ylabel "dissipation rate / U"
set key top right horizontal font "sans,8" opaque
set grid ytics lc rgb "#e0e0e0"
set multiplot layout 3, 1 margins 0.09, 0.97, 0.07, 0.91 spacing 0, 0.07 \
    title sprintf("Figs 5-7: friction dissipation rate per unit wall speed (friction\\_rate / U), same scale for the three U\n%s; time from the start of shear", exists("reading") ? reading : "") font "sans,10"
do for [k = 1:3] {
  f = word(files, k)
  set title sprintf("U = %s (the first %s s of shear)", word(speeds, k), word(durations, k)) offset 0, -0.6
  set xrange [0 : real(word(durations, k))]
  if (k == 3) { set xlabel "time since the start of shear" } else { unset xlabel }
  plot f using 1:($3 > ymin ? $3 : ymin) with lines lw 1 lc rgb "#d6604d" title "disc-disc contacts", \
       f using 1:2 with lines lw 1 lc rgb "black" title "total (disc-disc + disc-wall)"
}
unset multiplot
