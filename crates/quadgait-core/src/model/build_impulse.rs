//! The robot in maximal coordinates (`physics.joints = "impulse"`, issue 28 item 5): the same
//! nine rigid bodies, colliders and floor as [`super::build`], joined by rapier's impulse joints
//! (constraints solved with the contacts) instead of a multibody tree. This is how the paper's
//! engine, CoppeliaSim, builds a robot from shapes and joints (section 3); a reduced-coordinate
//! tree holds its joints exactly, constraints hold them only as far as the solve converges.
//!
//! What has to be stated that a multibody does not need:
//! - the joints' own softness: `physics.joint_natural_frequency_hz` and
//!   `physics.joint_damping_ratio` on every locked axis (rapier's per-joint
//!   `GenericJoint::softness`, default 10⁶ Hz, ζ = 1);
//! - the servos as joint motors: `motor` and `position_loop` as in the multibody, and `spring`
//!   as a force-based position motor with the spring's stiffness and damping (rapier's impulse
//!   joints have no implicit spring of their own), the torque limit still clamping its rest angle;
//! - the servos' reflected rotor inertia (`servo.armature_kgm2`), which a multibody adds to the
//!   joint coordinate's diagonal: here it is added to the driven link's inertia about the joint
//!   axis, the closest a free body can carry it (exact while the parent link does not turn).
//!
//! Joint angles are read back from the two bodies' relative rotation ([`revolute_angle_rad`]).
//!
//! Measured (docs/data/impulse-joints.md): the robot stands at 4 solver iterations only with two
//! Gauss–Seidel sweeps each (`physics.internal_pgs_iterations = 2`) and the rotor inertia; with
//! one sweep the light thigh keeps the motors' impulses from converging and the joints open.

use glam::{Quat, Vec3};
use rapier3d::prelude::*;

use super::build::{
    JOINT_AXIS, RobotHandles, ServoJoint, empty_world, hip_anchor, insert_body, insert_floor,
    insert_leg_links, servo_joint,
};
use super::config::{RobotConfig, ServoModel};
use super::{ConfigError, Leg, Robot};

/// [`super::build::build_world`] with impulse joints: bodies placed by forward kinematics from
/// `start_joints_rad`, inserted in the multibody build's order (floor, body, weight, then each
/// leg's links, hulls and joints).
pub(super) fn build_world_impulse(
    robot: &Robot,
    start_joints_rad: [[f32; 2]; 4],
    body_height_m: f32,
) -> Result<(PhysicsWorld, RobotHandles), ConfigError> {
    let cfg = &robot.config;
    let mut world = empty_world(cfg);
    let floor = insert_floor(&mut world, cfg);
    let mut parts = Vec::new();
    let body_pos = Vec3::new(0.0, 0.0, body_height_m);
    let body = insert_body(&mut world, robot, body_pos, &mut parts);
    let thigh_m = (cfg.leg.thigh_length_mm * 1e-3) as f32;
    let mut thighs = Vec::with_capacity(4);
    let mut shanks = Vec::with_capacity(4);
    let mut toes = Vec::with_capacity(4);
    let mut hips = Vec::with_capacity(4);
    let mut knees = Vec::with_capacity(4);
    for leg in Leg::ALL {
        let [q_hip, q_knee] = start_joints_rad[leg.index()];
        let hip_anchor = hip_anchor(cfg, leg);
        let knee_anchor = Vec3::new(0.0, 0.0, -thigh_m);
        let poses = leg_poses(body_pos + hip_anchor, knee_anchor, q_hip, q_knee);
        let links = insert_leg_links(&mut world, robot, leg, poses, &mut parts);
        let armature = armature_props(cfg);
        world.bodies[links.thigh].set_additional_mass_properties(armature, true);
        world.bodies[links.shank].set_additional_mass_properties(armature, true);
        hips.push(ServoJoint::Impulse(world.impulse_joints.insert(
            body,
            links.thigh,
            impulse_servo_joint(cfg, hip_anchor, q_hip),
            true,
        )));
        knees.push(ServoJoint::Impulse(world.impulse_joints.insert(
            links.thigh,
            links.shank,
            impulse_servo_joint(cfg, knee_anchor, q_knee),
            true,
        )));
        thighs.push(links.thigh);
        shanks.push(links.shank);
        toes.push(links.toe);
    }
    let four = |what: &str| ConfigError::Model(format!("the impulse build lost a leg's {what}"));
    let handles = RobotHandles {
        body,
        thighs: thighs.try_into().map_err(|_| four("thigh"))?,
        shanks: shanks.try_into().map_err(|_| four("shank"))?,
        toes: toes.try_into().map_err(|_| four("toe"))?,
        hips: hips.try_into().map_err(|_| four("hip"))?,
        knees: knees.try_into().map_err(|_| four("knee"))?,
        floor,
        parts,
    };
    Ok((world, handles))
}

/// The thigh's and shank's poses for a hip at `hip_m` (the body level) and joint angles
/// `q_hip`, `q_knee`: each link's frame sits on its joint axis, turned about [`JOINT_AXIS`] by
/// the sum of the angles above it, as the multibody's forward kinematics places them.
pub fn leg_poses(hip_m: Vec3, knee_anchor: Vec3, q_hip: f32, q_knee: f32) -> [Pose; 2] {
    let thigh_rot = Quat::from_axis_angle(JOINT_AXIS, q_hip);
    let shank_rot = thigh_rot * Quat::from_axis_angle(JOINT_AXIS, q_knee);
    let knee_m = hip_m + thigh_rot * knee_anchor;
    [
        Pose::from_parts(hip_m, thigh_rot),
        Pose::from_parts(knee_m, shank_rot),
    ]
}

/// One servo's impulse joint: the multibody build's revolute servo with the stated softness of
/// its locked axes, and the spring servo as a force-based position motor.
fn impulse_servo_joint(cfg: &RobotConfig, anchor1: Vec3, target: f32) -> RevoluteJointBuilder {
    let p = &cfg.physics;
    let s = &cfg.servo;
    let joint = servo_joint(s, anchor1, target).softness(SpringCoefficients::new(
        p.joint_natural_frequency_hz as f32,
        p.joint_damping_ratio as f32,
    ));
    match s.model {
        ServoModel::Spring => joint.motor_model(MotorModel::ForceBased).motor_position(
            target,
            s.stiffness_nm_per_rad as f32,
            s.damping_nms_per_rad as f32,
        ),
        ServoModel::Motor | ServoModel::PositionLoop => joint,
    }
}

/// The servo's reflected rotor inertia as a link's extra inertia about its joint axis (the link
/// frame's origin is on that axis), no extra mass.
fn armature_props(cfg: &RobotConfig) -> MassProperties {
    let a = cfg.servo.armature_kgm2 as f32;
    MassProperties::new(Vec3::ZERO, 0.0, JOINT_AXIS.abs() * a)
}

/// The angle of a revolute joint from its two bodies' rotations: the twist, about the joint's
/// axis, of body 2's joint frame in body 1's (rapier's `RevoluteJoint::angle`, with `atan2` so the
/// twist stays defined when the locked axes have given a little). Radians in (−π, π].
pub fn revolute_angle_rad(joint: &GenericJoint, rot1: Quat, rot2: Quat) -> f32 {
    let frame1 = rot1 * joint.local_frame1.rotation;
    let frame2 = rot2 * joint.local_frame2.rotation;
    let relative = frame1.inverse() * frame2;
    // The joint's free axis is its frames' x axis; a rotation by φ about x has x = sin(φ/2).
    let half = relative.x.atan2(relative.w);
    let angle = 2.0 * half;
    if angle > std::f32::consts::PI {
        angle - std::f32::consts::TAU
    } else if angle <= -std::f32::consts::PI {
        angle + std::f32::consts::TAU
    } else {
        angle
    }
}

/// The speed of a revolute joint: the two bodies' relative angular velocity along the axis (in
/// the world, body 1's axis), rad/s.
pub fn revolute_speed_rad_s(joint: &GenericJoint, rot1: Quat, angvel1: Vec3, angvel2: Vec3) -> f32 {
    let axis = rot1 * joint.local_axis1();
    (angvel2 - angvel1).dot(axis)
}
