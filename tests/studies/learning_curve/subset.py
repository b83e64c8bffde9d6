#!/usr/bin/env python3
"""subset.py POOL.csv N OUT.csv: every k-th row of POOL (k = floor(rows/N)), the first N, in time
order, sample renumbered 0..N-1.  For a pool written by `ftwire dataset --stride S` this equals
`ftwire dataset --stride k*S --samples N` with the same seed (rows bit-identical but the index)."""
import csv, sys
src, n, dst = sys.argv[1], int(sys.argv[2]), sys.argv[3]
with open(src, newline='') as f:
    r = csv.reader(f); h = next(r); rows = list(r)
k = max(1, len(rows) // n)
pick = rows[::k][:n]
assert len(pick) == n, (len(rows), n, k)
si = h.index('sample')
with open(dst, 'w', newline='') as g:
    w = csv.writer(g, lineterminator='\n'); w.writerow(h)
    for i, row in enumerate(pick):
        row[si] = str(i); w.writerow(row)
