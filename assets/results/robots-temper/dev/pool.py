#!/usr/bin/env python3
"""The dev runs pooled: per robot and variant, mean +- sd at each seed and over both, and the
lead over random search of the class in standard errors of the difference (Welch). Reads
trials.csv (variants A-G and random search), trials2.csv (H, I) and trials3.csv (J, K) beside
this script."""
import collections, csv, math, os

here = os.path.dirname(os.path.abspath(__file__))
d = collections.defaultdict(list)
for name in ("trials.csv", "trials2.csv", "trials3.csv"):
    with open(os.path.join(here, name)) as f:
        for r in csv.DictReader(f):
            d[(int(r["seed"]), r["robot"], r["method"])].append(float(r["final_eval_mean"]))


def ms(v):
    n = len(v)
    mu = sum(v) / n
    return mu, math.sqrt(sum((x - mu) ** 2 for x in v) / (n - 1)), n


def lead(a, b):
    (ma, sa, na), (mb, sb, nb) = ms(a), ms(b)
    return (ma - mb) / math.sqrt(sa * sa / na + sb * sb / nb)


rs = "random-search-fine"
methods = sorted({k[2] for k in d if k[2] != rs}) + [rs]
for robot in ("crawler_cylinder", "crawler_mesh"):
    for m in methods:
        cells = []
        for s in (4, 5):
            v = d[(s, robot, m)]
            cells.append("seed %d %.2f +- %.2f %+.1f SE" % (s, *ms(v)[:2], lead(v, d[(s, robot, rs)])))
        both = d[(4, robot, m)] + d[(5, robot, m)]
        rboth = d[(4, robot, rs)] + d[(5, robot, rs)]
        print("%-17s %-20s %s | both %.2f %+.1f SE" % (robot, m, " | ".join(cells), ms(both)[0],
                                                        lead(both, rboth)))
