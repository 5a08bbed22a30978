//! The worker without a thread, for a browser page (wasm32 has no `std::thread::spawn`): the same
//! [`WorkerState`] — the same `Session`, command handling, wall-clock schedule and telemetry —
//! driven from the frame loop. Each [`LocalWorker::take`] first handles the commands sent since
//! the last frame, then steps toward the schedule for at most a time budget, then publishes, so a
//! frame is never held up for longer than the budget and the page stays responsive when the
//! simulation cannot keep up (it then runs slower than real time and says so in its rate).
//!
//! It has the [`super::Worker`] handle's methods, so the app's window glue uses either one.

use std::cell::RefCell;
use std::sync::mpsc::Sender;
use std::sync::{Arc, Mutex};

use web_time::{Duration, Instant};

use quadgait_core::controller::GaitParams;
use quadgait_core::model::Robot;

use super::{Command, Speed, Telemetry, WorkerStart, WorkerState};

/// The least of each frame [`LocalWorker::take`] may spend stepping. Slow frames (a software
/// WebGL2 draws one in a second or more) get more: half the interval since the last take, up to
/// [`MAX_SLICE`], so that real time holds whenever the steps fit in half the wall clock; at
/// `Speed::Max` the slice is what the simulation gets per frame.
pub const FRAME_BUDGET: Duration = Duration::from_millis(20);

/// The most one slice steps, however slow the frames: the page still answers its input.
const MAX_SLICE: Duration = Duration::from_millis(400);

/// The simulation run in the caller's thread, one budgeted slice per [`LocalWorker::take`].
pub struct LocalWorker {
    commands: Sender<Command>,
    slot: Arc<Mutex<Option<Telemetry>>>,
    state: RefCell<WorkerState>,
    budget: Duration,
    /// When the last slice started.
    last_slice: std::cell::Cell<Option<Instant>>,
}

impl LocalWorker {
    /// A worker running `params` on `robot` as `start` says, as [`super::Worker::spawn`] makes
    /// one, except that nothing runs until [`LocalWorker::take`]; `wake` is called whenever
    /// telemetry is published (the frame loop asks for the next frame there). The warm start runs
    /// here, before the first telemetry, as the thread runs it before its first.
    pub fn spawn(
        robot: Robot,
        params: GaitParams,
        start: WorkerStart,
        wake: impl Fn() + Send + 'static,
    ) -> Result<LocalWorker, quadgait_core::model::ConfigError> {
        let (tx, rx) = std::sync::mpsc::channel();
        let slot = Arc::new(Mutex::new(None));
        let mut state = WorkerState::start(robot, params, start, rx, slot.clone(), Box::new(wake))?;
        state.warm_start();
        state.publish();
        Ok(LocalWorker {
            commands: tx,
            slot,
            state: RefCell::new(state),
            budget: FRAME_BUDGET,
            last_slice: std::cell::Cell::new(None),
        })
    }

    /// Sets how long each [`LocalWorker::take`] may step.
    pub fn with_budget(mut self, budget: Duration) -> Self {
        self.budget = budget;
        self
    }

    /// Queues a command; it is handled at the next [`LocalWorker::take`], in order.
    pub fn send(&self, c: Command) {
        let _ = self.commands.send(c);
    }

    /// Runs one slice (commands, then steps within the budget, then a publish) and takes the
    /// telemetry waiting, if any.
    pub fn take(&self) -> Option<Telemetry> {
        self.pump();
        self.slot.lock().ok()?.take()
    }

    /// Whether the simulation can still run: a local worker lives as long as its handle.
    pub fn is_alive(&self) -> bool {
        true
    }

    /// One slice: every command queued, then [`WorkerState::advance`] until the schedule is met or
    /// the budget is spent, then one publish (which wakes the frame loop while running).
    fn pump(&self) {
        let Ok(mut state) = self.state.try_borrow_mut() else {
            // Re-entered from the waker: the slice under way publishes anyway.
            return;
        };
        while let Ok(c) = state.commands.try_recv() {
            state.handle(c);
        }
        if !state.running() {
            return;
        }
        let start = Instant::now();
        let since_last = self
            .last_slice
            .replace(Some(start))
            .map_or(Duration::ZERO, |t| start.duration_since(t));
        let budget = self.budget.max((since_last / 2).min(MAX_SLICE));
        let dt = state.session.sim().dt_s();
        while state.running() && start.elapsed() < budget {
            match state.speed {
                // The schedule of `advance`, but caught up a whole frame at a time: `advance`
                // gives up on lag over a quarter second, which every slow frame has.
                Speed::RealTime(f) => {
                    if state.session.sim().time_s() + dt > due_s(&state, f) {
                        break; // the next step is due after this frame
                    }
                    state.step_once();
                }
                Speed::Max => {
                    let _ = state.advance();
                }
            }
        }
        if let Speed::RealTime(f) = state.speed {
            // Behind by more than this frame and a quarter second (steps slower than the wall
            // clock): run on from here rather than chase lost time, as `advance` does.
            let lag_s = due_s(&state, f) - state.session.sim().time_s();
            if lag_s > (since_last.as_secs_f64() + 0.25) * f {
                state.restart_schedule();
            }
        }
        state.publish();
    }
}

/// Simulated time the wall-clock schedule has reached at `f`× real time.
fn due_s(state: &WorkerState, f: f64) -> f64 {
    state.schedule.1 + state.schedule.0.elapsed().as_secs_f64() * f
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::worker::{SimCommand, Status};

    fn robot() -> Robot {
        Robot::load_default().expect("the shipped robot loads")
    }

    /// Pumps until `done` holds for the telemetry taken, or fails after `deadline_s` of wall time.
    fn pump_until(
        w: &LocalWorker,
        deadline_s: f64,
        done: impl Fn(&Telemetry) -> bool,
    ) -> Telemetry {
        let deadline = Instant::now() + Duration::from_secs_f64(deadline_s);
        let mut last = None;
        while Instant::now() < deadline {
            if let Some(t) = w.take() {
                if done(&t) {
                    return t;
                }
                last = Some(t.snapshot.t_s);
            }
        }
        panic!("not reached within {deadline_s} s; last simulated time {last:?}");
    }

    #[test]
    fn steps_only_when_taken_and_keeps_to_real_time() {
        let w = LocalWorker::spawn(
            robot(),
            GaitParams::PAPER_WALK,
            WorkerStart::default(),
            || {},
        )
        .expect("worker");
        let first = w
            .slot
            .lock()
            .expect("slot")
            .take()
            .expect("first telemetry");
        assert_eq!(first.snapshot.step_index, 0);
        // Nothing steps between takes: the loop is the caller's.
        std::thread::sleep(Duration::from_millis(50));
        assert!(w.slot.lock().expect("slot").is_none());
        let clock = Instant::now();
        let t = pump_until(&w, 30.0, |t| t.snapshot.t_s >= 1.0);
        let wall_s = clock.elapsed().as_secs_f64();
        assert_eq!(t.status, Status::Running);
        // At 1× the schedule holds it back: 1 s of simulation takes about 1 s (plus the first
        // frame's 50 ms of lag the schedule had already counted).
        assert!(wall_s > 0.85, "1 s simulated in {wall_s:.2} s of wall time");
    }

    #[test]
    fn commands_are_handled_in_the_next_slice_within_the_budget() {
        let start = WorkerStart {
            speed: Speed::Max,
            ..WorkerStart::default()
        };
        let budget = Duration::from_millis(5);
        let w = LocalWorker::spawn(robot(), GaitParams::PAPER_WALK, start, || {})
            .expect("worker")
            .with_budget(budget);
        let mut p = GaitParams::PAPER_WALK;
        p.theta_deg = 1.4;
        w.send(Command::Sim(SimCommand::SetParams(p)));
        let clock = Instant::now();
        let t = w.take().expect("telemetry");
        // One slice: the budget plus at most one batch of the schedule's own (8 ms) and a step.
        assert!(clock.elapsed() < Duration::from_millis(60));
        assert_eq!(t.params.theta_deg, 1.4);
        assert!(t.snapshot.step_index > 0);
        w.send(Command::Sim(SimCommand::Pause));
        let paused = w.take().expect("telemetry");
        assert_eq!(paused.status, Status::Paused);
        let at = paused.snapshot.step_index;
        assert!(
            w.take().is_none(),
            "a paused local worker publishes nothing"
        );
        w.send(Command::Sim(SimCommand::Step));
        assert_eq!(w.take().expect("telemetry").snapshot.step_index, at + 1);
    }
}
