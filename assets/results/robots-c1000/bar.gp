# gnuplot bar.gp (in this folder): bar.png from bar.dat (both written by robots-c500/table.py)
set terminal pngcairo size 1100,440 font "sans,10"
set output "bar.png"
set title "Issue 24, first bar with one GA-IS variant on every robot (archive 1000, C = 1000, confirm, recommend_ess 10), seeds run; bars: +- 1 SE"
set ylabel "final mean, % of the robot's best class ceiling"
set style data histograms
set style histogram errorbars gap 1 lw 1
set style fill solid 0.8 border -1
set boxwidth 0.9
set yrange [-20:210]
set xtics rotate by -40 scale 0 offset -2,0 font "sans,8"
set key top right horizontal
set termoption noenhanced
set grid ytics
plot "bar.dat" using 2:3:xtic(1) title "GA-IS, 1000 children" lc rgb "#08519c", \
     "" using 4:5 title "random search (same class)" lc rgb "#bdbdbd", \
     70 with lines dt 2 lc rgb "#cb181d" title "70 % (the bar)"
