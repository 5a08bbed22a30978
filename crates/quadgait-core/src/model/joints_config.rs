//! `physics.joints` and the impulse joints' softness: how the eight servo joints are put into
//! rapier (issue 28, item 5). Re-exported from [`super::config`].

use serde::Deserialize;

/// How the robot's links are joined in the physics (`physics.joints`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointModel {
    /// A reduced-coordinate tree (rapier's multibody): the joints hold exactly by construction,
    /// only the servo axes are coordinates. The default: its gaits are the ones the project's
    /// convergence checks and MuJoCo (also reduced coordinates) measured (docs/reproduction.md).
    #[default]
    Multibody,
    /// Nine free rigid bodies joined by constraints (rapier's impulse joints), solved with the
    /// contacts by the same iterations: maximal coordinates, as the paper's engine, CoppeliaSim,
    /// builds a robot from its shapes and joints (section 3: "the simulator CoppeliaSim").
    /// The joints give where the solve has not converged; how much is stated by
    /// `physics.joint_natural_frequency_hz` and `physics.joint_damping_ratio`.
    Impulse,
}

impl JointModel {
    /// The key's value as written in a config file.
    pub fn name(self) -> &'static str {
        match self {
            JointModel::Multibody => "multibody",
            JointModel::Impulse => "impulse",
        }
    }
}

/// rapier's default softness of a joint's locked axes (`SpringCoefficients::joint_defaults`):
/// 10⁶ Hz, i.e. as rigid as the step allows.
pub const RAPIER_JOINT_NATURAL_FREQUENCY_HZ: f64 = 1.0e6;

/// rapier's default damping ratio of a joint's locked axes.
pub const RAPIER_JOINT_DAMPING_RATIO: f64 = 1.0;

pub(in crate::model) fn default_joint_natural_frequency_hz() -> f64 {
    RAPIER_JOINT_NATURAL_FREQUENCY_HZ
}

pub(in crate::model) fn default_joint_damping_ratio() -> f64 {
    RAPIER_JOINT_DAMPING_RATIO
}
