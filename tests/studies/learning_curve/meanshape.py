#!/usr/bin/env python3
"""meanshape.py TRAIN.csv TEST.csv: null model. Marker RMS error (mm; median/p90/max) on TEST of one fixed
shape, the mean of TRAIN's curve points p0..p99 (no wrench used at all). Reference for "learned nothing"."""
import csv, sys, math
def load(f):
    return list(csv.DictReader(open(f)))
tr, te = load(sys.argv[1]), load(sys.argv[2])
P = [[sum(float(r[f'p{k}_{c}']) for r in tr) / len(tr) for c in 'xyz'] for k in range(100)]
def dseg(p, a, b):
    ab = [b[i]-a[i] for i in range(3)]; ap = [p[i]-a[i] for i in range(3)]
    L = sum(x*x for x in ab); t = 0 if L == 0 else max(0, min(1, sum(ab[i]*ap[i] for i in range(3))/L))
    return math.dist(p, [a[i]+t*ab[i] for i in range(3)])
errs = []
for r in te:
    ds = []
    for m in range(11):
        p = [float(r[f'm{m}_{c}']) for c in 'xyz']
        if any(math.isnan(x) for x in p): continue
        ds.append(min(dseg(p, P[k], P[k+1]) for k in range(99)))
    errs.append(1000*math.sqrt(sum(d*d for d in ds)/len(ds)))
errs.sort(); n = len(errs)
print('{"median_mm":%.1f,"p90_mm":%.1f,"max_mm":%.1f}' % (errs[n//2], errs[int(0.9*n)], errs[-1]))
