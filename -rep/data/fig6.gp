set terminal pngcairo size 1400,560 enhanced font 'DejaVu Sans,11'
set output 'fig6.png'
set datafile missing '?'
set multiplot layout 1,2 title 'Fig. 6: Khepera, experiment I-a (mean of 1 runs; band: ±1 s.d.)'
set grid
set key top right
set style fill transparent solid 0.18 noborder
set xlabel 'steps (64 ms each)'
set xrange [0:*]
set yrange [0:*]
set ylabel 'relative error e_r (eq. 8)'
set title 'relative error e_r'
plot 'data/fig6_rotate.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#1f77b4' notitle, 'data/fig6_rotate.dat' using 1:2 with lines lw 2 lc rgb '#1f77b4' title '(a) rotation', \
     'data/fig6_random.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#d62728' notitle, 'data/fig6_random.dat' using 1:2 with lines lw 2 lc rgb '#d62728' title '(b) random', \
     'data/fig6_avoid.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#2ca02c' notitle, 'data/fig6_avoid.dat' using 1:2 with lines lw 2 lc rgb '#2ca02c' title '(c) obstacle avoidance', \
     'data/fig6_follow.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#9467bd' notitle, 'data/fig6_follow.dat' using 1:2 with lines lw 2 lc rgb '#9467bd' title 'following'
set ylabel 'Procrustes error (truth at unit RMS radius)'
set title 'Procrustes error'
plot 'data/fig6_rotate.dat' using 1:($4-$5):($4+$5) with filledcurves lc rgb '#1f77b4' notitle, 'data/fig6_rotate.dat' using 1:4 with lines lw 2 lc rgb '#1f77b4' title '(a) rotation', \
     'data/fig6_random.dat' using 1:($4-$5):($4+$5) with filledcurves lc rgb '#d62728' notitle, 'data/fig6_random.dat' using 1:4 with lines lw 2 lc rgb '#d62728' title '(b) random', \
     'data/fig6_avoid.dat' using 1:($4-$5):($4+$5) with filledcurves lc rgb '#2ca02c' notitle, 'data/fig6_avoid.dat' using 1:4 with lines lw 2 lc rgb '#2ca02c' title '(c) obstacle avoidance', \
     'data/fig6_follow.dat' using 1:($4-$5):($4+$5) with filledcurves lc rgb '#9467bd' notitle, 'data/fig6_follow.dat' using 1:4 with lines lw 2 lc rgb '#9467bd' title 'following'
unset multiplot
set terminal svg size 1400,560 enhanced font 'DejaVu Sans,11' background rgb 'white'
set output 'fig6.svg'
set datafile missing '?'
set multiplot layout 1,2 title 'Fig. 6: Khepera, experiment I-a (mean of 1 runs; band: ±1 s.d.)'
set grid
set key top right
set style fill transparent solid 0.18 noborder
set xlabel 'steps (64 ms each)'
set xrange [0:*]
set yrange [0:*]
set ylabel 'relative error e_r (eq. 8)'
set title 'relative error e_r'
plot 'data/fig6_rotate.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#1f77b4' notitle, 'data/fig6_rotate.dat' using 1:2 with lines lw 2 lc rgb '#1f77b4' title '(a) rotation', \
     'data/fig6_random.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#d62728' notitle, 'data/fig6_random.dat' using 1:2 with lines lw 2 lc rgb '#d62728' title '(b) random', \
     'data/fig6_avoid.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#2ca02c' notitle, 'data/fig6_avoid.dat' using 1:2 with lines lw 2 lc rgb '#2ca02c' title '(c) obstacle avoidance', \
     'data/fig6_follow.dat' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#9467bd' notitle, 'data/fig6_follow.dat' using 1:2 with lines lw 2 lc rgb '#9467bd' title 'following'
set ylabel 'Procrustes error (truth at unit RMS radius)'
set title 'Procrustes error'
plot 'data/fig6_rotate.dat' using 1:($4-$5):($4+$5) with filledcurves lc rgb '#1f77b4' notitle, 'data/fig6_rotate.dat' using 1:4 with lines lw 2 lc rgb '#1f77b4' title '(a) rotation', \
     'data/fig6_random.dat' using 1:($4-$5):($4+$5) with filledcurves lc rgb '#d62728' notitle, 'data/fig6_random.dat' using 1:4 with lines lw 2 lc rgb '#d62728' title '(b) random', \
     'data/fig6_avoid.dat' using 1:($4-$5):($4+$5) with filledcurves lc rgb '#2ca02c' notitle, 'data/fig6_avoid.dat' using 1:4 with lines lw 2 lc rgb '#2ca02c' title '(c) obstacle avoidance', \
     'data/fig6_follow.dat' using 1:($4-$5):($4+$5) with filledcurves lc rgb '#9467bd' notitle, 'data/fig6_follow.dat' using 1:4 with lines lw 2 lc rgb '#9467bd' title 'following'
unset multiplot
set output
