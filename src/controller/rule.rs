//! Which gait rule runs: `controller.kind` names it, [`Controller`] is it — one interface for
//! the simulation, the app and the export, whichever rule the config chose.

use super::{GaitController, GaitParams, JointAngles, PaperController, Phase, TegotaeController};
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

    fn rule(&self) -> &dyn GaitController {
        match self {
            Controller::Paper(c) => c,
            Controller::Tegotae(c) => c,
        }
    }

    fn rule_mut(&mut self) -> &mut dyn GaitController {
        match self {
            Controller::Paper(c) => c,
            Controller::Tegotae(c) => c,
        }
    }
}

impl GaitController for Controller {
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
