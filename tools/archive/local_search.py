#!/usr/bin/env python3
"""Local random search around a base --set dict at sigma'=8: score walk at low theta' and trot at
high theta'. The three searches of docs/search-sigma8.md differ only in the numbers of SEARCHES.
usage: local_search.py 1|2|3 BASE.json OUT.jsonl N SEED [DUR]   (DUR: searches 1 and 2, default 300)"""
import json, random, sys
from sweep_runner import sweep

KNOBS = ["servo.stiffness_nm_per_rad", "servo.damping_nms_per_rad", "trajectory.stance_height_mm",
         "trajectory.stance_length_front_mm", "trajectory.stance_length_hind_mm",
         "trajectory.stance_centre_front_mm", "trajectory.stance_centre_hind_mm",
         "trajectory.stance_sag_mm", "trajectory.swing_knee_lift_deg", "body.com_mm.0"]
# Per search: the spread of each knob (KNOBS order), the chance a knob moves, the chance the weight
# height / friction are redrawn, the damping floor, whether draw 0 is the base itself, and the low
# and high theta' bands (from, to, step, duration; None = DUR).
SEARCHES = {
    1: dict(spread=[1.0, 0.05, 2.0, 3.0, 3.0, 0.75, 1.0, 1.5, 3.0, 3.0], p_knob=0.6, p_weight=0.3,
            p_friction=0.2, min_damping=None, base_first=True,
            bands=[("0.4", "0.85", "0.15", None), ("1.25", "1.7", "0.15", None)]),
    2: dict(spread=[1.0, 0.05, 2.0, 3.0, 3.0, 0.5, 1.0, 1.5, 2.5, 3.0], p_knob=0.6, p_weight=0.3,
            p_friction=0.2, min_damping=None, base_first=True,
            bands=[("0.4", "0.8", "0.1", None), ("1.3", "1.7", "0.1", None)]),
    3: dict(spread=[0.8, 0.05, 1.5, 2.0, 3.0, 0.4, 0.6, 1.0, 2.0, 2.0], p_knob=0.5, p_weight=0.2,
            p_friction=0.0, min_damping=0.06, base_first=False,
            bands=[("0.4", "0.8", "0.1", "600"), ("1.3", "1.7", "0.1", "300")]),
}

cfg = SEARCHES[int(sys.argv[1])]
base = json.load(open(sys.argv[2])); out = sys.argv[3]; n = int(sys.argv[4]); seed = int(sys.argv[5])
dur = sys.argv[6] if len(sys.argv) > 6 else "300"
rng = random.Random(seed)

def draw():
    s = dict(base)
    for k, sc in zip(KNOBS, cfg["spread"]):
        if rng.random() < cfg["p_knob"]:
            s[k] = round(base[k] + rng.uniform(-sc, sc), 3)
    if cfg["min_damping"] is not None:
        s["servo.damping_nms_per_rad"] = max(cfg["min_damping"], s["servo.damping_nms_per_rad"])
    if rng.random() < cfg["p_weight"]: s["weight.position_mm.2"] = round(rng.uniform(0, 80), 1)
    if cfg["p_friction"] and rng.random() < cfg["p_friction"]:
        s["contact.friction"] = round(rng.uniform(0.6, 1.1), 2)
    return s

for i in range(n):
    s = dict(base) if i == 0 and cfg["base_first"] else draw()
    res = []
    for band, (lo, hi, step, d) in zip("ab", cfg["bands"]):
        res += sweep(s, lo, hi, step, d or dur, f"out/search/local/{seed}_{i}{band}")
    with open(out, "a") as f:
        f.write(json.dumps({"seed": seed, "i": i, "set": s, "res": res}) + "\n")
