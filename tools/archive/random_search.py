#!/usr/bin/env python3
"""Random search at sigma'=8 (T1=20): each draw sweeps theta' 0.5,0.8,1.1,1.4 for DUR s and appends a
JSON line to OUT. usage: random_search.py OUT.jsonl N SEED [DUR]"""
import csv, json, random, subprocess, sys, os, shutil
out, n, seed = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
dur = sys.argv[4] if len(sys.argv) > 4 else "300"
rng = random.Random(seed)
FIG12 = {"servo.stiffness_nm_per_rad": 4.865, "servo.damping_nms_per_rad": 0.202,
         "trajectory.stance_height_mm": 124.43, "trajectory.stance_length_front_mm": 60.165,
         "trajectory.stance_length_hind_mm": 60.045, "trajectory.stance_sag_mm": -0.435,
         "trajectory.stance_centre_front_mm": 0.57, "trajectory.stance_centre_hind_mm": -0.72,
         "trajectory.swing_knee_lift_deg": 15.51, "body.com_mm.0": -1.08}
def draw():
    s = {}
    s["servo.stiffness_nm_per_rad"] = round(2.5 * (6 ** rng.random()), 2)   # 2.5-15
    s["servo.damping_nms_per_rad"] = round(rng.uniform(0.1, 0.4), 3)
    s["trajectory.stance_height_mm"] = round(rng.uniform(108, 130), 1)
    s["trajectory.stance_length_front_mm"] = round(rng.uniform(45, 85), 1)
    s["trajectory.stance_length_hind_mm"] = round(rng.uniform(45, 85), 1)
    s["trajectory.stance_centre_front_mm"] = round(rng.uniform(-10, 10), 1)
    s["trajectory.stance_centre_hind_mm"] = round(rng.uniform(-10, 10), 1)
    s["trajectory.stance_sag_mm"] = round(rng.uniform(-5, 3), 1)
    s["trajectory.swing_knee_lift_deg"] = round(rng.uniform(8, 26), 1)
    s["body.com_mm.0"] = round(rng.uniform(-15, 10), 1)
    s["weight.position_mm.2"] = round(rng.choice([31, 31, rng.uniform(0, 100)]), 1)
    s["contact.friction"] = round(rng.uniform(0.6, 1.2), 2)
    s["trajectory.swing_points"] = rng.choice([2, 3, 3, 4, 5])
    s["trajectory.stance_points"] = rng.choice([7, 9, 9, 11])
    kf, kh = rng.choice([("forward", "forward"), ("forward", "forward"), ("backward", "forward"),
                         ("forward", "backward"), ("backward", "backward")])
    s["leg.knee_front"] = kf; s["leg.knee_hind"] = kh
    if rng.random() < 0.3:   # local: perturb fig12 body instead
        for k, v in FIG12.items():
            sc = {"servo.stiffness_nm_per_rad": 1.5, "servo.damping_nms_per_rad": 0.03}.get(k, 3.0)
            s[k] = round(v + rng.uniform(-sc, sc), 3)
        s["leg.knee_front"] = "forward"; s["leg.knee_hind"] = "forward"
        s["trajectory.swing_points"] = 3; s["trajectory.stance_points"] = 9
        s["weight.position_mm.2"] = 31; s["contact.friction"] = 0.8
    return s
def fmt(v):
    return f'"{v}"' if isinstance(v, str) else str(v)
for i in range(n):
    s = draw()
    d = f"out/search/random/{seed}_{i}"
    shutil.rmtree(d, ignore_errors=True)
    cmd = ["target/release/quadgait", "sweep", "--robot", "assets/robot-trot.toml", "--sigma", "8",
           "--from-deg", "0.5", "--to-deg", "1.4", "--step-deg", "0.3", "--duration-s", dur,
           "--jobs", "1", "--quiet", "--out", d]
    for k, v in s.items():
        cmd += ["--set", f"{k}={fmt(v)}"]
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    res = []
    if r.returncode == 0:
        for row in csv.DictReader(open(d + "/sweep.csv")):
            res.append({"th": float(row["theta_deg"]), "w": int(row["longest_walk_cycles"] or 0),
                        "t": int(row["longest_trot_cycles"] or 0), "fw": float(row["frac_walk"]),
                        "ft": float(row["frac_trot"]), "fell": row["fell"] != "0",
                        "gaits": row["gaits"]})
    else:
        res = [{"error": r.stderr[-300:]}]
    with open(out, "a") as f:
        f.write(json.dumps({"seed": seed, "i": i, "set": s, "res": res}) + "\n")
    shutil.rmtree(d, ignore_errors=True)
