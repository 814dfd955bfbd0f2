# fig5-circle-angles: written by psplab report; rerun from the report's folder with `gnuplot figures/fig5-circle-angles.gp`.
set terminal svg size 1000,700 font 'Helvetica,12' background rgb 'white'
set output 'figures/fig5-circle-angles.svg'
set grid lc rgb '#dddddd'
set key noautotitle
set linetype 1 lc rgb '#1f77b4' lw 1.5
set linetype 2 lc rgb '#d62728' lw 1.5
set linetype 3 lc rgb '#2ca02c' lw 1.5
set linetype 4 lc rgb '#9467bd' lw 1.5
set multiplot layout 2,2
set key top right font ',9'
set title 'paper start'
set xlabel 't [s]'
set ylabel 'motor angle [rad]'
plot for [j=1:3] 'data/paper-circle-dgfnc.dat' u 1:(column(8+j)) w l lt j dt 2 title sprintf('Θ_{ref,%d}', j), for [j=1:3] 'data/paper-circle-dgfnc.dat' u 1:(column(11+j)) w l lt j title sprintf('Θ_%d', j)
set title 'default start'
set xlabel 't [s]'
set ylabel 'motor angle [rad]'
plot for [j=1:3] 'data/circle-dgfnc-dgfnc.dat' u 1:(column(8+j)) w l lt j dt 2 title sprintf('Θ_{ref,%d}', j), for [j=1:3] 'data/circle-dgfnc-dgfnc.dat' u 1:(column(11+j)) w l lt j title sprintf('Θ_%d', j)
set title 'paper start: error'
set xlabel 't [s]'
set ylabel 'e = Θ_{ref} − Θ [mrad]'
set xrange [*:*]
plot for [j=1:3] 'data/paper-circle-dgfnc.dat' u 1:(column(14+j)) w l lt j title sprintf('joint %d', j)
set title 'default start: error'
set xlabel 't [s]'
set ylabel 'e = Θ_{ref} − Θ [mrad]'
set xrange [*:*]
plot for [j=1:3] 'data/circle-dgfnc-dgfnc.dat' u 1:(column(14+j)) w l lt j title sprintf('joint %d', j)
unset multiplot
unset output
