//! The paper's rule in isolation (Eq. 5–6): T' = T1 + N·σ', θ' per actuation, periods 0 at start,
//! and the two readings of "the period has elapsed" on a 10 ms clock.

use crate::common::robot_with;
use quadgait::controller::{GaitParams, GaitRule, PaperController};
use quadgait::model::config::TimingMode;
use quadgait::model::{Leg, Robot};

fn max_joint_delta(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).abs().max((a[1] - b[1]).abs())
}

#[test]
fn period_law_is_eq_5() {
    let p = GaitParams::PAPER_WALK;
    assert!((p.period_s(0.0) - 0.020).abs() < 1e-12);
    assert!((p.period_s(2.5) - 0.040).abs() < 1e-12);
    assert!((p.period_s(5.0) - 0.060).abs() < 1e-12);
    // Negative readings (solver noise) do not shorten the period below T1.
    assert!((p.period_s(-1.0) - 0.020).abs() < 1e-12);
    // ω0 = θ'/T1: 0.99° / 20 ms = 49.5 °/s (Fig. 12's x axis).
    assert!((p.omega0_deg_s() - 49.5).abs() < 1e-9);
}

/// Runs the rule on a 10 ms clock with constant toe forces, returning each leg's actuation times.
fn actuation_times(
    robot: &Robot,
    params: GaitParams,
    forces: [f64; 4],
    steps: u64,
) -> ([Vec<f64>; 4], PaperController) {
    let mut c = PaperController::new(&robot.config, params).expect("controller");
    let mut times: [Vec<f64>; 4] = Default::default();
    let mut last = [0u64; 4];
    for n in 0..steps {
        let t = n as f64 * 0.01;
        c.actuate(t, forces);
        for leg in Leg::ALL {
            let a = c.leg(leg).actuations();
            for _ in last[leg.index()]..a {
                times[leg.index()].push(t);
            }
            last[leg.index()] = a;
        }
    }
    (times, c)
}

#[test]
fn unloaded_leg_steps_theta_every_t1() {
    let robot = robot_with(&[]);
    let params = GaitParams::PAPER_WALK;
    let mut c = PaperController::new(&robot.config, params).expect("controller");
    let mut prev = c.joint_targets().map(|q| q.to_array());
    let theta = params.theta_deg.to_radians();
    let mut moved_at = Vec::new();
    let mut exact = 0;
    for n in 0..200 {
        let t = n as f64 * 0.01;
        c.actuate(t, [0.0; 4]);
        let now = c.joint_targets().map(|q| q.to_array());
        let d = max_joint_delta(now[0], prev[0]);
        if d > 0.0 {
            // Each actuation moves the longer way by θ' (the proportional reading); across a
            // target point the way turns a corner, so the net move there is a little shorter.
            assert!(d <= theta + 1e-9, "moved {d} rad, θ' is {theta}");
            exact += usize::from((d - theta).abs() < 1e-9);
            moved_at.push(n);
        }
        prev = now;
    }
    // Periods start at 0: the first actuation is at t = 0; then every T1 = 20 ms = 2 steps.
    assert_eq!(moved_at[0], 0);
    assert!(
        moved_at.windows(2).all(|w| w[1] - w[0] == 2),
        "{moved_at:?}"
    );
    assert_eq!(moved_at.len(), 100);
    assert!(exact >= 80, "only {exact} of 100 moves were exactly θ'");
}

#[test]
fn loaded_leg_is_slower_by_eq_6() {
    let robot = robot_with(&[]);
    // LF carries 2.5 N → T' = 40 ms; the others 0 N → 20 ms.
    let (times, _) = actuation_times(&robot, GaitParams::PAPER_WALK, [2.5, 0.0, 0.0, 0.0], 1000);
    assert_eq!(times[0].len(), 250, "LF: 10 s / 40 ms");
    assert_eq!(times[1].len(), 500, "LH: 10 s / 20 ms");
}

#[test]
fn carry_over_keeps_the_fraction_and_round_up_does_not() {
    // T' = 20 + 0.625·8 = 25 ms: carry-over fires at 0, 25→30, 50, 75→80, 100 ms … (40 per s);
    // round-up fires every 30 ms (34 per s, counting t = 0).
    let forces = [0.625; 4];
    let carry = robot_with(&["controller.timing=\"carry_over\""]);
    assert_eq!(carry.config.controller.timing, TimingMode::CarryOver);
    let (times, _) = actuation_times(&carry, GaitParams::PAPER_WALK, forces, 100);
    assert_eq!(times[0].len(), 40, "{:?}", times[0]);
    let round = robot_with(&["controller.timing=\"round_up\""]);
    assert_eq!(round.config.controller.timing, TimingMode::RoundUp);
    let (times, _) = actuation_times(&round, GaitParams::PAPER_WALK, forces, 100);
    assert_eq!(times[0].len(), 34, "{:?}", times[0]);
    assert!(
        times[0]
            .windows(2)
            .all(|w| ((w[1] - w[0]) - 0.03).abs() < 1e-9)
    );
}

#[test]
fn legs_start_at_mid_stance_and_cycle_through_every_phase() {
    let robot = robot_with(&[]);
    let c = PaperController::new(&robot.config, GaitParams::PAPER_WALK).expect("controller");
    for p in c.phases() {
        assert!(
            (p.rad() - 1.5 * std::f64::consts::PI).abs() < 1e-12,
            "{p:?}"
        );
    }
    // Unloaded, the leg goes round its cycle: the phase increases monotonically (mod 2π) and
    // wraps once per cycle.
    let (_, c) = actuation_times(&robot, GaitParams::PAPER_WALK, [0.0; 4], 0);
    let mut c = c;
    let mut last = c.phases()[0].rad();
    let mut wraps = 0;
    for n in 0..2000 {
        c.actuate(n as f64 * 0.01, [0.0; 4]);
        let now = c.phases()[0].rad();
        if now < last {
            assert!(last - now > 5.0, "phase went backwards {last} -> {now}");
            wraps += 1;
        }
        last = now;
    }
    assert!(wraps >= 2, "wrapped {wraps} times in 20 s");
}

#[test]
fn literal_reading_moves_each_joint_by_theta() {
    let robot = robot_with(&["trajectory.joint_stepping=\"literal\""]);
    let params = GaitParams::PAPER_WALK;
    let theta = params.theta_deg.to_radians();
    let mut c = PaperController::new(&robot.config, params).expect("controller");
    let before = c.joint_targets()[0];
    c.actuate(0.0, [0.0; 4]);
    let after = c.joint_targets()[0];
    let dh = (after.hip_rad - before.hip_rad).abs();
    let dk = (after.knee_rad - before.knee_rad).abs();
    // Each joint moves θ' toward its own target, or reaches it if it is closer than θ'.
    assert!(dh <= theta + 1e-12 && dk <= theta + 1e-12, "{dh} {dk}");
    assert!((dh - theta).abs() < 1e-12 || (dk - theta).abs() < 1e-12);
}
