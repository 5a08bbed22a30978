//! The panel of the gait rule that runs: the paper's θ′, T1, σ′ (Eq. 5–6) or Tegotae's ω, σ
//! (dφ/dt = ω − σ·N·cos φ), never the sliders of a rule that is not running; the condition
//! buttons and the robot buttons.

use super::{Action, Restart, UiState};
use crate::app::worker::SimCommand;
use quadgait_core::controller::{GaitParams, RuleValues};
use quadgait_core::model::RobotConfig;
use quadgait_core::model::config::ControllerKind;

impl UiState {
    /// The running rule's sliders, then the robot buttons.
    pub(super) fn rule_controls(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        match self.rule {
            ControllerKind::Paper => self.paper_controls(ui, actions),
            ControllerKind::Tegotae => self.tegotae_controls(ui, actions),
        }
        robot_buttons(ui, actions, &mut self.robot_path);
    }

    fn paper_controls(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let dragging = rule_sliders(ui, &mut self.params);
        ui.label(format!(
            "unloaded ω0 = θ′/T1 = {:.1} deg/s",
            self.params.omega0_deg_s()
        ));
        ui.horizontal(|ui| {
            for (label, condition, params) in [
                ("paper: walk 0.99°", "walk", GaitParams::PAPER_WALK),
                ("trot 1.09°", "trot", GaitParams::PAPER_TROT),
            ] {
                let what = format!(
                    "the paper's {condition} condition (Fig. 12: θ′ = {:.2}°); on this body:",
                    params.theta_deg
                );
                let hint = super::presets::tooltip(&what, params.theta_deg);
                if ui.button(label).on_hover_text(hint).clicked() {
                    self.params = params;
                }
            }
        });
        ui.horizontal_wrapped(|ui| {
            for demo in DEMOS {
                let hint = super::presets::tooltip(demo.hint, demo.theta_deg);
                if ui.button(demo.label).on_hover_text(hint).clicked() {
                    self.params = GaitParams {
                        theta_deg: demo.theta_deg,
                        ..GaitParams::PAPER_WALK
                    };
                    actions.push(Action::Restart(Restart {
                        robot: (demo.robot)(),
                        params: Some(self.params),
                        warm_start_s: demo.warm_start_s,
                    }));
                }
            }
        });
        let restarting = actions.iter().any(|a| matches!(a, Action::Restart(_)));
        if restarting {
            self.params_sent = self.params;
        } else if self.params != self.params_sent && !dragging && self.params.validate().is_ok() {
            actions.push(Action::Sim(SimCommand::SetParams(self.params)));
            self.params_sent = self.params;
        }
    }

    fn tegotae_controls(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let dragging = rule_sliders(ui, &mut self.tegotae);
        ui.label(format!(
            "unloaded: one cycle in {:.2} s (Owaki & Ishiguro's Tegotae rule)",
            std::f64::consts::TAU / self.tegotae.omega_rad_s
        ));
        if self.tegotae != self.tegotae_sent && !dragging && self.tegotae.validate().is_ok() {
            actions.push(Action::Sim(SimCommand::SetTegotae(self.tegotae)));
            self.tegotae_sent = self.tegotae;
        }
    }
}

/// A condition the app can open in with its gait already held: a robot, θ' (the paper's T1 and
/// σ'), and the warm start after which the gait is maintained (docs/reproduction.md).
struct Demo {
    label: &'static str,
    hint: &'static str,
    robot: fn() -> std::path::PathBuf,
    theta_deg: f64,
    warm_start_s: f64,
}

/// The two demos: the walk that exists on the one-iteration variant (from ≈ 66 s at 0.38°) and
/// the default robot's converged trot (from ≈ 7 s at 1.40°).
const DEMOS: [Demo; 2] = [
    Demo {
        label: "walk, held (1-it. robot 0.38°)",
        hint: "restart on assets/robot-one-iteration.toml at 0.38°, 120 s simulated first (its \
               walk exists only at rapier's one-iteration solve):",
        robot: RobotConfig::one_iteration_path,
        theta_deg: GaitParams::LOW_BAND_THETA_DEG,
        warm_start_s: 120.0,
    },
    Demo {
        label: "trot, held (1.40°)",
        hint: "restart on the default robot at 1.40°, 60 s simulated first (its converged trot):",
        robot: RobotConfig::default_path,
        theta_deg: GaitParams::HIGH_BAND_THETA_DEG,
        warm_start_s: 60.0,
    },
];

/// Restart on the default robot or on the one-iteration variant.
/// The rule's heading and one slider per parameter of its description, in its units. Returns
/// whether a slider is being dragged: the change is sent once, when it is let go, so a drag is
/// one change in the run's record and one mark on the plots, not one per frame.
fn rule_sliders(ui: &mut egui::Ui, values: &mut impl RuleValues) -> bool {
    let rule = values.description();
    ui.heading(format!("Rule {}", rule.equation));
    let mut dragging = false;
    for p in rule.params {
        let Some(v) = values.value_mut(p.key) else {
            continue;
        };
        let mut slider = egui::Slider::new(v, p.slider.clone())
            .step_by(p.slider_step)
            .text(format!("{} ({})", p.label, p.unit));
        if let Some(decimals) = p.slider_decimals {
            slider = slider.fixed_decimals(decimals);
        }
        dragging |= ui.add(slider).dragged();
    }
    dragging
}

/// The shipped robots by name (`assets/robot*.toml`, compiled into the binary).
pub fn shipped_robots() -> Vec<&'static str> {
    quadgait_core::model::assets::SHIPPED
        .iter()
        .map(|(name, _)| *name)
        .filter(|n| n.starts_with("robot") && n.ends_with(".toml"))
        .collect()
}

/// Restart on a shipped robot picked by name, or on a TOML file given by its path.
fn robot_buttons(ui: &mut egui::Ui, actions: &mut Vec<Action>, robot_path: &mut String) {
    let restart = |robot: std::path::PathBuf| {
        Action::Restart(Restart {
            robot,
            params: None,
            warm_start_s: 0.0,
        })
    };
    ui.horizontal(|ui| {
        if ui
            .button("default robot")
            .on_hover_text("assets/robot.toml: 4 solver iterations; trots, never walks")
            .clicked()
        {
            actions.push(restart(RobotConfig::default_path()));
        }
        if ui
            .button("1-iteration robot")
            .on_hover_text(
                "assets/robot-one-iteration.toml: its walk exists only at rapier's \
                 one-iteration solve; not converged",
            )
            .clicked()
        {
            actions.push(restart(RobotConfig::one_iteration_path()));
        }
    });
    ui.horizontal(|ui| {
        egui::ComboBox::from_id_salt("robot picker")
            .selected_text("shipped robot…")
            .show_ui(ui, |ui| {
                for name in shipped_robots() {
                    if ui.selectable_label(false, name).clicked() {
                        let dir = quadgait_core::model::assets::shipped_dir();
                        actions.push(restart(dir.join(name)));
                    }
                }
            })
            .response
            .on_hover_text("restart on one of the robots shipped in assets/ (docs/cli.md lists what each shows)");
    });
    ui.horizontal(|ui| {
        let field = egui::TextEdit::singleline(robot_path)
            .hint_text("or a robot TOML path")
            .desired_width(200.0);
        let edited = ui.add(field);
        let enter = edited.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        if (ui.button("open").clicked() || enter) && !robot_path.trim().is_empty() {
            actions.push(restart(std::path::PathBuf::from(robot_path.trim())));
        }
    });
}
