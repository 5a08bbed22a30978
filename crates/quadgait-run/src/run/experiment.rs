//! One condition, run headless: a simulation stepped for a duration, every sample handed to the
//! analyzer and to an optional sink (the run CSV). `quadgait run`, the sweep and the benchmarks
//! all go through [`run_condition`], so they measure the same thing. A run may carry a schedule
//! of [`ParamChange`]s — the app's sliders, scripted — applied through the same
//! [`Simulation::set_params`] the app's worker calls.

use std::sync::atomic::{AtomicBool, Ordering};

use quadgait_core::analysis::GaitAnalyzer;
use quadgait_core::controller::GaitParams;
use quadgait_core::model::input::Malformed;
use quadgait_core::model::{ConfigError, Robot};

use crate::output::OutputError;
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

/// A change of θ', T1 and/or σ' at a time into a run: what moving a slider in the app does, so a
/// headless run can ask whether a running gait turns into another when θ' is raised or lowered.
/// Like the slider, it takes effect at each leg's next actuation (section 3.2's rule reads the
/// parameters only when it steps).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamChange {
    /// Simulated time of the change, seconds from the start.
    pub at_s: f64,
    /// New θ', degrees, if it changes.
    pub theta_deg: Option<f64>,
    /// New T1, milliseconds, if it changes.
    pub t1_ms: Option<f64>,
    /// New σ', ms/N, if it changes.
    pub sigma_ms_per_n: Option<f64>,
}

impl ParamChange {
    /// `params` with this change applied.
    pub fn apply(&self, params: GaitParams) -> GaitParams {
        GaitParams {
            theta_deg: self.theta_deg.unwrap_or(params.theta_deg),
            t1_ms: self.t1_ms.unwrap_or(params.t1_ms),
            sigma_ms_per_n: self.sigma_ms_per_n.unwrap_or(params.sigma_ms_per_n),
        }
    }

    /// Parses `AT_S:KEY=VALUE[,KEY=VALUE…]`, keys `theta_deg`, `t1_ms`, `sigma` (the flags'
    /// names), e.g. `300:theta_deg=1.5` or `120:t1_ms=25,sigma=10`. Each value is checked against
    /// [`GaitParams::validate`]'s ranges.
    pub fn parse(s: &str) -> Result<Self, Malformed> {
        let form = "expected AT_S:KEY=VALUE[,KEY=VALUE...] with keys theta_deg, t1_ms, sigma, \
                    e.g. 300:theta_deg=1.5";
        let (at, rest) = s
            .split_once(':')
            .ok_or_else(|| Malformed(format!("'{s}': {form}")))?;
        let at_s: f64 = at
            .trim()
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite() && *v >= 0.0)
            .ok_or_else(|| Malformed(format!("'{at}' is not a time >= 0 in seconds ({form})")))?;
        let mut change = ParamChange {
            at_s,
            theta_deg: None,
            t1_ms: None,
            sigma_ms_per_n: None,
        };
        for item in rest.split(',') {
            let (key, value) = item
                .split_once('=')
                .ok_or_else(|| Malformed(format!("'{item}': {form}")))?;
            let value: f64 = value
                .trim()
                .parse()
                .ok()
                .filter(|v: &f64| v.is_finite())
                .ok_or_else(|| Malformed(format!("'{value}' is not a number (in '{s}')")))?;
            let slot = match key.trim() {
                "theta_deg" => &mut change.theta_deg,
                "t1_ms" => &mut change.t1_ms,
                "sigma" => &mut change.sigma_ms_per_n,
                other => {
                    return Err(Malformed(format!(
                        "unknown key '{other}' in '{s}' (keys: theta_deg, t1_ms, sigma)"
                    )));
                }
            };
            if slot.replace(value).is_some() {
                return Err(Malformed(format!("'{}' given twice in '{s}'", key.trim())));
            }
        }
        // The ranges (and their messages) are GaitParams' own, as for the flags.
        change
            .apply(GaitParams::PAPER_WALK)
            .validate()
            .map_err(|e| Malformed(format!("{e} (in '{s}')")))?;
        Ok(change)
    }

    /// The change in `--change`'s syntax, read back exactly by [`ParamChange::parse`].
    pub fn to_arg(&self) -> String {
        let mut parts = Vec::new();
        for (key, v) in [
            ("theta_deg", self.theta_deg),
            ("t1_ms", self.t1_ms),
            ("sigma", self.sigma_ms_per_n),
        ] {
            if let Some(v) = v {
                parts.push(format!("{key}={v}"));
            }
        }
        format!("{}:{}", self.at_s, parts.join(","))
    }

    /// A plot mark's label: "θ′ 1.50°", "T1 25 ms", "σ′ 10".
    pub fn short_label(&self) -> String {
        let mut parts = Vec::new();
        if let Some(v) = self.theta_deg {
            parts.push(format!("θ′ {v:.2}°"));
        }
        if let Some(v) = self.t1_ms {
            parts.push(format!("T1 {v} ms"));
        }
        if let Some(v) = self.sigma_ms_per_n {
            parts.push(format!("σ′ {v}"));
        }
        parts.join(", ")
    }

    /// "at 300.0 s: theta' = 1.50 deg" (only what changes).
    pub fn describe(&self) -> String {
        let mut parts = Vec::new();
        if let Some(v) = self.theta_deg {
            parts.push(format!("theta' = {v:.2} deg"));
        }
        if let Some(v) = self.t1_ms {
            parts.push(format!("T1 = {v} ms"));
        }
        if let Some(v) = self.sigma_ms_per_n {
            parts.push(format!("sigma' = {v} ms/N"));
        }
        format!("at {:.1} s: {}", self.at_s, parts.join(", "))
    }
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
