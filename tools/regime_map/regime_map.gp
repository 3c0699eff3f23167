# regime_map.gp - the regime map (regime_map.sh): per friction law, the median quiet
# fraction over the seeds against U (bars: the range), and the largest coefficient of
# variation of the friction rate over 0.5 s windows (before any jam).
# gnuplot -e "dat='regime_map.dat'; out='regime_map.png'; laws='coulomb rate ...'" regime_map.gp
set terminal pngcairo size 1100,480 font ",10" noenhanced
set output out
set multiplot layout 1,2 title "The regime map: the paper's packing, 8 seeds per point, 60 s of shear"
set logscale x
set xrange [0.003:8]
set xlabel "U (wall speed)"
set key top right
set grid
set ylabel "quiet fraction (0.1 s windows below 0.1 x mean rate)"
set yrange [-0.02:1]
set arrow 1 from 0.05, graph 0 to 0.05, graph 1 nohead dt 2 lc rgb "gray50"
set label 1 "paper: stick-slip at U = 0.05" at 0.055, 0.95 tc rgb "gray30"
n = words(laws)
plot for [k = 1:n] dat index (k - 1) using 1:2:3:4 with yerrorlines lw 2 title word(laws, k)
set ylabel "max window cv of the friction rate (0.5 s windows)"
set yrange [0:*]
set logscale y
set yrange [0.05:*]
unset label 1
set label 2 "quasi-stationary below 0.3" at 0.004, 0.25 tc rgb "gray30"
set arrow 2 from graph 0, first 0.3 to graph 1, first 0.3 nohead dt 3 lc rgb "gray50"
plot for [k = 1:n] dat index (k - 1) using 1:6 with linespoints lw 2 title word(laws, k)
unset multiplot
