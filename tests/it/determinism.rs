//! Two identical runs give bit-identical output: the same phases, forces and body path, step
//! for step (docs/conventions.md, "Determinism").

use std::sync::atomic::AtomicBool;

use quadgait::controller::GaitParams;
use quadgait::model::Robot;
use quadgait::run::experiment::run_condition;

fn trace(robot: &Robot) -> Vec<u64> {
    let stop = AtomicBool::new(false);
    let mut bits = Vec::new();
    let params = GaitParams::PAPER_TROT;
    run_condition(robot, params, 20.0, &stop, |s| {
        bits.extend(s.phases.iter().map(|p| p.rad().to_bits()));
        bits.extend(s.normal_forces_n.iter().map(|n| n.to_bits()));
        bits.extend(s.body_position_m.to_array().map(f64::to_bits));
        Ok(())
    })
    .expect("runs");
    bits
}

#[test]
fn two_runs_are_bit_identical() {
    let robot = Robot::load_default().expect("robot");
    let a = trace(&robot);
    let b = trace(&robot);
    assert_eq!(a.len(), 2000 * 11);
    assert!(a == b, "runs differ");
    // And the run is not trivially constant: the body moved and the forces changed.
    assert!(a.windows(11).any(|w| w != &a[..11]));
}
