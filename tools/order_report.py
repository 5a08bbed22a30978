"""The order search's report (issue 28): what each stage kept, the best bodies, every trial.

`report(study, limit)` prints Markdown: trials per stage with their wall time, the best trials
with every share per setting, and the choices of each; `write_csv(study, path)` keeps every
trial as one CSV row (docs/search-order.csv), the data the Markdown summarises.
"""

import csv
import sys

import order_bodies

STAGE_KEYS = ("stage1", "stage2", "stage3")
SHARES = ("walk_low", "trot_high", "trot_low", "walk_high")


def stage_reached(t):
    return max([i + 1 for i, k in enumerate(STAGE_KEYS) if k in t.user_attrs] or [0])


def params_of(t):
    names = list(order_bodies.FLOATS) + list(order_bodies.INTS) + list(order_bodies.CHOICES)
    names += sorted(set(t.params) - set(names))
    return names


def cell(v):
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def row_of(t):
    """One trial as a flat dict: state, score, each stage's order/reverse and shares, params."""
    r = {"trial": t.number, "state": t.state.name, "score": "" if t.value is None else f"{t.value:.4f}",
         "stage_reached": stage_reached(t), "refused": t.user_attrs.get("refused", ""),
         "seconds": "" if t.datetime_complete is None or t.datetime_start is None
         else f"{(t.datetime_complete - t.datetime_start).total_seconds():.1f}"}
    for k in STAGE_KEYS:
        stage = t.user_attrs.get(k, {})
        r[f"{k}_order"] = cell(stage["order"]) if stage else ""
        r[f"{k}_reverse"] = cell(stage["reverse"]) if stage else ""
        for setting in ("shipped", "iterations_x2", "step_half"):
            s = stage.get(setting) if stage else None
            for share in SHARES + ("fell",):
                r[f"{k}_{setting}_{share}"] = cell(s[share]) if s else ""
    for name in params_of(t):
        r[name] = cell(t.params[name]) if name in t.params else ""
    return r


def best_value(t):
    """A trial's standing: its last stage's worst-case order score."""
    stages = [t.user_attrs[k]["order"] for k in STAGE_KEYS if k in t.user_attrs]
    return (stage_reached(t), min(stages) if stages else -1.0)


def write_csv(study, path):
    rows = [row_of(t) for t in study.trials]
    if not rows:
        return
    keys = list(rows[0])
    for r in rows:
        keys += [k for k in r if k not in keys]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)


def report(study, limit=None, out=sys.stdout):
    trials = study.trials
    say = lambda s="": print(s, file=out)
    say(f"study '{study.study_name}': {len(trials)} trials")
    say()
    say("| stage | reached | order score > 0 | best worst-case order | best reverse | wall time, worker-s |")
    say("| --- | --- | --- | --- | --- | --- |")
    for i, k in enumerate(STAGE_KEYS, 1):
        at = [t for t in trials if k in t.user_attrs]
        secs = sum((t.datetime_complete - t.datetime_start).total_seconds() for t in trials
                   if stage_reached(t) == i and t.datetime_complete and t.datetime_start)
        best = max((t.user_attrs[k]["order"] for t in at), default=0.0)
        rev = max((t.user_attrs[k]["reverse"] for t in at), default=0.0)
        pos = sum(1 for t in at if t.user_attrs[k]["order"] > 0)
        say(f"| {i} | {len(at)} | {pos} | {best:.3f} | {rev:.3f} | {secs:.0f} |")
    refused = sum(1 for t in trials if "refused" in t.user_attrs)
    say(f"\n{refused} bodies refused as configured (a trajectory point out of reach).\n")
    ranked = sorted((t for t in trials if stage_reached(t)), key=best_value, reverse=True)
    if limit:
        ranked = ranked[:limit]
    say("| trial | stage | order (worst) | reverse (worst) | shipped walk low / trot high | 8 it. | ½ step | choices |")
    say("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for t in ranked:
        k = STAGE_KEYS[stage_reached(t) - 1]
        st = t.user_attrs[k]
        pair = lambda s: f"{st[s]['walk_low']:.2f} / {st[s]['trot_high']:.2f}" if s in st else "—"
        choices = ", ".join(f"{n}={cell(t.params[n])}" for n in params_of(t) if n in t.params)
        say(f"| {t.number} | {stage_reached(t)} | {st['order']:.3f} | {st['reverse']:.3f} | "
            f"{pair('shipped')} | {pair('iterations_x2')} | {pair('step_half')} | {choices} |")
