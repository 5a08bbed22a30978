//! Standing still with the joints held at the start pose, the four toes carry the robot's weight:
//! the sensed normal forces sum to m·g within 3 %, and the servos hold their angles.

use quadgait::controller::{GaitParams, GaitRule};
use quadgait::model::Robot;
use quadgait::sim::Simulation;

#[test]
fn standing_toe_forces_sum_to_weight() {
    let robot = Robot::load_default().expect("robot");
    let mut sim = Simulation::new(&robot, GaitParams::PAPER_WALK).expect("sim");
    let start = sim.controller().joint_targets();
    let weight_n = sim.robot_mass_kg() * robot.config.physics.gravity_m_s2;
    // Servos keep their start targets; the rule never runs. Settle for 1 s, then average 1 s.
    for _ in 0..100 {
        sim.step_physics_only();
    }
    let mut sum = 0.0;
    let n = 100;
    for _ in 0..n {
        sim.step_physics_only();
        sum += sim.sense_normal_forces_n().iter().sum::<f64>();
    }
    let mean = sum / n as f64;
    assert!(
        (mean - weight_n).abs() <= 0.03 * weight_n,
        "toes carry {mean:.3} N, weight is {weight_n:.3} N"
    );
    let forces = sim.sense_normal_forces_n();
    assert!(
        forces.iter().all(|f| *f > 0.1 * weight_n),
        "every toe carries load: {forces:?}"
    );
    for (held, target) in sim.joint_angles().iter().zip(start) {
        assert!(
            (held.hip_rad - target.hip_rad).abs() < 0.02
                && (held.knee_rad - target.knee_rad).abs() < 0.02,
            "joint {held:?} drifted from {target:?}"
        );
    }
    let s = sim.sample();
    assert!(!s.fallen() && s.body_position_m.z > 0.1, "stands: {s:?}");
}

#[test]
fn the_solver_settings_reach_rapier_with_rapiers_defaults_where_unstated() {
    let params = quadgait::controller::GaitParams::PAPER_WALK;
    let shipped =
        quadgait::sim::Simulation::new(&crate::common::robot_with(&[]), params).expect("sim");
    let p = &shipped.world().integration_parameters;
    assert_eq!(
        (p.num_solver_iterations, p.num_internal_pgs_iterations),
        (4, 1)
    );
    let cheap = crate::common::robot_with(&[
        "physics.solver_iterations=1",
        "physics.internal_pgs_iterations=4",
    ]);
    let sim = quadgait::sim::Simulation::new(&cheap, params).expect("sim");
    let p = &sim.world().integration_parameters;
    assert_eq!(
        (p.num_solver_iterations, p.num_internal_pgs_iterations),
        (1, 4)
    );
}
