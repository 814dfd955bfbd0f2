# fig4-circle-3d: written by psplab report; rerun from the report's folder with `gnuplot figures/fig4-circle-3d.gp`.
set terminal svg size 1000,450 font 'Helvetica,12' background rgb 'white'
set output 'figures/fig4-circle-3d.svg'
set grid lc rgb '#dddddd'
set key noautotitle
set linetype 1 lc rgb '#1f77b4' lw 1.5
set linetype 2 lc rgb '#d62728' lw 1.5
set linetype 3 lc rgb '#2ca02c' lw 1.5
set linetype 4 lc rgb '#9467bd' lw 1.5
set multiplot layout 1,2
set key top right
set title 'paper start'
set xlabel 'x [mm]'
set ylabel 'y [mm]'
set zlabel 'z [mm]' rotate
set view 60, 35
set ticslevel 0
splot 'data/paper-circle-dgfnc.dat' u 2:3:4 w l lt 1 dt 2 title 'desired', '' u 5:6:7 w l lt 2 title 'actual'
set title 'default start'
set xlabel 'x [mm]'
set ylabel 'y [mm]'
set zlabel 'z [mm]' rotate
set view 60, 35
set ticslevel 0
splot 'data/circle-dgfnc-dgfnc.dat' u 2:3:4 w l lt 1 dt 2 title 'desired', '' u 5:6:7 w l lt 2 title 'actual'
unset multiplot
unset output
