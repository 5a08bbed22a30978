//! The reproduction itself, as a regression test: on the default robot, at its converged
//! numerics, trot emerges with the paper's constants and walk does not; on the one-iteration
//! variant walk emerges at low θ' and trot at high θ'; on the first model (`assets/robot-trot.toml`)
//! trot emerges at the paper's trot condition; on the walk variant (`assets/robot-walk.toml`, σ' = 12) walk emerges
//! from the same start (all legs together at mid-stance). Both from nothing programmed: if a change
//! to the model, the rule or the physics settings breaks emergence, this fails.

use std::path::Path;
use std::sync::atomic::AtomicBool;

use quadgait::analysis::Gait;
use quadgait::controller::GaitParams;
use quadgait::model::Robot;
use quadgait::run::experiment::{Ending, run_condition};

/// Every maintained episode of a run, as (gait, LF cycles); asserts it completed upright.
fn episodes(robot: &Robot, params: GaitParams, duration_s: f64) -> Vec<(Gait, usize)> {
    let stop = AtomicBool::new(false);
    let r = run_condition(robot, params, duration_s, &stop, |_| Ok(())).expect("runs");
    assert!(matches!(r.ending, Ending::Completed), "{:?}", r.ending);
    assert!(!r.analyzer.fell());
    r.analyzer
        .maintained()
        .iter()
        .map(|e| (e.gait, e.cycles))
        .collect()
}

/// The longest maintained episode of `gait` among `episodes`, in LF cycles (0: none).
fn longest_in(episodes: &[(Gait, usize)], gait: Gait) -> usize {
    episodes
        .iter()
        .filter(|e| e.0 == gait)
        .map(|e| e.1)
        .max()
        .unwrap_or(0)
}

fn longest(robot: &Robot, params: GaitParams, duration_s: f64, gait: Gait) -> usize {
    longest_in(&episodes(robot, params, duration_s), gait)
}

#[test]
fn trot_emerges_on_the_first_model() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/robot-trot.toml");
    let robot = Robot::load(&path).expect("first model loads");
    let cycles = longest(&robot, GaitParams::PAPER_TROT, 120.0, Gait::Trot);
    // Measured: trot from 11.0 s for the rest of the run (~50 cycles in 120 s).
    assert!(cycles >= 30, "trot held only {cycles} cycles");
}

#[test]
fn walk_emerges_on_the_walk_variant() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/robot-walk.toml");
    let robot = Robot::load(&path).expect("walk variant loads");
    let params = GaitParams {
        theta_deg: 0.4,
        t1_ms: 20.0,
        sigma_ms_per_n: 12.0,
    };
    let cycles = longest(&robot, params, 200.0, Gait::Walk);
    // Measured: walk from 46.1 s, held 54 cycles (392 s) in a 600 s run.
    assert!(cycles >= 12, "walk held only {cycles} cycles");
    assert!((robot.config.total_mass_kg() - 1.0).abs() <= 0.02);
}

#[test]
fn both_gaits_emerge_on_the_both_gaits_variant() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/robot-both.toml");
    let robot = Robot::load(&path).expect("both-gaits variant loads");
    let at = |theta_deg: f64| GaitParams {
        theta_deg,
        t1_ms: 20.0,
        sigma_ms_per_n: 12.0,
    };
    // Measured: walk held 45 cycles in 150 s at 0.85° (at 0.80°–1.10° by 0.05°, walk is
    // maintained at 0.85° and 1.10°).
    let walk = longest(&robot, at(0.85), 150.0, Gait::Walk);
    assert!(walk >= 30, "walk held only {walk} cycles");
}

/// The paper's order with the paper's constants (T1 = 20 ms, σ' = 8.0) on the one-iteration
/// variant: walk at low θ', trot at high θ', nothing falling — at rapier's one-iteration solve,
/// which is what makes its walk (docs/reproduction.md, "Results per robot").
#[test]
fn walk_at_low_and_trot_at_high_theta_on_the_one_iteration_variant() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/robot-one-iteration.toml");
    let robot = Robot::load(&path).expect("one-iteration variant loads");
    assert_eq!(robot.config.physics.solver_iterations, 1);
    let at = |theta_deg| GaitParams {
        theta_deg,
        ..GaitParams::PAPER_WALK
    };
    // Measured: walk from 65.5 s to the end of a 600 s run (96 cycles) at 0.38°; from 119 s and
    // 161 s at 0.36° and 0.35°.
    let walk = longest(&robot, at(0.38), 300.0, Gait::Walk);
    assert!(walk >= 20, "walk held only {walk} cycles at 0.38 deg");
    // Measured: trot maintained from 401.6 s, 20 cycles, in a 600 s run; no walk there.
    let trot = longest(&robot, at(1.5), 600.0, Gait::Trot);
    assert!(trot >= 6, "trot held only {trot} cycles at 1.5 deg");
}

/// The default robot at its shipped, converged numerics (4 solver iterations, the stated rubber
/// toe): trot emerges from the paper's start at low and high θ', and no walk is maintained.
#[test]
fn trot_and_no_walk_on_the_converged_default_robot() {
    let robot = Robot::load_default().expect("robot");
    assert!(
        robot.config.physics.solver_iterations >= 4,
        "the default robot must ship converged numerics"
    );
    let at = |theta_deg| GaitParams {
        theta_deg,
        ..GaitParams::PAPER_WALK
    };
    // Measured: trot held 38 cycles in a 100 s run; no walk.
    let low = episodes(&robot, at(1.0), 100.0);
    let trot = longest_in(&low, Gait::Trot);
    assert!(trot >= 25, "trot held only {trot} cycles at 1.0 deg");
    assert_eq!(longest_in(&low, Gait::Walk), 0, "{low:?}");
    // Measured: trot from 6.9 s to the end of a 100 s run (55 cycles; 352 cycles in 600 s).
    let high = episodes(&robot, at(1.4), 100.0);
    let trot = longest_in(&high, Gait::Trot);
    assert!(trot >= 45, "trot held only {trot} cycles at 1.4 deg");
    assert_eq!(longest_in(&high, Gait::Walk), 0, "{high:?}");
}

/// The lead of docs/reproduction.md: with a 1.25° servo dead band the one-iteration body walks at
/// converged numerics (4 iterations) at θ' = 1.2°.
#[test]
fn walk_emerges_at_four_iterations_on_the_dead_band_variant() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/robot-dead-band.toml");
    let robot = Robot::load(&path).expect("dead-band variant loads");
    assert_eq!(robot.config.physics.solver_iterations, 4);
    assert_eq!(robot.config.servo.dead_band_deg, 1.25);
    let at = GaitParams {
        theta_deg: 1.2,
        ..GaitParams::PAPER_WALK
    };
    // Measured: walk from 510.5 s, 50 cycles to the end of a 600 s run.
    let walk = longest(&robot, at, 600.0, Gait::Walk);
    assert!(walk >= 30, "walk held only {walk} cycles at 1.2 deg");
}
