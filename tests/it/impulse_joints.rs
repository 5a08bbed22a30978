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

/// How far a held joint may drift from its start target, radians: 0.03 (1.7°). The multibody
/// holds 0.010 (`standing.rs` asks 0.02 of it); the impulse solve at 4 iterations and 2 sweeps
/// gives 0.026, 0.015 refined (docs/data/impulse-joints.md); the collapse was 1.3.
const JOINT_DRIFT_TOLERANCE_RAD: f64 = 0.03;

/// How far a joint may have come apart (its anchors on the two bodies): 1 mm. Measured 0.79 mm
/// at 4 iterations and 2 sweeps, 17 mm with 1 sweep.
const JOINT_GAP_TOLERANCE_M: f64 = 1.0e-3;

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
    let gap_m = worst_joint_gap_m(&sim);
    assert!(
        gap_m <= JOINT_GAP_TOLERANCE_M,
        "a joint came {:.2} mm apart",
        gap_m * 1e3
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
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("run.csv");
    let out = out.to_string_lossy();
    let o = quadgait(&["run", "--set", "physics.joints=maximal", "--out", &out]);
    assert_clean_failure(&o, 2, "physics.joints");
    let o = quadgait(&[
        "run",
        "--set",
        "physics.joint_natural_frequency_hz=0",
        "--out",
        &out,
    ]);
    assert_clean_failure(&o, 2, "physics.joint_natural_frequency_hz");
}

#[test]
fn the_export_of_an_impulse_robot_says_it_writes_the_tree() {
    // MJCF and URDF hold a tree of links and hinges: the export still works and says, in its
    // output and in both files, that the joint constraints are not expressed.
    let dir = tempfile::tempdir().expect("temp dir");
    let mjcf = dir.path().join("robot.xml");
    let urdf = dir.path().join("robot.urdf");
    let o = quadgait(&[
        "export",
        "--mjcf",
        &mjcf.to_string_lossy(),
        "--urdf",
        &urdf.to_string_lossy(),
        "--set",
        "physics.joints=impulse",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(crate::common::stdout(&o).contains("physics.joints = impulse"));
    for file in [&mjcf, &urdf] {
        let text = std::fs::read_to_string(file).expect("export");
        assert!(text.contains("not expressible here"), "{}", file.display());
        assert_eq!(text.matches("<joint ").count(), 8, "{}", file.display());
    }
}

/// How far the impulse joints have come apart: the largest distance between a joint's anchor
/// on its parent and on its child, metres (0 for a multibody, whose joints cannot open).
fn worst_joint_gap_m(sim: &Simulation) -> f64 {
    let w = sim.world();
    w.impulse_joints
        .iter()
        .map(|(_, j)| {
            let a1 = w.bodies[j.body1()]
                .position()
                .transform_point(j.data.local_frame1.translation);
            let a2 = w.bodies[j.body2()]
                .position()
                .transform_point(j.data.local_frame2.translation);
            f64::from(a1.distance(a2))
        })
        .fold(0.0, f64::max)
}

/// The standing table of docs/data/impulse-joints.md: body height, toe load and joint drift of
/// the default robot standing 3 s (mean of the 4th second) with impulse joints, per solve and
/// joint softness. `cargo test --test it impulse_joints::standing_table -- --ignored
/// --nocapture`.
#[test]
#[ignore = "prints the report's standing table"]
fn standing_table() {
    let (height_mb_m, load_mb_n, drift_mb_rad, _) = stand(&robot_with(&[]));
    println!(
        "| multibody, 4 iterations | {:.1} | {load_mb_n:.2} | {:.4} | 0 |",
        height_mb_m * 1e3,
        drift_mb_rad
    );
    let rows: [(&str, &[&str]); 10] = [
        (
            "4 iterations, 1 sweep",
            &["physics.internal_pgs_iterations=1"],
        ),
        ("4 iterations, 2 sweeps", &[]),
        (
            "4 iterations, 4 sweeps",
            &["physics.internal_pgs_iterations=4"],
        ),
        ("8 iterations, 2 sweeps", &["physics.solver_iterations=8"]),
        ("4 iterations, 2 sweeps, half step", &["physics.substeps=2"]),
        (
            "4 iterations, 2 sweeps, no rotor inertia",
            &["servo.armature_kgm2=0"],
        ),
        (
            "16 iterations, 1 sweep, no rotor inertia",
            &[
                "servo.armature_kgm2=0",
                "physics.solver_iterations=16",
                "physics.internal_pgs_iterations=1",
            ],
        ),
        (
            "4 iterations, 2 sweeps, joints 1 kHz",
            &["physics.joint_natural_frequency_hz=1000"],
        ),
        (
            "4 iterations, 2 sweeps, joints 100 Hz",
            &["physics.joint_natural_frequency_hz=100"],
        ),
        (
            "4 iterations, 2 sweeps, joints 100 Hz, zeta 10",
            &[
                "physics.joint_natural_frequency_hz=100",
                "physics.joint_damping_ratio=10",
            ],
        ),
    ];
    for (name, extra) in rows {
        let sets: Vec<&str> = IMPULSE.iter().chain(extra).copied().collect();
        let robot = robot_with(&sets);
        let result = std::panic::catch_unwind(|| stand(&robot));
        match result {
            Ok((height_m, load_n, drift_rad, sim)) => println!(
                "| impulse, {name} | {:.1} | {load_n:.2} | {drift_rad:.4} | {:.3} |",
                height_m * 1e3,
                worst_joint_gap_m(&sim) * 1e3
            ),
            Err(_) => println!("| impulse, {name} | diverged | | | |"),
        }
    }
}
