"""What the local searches share: run one `quadgait sweep` of a --set dict at sigma'=8 and read
back, per theta', the longest walk/trot episodes, their shares of cycles and whether it fell."""
import csv, shutil, subprocess

def fmt(v):
    return f'"{v}"' if isinstance(v, str) else str(v)

def sweep(s, a, b, step, dur, d, robot="assets/robot-trot.toml"):
    shutil.rmtree(d, ignore_errors=True)
    cmd = ["target/release/quadgait", "sweep", "--robot", robot, "--sigma", "8",
           "--from-deg", a, "--to-deg", b, "--step-deg", step, "--duration-s", dur,
           "--jobs", "1", "--quiet", "--out", d]
    for k, v in s.items():
        cmd += ["--set", f"{k}={fmt(v)}"]
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    res = []
    if r.returncode == 0:
        for row in csv.DictReader(open(d + "/sweep.csv")):
            res.append({"th": float(row["theta_deg"]), "w": int(row["longest_walk_cycles"] or 0),
                        "t": int(row["longest_trot_cycles"] or 0), "fw": float(row["frac_walk"]),
                        "ft": float(row["frac_trot"]), "fell": row["fell"] != "0"})
    shutil.rmtree(d, ignore_errors=True)
    return res
