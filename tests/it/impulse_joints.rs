//! `physics.joints` (issue 28, item 5): the default stays the multibody tree, and the robot built
//! from free bodies and impulse joints (CoppeliaSim's maximal coordinates) stands on its weight at
//! the shipped 4 iterations — the early probe's knees gave way (body at 6 cm, toes carrying 3.9 N
//! of 9.8), which this test would catch. It stands with the stated impulse solve of
//! docs/data/impulse-joints.md: the servos' rotor inertia on the driven links and two Gauss–Seidel
//! sweeps per solver iteration (`physics.internal_pgs_iterations = 2`; with one, the 7 g thigh
//! between the body and the 83 g shank keeps the solve from converging and the robot blows up).

use quadgait::controller::{GaitParams, GaitRule};
use quadgait::model::Robot;
use quadgait::model::build::ServoJoint;
use quadgait::model::config::JointModel;
use quadgait::sim::Simulation;

use crate::common::{assert_clean_failure, quadgait, robot_with};

/// How far the standing body may sit from the multibody robot's height: 2 mm, a sixtieth of the
/// 125 mm stance height (the probe that collapsed was 65 mm low).
const HEIGHT_TOLERANCE_M: f64 = 2.0e-3;

/// How far the toes' summed normal force may be from m·g: 3 %, as `standing.rs` asks of the
/// multibody robot.
const WEIGHT_TOLERANCE: f64 = 0.03;

/// How far a held joint may drift from its start target, radians (as `standing.rs`).
const JOINT_DRIFT_TOLERANCE_RAD: f64 = 0.02;

/// Stands `robot` with the servos at their start targets for 3 s, then averages 1 s: the body
/// height, the toes' summed normal force and the joints' worst drift from their targets.
fn stand(robot: &Robot) -> (f64, f64, f64, Simulation) {
    let mut sim = Simulation::new(robot, GaitParams::PAPER_WALK).expect("sim");
    let start = sim.controller().joint_targets();
    for _ in 0..300 {
        sim.step_physics_only();
    }
    let (mut height_m, mut load_n) = (0.0, 0.0);
    let n = 100;
    for _ in 0..n {
        sim.step_physics_only();
        height_m += sim.sample().body_position_m.z;
        load_n += sim.sense_normal_forces_n().iter().sum::<f64>();
    }
    let drift_rad = sim
        .joint_angles()
        .iter()
        .zip(start)
        .flat_map(|(q, t)| [q.hip_rad - t.hip_rad, q.knee_rad - t.knee_rad])
        .fold(0.0f64, |worst, d| worst.max(d.abs()));
    (height_m / n as f64, load_n / n as f64, drift_rad, sim)
}

/// The impulse robot at the shipped 4 solver iterations with the stated impulse solve.
const IMPULSE: [&str; 2] = [
    "physics.joints=impulse",
    "physics.internal_pgs_iterations=2",
];

#[test]
fn impulse_joints_stand_the_robot_on_its_weight_at_the_multibody_height() {
    let multibody = robot_with(&[]);
    let impulse = robot_with(&IMPULSE);
    assert_eq!(impulse.config.physics.solver_iterations, 4);
    let (height_mb_m, _, _, _) = stand(&multibody);
    let (height_m, load_n, drift_rad, sim) = stand(&impulse);
    assert!(
        sim.world().multibody_joints.iter().next().is_none()
            && sim.world().impulse_joints.len() == 8,
        "the impulse robot is built of impulse joints only"
    );
    let weight_n = sim.robot_mass_kg() * impulse.config.physics.gravity_m_s2;
    assert!(
        (height_m - height_mb_m).abs() <= HEIGHT_TOLERANCE_M,
        "impulse body at {:.1} mm, multibody at {:.1} mm",
        height_m * 1e3,
        height_mb_m * 1e3
    );
    assert!(
        (load_n - weight_n).abs() <= WEIGHT_TOLERANCE * weight_n,
        "toes carry {load_n:.2} N of {weight_n:.2} N"
    );
    assert!(
        drift_rad <= JOINT_DRIFT_TOLERANCE_RAD,
        "a joint drifted {drift_rad:.4} rad from its target"
    );
    assert!(!sim.sample().fallen());
}

#[test]
fn the_default_robot_is_a_multibody() {
    let robot = Robot::load_default().expect("robot");
    assert_eq!(robot.config.physics.joints, JointModel::Multibody);
    let sim = Simulation::new(&robot, GaitParams::PAPER_WALK).expect("sim");
    assert!(sim.world().impulse_joints.is_empty());
    assert!(
        sim.handles()
            .hips
            .iter()
            .chain(&sim.handles().knees)
            .all(|j| matches!(j, ServoJoint::Multibody(_)))
    );
}

#[test]
fn the_impulse_build_starts_where_the_multibody_starts() {
    // The free bodies are placed by `leg_poses`, the multibody's links by its forward
    // kinematics: the same start pose, and the same joint angles read two ways.
    let mb = Simulation::new(&robot_with(&[]), GaitParams::PAPER_WALK).expect("sim");
    let imp = Simulation::new(
        &robot_with(&["physics.joints=impulse"]),
        GaitParams::PAPER_WALK,
    )
    .expect("sim");
    let (hm, hi) = (mb.handles(), imp.handles());
    for (a, b) in hm
        .thighs
        .iter()
        .chain(&hm.shanks)
        .zip(hi.thighs.iter().chain(&hi.shanks))
    {
        let (pa, pb) = (
            mb.world().bodies[*a].position(),
            imp.world().bodies[*b].position(),
        );
        assert!(
            pa.translation.distance(pb.translation) < 1e-5,
            "{pa:?} vs {pb:?}"
        );
        assert!(
            pa.rotation.angle_between(pb.rotation) < 1e-5,
            "{pa:?} vs {pb:?}"
        );
    }
    for (qa, qb) in mb.joint_angles().iter().zip(imp.joint_angles()) {
        assert!((qa.hip_rad - qb.hip_rad).abs() < 1e-5, "{qa:?} vs {qb:?}");
        assert!((qa.knee_rad - qb.knee_rad).abs() < 1e-5, "{qa:?} vs {qb:?}");
    }
}

#[test]
fn a_bad_joints_value_is_one_error_line_and_exit_2() {
    let o = quadgait(&["robot", "--set", "physics.joints=maximal"]);
    assert_clean_failure(&o, 2, "physics.joints");
}

#[test]
#[ignore = "a probe"]
fn zz_probe_impulse() {
    for sets in [vec![], vec!["physics.joints=impulse"]] {
        let robot = robot_with(&sets);
        let mut sim = Simulation::new(&robot, GaitParams::PAPER_WALK).expect("sim");
        let h = sim.handles().clone();
        println!("{sets:?}");
        for b in [h.thighs[0], h.shanks[0]] {
            println!("  pose {:?}", sim.world().bodies[b].position());
        }
        println!("  targets {:?}", sim.controller().joint_targets()[0]);
        for step in 0..30 {
            sim.step_physics_only();
            if step % 5 == 0 {
                let s = sim.sample();
                println!(
                    "  t {:.2} z {:.4} n {:?} q {:?}",
                    sim.time_s(),
                    s.body_position_m.z,
                    sim.sense_normal_forces_n(),
                    sim.joint_angles()[0]
                );
            }
        }
    }
}
