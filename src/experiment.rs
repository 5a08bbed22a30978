//! One condition, run headless: a simulation stepped for a duration, every sample handed to the
//! analyzer and to an optional sink (the run CSV). `quadgait run`, the sweep and the benchmarks
//! all go through [`run_condition`], so they measure the same thing.

use std::sync::atomic::{AtomicBool, Ordering};

use crate::analysis::{DEFAULT_TOLERANCE_RAD, GaitAnalyzer};
use crate::controller::GaitParams;
use crate::model::{ConfigError, Robot};

use crate::sim::{SimError, Simulation, StepSample};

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
    SinkFailed(String),
}

/// The result of one condition.
#[derive(Debug)]
pub struct ConditionResult {
    /// The parameters it ran with.
    pub params: GaitParams,
    /// The analysis of every step that ran.
    pub analyzer: GaitAnalyzer,
    /// Steps taken.
    pub steps: u64,
    /// The time step they were taken with.
    pub dt_s: f64,
    /// How it ended.
    pub ending: Ending,
}

impl ConditionResult {
    /// Simulated time covered by the steps taken.
    pub fn simulated_s(&self) -> f64 {
        self.steps as f64 * self.dt_s
    }
}

/// Runs `params` on `robot` for `duration_s` of simulated time, feeding every sample to `sink`.
/// Checks `stop` once per step.
pub fn run_condition(
    robot: &Robot,
    params: GaitParams,
    duration_s: f64,
    stop: &AtomicBool,
    sink: impl FnMut(&StepSample) -> Result<(), String>,
) -> Result<ConditionResult, ConfigError> {
    let sim = Simulation::new(robot, params)?;
    Ok(run_simulation(
        sim,
        duration_s,
        robot.config.controller.contact_threshold_n,
        stop,
        sink,
    ))
}

/// Steps an existing simulation for `duration_s` more, analysing and sinking every sample.
pub fn run_simulation(
    mut sim: Simulation,
    duration_s: f64,
    contact_threshold_n: f64,
    stop: &AtomicBool,
    mut sink: impl FnMut(&StepSample) -> Result<(), String>,
) -> ConditionResult {
    let params = sim.params();
    let dt_s = sim.dt_s();
    let mut analyzer = GaitAnalyzer::new(DEFAULT_TOLERANCE_RAD, contact_threshold_n);
    let steps_total = (duration_s / sim.dt_s()).round() as u64;
    let mut steps = 0;
    let mut ending = Ending::Completed;
    while steps < steps_total {
        if stop.load(Ordering::Relaxed) {
            ending = Ending::Interrupted;
            break;
        }
        match sim.step() {
            Ok(sample) => {
                analyzer.push(&sample);
                if let Err(e) = sink(&sample) {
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
    ConditionResult {
        params,
        analyzer,
        steps,
        dt_s,
        ending,
    }
}
