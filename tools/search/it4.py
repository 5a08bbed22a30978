#!/usr/bin/env python3
"""Random search for a body that walks at low theta' and trots at high theta' with rapier's
default 4 solver iterations (the default robot walks only at 1; docs/reproduction.md, "Solver
iterations are not neutral"). Draws every knob around assets/robot.toml, biased toward the
walk side found at 1 iteration (front stance centre back, more damping, CoM forward), and runs
theta' 0.35/0.45/0.55 and 1.45/1.60 for DUR s each at sigma' = 8.
usage: it4.py OUT.jsonl N SEED [DUR] [ITERATIONS]"""
import csv, json, random, shutil, subprocess, sys

out = sys.argv[1]; n = int(sys.argv[2]); seed = int(sys.argv[3])
dur = sys.argv[4] if len(sys.argv) > 4 else "300"
iters = sys.argv[5] if len(sys.argv) > 5 else "4"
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

def run(s, thetas, d):
    shutil.rmtree(d, ignore_errors=True)
    lo = thetas[0]
    cmd = ["target/release/quadgait", "sweep", "--sigma", "8", "--from-deg", lo[0], "--to-deg", lo[1],
           "--step-deg", lo[2], "--duration-s", dur, "--jobs", "1", "--quiet", "--out", d,
           "--set", f"physics.solver_iterations={iters}"]
    for k, v in s.items():
        cmd += ["--set", f"{k}={v}"]
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    res = []
    if r.returncode == 0:
        for row in csv.DictReader(open(d + "/sweep.csv")):
            res.append({"th": float(row["theta_deg"]), "w": int(row["longest_walk_cycles"] or 0),
                        "t": int(row["longest_trot_cycles"] or 0), "fw": float(row["frac_walk"]),
                        "ft": float(row["frac_trot"]), "fell": row["fell"] != "0"})
    shutil.rmtree(d, ignore_errors=True)
    return res

for i in range(n):
    s = {k: round(rng.uniform(a, b), 3) for k, (a, b) in RANGES.items()}
    res = run(s, [("0.35", "0.55", "0.1")], f"/tmp/it4/{seed}_{i}a")
    # Only bodies that walk somewhere at low theta' are worth the high band's time.
    if any(r["w"] > 5 for r in res):
        res += run(s, [("1.45", "1.6", "0.15")], f"/tmp/it4/{seed}_{i}b")
    with open(out, "a") as f:
        f.write(json.dumps({"seed": seed, "i": i, "iters": iters, "set": s, "res": res}) + "\n")
