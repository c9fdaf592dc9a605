import collections
true={}; e0={}
for f in ['o1.csv','o2.csv']:
    for l in open(f):
        if l.startswith('#'): continue
        p=l.strip().split(','); true[tuple(p[:5])]=float(p[12]); e0[tuple(p[:5])]=float(p[6])
tv=collections.defaultdict(dict)
for l in open('t.csv'):
    if l.startswith('#'): continue
    p=l.strip().split(','); k=tuple(p[:5])
    tv[k[:4]][k[4]]=[e0[k]]+[float(x) for x in p[5:]]
names=['own','tempered2','tempered5','tempered10','tempered20','tempered30','tempered50']
out=open('population-study.csv','w')
out.write('robot,seed,method,trial,members,'+','.join('pick_'+n for n in names)+',population_mean,population_best\n')
for trial in sorted(tv):
    mem=tv[trial]; vals=[]
    for i,n in enumerate(names):
        j=max(mem,key=lambda j: mem[j][i]); vals.append(true[trial+(j,)])
    t=[true[trial+(j,)] for j in mem]
    out.write(','.join(trial)+',%d,'%len(mem)+','.join('%.4f'%v for v in vals)+',%.4f,%.4f\n'%(sum(t)/len(t),max(t)))
out.close()
