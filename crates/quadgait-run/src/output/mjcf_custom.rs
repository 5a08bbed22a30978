//! The MJCF export's `<custom>` block ([`super::mjcf`]): everything `tools/mujoco_check.py`
//! reads to run the paper's rule as `controller::paper` does — each leg's target-point table,
//! start command and toe, dt, T1, σ', θ', the servo loop, the sensor reading, timing, joint
//! stepping — rapier's numbers to check the model against, and what the analysis and the run
//! CSV define (the gait table, the CSV's columns), so the script declares neither.

use std::fmt::Write as _;

use super::mjcf::{ContactSolref, ExportError, list};
use super::{RUN_CSV_HEADER, RUN_CSV_POSE_COLUMNS};
use quadgait_core::analysis::{DEFAULT_TOLERANCE_RAD, Gait};
use quadgait_core::controller::{Controller, GaitParams};
use quadgait_core::model::config::{JointStepping, SensedForce, ServoModel, TimingMode};
use quadgait_core::model::{Leg, Robot};
use quadgait_core::sim::Simulation;

/// The `<custom>` block: everything `tools/mujoco_check.py` needs to run the paper's rule as
/// `controller::paper` does, and rapier's numbers to check the model against.
pub(super) fn custom(
    robot: &Robot,
    params: GaitParams,
    sim: &Simulation,
    solref: ContactSolref,
) -> Result<String, ExportError> {
    let cfg = &robot.config;
    let Controller::Paper(rule) = sim.controller() else {
        return Err(ExportError::Unsupported("not the paper's rule".into()));
    };
    let mut c = String::from("  <custom>\n");
    let mut num = |name: &str, values: Vec<f64>| numeric(&mut c, name, values);
    num("dt_s", vec![cfg.physics.dt_ms * 1e-3]);
    num("t1_ms", vec![params.t1_ms]);
    num("sigma_ms_per_n", vec![params.sigma_ms_per_n]);
    num("theta_deg", vec![params.theta_deg]);
    num(
        "contact_threshold_n",
        vec![cfg.controller.contact_threshold_n],
    );
    num("force_filter_ms", vec![cfg.controller.force_filter_ms]);
    num(
        "servo_dead_band_rad",
        vec![cfg.servo.dead_band_deg.to_radians()],
    );
    let servo_loop = cfg.servo.position_loop();
    num(
        "servo_loop",
        match cfg.servo.model {
            ServoModel::PositionLoop => vec![servo_loop.rate_per_s(), servo_loop.max_speed_rad_s],
            ServoModel::Spring | ServoModel::Motor => vec![0.0, 0.0],
        },
    );
    num(
        "start_phase_lag_cycles",
        cfg.controller.start_phase_lag_cycles.to_vec(),
    );
    num("total_mass_kg", vec![sim.robot_mass_kg()]);
    num(
        "solref_rapier",
        vec![solref.natural_frequency_hz, solref.damping_ratio],
    );
    let world = sim.world();
    for leg in Leg::ALL {
        let r = rule.leg(leg);
        let t = r.trajectory();
        num(
            &format!("traj_{}", leg.name()),
            t.points
                .iter()
                .flat_map(|p| [p.phase_rad, p.joints.hip_rad, p.joints.knee_rad])
                .collect(),
        );
        let q = r.command();
        num(
            &format!("start_{}", leg.name()),
            vec![r.target_index() as f64, q.hip_rad, q.knee_rad],
        );
        // From the link's pose (collider poses are only synced by a physics step).
        let toe = &world.colliders[sim.handles().toes[leg.index()]];
        let parent = toe.parent().map(|b| *world.bodies[b].position());
        let at =
            parent.unwrap_or_default() * toe.position_wrt_parent().copied().unwrap_or_default();
        num(
            &format!("start_toe_m_{}", leg.name()),
            at.translation.to_array().map(f64::from).to_vec(),
        );
    }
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
    let _ = writeln!(
        c,
        "    <text name=\"qg_joint_stepping\" data=\"{stepping}\"/>\n    \
         <text name=\"qg_timing\" data=\"{timing}\"/>\n    \
         <text name=\"qg_sensed_force\" data=\"{sensed}\"/>"
    );
    analysis_tables(&mut c);
    c.push_str("  </custom>\n");
    Ok(c)
}

/// One `<numeric name="qg_NAME">` of the block.
fn numeric(c: &mut String, name: &str, values: Vec<f64>) {
    let _ = writeln!(
        c,
        "    <numeric name=\"qg_{name}\" size=\"{}\" data=\"{}\"/>",
        values.len(),
        list(values)
    );
}

/// What the analysis and the run CSV define, for the script to read rather than re-declare:
/// the gaits in report order (`qg_gaits`, comma-separated [`Gait::name`]s), their ideal lags of
/// LH, RF, RH behind LF in cycles, three per gait in that order (`qg_gait_lag_cycles`,
/// [`Gait::ideal_lag_cycles`]), how far a phase difference may be from them
/// (`qg_gait_tolerance_rad`, [`DEFAULT_TOLERANCE_RAD`]), the run CSV's columns
/// (`qg_run_csv_header`, [`RUN_CSV_HEADER`]) and the body-pose columns a run CSV may add after
/// them (`qg_run_csv_pose_columns`, [`RUN_CSV_POSE_COLUMNS`]).
fn analysis_tables(c: &mut String) {
    let names: Vec<&str> = Gait::ALL.iter().map(|g| g.name()).collect();
    let lags = Gait::ALL
        .iter()
        .flat_map(|g| g.ideal_lag_cycles())
        .collect();
    numeric(c, "gait_lag_cycles", lags);
    numeric(c, "gait_tolerance_rad", vec![DEFAULT_TOLERANCE_RAD]);
    for (name, data) in [
        ("gaits", names.join(",")),
        ("run_csv_header", RUN_CSV_HEADER.join(",")),
        ("run_csv_pose_columns", RUN_CSV_POSE_COLUMNS.join(",")),
    ] {
        let _ = writeln!(c, "    <text name=\"qg_{name}\" data=\"{data}\"/>");
    }
}
