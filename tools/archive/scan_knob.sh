#!/bin/bash
# usage: scan_knob.sh ROBOT OUT KEY=FROM:TO:STEP [extra sweep args]
robot=$1; out=$2; p=$3; shift 3
target/release/quadgait sweep --robot $robot --sigma ${SIGMA:-8} --from-deg ${FROM:-0.4} --to-deg ${TO:-1.2} --step-deg ${STEP:-0.4} --duration-s ${DUR:-300} --jobs 1 --quiet --param "$p" --out $out "$@" >/dev/null 2>&1
python3 - "$out/sweep.csv" <<'PY'
import csv,sys
rows=list(csv.DictReader(open(sys.argv[1])))
keys=[k for k in rows[0] if k not in ('theta_deg','omega0_deg_s','gaits') and not k.startswith(('first_','longest_','frac_','mean_','fell','lf_'))]
from collections import defaultdict
by=defaultdict(list)
for r in rows:
    k=tuple(r[x] for x in keys)
    w=int(r['longest_walk_cycles'] or 0); t=int(r['longest_trot_cycles'] or 0)
    tag=(f"W{w}" if w>5 else "")+(f"T{t}" if t>5 else "") or "-"
    if r['fell']!='0': tag+="F"
    by[k].append(f"{float(r['theta_deg']):.1f}:{tag}({float(r['frac_walk']):.2f}/{float(r['frac_trot']):.2f})")
for k,v in by.items(): print(" ".join(f"{a}={b}" for a,b in zip(keys,k)), " | ", " ".join(v))
PY
