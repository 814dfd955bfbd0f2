# mujoco: written by psplab report; rerun from the report's folder with `gnuplot figures/mujoco.gp`.
set terminal svg size 700,450 font 'Helvetica,12' background rgb 'white'
set output 'figures/mujoco.svg'
set grid lc rgb '#dddddd'
set key noautotitle
set linetype 1 lc rgb '#1f77b4' lw 1.5
set linetype 2 lc rgb '#d62728' lw 1.5
set linetype 3 lc rgb '#2ca02c' lw 1.5
set linetype 4 lc rgb '#9467bd' lw 1.5
set logscale xy
set xlabel 'constraint time constant [ms]'
set ylabel 'largest error [%]'
set key top left
plot 'data/mujoco.dat' u 1:2 w lp lt 1 pt 7 title 'position / travel', '' u 1:3 w lp lt 3 pt 5 title 'velocity / max speed', 0.1 w l lt 2 dt 2 title '0.1 %'
unset output
