//! The servos: how a joint target becomes a torque in rapier, for each `servo.model`, and the
//! torque each law applies (for the servos' mechanical power, a premise diagnostic).
//!
//! - `spring`: a joint spring k and damper c inside the multibody dynamics, the rest angle
//!   clamped so the spring never pulls harder than τ_max.
//! - `motor`: rapier's force-based PD motor, torque-limited by the solver.
//! - `position_loop`: CoppeliaSim's position-controlled joint, the paper's engine: before every
//!   physics step the target speed is P·(q* − q)/h clamped to the maximum speed, and a velocity
//!   motor reaches it within the torque limit ([`PositionLoop`]).
//!
//! With `physics.joints = "impulse"` the same laws act through the impulse joints' motors, the
//! spring as a force-based position motor ([`super::impulse_joints`]).

use rapier3d::prelude::*;

use super::Simulation;
use crate::controller::JointAngles;
use crate::model::Leg;
use crate::model::build::{SERVO_DOF_AXIS, ServoJoint};
use crate::model::config::{PositionLoop, ServoConfig, ServoModel};

/// The servo law of every joint, and each joint's last command (rest angle, target angle or
/// target speed, by model), hip then knee of LF, LH, RF, RH.
#[derive(Clone, Debug)]
pub(super) struct Servos {
    model: ServoModel,
    stiffness_nm_per_rad: f32,
    damping_nms_per_rad: f32,
    max_torque_nm: f32,
    /// Joint speed at which the spring servo's torque falls to zero (`servo.no_load_speed_rad_s`).
    no_load_speed_rad_s: f32,
    /// Position error the servo does not correct (`servo.dead_band_deg`).
    dead_band_rad: f32,
    position_loop: PositionLoop,
    commands: [[f32; 2]; 4],
}

impl Servos {
    pub(super) fn of(servo: &ServoConfig) -> Self {
        Servos {
            model: servo.model,
            stiffness_nm_per_rad: servo.stiffness_nm_per_rad as f32,
            damping_nms_per_rad: servo.damping_nms_per_rad as f32,
            max_torque_nm: servo.max_torque_nm as f32,
            no_load_speed_rad_s: servo.no_load_speed_rad_s as f32,
            dead_band_rad: servo.dead_band_deg.to_radians() as f32,
            position_loop: servo.position_loop(),
            commands: [[0.0; 2]; 4],
        }
    }

    /// The command for one joint at angle `q` and speed `qdot` heading for `target`: the
    /// spring's rest angle, the motor's target angle, or the loop's target speed.
    fn command(&self, target: f32, q: f32, qdot: f32) -> f32 {
        let error = dead_band(target - q, self.dead_band_rad);
        match self.model {
            ServoModel::Spring => {
                // The spring never pulls harder than τ_max, nor, with a no-load speed, harder
                // than the motor's torque–speed line allows.
                let max_error = self.max_torque_nm / self.stiffness_nm_per_rad.max(f32::EPSILON);
                let (lo, hi) = if self.no_load_speed_rad_s.is_finite() {
                    let speed = qdot / self.no_load_speed_rad_s;
                    (
                        -max_error * (1.0 + speed).min(1.0),
                        max_error * (1.0 - speed).min(1.0),
                    )
                } else {
                    (-max_error, max_error)
                };
                q + error.clamp(lo, hi.max(lo))
            }
            ServoModel::Motor => target,
            ServoModel::PositionLoop => {
                self.position_loop.target_speed_rad_s(f64::from(error)) as f32
            }
        }
    }

    /// The torque the law applies at angle `q` and speed `qdot` under `command` (rapier solves
    /// its motors implicitly, so this is the law at the state after the step).
    fn torque_nm(&self, command: f32, q: f32, qdot: f32) -> f32 {
        let limit = self.max_torque_nm;
        match self.model {
            ServoModel::Spring => {
                self.stiffness_nm_per_rad * (command - q) - self.damping_nms_per_rad * qdot
            }
            ServoModel::Motor => (self.stiffness_nm_per_rad * (command - q)
                - self.damping_nms_per_rad * qdot)
                .clamp(-limit, limit),
            ServoModel::PositionLoop => {
                let gain = self.position_loop.velocity_gain_nms_per_rad as f32;
                (gain * (command - qdot)).clamp(-limit, limit)
            }
        }
    }
}

/// A hobby servo's dead band: errors within ±`band_rad` are not corrected, larger ones are
/// corrected by what exceeds the band (so the drive is continuous at the band's edge). A zero band
/// passes the error through unchanged.
pub(super) fn dead_band(error_rad: f32, band_rad: f32) -> f32 {
    if band_rad <= 0.0 {
        error_rad
    } else {
        error_rad.signum() * (error_rad.abs() - band_rad).max(0.0)
    }
}

impl Simulation {
    /// Sets every servo's target: the spring's rest angle, the motor's target angle, or the
    /// position loop's target speed, by `servo.model`.
    pub fn command_servos(&mut self, targets: [JointAngles; 4]) {
        let states = self.joint_states();
        for leg in Leg::ALL {
            let i = leg.index();
            let q = targets[i];
            let joints = [
                (self.handles.hips[i], q.hip_rad),
                (self.handles.knees[i], q.knee_rad),
            ];
            for (j, (handle, target)) in joints.into_iter().enumerate() {
                let (angle, speed) = states[i][j];
                let command = self.servos.command(target as f32, angle, speed);
                self.servos.commands[i][j] = command;
                let (kp, kd) = (
                    self.servos.stiffness_nm_per_rad,
                    self.servos.damping_nms_per_rad,
                );
                let gain = self.servos.position_loop.velocity_gain_nms_per_rad as f32;
                let handle = match handle {
                    ServoJoint::Multibody(h) => h,
                    ServoJoint::Impulse(h) => {
                        let law = (self.servos.model, kp, kd, gain);
                        super::impulse_joints::command(&mut self.world, h, law, command);
                        continue;
                    }
                };
                let Some(link) = self
                    .world
                    .multibody_joints
                    .get_mut(handle)
                    .and_then(|(mb, id)| mb.link_mut(id))
                else {
                    continue;
                };
                match self.servos.model {
                    ServoModel::Spring => link.joint.set_spring(SERVO_DOF_AXIS, kp, command),
                    ServoModel::Motor => {
                        link.joint
                            .data
                            .set_motor_position(JointAxis::AngX, command, kp, kd);
                    }
                    ServoModel::PositionLoop => {
                        link.joint
                            .data
                            .set_motor_velocity(JointAxis::AngX, command, gain);
                    }
                }
            }
        }
    }

    /// The servos' mechanical power now, Σ|τ·q̇| over the eight joints, watts.
    pub(super) fn servo_power_w(&self) -> f64 {
        let states = self.joint_states();
        let mut power_w = 0.0;
        for (commands, joints) in self.servos.commands.iter().zip(states) {
            for (&command, (q, qdot)) in commands.iter().zip(joints) {
                power_w += f64::from((self.servos.torque_nm(command, q, qdot) * qdot).abs());
            }
        }
        power_w
    }

    /// Each joint's torque now (hip, knee of LF, LH, RF, RH), N·m, by the servo law at the state
    /// after the last step.
    pub fn joint_torques_nm(&self) -> [[f64; 2]; 4] {
        let states = self.joint_states();
        std::array::from_fn(|leg| {
            std::array::from_fn(|j| {
                let (q, qdot) = states[leg][j];
                f64::from(self.servos.torque_nm(self.servos.commands[leg][j], q, qdot))
            })
        })
    }

    /// Angle and speed (hip, knee) of every leg's joints, from the multibody's coordinates or
    /// the impulse joints' bodies.
    pub(super) fn joint_states(&self) -> [[(f32, f32); 2]; 4] {
        Leg::ALL.map(|leg| {
            [
                self.handles.hips[leg.index()],
                self.handles.knees[leg.index()],
            ]
            .map(|h| self.joint_state(h).unwrap_or((0.0, 0.0)))
        })
    }

    /// One joint's angle and speed, `None` if rapier no longer has it.
    pub(super) fn joint_state(&self, joint: ServoJoint) -> Option<(f32, f32)> {
        match joint {
            ServoJoint::Multibody(h) => self.world.multibody_joints.get(h).and_then(|(mb, id)| {
                let link = mb.link(id)?;
                let speed = mb.generalized_velocity().get(link.assembly_id()).copied();
                Some((link.joint().coords()[SERVO_DOF_AXIS], speed.unwrap_or(0.0)))
            }),
            ServoJoint::Impulse(h) => super::impulse_joints::state(&self.world, h),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::dead_band;

    #[test]
    fn the_dead_band_ignores_small_errors_and_is_continuous_at_its_edge() {
        assert_eq!(dead_band(0.3, 0.0), 0.3);
        assert_eq!(dead_band(0.004, 0.005), 0.0);
        assert_eq!(dead_band(-0.004, 0.005), 0.0);
        assert!((dead_band(0.015, 0.005) - 0.010).abs() < 1e-7);
        assert!((dead_band(-0.015, 0.005) + 0.010).abs() < 1e-7);
        assert!(dead_band(0.005 + 1e-6, 0.005) < 1e-5);
    }
}
