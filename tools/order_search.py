#!/usr/bin/env python3
"""Walk low, trot high on one body (issue 28): a search for the paper's order itself.

The score has a gradient. For a body and a numerics setting s, the *share* of LF cycles
classified walk over the low theta' band and trot over the high band (`frac_walk`, `frac_trot`
of `quadgait sweep`, counted over the cycles that start after the stage's warm-up, its
`--shares-after-s`), each the mean over the band's theta', and

    S_s = min(walk share low, trot share high)

The body's score is the worst case: the minimum of S_s over the numerics of the stage and over
the members of an ensemble. The reverse order's score (trot low, walk high) and every share are
kept beside it as user attributes. T1 = 20 ms and sigma' = 8.0 ms/N stay fixed (the paper's
constants, `quadgait sweep`'s defaults); `--sigma-range LO,HI` frees sigma' (a stated departure).

Staged budgets, pruned by Optuna's successive halving (SuccessiveHalvingPruner, reduction
factor `--eta`, promoting from a rung only once `--bootstrap` trials reached it; a stage-k score is reported at step eta**(k-1), so stage k is rung k-1):

    stage 1  shipped numerics                        300 s  theta' 0.5, 1.5       warm-up 100 s
    stage 2  shipped, 2x iterations, half the step   600 s  theta' 0.4, 0.6, 1.4, 1.6  warm-up 100 s
    stage 3  the same three, ensembles of 5        5000 s  theta' 0.4, 0.6, 1.4, 1.6  warm-up 500 s

The sampler and the pruner rank by S plus 1 % of the mean of its two shares (`objective_value`),
so a body with one gait absent still ranks by the other. A body whose worst-case S is 0 after a
stage (one of the two gaits absent in every member of some setting) is not promoted, whatever
the pruner says: the next stage's worst case adds settings and members to the minimum. A body
quadgait refuses as configured (a trajectory point out of reach) is pruned at stage 1 with the
reason kept. The study is an Optuna storage URL: `sqlite:///FILE.db` on one machine (a bare
path means that), a PostgreSQL URL for several machines; a killed search resumes, and several
workers (processes or machines) share one study; make the study once before starting several
workers on a new storage (any call does, e.g. `--report`: two processes creating a storage's
tables at the same moment race). `--enqueue-shipped` queues the bodies that
carry gaits, once the first rung has its bootstrap of trials, (the shipped robots, the sag/lift points that walk, interpolations along the sag
axis between a trotting and a walking body) before the sampler draws.

    pip install optuna
    python3 tools/order_search.py --storage order.db --trials 1000 [--jobs 1] [--seed 1]
        [--enqueue-shipped] [--stages 1|2|3] [--eta 30] [--bootstrap 60] [--work DIR] [--quadgait BIN]
    python3 tools/order_search.py --storage order.db --report [--limit N] [--csv FILE]
    python3 tools/order_search.py --score-table sweep.csv --low 0.4,0.6 --high 1.4,1.6

`--score-table` prints the order and reverse scores of one sweep table (a synthetic one in the
tests). Errors are one `error:` line: exit 2 for the input, 1 where a sweep failed.
"""

import argparse
import hashlib
import os
import shutil
import sys
import warnings

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import qg  # noqa: E402
import order_bodies  # noqa: E402

REFINEMENTS = {
    "shipped": {},
    "iterations_x2": {"physics.solver_iterations": 8},
    "step_half": {"physics.substeps": 2},
}
STAGES = {
    1: dict(settings=["shipped"], duration_s=300.0, low=[0.5], high=[1.5], warm_up_s=100.0, ensemble=None),
    2: dict(settings=list(REFINEMENTS), duration_s=600.0, low=[0.4, 0.6], high=[1.4, 1.6],
            warm_up_s=100.0, ensemble=None),
    3: dict(settings=list(REFINEMENTS), duration_s=5000.0, low=[0.4, 0.6], high=[1.4, 1.6],
            warm_up_s=500.0, ensemble=5),
}
SEED_KEY = "controller.start_seed"
LEGS = ("lf", "lh", "rf", "rh")


# ---- the score ------------------------------------------------------------------------------

def shares(rows, low, high):
    """The band shares of one setting's sweep rows, worst over ensemble members: for each
    member, the mean over the band's theta' of `frac_walk` / `frac_trot`; then the minimum over
    members. Returns walk_low, trot_high, trot_low, walk_high, and `fell` (any row)."""
    members = {}
    for r in rows:
        members.setdefault(r.get(SEED_KEY, ""), []).append(r)

    def band(member_rows, thetas, gait):
        cells = [float(r[f"frac_{gait}"]) for r in member_rows if near(float(r["theta_deg"]), thetas)]
        if len(cells) != len(thetas):
            raise qg.InputError(f"the table lacks theta' {thetas} for frac_{gait}")
        return sum(cells) / len(cells)

    out = {}
    for name, thetas, gait in [("walk_low", low, "walk"), ("trot_high", high, "trot"),
                               ("trot_low", low, "trot"), ("walk_high", high, "walk")]:
        out[name] = min(band(m, thetas, gait) for m in members.values())
    out["fell"] = int(any(r.get("fell") == "1" for r in rows))
    out["swing_n_max"] = worst_leg(rows, "swing_n")
    out["swing_touch_max"] = worst_leg(rows, "swing_touch")
    return out


def worst_leg(rows, column):
    """The swing load reported beside the shares (issue 28: a reported figure, not a gate): the
    largest `COLUMN_<leg>` over legs and rows; None where the table has no such cells."""
    cells = [float(r[k]) for r in rows for k in r
             if k.startswith(column + "_") and k[len(column) + 1:] in LEGS and r[k] != ""]
    return max(cells) if cells else None


def near(theta, thetas):
    return any(abs(theta - t) < 1e-6 for t in thetas)


def setting_score(s):
    """S_s: the paper's order (walk low, trot high) and the reverse (trot low, walk high)."""
    return min(s["walk_low"], s["trot_high"]), min(s["trot_low"], s["walk_high"])


def objective_value(order, per_setting):
    """What the sampler and the pruner rank by: the worst-case score S plus 1 % of the mean,
    over settings, of the two shares it is the minimum of, so that bodies whose S is 0 (one
    gait absent) still rank by how much of the other they show. S itself is what is reported."""
    mean = sum(s["walk_low"] + s["trot_high"] for s in per_setting.values()) / (2 * len(per_setting))
    return order + 0.01 * mean


def worst_case(per_setting):
    """The body's score over its settings: the minimum of S_s, and of the reverse."""
    scores = [setting_score(s) for s in per_setting.values()]
    return min(o for o, _ in scores), min(r for _, r in scores)


# ---- one stage of one body ------------------------------------------------------------------

class Refused(Exception):
    """quadgait refused the drawn body as configured (exit 2)."""


def run_stage(args, trial_dir, sets, stage, sigma):
    """Sweeps one stage's settings; {setting: shares}."""
    spec = STAGES[stage]
    thetas = sorted(spec["low"] + spec["high"])
    duration_s = spec["duration_s"] * args.time_scale
    extra = ["--shares-after-s", f"{spec['warm_up_s'] * args.time_scale:g}"]
    if sigma is not None:
        extra += ["--sigma", f"{sigma:.4f}"]
    per_setting = {}
    for name in spec["settings"]:
        rows = []
        for theta in thetas:
            out = os.path.join(trial_dir, f"stage{stage}_{name}_{theta:g}")
            try:
                qg.sweep(args.quadgait, out, thetas=[theta], duration_s=f"{duration_s:g}",
                         ensemble=spec["ensemble"], jobs=args.jobs, robot=args.robot,
                         sets=dict(sets, **REFINEMENTS[name]), extra=extra)
            except qg.Failed as e:
                if e.input_refused:
                    raise Refused(e.why)
                raise
            rows += qg.read_table(os.path.join(out, "sweep.csv")).rows
        per_setting[name] = shares(rows, spec["low"], spec["high"])
    return per_setting


def objective(args, trial, optuna):
    sets = order_bodies.suggest(trial)
    sigma = trial.suggest_float("sigma_ms_per_n", *args.sigma_range) if args.sigma_range else None
    trial_dir = os.path.join(args.work, f"trial_{trial.number:05d}")
    try:
        worst = None
        for stage in range(1, args.stages + 1):
            try:
                per_setting = run_stage(args, trial_dir, sets, stage, sigma)
            except Refused as why:
                trial.set_user_attr("refused", str(why))
                raise optuna.TrialPruned()
            order, reverse = worst_case(per_setting)
            trial.set_user_attr(f"stage{stage}", {"order": order, "reverse": reverse, **per_setting})
            value = objective_value(order, per_setting)
            trial.report(value, step=args.eta ** (stage - 1))
            if stage == args.stages:
                break
            if order <= 0.0 or trial.should_prune():
                raise optuna.TrialPruned()
        return value
    finally:
        if not args.keep:
            shutil.rmtree(trial_dir, ignore_errors=True)


def enqueue_shipped(study, args):
    """Queues the bodies that carry gaits once the first rung has its bootstrap of trials (a
    trial before that is pruned at stage 1 for want of competition, whatever it scores); once
    per study."""
    if study.user_attrs.get("shipped_enqueued"):
        return
    if sum(1 for t in study.trials if "stage1" in t.user_attrs) < args.bootstrap:
        return
    study.set_user_attr("shipped_enqueued", True)
    for params in order_bodies.shipped_bodies(args.quadgait):
        study.enqueue_trial(params)


# ---- the study ------------------------------------------------------------------------------

def storage_url(text):
    """An Optuna storage URL; a bare path is an SQLite file."""
    return text if "://" in text else f"sqlite:///{os.path.abspath(text)}"


def open_study(optuna, args):
    """The study, made or resumed. The sampler's seed is `--seed` plus the trials already in
    the study, so a resumed worker draws new bodies; give each worker its own `--seed`. A
    worker's heartbeat marks its running trial; one killed mid-trial is failed after the grace
    period and its body retried by the next worker (RetryFailedTrialCallback)."""
    url = storage_url(args.storage)
    retry = getattr(optuna.storages, "RetryHeartbeatStaleTrialCallback", None)
    if retry is not None:  # Optuna >= 4.9
        callback = {"heartbeat_stale_trial_callback": retry(max_retry=1)}
    else:
        callback = {"failed_trial_callback": optuna.storages.RetryFailedTrialCallback(max_retry=1)}
    storage = optuna.storages.RDBStorage(url, heartbeat_interval=30, grace_period=120, **callback)
    done = 0
    if args.study in optuna.get_all_study_names(storage):
        done = len(optuna.load_study(study_name=args.study, storage=storage).trials)
    sampler = optuna.samplers.TPESampler(seed=args.seed + done, n_startup_trials=50)
    # bootstrap_count: a rung promotes only once that many trials have reached it, so the first
    # trials are not promoted for want of competition (without it, the first two bodies of a
    # pilot study went on to stage 3, 60 runs of 5000 s, before 25 had finished stage 1).
    pruner = optuna.pruners.SuccessiveHalvingPruner(min_resource=1, reduction_factor=args.eta,
                                                    bootstrap_count=args.bootstrap)
    study = optuna.create_study(study_name=args.study, storage=storage, load_if_exists=True,
                                direction="maximize", sampler=sampler, pruner=pruner)
    fixed = {"eta": args.eta, "bootstrap": args.bootstrap, "sigma_range": list(args.sigma_range or []), "stages_spec": repr(STAGES),
             "time_scale": args.time_scale}
    if not args.report:
        # A report reads the trials only: any base robot will do.
        fixed["base_robot_sha256"] = base_robot_sha256(args.robot)
    have = study.user_attrs.get("settings")
    if have is not None and "base_robot_sha256" not in have and "base_robot_sha256" in fixed:
        # A study made before the base robot was pinned takes the robot of its first resume.
        have = dict(have, base_robot_sha256=fixed["base_robot_sha256"])
        study.set_user_attr("settings", have)
    if have is None:
        study.set_user_attr("settings", fixed)
    elif any(have.get(k) != fixed[k] for k in fixed):
        key = next(k for k in fixed if have.get(k) != fixed[k])
        qg.fail(f"study '{args.study}' was made with {key} = {have.get(key)}, not {fixed[key]}; "
                f"name another --study", 2)
    return study


def base_robot_sha256(path):
    """The search's base robot, pinned per study: the SHA-256 of its file's bytes. Every body is
    `--set` values over it, so a study resumed on an edited file would merge other bodies."""
    try:
        with open(path, "rb") as f:
            return hashlib.sha256(f.read()).hexdigest()
    except OSError as e:
        qg.fail(f"cannot read the base robot {path}: {e.strerror}", 2)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--storage", help="an Optuna storage URL, or an SQLite file's path")
    ap.add_argument("--study", default="order-sh")
    ap.add_argument("--trials", type=int, default=0, help="trials this worker adds")
    ap.add_argument("--stages", type=int, default=3, choices=[1, 2, 3], help="the last stage to run")
    ap.add_argument("--eta", type=int, default=30, help="successive halving's reduction factor")
    ap.add_argument("--bootstrap", type=int, default=60,
                    help="trials a rung needs before it promotes any (the pruner's bootstrap_count)")
    ap.add_argument("--sigma-range", default=None, metavar="LO,HI", help="search sigma' too (a departure)")
    ap.add_argument("--time-scale", type=float, default=1.0,
                    help="scale every stage's durations and warm-ups (tests; a study keeps its own)")
    ap.add_argument("--robot", default=os.path.join(qg.ROOT, "assets", "robot.toml"),
                    help="the base robot every body sets values over, pinned per study by its "
                         "SHA-256 (default: this checkout's assets/robot.toml; run long searches "
                         "on a copy, e.g. `git archive HEAD assets | tar -x -C DIR`, so that "
                         "editing the checkout cannot change them)")
    ap.add_argument("--enqueue-shipped", action="store_true", help="queue the bodies that carry gaits first")
    ap.add_argument("--report", action="store_true", help="print every trial as Markdown and stop")
    ap.add_argument("--limit", type=int, default=None, help="--report: the best N trials only")
    ap.add_argument("--csv", default=None, help="--report: also write every trial to this CSV")
    ap.add_argument("--score-table", metavar="SWEEP.csv", help="print one table's order score and stop")
    ap.add_argument("--low", default="0.4,0.6")
    ap.add_argument("--high", default="1.4,1.6")
    qg.add_search_args(ap, work="order-work")
    args = ap.parse_args()
    if args.score_table:
        try:
            s = shares(qg.read_table(args.score_table, sidecar=False).rows,
                       qg.numbers("--low", args.low), qg.numbers("--high", args.high))
        except (qg.InputError, KeyError, ValueError) as e:
            qg.fail(f"{args.score_table}: {e}", 2)
        order, reverse = setting_score(s)
        print(f"order {order:.4f} reverse {reverse:.4f} "
              + " ".join(f"{k} {v:.4f}" for k, v in s.items() if v is not None))
        return
    if not args.storage:
        qg.fail("--storage is needed (an Optuna URL, or an SQLite file's path)", 2)
    if args.sigma_range:
        args.sigma_range = tuple(qg.numbers("--sigma-range", args.sigma_range))
    optuna = qg.import_optuna()
    # The heartbeat and its retry are marked experimental; the search relies on them as they are.
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    if args.report:
        import order_report
        study = open_study(optuna, args)
        order_report.report(study, args.limit)
        if args.csv:
            order_report.write_csv(study, args.csv)
        return
    args.quadgait = qg.binary(args.quadgait)
    study = open_study(optuna, args)
    callbacks = [lambda study, _: enqueue_shipped(study, args)] if args.enqueue_shipped else []
    try:
        study.optimize(lambda t: objective(args, t, optuna), n_trials=args.trials,
                       catch=(qg.Failed,), callbacks=callbacks)
    except (qg.InputError, RuntimeError) as e:
        qg.fail(e, 1)
    except KeyboardInterrupt:
        qg.fail("interrupted: rerun the same command to resume the study", 130)
    print(f"{len(study.trials)} trials in '{args.study}' ({args.storage})")


if __name__ == "__main__":
    main()
