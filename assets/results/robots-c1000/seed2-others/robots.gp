set terminal pngcairo noenhanced size 1400,650 font 'DejaVu Sans,10'
set output 'robots.png.tmp'
set title "Final value after 30000 env steps, mean of 5 trials, as a fraction of each robot's top reference"
set ylabel 'final value / top reference (class ceiling, else hand-made gait)'
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.85 noborder
set boxwidth 0.9
set key outside right top box
set grid ytics
set datafile missing '?'
set arrow from graph 0, first 1 to graph 1, first 1 nohead dt 2 lc rgb '#000000'
colours = '#9400d3 #009e73 #56b4e9 #e69f00 #d55e00 #0072b2 #cc79a7 #444488 #8c564b #bcbd22 #7f7f7f #17becf'
plot for [i=2:2] 'robots.dat' using i:xtic(1) title columnheader(i) lc rgb word(colours, (i - 2) % 12 + 1)
