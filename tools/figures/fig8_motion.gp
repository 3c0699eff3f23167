# fig8_motion.gp - the paper's Fig 8, the initial stage at U = 5: each disc's displacement
# over four windows (arrows at true scale from its position at the window's start; the
# walls move U x the window's length), the
# mean horizontal velocity across the box height in units of U (binned by height,
# averaged over two windows and all discs), and the discs in each corner against time.
# Called by figures.sh with:
#   disps="d1 d2 d3 d4" (displacement.awk), labels="a|b|c|d", profiles="p1 p2"
#   (profile.awk), plabels="a|b", corners="corners.dat", box="xl xr yb yt", U="5",
#   out="file.png"
if (!exists("term")) { term = "png" }
set encoding utf8
if (term eq "pngcairo") { set terminal pngcairo size 800,600 font "sans,9" } else { set terminal png size 800,600 font "sans,9" }
set output out
xl = real(word(box, 1)); xr = real(word(box, 2)); yb = real(word(box, 3)); yt = real(word(box, 4))
field(s, i) = system(sprintf("echo '%s' | cut -d'|' -f%d", s, i))
Uv = real(U)
set multiplot title sprintf("Fig 8: the initial stage at U = %s: displacements, mean velocity profile, corner crowding", U) font "sans,10"
# Four displacement panels in a 2 x 2 grid on the left; the profile and the corners right.
array ox[4] = [0.0, 0.315, 0.0, 0.315]
array oy[4] = [0.475, 0.475, 0.0, 0.0]
set size ratio -1
unset key
unset xtics; unset ytics
unset border
set xrange [xl - 0.2 : xr + 0.2]
set yrange [yb - 0.2 : yt + 0.2]
set object 1 rectangle from xl, yb to xr, yt fillstyle empty border rgb "black" lw 2 front
set style fill empty border rgb "#c0c0c0"
do for [k = 1:4] {
  set origin ox[k], oy[k]
  set size 0.33, 0.48
  set title field(labels, k) offset 0, -0.5
  d = word(disps, k)
  plot d using 1:2:5 with circles lc rgb "#c0c0c0", \
       d using 1:2:3:4 with vectors head size 0.25, 20 filled lw 1.5 lc rgb "#2166ac"
}
unset object 1
# The velocity profile.
set border
set size noratio
set origin 0.64, 0.475
set size 0.36, 0.475
set xtics 0.1 format "%.1f"; set ytics 2
set xrange [*:*]; set yrange [yb : yt]
set xlabel "mean v_x / U"
set ylabel "height y"
set title "mean v_x across the height (bins 2 r)" offset 0, -0.5
set key bottom left font "sans,8" samplen 2
set grid lc rgb "#e8e8e8"
set arrow 1 from 0, yb to 0, yt nohead lc rgb "#808080"
plot word(profiles, 1) using 2:1 with linespoints pt 7 ps 0.6 lc rgb "#b2182b" title field(plabels, 1), \
     word(profiles, 2) using 2:1 with linespoints pt 5 ps 0.6 lc rgb "#2166ac" title field(plabels, 2)
unset arrow 1
# Corner crowding.
set origin 0.64, 0.0
set size 0.36, 0.475
set xtics auto format "%g"; set ytics 1
set xlabel "time since the start of shear"
set ylabel "discs in a corner square (side 1/3 box)"
set title "discs per corner" offset 0, -0.5
set key top right maxrows 2 font "sans,8" samplen 2
set xrange [0:*]; set yrange [0:12]
plot corners using 1:3 with steps lw 2 lc rgb "#b2182b" title "bottom-right", \
     corners using 1:4 with steps lw 2 lc rgb "#e08214" title "top-left", \
     corners using 1:2 with steps lw 1 lc rgb "#2166ac" title "bottom-left", \
     corners using 1:5 with steps lw 1 lc rgb "#5aae61" title "top-right"
unset multiplot
