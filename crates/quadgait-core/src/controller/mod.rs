//! The gait rule: what each leg's joints should do, from that leg's own toe force alone.
//!
//! Nothing here reads another leg, a phase difference, or the physics engine: the rule gets the
//! time and the four sensed normal forces (each leg's controller uses only its own) and returns
//! joint targets. Gaits are not programmed anywhere; they emerge in `sim` (paper, section 4).

pub mod kinematics;
pub mod paper;
pub mod rule;
pub mod tegotae;
pub mod trajectory;

pub use kinematics::{JointAngles, LegGeometry};
pub use paper::PaperController;
pub use rule::{Controller, RuleDescription, RuleParam, RuleValues, rule_param};
pub use tegotae::{TegotaeController, TegotaeParams};
pub use trajectory::{TargetPoint, Trajectory};

use std::f64::consts::TAU;

/// The paper's three parameters, in the paper's units (section 3.2, 4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaitParams {
    /// θ': joint rotation per actuation, degrees (paper sweeps 0.20–1.70).
    pub theta_deg: f64,
    /// T1: actuation period at zero load, milliseconds (paper: 20).
    pub t1_ms: f64,
    /// σ': extra period per newton of toe force, ms/N (paper: 8.0).
    pub sigma_ms_per_n: f64,
}

impl GaitParams {
    /// The paper's walk condition: θ' = 0.99°, T1 = 20 ms, σ' = 8.0 (Fig. 10).
    pub const PAPER_WALK: GaitParams = GaitParams {
        theta_deg: 0.99,
        t1_ms: 20.0,
        sigma_ms_per_n: 8.0,
    };

    /// The paper's trot condition: θ' = 1.09° (Fig. 11).
    pub const PAPER_TROT: GaitParams = GaitParams {
        theta_deg: 1.09,
        t1_ms: 20.0,
        sigma_ms_per_n: 8.0,
    };

    /// θ' in the walk band of the one-iteration variant's reproduced Fig. 12
    /// (`assets/robot-one-iteration.toml`: walk from ≈ 66 s; docs/reproduction.md); the default
    /// robot (converged) trots there, after a few hundred seconds.
    pub const LOW_BAND_THETA_DEG: f64 = 0.38;

    /// θ' in the one-iteration variant's trot band, where the default robot's trot forms within
    /// ≈ 7 s and holds (352 cycles in 600 s).
    pub const HIGH_BAND_THETA_DEG: f64 = 1.40;

    /// Actuation period T' = T1 + N·σ' (Eq. 5), seconds, for toe force `normal_force_n`.
    pub fn period_s(&self, normal_force_n: f64) -> f64 {
        (self.t1_ms + normal_force_n.max(0.0) * self.sigma_ms_per_n) * 1e-3
    }

    /// Unloaded joint angular velocity ω0 = θ'/T1 (Eq. 6 with N = 0), deg/s: Fig. 12's x axis.
    pub fn omega0_deg_s(&self) -> f64 {
        self.theta_deg / (self.t1_ms * 1e-3)
    }

    /// Checks the ranges in which the rule is meaningful ([`rule::PAPER_RULE`]); the message
    /// names the parameter. The CLI's flag parsers check with the same descriptions.
    pub fn validate(&self) -> Result<(), rule::OutOfRange> {
        RuleValues::check(self)
    }
}

impl Default for GaitParams {
    fn default() -> Self {
        GaitParams::PAPER_WALK
    }
}

/// A leg's phase φ in [0, 2π): swing 0 ≤ φ < π, stance π ≤ φ < 2π, 3π/2 mid-stance.
#[derive(Clone, Copy, Debug, Default, PartialEq, PartialOrd)]
pub struct Phase(pub f64);

impl Phase {
    /// Mid-stance, where every leg starts (section 4).
    pub const MID_STANCE: Phase = Phase(1.5 * std::f64::consts::PI);

    /// Wraps any angle into [0, 2π).
    pub fn wrap(rad: f64) -> Phase {
        let r = rad.rem_euclid(TAU);
        Phase(if r >= TAU { 0.0 } else { r })
    }

    /// Radians.
    pub fn rad(self) -> f64 {
        self.0
    }

    /// In the swing half of the cycle?
    pub fn is_swing(self) -> bool {
        self.0 < std::f64::consts::PI
    }
}

/// A gait rule: the one interface the simulation calls each step (sense → joint targets).
pub trait GaitRule: Send {
    /// Runs the rule at time `t_s` with the toe normal forces sensed this step (leg order LF, LH,
    /// RF, RH). Each leg's rule may use only its own entry.
    fn actuate(&mut self, t_s: f64, normal_forces_n: [f64; 4]);
    /// Commanded joint angles of every leg.
    fn joint_targets(&self) -> [JointAngles; 4];
    /// Phase of every leg.
    fn phases(&self) -> [Phase; 4];
    /// Changes the rule's parameters while it runs.
    fn set_params(&mut self, params: GaitParams);
    /// The rule's parameters.
    fn params(&self) -> GaitParams;
}
