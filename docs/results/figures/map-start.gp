# map-start: written by psplab report; rerun from the report's folder with `gnuplot figures/map-start.gp`.
set terminal svg size 1000,450 font 'Helvetica,12' background rgb 'white'
set output 'figures/map-start.svg'
set grid lc rgb '#dddddd'
set key noautotitle
set linetype 1 lc rgb '#1f77b4' lw 1.5
set linetype 2 lc rgb '#d62728' lw 1.5
set linetype 3 lc rgb '#2ca02c' lw 1.5
set linetype 4 lc rgb '#9467bd' lw 1.5
set multiplot layout 1,2
set key outside bottom center horizontal
set bmargin 6
set title 'ramp\_in = 0.0 s'
set xlabel 'period [s]'
set ylabel 'radius [mm]'
set xrange [1.5:8.5]
set yrange [7:53]
plot 'data/start-map.dat' u ($1 == 0.0 && $4 == 1 ? $3 : NaN):2 w p pt 5 ps 2.2 lc rgb '#2ca02c' title 'pass', '' u ($1 == 0.0 && $4 == 0 ? $3 : NaN):2 w p pt 5 ps 2.2 lc rgb '#d62728' title 'fail'
set title 'ramp\_in = 0.5 s'
set xlabel 'period [s]'
set ylabel 'radius [mm]'
set xrange [1.5:8.5]
set yrange [7:53]
plot 'data/start-map.dat' u ($1 == 0.5 && $4 == 1 ? $3 : NaN):2 w p pt 5 ps 2.2 lc rgb '#2ca02c' title 'pass', '' u ($1 == 0.5 && $4 == 0 ? $3 : NaN):2 w p pt 5 ps 2.2 lc rgb '#d62728' title 'fail'
unset multiplot
unset output
