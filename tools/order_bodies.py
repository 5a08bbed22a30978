"""The order search's bodies (issue 28, item 3): the space it draws from, and the bodies that
carry gaits, queued first.

Every dimension is an absolute `--set` value over the shipped `assets/robot.toml`, so a shipped
variant is one point of the space: its values are read from its resolved configuration (the
`[settings.robot]` of a one-second sweep's sidecar), not retyped here. The ranges are the paper's
free choices (docs/reproduction.md, "The model and its sources"): the trajectory, where the mass
sits, a hobby servo's stiffness, damping and dead band, the rubber toe's stiffness and friction,
the knee directions, and how the rule reads time and force. T1 and sigma' are not here.
"""

import os
import tempfile

import qg

# name: (config key, low, high, log scale); a float dimension.
FLOATS = {
    "com_x_mm": ("body.com_mm.0", -8.0, 2.0, False),
    "weight_x_mm": ("weight.position_mm.0", -30.0, 30.0, False),
    "weight_z_mm": ("weight.position_mm.2", 15.0, 45.0, False),
    "stance_height_mm": ("trajectory.stance_height_mm", 110.0, 128.0, False),
    "stance_sag_mm": ("trajectory.stance_sag_mm", -4.0, 8.0, False),
    "stance_length_front_mm": ("trajectory.stance_length_front_mm", 40.0, 70.0, False),
    "stance_length_hind_mm": ("trajectory.stance_length_hind_mm", 40.0, 70.0, False),
    "stance_centre_front_mm": ("trajectory.stance_centre_front_mm", -10.0, 10.0, False),
    "stance_centre_hind_mm": ("trajectory.stance_centre_hind_mm", -10.0, 10.0, False),
    "swing_knee_lift_deg": ("trajectory.swing_knee_lift_deg", 2.0, 25.0, False),
    "swing_clearance_mm": ("trajectory.swing_clearance_mm", 5.0, 25.0, False),
    "servo_kp": ("servo.stiffness_nm_per_rad", 2.0, 15.0, True),
    "servo_kd": ("servo.damping_nms_per_rad", 0.05, 0.4, True),
    "dead_band_deg": ("servo.dead_band_deg", 0.0, 2.0, False),
    "contact_hz": ("contact.natural_frequency_hz", 15.0, 60.0, False),
    "friction": ("contact.friction", 0.4, 1.2, False),
    "force_filter_ms": ("controller.force_filter_ms", 0.0, 20.0, False),
}
INTS = {"swing_points": ("trajectory.swing_points", 1, 5)}
CHOICES = {
    "swing_shape": ("trajectory.swing_shape", ["joint_space", "cartesian"]),
    "knee_front": ("leg.knee_front", ["backward", "forward"]),
    "knee_hind": ("leg.knee_hind", ["backward", "forward"]),
    "timing": ("controller.timing", ["carry_over", "round_up"]),
    "sensed_force": ("controller.sensed_force", ["floor_normal", "sensor_axis"]),
}

SHIPPED = ["robot.toml", "robot-one-iteration.toml", "robot-dead-band.toml", "robot-walk.toml",
           "robot-both.toml", "robot-fig12.toml", "robot-trot.toml"]


def suggest(trial):
    """The trial's body as `--set` values."""
    sets = {}
    for name, (key, lo, hi, log) in FLOATS.items():
        sets[key] = f"{trial.suggest_float(name, lo, hi, log=log):.6g}"
    for name, (key, lo, hi) in INTS.items():
        sets[key] = trial.suggest_int(name, lo, hi)
    for name, (key, options) in CHOICES.items():
        sets[key] = trial.suggest_categorical(name, options)
    return sets


def clamp(name, value):
    if name in FLOATS:
        _, lo, hi, _ = FLOATS[name]
        return min(max(float(value), lo), hi)
    if name in INTS:
        _, lo, hi = INTS[name]
        return min(max(int(value), lo), hi)
    return value


def lookup(robot, key):
    node = robot
    for part in key.split("."):
        node = node[int(part)] if isinstance(node, list) else node[part]
    return node


def resolved(robot_file, qg_bin):
    """The trial parameters of a shipped robot: its resolved configuration's values of every
    dimension (clamped into the space, which holds every shipped value but the sag of the
    walk variant's ends)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "s")
        qg.sweep(qg_bin, out, thetas=[1.0], duration_s=0.01, jobs=1,
                 robot=os.path.join(qg.ROOT, "assets", robot_file))
        robot = qg.read_table(os.path.join(out, "sweep.csv")).settings["robot"]
    names = {**{n: k for n, (k, *_) in FLOATS.items()}, **{n: k for n, (k, *_) in INTS.items()},
             **{n: k for n, (k, _) in CHOICES.items()}}
    return {name: clamp(name, lookup(robot, key)) for name, key in names.items()}


def shipped_bodies(qg_bin):
    """The bodies that carry gaits, in the order they are queued: the shipped robots (at the
    study's numerics, not their own: the one-iteration body's physics at 4 iterations is item
    4's question); the default with the sag/lift points that walk (stance sag 3-5 mm, knee lift
    5-11 deg); and the default along the sag axis at 8 deg of lift, from trot (0 mm) to walk."""
    base = resolved("robot.toml", qg_bin)
    bodies = [base] + [resolved(f, qg_bin) for f in SHIPPED[1:]]
    for sag in (3.0, 4.0, 5.0):
        for lift in (5.0, 8.0, 11.0):
            bodies.append(dict(base, stance_sag_mm=sag, swing_knee_lift_deg=lift))
    for sag in (0.5, 1.0, 1.5, 2.0, 2.5):
        bodies.append(dict(base, stance_sag_mm=sag, swing_knee_lift_deg=8.0))
    return bodies


if __name__ == "__main__":
    import json
    import sys
    qg_bin = qg.binary(sys.argv[1] if len(sys.argv) > 1 else None)
    for b in shipped_bodies(qg_bin):
        print(json.dumps(b))
