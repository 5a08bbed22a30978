//! The simulation on its own thread, for the app. The UI sends [`Command`]s over a channel; the
//! worker publishes [`Telemetry`] into a latest-wins slot (the newest snapshot replaces the old;
//! the samples since the UI last looked are appended, bounded) and calls a waker so the UI
//! redraws. Neither side waits for the other: a paused worker blocks on its channel, a running one
//! steps to its wall-clock schedule (or flat out at `Speed::Max`) and only ever `try_lock`s the slot
//! for as long as a copy takes.
//!
//! The worker owns the whole run's samples, so "export CSV" writes exactly what `quadgait run`
//! would have written for the same steps.

mod export;
mod interact;
mod local;
mod protocol;
mod publish;
mod rewind;

pub use local::{FRAME_BUDGET, LocalWorker};
pub use protocol::{
    Command, HISTORY_CAP, MAX_PENDING_SAMPLES, Probe, Ray, SPEEDS, SimCommand, Speed, Status,
    Telemetry, WorkerStart,
};
pub use rewind::{KEYFRAME_CAP, KEYFRAME_STEPS, nearest_keyframe};

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, Sender, TryRecvError};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use web_time::{Duration, Instant};

use quadgait_core::analysis::CurrentGait;
use quadgait_core::controller::Controller;
use quadgait_core::controller::GaitParams;
use quadgait_core::controller::tegotae::TegotaeParams;
use quadgait_core::model::Robot;
use quadgait_core::sim::{Simulation, Snapshot, StepSample};
use quadgait_run::run::provenance::Provenance;
use quadgait_run::run::script::RunEvent;
use quadgait_run::run::session::Session;

type Waker = Box<dyn Fn() + Send>;

/// The handle the UI holds. Dropping it stops and joins the thread.
pub struct Worker {
    commands: Sender<Command>,
    slot: Arc<Mutex<Option<Telemetry>>>,
    thread: Option<JoinHandle<()>>,
    alive: Arc<AtomicBool>,
}

impl Worker {
    /// Starts a worker running `params` on `robot` as `start` says; `wake` is called (from the
    /// worker thread) whenever new telemetry is waiting. The warm start runs on the worker's
    /// thread before its first telemetry, so the first frame already shows the gait it formed.
    pub fn spawn(
        robot: Robot,
        params: GaitParams,
        start: WorkerStart,
        wake: impl Fn() + Send + 'static,
    ) -> Result<Worker, quadgait_core::model::ConfigError> {
        let (tx, rx) = std::sync::mpsc::channel();
        let slot = Arc::new(Mutex::new(None));
        let alive = Arc::new(AtomicBool::new(true));
        let mut state = WorkerState::start(robot, params, start, rx, slot.clone(), Box::new(wake))?;
        let alive_t = alive.clone();
        let thread = std::thread::Builder::new()
            .name("quadgait-sim".into())
            .spawn(move || {
                state.warm_start();
                state.run();
                alive_t.store(false, Ordering::SeqCst);
            })
            .ok();
        Ok(Worker {
            commands: tx,
            slot,
            thread,
            alive,
        })
    }

    /// Sends a command; a worker that has gone is not an error (nothing to tell).
    pub fn send(&self, c: Command) {
        let _ = self.commands.send(c);
    }

    /// Takes the telemetry published since the last call, if any.
    pub fn take(&self) -> Option<Telemetry> {
        self.slot.lock().ok()?.take()
    }

    /// Whether the thread is still running.
    pub fn is_alive(&self) -> bool {
        self.alive.load(Ordering::SeqCst)
    }

    /// A flag that turns false when the thread ends (for tests of `Drop`).
    pub fn alive_flag(&self) -> Arc<AtomicBool> {
        self.alive.clone()
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        // Closing the channel is the shutdown signal; the thread ends at its next check.
        let (dead, _) = std::sync::mpsc::channel();
        self.commands = dead;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

struct WorkerState {
    robot: Robot,
    /// The run: its simulation, script, analysis and events.
    session: Session,
    commands: Receiver<Command>,
    slot: Arc<Mutex<Option<Telemetry>>>,
    wake: Waker,
    run_id: u64,
    paused: bool,
    speed: Speed,
    fault: Option<String>,
    /// The run's samples, the newest [`HISTORY_CAP`] of them.
    history: std::collections::VecDeque<StepSample>,
    pending: Vec<StepSample>,
    notices: Vec<String>,
    /// Wall time and simulated time at the last (re)start of the schedule.
    schedule: (Instant, f64),
    rate_window: (Instant, u64),
    rates: (f64, f64),
    /// The Tegotae sliders' ω, σ once moved (re-applied after a reset).
    tegotae: Option<TegotaeParams>,
    /// The session's events already published.
    events_published: usize,
    /// The analyzer's cycles already published.
    cycles_published: usize,
    /// The speed to return to once fast-forwarding has reached a maintained gait.
    fast_forward_from: Option<Speed>,
    /// How far along the camera ray the grabbed point was, metres.
    grab_depth_m: Option<f64>,
    /// The export sidecar's robot record.
    provenance: Provenance,
    /// The parameters the run started with (a reset starts again from the current ones).
    start_params: GaitParams,
    /// Every input of this run, for resuming from a past step.
    log: rewind::InputLog,
    /// Render snapshots since the UI last took them (the scrub's keyframes).
    pending_keyframes: Vec<Snapshot>,
}

/// How long the worker steps flat out before it looks at its channel and publishes.
const MAX_BATCH: Duration = Duration::from_millis(8);

impl WorkerState {
    fn new(
        robot: Robot,
        session: Session,
        commands: Receiver<Command>,
        slot: Arc<Mutex<Option<Telemetry>>>,
        wake: Waker,
    ) -> Self {
        let now = Instant::now();
        WorkerState {
            robot,
            session,
            commands,
            slot,
            wake,
            run_id: 0,
            paused: false,
            speed: Speed::RealTime(1.0),
            fault: None,
            history: std::collections::VecDeque::new(),
            pending: Vec::new(),
            notices: Vec::new(),
            schedule: (now, 0.0),
            rate_window: (now, 0),
            rates: (0.0, 0.0),
            tegotae: None,
            events_published: 0,
            cycles_published: 0,
            fast_forward_from: None,
            grab_depth_m: None,
            provenance: Provenance::new("app run"),
            start_params: GaitParams::PAPER_WALK,
            log: rewind::InputLog::default(),
            pending_keyframes: Vec::new(),
        }
    }

    /// The state of a worker running `params` on `robot` as `start` says, before its warm start:
    /// what the thread and the frame loop's worker both begin from.
    fn start(
        robot: Robot,
        params: GaitParams,
        start: WorkerStart,
        commands: Receiver<Command>,
        slot: Arc<Mutex<Option<Telemetry>>>,
        wake: Waker,
    ) -> Result<Self, quadgait_core::model::ConfigError> {
        let sim = Simulation::new(&robot, params)?;
        let threshold_n = robot.config.controller.contact_threshold_n;
        let session = Session::new(sim, start.script, threshold_n);
        let mut state = WorkerState::new(robot, session, commands, slot, wake);
        state.paused = start.paused;
        state.speed = start.speed;
        state.provenance = start.provenance;
        state.start_params = params;
        state.start_log();
        Ok(state)
    }

    /// Steps through the start's warm start (no publishing, no waiting), then starts the
    /// wall-clock schedule from its end: the schedule counts from when the worker was made, so
    /// without the restart a warm start of T s left the robot frozen for T / speed of wall time.
    fn warm_start(&mut self) {
        self.warm_start_steps();
        self.keep_keyframe();
        self.restart_schedule();
    }

    fn warm_start_steps(&mut self) {
        if self.fault.is_some() {
            return;
        }
        let WorkerState {
            session,
            history,
            pending,
            ..
        } = self;
        let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            session.warm_start(|s| keep(history, pending, *s))
        }));
        self.note_fault(run);
    }

    fn running(&self) -> bool {
        !self.paused && self.fault.is_none()
    }

    fn run(&mut self) {
        self.publish();
        loop {
            // Paused or failed: sleep on the channel until told something.
            if !self.running() {
                match self.commands.recv() {
                    Ok(c) => self.handle(c),
                    Err(_) => return,
                }
            }
            loop {
                match self.commands.try_recv() {
                    Ok(c) => self.handle(c),
                    Err(TryRecvError::Empty) => break,
                    Err(TryRecvError::Disconnected) => return,
                }
            }
            if self.running() {
                let wait = self.advance();
                self.publish();
                if let Some(wait) = wait {
                    match self.commands.recv_timeout(wait) {
                        Ok(c) => self.handle(c),
                        Err(RecvTimeoutError::Timeout) => {}
                        Err(RecvTimeoutError::Disconnected) => return,
                    }
                }
            }
        }
    }

    fn restart_schedule(&mut self) {
        self.schedule = (Instant::now(), self.session.sim().time_s());
    }

    /// Steps toward the schedule's time (at most [`MAX_BATCH`] of wall time); returns how long
    /// to wait before the next step is due, if it is not due now.
    fn advance(&mut self) -> Option<Duration> {
        let start = Instant::now();
        let dt = self.session.sim().dt_s();
        loop {
            if let Speed::RealTime(f) = self.speed {
                let due_s = self.schedule.1 + self.schedule.0.elapsed().as_secs_f64() * f;
                let ahead_s = self.session.sim().time_s() + dt - due_s;
                if ahead_s > 0.0 {
                    return Some(Duration::from_secs_f64((ahead_s / f).min(0.1)));
                }
            }
            self.step_once();
            if !self.running() || start.elapsed() >= MAX_BATCH {
                // Fallen behind the wall clock by more than a batch (a slow machine at 16×):
                // run as fast as possible without trying to catch up on lost time.
                if let Speed::RealTime(f) = self.speed {
                    let due_s = self.schedule.1 + self.schedule.0.elapsed().as_secs_f64() * f;
                    if due_s - self.session.sim().time_s() > 0.25 * f {
                        self.restart_schedule();
                    }
                }
                return None;
            }
        }
    }

    fn step_once(&mut self) {
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.session.step()));
        let kept = result.map(|r| r.map(|s| keep(&mut self.history, &mut self.pending, s)));
        if matches!(kept, Ok(Ok(()))) {
            self.keep_keyframe();
        }
        self.note_fault(kept);
    }

    /// A step's (or the warm start's) failure, as the status bar shows it.
    fn note_fault(&mut self, r: std::thread::Result<Result<(), quadgait_core::sim::SimError>>) {
        match r {
            Ok(Ok(())) => {}
            Ok(Err(e)) => self.fault = Some(e.to_string()),
            Err(p) => self.fault = Some(format!("the simulation panicked: {}", panic_text(&p))),
        }
    }

    /// The Tegotae sliders' values, on the running rule if it is Tegotae.
    fn apply_tegotae(&mut self) {
        if let (Some(p), Controller::Tegotae(c)) =
            (self.tegotae, self.session.sim_mut().controller_mut())
        {
            c.set_tegotae_params(p);
        }
    }

    fn reset(&mut self) {
        let params = self.session.sim().params();
        self.start_params = params;
        match Simulation::new(&self.robot, params) {
            Ok(sim) => {
                self.session.reset(Some(sim));
                self.fault = None;
                self.apply_tegotae();
            }
            Err(e) => {
                self.session.reset(None);
                self.fault = Some(e.to_string());
            }
        }
        self.run_id += 1;
        self.history.clear();
        self.pending.clear();
        self.events_published = 0;
        self.cycles_published = 0;
        self.grab_depth_m = None;
        self.pending_keyframes.clear();
        self.log.unreplayable = false;
        self.start_log();
        self.warm_start();
    }

    /// New θ', T1, σ' for the running simulation, logged as a change at its time.
    fn set_params(&mut self, p: GaitParams) {
        let sim = self.session.sim_mut();
        let change = export::change_between(sim.time_s(), sim.params(), p);
        sim.set_params(p);
        if let Some(c) = change {
            self.session.add_event(RunEvent::Change(c));
        }
    }

    fn handle(&mut self, c: Command) {
        match c {
            Command::Sim(SimCommand::SetParams(p)) => {
                if p.validate().is_ok() {
                    self.apply_input(rewind::Input::Params(p));
                }
            }
            Command::Sim(SimCommand::Push(p)) => self.apply_input(rewind::Input::Push(p)),
            Command::Sim(SimCommand::Grab(ray)) => self.apply_input(rewind::Input::Grab(ray)),
            Command::Sim(SimCommand::DragTo(ray)) => self.apply_input(rewind::Input::DragTo(ray)),
            Command::Sim(SimCommand::Release) => self.apply_input(rewind::Input::Release),
            Command::Sim(SimCommand::ResumeFrom(step)) => self.resume_from(step),
            Command::Sim(SimCommand::FastForward) => self.fast_forward(),
            Command::Sim(SimCommand::Pause) => self.paused = true,
            Command::Sim(SimCommand::Resume) => {
                self.paused = false;
                self.restart_schedule();
            }
            Command::Sim(SimCommand::Step) => {
                if self.fault.is_none() {
                    self.step_once();
                }
            }
            Command::Sim(SimCommand::Reset) => self.reset(),
            Command::LoadRobot {
                robot,
                provenance,
                params,
                script,
            } => {
                self.robot = *robot;
                self.provenance = *provenance;
                self.session.set_script(script);
                self.tegotae = None;
                if params.validate().is_ok() {
                    self.session.sim_mut().set_params(params);
                }
                self.reset();
            }
            Command::Sim(SimCommand::SetTegotae(p)) => {
                if p.validate().is_ok() {
                    self.apply_input(rewind::Input::Tegotae(p));
                }
            }
            Command::Sim(SimCommand::SetSpeed(s)) => {
                self.speed = s;
                self.fast_forward_from = None;
                self.restart_schedule();
            }
            Command::ExportCsv(path) => {
                let msg = match self.export(&path) {
                    Ok(rows) if self.session.sim().step_index() > rows => format!(
                        "wrote {} ({rows} rows: the last {:.0} s of the run)",
                        path.display(),
                        rows as f64 * self.session.sim().dt_s()
                    ),
                    Ok(rows) => format!("wrote {} ({rows} rows)", path.display()),
                    Err(e) => format!("export failed: {e}"),
                };
                self.notices.push(msg);
            }
            Command::Probe(f) => {
                self.log.unreplayable = true;
                let sim = self.session.sim_mut();
                let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| f(sim)));
                if let Err(p) = r {
                    self.fault = Some(format!("the simulation panicked: {}", panic_text(&p)));
                }
            }
        }
        // Every command is answered by fresh telemetry, even while paused.
        self.publish();
    }

    fn current_gait(&self) -> CurrentGait {
        CurrentGait::of(self.session.analyzer())
    }
}

fn panic_text(p: &Box<dyn std::any::Any + Send>) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Keeps a step's sample for the export (the newest [`HISTORY_CAP`]) and the UI's next telemetry.
fn keep(
    history: &mut std::collections::VecDeque<StepSample>,
    pending: &mut Vec<StepSample>,
    s: StepSample,
) {
    if history.len() == HISTORY_CAP {
        history.pop_front();
    }
    history.push_back(s);
    if pending.len() >= MAX_PENDING_SAMPLES {
        // A long warm start: the UI's plots get the newest samples.
        pending.drain(..MAX_PENDING_SAMPLES / 2);
    }
    pending.push(s);
}
