# python3 table.py [FOLDER] (from any folder): the README's table of one GA-IS variant on every
# robot, seed by seed, for FOLDER (default: this script's, robots-c500, the 500-children variant;
# robots-c1000 for the 1000-children one): seed1/ all eight robots; seed2/ and seed3/ the two
# small arms, seed2-others/ and seed3-others/ the six others, where run (or all eight in seed2/).
# Each robot pooled over the seeds run, and FOLDER/bar.dat and bar.gp for the figure (gnuplot
# bar.gp in FOLDER). The variant is the GA-IS method of FOLDER/seed1/robots.csv. Random search of
# the class: robots-fine at seed 1, robots-temper/seed2 and seed3 at seeds 2 and 3. Best class
# ceilings as in the README's fine-class bar table (and robots-temper/table.py).
import csv, math, os, re, sys

here = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
A = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')
ceil = {'crawler': 5.18, 'crawler_arm3': 2.87, 'crawler_cylinder': 1.92, 'crawler_mesh': 1.52,
        'crawler_twin': 3.38, 'quadruped8': 2.28, 'quadruped12': 2.23, 'hexapod': 1.53}
V = next(r['method'] for r in csv.DictReader(open(f'{here}/seed1/robots.csv'))
         if r['method_kind'] == 'ga-is')
RS = 'random-search-fine'


def row(files, robot, method):
    for f in [files] if isinstance(files, str) else files:
        if not os.path.exists(f):
            continue
        for r in csv.DictReader(open(f)):
            if r['robot'] == robot and r['method'] == method:
                return float(r['final_mean']), float(r['final_sd']), int(r['trials'])
    return None


seeds = [s for s in ('1', '2', '3') if os.path.exists(f'{here}/seed{s}/robots.csv')]
src = {s: ([f'{here}/seed{s}/robots.csv', f'{here}/seed{s}-others/robots.csv'],
           f'{A}/robots-fine/robots.csv' if s == '1' else f'{A}/robots-temper/seed{s}/robots.csv')
       for s in seeds}
met = {s: [0, 0] for s in seeds}
dat = open(f'{here}/bar.dat', 'w')
dat.write(f'# issue 24 first bar, one GA-IS variant: {V}\n')
dat.write('# share (%) of the best class ceiling of the final mean, +- 1 SE, and of random search of the class; a line per robot and seed run\n')
dat.write('# label ga_share ga_se_share random_share random_se_share\n')
print('| robot | best ceiling | ' + ' | '.join(f'seed {s}' for s in seeds) + ' |')
print('|---|---:|' + '---|' * len(seeds))
for robot, c in ceil.items():
    line = f'| `{robot}` | {c:.2f} |'
    for s in seeds:
        g, rs = row(src[s][0], robot, V), row(src[s][1], robot, RS)
        if g is None:
            line += ' |'
            continue
        se = math.hypot(g[1] / math.sqrt(g[2]), rs[1] / math.sqrt(rs[2]))
        lead, share = (g[0] - rs[0]) / se, g[0] / c
        ok = share >= 0.7 and lead > 2
        met[s][0] += ok
        met[s][1] += 1
        line += f' {g[0]:.2f} ± {g[1]:.2f}, {100 * share:.0f} %, {lead:+.1f} SE{"" if ok else ", **missed**"} |'
        dat.write(f'"{robot} s{s}" {100 * share:.1f} {100 * g[1] / math.sqrt(g[2]) / c:.1f} '
                  f'{100 * rs[0] / c:.1f} {100 * rs[1] / math.sqrt(rs[2]) / c:.1f}\n')
    print(line)
print('met (robots met, robots run):', met)
dat.close()
children = re.search(r'-c(\d+)-', V).group(1)
with open(f'{here}/bar.gp', 'w') as gp:
    gp.write(f'''# gnuplot bar.gp (in this folder): bar.png from bar.dat (both written by robots-c500/table.py)
set terminal pngcairo size 1100,440 font "sans,10"
set output "bar.png"
set title "Issue 24, first bar with one GA-IS variant on every robot (archive 1000, C = {children}, confirm, recommend_ess 10), seeds run; bars: +- 1 SE"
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
plot "bar.dat" using 2:3:xtic(1) title "GA-IS, {children} children" lc rgb "#08519c", \\
     "" using 4:5 title "random search (same class)" lc rgb "#bdbdbd", \\
     70 with lines dt 2 lc rgb "#cb181d" title "70 % (the bar)"
''')


def pooled(parts):
    n = sum(k for _, _, k in parts)
    m = sum(mu * k for mu, _, k in parts) / n
    var = (sum((k - 1) * sd * sd for _, sd, k in parts) + sum(k * (mu - m) ** 2 for mu, _, k in parts)) / (n - 1)
    return m, math.sqrt(var), n


for robot, c in ceil.items():
    runs = [s for s in seeds if row(src[s][0], robot, V)]
    if len(runs) < 2:
        continue
    g = pooled([row(src[s][0], robot, V) for s in runs])
    rs = pooled([row(src[s][1], robot, RS) for s in runs])
    se = math.hypot(g[1] / math.sqrt(g[2]), rs[1] / math.sqrt(rs[2]))
    print(f'pooled over seeds {",".join(runs)} {robot}: {g[0]:.2f} ± {g[1]:.2f}, {100 * g[0] / c:.0f} %, '
          f'{(g[0] - rs[0]) / se:+.1f} SE (random {rs[0]:.2f})')
