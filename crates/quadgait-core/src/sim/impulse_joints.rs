//! The servos on impulse joints (`physics.joints = "impulse"`, [`crate::model::build_impulse`]):
//! each law drives the joint's angular motor, and the joint's angle and speed are read from its
//! two bodies, since maximal coordinates keep no joint coordinate.

use rapier3d::prelude::*;

use crate::model::build_impulse::{revolute_angle_rad, revolute_speed_rad_s};
use crate::model::config::ServoModel;

/// Angle (rad) and speed (rad/s) of impulse joint `h`: the twist of its child body relative to
/// its parent about the joint axis, and their relative angular velocity along it.
pub(super) fn state(world: &PhysicsWorld, h: ImpulseJointHandle) -> Option<(f32, f32)> {
    let joint = world.impulse_joints.get(h)?;
    let b1 = world.bodies.get(joint.body1())?;
    let b2 = world.bodies.get(joint.body2())?;
    let (rot1, rot2) = (*b1.rotation(), *b2.rotation());
    Some((
        revolute_angle_rad(&joint.data, rot1, rot2),
        revolute_speed_rad_s(&joint.data, rot1, b1.angvel(), b2.angvel()),
    ))
}

/// Sets impulse joint `h`'s motor to the servo law `(model, stiffness, damping, loop gain)` under
/// `command` (the rest angle, the target angle or the target speed, by model; see
/// `servo::Servos::command`): the spring and the motor as a position motor with the servo's
/// stiffness and damping, the position loop as a velocity motor. The torque limit was set when the
/// joint was built (`motor_max_force`; the spring's is in its clamped rest angle).
pub(super) fn command(
    world: &mut PhysicsWorld,
    h: ImpulseJointHandle,
    (model, stiffness_nm_per_rad, damping_nms_per_rad, gain_nms_per_rad): (
        ServoModel,
        f32,
        f32,
        f32,
    ),
    command: f32,
) {
    let Some(joint) = world.impulse_joints.get_mut(h, false) else {
        return;
    };
    match model {
        ServoModel::Spring | ServoModel::Motor => {
            joint.data.set_motor_position(
                JointAxis::AngX,
                command,
                stiffness_nm_per_rad,
                damping_nms_per_rad,
            );
        }
        ServoModel::PositionLoop => {
            joint
                .data
                .set_motor_velocity(JointAxis::AngX, command, gain_nms_per_rad);
        }
    }
}
