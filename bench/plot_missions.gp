# Solve time and gap of `auto` on random robot missions (bench/results/missions.csv).
set datafile separator ','
set terminal pngcairo size 1200,480 font 'DejaVu Sans,11'
set output 'bench/results/missions.png'
set multiplot layout 1,2 title 'auto on random robot missions (grid-like, asymmetric, non-metric; budget 40% of a full tour)' font ',12'
set xlabel 'candidate objects'
set key top left title 'viewpoints / object'
set grid
set logscale y
set ylabel 'solve time (s)'
set title 'time to the returned plan'
plot for [m in "4 8 12"] sprintf("< awk -F, 'NR>1 && $2==%s' bench/results/missions.csv", m) using 1:10 with linespoints lw 2 title m
unset logscale y
set ylabel 'gap to the proven bound (%)'
set title 'optimality gap (0 = proven optimal)'
plot for [m in "4 8 12"] sprintf("< awk -F, 'NR>1 && $2==%s' bench/results/missions.csv", m) using 1:9 with linespoints lw 2 title m
unset multiplot
