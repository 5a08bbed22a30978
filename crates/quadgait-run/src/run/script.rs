//! What happens to a run besides stepping: the slider moves ([`ParamChange`], `--change`) and the
//! pushes ([`Push`], `--push`), each at a time, and a warm start. One [`RunEvent`] type carries
//! them everywhere: `run`'s and `capture`'s scripts, the app's log of what the presenter did, the
//! run CSV's sidecar (in the flags' own syntax, so `plot` reads them back) and the plots' marks.

use quadgait_core::controller::GaitParams;
use quadgait_core::model::input::Malformed;
use quadgait_core::sim::{Push, Simulation};

/// One thing that happened to a run at a moment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RunEvent {
    /// θ', T1 and/or σ' changed (a slider, `--change`).
    Change(ParamChange),
    /// The body was pushed (the push button, `--push`).
    Push(Push),
}

impl RunEvent {
    /// When it happened, seconds of simulated time.
    pub fn at_s(&self) -> f64 {
        match self {
            RunEvent::Change(c) => c.at_s,
            RunEvent::Push(p) => p.at_s,
        }
    }

    /// A short label for a plot mark: "θ′ 1.50°", "push 0.30 N·s".
    pub fn label(&self) -> String {
        match self {
            RunEvent::Change(c) => c.short_label(),
            RunEvent::Push(p) => format!("push {:.2} N·s", p.impulse_ns().length()),
        }
    }

    /// The event in its flag's syntax (`--change 300:theta_deg=1.5`, `--push 100:3,0,0:0.1`),
    /// which [`RunEvent::parse`] reads back exactly.
    pub fn to_arg(&self) -> String {
        match self {
            RunEvent::Change(c) => c.to_arg(),
            RunEvent::Push(p) => p.to_arg(),
        }
    }

    /// Reads what [`RunEvent::to_arg`] wrote, given which kind it is (`"change"` or `"push"`).
    pub fn parse(kind: &str, arg: &str) -> Result<Self, Malformed> {
        match kind {
            "change" => ParamChange::parse(arg).map(RunEvent::Change),
            "push" => Push::parse(arg).map(RunEvent::Push),
            other => Err(Malformed(format!("unknown event kind '{other}'"))),
        }
    }

    /// `"change"` or `"push"`: the sidecar's key.
    pub fn kind(&self) -> &'static str {
        match self {
            RunEvent::Change(_) => "change",
            RunEvent::Push(_) => "push",
        }
    }

    /// The one-line description the run summary prints.
    pub fn describe(&self) -> String {
        match self {
            RunEvent::Change(c) => c.describe(),
            RunEvent::Push(p) => p.describe(),
        }
    }
}

/// Each event kind and the sidecar key that lists its events.
const SIDECAR_KEYS: [(&str, &str); 2] = [("change", "changes"), ("push", "pushes")];

/// A run's script: its events (any order) and how long to simulate before recording starts.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Script {
    /// Changes and pushes.
    pub events: Vec<RunEvent>,
    /// Simulated seconds run before the first recorded step (`--warm-start-s`): the run starts
    /// in the gait it has formed by then. Events before it still apply.
    pub warm_start_s: f64,
}

impl Script {
    /// A script of changes only.
    pub fn changes(changes: &[ParamChange]) -> Self {
        Script {
            events: changes.iter().copied().map(RunEvent::Change).collect(),
            warm_start_s: 0.0,
        }
    }

    /// The events in time order, each with the step before which it applies: the first step
    /// that starts at or after its time.
    pub fn cursor(&self, dt_s: f64) -> ScriptCursor {
        let mut due: Vec<(u64, RunEvent)> = self
            .events
            .iter()
            .map(|e| (start_step(e.at_s(), dt_s), *e))
            .collect();
        due.sort_by_key(|(step, _)| *step);
        ScriptCursor { due, next: 0 }
    }

    /// The first two pushes that overlap on the step grid of `dt_s` (the later starts on or
    /// before the earlier's last step), if any: the simulation holds one push at a time, so the
    /// later would cut the earlier short and every report of the earlier would overstate it.
    pub fn overlapping_pushes(&self, dt_s: f64) -> Option<(Push, Push)> {
        let mut pushes: Vec<(u64, Push)> = self
            .events
            .iter()
            .filter_map(|e| match e {
                RunEvent::Push(p) => Some((start_step(p.at_s, dt_s), *p)),
                RunEvent::Change(_) => None,
            })
            .collect();
        pushes.sort_by_key(|(step, _)| *step);
        pushes.windows(2).find_map(|w| {
            let ((a_step, a), (b_step, b)) = (w[0], w[1]);
            (b_step < a_step + a.steps(dt_s).max(1)).then_some((a, b))
        })
    }

    /// The events as the sidecar records them: `change = [...]`, `push = [...]` in the flags'
    /// syntax, and the warm start.
    pub fn write_into(&self, p: &mut crate::run::provenance::Provenance) {
        for (kind, key) in SIDECAR_KEYS {
            let args: Vec<String> = self
                .events
                .iter()
                .filter(|e| e.kind() == kind)
                .map(RunEvent::to_arg)
                .collect();
            p.set(key, args);
        }
        p.set("warm_start_s", self.warm_start_s);
    }

    /// The events a sidecar recorded (see [`Script::record`]); unreadable entries are skipped.
    pub fn events_of(settings: &toml::Table) -> Vec<RunEvent> {
        let mut events = Vec::new();
        for (kind, key) in SIDECAR_KEYS {
            let Some(toml::Value::Array(args)) = settings.get(key) else {
                continue;
            };
            events.extend(
                args.iter()
                    .filter_map(|a| a.as_str())
                    .filter_map(|a| RunEvent::parse(kind, a).ok()),
            );
        }
        events.sort_by(|a, b| a.at_s().total_cmp(&b.at_s()));
        events
    }
}

/// The step before which an event at `at_s` applies: the first that starts at or after it.
fn start_step(at_s: f64, dt_s: f64) -> u64 {
    ((at_s / dt_s) - 1e-9).ceil().max(0.0) as u64
}

/// Walks a script's events as a simulation steps.
#[derive(Clone, Debug)]
pub struct ScriptCursor {
    due: Vec<(u64, RunEvent)>,
    next: usize,
}

impl ScriptCursor {
    /// Applies to `sim` every event due before its next step, returning them as applied: on
    /// the step grid, a push at the step it starts on for its whole steps, so every report
    /// (the summary, the plot's marks) says what the physics got rather than what was asked.
    pub fn apply_due(&mut self, sim: &mut Simulation) -> Vec<RunEvent> {
        let step = sim.step_index();
        let mut applied = Vec::new();
        while let Some(&(at_step, event)) = self.due.get(self.next) {
            if at_step > step {
                break;
            }
            let event = match event {
                RunEvent::Push(p) => RunEvent::Push(p.on_grid(step, sim.dt_s())),
                RunEvent::Change(c) => RunEvent::Change(ParamChange {
                    at_s: step as f64 * sim.dt_s(),
                    ..c
                }),
            };
            apply(sim, &event);
            applied.push(event);
            self.next += 1;
        }
        applied
    }
}

/// What an event does to a running simulation: a change through the same
/// [`Simulation::set_params`] the app's sliders use, a push through [`Simulation::start_push`].
pub fn apply(sim: &mut Simulation, event: &RunEvent) {
    match event {
        RunEvent::Change(c) => {
            let params = c.apply(sim.params());
            sim.set_params(params);
        }
        RunEvent::Push(p) => sim.start_push(p),
    }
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
