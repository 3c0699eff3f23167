# fig4_compression.gp - the paper's Fig 4: each disc's principal compression, a bar along
# its direction (compression_angle), length proportional to its magnitude -p2 (the
# largest bar a disc diameter), at two times. Called by figures.sh with:
#   frames="f1 f2" (frame.awk), labels="a|b", box="xl xr yb yt", out="file.png", U="5"
if (!exists("term")) { term = "png" }
set encoding utf8
if (term eq "pngcairo") { set terminal pngcairo size 800,440 font "sans,9" } else { set terminal png size 800,440 font "sans,9" }
set output out
xl = real(word(box, 1)); xr = real(word(box, 2)); yb = real(word(box, 3)); yt = real(word(box, 4))
label(i) = system(sprintf("echo '%s' | cut -d'|' -f%d", labels, i))
pmax = 0
do for [k = 1:2] {
  stats word(frames, k) using 7 nooutput
  if (STATS_max > pmax) { pmax = STATS_max }
}
L(p) = p > 0 ? 2.0 * p / pmax : NaN   # bar length; tension (p2 >= 0) draws no bar
set size ratio -1
set xrange [xl - 0.2 : xr + 0.2]
set yrange [yb - 0.2 : yt + 0.2]
unset xtics; unset ytics; unset key
unset border
set object 1 rectangle from xl, yb to xr, yt fillstyle empty border rgb "black" lw 2 front
set style fill empty border rgb "#b0b0b0"
set multiplot layout 1, 2 margins 0.02, 0.98, 0.02, 0.86 spacing 0.03, 0.0 \
    title sprintf("Fig 4 (U = %s): principal compression of every disc, along its direction,\nlength proportional to its magnitude (largest %.0f = a diameter)", U, pmax) font "sans,10"
do for [k = 1:2] {
  set title label(k)
  f = word(frames, k)
  plot f using 1:2:3 with circles lc rgb "#b0b0b0", \
       f using ($1 - 0.5 * L($7) * cos($8)):($2 - 0.5 * L($7) * sin($8)):(L($7) * cos($8)):(L($7) * sin($8)) \
         with vectors nohead lw 3 lc rgb "#b2182b"
}
unset multiplot
