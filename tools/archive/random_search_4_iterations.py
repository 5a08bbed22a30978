#!/usr/bin/env python3
"""Random search for a body that walks at low theta' and trots at high theta' with rapier's
default 4 solver iterations (the one-iteration body walks only at 1; docs/reproduction.md, "Solver
iterations are not neutral"). Draws every knob around assets/robot-one-iteration.toml, biased toward the
walk side found at 1 iteration (front stance centre back, more damping, CoM forward), and runs
theta' 0.35/0.45/0.55 and 1.45/1.60 for DUR s each at sigma' = 8.
usage: random_search_4_iterations.py OUT.jsonl N SEED [DUR] [ITERATIONS]"""
import json, random, sys
from sweep_runner import sweep

out = sys.argv[1]; n = int(sys.argv[2]); seed = int(sys.argv[3])
dur = sys.argv[4] if len(sys.argv) > 4 else "300"
iters = int(sys.argv[5]) if len(sys.argv) > 5 else 4
rng = random.Random(seed)
# knob: (low, high) of a uniform draw.
RANGES = {
    "servo.stiffness_nm_per_rad": (4.0, 7.0),
    "servo.damping_nms_per_rad": (0.10, 0.35),
    "trajectory.stance_height_mm": (121.0, 128.0),
    "trajectory.stance_length_front_mm": (52.0, 62.0),
    "trajectory.stance_length_hind_mm": (52.0, 62.0),
    "trajectory.stance_centre_front_mm": (-5.0, 1.0),
    "trajectory.stance_centre_hind_mm": (-3.0, 3.0),
    "trajectory.swing_knee_lift_deg": (11.0, 18.0),
    "body.com_mm.0": (-4.0, 5.0),
    "contact.friction": (0.6, 1.1),
    "weight.position_mm.2": (0.0, 60.0),
}

for i in range(n):
    s = {k: round(rng.uniform(a, b), 3) for k, (a, b) in RANGES.items()}
    s4 = dict(s, **{"physics.solver_iterations": iters})
    res = sweep(s4, "0.35", "0.55", "0.1", dur, f"out/search/it4/{seed}_{i}a", robot="assets/robot-one-iteration.toml")
    # Only bodies that walk somewhere at low theta' are worth the high band's time.
    if any(r["w"] > 5 for r in res):
        res += sweep(s4, "1.45", "1.6", "0.15", dur, f"out/search/it4/{seed}_{i}b", robot="assets/robot-one-iteration.toml")
    with open(out, "a") as f:
        f.write(json.dumps({"seed": seed, "i": i, "iters": iters, "set": s, "res": res}) + "\n")
