//! The panel of the gait rule that runs: the paper's θ′, T1, σ′ (Eq. 5–6) or Tegotae's ω, σ
//! (dφ/dt = ω − σ·N·cos φ), never the sliders of a rule that is not running; the condition
//! buttons and the robot buttons.

use super::{Action, SIGMA_RANGE_MS_PER_N, T1_RANGE_MS, THETA_RANGE_DEG, UiState};
use crate::controller::GaitParams;
use crate::controller::tegotae::{OMEGA_RANGE_RAD_S, SIGMA_RANGE_RAD_PER_S_PER_N};
use crate::model::RobotConfig;
use crate::model::config::ControllerKind;

impl UiState {
    /// The running rule's sliders, then the robot buttons.
    pub(super) fn rule_controls(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        match self.rule {
            ControllerKind::Paper => self.paper_controls(ui, actions),
            ControllerKind::Tegotae => self.tegotae_controls(ui, actions),
        }
        robot_buttons(ui, actions);
    }

    fn paper_controls(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.heading("Rule T′ = T1 + N·σ′");
        let before = self.params;
        ui.add(
            egui::Slider::new(&mut self.params.theta_deg, THETA_RANGE_DEG)
                .step_by(0.01)
                .fixed_decimals(2)
                .text("θ′ (deg)"),
        );
        ui.add(
            egui::Slider::new(&mut self.params.t1_ms, T1_RANGE_MS)
                .step_by(0.5)
                .text("T1 (ms)"),
        );
        ui.add(
            egui::Slider::new(&mut self.params.sigma_ms_per_n, SIGMA_RANGE_MS_PER_N)
                .step_by(0.1)
                .text("σ′ (ms/N)"),
        );
        ui.label(format!(
            "unloaded ω0 = θ′/T1 = {:.1} deg/s",
            self.params.omega0_deg_s()
        ));
        ui.horizontal(|ui| {
            if ui.button("paper: walk 0.99°").clicked() {
                self.params = GaitParams::PAPER_WALK;
            }
            if ui.button("trot 1.09°").clicked() {
                self.params = GaitParams::PAPER_TROT;
            }
        });
        ui.horizontal(|ui| {
            let hint = "the one-iteration variant's walk and trot bands in its reproduced Fig. 12; \
                        the converged default robot trots at both (docs/reproduction.md)";
            let band = |theta_deg| GaitParams {
                theta_deg,
                ..GaitParams::PAPER_WALK
            };
            if ui
                .button("0.40° (1-it. walk)")
                .on_hover_text(hint)
                .clicked()
            {
                self.params = band(GaitParams::LOW_BAND_THETA_DEG);
            }
            if ui.button("1.50° (trot)").on_hover_text(hint).clicked() {
                self.params = band(GaitParams::HIGH_BAND_THETA_DEG);
            }
        });
        if self.params != before && self.params.validate().is_ok() {
            actions.push(Action::SetParams(self.params));
        }
    }

    fn tegotae_controls(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.heading("Rule dφ/dt = ω − σ·N·cos φ");
        let before = self.tegotae;
        ui.add(
            egui::Slider::new(&mut self.tegotae.omega_rad_s, OMEGA_RANGE_RAD_S)
                .step_by(0.05)
                .text("ω (rad/s)"),
        );
        ui.add(
            egui::Slider::new(
                &mut self.tegotae.sigma_rad_per_s_per_n,
                SIGMA_RANGE_RAD_PER_S_PER_N,
            )
            .step_by(0.01)
            .text("σ (rad/s/N)"),
        );
        ui.label(format!(
            "unloaded: one cycle in {:.2} s (Owaki & Ishiguro's Tegotae rule)",
            std::f64::consts::TAU / self.tegotae.omega_rad_s
        ));
        if self.tegotae != before && self.tegotae.validate().is_ok() {
            actions.push(Action::SetTegotae(self.tegotae));
        }
    }
}

/// Restart on the default robot or on the one-iteration variant.
fn robot_buttons(ui: &mut egui::Ui, actions: &mut Vec<Action>) {
    ui.horizontal(|ui| {
        if ui
            .button("default robot")
            .on_hover_text("assets/robot.toml: 4 solver iterations; trots, never walks")
            .clicked()
        {
            actions.push(Action::LoadRobot(RobotConfig::default_path()));
        }
        if ui
            .button("1-iteration robot")
            .on_hover_text(
                "assets/robot-one-iteration.toml: its walk exists only at rapier's \
                 one-iteration solve; not converged",
            )
            .clicked()
        {
            actions.push(Action::LoadRobot(RobotConfig::one_iteration_path()));
        }
    });
}
