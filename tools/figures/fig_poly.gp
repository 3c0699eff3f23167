# fig_poly.gp - beyond the paper: polydisperse discs (exp=poly-lognormal) next to the
# paper's unit discs at the same U. Three panels:
#   (a) the polydisperse packing at one time of shear: discs coloured by -sigma22
#       (compression positive) with the force chains, as in Fig 3;
#   (b) the radius distribution: the intended density against the radii random
#       sequential addition accepted (the run, and the pool of several seeds);
#   (c) the friction dissipation rate per unit U (block means) against the time since
#       the start of shear, the polydisperse run and the paper's packing.
# Called by figures.sh with:
#   frame="f.dat" (frame.awk), chains="c.dat" (chains.awk), flabel="...", box="xl xr yb yt",
#   hist="h.dat" (radius_hist.awk), hnames="a|b|c" (its three curves: pool, run, intended),
#   blocks="poly.blocks mono.blocks"
#   (blocks.awk), names="a|b", locks="t1 t2" (time of locking, -1 if none), U="0.5",
#   duration="300", bw="1" (block width), out="file.png"
if (!exists("term")) { term = "png" }
set encoding utf8
if (term eq "pngcairo") { set terminal pngcairo size 800,800 font "sans,9" } else { set terminal png size 800,800 font "sans,9" }
set output out
xl = real(word(box, 1)); xr = real(word(box, 2)); yb = real(word(box, 3)); yt = real(word(box, 4))
name(i) = system(sprintf("echo '%s' | cut -d'|' -f%d", names, i))
hname(i) = system(sprintf("echo '%s' | cut -d'|' -f%d", hnames, i))

set multiplot title sprintf("Polydisperse discs (lognormal radii) in the paper's box at U = %s: packing, radii, dissipation", U) font "sans,10"

# ---- (a) the packing ----
stats frame using 5 nooutput
cmax = STATS_max
stats chains using 5 nooutput
fnmax = STATS_max; fnlo = STATS_mean
lwmax = 4.0
inclass(fn, m) = (fn > fnlo && fn > (m - 1) * fnmax / 8.0 && fn <= m * fnmax / 8.0) ? 1 : NaN
set lmargin at screen 0.02; set rmargin at screen 0.445
set bmargin at screen 0.43; set tmargin at screen 0.89
set size ratio -1
set xrange [xl - 0.2 : xr + 0.2]
set yrange [yb - 0.2 : yt + 0.2]
unset xtics; unset ytics; unset key; unset border
set palette defined (0 "#fff7ec", 0.35 "#fdbb84", 0.7 "#e34a33", 1 "#7f0000")
set cbrange [0 : cmax]
set cbtics font "sans,8"
set colorbox vertical user origin 0.455, 0.47 size 0.015, 0.38
set style fill solid 1.0 border rgb "#606060"
set object 1 rectangle from xl, yb to xr, yt fillstyle empty border rgb "black" lw 2 front
set title sprintf("(a) %s: disc colour −σ_{22};\nlines: contacts with normal force above the mean", flabel) font "sans,9"
plot frame using 1:2:3:5 with circles lc palette, \
     for [m = 1:8] chains using 1:2:($3 * inclass($5, m)):4 with vectors nohead lc rgb "black" lw (lwmax * m / 8.0)
unset object 1
unset colorbox
set style fill solid 0.5 border

# ---- (b) the radius distribution ----
set size noratio
set lmargin at screen 0.615; set rmargin at screen 0.98
set bmargin at screen 0.47; set tmargin at screen 0.89
set border
set xtics font "sans,8"; set ytics font "sans,8"
set autoscale
set xrange [0.4 : 2.4]
stats hist using 4 nooutput
hmax = STATS_max
stats hist using 3 nooutput
if (STATS_max > hmax) { hmax = STATS_max }
set yrange [0 : 1.35 * hmax]
set xlabel "radius"
set ylabel "probability density" offset 1, 0
set key top right Left reverse font "sans,8" samplen 2
set title "(b) radii: the distribution (radius\\_dist) and the\nradii random sequential addition accepted" font "sans,9"
plot hist using 1:4 with boxes fs solid 0.35 lc rgb "#9ecae1" title hname(1), \
     hist using 1:3 with histeps lw 2 lc rgb "#d6604d" title hname(2), \
     hist using 1:2 with lines lw 2 lc rgb "black" title hname(3)

# ---- (c) the dissipation rate ----
set lmargin at screen 0.09; set rmargin at screen 0.98
set bmargin at screen 0.06; set tmargin at screen 0.32
set logscale y
set format y "10^{%T}"
set xrange [0 : real(duration)]
set yrange [*:*]
stats word(blocks, 1) using 2 nooutput
ymax = STATS_max
stats word(blocks, 2) using 2 nooutput
if (STATS_max > ymax) { ymax = STATS_max }
ymin = ymax * 1e-3
set yrange [ymin : ymax * 3]
set xlabel "time since the start of shear"
set ylabel "dissipation rate / U"
set grid ytics lc rgb "#e0e0e0"
set key bottom right vertical font "sans,8" opaque
set title sprintf("(c) friction dissipation rate per unit U, %s s means: total (thick) and its disc-disc part (thin)\narrows: from then on every disc is below 10^{-3} U (locked; only the wall contacts slide)", bw) font "sans,9"
array col[2] = ["#b2182b", "#2166ac"]
do for [k = 1:2] {
  t = real(word(locks, k))
  if (t >= 0) {
    set arrow k from t, ymax * 2.8 to t, ymax * 1.15 lc rgb col[k] lw 2 filled
    set label k sprintf("%.0f s", t) at t, ymax * 2.2 offset 0.8, 0 left font "sans,8" tc rgb col[k]
  }
}
plot word(blocks, 1) using 1:2 with lines lw 2 lc rgb col[1] title name(1), \
     word(blocks, 1) using 1:($3 > ymin ? $3 : ymin) with lines lw 1 lc rgb col[1] notitle, \
     word(blocks, 2) using 1:2 with lines lw 2 lc rgb col[2] title name(2), \
     word(blocks, 2) using 1:($3 > ymin ? $3 : ymin) with lines lw 1 lc rgb col[2] notitle
unset multiplot
