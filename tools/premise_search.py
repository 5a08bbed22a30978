#!/usr/bin/env python3
"""Can any body within the paper's description swing in the air? (issue 20, items 3 and 8)

The rule's premise is that a swinging toe reads 0 N. This search asks for the body on which the
premise comes closest to holding, and nothing else: Optuna's TPE draws the paper's free choices
(`worst_case_search.suggest`, with the Fig. 6a-like `lift_first` swing added to the swing shapes)
at T1 = 20 ms and sigma' = 8.0 ms/N, runs `quadgait sweep` over a few theta' at the shipped
numerics, and minimises the *worst* swing load: the largest, over legs and theta', of the mean
toe force in swing (`swing_n_<leg>`, N). A body that falls, or that `quadgait` refuses as
configured (a trajectory point out of the leg's reach), scores 10 N. Each trial's touching
share, mid-swing clearance, phase duty, support and gaits are kept as user attributes.

The premise holds (item 3) at <= 0.1 N and <= 10 % of swing samples touching on every leg.
`--refine N` reruns the N best trials at twice the solver iterations and at half the physics
step, so that a candidate counts only if it survives refining the numerics. The study keeps the
theta' and duration of its first call; a later call that names others is refused (exit 2).

    pip install optuna
    python3 tools/premise_search.py --storage premise.db --trials 200 [--theta 0.6,1.4]
        [--duration-s 120] [--sigma-range 8,30] [--work DIR] [--quadgait BIN] [--jobs N] [--seed 1]
    python3 tools/premise_search.py --storage premise.db --refine 5    # the study's settings
    python3 tools/premise_search.py --storage premise.db --report

The binary is `--quadgait BIN`, else $QUADGAIT_BIN, else this checkout's release build
(tools/qg.py). Errors are one `error:` line: exit 2 for the input (no binary, no Optuna, a study
with other settings), 1 where a sweep failed.
"""

import argparse
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import qg  # noqa: E402
from worst_case_search import REFINEMENTS, suggest  # noqa: E402

LEGS = ("lf", "lh", "rf", "rh")
FELL_SCORE_N = 10.0
SHAPES = ("joint_space", "cartesian", "lift_first")


def choices(trial, args):
    """The trial's --set values, and its sigma' when the study searches it too."""
    sets = suggest(trial, swing_shapes=SHAPES)
    flags = []
    if args.sigma_range:
        lo, hi = args.sigma_range
        flags = ["--sigma", f"{trial.suggest_float('sigma_ms_per_n', lo, hi):.4f}"]
    return sets, flags


def run_sweep(args, out, sets, flags=()):
    """The sweep's rows, or quadgait's message where it refused the drawn body."""
    try:
        qg.sweep(args.quadgait, out, thetas=args.theta, duration_s=args.duration_s,
                 jobs=args.jobs, sets=sets, extra=flags)
    except qg.Failed as e:
        if e.input_refused:  # the drawn body is not a valid robot (a point out of reach, ...)
            return e.why
        raise
    return qg.read_table(os.path.join(out, "sweep.csv")).rows


def premise_of(rows):
    """The worst swing load over legs and conditions, and what goes with it; `rows` is the
    sweep's message instead where the drawn body was refused."""
    if isinstance(rows, str):
        return {"worst_swing_n": FELL_SCORE_N, "fell": 0, "refused": rows}
    if any(r["fell"] == "1" for r in rows):
        return {"worst_swing_n": FELL_SCORE_N, "fell": 1}
    num = lambda r, k: float(r[k]) if r.get(k) not in (None, "") else float("nan")
    return {
        "worst_swing_n": max(num(r, f"swing_n_{leg}") for r in rows for leg in LEGS),
        "worst_touching": max(num(r, f"swing_touch_{leg}") for r in rows for leg in LEGS),
        "min_mid_swing_clear_mm": min(num(r, f"mid_swing_clear_mm_{leg}") for r in rows for leg in LEGS),
        "max_phase_duty": max(num(r, f"phase_duty_{leg}") for r in rows for leg in LEGS),
        "support_3_or_more": min(num(r, "support_4") + num(r, "support_3") for r in rows),
        "gaits": " / ".join(r["gaits"] for r in rows),
        "fell": 0,
    }


def measured(args, work, sets, flags):
    """The premise statistics of one body's sweep in `work`, removed after unless `--keep`."""
    try:
        return premise_of(run_sweep(args, work, sets, flags))
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)


def objective(args, trial):
    sets, flags = choices(trial, args)
    found = measured(args, os.path.join(args.work, f"trial_{trial.number:04d}"), sets, flags)
    for key, value in found.items():
        trial.set_user_attr(key, value)
    return found["worst_swing_n"]


def refine(args, study, n):
    """Reruns the n best trials at the refined numerics; kept as study attributes (a finished
    trial cannot take new attributes), `refined_<trial>_<setting>`."""
    import optuna

    best = sorted((t for t in study.trials if t.value is not None), key=lambda t: t.value)[:n]
    for t in best:
        for name, extra in REFINEMENTS.items():
            key = f"refined_{t.number}_{name}"
            if name == "shipped" or key in study.user_attrs:
                continue
            sets, flags = choices(optuna.trial.FixedTrial(t.params, number=t.number), args)
            sets.update(dict(s.split("=", 1) for s in extra))
            found = measured(args, os.path.join(args.work, f"refine_{t.number:04d}_{name}"), sets, flags)
            study.set_user_attr(key, found)
            print(f"trial {t.number} {name}: worst swing {found['worst_swing_n']:.2f} N", flush=True)


def report(study):
    trials = sorted((t for t in study.trials if t.value is not None), key=lambda t: t.value)
    if not trials:
        print("no finished trials")
        return
    cols = ["worst_touching", "min_mid_swing_clear_mm", "max_phase_duty", "support_3_or_more", "gaits"]
    print("| trial | worst swing N (shipped / 2x it. / half step) | " + " | ".join(cols) + " | choices |")
    print("|" + " --- |" * (3 + len(cols)))
    for t in trials:
        refined = " / ".join(f"{study.user_attrs[k]['worst_swing_n']:.2f}" for k in
                           (f"refined_{t.number}_{n}" for n in REFINEMENTS if n != "shipped")
                           if k in study.user_attrs)
        value = f"{t.value:.2f}" + (f" / {refined}" if refined else "")
        cells = []
        for c in cols:
            v = t.user_attrs.get(c, "")
            cells.append(f"{v:.2f}" if isinstance(v, float) else str(v))
        choices = ", ".join(f"{k}={v:.3g}" if isinstance(v, float) else f"{k}={v}" for k, v in t.params.items())
        print(f"| {t.number} | {value} | " + " | ".join(cells) + f" | {choices} |")
    print(f"\n{len(trials)} finished trials of {len(study.trials)} in study '{study.study_name}'")


def settings_of_study(study, args):
    """The study's conditions, stored with it at its first call: a later call uses them, and one
    that names others is refused, so no study mixes trials run under different settings."""
    asked = {}
    if args.theta is not None:
        asked["theta"] = qg.numbers("--theta", args.theta)
    if args.duration_s is not None:
        asked["duration_s"] = args.duration_s
    if args.sigma_range is not None:
        asked["sigma_range"] = qg.numbers("--sigma-range", args.sigma_range)
        if len(asked["sigma_range"]) != 2:
            qg.fail(f"--sigma-range {args.sigma_range}: give LO,HI", 2)
    stored = study.user_attrs.get("settings")
    if stored is None:
        stored = {"theta": [0.6, 1.4], "duration_s": 120.0, "sigma_range": None, **asked}
        study.set_user_attr("settings", stored)
    for key, value in asked.items():
        if stored[key] != value:
            qg.fail(f"study '{study.study_name}' runs {key} = {stored[key]}, not {value}; "
                    f"use another --study or --storage", 2)
    args.theta, args.duration_s = stored["theta"], stored["duration_s"]
    args.sigma_range = stored.get("sigma_range")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--storage", required=True, help="the study's SQLite file (created if missing)")
    ap.add_argument("--study", default="unloaded-swing")
    ap.add_argument("--trials", type=int, default=0, help="trials to add in this call")
    ap.add_argument("--refine", type=int, default=0, help="rerun this many best trials refined")
    ap.add_argument("--report", action="store_true", help="print every trial and stop")
    ap.add_argument("--theta", help="theta' of the conditions, degrees (default 0.6,1.4)")
    ap.add_argument("--duration-s", type=float, help="simulated time per condition (default 120)")
    ap.add_argument("--sigma-range", help="also search sigma' in LO,HI ms/N (outside the paper's "
                    "8.0: what item 8 asks would be needed)")
    qg.add_search_args(ap, work="premise-work")
    args = ap.parse_args()
    optuna = qg.import_optuna()
    storage = f"sqlite:///{os.path.abspath(args.storage)}"
    done = 0
    if args.study in optuna.get_all_study_names(storage):
        done = len(optuna.load_study(study_name=args.study, storage=storage).trials)
    study = optuna.create_study(study_name=args.study, storage=storage, load_if_exists=True,
                                direction="minimize",
                                sampler=optuna.samplers.TPESampler(seed=args.seed + done))
    if args.report:
        report(study)
        return
    settings_of_study(study, args)
    if args.trials or args.refine:
        args.quadgait = qg.binary(args.quadgait)
    try:
        if args.trials:
            study.optimize(lambda t: objective(args, t), n_trials=args.trials)
        if args.refine:
            refine(args, study, args.refine)
    except (qg.Failed, qg.InputError) as e:
        qg.fail(e, 1)
    print(f"{len([t for t in study.trials if t.value is not None])} finished trials in "
          f"'{args.study}' ({args.storage})")


if __name__ == "__main__":
    main()
