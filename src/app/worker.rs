//! The simulation on its own thread, for the app. The UI sends [`Command`]s over a channel; the
//! worker publishes [`Telemetry`] into a latest-wins slot (the newest snapshot replaces the old;
//! the samples since the UI last looked are appended, bounded) and calls a waker so the UI
//! redraws. Neither side waits for the other: a paused worker blocks on its channel, a running one
//! steps to its wall-clock schedule (or flat out at `Speed::Max`) and only ever `try_lock`s the slot
//! for as long as a copy takes.
//!
//! The worker owns the whole run's samples, so "export CSV" writes exactly what `quadgait run`
//! would have written for the same steps.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, Sender, TryRecvError};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crate::analysis::{CurrentGait, DEFAULT_TOLERANCE_RAD, GaitAnalyzer};
use crate::controller::Controller;
use crate::controller::GaitParams;
use crate::controller::tegotae::TegotaeParams;
use crate::model::Robot;
use crate::output::RunCsvWriter;
use crate::sim::{Simulation, Snapshot, StepSample};

/// How fast simulated time runs against the wall clock.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Speed {
    /// This many simulated seconds per wall second.
    RealTime(f64),
    /// As fast as the CPU allows.
    Max,
}

/// The speeds offered in the UI.
pub const SPEEDS: [Speed; 7] = [
    Speed::RealTime(0.25),
    Speed::RealTime(0.5),
    Speed::RealTime(1.0),
    Speed::RealTime(2.0),
    Speed::RealTime(4.0),
    Speed::RealTime(16.0),
    Speed::Max,
];

impl Speed {
    /// "0.25×", "max".
    pub fn label(self) -> String {
        match self {
            Speed::RealTime(f) => format!("{f}×"),
            Speed::Max => "max".into(),
        }
    }
}

/// A test hook: runs on the worker's simulation (fault injection).
pub type Probe = Box<dyn FnOnce(&mut Simulation) + Send>;

/// What the UI asks of the worker.
pub enum Command {
    /// New θ', T1, σ' for the running simulation (takes effect at the next actuation).
    SetParams(GaitParams),
    /// Stop advancing simulated time.
    Pause,
    /// Go on.
    Resume,
    /// One 10 ms step (while paused).
    Step,
    /// Back to the start state with the current parameters.
    Reset,
    /// Back to the start state on another robot, with the current parameters.
    LoadRobot(Box<Robot>),
    /// New ω, σ for a running Tegotae rule (ignored by the paper's rule); kept across resets.
    SetTegotae(TegotaeParams),
    /// Change the speed.
    SetSpeed(Speed),
    /// Write the run so far as CSV (the `quadgait run` schema); the result comes back as a notice.
    ExportCsv(PathBuf),
    /// Run a closure on the simulation (tests inject faults this way).
    Probe(Probe),
}

/// The worker's state as the UI sees it.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    /// Advancing.
    Running,
    /// Paused.
    Paused,
    /// The simulation failed (diverged, NaN, a panic); reset recovers.
    Faulted(String),
}

/// Most samples of a run the worker keeps for "export CSV": 10 000 s at 10 ms, 120 MB. Longer
/// runs (hours at `Speed::Max`) export their last 10 000 s; `quadgait run` streams any length.
pub const HISTORY_CAP: usize = 1_000_000;

/// Most samples kept waiting for the UI; older ones are dropped from the UI's plots (never from
/// the worker's run, which the CSV export writes).
pub const MAX_PENDING_SAMPLES: usize = 200_000;

/// What the worker publishes.
#[derive(Clone, Debug)]
pub struct Telemetry {
    /// Incremented by every reset: the UI clears its plots when it changes.
    pub run_id: u64,
    /// The latest state.
    pub snapshot: Snapshot,
    /// Samples since the UI last took them.
    pub samples: Vec<StepSample>,
    /// The parameters the simulation runs with.
    pub params: GaitParams,
    /// Running, paused or failed.
    pub status: Status,
    /// The speed asked for.
    pub speed: Speed,
    /// Simulated seconds per wall second over the last half second.
    pub real_time_factor: f64,
    /// Steps per wall second over the last half second.
    pub steps_per_s: f64,
    /// The gait now.
    pub gait: CurrentGait,
    /// One-off messages (an export written or failed).
    pub notices: Vec<String>,
}

type Waker = Box<dyn Fn() + Send>;

/// The handle the UI holds. Dropping it stops and joins the thread.
pub struct Worker {
    commands: Sender<Command>,
    slot: Arc<Mutex<Option<Telemetry>>>,
    thread: Option<JoinHandle<()>>,
    alive: Arc<AtomicBool>,
}

impl Worker {
    /// Starts a worker running `params` on `robot`, paused or not; `wake` is called (from the
    /// worker thread) whenever new telemetry is waiting.
    pub fn spawn(
        robot: Robot,
        params: GaitParams,
        paused: bool,
        speed: Speed,
        wake: impl Fn() + Send + 'static,
    ) -> Result<Worker, crate::model::ConfigError> {
        let sim = Simulation::new(&robot, params)?;
        let (tx, rx) = std::sync::mpsc::channel();
        let slot = Arc::new(Mutex::new(None));
        let alive = Arc::new(AtomicBool::new(true));
        let mut state = WorkerState::new(robot, sim, rx, slot.clone(), Box::new(wake));
        state.paused = paused;
        state.speed = speed;
        let alive_t = alive.clone();
        let thread = std::thread::Builder::new()
            .name("quadgait-sim".into())
            .spawn(move || {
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
    sim: Simulation,
    commands: Receiver<Command>,
    slot: Arc<Mutex<Option<Telemetry>>>,
    wake: Waker,
    run_id: u64,
    paused: bool,
    speed: Speed,
    fault: Option<String>,
    analyzer: GaitAnalyzer,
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
}

/// How long the worker steps flat out before it looks at its channel and publishes.
const MAX_BATCH: Duration = Duration::from_millis(8);

impl WorkerState {
    fn new(
        robot: Robot,
        sim: Simulation,
        commands: Receiver<Command>,
        slot: Arc<Mutex<Option<Telemetry>>>,
        wake: Waker,
    ) -> Self {
        let analyzer = GaitAnalyzer::new(
            DEFAULT_TOLERANCE_RAD,
            robot.config.controller.contact_threshold_n,
        );
        let now = Instant::now();
        WorkerState {
            robot,
            sim,
            commands,
            slot,
            wake,
            run_id: 0,
            paused: false,
            speed: Speed::RealTime(1.0),
            fault: None,
            analyzer,
            history: std::collections::VecDeque::new(),
            pending: Vec::new(),
            notices: Vec::new(),
            schedule: (now, 0.0),
            rate_window: (now, 0),
            rates: (0.0, 0.0),
            tegotae: None,
        }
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
        self.schedule = (Instant::now(), self.sim.time_s());
    }

    /// Steps toward the schedule's time (at most [`MAX_BATCH`] of wall time); returns how long
    /// to wait before the next step is due, if it is not due now.
    fn advance(&mut self) -> Option<Duration> {
        let start = Instant::now();
        let dt = self.sim.dt_s();
        loop {
            if let Speed::RealTime(f) = self.speed {
                let due_s = self.schedule.1 + self.schedule.0.elapsed().as_secs_f64() * f;
                let ahead_s = self.sim.time_s() + dt - due_s;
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
                    if due_s - self.sim.time_s() > 0.25 * f {
                        self.restart_schedule();
                    }
                }
                return None;
            }
        }
    }

    fn step_once(&mut self) {
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.sim.step()));
        match result {
            Ok(Ok(s)) => {
                self.analyzer.push(&s);
                if self.history.len() == HISTORY_CAP {
                    self.history.pop_front();
                }
                self.history.push_back(s);
                self.pending.push(s);
            }
            Ok(Err(e)) => self.fault = Some(e.to_string()),
            Err(p) => self.fault = Some(format!("the simulation panicked: {}", panic_text(&p))),
        }
    }

    /// The Tegotae sliders' values, on the running rule if it is Tegotae.
    fn apply_tegotae(&mut self) {
        if let (Some(p), Controller::Tegotae(c)) = (self.tegotae, self.sim.controller_mut()) {
            c.set_tegotae_params(p);
        }
    }

    fn reset(&mut self) {
        let params = self.sim.params();
        match Simulation::new(&self.robot, params) {
            Ok(sim) => {
                self.sim = sim;
                self.fault = None;
                self.apply_tegotae();
            }
            Err(e) => self.fault = Some(e.to_string()),
        }
        self.run_id += 1;
        self.analyzer = GaitAnalyzer::new(
            DEFAULT_TOLERANCE_RAD,
            self.robot.config.controller.contact_threshold_n,
        );
        self.history.clear();
        self.pending.clear();
        self.restart_schedule();
    }

    fn handle(&mut self, c: Command) {
        match c {
            Command::SetParams(p) => {
                if p.validate().is_ok() {
                    self.sim.set_params(p);
                }
            }
            Command::Pause => self.paused = true,
            Command::Resume => {
                self.paused = false;
                self.restart_schedule();
            }
            Command::Step => {
                if self.fault.is_none() {
                    self.step_once();
                }
            }
            Command::Reset => self.reset(),
            Command::LoadRobot(robot) => {
                self.robot = *robot;
                self.tegotae = None;
                self.reset();
            }
            Command::SetTegotae(p) => {
                if p.validate().is_ok() {
                    self.tegotae = Some(p);
                    self.apply_tegotae();
                }
            }
            Command::SetSpeed(s) => {
                self.speed = s;
                self.restart_schedule();
            }
            Command::ExportCsv(path) => {
                let msg = match self.export(&path) {
                    Ok(rows) if self.sim.step_index() > rows => format!(
                        "wrote {} ({rows} rows: the last {:.0} s of the run)",
                        path.display(),
                        rows as f64 * self.sim.dt_s()
                    ),
                    Ok(rows) => format!("wrote {} ({rows} rows)", path.display()),
                    Err(e) => format!("export failed: {e}"),
                };
                self.notices.push(msg);
            }
            Command::Probe(f) => {
                let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| f(&mut self.sim)));
                if let Err(p) = r {
                    self.fault = Some(format!("the simulation panicked: {}", panic_text(&p)));
                }
            }
        }
        // Every command is answered by fresh telemetry, even while paused.
        self.publish();
    }

    fn export(&self, path: &std::path::Path) -> Result<u64, crate::output::OutputError> {
        let mut w = RunCsvWriter::create(path, DEFAULT_TOLERANCE_RAD)?;
        for s in &self.history {
            w.write(s)?;
        }
        w.flush()?;
        Ok(w.rows())
    }

    fn current_gait(&self) -> CurrentGait {
        CurrentGait::of(&self.analyzer)
    }

    fn publish(&mut self) {
        let now = Instant::now();
        let window = now.duration_since(self.rate_window.0).as_secs_f64();
        if window >= 0.5 {
            let steps = self.sim.step_index() - self.rate_window.1;
            let sps = steps as f64 / window;
            self.rates = (sps * self.sim.dt_s(), sps);
            self.rate_window = (now, self.sim.step_index());
        }
        let status = match (&self.fault, self.paused) {
            (Some(f), _) => Status::Faulted(f.clone()),
            (None, true) => Status::Paused,
            (None, false) => Status::Running,
        };
        let Ok(mut slot) = self.slot.lock() else {
            return;
        };
        let mut samples = std::mem::take(&mut self.pending);
        let mut notices = std::mem::take(&mut self.notices);
        if let Some(old) = slot.take()
            && old.run_id == self.run_id
        {
            // The UI has not looked since: keep what it has not seen.
            let mut kept = old.samples;
            kept.append(&mut samples);
            let excess = kept.len().saturating_sub(MAX_PENDING_SAMPLES);
            kept.drain(..excess);
            samples = kept;
            let mut n = old.notices;
            n.append(&mut notices);
            notices = n;
        }
        *slot = Some(Telemetry {
            run_id: self.run_id,
            snapshot: self.sim.snapshot(),
            samples,
            params: self.sim.params(),
            status,
            speed: self.speed,
            real_time_factor: if self.running() { self.rates.0 } else { 0.0 },
            steps_per_s: if self.running() { self.rates.1 } else { 0.0 },
            gait: self.current_gait(),
            notices,
        });
        drop(slot);
        (self.wake)();
    }
}

fn panic_text(p: &Box<dyn std::any::Any + Send>) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}
