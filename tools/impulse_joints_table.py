#!/usr/bin/env python3
"""The table of docs/data/impulse-joints.md (issue 28, item 5) from its sweep folders.

Each folder DIR/{joints}_{robot}_{numerics}_{band} holds a `quadgait sweep --shares-after-s 100`
of two theta' (low band 0.4, 0.6; high band 1.4, 1.6). The shares are the order search's
(tools/order_search.py): the mean over the band's theta' of `frac_walk` / `frac_trot`, the order
S = min(walk low, trot high), the reverse min(trot low, walk high); beside them the worst leg's
mean swing toe force (`swing_n_<leg>`, max over legs and the four theta') and the conditions that
fell.

    python3 tools/impulse_joints_table.py DIR
"""

import csv
import os
import sys

ROBOTS = [("default", "assets/robot.toml"), ("one", "assets/robot-one-iteration.toml"),
          ("best", "order search trial 799")]
NUMERICS = [("it4", "4 iterations"), ("it8", "8 iterations"), ("half", "4 iterations, half step"),
            ("pgs4", "4 iterations, 4 sweeps each")]
JOINTS = ["impulse", "multibody"]
LEGS = ["lf", "lh", "rf", "rh"]


def rows(path):
    with open(os.path.join(path, "sweep.csv"), newline="") as f:
        return list(csv.DictReader(f))


def share(band_rows, gait):
    cells = [float(r[f"frac_{gait}"]) if r[f"frac_{gait}"] else 0.0 for r in band_rows]
    return sum(cells) / len(cells)


def main(root):
    print("| robot | joints | numerics | walk low | trot high | order S | trot low | walk high "
          "| reverse | worst swing N | fell |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for robot, label in ROBOTS:
        for joints in JOINTS:
            for numerics, nlabel in NUMERICS:
                base = os.path.join(root, f"{joints}_{robot}_{numerics}")
                try:
                    low, high = rows(base + "_low"), rows(base + "_high")
                except FileNotFoundError:
                    continue
                if len(low) != 2 or len(high) != 2:
                    continue  # a sweep still running
                wl, th = share(low, "walk"), share(high, "trot")
                tl, wh = share(low, "trot"), share(high, "walk")
                swing = [float(r[f"swing_n_{leg}"]) for r in low + high for leg in LEGS
                         if r.get(f"swing_n_{leg}")]
                fell = sum(r["fell"] == "1" for r in low + high)
                print(f"| {label} | {joints} | {nlabel} | {wl:.2f} | {th:.2f} | **{min(wl, th):.2f}** "
                      f"| {tl:.2f} | {wh:.2f} | {min(tl, wh):.2f} "
                      f"| {max(swing):.2f} | {fell}/4 |" if swing else "")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
