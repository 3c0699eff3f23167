# fig_slider.gp - the spring-slider experiment (exp=spring-slider): (a) the macroscopic
# friction mu_top (the top wall's tangential over its normal force) against the time of
# shear, with the drops demsim analyze catalogued; (b) the friction dissipation rate;
# (c) N(> size) of the drops of mu_top and of the friction-rate events' energies.
# Called by figures.sh with series (t mu_top rate top_y stretch), drops (t mu_before
# mu_after size), dccdf and eccdf (size rank), from (s), duration (s), out.
if (!exists("term")) { term = "pngcairo" }
set encoding utf8
if (term eq "pngcairo") { set terminal pngcairo size 900,720 font "sans,9" } else { set terminal png size 900,720 font "sans,9" }
set output out
set multiplot layout 3, 1 margins 0.09, 0.97, 0.07, 0.92 spacing 0, 0.08 \
    title "Spring-slider: constant normal stress, spring drive, glued belts, static 0.5 / kinetic 0.3 friction\n(exp=spring-slider; periodic x, U = 0.05)" font "sans,10"
set xrange [0 : real(duration)]
set xlabel "time since the start of shear"
set ylabel "mu\\_top"
set key top left
set grid
set arrow 1 from real(from), graph 0 to real(from), graph 1 nohead dt 2 lc rgb "gray50"
plot series using 1:2 with lines lw 1 lc rgb "black" title "mu\\_top = F_x / F_y on the top wall", \
     drops using 1:2 with points pt 7 ps 0.5 lc rgb "#d6604d" title "a drop (>= 0.01) starts"
set ylabel "friction rate"
set logscale y
set format y "10^{%T}"
set yrange [1 : *]
plot series using 1:($3 > 1 ? $3 : 1) with lines lw 1 lc rgb "#2166ac" title "friction dissipation rate"
unset arrow 1
unset logscale y
set format y "%g"
set autoscale y
set logscale xy
set xrange [*:*]
set yrange [0.8:*]
set xlabel "size: drop of mu\\_top (red), event energy / 10^4 (blue)"
set ylabel "N(> size)"
plot dccdf using 1:2 with points pt 7 ps 0.6 lc rgb "#d6604d" title sprintf("drops of mu\\_top after %s s", from), \
     eccdf using ($1 / 1e4):2 with points pt 5 ps 0.6 lc rgb "#2166ac" title "friction-rate events (demsim analyze)"
unset multiplot
