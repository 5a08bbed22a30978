//! The MJCF export's `<custom>` block ([`super::mjcf`]): everything `tools/mujoco_check.py`
//! reads to run the paper's rule as `controller::paper` does — each leg's target-point table,
//! start command and toe, dt, T1, σ', θ', the servo loop, the sensor reading, timing, joint
//! stepping — and rapier's numbers to check the model against.

use std::fmt::Write as _;

use super::mjcf::{ContactSolref, ExportError, list};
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
    let mut num = |name: &str, values: Vec<f64>| {
        let _ = writeln!(
            c,
            "    <numeric name=\"qg_{name}\" size=\"{}\" data=\"{}\"/>",
            values.len(),
            list(values)
        );
    };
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
         <text name=\"qg_sensed_force\" data=\"{sensed}\"/>\n  </custom>"
    );
    Ok(c)
}
