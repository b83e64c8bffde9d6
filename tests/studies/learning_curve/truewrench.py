#!/usr/bin/env python3
# diagnostic only: copy a samples.csv with tau_x..f_z replaced by the simulator's true_tau_x..true_f_z
import csv, sys
src, dst = sys.argv[1], sys.argv[2]
with open(src, newline='') as f, open(dst, 'w', newline='') as g:
    r = csv.reader(f); w = csv.writer(g, lineterminator='\n')
    h = next(r); w.writerow(h)
    idx = [(h.index(k), h.index('true_' + k)) for k in ['tau_x','tau_y','tau_z','f_x','f_y','f_z']]
    for row in r:
        for i, j in idx: row[i] = row[j]
        w.writerow(row)
