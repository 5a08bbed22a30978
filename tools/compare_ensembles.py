#!/usr/bin/env python3
"""Do two ensemble sweeps maintain the same gaits, as far as chaos lets one tell?

A single sweep's maintained gaits, compared condition by condition with another engine's (or
another numerics'), agree in some number of its conditions; the dynamics are chaotic, so that
number is itself a random variable. This script reads two `quadgait sweep --ensemble K` tables
(`sweep.csv`, one row per condition and member) and counts, for every pair of members, the
conditions whose maintained gaits agree: pairs within A, pairs within B, and pairs across A x B.
If the across-pairs agree as often as the within-pairs, the two sweeps are indistinguishable by
this measure. It also prints each condition's probabilities side by side.

    python3 tools/compare_ensembles.py A/sweep.csv B/sweep.csv [--names A,B]

Used for issue 22 (docs/performance.md): rapier3d 0.36.1 against the patched copy. A table is
read with its sidecar where it has one (tools/qg.py); a table that cannot be read, or that is
not an ensemble's, is one `error:` line and exit 2.
"""

import argparse
import itertools
import os
import statistics
import sys
from collections import defaultdict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import qg  # noqa: E402

SEED = "controller.start_seed"


def read(path):
    """{member: {theta: frozenset(gaits)}}, and the table's sidecar settings (None without)."""
    try:
        table = qg.read_table(path, sidecar=False)
    except qg.InputError as e:
        qg.fail(e, 2)
    if not table.rows or SEED not in table.rows[0]:
        qg.fail(f"{path} is not an ensemble sweep table (no {SEED} column)", 2)
    members = defaultdict(dict)
    for r in table.rows:
        gaits = frozenset(g for g in r["gaits"].split(";") if g and g != "none")
        members[int(r[SEED])][float(r["theta_deg"])] = gaits
    return dict(members), (table.settings if table.meta else None)


def differing_settings(a, b, prefix=""):
    """The dotted keys of the settings in which two sidecars differ."""
    keys = []
    for k in sorted(set(a) | set(b)):
        x, y = a.get(k), b.get(k)
        if isinstance(x, dict) and isinstance(y, dict):
            keys += differing_settings(x, y, f"{prefix}{k}.")
        elif x != y:
            keys.append(prefix + k)
    return keys


def agreement(a, b):
    """Conditions two members share, and in how many their maintained gaits agree."""
    shared = sorted(set(a) & set(b))
    return sum(a[t] == b[t] for t in shared), len(shared)


def pair_counts(pairs):
    counts = [agreement(a, b) for a, b in pairs]
    return [c for c, _ in counts], (counts[0][1] if counts else 0)


def describe(name, counts, n):
    if not counts:
        return f"{name}: no pairs"
    return (
        f"{name}: {len(counts)} pairs, agree in median {statistics.median(counts):g} of {n} "
        f"conditions (min {min(counts)}, max {max(counts)})"
    )


def probabilities(members, theta):
    p = defaultdict(float)
    for m in members.values():
        for g in m.get(theta, ()):
            p[g] += 1.0 / len(members)
    return ", ".join(f"{g} {v:.1f}" for g, v in sorted(p.items())) or "none"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--names", default="A,B")
    args = ap.parse_args()
    name_a, name_b = (args.names.split(",") + ["B"])[:2]
    (a, settings_a), (b, settings_b) = read(args.a), read(args.b)
    if settings_a is not None and settings_b is not None:
        keys = differing_settings(settings_a, settings_b)
        print(f"settings of {name_a} and {name_b}: " + (f"differ in {', '.join(keys)}" if keys else "the same"))
    within_a, n = pair_counts(itertools.combinations(a.values(), 2))
    within_b, _ = pair_counts(itertools.combinations(b.values(), 2))
    across, _ = pair_counts(itertools.product(a.values(), b.values()))
    same_seed, _ = pair_counts([(a[k], b[k]) for k in sorted(set(a) & set(b))])
    print(describe(f"within {name_a}", within_a, n))
    print(describe(f"within {name_b}", within_b, n))
    print(describe(f"across {name_a} x {name_b}", across, n))
    print(describe("same seed across", same_seed, n))
    print(f"\ntheta_deg | {name_a} P(gait maintained) | {name_b} P(gait maintained)")
    thetas = sorted(set().union(*(m.keys() for m in a.values())))
    for t in thetas:
        print(f"{t:.2f} | {probabilities(a, t)} | {probabilities(b, t)}")


if __name__ == "__main__":
    main()
