# python3 table.py (any folder): the README's one-variant table and the seeds-pooled shares and
# leads from seed1/ to seed3/robots.csv (random search at seed 1 from ../robots-fine), and bar.dat
# for bar.gp. Best class ceilings as in the README's fine-class bar table.
import csv, math, sys
import os
A=os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')
T=os.path.join(A, 'robots-temper')
ceil={'crawler':5.18,'crawler_arm3':2.87,'crawler_cylinder':1.92,'crawler_mesh':1.52,'crawler_twin':3.38,'quadruped8':2.28,'quadruped12':2.23,'hexapod':1.53}
V='ga-is-archive-confirm-r10-et3-fine'
def row(f, robot, method):
    for r in csv.DictReader(open(f)):
        if r['robot']==robot and r['method']==method: return float(r['final_mean']), float(r['final_sd']), int(r['trials'])
    return None
seeds=[s for s in ('1','2','3') if os.path.exists(f'{T}/seed{s}/robots.csv')]
src={s:(f'{T}/seed{s}/robots.csv', f'{A}/robots-fine/robots.csv' if s=='1' else f'{T}/seed{s}/robots.csv') for s in seeds}
met={s:0 for s in seeds}
dat=open(f'{T}/bar.dat','w')
dat.write('# issue 24 first bar, one GA-IS variant on every robot: archive 1000, C 50, confirm, recommend_ess 10, ess_target 3, periodic-gaussian-fine\n')
dat.write('# share (%) of the best class ceiling of the final mean, +- 1 SE, and of random search of the class; a line per robot and seed\n')
dat.write('# label ga_share ga_se_share random_share random_se_share\n')
print('| robot | best ceiling | ' + ' | '.join(f'seed {s}' for s in seeds) + ' |')
print('|---|---|' + '---|'*len(seeds))
for robot,c in ceil.items():
    line=f'| `{robot}` | {c:.2f} |'
    for s in seeds:
        g=row(src[s][0],robot,V); rs=row(src[s][1],robot,'random-search-fine')
        se=math.hypot(g[1]/math.sqrt(g[2]), rs[1]/math.sqrt(rs[2])); lead=(g[0]-rs[0])/se; share=g[0]/c
        ok=share>=0.7 and lead>2; met[s]+=ok
        line+=f' {g[0]:.2f} ± {g[1]:.2f}, {100*share:.0f} %, {lead:+.1f} SE{"" if ok else ", **missed**"} |'.replace(' SE |',' SE |')
        dat.write(f'"{robot} s{s}" {100*share:.1f} {100*g[1]/math.sqrt(g[2])/c:.1f} {100*rs[0]/c:.1f} {100*rs[1]/math.sqrt(rs[2])/c:.1f}\n')
    print(line)
print('met:', met)
def pooled(parts):
    N=sum(n for _,_,n in parts); M=sum(m*n for m,_,n in parts)/N
    var=(sum((n-1)*s*s for _,s,n in parts)+sum(n*(m-M)**2 for m,_,n in parts))/(N-1)
    return M, math.sqrt(var), N
for robot,c in ceil.items():
    g=pooled([row(src[s][0],robot,V) for s in seeds]); rs=pooled([row(src[s][1],robot,'random-search-fine') for s in seeds])
    se=math.hypot(g[1]/math.sqrt(g[2]), rs[1]/math.sqrt(rs[2]))
    print(f'pooled {robot}: {g[0]:.2f} ± {g[1]:.2f}, {100*g[0]/c:.0f} %, {(g[0]-rs[0])/se:+.1f} SE (random {rs[0]:.2f})')
