# fig6-start-zoom: written by psplab report; rerun from the report's folder with `gnuplot figures/fig6-start-zoom.gp`.
set terminal svg size 1200,700 font 'Helvetica,12' background rgb 'white'
set output 'figures/fig6-start-zoom.svg'
set grid lc rgb '#dddddd'
set key noautotitle
set linetype 1 lc rgb '#1f77b4' lw 1.5
set linetype 2 lc rgb '#d62728' lw 1.5
set linetype 3 lc rgb '#2ca02c' lw 1.5
set linetype 4 lc rgb '#9467bd' lw 1.5
set multiplot layout 2,3
set key top left font ',9'
set title 'paper start, cold'
set xlabel 't [s]'
set ylabel 'motor angle [rad]'
set xrange [0:0.6]
plot for [j=1:3] 'data/paper-circle-dgfnc-zoom.dat' u 1:(column(8+j)) w l lt j dt 2 title sprintf('Θ_{ref,%d}', j), for [j=1:3] 'data/paper-circle-dgfnc-zoom.dat' u 1:(column(11+j)) w l lt j title sprintf('Θ_%d', j)
set title 'paper start, warm'
set xlabel 't [s]'
set ylabel 'motor angle [rad]'
set xrange [0:0.6]
plot for [j=1:3] 'data/paper-warmstart-dgfnc-zoom.dat' u 1:(column(8+j)) w l lt j dt 2 title sprintf('Θ_{ref,%d}', j), for [j=1:3] 'data/paper-warmstart-dgfnc-zoom.dat' u 1:(column(11+j)) w l lt j title sprintf('Θ_%d', j)
set title 'default start, cold'
set xlabel 't [s]'
set ylabel 'motor angle [rad]'
set xrange [0:0.6]
plot for [j=1:3] 'data/circle-dgfnc-dgfnc-zoom.dat' u 1:(column(8+j)) w l lt j dt 2 title sprintf('Θ_{ref,%d}', j), for [j=1:3] 'data/circle-dgfnc-dgfnc-zoom.dat' u 1:(column(11+j)) w l lt j title sprintf('Θ_%d', j)
set logscale y
set ylabel 'tool error [µm]'
set yrange [0.01:5000]
unset key
set title 'paper start, cold'
plot 'data/paper-circle-dgfnc-zoom.dat' u 1:8 w l lt 2
set title 'paper start, warm'
plot 'data/paper-warmstart-dgfnc-zoom.dat' u 1:8 w l lt 2
set title 'default start, cold'
plot 'data/circle-dgfnc-dgfnc-zoom.dat' u 1:8 w l lt 2
unset multiplot
unset output
