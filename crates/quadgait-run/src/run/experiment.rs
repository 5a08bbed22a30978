//! One condition, run headless: a simulation stepped for a duration, every sample handed to the
//! analyzer and to an optional sink (the run CSV). `quadgait run`, the sweep and the benchmarks
//! all go through [`run_condition`], so they measure the same thing. A run may carry a schedule
//! of [`ParamChange`]s — the app's sliders, scripted — applied through the same
//! [`Simulation::set_params`] the app's worker calls.

use std::sync::atomic::{AtomicBool, Ordering};

use quadgait_core::analysis::GaitAnalyzer;
use quadgait_core::controller::GaitParams;
use quadgait_core::model::{ConfigError, Robot};

use crate::output::OutputError;
pub use crate::run::script::ParamChange;
use crate::run::script::{RunEvent, Script};
use crate::run::session::Session;
use quadgait_core::sim::{SimError, Simulation, StepSample};

/// How a condition ended.
#[derive(Debug)]
pub enum Ending {
    /// Ran the whole duration.
    Completed,
    /// Stopped early on request (Ctrl-C); what was computed is kept.
    Interrupted,
    /// The simulation diverged.
    Diverged(SimError),
    /// The sink failed (e.g. the disk is full).
    SinkFailed(OutputError),
}

/// The result of one condition.
#[derive(Debug)]
pub struct ConditionResult {
    /// The parameters it started with.
    pub params: GaitParams,
    /// The scripted events that were applied, in order (empty for a plain condition).
    pub events: Vec<RunEvent>,
    /// The analysis of every step that ran (the warm start's included).
    pub analyzer: GaitAnalyzer,
    /// Steps taken (the warm start's included).
    pub steps: u64,
    /// Of them, the warm start's: not handed to the sink.
    pub warm_start_steps: u64,
    /// The time step they were taken with.
    pub dt_s: f64,
    /// How it ended.
    pub ending: Ending,
    /// The robot's mass and gravity, for the cost of transport.
    pub weight: RobotWeight,
}

/// What the cost of transport divides by: the robot's mass under its gravity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotWeight {
    /// The robot's total mass as the engine has it.
    pub mass_kg: f64,
    /// Gravity.
    pub gravity_m_s2: f64,
}

impl ConditionResult {
    /// Simulated time covered by the steps taken.
    pub fn simulated_s(&self) -> f64 {
        self.steps as f64 * self.dt_s
    }

    /// The parameter changes that were applied.
    pub fn changes(&self) -> impl Iterator<Item = &ParamChange> {
        self.events.iter().filter_map(|e| match e {
            RunEvent::Change(c) => Some(c),
            RunEvent::Push(_) => None,
        })
    }

    /// Whether the rule's premise held and what the gait cost ([`quadgait_core::analysis::premise`]).
    pub fn premise(&self) -> quadgait_core::analysis::premise::Premise {
        self.analyzer
            .premise(self.weight.mass_kg, self.weight.gravity_m_s2)
    }

    /// The pushes that were applied.
    pub fn pushes(&self) -> impl Iterator<Item = &quadgait_core::sim::Push> {
        self.events.iter().filter_map(|e| match e {
            RunEvent::Push(p) => Some(p),
            RunEvent::Change(_) => None,
        })
    }
}

/// Runs `params` on `robot` for `duration_s` of simulated time, feeding every sample to `sink`.
/// Checks `stop` once per step.
pub fn run_condition(
    robot: &Robot,
    params: GaitParams,
    duration_s: f64,
    stop: &AtomicBool,
    sink: impl FnMut(&StepSample) -> Result<(), OutputError>,
) -> Result<ConditionResult, ConfigError> {
    run_condition_scheduled(robot, params, &Script::default(), duration_s, stop, sink)
}

/// [`run_condition`] with a script: its warm start first (analysed, not sunk), then
/// `duration_s` more, its events applied at their times (a change at or after the end never
/// applies).
pub fn run_condition_scheduled(
    robot: &Robot,
    params: GaitParams,
    script: &Script,
    duration_s: f64,
    stop: &AtomicBool,
    sink: impl FnMut(&StepSample) -> Result<(), OutputError>,
) -> Result<ConditionResult, ConfigError> {
    let session = Session::start(robot, params, script.clone())?;
    Ok(step_and_analyse(session, duration_s, stop, sink))
}

/// Steps an existing simulation for `duration_s` more, analysing and sinking every sample.
pub fn run_simulation(
    sim: Simulation,
    duration_s: f64,
    contact_threshold_n: f64,
    stop: &AtomicBool,
    sink: impl FnMut(&StepSample) -> Result<(), OutputError>,
) -> ConditionResult {
    let session = Session::new(sim, Script::default(), contact_threshold_n);
    step_and_analyse(session, duration_s, stop, sink)
}

/// Steps `session` through its warm start (analysed, not sunk) and `duration_s` more, handing
/// every later sample to `sink`, until the end, a stop, a divergence or a failed sink.
fn step_and_analyse(
    mut session: Session,
    duration_s: f64,
    stop: &AtomicBool,
    mut sink: impl FnMut(&StepSample) -> Result<(), OutputError>,
) -> ConditionResult {
    let sim = session.sim();
    let params = sim.params();
    let dt_s = sim.dt_s();
    let weight = RobotWeight {
        mass_kg: sim.robot_mass_kg(),
        gravity_m_s2: sim.gravity_m_s2(),
    };
    let warm_start_steps = session.warm_start_steps();
    let steps_total = warm_start_steps + (duration_s / dt_s).round() as u64;
    let mut steps = 0;
    let mut ending = Ending::Completed;
    while steps < steps_total {
        if stop.load(Ordering::Relaxed) {
            ending = Ending::Interrupted;
            break;
        }
        match session.step() {
            Ok(sample) => {
                if steps >= warm_start_steps
                    && let Err(e) = sink(&sample)
                {
                    ending = Ending::SinkFailed(e);
                    break;
                }
            }
            Err(e) => {
                ending = Ending::Diverged(e);
                break;
            }
        }
        steps += 1;
    }
    let (analyzer, events) = session.finish();
    ConditionResult {
        params,
        events,
        analyzer,
        steps,
        warm_start_steps: warm_start_steps.min(steps),
        dt_s,
        ending,
        weight,
    }
}
