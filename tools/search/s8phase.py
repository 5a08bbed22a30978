#!/usr/bin/env python3
"""Print phase differences (cycles) of LH, RF, RH behind LF, sampled at each LF swing start, for a run CSV."""
import csv, sys, math
rows = list(csv.DictReader(open(sys.argv[1])))
every = int(sys.argv[2]) if len(sys.argv) > 2 else 1
prev = None; k = 0; line = []
for r in rows:
    p = float(r["phase_lf"])
    if prev is not None and p < prev - 3:  # wrap: LF entered swing (phase 0)
        k += 1
        if k % every == 0:
            d = [float(r[c]) / (2 * math.pi) for c in ("dphi_lh", "dphi_rf", "dphi_rh")]
            line.append(f"{float(r['t_s']):6.0f}:{d[0]:.2f}/{d[1]:.2f}/{d[2]:.2f}")
    prev = p
for i in range(0, len(line), 6):
    print("  ".join(line[i:i+6]))
