//! `[servo]` of the robot config: how the position-controlled joints are simulated and their
//! constants (paper 2.1: servomotors; its simulator drives them as position-controlled joints).
//! Re-exported from [`super::config`].

use serde::Deserialize;

/// How the position servo is put into the physics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ServoModel {
    /// rapier's joint motor: a PD constraint solved with the contacts, torque-limited exactly.
    Motor,
    /// A joint spring and damper integrated implicitly in the multibody dynamics (no solver
    /// constraint); the torque limit clamps the spring's rest angle to within τ_max/k of the
    /// joint's angle at each step.
    Spring,
    /// The paper engine's position-controlled joint (CoppeliaSim): a P loop sets a target
    /// speed `P·(q* − q)/h`, clamped to `max_speed_rad_s`, which the engine's velocity motor
    /// reaches within the torque limit: statically stiff up to the limit, lagging in motion
    /// (time constant h/P). The loop runs before every physics step (see [`PositionLoop`]).
    PositionLoop,
}

/// The constants of [`ServoModel::PositionLoop`] (the `servo.loop_*` keys), each with its source.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionLoop {
    /// P: CoppeliaSim's default proportional gain of a joint's position control (0.1).
    pub p_gain: f64,
    /// h: the loop's time base, CoppeliaSim's default dynamics step (5 ms).
    pub step_ms: f64,
    /// The joint's maximum speed: the servo class's no-load speed, 0.17 s / 60° = 6.2 rad/s.
    pub max_speed_rad_s: f64,
    /// Gain of rapier's velocity motor (force-based, implicit). The engine's motor is a hard
    /// velocity constraint up to the torque limit; 10 N·m·s/rad gives the shank with its
    /// armature (≈ 0.0013 kg·m²) a velocity time constant of 0.13 ms, hard at a 10 ms step.
    pub velocity_gain_nms_per_rad: f64,
}

impl PositionLoop {
    /// The loop's gain P/h, 1/s: the inverse of its tracking time constant.
    pub fn rate_per_s(&self) -> f64 {
        self.p_gain / (self.step_ms * 1e-3)
    }

    /// The target speed for a position error, rad/s: `P·error/h` clamped to the maximum speed.
    pub fn target_speed_rad_s(&self, error_rad: f64) -> f64 {
        (self.rate_per_s() * error_rad).clamp(-self.max_speed_rad_s, self.max_speed_rad_s)
    }
}

pub(in crate::model) fn default_loop_p_gain() -> f64 {
    0.1
}
pub(in crate::model) fn default_loop_step_ms() -> f64 {
    5.0
}
pub(in crate::model) fn default_loop_max_speed_rad_s() -> f64 {
    6.2
}
pub(in crate::model) fn default_loop_velocity_gain() -> f64 {
    10.0
}

/// `[servo]`: position-controlled joints with a torque limit.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoConfig {
    /// How the servo is simulated.
    #[serde(default = "default_servo_model")]
    pub model: ServoModel,
    /// Proportional gain.
    pub stiffness_nm_per_rad: f64,
    /// Derivative gain.
    pub damping_nms_per_rad: f64,
    /// Torque limit.
    pub max_torque_nm: f64,
    /// Reflected rotor inertia added to each joint.
    pub armature_kgm2: f64,
    /// The motor's no-load speed: the torque it can give falls linearly from `max_torque_nm`
    /// at rest to zero at this joint speed (a DC motor's torque–speed line). `inf`: no limit.
    #[serde(default = "unlimited")]
    pub no_load_speed_rad_s: f64,
    /// Position error the servo leaves uncorrected (a hobby servo's dead band, a few µs of its
    /// pulse width); outside it the servo corrects what exceeds the band. 0: none.
    #[serde(default)]
    pub dead_band_deg: f64,
    /// `model = "position_loop"`: P, CoppeliaSim's default 0.1 ([`PositionLoop`]).
    #[serde(default = "default_loop_p_gain")]
    pub loop_p_gain: f64,
    /// `model = "position_loop"`: h, CoppeliaSim's default dynamics step, 5 ms.
    #[serde(default = "default_loop_step_ms")]
    pub loop_step_ms: f64,
    /// `model = "position_loop"`: the joint's maximum speed, 6.2 rad/s (the class's no-load speed).
    #[serde(default = "default_loop_max_speed_rad_s")]
    pub loop_max_speed_rad_s: f64,
    /// `model = "position_loop"`: the velocity motor's gain, 10 N·m·s/rad.
    #[serde(default = "default_loop_velocity_gain")]
    pub loop_velocity_gain_nms_per_rad: f64,
}

impl ServoConfig {
    /// The constants of the position-loop servo.
    pub fn position_loop(&self) -> PositionLoop {
        PositionLoop {
            p_gain: self.loop_p_gain,
            step_ms: self.loop_step_ms,
            max_speed_rad_s: self.loop_max_speed_rad_s,
            velocity_gain_nms_per_rad: self.loop_velocity_gain_nms_per_rad,
        }
    }
}

pub(in crate::model) fn unlimited() -> f64 {
    f64::INFINITY
}

fn default_servo_model() -> ServoModel {
    ServoModel::Motor
}
