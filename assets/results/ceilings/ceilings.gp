# gnuplot ceilings.gp: ceilings.png from ceilings.dat
set terminal pngcairo noenhanced size 1200,550 font 'DejaVu Sans,10'
set output 'ceilings.png'
set title 'Best GA-IS variant of three classes after 30000 steps (mean of 5 trials) against the class ceilings (best of 3 CEM searches, 300000 steps) and the keyframe gait'
set ylabel 'cm/step'
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.85 noborder
set boxwidth 0.9
set key top right box
set grid ytics
set yrange [0:*]
plot 'ceilings.dat' using 2:xtic(1) title 'best GA-IS variant (three classes), 30000 steps' lc rgb '#009e73', \
     '' using 3 title 'paper class ceiling' lc rgb '#0072b2', \
     '' using 4 title 'periodic class ceiling' lc rgb '#e69f00', \
     '' using 6 title 'fine class ceiling' lc rgb '#cc79a7', \
     '' using 5 title 'keyframe gait' lc rgb '#7f7f7f'
