//! Inverse kinematics undoes forward kinematics over the leg's workspace, and every target point
//! of the toe trajectory is reached by its joint angles.

use glam::DVec2;
use quadgait::controller::{JointAngles, LegGeometry, Trajectory};
use quadgait::model::{Leg, Robot};

#[test]
fn ik_fk_round_trip_over_the_workspace() {
    let config = Robot::load_default().expect("robot").config;
    for leg in Leg::ALL {
        let g = LegGeometry::of(&config, leg);
        let mut checked = 0;
        for xi in -8..=8 {
            for zi in 0..=12 {
                let toe = DVec2::new(xi as f64 * 0.01, -0.02 - zi as f64 * 0.01);
                let Some(q) = g.inverse(toe) else {
                    assert!(
                        toe.length() > g.thigh_m + g.shank_m - 1e-9
                            || toe.length() < (g.thigh_m - g.shank_m).abs() + 1e-9,
                        "reachable point {toe} has no solution"
                    );
                    continue;
                };
                let back = g.forward(q);
                assert!(
                    (back - toe).length() < 1e-9,
                    "{leg:?} {toe} -> {q:?} -> {back}"
                );
                // The solution is on the configured knee branch.
                assert!(q.knee_rad * g.knee_sign >= -1e-12, "{leg:?} knee {q:?}");
                checked += 1;
            }
        }
        assert!(checked > 100, "checked {checked} points");
    }
}

#[test]
fn fk_ik_round_trip_from_joint_angles() {
    let config = Robot::load_default().expect("robot").config;
    let g = LegGeometry::of(&config, Leg::LF);
    for (h, k) in [(0.0, 0.3), (-0.5, 1.0), (0.4, 0.8), (-0.2, 2.0)] {
        // On the configured knee branch (the sign of the knee angle says which way it bends).
        let k = k * g.knee_sign;
        let q = JointAngles {
            hip_rad: h,
            knee_rad: k,
        };
        let q2 = g.inverse(g.forward(q)).expect("reachable");
        assert!((q2.hip_rad - h).abs() < 1e-9 && (q2.knee_rad - k).abs() < 1e-9);
    }
}

#[test]
fn trajectory_points_are_reached_and_phases_cover_the_cycle() {
    let config = Robot::load_default().expect("robot").config;
    let sag_mm = config.trajectory.stance_sag_mm;
    let h_mm = config.trajectory.stance_height_mm - config.leg.toe_radius_mm;
    for leg in Leg::ALL {
        let t = Trajectory::of(&config, leg).expect("trajectory");
        let g = LegGeometry::of(&config, leg);
        assert!((t.points[0].phase_rad).abs() < 1e-12);
        assert!(t.points.windows(2).all(|w| w[1].phase_rad > w[0].phase_rad));
        let mid = t.points[t.mid_stance];
        assert!((mid.phase_rad - 1.5 * std::f64::consts::PI).abs() < 1e-12);
        for p in &t.points {
            assert!((g.forward(p.joints) - p.toe_m).length() < 1e-9);
            if p.phase_rad >= std::f64::consts::PI {
                // Stance points lie on the floor line, lowered by the sag (sag·sin πu, u the
                // fraction of stance done).
                let u = (p.phase_rad - std::f64::consts::PI) / std::f64::consts::PI;
                let sag_here_mm = sag_mm * (std::f64::consts::PI * u).sin();
                assert!((p.toe_m.y * 1e3 + h_mm + sag_here_mm).abs() < 1e-6, "{p:?}");
            } else if p.phase_rad > 0.0 {
                // Swing points are above it: the toe clears the floor.
                assert!(
                    p.toe_m.y * 1e3 > -h_mm,
                    "{leg:?} swing point {p:?} under the floor"
                );
            }
        }
    }
}

#[test]
fn the_lift_first_swing_rises_straight_up_moves_at_height_and_comes_straight_down() {
    let mut config = Robot::load_default().expect("robot").config;
    config.trajectory.swing_shape = quadgait::model::config::SwingShape::LiftFirst;
    config.trajectory.swing_clearance_mm = 10.0;
    let ground_mm = -(config.trajectory.stance_height_mm - config.leg.toe_radius_mm);
    for leg in Leg::ALL {
        let t = Trajectory::of(&config, leg).expect("trajectory");
        let (lift_off, touchdown) = (t.points[0].toe_m, t.points[4].toe_m);
        let inner: Vec<DVec2> = t.points[1..4].iter().map(|p| p.toe_m * 1e3).collect();
        for p in &inner {
            assert!(
                (p.y - (ground_mm + 10.0)).abs() < 1e-6,
                "{leg:?}: {inner:?}"
            );
        }
        assert!(
            (inner[0].x - lift_off.x * 1e3).abs() < 1e-6,
            "up at the rear: {inner:?}"
        );
        assert!(
            (inner[2].x - touchdown.x * 1e3).abs() < 1e-6,
            "down at the front: {inner:?}"
        );
        assert!((inner[1].x - 0.5 * (lift_off.x + touchdown.x) * 1e3).abs() < 1e-6);
    }
}

#[test]
fn the_duty_bound_is_the_stance_over_swing_time_of_an_unloaded_swing() {
    use quadgait::controller::GaitParams;

    let config = Robot::load_default().expect("robot").config;
    let t = Trajectory::of(&config, Leg::LF).expect("trajectory");
    let (swing, stance) = t.joint_travel_rad();
    let p = GaitParams::PAPER_WALK;
    // 2.5 N at sigma' 8 ms/N over T1 20 ms: each stance actuation takes 2x as long.
    let x = 2.0 * stance / swing;
    assert!((t.unloaded_swing_phase_duty(p, 2.5) - x / (1.0 + x)).abs() < 1e-12);
    // No load: the travel ratio alone; theta' does not enter.
    let r = stance / swing;
    assert!((t.unloaded_swing_phase_duty(p, 0.0) - r / (1.0 + r)).abs() < 1e-12);
    let faster = GaitParams {
        theta_deg: 1.7,
        ..p
    };
    assert_eq!(
        t.unloaded_swing_phase_duty(faster, 2.5),
        t.unloaded_swing_phase_duty(p, 2.5)
    );
}
