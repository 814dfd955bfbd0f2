# interactions: written by psplab report; rerun from the report's folder with `gnuplot figures/interactions.gp`.
set terminal svg size 1000,420 font 'Helvetica,12' background rgb 'white'
set output 'figures/interactions.svg'
set grid lc rgb '#dddddd'
set key noautotitle
set linetype 1 lc rgb '#1f77b4' lw 1.5
set linetype 2 lc rgb '#d62728' lw 1.5
set linetype 3 lc rgb '#2ca02c' lw 1.5
set linetype 4 lc rgb '#9467bd' lw 1.5
set boxwidth 0.25
set style fill solid
set ylabel 'sequences lost [%]'
set yrange [0:*]
set xtics ('gain' 0, 'noise' 1, 'payload' 2, 'push' 3, 'torque step' 4, 'trajectory' 5)
set key top left
set grid ytics
plot 'data/interactions.dat' u ($1 + -0.25):2 w boxes fs solid 0.7 title 'dgfnc', 'data/interactions.dat' u ($1 + 0.00):3 w boxes fs solid 0.7 title 'dgfnc (paper)', 'data/interactions.dat' u ($1 + 0.25):4 w boxes fs solid 0.7 title 'pid'
unset output
