#!/usr/bin/env python3
"""summarise.py [LOGDIR]: run in run.sh's OUT directory; tables from LOGDIR/*.train.json and
*.eval.json (default logs; logs/prefix for the contiguous variant)."""
import json, glob, os, re, statistics as st
import sys
LOG = sys.argv[1] if len(sys.argv) > 1 else "logs"

def last(path):
    try:
        with open(path) as f:
            return json.loads(f.read().strip().splitlines()[-1])
    except Exception:
        return None

print("### Physics baselines on the test sets\n")
print("| preset | wrench | backend | failed | median | p90 | max (mm) |")
print("|---|---|---|---|---|---|---|")
for p in ["cable-3mm-500", "nitinol-2mm-820"]:
    for t, lab in [("test", "measured (robot)"), ("test-true", "true (sim, diagnostic)")]:
        for b in ["analytic", "loaded"]:
            e = last(f"logs/{p}-{t}-{b}.eval.json")
            if e:
                print(f"| {p} | {lab} | {b} | {e['failed']}/{e['samples']} | {e['median_mm']:.1f} | {e['p90_mm']:.1f} | {e['max_mm']:.1f} |")

rows = {}
for f in glob.glob(f"{LOG}/*.train.json"):
    name = os.path.basename(f)[:-len(".train.json")]
    m = re.match(r"(.+)-(fcnn|hybrid|dcnn|sncae)-n(\d+)-s(\d+)$", name)
    if not m:
        continue
    p, model, n, s = m.group(1), m.group(2), int(m.group(3)), int(m.group(4))
    rows.setdefault((p, model, n), []).append((s, last(f), last(f"{LOG}/{name}.eval.json")))

print("\n### Learned models: test-set marker RMS error, median / p90 / max (mm) per network seed\n")
print("| preset | model | N | seed 0 | seed 1 | seed 2 | median of medians (range) | epochs (best) | train s |")
print("|---|---|---|---|---|---|---|---|---|")
for key in sorted(rows):
    p, model, n = key
    cells, meds, eps, secs = {}, [], [], []
    for s, t, e in sorted(rows[key]):
        if e:
            cells[s] = f"{e['median_mm']:.1f} / {e['p90_mm']:.1f} / {e['max_mm']:.1f}"
            meds.append(e["median_mm"])
        else:
            cells[s] = "eval failed"
        eps.append(f"{t['epochs']} ({t['best_epoch']})")
        secs.append(f"{t['seconds']:.0f}")
    spread = f"{st.median(meds):.1f} ({min(meds):.1f}–{max(meds):.1f})" if meds else "—"
    print(f"| {p} | {model} | {n} | {cells.get(0,'—')} | {cells.get(1,'—')} | {cells.get(2,'—')} | {spread} | {', '.join(eps)} | {', '.join(secs)} |")
