# Plots the Fig. 2 and Fig. 3 reproductions from bench/results/*.csv (run from the repository root
# or through scripts/bench paper).
R = 'bench/results/'
set datafile separator ','
set terminal pngcairo size 1200,500 font 'DejaVu Sans,11'

# Fig. 2: mean MILP.7 solve time over the seeds against R_min, one line per viewpoint count.
set output R.'fig2_milp_time.png'
set multiplot layout 1,2 title 'MILP.7 solved by CBC (CbcMain1, 1 thread): mean over seeds' font ',13'
set logscale y
set xlabel 'R_{min} (objects to identify)'
set ylabel 'solve time (s)'
set key top left title 'viewpoints / object'
set grid
do for [n in "6 7"] {
  set title n.' candidate objects'
  plot for [m=1:6] sprintf("< awk -F, 'NR>1 && $1==%s && $2==%d {s[$6]+=$9; c[$6]++} END {for (r in s) print r\",\"s[r]/c[r]}' %sfig2_milp_time.csv | sort -n", n, m, R) \
       using 1:2 with linespoints lw 2 title sprintf('%d', m)
}
unset multiplot
unset logscale y

# Fig. 3: the plan for each R_min on one instance (6 objects x 3 viewpoints); colour = object.
set terminal pngcairo size 1500,1000 font 'DejaVu Sans,10'
set output R.'fig3_plans.png'
set multiplot layout 2,3 title 'Fastest plan for each R_{min} (circles: viewpoints, colour per object; line: tour from the start)' font ',13'
unset logscale
set size ratio -1
set xlabel 'x (m)'
set ylabel 'y (m)'
unset key
set palette defined (0 'red', 1 'orange', 2 'gold', 3 'green', 4 'blue', 5 'purple')
unset colorbox
set cbrange [0:5]
do for [r=1:6] {
  set title sprintf('R_{min} = %d', r)
  plot sprintf("< awk -F, 'NR>1 {print $2\",\"$3\",\"substr($1,4)}' %sfig3_viewpoints.csv", R) using 1:2:3 with points pt 6 ps 2.5 lw 2 lc palette, \
       sprintf("< awk -F, '$1==%d {print $3\",\"$4}' %sfig3_plans.csv", r, R) using 1:2 with linespoints lw 2 pt 7 ps 1 lc rgb 'black', \
       sprintf("< awk -F, '$1==%d && $2==\"start\" {print $3\",\"$4; exit}' %sfig3_plans.csv", r, R) using 1:2 with points pt 5 ps 2 lc rgb 'black'
}
unset multiplot
