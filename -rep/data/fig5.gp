set terminal pngcairo size 1420,480 enhanced font 'DejaVu Sans,11'
set output 'fig5.png'
set multiplot layout 1,3 title 'Fig. 5: sensor positions under (c) obstacle avoidance, run 1'
set size ratio -1
set grid
set key top left opaque box font ',9'
set title 'step 0'
set xlabel 'x (mm, forward)'
set ylabel 'y (mm, left)'
plot 'data/fig5_step0.dat' using 2:3:($4-$2):($5-$3) with vectors nohead lc rgb '#aaaaaa' notitle, \
     '' using 2:3 with points pt 6 ps 1.6 lw 2 lc rgb '#1f77b4' title 'true (o)', \
     '' using 4:5 with points pt 2 ps 1.6 lw 2 lc rgb '#d62728' title 'estimated (x)', \
     '' using 2:3:1 with labels offset 1.2,0.8 font ',8' notitle
set key off
set title 'step 60'
set xlabel 'x (mm, forward)'
set ylabel 'y (mm, left)'
plot 'data/fig5_step60.dat' using 2:3:($4-$2):($5-$3) with vectors nohead lc rgb '#aaaaaa' notitle, \
     '' using 2:3 with points pt 6 ps 1.6 lw 2 lc rgb '#1f77b4' title 'true (o)', \
     '' using 4:5 with points pt 2 ps 1.6 lw 2 lc rgb '#d62728' title 'estimated (x)', \
     '' using 2:3:1 with labels offset 1.2,0.8 font ',8' notitle
set title 'step 300'
set xlabel 'x (mm, forward)'
set ylabel 'y (mm, left)'
plot 'data/fig5_step300.dat' using 2:3:($4-$2):($5-$3) with vectors nohead lc rgb '#aaaaaa' notitle, \
     '' using 2:3 with points pt 6 ps 1.6 lw 2 lc rgb '#1f77b4' title 'true (o)', \
     '' using 4:5 with points pt 2 ps 1.6 lw 2 lc rgb '#d62728' title 'estimated (x)', \
     '' using 2:3:1 with labels offset 1.2,0.8 font ',8' notitle
unset multiplot
set terminal svg size 1420,480 enhanced font 'DejaVu Sans,11' background rgb 'white'
set output 'fig5.svg'
set multiplot layout 1,3 title 'Fig. 5: sensor positions under (c) obstacle avoidance, run 1'
set size ratio -1
set grid
set key top left opaque box font ',9'
set title 'step 0'
set xlabel 'x (mm, forward)'
set ylabel 'y (mm, left)'
plot 'data/fig5_step0.dat' using 2:3:($4-$2):($5-$3) with vectors nohead lc rgb '#aaaaaa' notitle, \
     '' using 2:3 with points pt 6 ps 1.6 lw 2 lc rgb '#1f77b4' title 'true (o)', \
     '' using 4:5 with points pt 2 ps 1.6 lw 2 lc rgb '#d62728' title 'estimated (x)', \
     '' using 2:3:1 with labels offset 1.2,0.8 font ',8' notitle
set key off
set title 'step 60'
set xlabel 'x (mm, forward)'
set ylabel 'y (mm, left)'
plot 'data/fig5_step60.dat' using 2:3:($4-$2):($5-$3) with vectors nohead lc rgb '#aaaaaa' notitle, \
     '' using 2:3 with points pt 6 ps 1.6 lw 2 lc rgb '#1f77b4' title 'true (o)', \
     '' using 4:5 with points pt 2 ps 1.6 lw 2 lc rgb '#d62728' title 'estimated (x)', \
     '' using 2:3:1 with labels offset 1.2,0.8 font ',8' notitle
set title 'step 300'
set xlabel 'x (mm, forward)'
set ylabel 'y (mm, left)'
plot 'data/fig5_step300.dat' using 2:3:($4-$2):($5-$3) with vectors nohead lc rgb '#aaaaaa' notitle, \
     '' using 2:3 with points pt 6 ps 1.6 lw 2 lc rgb '#1f77b4' title 'true (o)', \
     '' using 4:5 with points pt 2 ps 1.6 lw 2 lc rgb '#d62728' title 'estimated (x)', \
     '' using 2:3:1 with labels offset 1.2,0.8 font ',8' notitle
unset multiplot
set output
