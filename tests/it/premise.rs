//! The premise diagnostics (issue 20, item 1) and the paper engine's servo (item 2).
//!
//! A swing toe in the air reads 0 N and a dragging one more; the position-loop servo follows
//! its law `q̇ = clamp(P/h·(q* − q), ±max speed)` step by step, at refined numerics too.

use std::f64::consts::PI;

use glam::{DVec2, DVec3};
use quadgait::analysis::premise::PremiseStats;
use quadgait::controller::{GaitParams, GaitRule, Phase};
use quadgait::model::config::PositionLoop;
use quadgait::sim::{LegReadings, Simulation, StepSample};

use crate::common::robot_with;

/// A sample with LF in mid-swing in the air, LH in mid-swing dragging (1.2 N, 0.2 mm up), and
/// RF, RH in stance carrying the rest.
fn sample(t_s: f64) -> StepSample {
    StepSample {
        t_s,
        phases: [0.5 * PI, 0.5 * PI, 1.5 * PI, 1.5 * PI].map(Phase::wrap),
        normal_forces_n: [0.0, 1.2, 4.0, 4.6],
        body_position_m: DVec3::new(0.0, 0.0, 0.12),
        body_up_z: 1.0,
        body_heading_xy: DVec2::X,
        external_force_n: DVec3::ZERO,
        legs: Some(LegReadings {
            toe_clearance_m: [0.012, 0.0002, -0.0003, -0.0002],
            toe_slip_m_s: [0.05, 0.01, 0.004, 0.006],
            hip_height_m: [0.127, 0.121, 0.125, 0.125],
            servo_power_w: 0.5,
            floor_normal_n: [0.0, 1.2, 4.0, 4.6],
        }),
    }
}

#[test]
fn a_lifted_swing_reads_zero_and_a_dragging_one_its_load() {
    let mut stats = PremiseStats::new(0.05);
    for k in 0..10 {
        stats.push(&sample(k as f64 * 0.01));
    }
    let duty = quadgait::analysis::premise::Duty {
        contact: [0.0; 4],
        phase: [0.0; 4],
    };
    let p = stats.summary(duty, 9.81, 0.05);
    assert_eq!(p.swing_force_n[0], 0.0, "{p:?}");
    assert_eq!(p.swing_touching[0], 0.0);
    assert!((p.swing_force_n[1] - 1.2).abs() < 1e-12, "{p:?}");
    assert_eq!(p.swing_touching[1], 1.0);
    // Stance legs have no swing samples: nothing to load.
    assert_eq!(p.swing_force_n[2], 0.0);
    let clear = p.mid_swing_clearance_mm;
    assert!(
        (clear[0].expect("measured") - 12.0).abs() < 1e-9,
        "{clear:?}"
    );
    assert!((clear[1].expect("measured") - 0.2).abs() < 1e-9);
    assert_eq!(clear[2], None, "stance legs have no mid-swing");
    let hips = p.mid_swing_hip_height_mm;
    assert!(
        (hips[1].expect("measured") - 121.0).abs() < 1e-9,
        "{hips:?}"
    );
    assert_eq!(hips[3], None);
    // Three toes touch in every sample.
    assert_eq!(p.support_fraction, [0.0, 1.0, 0.0, 0.0]);
    // Only the touching stance toes slip: RF and RH, mean 5 mm/s.
    assert!((p.stance_slip_m_s.expect("slip") - 0.005).abs() < 1e-12);
    // 0.5 W carrying 9.81 N at 0.05 m/s: 1.02.
    assert!((p.cost_of_transport.expect("cot") - 0.5 / (9.81 * 0.05)).abs() < 1e-12);
    assert!(!p.swing_unloaded(), "LH drags");
    assert_eq!(stats.summary(duty, 9.81, 0.0).cost_of_transport, None);
}

#[test]
fn samples_without_body_readings_leave_those_statistics_unmeasured() {
    let mut stats = PremiseStats::new(0.05);
    let mut s = sample(0.0);
    s.legs = None;
    stats.push(&s);
    let duty = quadgait::analysis::premise::Duty {
        contact: [0.0; 4],
        phase: [0.0; 4],
    };
    let p = stats.summary(duty, 9.81, 0.05);
    assert_eq!(p.mid_swing_clearance_mm, [None; 4]);
    assert_eq!((p.stance_slip_m_s, p.servo_power_w), (None, None));
    assert_eq!(p.cost_of_transport, None);
    assert!(
        (p.swing_force_n[1] - 1.2).abs() < 1e-12,
        "forces need no body state"
    );
}

/// The LF hip's angle after each of `steps` control steps toward a target `step_rad` above its
/// start, the rest of the robot held at its start, in zero gravity (the toes rise off the floor
/// whichever way the hip turns from mid-stance).
fn hip_step_response(sets: &[&str], step_rad: f64, steps: usize) -> (f64, Vec<f64>) {
    let mut sets = sets.to_vec();
    sets.extend(["servo.model=position_loop", "physics.gravity_m_s2=0"]);
    let robot = robot_with(&sets);
    let mut sim = Simulation::new(&robot, GaitParams::PAPER_WALK).expect("sim");
    let mut targets = sim.controller().joint_targets();
    let start = sim.joint_angles()[0].hip_rad;
    targets[0].hip_rad = start + step_rad;
    let mut angles = Vec::new();
    for _ in 0..steps {
        sim.step_toward(targets);
        angles.push(sim.joint_angles()[0].hip_rad - start);
    }
    (start, angles)
}

/// The law, physics step by physics step: the joint moves at the loop's target speed.
fn law(servo: PositionLoop, step_rad: f64, dt_s: f64, substeps: usize, steps: usize) -> Vec<f64> {
    let (mut q, mut out) = (0.0, Vec::new());
    let h = dt_s / substeps as f64;
    for _ in 0..steps {
        for _ in 0..substeps {
            q += servo.target_speed_rad_s(step_rad - q) * h;
        }
        out.push(q);
    }
    out
}

#[test]
fn the_position_loop_servo_follows_its_law_at_shipped_and_refined_numerics() {
    let servo = robot_with(&[]).config.servo.position_loop();
    assert_eq!(servo.rate_per_s(), 20.0, "P = 0.1 over h = 5 ms");
    let step_rad = 0.05;
    let mut responses = Vec::new();
    for (sets, substeps) in [
        (vec![], 1),
        (vec!["physics.solver_iterations=8"], 1),
        (vec!["physics.substeps=2"], 2),
    ] {
        let (_, got) = hip_step_response(&sets, step_rad, 20);
        let want = law(servo, step_rad, 0.01, substeps, 20);
        for (k, (g, w)) in got.iter().zip(&want).enumerate() {
            assert!(
                (g - w).abs() <= 0.02 * step_rad,
                "{sets:?}: step {k}: {g:.5} rad against the law's {w:.5}"
            );
        }
        responses.push(got);
    }
    // Refinement changes the response by less than 3 % of the step at every step.
    for other in &responses[1..] {
        for (a, b) in responses[0].iter().zip(other) {
            assert!((a - b).abs() <= 0.03 * step_rad, "{a} vs {b}");
        }
    }
    // A lag, not a jump: after one 10 ms step the joint has covered a fifth of the way.
    assert!((responses[0][0] - 0.2 * step_rad).abs() < 0.02 * step_rad);
}

#[test]
fn the_position_loop_is_clamped_to_the_servos_maximum_speed() {
    let servo = robot_with(&[]).config.servo.position_loop();
    assert_eq!(servo.target_speed_rad_s(0.01), 0.2);
    assert_eq!(servo.target_speed_rad_s(1.0), 6.2);
    assert_eq!(servo.target_speed_rad_s(-1.0), -6.2);
}

#[test]
fn the_default_robots_hind_swings_drag_while_its_front_swings_lift() {
    use std::sync::atomic::AtomicBool;

    use quadgait::model::{Leg, Robot};
    use quadgait::run::experiment::run_condition;
    use quadgait::run::sweep::{SweepRow, header};

    let robot = Robot::load_default().expect("robot");
    let params = GaitParams {
        theta_deg: 1.4,
        ..GaitParams::PAPER_WALK
    };
    let stop = AtomicBool::new(false);
    let r = run_condition(&robot, params, 60.0, &stop, |_| Ok(())).expect("runs");
    let p = r.premise();
    for hind in [Leg::LH, Leg::RH] {
        assert!(p.swing_touching[hind.index()] > 0.6, "{hind:?}: {p:?}");
    }
    for front in [Leg::LF, Leg::RF] {
        let clear = p.mid_swing_clearance_mm[front.index()].expect("measured");
        assert!(clear > 2.0, "{front:?} lifts: {clear} mm");
    }
    assert!(!p.swing_unloaded());
    assert!(p.servo_power_w.expect("measured") > 0.0);
    assert!(p.cost_of_transport.expect("it moves forward") > 0.0);
    // The sweep row carries the same figures, and reads back from its cells.
    let row = SweepRow::from_result(1.4, Vec::new(), params.omega0_deg_s(), &r);
    let head = header(&[]);
    let back = SweepRow::from_record(&head, &row.to_record()).expect("reads back");
    let read = back.premise.expect("premise columns");
    for i in 0..4 {
        assert!((read.swing_force_n[i] - p.swing_force_n[i]).abs() < 1e-4);
        assert!((read.duty.contact[i] - p.duty.contact[i]).abs() < 1e-4);
    }
    assert_eq!(read.swing_unloaded(), p.swing_unloaded());
}

/// Standing at the start pose, pushed forward by `push_n` for 1 s after settling: the mean of
/// each toe's whole contact force over the last 0.5 s, and the sensed forces.
fn pushed_stance(sets: &[&str], push_n: f64) -> ([DVec3; 4], [f64; 4]) {
    use quadgait::sim::Push;

    let robot = robot_with(sets);
    let mut sim = Simulation::new(&robot, GaitParams::PAPER_WALK).expect("sim");
    let targets = sim.controller().joint_targets();
    for _ in 0..100 {
        sim.step_toward(targets);
    }
    sim.start_push(&Push {
        at_s: sim.time_s(),
        force_n: DVec3::new(push_n, 0.0, 0.0),
        duration_s: 1.0,
    });
    let (mut force, mut sensed) = ([DVec3::ZERO; 4], [0.0; 4]);
    for k in 0..100 {
        sim.step_toward(targets);
        if k >= 50 {
            let f = sim.toe_contact_forces_n();
            let n = sim.sense_normal_forces_n();
            for i in 0..4 {
                force[i] += f[i] / 50.0;
                sensed[i] += n[i] / 50.0;
            }
        }
    }
    (force, sensed)
}

#[test]
fn the_toes_whole_contact_force_holds_the_robot_against_a_push() {
    let weight_n = 0.997 * 9.81;
    let (force, sensed) = pushed_stance(&[], 1.5);
    let total: DVec3 = force.iter().sum();
    // Static: the floor carries the weight and its friction cancels the push.
    assert!((total.z - weight_n).abs() < 0.03 * weight_n, "{total:?}");
    assert!(
        (total.x + 1.5).abs() < 0.1 * 1.5,
        "friction opposes the push: {total:?}"
    );
    assert!(total.y.abs() < 0.1, "{total:?}");
    for i in 0..4 {
        assert!(
            (force[i].z - sensed[i]).abs() < 0.02 * weight_n,
            "{i}: {force:?} {sensed:?}"
        );
    }
}

#[test]
fn the_sensor_axis_reading_projects_the_contact_force_on_the_shank() {
    use quadgait::model::Leg;

    let (floor, _) = pushed_stance(&[], 1.5);
    let (_, axis) = pushed_stance(&["controller.sensed_force=sensor_axis"], 1.5);
    for leg in Leg::ALL {
        let i = leg.index();
        // Within a tenth of the normal force of it, and not the normal force itself: the
        // friction of the push adds on the legs whose shank leans one way and subtracts on the
        // others (front knees point back, hind knees forward: their shanks lean opposite ways).
        assert!(
            (axis[i] - floor[i].z).abs() < 0.15 * floor[i].z,
            "{leg:?}: {axis:?} {floor:?}"
        );
    }
    let front = axis[Leg::LF.index()] - floor[Leg::LF.index()].z;
    let hind = axis[Leg::LH.index()] - floor[Leg::LH.index()].z;
    assert!(
        front * hind < 0.0,
        "front {front}, hind {hind}: opposite signs"
    );
}

/// The premise is the toe on the floor, not the sensor's reading: a dragging toe whose sensor
/// reads nothing (the shank-axis reading of `sensor_axis` cancelled by friction) is loaded.
#[test]
fn the_swing_load_is_the_floor_s_normal_force_not_the_sensed_one() {
    let mut stats = PremiseStats::new(0.05);
    for k in 0..10 {
        let mut s = sample(k as f64 * 0.01);
        s.normal_forces_n[1] = 0.0;
        stats.push(&s);
    }
    let duty = quadgait::analysis::premise::Duty {
        contact: [0.0; 4],
        phase: [0.0; 4],
    };
    let p = stats.summary(duty, 9.8, 0.0);
    assert!(
        (p.swing_force_n[1] - 1.2).abs() < 1e-9,
        "{:?}",
        p.swing_force_n
    );
    assert!(!p.swing_unloaded());
    // Without body state (a run CSV read back) the sensed force is all there is.
    let mut stats = PremiseStats::new(0.05);
    let mut s = sample(0.0);
    s.normal_forces_n[1] = 0.0;
    s.legs = None;
    stats.push(&s);
    let p = stats.summary(duty, 9.8, 0.0);
    assert_eq!(p.swing_force_n[1], 0.0);
}
