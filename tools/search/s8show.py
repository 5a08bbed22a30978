#!/usr/bin/env python3
"""Rank random-search draws: score = best walk frac at theta'<=0.8 + best trot frac at theta'>=1.1
(plus bonus for maintained). usage: s8show.py FILE.jsonl [TOP]"""
import json, sys
top = int(sys.argv[2]) if len(sys.argv) > 2 else 15
ds = []
for f in sys.argv[1].split(","):
    for l in open(f):
        d = json.loads(l)
        if 'error' in d['res'][0]: continue
        ds.append(d)
def score(d):
    R = d['res']; lo = [r for r in R if r['th'] <= 0.85]; hi = [r for r in R if r['th'] >= 1.05]
    w = max((r['fw'] for r in R), default=0); 
    sw = max((r['fw'] + (0.3 if r['w'] > 5 else 0) for r in lo), default=0)
    st = max((r['ft'] + (0.3 if r['t'] > 5 else 0) for r in hi), default=0)
    fell = any(r['fell'] for r in R)
    return (sw + st - (1 if fell else 0), w)
ds.sort(key=score, reverse=True)
print(len(ds), "draws")
for d in ds[:top]:
    s = " ".join(f"{r['th']}:{'W'+str(r['w']) if r['w']>5 else ''}{'T'+str(r['t']) if r['t']>5 else ''}{'F' if r['fell'] else ''}({r['fw']:.2f}/{r['ft']:.2f})" for r in d['res'])
    print(f"{d['seed']}_{d['i']} {score(d)[0]:.2f} | {s}")
    print("    ", " ".join(f"{k.split('.')[-1]}={v}" for k, v in d['set'].items()))
