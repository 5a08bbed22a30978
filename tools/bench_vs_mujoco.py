#!/usr/bin/env python3
"""quadgait's step rate against MuJoCo's on the same robot, measured back to back (issue 14).

Exports the robot (`quadgait export --mjcf`, the same config and `--set`s), then alternates, for
each repeat: `quadgait bench --repeats 1` (the rule, the toe-force sensing, the servos, rapier's
step), and `tools/mujoco_check.py --bench` on the export (the same rule and force read-out on
MuJoCo) at 10 ms (the shipped step; MuJoCo clamps the toe's contact time constant to two steps
there, 15x softer than stated) and at 2 ms x 5 substeps (where MuJoCo keeps the stated toe, as the
cross-engine check runs it). Interleaving keeps a busy machine's drift out of the ratios. Prints
medians and ratios; the last line is `ratio_vs_mujoco_10ms: <quadgait / MuJoCo loop>`.

    python3 tools/bench_vs_mujoco.py [--quadgait BIN] [--repeats 5]
        [--seconds 30] [--theta-deg 0.99] [--set KEY=VALUE ...] [--baseline OTHER_BINARY]

`--baseline` adds a second quadgait binary (e.g. one built against the published rapier3d) to
the same interleaved rounds and prints its median and the ratio of the two. The binary is
`--quadgait BIN`, else $QUADGAIT_BIN, else this checkout's release build, else quadgait on PATH (tools/qg.py).

Needs `pip install mujoco`. Errors are one `error:` line: exit 2 for the input (no binary, a
flag quadgait refuses), 1 where a benchmark failed.
"""

import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import qg  # noqa: E402


def number(key, text, sep):
    """The value of the machine-readable line `KEY<sep>VALUE` (`steps_per_s: N`, `key=N`)."""
    m = re.search(rf"^{re.escape(key)}{re.escape(sep)}\s*(\d+(?:\.\d*)?)\s*$", text, re.M)
    if not m:
        qg.fail(f"the benchmark printed no {key}{sep} line", 1)
    return float(m.group(1))


def run(cmd):
    """Runs a quadgait or mujoco_check command; its stdout, or one `error:` line."""
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        why = qg.last_error_line(out.stderr) or f"exit {out.returncode}"
        qg.fail(f"{os.path.basename(cmd[0])} {' '.join(cmd[1:3])} failed: {why}",
                2 if out.returncode == 2 else 1)
    return out.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    qg.add_binary_arg(ap)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--seconds", type=float, default=30.0)
    ap.add_argument("--theta-deg", type=float, default=0.99)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--baseline", help="a second quadgait binary, benched in the same rounds")
    a = ap.parse_args()
    a.quadgait = qg.binary(a.quadgait)
    if a.baseline:
        a.baseline = qg.binary(a.baseline)
    sets = qg.set_args(a.set)
    check = os.path.join(qg.HERE, "mujoco_check.py")
    with tempfile.TemporaryDirectory() as tmp:
        mjcf = os.path.join(tmp, "robot.xml")
        run([a.quadgait, "export", "--mjcf", mjcf, "--theta-deg", str(a.theta_deg), *sets])
        rates = {"quadgait": [], "mj10": [], "mj10_physics": [], "mj2x5": [], "baseline": []}
        for i in range(a.repeats):
            binaries = [("quadgait", a.quadgait)] + ([("baseline", a.baseline)] if a.baseline else [])
            for key, binary in binaries:
                q = run([binary, "bench", "--repeats", "1", "--seconds", str(a.seconds),
                         "--theta-deg", str(a.theta_deg), *sets])
                rates[key].append(number("steps_per_s", q, ":"))
            bench = [sys.executable, check, mjcf, "--bench", "--repeats", "1",
                     "--duration-s", str(a.seconds), "--theta-deg", str(a.theta_deg)]
            m = run(bench + ["--substeps", "1"])
            rates["mj10"].append(number("mujoco_steps_per_s", m, "="))
            rates["mj10_physics"].append(number("mujoco_physics_steps_per_s", m, "="))
            m5 = run(bench + ["--substeps", "5"])
            rates["mj2x5"].append(number("mujoco_steps_per_s", m5, "="))
            base = f", baseline {rates['baseline'][-1]:.0f}" if a.baseline else ""
            print(f"repeat {i + 1}: quadgait {rates['quadgait'][-1]:.0f}{base}, MuJoCo 10 ms "
                  f"{rates['mj10'][-1]:.0f} (physics alone {rates['mj10_physics'][-1]:.0f}), "
                  f"MuJoCo 2 ms x 5 {rates['mj2x5'][-1]:.0f} control steps/s", flush=True)
    med = {k: statistics.median(v) for k, v in rates.items() if v}
    print(f"# {a.repeats} repeats x {a.seconds:g} s simulated at theta' {a.theta_deg} deg, "
          f"one thread each, interleaved" + "".join(f"; --set {s}" for s in a.set))
    print(f"quadgait_steps_per_s: {med['quadgait']:.0f}")
    if a.baseline:
        print(f"baseline_steps_per_s: {med['baseline']:.0f}")
        ratios = [q / b for q, b in zip(rates["quadgait"], rates["baseline"])]
        print(f"ratio_vs_baseline: {med['quadgait'] / med['baseline']:.2f} (median of the "
              f"per-round ratios {statistics.median(ratios):.2f})")
    print(f"mujoco_10ms_steps_per_s: {med['mj10']:.0f} (physics and read-out alone "
          f"{med['mj10_physics']:.0f})")
    print(f"mujoco_2ms_x5_steps_per_s: {med['mj2x5']:.0f}")
    print(f"ratio_vs_mujoco_2ms_x5: {med['quadgait'] / med['mj2x5']:.2f}")
    print(f"ratio_vs_mujoco_10ms_physics_alone: {med['quadgait'] / med['mj10_physics']:.2f}")
    print(f"ratio_vs_mujoco_10ms: {med['quadgait'] / med['mj10']:.2f}")


if __name__ == "__main__":
    main()
