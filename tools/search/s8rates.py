#!/usr/bin/env python3
"""Cycles per leg and mean toe force per leg in a run CSV (after t0)."""
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
t0 = float(sys.argv[2]) if len(sys.argv) > 2 else 20
legs = ["lf", "lh", "rf", "rh"]
cyc = {l: 0 for l in legs}; prev = {}; nsum = {l: 0.0 for l in legs}; cnt = 0
for r in rows:
    if float(r["t_s"]) < t0: continue
    cnt += 1
    for l in legs:
        p = float(r["phase_" + l]); nsum[l] += float(r["n_" + l])
        if l in prev and p < prev[l] - 3: cyc[l] += 1
        prev[l] = p
print("cycles", " ".join(f"{l}:{cyc[l]}" for l in legs), " meanN", " ".join(f"{l}:{nsum[l]/cnt:.2f}" for l in legs))
