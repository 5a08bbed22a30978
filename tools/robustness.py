#!/usr/bin/env python3
"""Robustness of a robot's gaits to small changes of the body (issue 11, item 4).

Draws N random perturbations of the robot -- every length and position +-1 mm, every mass +-5 %,
the servo gains +-10 %, friction +-0.1 -- and runs each at three theta' of a low band and three of
a high band (600 s, the paper's T1 = 20 ms and sigma' = 8.0) with `quadgait sweep --set ...`. It
prints one line per perturbation (the maintained gaits per theta') and the count of perturbations
in which the low band maintains LOW_GAIT and the high band HIGH_GAIT at every theta'. A result is
robust when it holds in >= 16 of 20.

    python3 tools/robustness.py OUT_DIR [--n 20] [--seed 1] [--robot assets/robot.toml]
        [--low 0.3,0.4,0.5] [--high 1.4,1.5,1.6] [--low-gait walk] [--high-gait trot]
        [--duration-s 600] [--quadgait BIN] [--set KEY=VALUE ...]

Each perturbation's sweep lives in OUT_DIR/pNN/ (resumable: rerun the same command); the draws are
written to OUT_DIR/perturbations.csv first, and a rerun with other draws is refused. The binary
is `--quadgait BIN`, else $QUADGAIT_BIN, else this checkout's release build, else quadgait on PATH (tools/qg.py).
Errors are one `error:` line: exit 2 for the input (a flag, other draws in OUT_DIR, a robot
quadgait refuses), 1 where a sweep failed.
"""

import argparse
import csv
import os
import random
import sys
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import qg  # noqa: E402

# (key, kind): "mm" +-1 mm, "mass" +-5 %, "gain" +-10 %, "friction" +-0.1.
KNOBS = [
    ("body.hip_x_mm", "mm"),
    ("body.hip_y_mm", "mm"),
    ("body.leg_plane_y_mm", "mm"),
    ("body.com_mm.0", "mm"),
    ("body.com_mm.1", "mm"),
    ("body.com_mm.2", "mm"),
    ("weight.position_mm.0", "mm"),
    ("weight.position_mm.1", "mm"),
    ("weight.position_mm.2", "mm"),
    ("leg.shank_com_below_knee_mm", "mm"),
    ("trajectory.stance_height_mm", "mm"),
    ("trajectory.stance_length_front_mm", "mm"),
    ("trajectory.stance_length_hind_mm", "mm"),
    ("trajectory.stance_centre_front_mm", "mm"),
    ("trajectory.stance_centre_hind_mm", "mm"),
    ("body.mass_kg", "mass"),
    ("weight.mass_kg", "mass"),
    ("leg.thigh_mass_kg", "mass"),
    ("leg.shank_mass_kg", "mass"),
    ("leg.sensor_mass_kg", "mass"),
    ("leg.toe_mass_kg", "mass"),
    ("servo.stiffness_nm_per_rad", "gain"),
    ("servo.damping_nms_per_rad", "gain"),
    ("contact.friction", "friction"),
]


def base_values(robot):
    """The robot's own values of the knobs, read from its TOML (through Python's tomllib)."""
    try:
        with open(robot, "rb") as f:
            cfg = tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError) as e:
        qg.fail(f"cannot read {robot}: {e}", 2)
    values = {}
    for key, _ in KNOBS:
        v = cfg
        try:
            for p in key.split("."):
                v = v[int(p)] if p.isdigit() else v[p]
            values[key] = float(v)
        except (KeyError, IndexError, TypeError, ValueError):
            qg.fail(f"{robot} states no number for {key}: give a robot with every knob written out", 2)
    return values


def draw(rng, base):
    out = {}
    for key, kind in KNOBS:
        v = base[key]
        if kind == "mm":
            out[key] = v + rng.uniform(-1.0, 1.0)
        elif kind == "mass":
            out[key] = v * (1.0 + rng.uniform(-0.05, 0.05))
        elif kind == "gain":
            out[key] = v * (1.0 + rng.uniform(-0.10, 0.10))
        else:
            out[key] = max(0.0, v + rng.uniform(-0.1, 0.1))
    return out


def gaits_by_theta(table):
    return {round(float(r["theta_deg"]), 4): (r["gaits"].split(";") if r["gaits"] else [])
            for r in qg.read_table(table).rows}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("out_dir")
    p.add_argument("--n", type=int, default=20)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--robot", default="assets/robot.toml")
    p.add_argument("--low", default="0.3,0.4,0.5")
    p.add_argument("--high", default="1.4,1.5,1.6")
    p.add_argument("--low-gait", default="walk")
    p.add_argument("--high-gait", default="trot")
    p.add_argument("--duration-s", type=float, default=600.0)
    qg.add_binary_arg(p)
    p.add_argument("--set", action="append", default=[], help="fixed KEY=VALUE for every run")
    a = p.parse_args()
    if a.n < 1 or a.duration_s <= 0:
        qg.fail("--n must be >= 1 and --duration-s > 0", 2)
    low, high = qg.numbers("--low", a.low), qg.numbers("--high", a.high)
    binary = qg.binary(a.quadgait)
    rng = random.Random(a.seed)
    base = base_values(a.robot)
    draws = [draw(rng, base) for _ in range(a.n)]
    os.makedirs(a.out_dir, exist_ok=True)
    plan = os.path.join(a.out_dir, "perturbations.csv")
    rows = [[f"p{i:02d}"] + [f"{d[k]:.6g}" for k, _ in KNOBS] for i, d in enumerate(draws)]
    header = ["id"] + [k for k, _ in KNOBS]
    if os.path.exists(plan):
        with open(plan) as f:
            if list(csv.reader(f)) != [header] + rows:
                qg.fail(f"{plan} holds other draws (another --seed/--n/--robot); use another OUT_DIR", 2)
    else:
        with open(plan + ".tmp", "w", newline="") as f:
            csv.writer(f).writerows([header] + rows)
        os.replace(plan + ".tmp", plan)

    held = 0
    for i, d in enumerate(draws):
        sets = [f"{k}={v:.6g}" for k, v in d.items()] + a.set
        results = {}
        for band, thetas in (("low", low), ("high", high)):
            out = os.path.join(a.out_dir, f"p{i:02d}", band)
            try:
                qg.sweep(binary, out, robot=a.robot, thetas=thetas, duration_s=a.duration_s, sets=sets)
                results.update(gaits_by_theta(os.path.join(out, "sweep.csv")))
            except qg.Failed as e:
                qg.fail(f"p{i:02d} {band}: {e}", 2 if e.input_refused else 1)
            except qg.InputError as e:
                qg.fail(f"p{i:02d} {band}: {e}", 1)
        low_ok = all(a.low_gait in results.get(round(t, 4), []) for t in low)
        high_ok = all(a.high_gait in results.get(round(t, 4), []) for t in high)
        held += low_ok and high_ok
        cells = " ".join(f"{t:.2f}:{'+'.join(results.get(round(t, 4), [])) or 'none'}" for t in low + high)
        print(f"p{i:02d} {cells}  low {a.low_gait} {'yes' if low_ok else 'no'}, high {a.high_gait} {'yes' if high_ok else 'no'}", flush=True)
    print(f"# quadgait robustness: {a.robot}, {a.n} perturbations (seed {a.seed}), {a.duration_s:g} s, "
          f"fixed sets {a.set or 'none'}")
    print(f"low band {low} maintains {a.low_gait} and high band {high} {a.high_gait} in {held} of {a.n} perturbations")


if __name__ == "__main__":
    main()
