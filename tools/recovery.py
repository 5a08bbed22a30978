#!/usr/bin/env python3
"""Push recovery (issue 15): does a held gait come back after a push, and after how many cycles?

For each condition (a robot and theta'), each impulse and each direction, runs
`quadgait run --warm-start-s W --push ... --out RUN.csv` at three push times after the gait has
formed, and reads what the push did from the run's sidecar, its `[[recovery]]` table
(`analysis::recovery`, written by `quadgait run`): held (no cycle after the push left the gait),
"rec K" (recovered, its first cycle K LF cycles after the push), "→G" (another gait G
maintained), lost (none maintained again by the end), or fell. Prints a markdown table: per
condition, impulse and direction, the verdicts of the three push times.

    python3 tools/recovery.py [--quadgait BIN] [--jobs 2] [--after-s 60]
        [--only TEXT] [--set KEY=VALUE ...] [--warm-start-s S]

`--only` keeps the conditions whose name contains TEXT; `--set` passes config changes to every
run (e.g. `--set physics.solver_iterations=8`, the convergence check); `--warm-start-s` replaces
each condition's warm start (refined numerics form the gait later). The binary is `--quadgait
BIN`, else $QUADGAIT_BIN, else this checkout's release build, else quadgait on PATH (tools/qg.py); the robots are
this checkout's assets. Errors are one `error:` line: exit 2 for the input (a flag, no binary,
a `--set` quadgait refuses), 1 where runs failed.

Pushes are 0.1 s long on the body's centre of mass, along world +x ("front": the robot's
forward axis at the start) or +y ("side": its left). The robot weighs about 1 kg, so an impulse
of I N*s changes its speed by about I m/s.
"""

import argparse
import concurrent.futures
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import qg  # noqa: E402

ASSETS = os.path.join(qg.ROOT, "assets")
# (name, robot config, theta' deg, warm start s): the gait is maintained by the warm start's end
# (docs/reproduction.md; the walk exists only on the one-iteration variant).
CONDITIONS = [
    ("walk: 1-iteration robot, 0.40 deg", os.path.join(ASSETS, "robot-one-iteration.toml"), 0.40, 120.0),
    ("trot: default robot, 1.00 deg", os.path.join(ASSETS, "robot.toml"), 1.00, 60.0),
    ("trot: default robot, 1.50 deg", os.path.join(ASSETS, "robot.toml"), 1.50, 60.0),
]
# 0: the control, a push of no force (how often the gait breaks by itself in the same window).
IMPULSES_NS = [0.0, 0.1, 0.2, 0.4, 0.8, 1.2, 1.6]
DIRECTIONS = {"front": (1.0, 0.0), "side": (0.0, 1.0)}
# Seconds after the warm start at which the three pushes of a cell come (separate runs).
PUSH_OFFSETS_S = [5.0, 12.3, 19.7]
DURATION_S = 0.1


def verdict(entry):
    """A `[[recovery]]` table as a cell: held, rec K, →G, lost, fell."""
    outcome = entry.get("outcome")
    if outcome == "recovered":
        return f"rec {entry['cycles']}"
    if outcome == "changed":
        return f"→{entry['gait_again']}"
    return outcome if outcome in ("held", "lost", "fell") else "?"


def shown(result):
    """A run's verdict, or "error" where it failed."""
    return "error" if isinstance(result, Exception) else result


def run(binary, sets, robot, theta, warm, after_s, impulse, direction, offset, work):
    """One pushed run into `work`; its verdict, or a `Failed`/`InputError` to report."""
    fx, fy = (impulse / DURATION_S * c for c in DIRECTIONS[direction])
    at = warm + offset
    out = os.path.join(work, f"run_{theta}_{impulse}_{direction}_{offset}_{os.path.basename(robot)}.csv")
    try:
        qg.run(binary, ["run", "--robot", robot, "--theta-deg", theta, "--warm-start-s", warm,
                        "--duration-s", offset + after_s,
                        "--push", f"{at}:{fx:g},{fy:g},0:{DURATION_S}", *qg.set_args(sets),
                        "--out", out])
        entries = qg.read_sidecar(out).get("recovery", [])
    except (qg.Failed, qg.InputError) as e:
        return e
    finally:
        for path in (out, qg.sidecar_of(out)):
            if os.path.exists(path):
                os.remove(path)
    return verdict(entries[0]) if len(entries) == 1 else "?"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    qg.add_binary_arg(ap)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--after-s", type=float, default=60.0,
                    help="simulated seconds after each push")
    ap.add_argument("--only", default="", help="conditions whose name contains this")
    ap.add_argument("--set", action="append", default=[], help="config change for every run")
    ap.add_argument("--warm-start-s", type=float, help="replaces each condition's warm start")
    args = ap.parse_args()
    binary = qg.binary(args.quadgait)
    if args.jobs < 1 or args.after_s <= 0 or (args.warm_start_s is not None and args.warm_start_s < 0):
        qg.fail("need --jobs >= 1, --after-s > 0 and --warm-start-s >= 0", 2)
    conditions = [c for c in CONDITIONS if args.only in c[0]]
    if not conditions:
        qg.fail(f"--only {args.only!r} names no condition: " + "; ".join(c[0] for c in CONDITIONS), 2)
    if args.warm_start_s is not None:
        conditions = [(n, r, t, args.warm_start_s) for n, r, t, _ in conditions]
    cells = [(c, i, d, o) for c in conditions for i in IMPULSES_NS for d in DIRECTIONS
             for o in PUSH_OFFSETS_S]
    with tempfile.TemporaryDirectory(prefix="recovery-") as work, \
            concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        futures = {cell: pool.submit(run, binary, args.set, cell[0][1], cell[0][2], cell[0][3],
                                     args.after_s, cell[1], cell[2], cell[3], work) for cell in cells}
        results = {cell: f.result() for cell, f in futures.items()}
    failed = [r for r in results.values() if isinstance(r, Exception)]
    refused = all(isinstance(e, qg.Failed) and e.input_refused for e in failed)
    if failed and len(failed) == len(results):
        qg.fail(f"every run failed; the first: {failed[0]}", 2 if refused else 1)
    print(f"# tools/recovery.py: pushes of {DURATION_S} s, {args.after_s:g} s simulated after each; "
          f"pushes at {', '.join(f'+{o:g}' for o in PUSH_OFFSETS_S)} s after the warm start"
          + "".join(f"; --set {s}" for s in args.set)
          + "; warm starts " + ", ".join(f"{c[3]:g} s" for c in conditions))
    print()
    print("| condition | impulse (N·s) | " + " | ".join(DIRECTIONS) + " |")
    print("| --- | --- | " + " | ".join("---" for _ in DIRECTIONS) + " |")
    for c in conditions:
        for i in IMPULSES_NS:
            row = [", ".join(shown(results[(c, i, d, o)]) for o in PUSH_OFFSETS_S) for d in DIRECTIONS]
            print(f"| {c[0]} | {i:g} | " + " | ".join(row) + " |")
    if failed:
        qg.fail(f"{len(failed)} of {len(results)} runs failed (the \"error\" cells); the first: "
                f"{failed[0]}", 2 if refused else 1)
    unread = sum(r == "?" for r in results.values())
    if unread:
        qg.fail(f"{unread} runs' sidecars hold no single [[recovery]] table (the \"?\" cells)", 1)


if __name__ == "__main__":
    main()
