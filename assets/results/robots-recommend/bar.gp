# gnuplot bar.gp (in this folder): bar.png from bar.dat
set terminal pngcairo size 900,420 font "sans,10"
set output "bar.png"
set title "Issue 24, first bar on the legged robots, seeds 1-3: GA-IS over the archive, survivors confirm (C = 50); bars: +- 1 SE"
set ylabel "final mean, % of the robot's best class ceiling"
set style data histograms
set style histogram errorbars gap 1 lw 1
set style fill solid 0.8 border -1
set boxwidth 0.9
set yrange [-20:175]
set xtics rotate by -30 scale 0 offset -2,0
set key top center horizontal
set termoption noenhanced
set grid ytics
plot "bar.dat" using 2:3:xtic(1) title "recommended by own value" lc rgb "#9ecae1", \
     "" using 4:5 title "recommend_ess 10" lc rgb "#08519c", \
     "" using 6:7 title "random search (same class)" lc rgb "#bdbdbd", \
     70 with lines dt 2 lc rgb "#cb181d" title "70 % (the bar)"
