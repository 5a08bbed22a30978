//! One run being stepped: the simulation, where it is in its script, the analyser watching it
//! and the events applied so far. Every way of running the robot — `run_condition` (run, sweep,
//! bench), the app's worker thread and `capture` — steps through a [`Session`], so each applies
//! the script's events, steps and analyses in the same order.

use quadgait_core::analysis::{DEFAULT_TOLERANCE_RAD, GaitAnalyzer};
use quadgait_core::controller::GaitParams;
use quadgait_core::model::{ConfigError, Robot};
use quadgait_core::sim::{SimError, Simulation, StepSample};

use crate::run::script::{RunEvent, Script, ScriptCursor};

/// A simulation with its script and analysis, stepped one control step at a time.
pub struct Session {
    sim: Simulation,
    script: Script,
    cursor: ScriptCursor,
    analyzer: GaitAnalyzer,
    contact_threshold_n: f64,
    events: Vec<RunEvent>,
}

impl Session {
    /// `params` on `robot` from the start, with `script`'s events to apply.
    pub fn start(robot: &Robot, params: GaitParams, script: Script) -> Result<Self, ConfigError> {
        let sim = Simulation::new(robot, params)?;
        Ok(Session::new(
            sim,
            script,
            robot.config.controller.contact_threshold_n,
        ))
    }

    /// An existing simulation with `script` (its times on the simulation's clock) and an
    /// analyser counting a toe as touching above `contact_threshold_n`.
    pub fn new(sim: Simulation, script: Script, contact_threshold_n: f64) -> Self {
        let cursor = script.cursor(sim.dt_s());
        Session {
            sim,
            script,
            cursor,
            analyzer: GaitAnalyzer::new(DEFAULT_TOLERANCE_RAD, contact_threshold_n),
            contact_threshold_n,
            events: Vec::new(),
        }
    }

    /// Applies the script's events due before the next step, takes the step and analyses it.
    pub fn step(&mut self) -> Result<StepSample, SimError> {
        self.events.extend(self.cursor.apply_due(&mut self.sim));
        let sample = self.sim.step()?;
        self.analyzer.push(&sample);
        Ok(sample)
    }

    /// How many steps the script's warm start takes.
    pub fn warm_start_steps(&self) -> u64 {
        (self.script.warm_start_s / self.sim.dt_s()).round() as u64
    }

    /// Steps through what is left of the warm start, handing each sample to `on_sample`.
    pub fn warm_start(&mut self, mut on_sample: impl FnMut(&StepSample)) -> Result<(), SimError> {
        while self.sim.step_index() < self.warm_start_steps() {
            on_sample(&self.step()?);
        }
        Ok(())
    }

    /// Starts again: the script from its beginning, a fresh analysis, no events, on `sim` where
    /// one is given (the same robot anew, other parameters), else on the simulation as it is
    /// (one that could not be rebuilt, shown as it failed).
    pub fn reset(&mut self, sim: Option<Simulation>) {
        if let Some(sim) = sim {
            self.sim = sim;
        }
        self.cursor = self.script.cursor(self.sim.dt_s());
        self.analyzer = GaitAnalyzer::new(DEFAULT_TOLERANCE_RAD, self.contact_threshold_n);
        self.events.clear();
    }

    /// Replaces the script (kept by later resets); its events apply from the current step on.
    pub fn set_script(&mut self, script: Script) {
        self.cursor = script.cursor(self.sim.dt_s());
        self.script = script;
    }

    /// Records an event applied outside the script (the app's sliders and push button).
    pub fn add_event(&mut self, event: RunEvent) {
        self.events.push(event);
    }

    /// The simulation.
    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    /// The simulation, to act on between steps (parameters, pushes, the drag spring).
    pub fn sim_mut(&mut self) -> &mut Simulation {
        &mut self.sim
    }

    /// The script.
    pub fn script(&self) -> &Script {
        &self.script
    }

    /// The analysis of every step taken.
    pub fn analyzer(&self) -> &GaitAnalyzer {
        &self.analyzer
    }

    /// Every event applied, in order: the script's and those added.
    pub fn events(&self) -> &[RunEvent] {
        &self.events
    }

    /// The analysis and the events, once the run is over.
    pub fn finish(self) -> (GaitAnalyzer, Vec<RunEvent>) {
        (self.analyzer, self.events)
    }
}
