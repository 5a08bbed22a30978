#!/usr/bin/env python3
"""Rank local-search draws: score = mean walk frac (theta'<1) + mean trot frac (theta'>1.2)
+ 0.25 per maintained episode of the right gait, -0.25 per wrong-gait maintained, -2 if fell."""
import json, sys
top = int(sys.argv[2]) if len(sys.argv) > 2 else 10
ds = [json.loads(l) for f in sys.argv[1].split(",") for l in open(f)]
ds = [d for d in ds if d['res']]
def score(d):
    lo = [r for r in d['res'] if r['th'] < 1.0]; hi = [r for r in d['res'] if r['th'] > 1.2]
    s = sum(r['fw'] for r in lo) / max(len(lo), 1) + sum(r['ft'] for r in hi) / max(len(hi), 1)
    s += 0.25 * (sum(r['w'] > 5 for r in lo) + sum(r['t'] > 5 for r in hi))
    s -= 0.25 * (sum(r['t'] > 5 for r in lo) + sum(r['w'] > 5 for r in hi))
    s -= 2 * any(r['fell'] for r in d['res'])
    return s
ds.sort(key=score, reverse=True)
print(len(ds), "draws")
for d in ds[:top]:
    s = " ".join(f"{r['th']:.2f}:{'W'+str(r['w']) if r['w']>5 else ''}{'T'+str(r['t']) if r['t']>5 else ''}{'F' if r['fell'] else ''}{'-' if r['w']<=5 and r['t']<=5 else ''}" for r in d['res'])
    print(f"{d['seed']}_{d['i']} {score(d):.2f} | {s}")
    print("    ", " ".join(f"{k.split('.')[-1][:12]}={v}" for k, v in d['set'].items() if not isinstance(v, str)))
