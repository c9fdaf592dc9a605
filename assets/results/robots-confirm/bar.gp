set terminal pngcairo size 1000,420 font ",10"
set termoption noenhanced
set output "bar.png"
set title "Issue 24's first bar, seed 1: final mean of GA-IS as a share of the best class ceiling (5 trials x 30,000 steps)"
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.85 border -1
set boxwidth 0.9
set ylabel "final mean / best ceiling"
set yrange [0:1.7]
set grid ytics
set key top right
set arrow from graph 0, first 0.7 to graph 1, first 0.7 nohead dt 2 lw 2 lc rgb "#aa0000"
set label "70 %" at graph 0.005, first 0.74 textcolor rgb "#aa0000"
plot "bar.dat" using 2:xtic(1) title "best earlier GA-IS row (replace)", "" using 3 title "confirm, C = 50", "" using 4 title "confirm, C = 10"
