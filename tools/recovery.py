#!/usr/bin/env python3
"""Push recovery (issue 15): does a held gait come back after a push, and after how many cycles?

For each condition (a robot and theta'), each impulse and each direction, runs
`quadgait run --warm-start-s W --push ...` at three push times after the gait has formed, and
reads the verdict `quadgait run` prints ("after the push at T s: ..."): held (no cycle after the
push left the gait), recovered in K LF cycles, changed to another maintained gait, lost (none
maintained again by the end), or fell. Prints a markdown table: per condition, impulse and
direction, the verdicts of the three push times.

    python3 tools/recovery.py [--quadgait target/release/quadgait] [--jobs 2] [--after-s 60]
        [--only TEXT] [--set KEY=VALUE ...] [--warm-start-s S]

`--only` keeps the conditions whose name contains TEXT; `--set` passes config changes to every
run (e.g. `--set physics.solver_iterations=8`, the convergence check); `--warm-start-s` replaces
each condition's warm start (refined numerics form the gait later).

Pushes are 0.1 s long on the body's centre of mass, along world +x ("front": the robot's
forward axis at the start) or +y ("side": its left). The robot weighs about 1 kg, so an impulse
of I N*s changes its speed by about I m/s.
"""

import argparse
import concurrent.futures
import re
import subprocess
import sys

# (name, robot config, theta' deg, warm start s): the gait is maintained by the warm start's end
# (docs/reproduction.md; the walk exists only on the one-iteration variant).
CONDITIONS = [
    ("walk: 1-iteration robot, 0.40 deg", "assets/robot-one-iteration.toml", 0.40, 120.0),
    ("trot: default robot, 1.00 deg", "assets/robot.toml", 1.00, 60.0),
    ("trot: default robot, 1.50 deg", "assets/robot.toml", 1.50, 60.0),
]
# 0: the control, a push of no force (how often the gait breaks by itself in the same window).
IMPULSES_NS = [0.0, 0.1, 0.2, 0.4, 0.8, 1.2, 1.6]
DIRECTIONS = {"front": (1.0, 0.0), "side": (0.0, 1.0)}
# Seconds after the warm start at which the three pushes of a cell come (separate runs).
PUSH_OFFSETS_S = [5.0, 12.3, 19.7]
DURATION_S = 0.1

VERDICTS = [
    (re.compile(r"held through"), lambda m: "held"),
    (re.compile(r"maintained again at [\d.]+ s \((\d+) LF cycles"), lambda m: f"rec {m.group(1)}"),
    (re.compile(r"(\w+) maintained from [\d.]+ s \((\d+) LF cycles"), lambda m: f"→{m.group(1)}"),
    (re.compile(r"no gait maintained again"), lambda m: "lost"),
    (re.compile(r"fell at"), lambda m: "fell"),
]


def verdict(text):
    line = next((l for l in text.splitlines() if l.startswith("after the push at")), None)
    if line is None:
        return "?"
    for pattern, name in VERDICTS:
        m = pattern.search(line)
        if m:
            return name(m)
    return "?"


def run(qg, sets, robot, theta, warm, after_s, impulse, direction, offset):
    fx, fy = (impulse / DURATION_S * c for c in DIRECTIONS[direction])
    at = warm + offset
    cmd = [qg, "run", "--robot", robot, "--theta-deg", str(theta), "--warm-start-s", str(warm),
           "--duration-s", str(offset + after_s), "--push", f"{at}:{fx:g},{fy:g},0:{DURATION_S}"]
    for s in sets:
        cmd += ["--set", s]
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        return f"error: {out.stderr.strip()}"
    return verdict(out.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quadgait", default="target/release/quadgait")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--after-s", type=float, default=60.0,
                    help="simulated seconds after each push")
    ap.add_argument("--only", default="", help="conditions whose name contains this")
    ap.add_argument("--set", action="append", default=[], help="config change for every run")
    ap.add_argument("--warm-start-s", type=float, help="replaces each condition's warm start")
    args = ap.parse_args()
    conditions = [c for c in CONDITIONS if args.only in c[0]]
    if args.warm_start_s is not None:
        conditions = [(n, r, t, args.warm_start_s) for n, r, t, _ in conditions]
    cells = [(c, i, d, o) for c in conditions for i in IMPULSES_NS for d in DIRECTIONS
             for o in PUSH_OFFSETS_S]
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        futures = {cell: pool.submit(run, args.quadgait, args.set, cell[0][1], cell[0][2], cell[0][3],
                                     args.after_s, cell[1], cell[2], cell[3]) for cell in cells}
        results = {cell: f.result() for cell, f in futures.items()}
    print(f"# tools/recovery.py: pushes of {DURATION_S} s, {args.after_s:g} s simulated after each; "
          f"pushes at {', '.join(f'+{o:g}' for o in PUSH_OFFSETS_S)} s after the warm start"
          + "".join(f"; --set {s}" for s in args.set)
          + "; warm starts " + ", ".join(f"{c[3]:g} s" for c in conditions))
    print()
    print("| condition | impulse (N·s) | " + " | ".join(DIRECTIONS) + " |")
    print("| --- | --- | " + " | ".join("---" for _ in DIRECTIONS) + " |")
    for c in conditions:
        for i in IMPULSES_NS:
            row = [", ".join(results[(c, i, d, o)] for o in PUSH_OFFSETS_S) for d in DIRECTIONS]
            print(f"| {c[0]} | {i:g} | " + " | ".join(row) + " |")
    errors = [r for r in results.values() if r.startswith("error") or r == "?"]
    if errors:
        print(f"{len(errors)} runs failed: {errors[0]}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
