//! `run --change`: parameters changed during a headless run, as the app's sliders change them.

use std::f64::consts::TAU;
use std::sync::atomic::AtomicBool;

use quadgait::controller::GaitParams;
use quadgait::model::Robot;
use quadgait::run::experiment::{ParamChange, run_condition, run_condition_scheduled};
use quadgait::run::script::Script;
use quadgait::sim::StepSample;

fn samples(robot: &Robot, params: GaitParams, changes: &[ParamChange], s: f64) -> Vec<StepSample> {
    let stop = AtomicBool::new(false);
    let mut out = Vec::new();
    let r = run_condition_scheduled(robot, params, &Script::changes(changes), s, &stop, |x| {
        out.push(*x);
        Ok(())
    })
    .expect("runs");
    assert_eq!(
        r.changes().count(),
        changes.iter().filter(|c| c.at_s < s).count()
    );
    out
}

fn theta(at_s: f64, theta_deg: f64) -> ParamChange {
    ParamChange {
        at_s,
        theta_deg: Some(theta_deg),
        t1_ms: None,
        sigma_ms_per_n: None,
    }
}

fn with_theta(theta_deg: f64) -> GaitParams {
    GaitParams {
        theta_deg,
        ..GaitParams::PAPER_WALK
    }
}

/// LF's phase travel over `samples`, radians (phases advance; each step's wrap is undone).
fn lf_travel_rad(samples: &[StepSample]) -> f64 {
    samples
        .windows(2)
        .map(|w| (w[1].phases[0].rad() - w[0].phases[0].rad()).rem_euclid(TAU))
        .map(|d| if d > TAU - 0.5 { d - TAU } else { d })
        .sum()
}

#[test]
fn a_change_at_zero_is_the_same_as_starting_there() {
    let robot = Robot::load_default().expect("robot");
    let changed = samples(&robot, with_theta(0.4), &[theta(0.0, 1.5)], 5.0);
    let fresh = samples(&robot, with_theta(1.5), &[], 5.0);
    assert_eq!(changed.len(), 500);
    assert!(
        changed == fresh,
        "a change at 0 s differs from starting at 1.5 deg"
    );
}

#[test]
fn a_change_leaves_the_past_alone_and_speeds_the_legs_after_it() {
    let robot = Robot::load_default().expect("robot");
    let plain = samples(&robot, with_theta(0.4), &[], 20.0);
    let changed = samples(&robot, with_theta(0.4), &[theta(10.0, 1.5)], 20.0);
    // Identical up to the step that starts at 10 s, different after it.
    assert!(
        plain[..1000] == changed[..1000],
        "the change reached back in time"
    );
    assert!(plain[1000..] != changed[1000..], "the change did nothing");
    // ω0 goes from 20 to 75 deg/s: LF's phase runs much faster (load slows it, so not 3.75×).
    let slow = lf_travel_rad(&plain[1000..]);
    let fast = lf_travel_rad(&changed[1000..]);
    assert!(slow > 0.0, "LF did not move at 0.4 deg ({slow} rad)");
    assert!(
        fast > 2.0 * slow,
        "LF travelled {fast} rad at 1.5 deg vs {slow} at 0.4"
    );
    // And the run through the plain entry point is the scheduled one with no changes.
    let stop = AtomicBool::new(false);
    let mut again = Vec::new();
    run_condition(&robot, with_theta(0.4), 20.0, &stop, |x| {
        again.push(*x);
        Ok(())
    })
    .expect("runs");
    assert!(again == plain);
}

#[test]
fn changes_apply_in_time_order_and_only_before_the_end() {
    let robot = Robot::load_default().expect("robot");
    let stop = AtomicBool::new(false);
    let late = theta(8.0, 1.0);
    let early = ParamChange {
        at_s: 2.0,
        theta_deg: None,
        t1_ms: Some(25.0),
        sigma_ms_per_n: Some(10.0),
    };
    let r = run_condition_scheduled(
        &robot,
        with_theta(0.4),
        &Script::changes(&[late, early, theta(50.0, 1.7)]),
        10.0,
        &stop,
        |_| Ok(()),
    )
    .expect("runs");
    assert_eq!(r.changes().copied().collect::<Vec<_>>(), vec![early, late]);
    assert_eq!(
        r.params,
        with_theta(0.4),
        "the result keeps the starting parameters"
    );
    let end = r.changes().fold(r.params, |p, c| c.apply(p));
    assert_eq!(
        end,
        GaitParams {
            theta_deg: 1.0,
            t1_ms: 25.0,
            sigma_ms_per_n: 10.0
        }
    );
}

#[test]
fn change_syntax() {
    assert_eq!(
        ParamChange::parse("300:theta_deg=1.5"),
        Ok(theta(300.0, 1.5))
    );
    assert_eq!(
        ParamChange::parse("12.5:t1_ms=25, sigma=10"),
        Ok(ParamChange {
            at_s: 12.5,
            theta_deg: None,
            t1_ms: Some(25.0),
            sigma_ms_per_n: Some(10.0),
        })
    );
    for (bad, says) in [
        ("300", "expected AT_S:KEY=VALUE"),
        ("-1:theta_deg=1", "not a time"),
        ("x:theta_deg=1", "not a time"),
        ("1:theta=1", "unknown key 'theta'"),
        ("1:theta_deg", "expected AT_S:KEY=VALUE"),
        ("1:theta_deg=abc", "not a number"),
        ("1:theta_deg=0", "theta' = 0 deg must be in (0, 30]"),
        ("1:t1_ms=-5", "T1 = -5 ms must be in [0.1, 10000]"),
        ("1:sigma=-1", "sigma' = -1 ms/N must be in [0, 10000]"),
        ("1:sigma=nan", "not a number"),
        ("1:theta_deg=1,theta_deg=2", "given twice"),
    ] {
        let e = ParamChange::parse(bad).expect_err(bad).to_string();
        assert!(e.contains(says), "'{bad}': {e}");
        assert!(!e.contains('\n'), "'{bad}': more than one line: {e}");
    }
    assert_eq!(
        theta(300.0, 1.5).describe(),
        "at 300.0 s: theta' = 1.50 deg"
    );
}
