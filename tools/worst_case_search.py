#!/usr/bin/env python3
"""A search that scores the worst case (issue 20, item 6), with Optuna and a persistent study.

Each trial draws the paper's free choices -- the toe trajectory (stance height, sag, centres,
lengths, swing shape and lift), the weight's fore/aft position, the servo class and its
constants within a hobby servo's range, the knee directions, what the sensor reads as N, the
timing reading, the rubber tip's contact stiffness -- keeping T1 = 20 ms and sigma' = 8.0 ms/N
(the paper's constants, `quadgait sweep`'s defaults). It runs `quadgait sweep --ensemble K` over
a low and a high theta' band at three numerics: shipped, twice the solver iterations, half the
physics step. Its score is the *worst* of the three of

    mean over the low band of P(walk maintained)  x  mean over the high band of P(trot maintained)

and the rule's premise is a constraint: every swing unloaded (`swing_unloaded` of the rows;
Optuna's constrained TPE treats a trial with a loaded swing as infeasible whatever its score).

The study lives in an SQLite file (Optuna's RDB storage): a killed search resumes where it
stopped, and several machines can share one study. Every trial's choices, per-setting scores and
swing loads are kept in it as user attributes; `--report` prints them as a Markdown table.

    pip install optuna
    python3 tools/worst_case_search.py --storage search.db --trials 50 \
        [--study NAME] [--low 0.4,0.6] [--high 1.4,1.6] [--ensemble 5] [--duration-s 600] \
        [--work DIR] [--quadgait BIN] [--jobs N] [--seed 1] [--enqueue NAME=VALUE,...]
    python3 tools/worst_case_search.py --storage search.db --report

The binary is `--quadgait BIN`, else $QUADGAIT_BIN, else this checkout's release build
(tools/qg.py). Errors are one `error:` line: exit 2 for the input (no binary, no Optuna), 1
where a sweep failed.
"""

import argparse
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import qg  # noqa: E402

REFINEMENTS = {
    "shipped": [],
    "iterations_x2": ["physics.solver_iterations=8"],
    "step_half": ["physics.substeps=2"],
}


def suggest(trial, swing_shapes=("joint_space", "cartesian")):
    """The paper's free choices as --set values (docs/reproduction.md, "The model and its sources")."""
    sets = {
        "trajectory.stance_height_mm": trial.suggest_float("stance_height_mm", 95.0, 125.0),
        "trajectory.stance_sag_mm": trial.suggest_float("stance_sag_mm", 0.0, 15.0),
        "trajectory.stance_length_front_mm": trial.suggest_float("stance_length_front_mm", 40.0, 70.0),
        "trajectory.stance_length_hind_mm": trial.suggest_float("stance_length_hind_mm", 40.0, 70.0),
        "trajectory.stance_centre_front_mm": trial.suggest_float("stance_centre_front_mm", -10.0, 10.0),
        "trajectory.stance_centre_hind_mm": trial.suggest_float("stance_centre_hind_mm", -10.0, 10.0),
        "weight.position_mm.0": trial.suggest_float("weight_x_mm", -30.0, 30.0),
        "leg.knee_front": trial.suggest_categorical("knee_front", ["backward", "forward"]),
        "leg.knee_hind": trial.suggest_categorical("knee_hind", ["backward", "forward"]),
        "controller.sensed_force": trial.suggest_categorical(
            "sensed_force", ["floor_normal", "sensor_axis"]
        ),
        "controller.timing": trial.suggest_categorical("timing", ["carry_over", "round_up"]),
        "contact.natural_frequency_hz": trial.suggest_float("contact_hz", 20.0, 60.0),
    }
    shape = trial.suggest_categorical("swing_shape", list(swing_shapes))
    sets["trajectory.swing_shape"] = shape
    if shape == "joint_space":
        sets["trajectory.swing_knee_lift_deg"] = trial.suggest_float("swing_knee_lift_deg", 2.0, 25.0)
    else:
        sets["trajectory.swing_clearance_mm"] = trial.suggest_float("swing_clearance_mm", 5.0, 20.0)
    servo = trial.suggest_categorical("servo_model", ["spring", "position_loop"])
    sets["servo.model"] = servo
    if servo == "spring":
        sets["servo.stiffness_nm_per_rad"] = trial.suggest_float("servo_kp", 2.0, 40.0, log=True)
    else:
        sets["servo.loop_p_gain"] = trial.suggest_float("loop_p_gain", 0.02, 0.5, log=True)
    return sets


def band_probability(ensemble_csv, gait):
    """Mean over the band's conditions of P(gait maintained), and of P(swing unloaded)."""
    rows = qg.read_table(ensemble_csv).rows
    if not rows:
        raise RuntimeError(f"{ensemble_csv} has no rows")
    p = sum(float(r[f"p_{gait}"]) for r in rows) / len(rows)
    unloaded = sum(float(r["p_swing_unloaded"]) for r in rows) / len(rows)
    return p, unloaded


def sweep(args, out, thetas, sets):
    try:
        qg.sweep(args.quadgait, out, thetas=thetas, duration_s=args.duration_s,
                 ensemble=args.ensemble, jobs=args.jobs, sets=sets)
    except qg.Failed as e:
        if e.input_refused:  # the drawn body is not a valid robot (a point out of reach, ...)
            raise InvalidBody(e.why)
        raise
    return os.path.join(out, "ensemble.csv")


class InvalidBody(Exception):
    """quadgait refused the drawn choices as a robot (exit 2)."""


def objective(args, trial):
    try:
        return scored(args, trial)
    except InvalidBody as why:
        # Infeasible, with the worst score: the sampler learns to avoid the region.
        trial.set_user_attr("refused", str(why))
        trial.set_user_attr("constraint", [1.0])
        if hasattr(trial, "set_constraint"):
            trial.set_constraint("swing_loaded", 1.0)
        return 0.0
    finally:
        if not args.keep:
            shutil.rmtree(os.path.join(args.work, f"trial_{trial.number:04d}"), ignore_errors=True)


def scored(args, trial):
    sets = suggest(trial)
    worst, unloaded_worst = 1.0, 1.0
    for name, extra in REFINEMENTS.items():
        all_sets = dict(sets)
        all_sets.update(dict(s.split("=", 1) for s in extra))
        base = os.path.join(args.work, f"trial_{trial.number:04d}", name)
        walk, unloaded_low = band_probability(sweep(args, base + "_low", args.low, all_sets), "walk")
        trot, unloaded_high = band_probability(sweep(args, base + "_high", args.high, all_sets), "trot")
        score = walk * trot
        trial.set_user_attr(f"{name}_p_walk_low", walk)
        trial.set_user_attr(f"{name}_p_trot_high", trot)
        trial.set_user_attr(f"{name}_p_swing_unloaded", min(unloaded_low, unloaded_high))
        worst = min(worst, score)
        unloaded_worst = min(unloaded_worst, unloaded_low, unloaded_high)
    # Optuna's constraint convention: feasible when <= 0. Every member of every condition at
    # every setting must keep its swings unloaded.
    violation = 1.0 - unloaded_worst
    trial.set_user_attr("constraint", [violation])
    if hasattr(trial, "set_constraint"):  # Optuna >= 5
        trial.set_constraint("swing_loaded", violation)
    return worst


def enqueued_params(text):
    """`name=value,...` as the trial's parameters: numbers where they read as numbers."""
    params = {}
    for item in text.split(","):
        name, sep, value = item.strip().partition("=")
        if not sep or not name:
            qg.fail(f"--enqueue: '{item}' is not NAME=VALUE", 2)
        try:
            params[name] = float(value)
        except ValueError:
            params[name] = value
    return params


def constraints(trial):
    return trial.user_attrs.get("constraint", [1.0])


def report(study):
    trials = [t for t in study.trials if t.value is not None]
    if not trials:
        print("no finished trials")
        return
    # Every choice of `suggest` in a fixed order, so tables from different calls line up.
    keys = [
        "stance_height_mm", "stance_sag_mm", "stance_length_front_mm", "stance_length_hind_mm",
        "stance_centre_front_mm", "stance_centre_hind_mm", "weight_x_mm", "knee_front", "knee_hind",
        "sensed_force", "timing", "contact_hz", "swing_shape", "swing_knee_lift_deg",
        "swing_clearance_mm", "servo_model", "servo_kp", "loop_p_gain",
    ]
    keys += sorted({k for t in trials for k in t.params} - set(keys))
    print("| trial | worst score | unloaded (worst) | P(walk, low) | P(trot, high) | " + " | ".join(keys) + " |")
    print("|" + " --- |" * (5 + len(keys)))
    # Each probability under the three settings, shipped / 2x iterations / half step.
    per_setting = lambda t, what: "/".join(f"{t.user_attrs.get(f'{n}_{what}', 0.0):.2f}" for n in REFINEMENTS)
    for t in sorted(trials, key=lambda t: -t.value):
        unloaded = 1.0 - t.user_attrs.get("constraint", [1.0])[0]
        cells = [str(t.params.get(k, "")) if not isinstance(t.params.get(k), float) else f"{t.params[k]:.3g}"
                 for k in keys]
        print(f"| {t.number} | {t.value:.3f} | {unloaded:.2f} | {per_setting(t, 'p_walk_low')} | "
              f"{per_setting(t, 'p_trot_high')} | " + " | ".join(cells) + " |")
    print(f"\n{len(trials)} finished trials of {len(study.trials)} in study '{study.study_name}'")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--storage", required=True, help="the study's SQLite file (created if missing)")
    ap.add_argument("--study", default="walk-low-trot-high")
    ap.add_argument("--trials", type=int, default=0, help="trials to add in this call")
    ap.add_argument("--report", action="store_true", help="print every trial and stop")
    ap.add_argument("--low", default="0.4,0.6", help="theta' of the low band, degrees")
    ap.add_argument("--high", default="1.4,1.6", help="theta' of the high band, degrees")
    ap.add_argument("--ensemble", type=int, default=5)
    ap.add_argument("--duration-s", type=float, default=600.0)
    ap.add_argument("--enqueue", action="append", default=[], metavar="NAME=VALUE,...",
                    help="evaluate this body first (the choices as --report names them, e.g. a "
                         "premise search's closest body); repeatable")
    qg.add_search_args(ap, work="search-work")
    args = ap.parse_args()
    optuna = qg.import_optuna()
    args.low, args.high = qg.numbers("--low", args.low), qg.numbers("--high", args.high)
    storage = f"sqlite:///{os.path.abspath(args.storage)}"
    # The sampler is seeded by the trials already in the study, so a resumed search draws new
    # trials rather than repeating the first call's.
    done = 0
    if args.study in optuna.get_all_study_names(storage):
        done = len(optuna.load_study(study_name=args.study, storage=storage).trials)
    if hasattr(optuna.trial.Trial, "set_constraint"):  # Optuna >= 5: constraints on the trial
        sampler = optuna.samplers.TPESampler(seed=args.seed + done)
    else:
        sampler = optuna.samplers.TPESampler(seed=args.seed + done, constraints_func=constraints)
    study = optuna.create_study(
        study_name=args.study,
        storage=storage,
        load_if_exists=True,
        direction="maximize",
        sampler=sampler,
    )
    if args.report:
        report(study)
        return
    args.quadgait = qg.binary(args.quadgait)
    for body in args.enqueue:
        study.enqueue_trial(enqueued_params(body))
    try:
        study.optimize(lambda t: objective(args, t), n_trials=args.trials)
    except (qg.Failed, qg.InputError, RuntimeError) as e:
        qg.fail(e, 1)
    best = [t for t in study.trials if t.value is not None]
    print(f"{len(best)} finished trials in '{args.study}' ({args.storage})")


if __name__ == "__main__":
    main()
