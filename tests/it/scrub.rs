//! Scrubbing back (issue 29, item 6): the worker's keyframes show the robot as it was, and
//! resuming from one re-simulates the run to the same state, byte for byte, then goes on as the
//! run went. The panels' time slider shows a keyframe and resumes from it.

use std::sync::mpsc::Receiver;

use glam::DVec3;
use quadgait::app::ui::{Action, UiState};
use quadgait::app::worker::{
    Command, KEYFRAME_STEPS, Ray, SimCommand, Speed, Status, Telemetry, Worker,
};
use quadgait::controller::GaitParams;
use quadgait::sim::{Push, Snapshot};

use crate::app::{wait_for, worker};

/// Collects the worker's keyframes until telemetry satisfies `done`.
fn collect_until(
    w: &Worker,
    rx: &Receiver<()>,
    keyframes: &mut Vec<Snapshot>,
    mut done: impl FnMut(&Telemetry) -> bool,
) -> Telemetry {
    wait_for(w, rx, |t| {
        keyframes.extend(t.keyframes.iter().cloned());
        done(t)
    })
}

/// Every bit of a snapshot: `{:?}` writes each float's shortest round-trip digits, so two
/// snapshots print alike exactly when their bits agree.
fn bits(s: &Snapshot) -> String {
    format!("{s:?}")
}

fn keyframe_at(keyframes: &[Snapshot], step: u64) -> &Snapshot {
    keyframes
        .iter()
        .find(|k| k.step_index == step)
        .unwrap_or_else(|| panic!("a keyframe at step {step}"))
}

#[test]
fn resuming_from_a_keyframe_reaches_the_recorded_state_and_goes_on_as_before() {
    let (w, rx) = worker(false, Speed::Max);
    let mut original = Vec::new();
    collect_until(&w, &rx, &mut original, |t| t.snapshot.step_index >= 150);
    // Inputs of every kind the log keeps, at whatever steps the worker is at when they arrive.
    let push = Push::from_impulse(0.0, DVec3::new(0.0, 0.3, 0.0), 0.1);
    w.send(Command::Sim(SimCommand::Push(push)));
    let faster = GaitParams {
        theta_deg: 1.4,
        ..GaitParams::PAPER_WALK
    };
    w.send(Command::Sim(SimCommand::SetParams(faster)));
    let t = collect_until(&w, &rx, &mut original, |t| t.snapshot.step_index >= 250);
    let down = Ray {
        origin_m: t.snapshot.body_position_m.as_dvec3() + DVec3::new(0.0, 0.0, 0.5),
        direction: DVec3::NEG_Z,
    };
    w.send(Command::Sim(SimCommand::Grab(down)));
    w.send(Command::Sim(SimCommand::DragTo(Ray {
        origin_m: down.origin_m + DVec3::new(0.0, 0.0, 0.03),
        ..down
    })));
    collect_until(&w, &rx, &mut original, |t| t.snapshot.step_index >= 300);
    w.send(Command::Sim(SimCommand::Release));
    collect_until(&w, &rx, &mut original, |t| t.snapshot.step_index >= 900);
    w.send(Command::Sim(SimCommand::Pause));
    let paused = collect_until(&w, &rx, &mut original, |t| t.status == Status::Paused);
    let first_run = paused.run_id;
    assert!(
        original
            .windows(2)
            .all(|p| p[1].step_index == p[0].step_index + KEYFRAME_STEPS),
        "a keyframe every {KEYFRAME_STEPS} steps, none missing"
    );

    let target = 600;
    w.send(Command::Sim(SimCommand::ResumeFrom(target)));
    let mut replayed = Vec::new();
    let back = collect_until(&w, &rx, &mut replayed, |t| {
        t.run_id != first_run && t.status == Status::Paused
    });
    assert_eq!(back.snapshot.step_index, target);
    assert_eq!(
        bits(&back.snapshot),
        bits(keyframe_at(&original, target)),
        "the state after resuming equals the state recorded then"
    );
    assert_eq!(back.params, faster, "the slider change was replayed");

    w.send(Command::Sim(SimCommand::Resume));
    collect_until(&w, &rx, &mut replayed, |t| t.snapshot.step_index >= 800);
    assert_eq!(
        bits(keyframe_at(&replayed, 800)),
        bits(keyframe_at(&original, 800)),
        "the run goes on from there as it went"
    );
}

#[test]
fn the_time_slider_shows_a_keyframe_and_resumes_from_it() {
    let (w, rx) = worker(false, Speed::Max);
    let mut ui = UiState::new(GaitParams::PAPER_WALK, 0.05);
    let live = wait_for(&w, &rx, |t| {
        ui.absorb(t.clone());
        t.snapshot.step_index >= 400
    });
    let pause = ui.scrub_to(2.0);
    assert!(
        matches!(pause, Some(Action::Sim(SimCommand::Pause))),
        "scrubbing pauses a running run"
    );
    let shown = ui.snapshot.clone().expect("a keyframe is shown");
    assert!((shown.t_s - 2.0).abs() < 1e-9, "shown t = {}", shown.t_s);
    // The live state arriving meanwhile does not replace the keyframe shown.
    ui.absorb(live.clone());
    assert_eq!(ui.snapshot.as_ref().map(|s| s.step_index), Some(200));
    ui.back_to_live();
    assert_eq!(
        ui.snapshot.as_ref().map(|s| s.step_index),
        Some(live.snapshot.step_index)
    );
}

#[test]
fn the_time_slider_alone_never_pauses_a_running_run() {
    // The live state runs ahead of the last keyframe by up to KEYFRAME_STEPS - 1 steps; a
    // slider whose range stopped at the last keyframe clamped the shown time and read that as a
    // scrub, pausing every run right after its start.
    let (w, rx) = worker(false, Speed::Max);
    let mut h = crate::app::harness();
    let mut frames = 0;
    wait_for(&w, &rx, |t| {
        h.state_mut().ui.absorb(t.clone());
        h.run();
        frames += 1;
        t.snapshot.step_index >= 300 && t.snapshot.step_index % KEYFRAME_STEPS != 0
    });
    let pauses = h
        .state()
        .actions
        .iter()
        .filter(|a| matches!(a, Action::Sim(SimCommand::Pause)))
        .count();
    assert_eq!(pauses, 0, "{frames} frames sent {pauses} pauses");
    assert!(!h.state().ui.timeline.scrubbing());
}
