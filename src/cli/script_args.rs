//! The flags that script a run — `--change`, `--push`, `--warm-start-s` — shared by `run`,
//! `capture` and the app, and the checks that refuse a script that could never act.

use clap::Args;
use quadgait_core::model::input::Malformed;

use quadgait_core::controller::GaitParams;
use quadgait_core::model::Robot;
use quadgait_core::model::config::ControllerKind;
use quadgait_core::sim::Push;
use quadgait_run::run::experiment::ParamChange;
use quadgait_run::run::script::{RunEvent, Script};

/// What happens to the run besides stepping.
#[derive(Debug, Args, Clone, Default)]
pub struct ScriptArgs {
    /// Change parameters during the run, as the app's sliders do: AT_S:KEY=VALUE[,KEY=VALUE...],
    /// keys theta_deg, t1_ms, sigma (e.g. `--change 300:theta_deg=1.5`); repeatable.
    #[arg(long = "change", value_name = "AT_S:KEY=VALUE", value_parser = ParamChange::parse)]
    pub changes: Vec<ParamChange>,
    /// Push the body: AT_S:FX,FY,FZ[:DURATION_S], newtons on its centre of mass for DURATION_S
    /// (default 0.1 s), x forward, y left, z up (e.g. `--push 100:3,0,0`); repeatable. Recorded
    /// in the CSV's ext_f*_n columns; the summary says what the gait did after each.
    #[arg(long = "push", value_name = "AT_S:FX,FY,FZ", value_parser = Push::parse, allow_hyphen_values = true)]
    pub pushes: Vec<Push>,
    /// Simulate this many seconds before recording (or, in the app, before the first frame), so
    /// the run starts in the gait formed by then; times stay on the simulation's clock.
    #[arg(long, default_value_t = 0.0, value_parser = parse_warm_start_s)]
    pub warm_start_s: f64,
}

fn parse_warm_start_s(s: &str) -> Result<f64, Malformed> {
    s.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| (0.0..=1.0e6).contains(v))
        .ok_or_else(|| Malformed(format!("warm start must be 0 to 1e6 seconds, got {s:?}")))
}

impl ScriptArgs {
    /// The script these flags describe.
    pub fn script(&self) -> Script {
        let mut script = Script::changes(&self.changes);
        script
            .events
            .extend(self.pushes.iter().copied().map(RunEvent::Push));
        script.warm_start_s = self.warm_start_s;
        script
    }

    /// Why this script cannot run on `robot` until `end_s` (the simulation's clock), if it
    /// cannot: a change for a rule that is not running, or an event too late to act.
    pub fn problem(&self, robot: &Robot, params: GaitParams, end_s: f64) -> Option<String> {
        if !self.changes.is_empty() && robot.config.controller.kind != ControllerKind::Paper {
            return Some(
                "--change sets the paper rule's theta', T1, sigma'; this robot runs tegotae".into(),
            );
        }
        if let Some(early) = self.pushes.iter().find(|p| p.at_s < self.warm_start_s) {
            return Some(format!(
                "--push at {} s is inside the warm start (0 to {} s), which is not recorded; \
                 push at or after {} s",
                early.at_s, self.warm_start_s, self.warm_start_s
            ));
        }
        let dt_s = robot.config.physics.dt_ms * 1e-3;
        if let Some((a, b)) = self.script().overlapping_pushes(dt_s) {
            return Some(format!(
                "--push at {} s starts before the push at {} s ends ({} s later): the later \
                 would cut it short; give pushes that do not overlap",
                b.at_s, a.at_s, a.duration_s
            ));
        }
        if let Some(late) = self.pushes.iter().find(|p| p.at_s >= end_s) {
            return Some(format!(
                "--push at {} s is not before the end of the run ({end_s} s)",
                late.at_s
            ));
        }
        if let Some(late) = self.changes.iter().find(|c| c.at_s >= end_s) {
            return Some(format!(
                "--change at {} s is not before the end of the run ({end_s} s)",
                late.at_s
            ));
        }
        // A change acts at each leg's next actuation, at most one longest period T' = T1 + N·σ'
        // later (N: the whole robot's weight on one toe); a change later than that never acts.
        let weight_n = robot.config.total_mass_kg() * robot.config.physics.gravity_m_s2;
        self.changes.iter().find_map(|c| {
            let longest_s = params
                .period_s(weight_n)
                .max(c.apply(params).period_s(weight_n));
            (c.at_s + longest_s > end_s).then(|| {
                format!(
                    "--change at {} s may never act: a leg steps only every T' (up to {:.0} ms \
                     here), so a change must come at least that long before the end ({end_s} s)",
                    c.at_s,
                    longest_s * 1e3,
                )
            })
        })
    }
}
