# python3 table.py (any folder): the README's table of the 500-children variant, seed by seed
# (seed1/ all eight robots; seed2/ and seed3/ the two small arms, seed2-others/ and
# seed3-others/ the six others, where run), each robot pooled over the seeds run, and bar.dat for bar.gp. Random search of the class: robots-fine at seed 1,
# robots-temper/seed2 and seed3 at seeds 2 and 3. Best class ceilings as in the README's
# fine-class bar table (and robots-temper/table.py).
import csv, math, os

here = os.path.dirname(os.path.abspath(__file__))
A = os.path.join(here, '..')
ceil = {'crawler': 5.18, 'crawler_arm3': 2.87, 'crawler_cylinder': 1.92, 'crawler_mesh': 1.52,
        'crawler_twin': 3.38, 'quadruped8': 2.28, 'quadruped12': 2.23, 'hexapod': 1.53}
V = 'ga-is-archive-confirm-r10-c500-fine'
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
dat.write('# issue 24 first bar, one GA-IS variant: archive 1000, C 500, confirm, recommend_ess 10, periodic-gaussian-fine\n')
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
