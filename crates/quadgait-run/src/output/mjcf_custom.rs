//! The MJCF export's `<custom>` block ([`super::mjcf`]): everything `tools/mujoco_check.py`
//! reads to run the paper's rule as `controller::paper` does — each leg's target-point table,
//! start command and toe, dt, T1, σ', θ', the servo loop, the sensor reading, timing, joint
//! stepping — rapier's numbers to check the model against, and what the analysis and the run
//! CSV define (the gait table, the CSV's columns), so the script declares neither.

use super::export_model::{ContactSolref, ExportError, list};
use super::xml::Xml;
use super::{RUN_CSV_HEADER, RUN_CSV_POSE_COLUMNS};
use quadgait_core::analysis::{DEFAULT_TOLERANCE_RAD, Gait};
use quadgait_core::controller::paper::PaperController;
use quadgait_core::controller::{Controller, GaitParams};
use quadgait_core::model::config::{JointStepping, SensedForce, ServoModel, TimingMode};
use quadgait_core::model::{Leg, Robot};
use quadgait_core::sim::Simulation;

/// Writes the `<custom>` block: the rule's numbers, each leg's tables, the rule's choices in
/// words, and the analysis' tables.
pub(super) fn custom(
    x: &mut Xml,
    robot: &Robot,
    params: GaitParams,
    sim: &Simulation,
    solref: ContactSolref,
) -> Result<(), ExportError> {
    let Controller::Paper(rule) = sim.controller() else {
        return Err(ExportError::Unsupported("not the paper's rule".into()));
    };
    x.open("custom", &[]);
    rule_numbers(x, robot, params, sim, solref);
    numeric(
        x,
        "rapier_standing_toe_force_n",
        rapier_standing_toe_forces_n(robot)?.to_vec(),
    );
    leg_tables(x, rule, sim);
    rule_choices(x, robot);
    analysis_tables(x);
    x.close("custom");
    Ok(())
}

/// The standing check's protocol, shared with `tools/mujoco_check.py --selftest`: settle this
/// long at the start pose with the servos holding and the rule not running, then average the
/// toe forces this long.
pub const STANDING_SETTLE_S: f64 = 2.0;
/// See [`STANDING_SETTLE_S`].
pub const STANDING_AVERAGE_S: f64 = 1.0;

/// rapier's toe forces of `robot` standing at its start pose (the sensed normal forces, LF,
/// LH, RF, RH, newtons), by the standing protocol: what MuJoCo's selftest prints beside its own.
pub fn rapier_standing_toe_forces_n(robot: &Robot) -> Result<[f64; 4], ExportError> {
    let mut sim = Simulation::new(robot, GaitParams::PAPER_WALK)?;
    let steps = |s: f64| (s / sim.dt_s()).round() as usize;
    let (settle, n) = (steps(STANDING_SETTLE_S), steps(STANDING_AVERAGE_S));
    (0..settle).for_each(|_| sim.step_physics_only());
    let mut mean = [0.0; 4];
    for _ in 0..n {
        sim.step_physics_only();
        for (m, f) in mean.iter_mut().zip(sim.sense_normal_forces_n()) {
            *m += f / n as f64;
        }
    }
    Ok(mean)
}

/// One `<numeric name="qg_NAME">` of the block.
fn numeric(x: &mut Xml, name: &str, values: Vec<f64>) {
    let name = format!("qg_{name}");
    let data = list(values.iter().copied());
    x.empty(
        "numeric",
        &[("name", &name), ("size", &values.len()), ("data", &data)],
    );
}

/// One `<text name="qg_NAME">` of the block.
fn text(x: &mut Xml, name: &str, data: &str) {
    let name = format!("qg_{name}");
    x.empty("text", &[("name", &name), ("data", &data)]);
}

/// The rule's constants and the numbers to check the model against.
fn rule_numbers(
    x: &mut Xml,
    robot: &Robot,
    params: GaitParams,
    sim: &Simulation,
    solref: ContactSolref,
) {
    let cfg = &robot.config;
    let servo_loop = cfg.servo.position_loop();
    let servo_loop = match cfg.servo.model {
        ServoModel::PositionLoop => vec![servo_loop.rate_per_s(), servo_loop.max_speed_rad_s],
        ServoModel::Spring | ServoModel::Motor => vec![0.0, 0.0],
    };
    for (name, values) in [
        ("dt_s", vec![cfg.physics.dt_ms * 1e-3]),
        ("t1_ms", vec![params.t1_ms]),
        ("sigma_ms_per_n", vec![params.sigma_ms_per_n]),
        ("theta_deg", vec![params.theta_deg]),
        (
            "contact_threshold_n",
            vec![cfg.controller.contact_threshold_n],
        ),
        ("force_filter_ms", vec![cfg.controller.force_filter_ms]),
        (
            "servo_dead_band_rad",
            vec![cfg.servo.dead_band_deg.to_radians()],
        ),
        ("servo_loop", servo_loop),
        (
            "start_phase_lag_cycles",
            cfg.controller.start_phase_lag_cycles.to_vec(),
        ),
        ("total_mass_kg", vec![sim.robot_mass_kg()]),
        (
            "solref_rapier",
            vec![solref.natural_frequency_hz, solref.damping_ratio],
        ),
    ] {
        numeric(x, name, values);
    }
}

/// Each leg's target-point table (phase, hip, knee), its start (target index and command) and
/// its toe's start position.
fn leg_tables(x: &mut Xml, rule: &PaperController, sim: &Simulation) {
    let world = sim.world();
    for leg in Leg::ALL {
        let r = rule.leg(leg);
        let points = r
            .trajectory()
            .points
            .iter()
            .flat_map(|p| [p.phase_rad, p.joints.hip_rad, p.joints.knee_rad])
            .collect();
        numeric(x, &format!("traj_{}", leg.name()), points);
        let q = r.command();
        let start = vec![r.target_index() as f64, q.hip_rad, q.knee_rad];
        numeric(x, &format!("start_{}", leg.name()), start);
        // From the link's pose (collider poses are only synced by a physics step).
        let toe = &world.colliders[sim.handles().toes[leg.index()]];
        let parent = toe.parent().map(|b| *world.bodies[b].position());
        let at =
            parent.unwrap_or_default() * toe.position_wrt_parent().copied().unwrap_or_default();
        let toe_m = at.translation.to_array().map(f64::from).to_vec();
        numeric(x, &format!("start_toe_m_{}", leg.name()), toe_m);
    }
}

/// The rule's choices in words: joint stepping, timing, the sensed force.
fn rule_choices(x: &mut Xml, robot: &Robot) {
    let cfg = &robot.config;
    let stepping = match cfg.trajectory.joint_stepping {
        JointStepping::Proportional => "proportional",
        JointStepping::Literal => "literal",
    };
    let timing = match cfg.controller.timing {
        TimingMode::CarryOver => "carry_over",
        TimingMode::RoundUp => "round_up",
    };
    let sensed = match cfg.controller.sensed_force {
        SensedForce::FloorNormal => "floor_normal",
        SensedForce::SensorAxis => "sensor_axis",
    };
    text(x, "joint_stepping", stepping);
    text(x, "timing", timing);
    text(x, "sensed_force", sensed);
}

/// What the analysis and the run CSV define, for the script to read rather than re-declare:
/// the gaits in report order (`qg_gaits`, comma-separated [`Gait::name`]s), their ideal lags of
/// LH, RF, RH behind LF in cycles, three per gait in that order (`qg_gait_lag_cycles`,
/// [`Gait::ideal_lag_cycles`]), how far a phase difference may be from them
/// (`qg_gait_tolerance_rad`, [`DEFAULT_TOLERANCE_RAD`]), the run CSV's columns
/// (`qg_run_csv_header`, [`RUN_CSV_HEADER`]) and the body-pose columns a run CSV may add after
/// them (`qg_run_csv_pose_columns`, [`RUN_CSV_POSE_COLUMNS`]).
fn analysis_tables(x: &mut Xml) {
    let names: Vec<&str> = Gait::ALL.iter().map(|g| g.name()).collect();
    let lags = Gait::ALL
        .iter()
        .flat_map(|g| g.ideal_lag_cycles())
        .collect();
    numeric(x, "gait_lag_cycles", lags);
    numeric(x, "gait_tolerance_rad", vec![DEFAULT_TOLERANCE_RAD]);
    text(x, "gaits", &names.join(","));
    text(x, "run_csv_header", &RUN_CSV_HEADER.join(","));
    text(x, "run_csv_pose_columns", &RUN_CSV_POSE_COLUMNS.join(","));
}
