//! One load per command: a sweep reads its robot config once, and its conditions (a config
//! axis included), its resume and its sidecar all use that one reading
//! (`quadgait::model::ResolvedRobot`). The reads are counted by path
//! (`quadgait::model::config_reads_of`), on a copy of the shipped robots no other test reads.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use quadgait::controller::GaitParams;
use quadgait::model::{ConfigOverride, ResolvedRobot, config_reads_of};
use quadgait::run::provenance::Provenance;
use quadgait::run::sweep::{Shard, SweepAxis};
use quadgait::run::sweep_run::{SweepPlan, run_sweep, run_sweep_resolved};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("quadgait-one-load-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    quadgait::model::assets::write_shipped(&dir.join("robots")).expect("shipped robots");
    dir
}

fn plan(robot: &Path, out: &Path) -> SweepPlan {
    SweepPlan {
        theta: SweepAxis::range("theta_deg", 0.9, 1.0, 0.1).expect("axis"),
        // A config axis: each condition's robot is resolved from the reading, not the file.
        axes: vec![SweepAxis::parse("trajectory.swing_knee_lift_deg=14:15:1").expect("axis")],
        base: GaitParams::PAPER_WALK,
        robot_path: robot.to_owned(),
        overrides: vec![ConfigOverride::parse("contact.friction=0.75").expect("override")],
        duration_s: 0.5,
        shares_after_s: 0.0,
        jobs: 2,
        shard: Shard::ALL,
        out_dir: out.to_owned(),
    }
}

#[test]
fn a_sweep_reads_its_robot_once_for_conditions_resume_and_sidecar() {
    let dir = scratch("sweep");
    let robot_path = dir.join("robots/robot.toml");
    let plan = plan(&robot_path, &dir.join("out"));
    let robot = ResolvedRobot::load(&plan.robot_path, &plan.overrides).expect("robot");
    assert_eq!(config_reads_of(&robot_path), 1, "the one load");
    let stop = AtomicBool::new(false);
    let first = run_sweep_resolved(&plan, &robot, &stop, &|_, _, _| {}).expect("sweep");
    assert_eq!((first.ran, first.skipped), (4, 0));
    // The resume: every row is there, the sidecar is checked and rewritten.
    let again = run_sweep_resolved(&plan, &robot, &stop, &|_, _, _| {}).expect("resume");
    assert_eq!((again.ran, again.skipped), (0, 4));
    assert_eq!(
        config_reads_of(&robot_path),
        1,
        "conditions, resume and sidecar read no config again"
    );
    // The sidecar is the one a fresh reading of the same file records.
    let sidecar = std::fs::read_to_string(Provenance::sidecar_of(&first.table)).expect("sidecar");
    let fresh = plan.provenance().expect("provenance").to_text(&first.table);
    assert_eq!(
        config_reads_of(&robot_path),
        2,
        "provenance() reads once itself"
    );
    assert_eq!(sidecar, fresh);
    // The library's own entry reads once per sweep, resume included.
    run_sweep(&plan, &stop, &|_, _, _| {}).expect("sweep");
    assert_eq!(config_reads_of(&robot_path), 3);
    let _ = std::fs::remove_dir_all(&dir);
}
