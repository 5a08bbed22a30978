//! The paper's rule (section 3.2, Eq. 5–6): each time leg i's actuation period T'_i has elapsed,
//! its joints rotate by θ' toward the next target point, and T'_i = T1 + N_i·σ' is recomputed
//! from that leg's toe force. All periods are 0 at start, so every leg moves at once.

use super::{GaitParams, GaitRule, JointAngles, Phase, Trajectory};
use crate::model::config::{JointStepping, RobotConfig, TimingMode};
use crate::model::{ConfigError, Leg};

/// Guards the carry-over loop when T' is shorter than the time step (only for T1 < dt).
const MAX_ACTUATIONS_PER_STEP: usize = 64;

/// Slack when comparing the clock with a due time, against rounding in `n · dt`.
const TIME_EPS_S: f64 = 1e-9;

/// One leg's state under the rule.
#[derive(Clone, Debug, PartialEq)]
pub struct LegRule {
    trajectory: Trajectory,
    /// The commanded joint angles (the servo set-points).
    command: JointAngles,
    /// Index of the target point the leg is heading to.
    target: usize,
    /// When the next actuation is due.
    next_due_s: f64,
    /// The last period computed, T'_i.
    period_s: f64,
    /// Actuations so far.
    actuations: u64,
}

impl LegRule {
    fn new(trajectory: Trajectory, lag_cycles: f64) -> Self {
        let start = trajectory.mid_stance;
        let (target, command) = if lag_cycles == 0.0 {
            (
                trajectory.next_index(start),
                trajectory.points[start].joints,
            )
        } else {
            trajectory.locate(Phase::MID_STANCE.rad() - std::f64::consts::TAU * lag_cycles)
        };
        LegRule {
            command,
            target,
            trajectory,
            next_due_s: 0.0,
            period_s: 0.0,
            actuations: 0,
        }
    }

    /// One actuation: move the joints by θ' toward the next target point.
    fn step_joints(&mut self, theta_rad: f64, stepping: JointStepping) {
        match stepping {
            JointStepping::Proportional => {
                // The longer way moves θ'; any θ' left after reaching a point continues toward
                // the next one, so the mean rate is exactly θ'/T' (Eq. 6).
                let mut budget = theta_rad;
                for _ in 0..self.trajectory.len() + 1 {
                    let goal = self.trajectory.points[self.target].joints;
                    let dh = goal.hip_rad - self.command.hip_rad;
                    let dk = goal.knee_rad - self.command.knee_rad;
                    let way = dh.abs().max(dk.abs());
                    if way <= budget {
                        self.command = goal;
                        budget -= way;
                        self.target = self.trajectory.next_index(self.target);
                        if budget <= 0.0 {
                            break;
                        }
                    } else {
                        let f = budget / way;
                        self.command.hip_rad += dh * f;
                        self.command.knee_rad += dk * f;
                        break;
                    }
                }
            }
            JointStepping::Literal => {
                let goal = self.trajectory.points[self.target].joints;
                let toward = |from: f64, to: f64| from + (to - from).clamp(-theta_rad, theta_rad);
                self.command.hip_rad = toward(self.command.hip_rad, goal.hip_rad);
                self.command.knee_rad = toward(self.command.knee_rad, goal.knee_rad);
                if self.command == goal {
                    self.target = self.trajectory.next_index(self.target);
                }
            }
        }
        self.actuations += 1;
    }

    /// Phase from progress along the current segment (interpolated between target points).
    pub fn phase(&self) -> Phase {
        let to = self.target;
        let from = (to + self.trajectory.len() - 1) % self.trajectory.len();
        let a = self.trajectory.points[from].joints;
        let b = self.trajectory.points[to].joints;
        let seg = (b.hip_rad - a.hip_rad)
            .abs()
            .max((b.knee_rad - a.knee_rad).abs());
        let rem = (b.hip_rad - self.command.hip_rad)
            .abs()
            .max((b.knee_rad - self.command.knee_rad).abs());
        let progress = if seg > 0.0 {
            (1.0 - rem / seg).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let phi0 = self.trajectory.points[from].phase_rad;
        let phi1 = self.trajectory.phase_at_end(to);
        Phase::wrap(phi0 + (phi1 - phi0) * progress)
    }

    /// The commanded joint angles (the servo set-points).
    pub fn command(&self) -> JointAngles {
        self.command
    }

    /// Index of the target point the leg is heading to.
    pub fn target_index(&self) -> usize {
        self.target
    }

    /// The last computed actuation period T'_i.
    pub fn period_s(&self) -> f64 {
        self.period_s
    }

    /// Number of actuations so far.
    pub fn actuations(&self) -> u64 {
        self.actuations
    }

    /// The leg's trajectory.
    pub fn trajectory(&self) -> &Trajectory {
        &self.trajectory
    }
}

/// The paper's decoupled, load-dependent rule for four legs.
#[derive(Clone, Debug)]
pub struct PaperController {
    params: GaitParams,
    timing: TimingMode,
    stepping: JointStepping,
    legs: [LegRule; 4],
}

impl PaperController {
    /// The rule for a robot configuration, every leg at mid-stance, every period 0.
    pub fn new(config: &RobotConfig, params: GaitParams) -> Result<Self, ConfigError> {
        let lag = config.controller.start_phase_lag_cycles;
        let legs = [
            LegRule::new(Trajectory::of(config, Leg::LF)?, lag[0]),
            LegRule::new(Trajectory::of(config, Leg::LH)?, lag[1]),
            LegRule::new(Trajectory::of(config, Leg::RF)?, lag[2]),
            LegRule::new(Trajectory::of(config, Leg::RH)?, lag[3]),
        ];
        Ok(PaperController {
            params,
            timing: config.controller.timing,
            stepping: config.trajectory.joint_stepping,
            legs,
        })
    }

    /// One leg's state.
    pub fn leg(&self, leg: Leg) -> &LegRule {
        &self.legs[leg.index()]
    }
}

impl GaitRule for PaperController {
    fn actuate(&mut self, t_s: f64, normal_forces_n: [f64; 4]) {
        let theta_rad = self.params.theta_deg.to_radians();
        for (rule, force_n) in self.legs.iter_mut().zip(normal_forces_n) {
            for _ in 0..MAX_ACTUATIONS_PER_STEP {
                if t_s + TIME_EPS_S < rule.next_due_s {
                    break;
                }
                rule.step_joints(theta_rad, self.stepping);
                // Eq. 5, with this leg's own force only.
                rule.period_s = self.params.period_s(force_n);
                rule.next_due_s = match self.timing {
                    TimingMode::CarryOver => rule.next_due_s + rule.period_s,
                    TimingMode::RoundUp => t_s + rule.period_s,
                };
            }
        }
    }

    fn joint_targets(&self) -> [JointAngles; 4] {
        [0, 1, 2, 3].map(|i| self.legs[i].command)
    }

    fn phases(&self) -> [Phase; 4] {
        [0, 1, 2, 3].map(|i| self.legs[i].phase())
    }

    fn set_params(&mut self, params: GaitParams) {
        self.params = params;
    }

    fn params(&self) -> GaitParams {
        self.params
    }
}
