#!/usr/bin/env python3
"""Print --set arguments of draw SEED_I from a jsonl file. usage: draw_set_args.py FILE SEED_I [key=val overrides]"""
import json, sys
f, ident = sys.argv[1], sys.argv[2]
over = dict(a.split("=", 1) for a in sys.argv[3:])
for l in open(f):
    d = json.loads(l)
    if f"{d['seed']}_{d['i']}" == ident:
        s = {k: (f'"{v}"' if isinstance(v, str) else str(v)) for k, v in d['set'].items()}
        s.update(over)
        print(" ".join(f"--set {k}={v}" for k, v in s.items()))
