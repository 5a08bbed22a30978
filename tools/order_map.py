#!/usr/bin/env python3
"""Where each gait lives on the theta' x stance-sag plane (issue 28, item 6): the walk and trot
shares of each cell of a map sweep, as a Markdown table, worst (min) / mean over the cell's
ensemble members, and the worst leg's swing load (mean force, share of swing touching) beside them.

The maps of docs/search-order.md were made with, for LIFT in 8 15 and NUMERICS shipped (no
--set) or refined (--set physics.solver_iterations=8 --set physics.substeps=2):

    quadgait sweep --robot ROBOT.toml --from-deg 0.4 --to-deg 1.6 --step-deg 0.3 \\
        --param trajectory.stance_sag_mm=0:4:0.5 --set trajectory.swing_knee_lift_deg=LIFT \\
        [NUMERICS] --ensemble 3 --duration-s 300 --shares-after-s 100 --out MAP_DIR

    python3 tools/order_map.py MAP_DIR/sweep.csv

A cell reads `W a/b T c/d`: the walk share at its theta' (LF cycles after the warm-up classified
walk), worst member a, mean b; the same for trot. Errors are one `error:` line, exit 2.
"""

import argparse
import collections
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import qg  # noqa: E402

SAG = "trajectory.stance_sag_mm"
LEGS = ("lf", "lh", "rf", "rh")


def cells_of(rows):
    """{(sag, theta'): [rows]} of a map sweep."""
    cells = collections.defaultdict(list)
    for r in rows:
        cells[(float(r[SAG]), float(r["theta_deg"]))].append(r)
    return cells


def cell_text(members):
    """`W worst/mean T worst/mean` of one cell's members."""
    def pair(gait):
        v = [float(r[f"frac_{gait}"]) for r in members]
        return f"{min(v):.2f}/{sum(v) / len(v):.2f}"
    return f"W {pair('walk')} T {pair('trot')}"


def worst_leg(rows, column):
    """The largest `COLUMN_<leg>` of any leg in any row."""
    return max(float(r[f"{column}_{leg}"]) for r in rows for leg in LEGS if r[f"{column}_{leg}"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("table", help="a map sweep's sweep.csv")
    args = ap.parse_args()
    try:
        rows = qg.read_table(args.table).rows
        cells = cells_of(rows)
    except (qg.InputError, KeyError, ValueError) as e:
        qg.fail(f"{args.table}: not a theta' x {SAG} map ({e})", 2)
    sags = sorted({s for s, _ in cells})
    thetas = sorted({t for _, t in cells})
    print("| sag, mm \\ θ′ | " + " | ".join(f"{t:.1f}°" for t in thetas) + " |")
    print("| --- | " + " | ".join("---" for _ in thetas) + " |")
    for s in sags:
        print(f"| {s:g} | " + " | ".join(cell_text(cells[(s, t)]) for t in thetas) + " |")
    print(f"\nworst swing load: {worst_leg(rows, 'swing_n'):.2f} N (mean toe force in swing), touching "
          f"{100 * worst_leg(rows, 'swing_touch'):.0f} % of the swing (worst leg and row)")


if __name__ == "__main__":
    main()
