# fig3-rules: written by psplab report; rerun from the report's folder with `gnuplot figures/fig3-rules.gp`.
set terminal svg size 900,800 font 'Helvetica,12' background rgb 'white'
set output 'figures/fig3-rules.svg'
set grid lc rgb '#dddddd'
set key noautotitle
set linetype 1 lc rgb '#1f77b4' lw 1.5
set linetype 2 lc rgb '#d62728' lw 1.5
set linetype 3 lc rgb '#2ca02c' lw 1.5
set linetype 4 lc rgb '#9467bd' lw 1.5
set multiplot layout 3,1
set key top right
set title 'DGFNC, paper start (paper-circle)'
set xlabel 't [s]'
set ylabel 'rules R'
set yrange [0:27]
plot for [j=1:3] 'data/paper-circle-dgfnc-zoom.dat' u 1:(column(20+j)) w steps lt j title sprintf('joint %d', j), for [j=1:3] 'data/paper-circle-dgfnc.dat' u ($1 > 1 ? $1 : NaN):(column(20+j)) w steps lt j
set title 'SOFNN with pruning, paper start'
set xlabel 't [s]'
set ylabel 'rules R'
set yrange [0:27]
plot for [j=1:3] 'data/paper-circle-sofnn-zoom.dat' u 1:(column(20+j)) w steps lt j title sprintf('joint %d', j), for [j=1:3] 'data/paper-circle-sofnn.dat' u ($1 > 1 ? $1 : NaN):(column(20+j)) w steps lt j
set title 'DGFNC, default start (circle-dgfnc)'
set xlabel 't [s]'
set ylabel 'rules R'
set yrange [0:27]
plot for [j=1:3] 'data/circle-dgfnc-dgfnc-zoom.dat' u 1:(column(20+j)) w steps lt j title sprintf('joint %d', j), for [j=1:3] 'data/circle-dgfnc-dgfnc.dat' u ($1 > 1 ? $1 : NaN):(column(20+j)) w steps lt j
unset multiplot
unset output
