//! The robot weighs what the paper says: 1.0 kg (section 3.1, Table 1), within 2 %.

use quadgait::controller::GaitParams;
use quadgait::model::Robot;
use quadgait::sim::Simulation;

#[test]
fn total_mass_is_one_kilogram_within_two_percent() {
    let robot = Robot::load_default().expect("shipped robot loads");
    let from_config = robot.config.total_mass_kg();
    assert!(
        (from_config - 1.0).abs() <= 0.02,
        "config sums to {from_config} kg"
    );
    // What rapier actually simulates, body by body.
    let sim = Simulation::new(&robot, GaitParams::PAPER_WALK).expect("sim builds");
    let simulated = sim.robot_mass_kg();
    assert!(
        (simulated - from_config).abs() < 1e-4,
        "rapier has {simulated} kg, config {from_config} kg"
    );
    assert!((simulated - 1.0).abs() <= 0.02, "rapier has {simulated} kg");
}

#[test]
fn table_1_masses_are_the_defaults() {
    let c = Robot::load_default().expect("robot").config;
    assert_eq!(c.body.mass_kg, 0.525);
    assert_eq!(c.leg.thigh_mass_kg, 0.007);
    assert_eq!(c.leg.shank_mass_kg, 0.083);
    assert_eq!(c.leg.toe_mass_kg, 0.001);
    assert_eq!(c.weight.mass_kg, 0.092);
    // 138 mm from the hip axis to the toe tip with the leg straight (section 2.1).
    let reach_mm = c.leg.thigh_length_mm + c.leg.shank_length_mm + c.leg.toe_radius_mm;
    assert!((reach_mm - 138.0).abs() < 1e-9, "reach {reach_mm} mm");
}
