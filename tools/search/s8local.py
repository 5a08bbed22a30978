#!/usr/bin/env python3
"""Local random search around a base --set dict at sigma'=8: score walk at low theta' and trot at
high theta'. usage: s8local.py BASE.json OUT.jsonl N SEED [DUR]"""
import json, random, sys
from s8common import sweep
base = json.load(open(sys.argv[1])); out = sys.argv[2]; n = int(sys.argv[3]); seed = int(sys.argv[4])
dur = sys.argv[5] if len(sys.argv) > 5 else "300"
rng = random.Random(seed)
SC = {"servo.stiffness_nm_per_rad": 1.0, "servo.damping_nms_per_rad": 0.05,
      "trajectory.stance_height_mm": 2.0, "trajectory.stance_length_front_mm": 3.0,
      "trajectory.stance_length_hind_mm": 3.0, "trajectory.stance_centre_front_mm": 0.75,
      "trajectory.stance_centre_hind_mm": 1.0, "trajectory.stance_sag_mm": 1.5,
      "trajectory.swing_knee_lift_deg": 3.0, "body.com_mm.0": 3.0}
def draw():
    s = dict(base)
    for k, sc in SC.items():
        if rng.random() < 0.6:
            s[k] = round(base[k] + rng.uniform(-sc, sc), 3)
    if rng.random() < 0.3: s["weight.position_mm.2"] = round(rng.uniform(0, 80), 1)
    if rng.random() < 0.2: s["contact.friction"] = round(rng.uniform(0.6, 1.1), 2)
    return s
for i in range(n):
    s = draw() if i > 0 else dict(base)
    res = sweep(s, "0.4", "0.85", "0.15", dur, f"/tmp/s8/loc/{seed}_{i}a") + sweep(s, "1.25", "1.7", "0.15", dur, f"/tmp/s8/loc/{seed}_{i}b")
    with open(out, "a") as f:
        f.write(json.dumps({"seed": seed, "i": i, "set": s, "res": res}) + "\n")
