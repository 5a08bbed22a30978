//! Which gait rule runs: `controller.kind` names it, [`Controller`] is it — one interface for
//! the simulation, the app and the export, whichever rule the config chose.

pub use crate::model::input::OutOfRange;
use std::ops::RangeInclusive;

use super::{
    GaitParams, GaitRule, JointAngles, PaperController, Phase, TegotaeController, TegotaeParams,
};
use crate::model::ConfigError;
use crate::model::config::ControllerKind;

/// The gait rule a simulation runs, chosen by `controller.kind`: one interface, either rule.
#[derive(Clone, Debug)]
pub enum Controller {
    /// The paper's rule, T' = T1 + N·σ' (Takei et al., Eq. 5–6).
    Paper(PaperController),
    /// Owaki & Ishiguro's Tegotae oscillators, dφ/dt = ω − σ·N·cos φ.
    Tegotae(TegotaeController),
}

impl Controller {
    /// The rule `config.controller.kind` names, built for `config`.
    pub fn of(config: &crate::model::RobotConfig, params: GaitParams) -> Result<Self, ConfigError> {
        Ok(match config.controller.kind {
            ControllerKind::Paper => Controller::Paper(PaperController::new(config, params)?),
            ControllerKind::Tegotae => Controller::Tegotae(TegotaeController::new(config, params)?),
        })
    }

    /// Which rule this is.
    pub fn kind(&self) -> ControllerKind {
        match self {
            Controller::Paper(_) => ControllerKind::Paper,
            Controller::Tegotae(_) => ControllerKind::Tegotae,
        }
    }

    fn rule(&self) -> &dyn GaitRule {
        match self {
            Controller::Paper(c) => c,
            Controller::Tegotae(c) => c,
        }
    }

    fn rule_mut(&mut self) -> &mut dyn GaitRule {
        match self {
            Controller::Paper(c) => c,
            Controller::Tegotae(c) => c,
        }
    }
}

impl GaitRule for Controller {
    fn actuate(&mut self, t_s: f64, normal_forces_n: [f64; 4]) {
        self.rule_mut().actuate(t_s, normal_forces_n);
    }

    fn joint_targets(&self) -> [JointAngles; 4] {
        self.rule().joint_targets()
    }

    fn phases(&self) -> [Phase; 4] {
        self.rule().phases()
    }

    fn set_params(&mut self, params: GaitParams) {
        self.rule_mut().set_params(params);
    }

    fn params(&self) -> GaitParams {
        self.rule().params()
    }
}

/// One parameter of a gait rule as every layer shows and checks it: the app's slider, the CLI's
/// flag and `--change`/`--param` keys, the sweep's table column and the report.
#[derive(Clone, Debug)]
pub struct RuleParam {
    /// Key in sweeps (`--param`), schedules (`--change`) and table columns.
    pub key: &'static str,
    /// Other spellings accepted for the key.
    pub aliases: &'static [&'static str],
    /// Label on screen and in charts.
    pub label: &'static str,
    /// Plain-ASCII name for terminals and error lines.
    pub ascii: &'static str,
    /// Unit, as written after a value.
    pub unit: &'static str,
    /// Lowest value the rule accepts.
    pub min: f64,
    /// Whether `min` itself is accepted (`[min, max]`) or not (`(min, max]`).
    pub min_inclusive: bool,
    /// Highest value the rule accepts.
    pub max: f64,
    /// The app slider's range, the span worth exploring by hand.
    pub slider: RangeInclusive<f64>,
    /// The slider's step.
    pub slider_step: f64,
    /// Decimals the slider always shows (`None`: as many as the value needs).
    pub slider_decimals: Option<usize>,
    /// The robot-config key that holds the value, where the config does (Tegotae's `[tegotae]`);
    /// `None` for the paper's rule, whose values are flags ([`GaitParams`]).
    pub config_key: Option<&'static str>,
    /// Where the value comes from, for messages: "paper: 20".
    pub source: &'static str,
}

impl RuleParam {
    /// Whether the rule accepts `v` (finite and in range).
    pub fn accepts(&self, v: f64) -> bool {
        let above = if self.min_inclusive {
            v >= self.min
        } else {
            v > self.min
        };
        v.is_finite() && above && v <= self.max
    }

    /// The accepted range as text: "(0, 30]".
    pub fn range_text(&self) -> String {
        let open = if self.min_inclusive { '[' } else { '(' };
        format!("{open}{}, {}]", self.min, self.max)
    }

    /// `v`, or why the rule refuses it, naming the parameter and its range.
    pub fn check(&self, v: f64) -> Result<f64, OutOfRange> {
        if self.accepts(v) {
            Ok(v)
        } else {
            Err(OutOfRange {
                param: self.ascii,
                value: v,
                unit: self.unit,
                range: self.range_text(),
                basis: self.source,
            })
        }
    }

    /// Whether `key` names this parameter: its key, an alias, or the robot-config key that
    /// holds it (`tegotae.omega_rad_s` is `omega_rad_s`), so every spelling resolves to one name
    /// before anything is compared, swept or labelled.
    pub fn is_named(&self, key: &str) -> bool {
        self.key == key || self.aliases.contains(&key) || self.config_key == Some(key)
    }
}

/// A gait rule as the layers above the controller see it: its name, its equation and its
/// parameters. Adding a rule is its controller file plus one of these.
#[derive(Clone, Debug)]
pub struct RuleDescription {
    /// Which rule.
    pub kind: ControllerKind,
    /// Its equation, as the app's panel heads it.
    pub equation: &'static str,
    /// Where it comes from.
    pub source: &'static str,
    /// Its parameters, in the order the app shows them.
    pub params: &'static [RuleParam],
}

/// The paper's rule (Takei et al., Eq. 5–6): θ' per actuation, T' = T1 + N·σ'. The accepted
/// ranges are wide (the paper sweeps θ' 0.20–1.70°); the sliders span what is worth exploring.
pub static PAPER_RULE: RuleDescription = RuleDescription {
    kind: ControllerKind::Paper,
    equation: "T′ = T1 + N·σ′",
    source: "Takei et al., Eq. 5–6",
    params: &[
        RuleParam {
            key: "theta_deg",
            aliases: &[],
            label: "θ′",
            ascii: "theta'",
            unit: "deg",
            min: 0.0,
            min_inclusive: false,
            max: 30.0,
            slider: 0.20..=1.70,
            slider_step: 0.01,
            slider_decimals: Some(2),
            config_key: None,
            source: "the paper sweeps 0.20-1.70",
        },
        RuleParam {
            key: "t1_ms",
            aliases: &[],
            label: "T1",
            ascii: "T1",
            unit: "ms",
            // A period shorter than 0.1 ms is no period a servo or a 10 ms control clock can
            // show; values like 1e-300 were accepted and printed with 300 digits.
            min: 0.1,
            min_inclusive: true,
            max: 10_000.0,
            slider: 5.0..=60.0,
            slider_step: 0.5,
            slider_decimals: None,
            config_key: None,
            source: "paper: 20",
        },
        RuleParam {
            key: "sigma",
            aliases: &["sigma_ms_per_n"],
            label: "σ′",
            ascii: "sigma'",
            unit: "ms/N",
            min: 0.0,
            min_inclusive: true,
            max: 10_000.0,
            slider: 0.0..=30.0,
            slider_step: 0.1,
            slider_decimals: None,
            config_key: None,
            source: "paper: 8.0",
        },
    ],
};

/// Owaki & Ishiguro's Tegotae rule, dφ/dt = ω − σ·N·cos φ; its values live in `[tegotae]`. The ω
/// slider spans one cycle in 21 s to one in 0.6 s (the shipped 2.65 rad/s is the paper rule's
/// cadence at θ' = 0.99°); the σ slider reaches twice this robot's freezing limit (σ·N > ω stops
/// a loaded leg; N ≈ 2.45 N standing, so σ ≈ 1.1 rad/s/N at the shipped ω).
pub static TEGOTAE_RULE: RuleDescription = RuleDescription {
    kind: ControllerKind::Tegotae,
    equation: "dφ/dt = ω − σ·N·cos φ",
    source: "Owaki & Ishiguro's Tegotae rule",
    params: &[
        RuleParam {
            key: "omega_rad_s",
            aliases: &[],
            label: "ω",
            ascii: "omega",
            unit: "rad/s",
            min: 0.0,
            min_inclusive: false,
            max: 1000.0,
            slider: 0.3..=10.0,
            slider_step: 0.05,
            slider_decimals: None,
            config_key: Some("tegotae.omega_rad_s"),
            source: "shipped: 2.65",
        },
        RuleParam {
            key: "sigma_tegotae",
            aliases: &["sigma_rad_per_s_per_n"],
            label: "σ",
            ascii: "Tegotae sigma",
            unit: "rad/s/N",
            min: 0.0,
            min_inclusive: true,
            max: 1000.0,
            slider: 0.0..=3.0,
            slider_step: 0.01,
            slider_decimals: None,
            config_key: Some("tegotae.sigma_rad_per_s_per_n"),
            source: "shipped: 0.75",
        },
    ],
};

/// Every rule, in `controller.kind`'s order.
pub static RULES: [&RuleDescription; 2] = [&PAPER_RULE, &TEGOTAE_RULE];

impl RuleDescription {
    /// The parameter `key` names (or an alias does).
    pub fn param(&self, key: &str) -> Option<&RuleParam> {
        self.params.iter().find(|p| p.is_named(key))
    }
}

impl ControllerKind {
    /// This rule's description.
    pub fn description(self) -> &'static RuleDescription {
        match self {
            ControllerKind::Paper => &PAPER_RULE,
            ControllerKind::Tegotae => &TEGOTAE_RULE,
        }
    }
}

/// The rule parameter `key` names, in any rule.
pub fn rule_param(key: &str) -> Option<&'static RuleParam> {
    RULES.iter().find_map(|r| r.param(key))
}

/// A rule's parameter values, read and written by key, so the app's sliders and the checks walk
/// the rule's [`RuleDescription`] instead of naming its fields.
pub trait RuleValues {
    /// The rule these values are for.
    fn description(&self) -> &'static RuleDescription;

    /// The value of the parameter `key` names.
    fn value_mut(&mut self, key: &str) -> Option<&mut f64>;

    /// The value of the parameter `key` names.
    fn value(&self, key: &str) -> Option<f64>;

    /// Every value in its range, or the first refusal (naming the parameter).
    fn check(&self) -> Result<(), OutOfRange> {
        for p in self.description().params {
            p.check(self.value(p.key).unwrap_or(f64::NAN))?;
        }
        Ok(())
    }
}

impl RuleValues for GaitParams {
    fn description(&self) -> &'static RuleDescription {
        &PAPER_RULE
    }

    fn value_mut(&mut self, key: &str) -> Option<&mut f64> {
        match PAPER_RULE.param(key)?.key {
            "theta_deg" => Some(&mut self.theta_deg),
            "t1_ms" => Some(&mut self.t1_ms),
            "sigma" => Some(&mut self.sigma_ms_per_n),
            _ => None,
        }
    }

    fn value(&self, key: &str) -> Option<f64> {
        let mut copy = *self;
        copy.value_mut(key).map(|v| *v)
    }
}

impl RuleValues for TegotaeParams {
    fn description(&self) -> &'static RuleDescription {
        &TEGOTAE_RULE
    }

    fn value_mut(&mut self, key: &str) -> Option<&mut f64> {
        match TEGOTAE_RULE.param(key)?.key {
            "omega_rad_s" => Some(&mut self.omega_rad_s),
            "sigma_tegotae" => Some(&mut self.sigma_rad_per_s_per_n),
            _ => None,
        }
    }

    fn value(&self, key: &str) -> Option<f64> {
        let mut copy = *self;
        copy.value_mut(key).map(|v| *v)
    }
}
