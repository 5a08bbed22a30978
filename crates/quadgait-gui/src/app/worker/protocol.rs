//! What the UI and the worker say to each other: the [`Command`]s the UI sends, the
//! [`Telemetry`] the worker publishes, and the speeds on offer.

use std::path::PathBuf;

use glam::DVec3;
use quadgait_core::analysis::{CurrentGait, Cycle};
use quadgait_core::controller::GaitParams;
use quadgait_core::controller::tegotae::TegotaeParams;
use quadgait_core::model::Robot;

use quadgait_core::sim::{Push, Simulation, Snapshot, StepSample};
use quadgait_run::run::provenance::Provenance;
use quadgait_run::run::script::{RunEvent, Script};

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
    /// What the panels ask of the running simulation.
    Sim(SimCommand),
    /// A new run: on `robot` (the export's sidecar records it as `provenance`), with `params`, run
    /// by `script` (its warm start simulated before the next telemetry).
    LoadRobot {
        /// The robot.
        robot: Box<Robot>,
        /// What the export records of it.
        provenance: Box<Provenance>,
        /// The rule's parameters.
        params: GaitParams,
        /// Events and warm start.
        script: Script,
    },
    /// Write the run so far as CSV (the `quadgait run` schema); the result comes back as a notice.
    ExportCsv(PathBuf),
    /// Run a closure on the simulation (tests inject faults this way).
    Probe(Probe),
}

/// What the panels ask of the running simulation: an `Action::Sim` of the UI, passed to the
/// worker as it is.
#[derive(Clone, Debug, PartialEq)]
pub enum SimCommand {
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
    /// New ω, σ for a running Tegotae rule (ignored by the paper's rule); kept across resets.
    SetTegotae(TegotaeParams),
    /// Change the speed.
    SetSpeed(Speed),
    /// Push the body now (the push's own `at_s` is replaced by the simulation's time).
    Push(Push),
    /// Grab the robot where this ray (from the camera through the mouse) first hits it.
    Grab(Ray),
    /// Pull the grabbed point toward this ray, at the depth it was grabbed at.
    DragTo(Ray),
    /// Let go.
    Release,
    /// Run at `Speed::Max` until the gait is maintained, then return to the speed asked for.
    FastForward,
    /// Go back to this step of the run (a kept keyframe's `step_index`): re-simulate from the
    /// start with the run's inputs before it, pause there, and go on from there on resume.
    ResumeFrom(u64),
}

/// A ray in the world: a camera's line of sight through a pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where it starts, metres.
    pub origin_m: DVec3,
    /// Its direction (any length).
    pub direction: DVec3,
}

/// How a worker starts.
#[derive(Clone, Debug)]
pub struct WorkerStart {
    /// Paused (after the warm start).
    pub paused: bool,
    /// The speed.
    pub speed: Speed,
    /// Scripted events and the warm start, simulated before the first publish (`--warm-start-s`).
    pub script: Script,
    /// What the CSV export's sidecar records of the robot (its resolved config and meshes);
    /// the worker adds the parameters and what happened.
    pub provenance: Provenance,
}

impl Default for WorkerStart {
    fn default() -> Self {
        WorkerStart {
            paused: false,
            speed: Speed::RealTime(1.0),
            script: Script::default(),
            provenance: Provenance::new("app run"),
        }
    }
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
    /// LF cycles completed since the UI last took them, classified (the gait band).
    pub cycles: Vec<Cycle>,
    /// What happened since the UI last took them: slider moves and pushes (the plots' marks).
    pub events: Vec<RunEvent>,
    /// Running at `Speed::Max` until the gait is maintained.
    pub fast_forward: bool,
    /// Render snapshots every [`super::KEYFRAME_STEPS`] steps since the UI last took them: what
    /// the scrub shows.
    pub keyframes: Vec<Snapshot>,
}
