#!/usr/bin/env python3
"""Evaluate one robot config at sigma'=8 over a few theta' and print a compact summary line.
usage: evaluate_body.py ROBOT OUTDIR DURATION THETAS(comma) [key=value ...]"""
import csv, subprocess, sys, os, shutil
robot, outdir, dur, thetas = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4]
sets = sys.argv[5:]
sigma = os.environ.get("SIGMA", "8")
rows = []
for th in thetas.split(","):
    d = f"{outdir}/th{th}"
    if os.path.exists(d + "/sweep.csv"):
        pass
    else:
        cmd = ["target/release/quadgait", "sweep", "--robot", robot, "--sigma", sigma,
               "--from-deg", th, "--to-deg", th, "--step-deg", "0.1", "--duration-s", dur,
               "--jobs", "1", "--quiet", "--out", d]
        for s in sets:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(d + "/sweep.csv") as f:
        rows += list(csv.DictReader(f))
out = []
for r in rows:
    def g(k):
        v = r.get(k, "")
        return int(v) if v else 0
    w, t = g("longest_walk_cycles"), g("longest_trot_cycles")
    fw, ft = float(r["frac_walk"]), float(r["frac_trot"])
    tag = ""
    if w > 5: tag += f"W{w}"
    if t > 5: tag += f"T{t}"
    if not tag: tag = "-"
    if r["fell"] != "0": tag += "F"
    out.append(f"{float(r['theta_deg']):.2f}:{tag}({fw:.2f}/{ft:.2f})")
print(" ".join(out))
