# robustness: written by psplab report; rerun from the report's folder with `gnuplot figures/robustness.gp`.
set terminal svg size 1000,750 font 'Helvetica,12' background rgb 'white'
set output 'figures/robustness.svg'
set grid lc rgb '#dddddd'
set key noautotitle
set linetype 1 lc rgb '#1f77b4' lw 1.5
set linetype 2 lc rgb '#d62728' lw 1.5
set linetype 3 lc rgb '#2ca02c' lw 1.5
set linetype 4 lc rgb '#9467bd' lw 1.5
set multiplot layout 2,2
set logscale y
set yrange [0.5:*]
set ylabel 'steady RMS [µm]'
set key top left font ',9'
unset logscale x
set xtics auto
set xlabel 'payload [kg]'
plot 'data/robustness-payload.dat' u 1:2 w lp lt 1 pt 7 title 'steady RMS', 10.000000 w l lt 2 dt 2 title 'bar', '' u 1:($3 > 0 ? 1 : NaN) w p pt 2 ps 2 lt 2 title 'fault'
unset logscale x
set xtics auto
set xlabel 'motor friction × nominal'
plot 'data/robustness-friction.dat' u 1:2 w lp lt 1 pt 7 title 'steady RMS', 10.000000 w l lt 2 dt 2 title 'bar', '' u 1:($3 > 0 ? 1 : NaN) w p pt 2 ps 2 lt 2 title 'fault'
unset logscale x
set xtics auto
set xlabel 'sensor noise level L (σ_Θ = L·0.1 mrad)'
plot 'data/robustness-noise.dat' u 1:2 w lp lt 1 pt 7 title 'steady RMS', 10.000000 w l lt 2 dt 2 title 'bar', '' u 1:($3 > 0 ? 1 : NaN) w p pt 2 ps 2 lt 2 title 'fault'
set logscale x 2
set xtics (250, 500, 1000, 2000)
set xlabel 'control rate [Hz]'
plot 'data/robustness-control-rate.dat' u 1:2 w lp lt 1 pt 7 title 'steady RMS', 10.000000 w l lt 2 dt 2 title 'bar', '' u 1:($3 > 0 ? 1 : NaN) w p pt 2 ps 2 lt 2 title 'fault'
unset multiplot
unset output
