#!/usr/bin/env python3
"""Local search 3 around base (json) at sigma'=8: low band 0.4-0.8 by 0.1 at DUR_LO s, high band
1.3-1.7 by 0.1 at DUR_HI s. usage: s8local3.py BASE.json OUT.jsonl N SEED"""
import json, random, sys
from s8common import sweep
base = json.load(open(sys.argv[1])); out = sys.argv[2]; n = int(sys.argv[3]); seed = int(sys.argv[4])
rng = random.Random(seed)
SC = {"servo.stiffness_nm_per_rad": 0.8, "servo.damping_nms_per_rad": 0.05,
      "trajectory.stance_height_mm": 1.5, "trajectory.stance_length_front_mm": 2.0,
      "trajectory.stance_length_hind_mm": 3.0, "trajectory.stance_centre_front_mm": 0.4,
      "trajectory.stance_centre_hind_mm": 0.6, "trajectory.stance_sag_mm": 1.0,
      "trajectory.swing_knee_lift_deg": 2.0, "body.com_mm.0": 2.0}
def draw():
    s = dict(base)
    for k, sc in SC.items():
        if rng.random() < 0.5:
            s[k] = round(base[k] + rng.uniform(-sc, sc), 3)
    s["servo.damping_nms_per_rad"] = max(0.06, s["servo.damping_nms_per_rad"])
    if rng.random() < 0.2: s["weight.position_mm.2"] = round(rng.uniform(0, 80), 1)
    return s
for i in range(n):
    s = draw()
    res = sweep(s, "0.4", "0.8", "0.1", "600", f"/tmp/s8/loc/{seed}_{i}a") + sweep(s, "1.3", "1.7", "0.1", "300", f"/tmp/s8/loc/{seed}_{i}b")
    with open(out, "a") as f:
        f.write(json.dumps({"seed": seed, "i": i, "set": s, "res": res}) + "\n")
