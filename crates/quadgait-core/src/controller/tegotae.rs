//! A second gait rule on the same robot: Owaki & Ishiguro's decoupled phase oscillators with
//! "Tegotae" load feedback (Owaki, Kano, Nagasawa, Tero & Ishiguro, J. R. Soc. Interface
//! 10:20120669, 2013; Owaki & Ishiguro, Sci. Rep. 7:277, 2017; the phase equation of both):
//!
//! ```text
//! dφ_i/dt = ω − σ·N_i·cos φ_i
//! ```
//!
//! Owns each leg's phase oscillator, its toe target and the joint angles that reach it. Like the
//! paper's rule, leg i sees **only its own toe normal force N_i**: no coupling between the
//! oscillators, no other leg's force, no phase difference. Gaits, if any, emerge through the body.
//!
//! Phase convention (the paper rule's, see [`Phase`]): swing 0 ≤ φ < π (rear to front), stance
//! π ≤ φ < 2π (front to rear), 3π/2 mid-stance. With cos φ < 0 in early stance (π < φ < 3π/2) a
//! loaded leg speeds through it; with cos φ > 0 in late stance a loaded leg slows, and with
//! σ·N > ω it stops before lift-off until it is unloaded ("Tegotae": a leg that still carries
//! the body keeps carrying it). Cos φ > 0 in early swing too, but a swinging toe carries no load.
//! Beyond that stop (σ·N·cos φ > ω) the rate is negative and the phase runs back to it: that is
//! the equation, not clamped here. With the robot standing on four legs (≈ m·g/4 = 2.45 N each)
//! σ·2.45 N > ω therefore freezes every leg from the all-mid-stance start.
//!
//! The toe target in the leg plane (x forward, z up from the hip axis, toe-sphere centre):
//! `x = x_c − B·cos φ`, `z = z_ground + A·sin φ` in swing and `z = z_ground + A′·sin φ` in stance,
//! where x_c is the stance centre of `[trajectory]` (front or hind), `z_ground =
//! −(stance_height_mm − toe_radius_mm)` the paper trajectory's ground line, and A, A′, B come from
//! `[tegotae]`. So φ = 0 (lift-off) is at the rear, x_c − B, and φ = π (touchdown) at the front,
//! x_c + B, as in [`super::Trajectory`]. The joints follow by inverse kinematics every step.
//!
//! Integration: one explicit Euler step of the simulation's time step per call, as the original
//! work integrates the oscillators: `φ ← wrap(φ + Δt·(ω − σ·N·cos φ))`, with N the force sensed at
//! the start of the step.

use std::f64::consts::TAU;

use glam::DVec2;

use super::{GaitParams, GaitRule, JointAngles, LegGeometry, Phase};
use crate::model::config::{RobotConfig, TegotaeConfig};
use crate::model::{ConfigError, Leg};

/// Phases sampled around the cycle when checking at construction that the toe path is in reach.
const REACH_CHECK_SAMPLES: usize = 3600;

/// How far inside the workspace boundary a clamped target is put (relative to the reach limit),
/// so the inverse kinematics is well away from its singular, straight-leg solution.
const REACH_MARGIN: f64 = 1e-6;

/// The Tegotae rule's two parameters: ω and σ of dφ/dt = ω − σ·N·cos φ (Owaki & Ishiguro 2017).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TegotaeParams {
    /// ω: intrinsic angular velocity of every oscillator (an unloaded leg's phase rate), rad/s.
    pub omega_rad_s: f64,
    /// σ: gain of the leg's own toe normal force in the feedback term, rad/s per newton.
    pub sigma_rad_per_s_per_n: f64,
}

impl TegotaeParams {
    /// The parameters of a `[tegotae]` config section.
    pub fn of(config: &TegotaeConfig) -> Self {
        TegotaeParams {
            omega_rad_s: config.omega_rad_s,
            sigma_rad_per_s_per_n: config.sigma_rad_per_s_per_n,
        }
    }

    /// dφ/dt = ω − σ·N·cos φ for phase `phi_rad` and toe force `normal_force_n`
    /// (negative or non-finite readings count as no load).
    pub fn phase_rate_rad_s(&self, phi_rad: f64, normal_force_n: f64) -> f64 {
        let n = if normal_force_n.is_finite() {
            normal_force_n.max(0.0)
        } else {
            0.0
        };
        self.omega_rad_s - self.sigma_rad_per_s_per_n * n * phi_rad.cos()
    }

    /// Checks the ranges in which the rule is meaningful ([`super::rule::TEGOTAE_RULE`]); the
    /// message names the parameter.
    pub fn validate(&self) -> Result<(), super::rule::OutOfRange> {
        super::RuleValues::check(self)
    }
}

/// One leg's toe path as a function of phase, in the leg plane (metres, from the hip axis).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToePath {
    /// x_c: fore–aft stance centre.
    pub centre_x_m: f64,
    /// z_ground: height of the ground line (the toe centre when the toe just touches the floor).
    pub ground_z_m: f64,
    /// A: lift at mid-swing.
    pub swing_amplitude_m: f64,
    /// A′: depth at mid-stance below the ground line.
    pub stance_amplitude_m: f64,
    /// B: half stroke.
    pub half_stroke_m: f64,
}

impl ToePath {
    /// The path of `leg` under `config` (`[trajectory]` for the stance centre and ground line,
    /// `[tegotae]` for A, A′, B).
    pub fn of(config: &RobotConfig, leg: Leg) -> Self {
        let t = &config.trajectory;
        let g = &config.tegotae;
        let centre_mm = if leg.is_front() {
            t.stance_centre_front_mm
        } else {
            t.stance_centre_hind_mm
        };
        ToePath {
            centre_x_m: centre_mm * 1e-3,
            ground_z_m: -(t.stance_height_mm - config.leg.toe_radius_mm) * 1e-3,
            swing_amplitude_m: g.amplitude_swing_mm * 1e-3,
            stance_amplitude_m: g.amplitude_stance_mm * 1e-3,
            half_stroke_m: g.half_stroke_mm * 1e-3,
        }
    }

    /// The toe target at phase `phi_rad` (any angle; it is wrapped into [0, 2π)):
    /// `x = x_c − B·cos φ`; `z = z_ground + A·sin φ` in swing, `z_ground + A′·sin φ` in stance.
    pub fn target(&self, phi_rad: f64) -> DVec2 {
        let phi = Phase::wrap(phi_rad);
        let amplitude = if phi.is_swing() {
            self.swing_amplitude_m
        } else {
            self.stance_amplitude_m
        };
        let phi = phi.rad();
        DVec2::new(
            self.centre_x_m - self.half_stroke_m * phi.cos(),
            self.ground_z_m + amplitude * phi.sin(),
        )
    }
}

/// `toe`, moved along the line through the hip axis until `geometry` can reach it: pulled toward
/// the hip when it is beyond the straight leg, pushed away when it is closer than the folded leg
/// reaches (a point on the hip axis itself goes straight down). Reachable points are returned
/// unchanged.
pub fn reachable_toe(geometry: &LegGeometry, toe: DVec2) -> DVec2 {
    let max = (geometry.thigh_m + geometry.shank_m) * (1.0 - REACH_MARGIN);
    let min = (geometry.thigh_m - geometry.shank_m).abs() * (1.0 + REACH_MARGIN);
    let d = toe.length();
    if !d.is_finite() {
        return DVec2::new(0.0, -max);
    }
    if d > max {
        toe * (max / d)
    } else if d < min {
        if d > 0.0 {
            toe * (min / d)
        } else {
            DVec2::new(0.0, -min)
        }
    } else {
        toe
    }
}

/// One leg's oscillator and the joints it commands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TegotaeLeg {
    geometry: LegGeometry,
    path: ToePath,
    phase: Phase,
    command: JointAngles,
    /// Steps whose toe target was out of reach and had to be clamped.
    clamped_steps: u64,
}

impl TegotaeLeg {
    fn new(geometry: LegGeometry, path: ToePath, phase: Phase) -> Self {
        let mut leg = TegotaeLeg {
            geometry,
            path,
            phase,
            command: JointAngles::default(),
            clamped_steps: 0,
        };
        leg.solve();
        leg
    }

    /// The joints for the current phase; an unreachable target is clamped toward the hip (and
    /// counted), and if even that fails the previous command is kept.
    fn solve(&mut self) {
        let wanted = self.path.target(self.phase.rad());
        if let Some(q) = self.geometry.inverse(wanted) {
            self.command = q;
            return;
        }
        self.clamped_steps += 1;
        if let Some(q) = self.geometry.inverse(reachable_toe(&self.geometry, wanted)) {
            self.command = q;
        }
    }

    /// The leg's phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The commanded joint angles.
    pub fn command(&self) -> JointAngles {
        self.command
    }

    /// The toe target of the current phase (before any clamping).
    pub fn toe_target_m(&self) -> DVec2 {
        self.path.target(self.phase.rad())
    }

    /// The leg's toe path.
    pub fn path(&self) -> &ToePath {
        &self.path
    }

    /// The leg's link lengths and knee branch.
    pub fn geometry(&self) -> &LegGeometry {
        &self.geometry
    }

    /// How many times the toe target was out of reach and clamped (0 for any config that passed
    /// the construction check, up to sampling between the checked phases).
    pub fn clamped_steps(&self) -> u64 {
        self.clamped_steps
    }
}

/// Four decoupled Tegotae oscillators driving the robot's legs.
#[derive(Clone, Debug)]
pub struct TegotaeController {
    /// The paper rule's parameters, kept untouched for [`GaitRule::params`]; unused here.
    paper_params: GaitParams,
    params: TegotaeParams,
    dt_s: f64,
    legs: [TegotaeLeg; 4],
}

impl TegotaeController {
    /// The rule for a robot configuration: ω, σ, A, A′, B from `[tegotae]`, the stance centre and
    /// ground line from `[trajectory]`, the Euler step from `physics.dt_ms`, and each leg starting
    /// at φ = 3π/2 − 2π·`controller.start_phase_lag_cycles[i]` (all at mid-stance by default).
    /// `paper_params` is only stored. Fails when a toe target anywhere on the cycle is out of the
    /// leg's reach (the first such point is named) or the parameters are out of range.
    pub fn new(config: &RobotConfig, paper_params: GaitParams) -> Result<Self, ConfigError> {
        let params = TegotaeParams::of(&config.tegotae);
        params.validate()?;
        let lag = config.controller.start_phase_lag_cycles;
        let build = |leg: Leg| {
            let geometry = LegGeometry::of(config, leg);
            let path = ToePath::of(config, leg);
            for k in 0..REACH_CHECK_SAMPLES {
                let toe = path.target(TAU * k as f64 / REACH_CHECK_SAMPLES as f64);
                if geometry.inverse(toe).is_none() {
                    return Err(ConfigError::Unreachable {
                        x_mm: toe.x * 1e3,
                        z_mm: toe.y * 1e3,
                    });
                }
            }
            let start = Phase::wrap(Phase::MID_STANCE.rad() - TAU * lag[leg.index()]);
            Ok(TegotaeLeg::new(geometry, path, start))
        };
        let legs = [
            build(Leg::LF)?,
            build(Leg::LH)?,
            build(Leg::RF)?,
            build(Leg::RH)?,
        ];
        Ok(TegotaeController {
            paper_params,
            params,
            dt_s: config.physics.dt_ms * 1e-3,
            legs,
        })
    }

    /// The Tegotae parameters ω, σ.
    pub fn tegotae_params(&self) -> TegotaeParams {
        self.params
    }

    /// Changes ω, σ while the rule runs (the phases are kept).
    pub fn set_tegotae_params(&mut self, params: TegotaeParams) {
        self.params = params;
    }

    /// The Euler step, seconds (the simulation's time step).
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// One leg's state.
    pub fn leg(&self, leg: Leg) -> &TegotaeLeg {
        &self.legs[leg.index()]
    }

    /// Puts a leg at a phase (wrapped into [0, 2π)) and commands its joints there: for tests and
    /// for starting from a chosen pattern.
    pub fn set_phase(&mut self, leg: Leg, phi_rad: f64) {
        let l = &mut self.legs[leg.index()];
        l.phase = Phase::wrap(phi_rad);
        l.solve();
    }

    /// The phase one explicit Euler step after `phi_rad` under toe force `normal_force_n`:
    /// `wrap(φ + Δt·(ω − σ·N·cos φ))`.
    pub fn euler_step(&self, phi_rad: f64, normal_force_n: f64) -> Phase {
        Phase::wrap(phi_rad + self.dt_s * self.params.phase_rate_rad_s(phi_rad, normal_force_n))
    }
}

impl GaitRule for TegotaeController {
    /// One Euler step of Δt = `physics.dt_ms` per call (the simulation calls it once per step, at
    /// the step's start time `_t_s`), each leg with its own force only, then inverse kinematics.
    fn actuate(&mut self, _t_s: f64, normal_forces_n: [f64; 4]) {
        let (dt_s, params) = (self.dt_s, self.params);
        for (leg, force_n) in self.legs.iter_mut().zip(normal_forces_n) {
            let phi = leg.phase.rad();
            leg.phase = Phase::wrap(phi + dt_s * params.phase_rate_rad_s(phi, force_n));
            leg.solve();
        }
    }

    fn joint_targets(&self) -> [JointAngles; 4] {
        self.legs.map(|l| l.command)
    }

    fn phases(&self) -> [Phase; 4] {
        self.legs.map(|l| l.phase)
    }

    /// Stores the paper rule's parameters (θ', T1, σ'), which this rule does not use; see
    /// [`TegotaeController::set_tegotae_params`].
    fn set_params(&mut self, params: GaitParams) {
        self.paper_params = params;
    }

    /// The paper rule's parameters as last set (unused by this rule).
    fn params(&self) -> GaitParams {
        self.paper_params
    }
}
