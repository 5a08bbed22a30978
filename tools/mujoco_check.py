#!/usr/bin/env python3
"""Cross-engine check: the paper's gait rule on quadgait's robot, in MuJoCo.

Loads the model `quadgait export --mjcf FILE` wrote and runs the rule of crates/quadgait-core/src/controller/paper.rs
on it, line for line: each leg's joints step by theta' toward the next target point once per
T' = T1 + N*sigma', N that toe's normal force sensed at the start of the step, the next actuation
due T' after the previous due time (carry-over), all legs starting at mid-stance with every
period 0. The target points, start state and every constant come from the export's <custom>
block (qg_*), so nothing here re-derives the geometry; so do the gait table (each gait's ideal
lags behind LF, `analysis::Gait`) and the run CSV's columns (`output::RUN_CSV_HEADER` and the
body-pose columns), which an export without them is refused for, in one line.

  python3 tools/mujoco_check.py robot.xml --selftest [--substeps K]
      loads the model, checks the mass and the start toe positions against rapier's, settles 2 s
      at the start pose with the servos holding and prints the mean toe forces over the next 1 s
      as key=value lines (tests/it/mujoco.rs compares them with quadgait's).
  python3 tools/mujoco_check.py robot.xml --bench --theta-deg 0.99 --duration-s 30 --repeats 5
      control steps per second of this loop (rule, servos, physics, toe forces) and of the
      physics and read-out alone: the peer of `quadgait bench` (tools/bench_vs_mujoco.py).
  python3 tools/mujoco_check.py robot.xml --replay run.csv --theta-deg 0.8
      feeds the toe forces of a `quadgait run --out run.csv` to this port of the rule and prints
      the largest difference from that run's phases: the port is checked against the Rust rule.
  python3 tools/mujoco_check.py robot.xml --from-deg 0.4 --to-deg 1.6 --step-deg 0.4 \\
      --duration-s 300 --substeps 5 --out-dir runs/ [--quadgait BIN]
      one run CSV per theta' in `quadgait run`'s schema plus the body pose columns, then the
      gaits through `quadgait summarize` (the classifier exists once, in Rust); the binary is
      `--quadgait BIN`, else $QUADGAIT_BIN, else this checkout's release build, else quadgait on PATH (tools/qg.py).

Control every dt (10 ms); physics timestep dt/K with --substeps K; integrator implicitfast. The
toe force of a control step is the mean over its K substeps of the normal contact forces of
that toe's sphere with the floor (mj_contactForce): the impulse over dt, as rapier reports it.
Needs Python 3.11 and `pip install mujoco` (numpy comes with it). Errors are one `error:` line:
exit 2 for the input (a flag, a model that is not a quadgait export, no binary), 1 where a run
failed.
"""

import argparse
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import qg  # noqa: E402

LEGS = ["lf", "lh", "rf", "rh"]
TAU = 2.0 * math.pi
MAX_ACTUATIONS_PER_STEP = 64
TIME_EPS_S = 1e-9


def wrap(rad):
    """Phase::wrap: into [0, 2 pi)."""
    r = rad % TAU
    return 0.0 if r >= TAU else r


def circular_distance(a, b):
    d = (a - b) % TAU
    return min(d, TAU - d)


class NotAnExport(Exception):
    """The model lacks a table of the export's <custom> block."""


def row_cells(t_s, phases, dphi, forces, pose, gait):
    """One run CSV row by column name; `Check.columns` (the export's header) orders them."""
    cells = {"t_s": f"{t_s:.2f}", "gait": gait}
    cells.update({f"phase_{l}": f"{p:.6f}" for l, p in zip(LEGS, phases)})
    cells.update({f"dphi_{l}": f"{d:.6f}" for l, d in zip(LEGS[1:], dphi)})
    cells.update({f"n_{l}": f"{n:.4f}" for l, n in zip(LEGS, forces)})
    names = ("body_x_m", "body_y_m", "body_z_m", "body_up_z", "heading_rad")
    cells.update({k: f"{v:.6f}" for k, v in zip(names, pose)})
    return cells


class LegRule:
    """crates/quadgait-core/src/controller/paper.rs LegRule: command, target index, next due time, period."""

    def __init__(self, points, target, command):
        self.points = points  # [(phase_rad, hip_rad, knee_rad)]
        self.target = target
        self.hip, self.knee = command
        self.next_due_s = 0.0
        self.period_s = 0.0

    def next_index(self, i):
        return (i + 1) % len(self.points)

    def step_joints(self, theta_rad, stepping):
        if stepping == "proportional":
            budget = theta_rad
            for _ in range(len(self.points) + 1):
                _, gh, gk = self.points[self.target]
                dh, dk = gh - self.hip, gk - self.knee
                way = max(abs(dh), abs(dk))
                if way <= budget:
                    self.hip, self.knee = gh, gk
                    budget -= way
                    self.target = self.next_index(self.target)
                    if budget <= 0.0:
                        break
                else:
                    f = budget / way
                    self.hip += dh * f
                    self.knee += dk * f
                    break
        else:  # literal
            _, gh, gk = self.points[self.target]

            def toward(a, b):
                return a + max(-theta_rad, min(theta_rad, b - a))

            self.hip, self.knee = toward(self.hip, gh), toward(self.knee, gk)
            if (self.hip, self.knee) == (gh, gk):
                self.target = self.next_index(self.target)

    def phase(self):
        to = self.target
        n = len(self.points)
        frm = (to + n - 1) % n
        a, b = self.points[frm], self.points[to]
        seg = max(abs(b[1] - a[1]), abs(b[2] - a[2]))
        rem = max(abs(b[1] - self.hip), abs(b[2] - self.knee))
        progress = min(1.0, max(0.0, 1.0 - rem / seg)) if seg > 0.0 else 1.0
        phi0 = a[0]
        phi1 = TAU if to == 0 else b[0]
        return wrap(phi0 + (phi1 - phi0) * progress)


class Check:
    """The exported model, its rule constants, and the names the export gives things."""

    def __init__(self, path, substeps):
        import mujoco
        import numpy as np

        self.mj, self.np = mujoco, np
        self.model = mujoco.MjModel.from_xml_path(path)
        self.data = mujoco.MjData(self.model)
        num = self._numeric
        text = lambda name: self._text("qg_" + name)
        self.dt_s = num("dt_s")[0]
        self.substeps = substeps
        self.model.opt.timestep = self.dt_s / substeps
        self.model.opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        self.t1_ms = num("t1_ms")[0]
        self.sigma_ms_per_n = num("sigma_ms_per_n")[0]
        self.threshold_n = num("contact_threshold_n")[0]
        self.filter_ms = num("force_filter_ms")[0]
        # servo.dead_band_deg (exports before it existed have none): errors inside the band are
        # not corrected, larger ones by what exceeds it, as Simulation::command_servos does.
        has_band = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_NUMERIC, "qg_servo_dead_band_rad") >= 0
        self.dead_band_rad = num("servo_dead_band_rad")[0] if has_band else 0.0
        # servo.model = "position_loop" (CoppeliaSim's joint): before every physics step each
        # velocity actuator's control is clamp(P/h (q* - q), +-max speed), as Simulation does.
        has_loop = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_NUMERIC, "qg_servo_loop") >= 0
        self.loop_rate_per_s, self.loop_max_speed = num("servo_loop") if has_loop else (0.0, 0.0)
        self.rapier_mass_kg = num("total_mass_kg")[0]
        # rapier's toe forces standing by the selftest's protocol (exports before it had none)
        has_standing = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_NUMERIC,
                                         "qg_rapier_standing_toe_force_n") >= 0
        self.rapier_standing_n = num("rapier_standing_toe_force_n") if has_standing else None
        self.stepping = text("joint_stepping")
        self.timing = text("timing")
        has_sensed = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_TEXT, "qg_sensed_force") >= 0
        self.sensed_force = text("sensed_force") if has_sensed else "floor_normal"
        self._read_tables(num, text)
        self.traj, self.start, self.start_toe = {}, {}, {}
        for leg in LEGS:
            flat = num("traj_" + leg)
            self.traj[leg] = [tuple(flat[i : i + 3]) for i in range(0, len(flat), 3)]
            self.start[leg] = num("start_" + leg)
            self.start_toe[leg] = num("start_toe_m_" + leg)
        gid = lambda n: mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, n)
        self.floor = gid("floor")
        self.toe = [gid("toe_" + leg) for leg in LEGS]
        bid = lambda n: mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, n)
        self.shank = [bid("shank_" + leg) for leg in LEGS]
        aid = lambda n: mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_ACTUATOR, n)
        self.act = [(aid("hip_" + leg), aid("knee_" + leg)) for leg in LEGS]
        qadr = lambda a: int(self.model.jnt_qposadr[self.model.actuator_trnid[a, 0]])
        self.act_qpos = [(qadr(h), qadr(k)) for h, k in self.act]
        self.targets = None
        self.key = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_KEY, "start")
        self._force = np.zeros(6)

    def _read_tables(self, num, text):
        """The gait table (`qg_gaits`, `qg_gait_lag_cycles`: three lags of LH, RF, RH behind LF
        per gait, in cycles; `qg_gait_tolerance_rad`) and the run CSV's columns
        (`qg_run_csv_header`, then `qg_run_csv_pose_columns`), as quadgait defines them."""
        names = text("gaits").split(",")
        lags = num("gait_lag_cycles")
        if len(lags) != 3 * len(names):
            raise NotAnExport(f"qg_gait_lag_cycles holds {len(lags)} values for {len(names)} gaits, not 3 each")
        self.gaits = [(n, lags[3 * i : 3 * i + 3]) for i, n in enumerate(names)]
        self.tolerance_rad = num("gait_tolerance_rad")[0]
        self.columns = text("run_csv_header").split(",") + text("run_csv_pose_columns").split(",")
        known = row_cells(0.0, [0.0] * 4, [0.0] * 3, [0.0] * 4, [0.0] * 5, "none")
        unknown = [c for c in self.columns if c not in known]
        if unknown:
            raise NotAnExport(f"the export's run CSV has columns this script does not write: {', '.join(unknown)}")

    def _numeric(self, name):
        """A <custom><numeric name="qg_NAME">'s values."""
        mj, m = self.mj, self.model
        i = mj.mj_name2id(m, mj.mjtObj.mjOBJ_NUMERIC, "qg_" + name)
        if i < 0:
            raise NotAnExport(f"no <numeric name='qg_{name}'>")
        adr, size = m.numeric_adr[i], m.numeric_size[i]
        return [float(v) for v in m.numeric_data[adr : adr + size]]

    def _text(self, name):
        """A <custom><text>'s string (the bindings have no named accessor for texts)."""
        mj, m = self.mj, self.model
        i = mj.mj_name2id(m, mj.mjtObj.mjOBJ_TEXT, name)
        if i < 0:
            raise NotAnExport(f"no <text name='{name}'>")
        adr, size = m.text_adr[i], m.text_size[i]
        return bytes(m.text_data[adr : adr + size]).split(b"\0")[0].decode()

    def classify(self, dphi):
        """Only for the CSV's per-row `gait` column; `quadgait summarize` classifies the cycles."""
        for name, ideal in self.gaits:
            if all(circular_distance(i * TAU, d) <= self.tolerance_rad for i, d in zip(ideal, dphi)):
                return name
        return "none"

    def reset(self):
        """The exported start; the servos hold the start targets until the rule commands."""
        self.mj.mj_resetDataKeyframe(self.model, self.data, self.key)
        self.targets = [tuple(self.start[leg][1:3]) for leg in LEGS]

    def toe_forces_n(self):
        """Each toe's force as quadgait's sensor reads it (controller.sensed_force, `qg_sensed_force`;
        exports before it existed read the floor normal): the floor's normal force on the toe
        sphere, or its whole contact force projected on the shank's axis from toe to knee."""
        out = [0.0] * 4
        d = self.data
        for i in range(d.ncon):
            c = d.contact[i]
            pair = (c.geom1, c.geom2)
            if self.floor not in pair:
                continue
            other = c.geom2 if c.geom1 == self.floor else c.geom1
            if other in self.toe:
                self.mj.mj_contactForce(self.model, d, i, self._force)
                leg = self.toe.index(other)
                if self.sensed_force == "sensor_axis":
                    # The contact frame's rows are the normal and the two tangents; the force acts
                    # on geom2 (on geom1 with the opposite sign).
                    frame = self.np.asarray(c.frame).reshape(3, 3)
                    world = frame.T @ self._force[:3] * (1.0 if c.geom2 == other else -1.0)
                    axis = d.xpos[self.shank[leg]] - d.geom_xpos[other]
                    out[leg] += max(float(world @ axis / self.np.linalg.norm(axis)), 0.0)
                else:
                    out[leg] += float(self._force[0])
        return out

    def physics_step(self):
        """K substeps; returns each toe's mean normal force over them (impulse / dt)."""
        total = [0.0] * 4
        for _ in range(self.substeps):
            self.apply_servo_law()
            self.mj.mj_step(self.model, self.data)
            total = [a + b for a, b in zip(total, self.toe_forces_n())]
        return [f / self.substeps for f in total]

    def apply_servo_law(self):
        """Each actuator's control from its joint's angle q and target, before every physics
        step, as Simulation::command_servos does: with a dead band the position target moves
        by the error beyond the band; the position-loop servo's velocity actuator gets the
        target speed clamp(P/h (target - q), +-max speed)."""
        if self.targets is None or (self.loop_rate_per_s <= 0.0 and self.dead_band_rad <= 0.0):
            return
        band, vmax = self.dead_band_rad, self.loop_max_speed
        for (hip, knee), (qh, qk), (th, tk) in zip(self.act, self.act_qpos, self.targets):
            for a, qa, target in ((hip, qh, th), (knee, qk, tk)):
                q = float(self.data.qpos[qa])
                e = target - q
                e = math.copysign(max(abs(e) - band, 0.0), e) if band > 0.0 else e
                if self.loop_rate_per_s > 0.0:
                    self.data.ctrl[a] = min(max(self.loop_rate_per_s * e, -vmax), vmax)
                else:
                    self.data.ctrl[a] = q + e

    def pose(self):
        q = self.data.qpos
        x, y, z = float(q[0]), float(q[1]), float(q[2])
        w, qx, qy, qz = (float(v) for v in q[3:7])
        up_z = 1.0 - 2.0 * (qx * qx + qy * qy)
        fx, fy = 1.0 - 2.0 * (qy * qy + qz * qz), 2.0 * (qx * qy + w * qz)
        return x, y, z, up_z, math.atan2(fy, fx)

    def rules(self):
        """Every leg at its exported start: command, target point, next due 0, period 0."""
        return [LegRule(self.traj[l], int(self.start[l][0]), self.start[l][1:3]) for l in LEGS]

    def actuate(self, rules, t_s, forces_n, theta_rad):
        """PaperController::actuate: each leg with its own force only."""
        for rule, force_n in zip(rules, forces_n):
            for _ in range(MAX_ACTUATIONS_PER_STEP):
                if t_s + TIME_EPS_S < rule.next_due_s:
                    break
                rule.step_joints(theta_rad, self.stepping)
                # Eq. 5, T' = T1 + N sigma', from the force sensed at the start of this step.
                rule.period_s = (self.t1_ms + max(force_n, 0.0) * self.sigma_ms_per_n) * 1e-3
                base = rule.next_due_s if self.timing == "carry_over" else t_s
                rule.next_due_s = base + rule.period_s

    def replay(self, run_csv, theta_deg):
        """Feeds a `quadgait run` CSV's toe forces to this port of the rule and compares the
        phases it gets with the CSV's: the port is the rule if they agree (to the CSV's 6
        decimals; its 4-decimal forces shift due times by < 1 us, so after many actuations one
        can fall on the other side of a step)."""
        import csv

        rules, theta_rad = self.rules(), math.radians(theta_deg)
        worst, steps = 0.0, 0
        with open(run_csv, newline="") as f:
            for k, row in enumerate(csv.DictReader(f)):
                forces = [float(row["n_" + l]) for l in LEGS]
                self.actuate(rules, k * self.dt_s, forces, theta_rad)
                got = [r.phase() for r in rules]
                want = [float(row["phase_" + l]) for l in LEGS]
                worst = max(worst, *(circular_distance(a, b) for a, b in zip(got, want)))
                steps = k + 1
        print(f"replay_steps={steps}")
        print(f"replay_max_phase_error_rad={worst:.3g}")

    def run(self, theta_deg, duration_s, csv_path):
        """One condition, written as a run CSV; the loop of Simulation::step."""
        self.reset()
        rules = self.rules()
        theta_rad = math.radians(theta_deg)
        gain = self.dt_s / (self.filter_ms * 1e-3 + self.dt_s)
        reading = None
        forces = [0.0] * 4  # nothing solved yet at t = 0, as in rapier
        steps = round(duration_s / self.dt_s)
        with open(csv_path, "w", newline="") as out:
            out.write(",".join(self.columns) + "\n")
            for step in range(steps):
                t_s = step * self.dt_s
                if reading is None or gain >= 1.0:
                    reading = list(forces)
                else:
                    reading = [y + gain * (n - y) for y, n in zip(reading, forces)]
                self.actuate(rules, t_s, reading, theta_rad)
                for rule, (hip, knee) in zip(rules, self.act):
                    self.data.ctrl[hip] = rule.hip
                    self.data.ctrl[knee] = rule.knee
                self.targets = [(rule.hip, rule.knee) for rule in rules]
                phases = [r.phase() for r in rules]
                dphi = [wrap(phases[0] - p) for p in phases[1:]]
                x, y, z, up_z, heading = self.pose()
                if not all(math.isfinite(v) for v in (x, y, z, up_z)) or z < -0.05:
                    print(f"diverged at t = {t_s:.2f} s", file=sys.stderr)
                    break
                cells = row_cells(t_s, phases, dphi, forces, (x, y, z, up_z, heading), self.classify(dphi))
                out.write(",".join(cells[c] for c in self.columns) + "\n")
                forces = self.physics_step()

    def bench(self, theta_deg, seconds, repeats):
        """Control steps per second, median of `repeats`: (a) the whole loop of `run` -- the rule
        in Python, the servo commands, the physics and the toe-force read-out -- without writing
        rows, and (b) the physics and read-out alone (mj_step + mj_contactForce), what MuJoCo's C
        costs per step with the rule taken away."""
        import time

        steps = round(seconds / self.dt_s)
        theta_rad = math.radians(theta_deg)
        loop, physics = [], []
        for _ in range(repeats):
            self.reset()
            rules, forces = self.rules(), [0.0] * 4
            start = time.perf_counter()
            for step in range(steps):
                self.actuate(rules, step * self.dt_s, forces, theta_rad)
                for rule, (hip, knee) in zip(rules, self.act):
                    self.data.ctrl[hip] = rule.hip
                    self.data.ctrl[knee] = rule.knee
                self.targets = [(rule.hip, rule.knee) for rule in rules]
                forces = self.physics_step()
            loop.append(steps / (time.perf_counter() - start))
            self.reset()
            start = time.perf_counter()
            for _ in range(steps):
                self.physics_step()
            physics.append(steps / (time.perf_counter() - start))
        median = lambda v: sorted(v)[len(v) // 2]
        print(f"mujoco_version={self.mj.__version__}")
        print(f"timestep_s={self.model.opt.timestep} substeps={self.substeps}")
        print(f"mujoco_steps_per_s={median(loop):.0f}")
        print(f"mujoco_physics_steps_per_s={median(physics):.0f}")

    def selftest(self, settle_s=2.0, average_s=1.0):
        mj = self.mj
        self.reset()
        mj.mj_kinematics(self.model, self.data)
        toe_err_m = max(
            math.dist(self.data.geom_xpos[g], self.start_toe[leg]) for g, leg in zip(self.toe, LEGS)
        )
        mass_kg = float(sum(self.model.body_mass[1:]))
        for _ in range(round(settle_s / self.dt_s)):
            self.physics_step()
        n = round(average_s / self.dt_s)
        mean = [0.0] * 4
        for _ in range(n):
            mean = [a + b / n for a, b in zip(mean, self.physics_step())]
        weight_n = mass_kg * -float(self.model.opt.gravity[2])
        print(f"mujoco_version={mj.__version__}")
        print(f"timestep_s={self.model.opt.timestep}")
        print(f"mass_kg={mass_kg:.6f}")
        print(f"rapier_mass_kg={self.rapier_mass_kg:.6f}")
        print(f"start_toe_error_mm={toe_err_m * 1e3:.6f}")
        print("toe_force_n=" + ",".join(f"{f:.5f}" for f in mean))
        print(f"toe_force_sum_n={sum(mean):.5f}")
        rapier = self.rapier_standing_n
        if rapier is None:
            print("rapier_toe_force_n=n/a (an export older than this check: export it again)")
        else:
            print("rapier_toe_force_n=" + ",".join(f"{f:.5f}" for f in rapier))
            print(f"rapier_toe_force_sum_n={sum(rapier):.5f}")
            print("toe_force_vs_rapier_pct=" + ",".join(
                f"{100 * (m / r - 1):+.2f}" for m, r in zip(mean, rapier)))
        print(f"weight_n={weight_n:.5f}")
        print(f"body_z_m={self.pose()[2]:.6f}")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("mjcf", help="the model `quadgait export --mjcf` wrote")
    p.add_argument("--selftest", action="store_true", help="mass, start pose, standing toe forces")
    p.add_argument("--bench", action="store_true",
                   help="control steps per second (median of --repeats runs of --duration-s) at --theta-deg")
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--replay", metavar="RUN.csv",
                   help="check this port of the rule on a `quadgait run` CSV's forces (with --theta-deg)")
    p.add_argument("--theta-deg", type=float, help="theta' of the --replay run")
    p.add_argument("--substeps", type=int, default=1, help="physics steps per 10 ms control step")
    p.add_argument("--from-deg", type=float, default=0.4)
    p.add_argument("--to-deg", type=float, default=1.6)
    p.add_argument("--step-deg", type=float, default=0.4)
    p.add_argument("--duration-s", type=float, default=300.0)
    p.add_argument("--out-dir", default="mujoco_runs")
    p.add_argument("--quadgait", metavar="BIN", help="the quadgait binary for `summarize` "
                   "(default: $QUADGAIT_BIN, else this checkout's release build, else "
                   "quadgait on PATH)")
    a = p.parse_args()
    if a.substeps < 1:
        qg.fail("--substeps must be >= 1", 2)
    if a.step_deg <= 0 or a.to_deg < a.from_deg or a.from_deg <= 0 or a.duration_s <= 0:
        qg.fail("need 0 < --from-deg <= --to-deg, --step-deg > 0, --duration-s > 0", 2)
    if a.replay and a.theta_deg is None:
        qg.fail("--replay needs --theta-deg", 2)
    sweep = not (a.selftest or a.bench or a.replay)
    qg_binary = qg.binary(a.quadgait) if sweep else None  # before the runs, not after them
    try:
        import mujoco  # noqa: F401
    except ImportError:
        qg.fail("the mujoco Python package is missing: pip install mujoco", 2)
    try:
        check = Check(a.mjcf, a.substeps)
    except NotAnExport as e:
        qg.fail(f"{a.mjcf} is not a quadgait export, or one older than this script ({e} in its "
                f"<custom> block): export it again with `quadgait export --mjcf`", 2)
    except Exception as e:  # a missing file, a bad model
        qg.fail(f"cannot load {a.mjcf}: {str(e).strip().splitlines()[0]}", 2)
    if a.selftest:
        check.selftest()
        return
    if a.bench:
        check.bench(a.theta_deg or 0.99, a.duration_s, max(a.repeats, 1))
        return
    if a.replay:
        try:
            check.replay(a.replay, a.theta_deg)
        except (OSError, KeyError, ValueError) as e:
            qg.fail(f"cannot replay {a.replay}: {e}", 2)
        return
    try:
        os.makedirs(a.out_dir, exist_ok=True)
    except OSError as e:
        qg.fail(f"cannot make {a.out_dir}: {e}", 1)
    count = int(math.floor((a.to_deg - a.from_deg) / a.step_deg + 0.5)) + 1
    thetas = [round(a.from_deg + i * a.step_deg, 9) for i in range(count)]
    paths = []
    for theta in thetas:
        path = os.path.join(a.out_dir, f"mujoco_theta{theta:.2f}_sub{a.substeps}.csv")
        try:
            check.run(theta, a.duration_s, path)
        except OSError as e:
            qg.fail(f"cannot write {path}: {e}", 1)
        paths.append(path)
        print(f"wrote {path}", flush=True)
    cmd = [qg_binary, "summarize", "--t1-ms", str(check.t1_ms),
           "--contact-threshold-n", str(check.threshold_n),
           "--theta-deg", ",".join(f"{t}" for t in thetas), *paths]
    sys.exit(subprocess.call(cmd))  # quadgait's own output, error line and exit code


if __name__ == "__main__":
    main()
