# fig3_stress.gp - the paper's Fig 3: every disc coloured by -sigma11, -sigma22 and
# |sigma12| (rows) at three times (columns), with the force chains: a segment between
# contacting centres (to the contact point for a wall), width proportional to the
# normal force. Called by figures.sh with:
#   frames="f1 f2 f3" (frame.awk), chains="c1 c2 c3" (chains.awk), labels="..." (column
#   titles, '|' separated), box="xl xr yb yt", out="file.png", U="5"
# term: "png" (libgd; the default here: 256 colours keep a picture of many discs at a few
# tens of KB, where pngcairo's antialiasing makes it ten times larger) or "pngcairo".
if (!exists("term")) { term = "png" }
set encoding utf8
if (term eq "pngcairo") { set terminal pngcairo size 780,800 font "sans,9" } else { set terminal png size 780,800 font "sans,9" }
set output out
xl = real(word(box, 1)); xr = real(word(box, 2)); yb = real(word(box, 3)); yt = real(word(box, 4))
label(i) = system(sprintf("echo '%s' | cut -d'|' -f%d", labels, i))

# Colour ranges shared by the three times of a quantity; widths by the largest force.
array cmax[3]
do for [q = 1:3] {
  cmax[q] = 0
  do for [k = 1:3] {
    stats word(frames, k) using (column(q + 3)) nooutput
    if (STATS_max > cmax[q]) { cmax[q] = STATS_max }
  }
}
fnmax = 0
array fnmean[3]
do for [k = 1:3] {
  stats word(chains, k) using 5 nooutput
  if (STATS_max > fnmax) { fnmax = STATS_max }
  fnmean[k] = STATS_mean
}
lwmax = 4.0
# Eight width classes: class m holds fn in ((m-1)/8, m/8] of fnmax, drawn at width m/8 lwmax.
# Only the strong network: fn above the mean normal force of that time (fnlo).
inclass(fn, m) = (fn > fnlo && fn > (m - 1) * fnmax / 8.0 && fn <= m * fnmax / 8.0) ? 1 : NaN

set palette defined (0 "#fff7ec", 0.35 "#fdbb84", 0.7 "#e34a33", 1 "#7f0000")
set style fill solid 1.0 border rgb "#606060"
set size ratio -1
set xrange [xl - 0.2 : xr + 0.2]
set yrange [yb - 0.2 : yt + 0.2]
unset xtics; unset ytics; unset key
unset border
set cbtics font "sans,8"
set object 1 rectangle from xl, yb to xr, yt fillstyle empty border rgb "black" lw 2 front
array qname[3] = ["−σ_{11}", "−σ_{22}", "|σ_{12}|"]

set multiplot layout 3, 3 margins 0.05, 0.90, 0.03, 0.90 spacing 0.012, 0.02 \
    title sprintf("Fig 3 (U = %s): mean disc stress, compression positive. Lines: contacts whose\nnormal force exceeds the mean, width proportional to it (to the contact point for a wall)", U) font "sans,10"
do for [q = 1:3] {
  do for [k = 1:3] {
    set cbrange [0 : cmax[q]]
    if (k == 3) { set colorbox vertical user origin 0.915, 0.05 + (3 - q) * 0.29 size 0.018, 0.24 } else { unset colorbox }
    if (q == 1) { set title label(k) } else { unset title }
    if (k == 1) { set ylabel qname[q] font "sans,11" } else { unset ylabel }
    f = word(frames, k); c = word(chains, k); fnlo = fnmean[k]
    plot f using 1:2:3:(column(q + 3)) with circles lc palette, \
         for [m = 1:8] c using 1:2:($3 * inclass($5, m)):4 with vectors nohead lc rgb "black" lw (lwmax * m / 8.0)
  }
}
unset multiplot
