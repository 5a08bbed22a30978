//! Builds the rapier world of one robot: a free-floating multibody rooted at the body structure,
//! eight position-servo revolute joints (two per leg, both pitching about the body's lateral
//! axis, section 3.1), convex-hull colliders with Table 1's masses, and a wide flat floor. With
//! `physics.joints = "impulse"` the same bodies are joined by impulse joints instead
//! ([`super::build_impulse`]).

use glam::Vec3;
use rapier3d::prelude::*;

use super::config::{JointModel, ServoConfig, ServoModel, ToeCollider};
use super::{ConfigError, Leg, PartKind, Robot, TriMesh};

/// Joint axis of hips and knees in the body/leg frame. Along −y, so that a positive angle swings
/// the toe forward (x forward, y left, z up).
pub const JOINT_AXIS: Vec3 = Vec3::NEG_Y;

/// Index of a revolute joint's free angular axis (AngX) in rapier's 6-DoF joint layout.
pub const SERVO_DOF_AXIS: usize = 3;

/// Half-size of the floor: "a wide enough plane" (section 4); a 5000 s trot at 5 cm/s is 250 m.
pub const FLOOR_HALF_SIZE_M: f32 = 1000.0;

/// One servo joint: a link of the multibody tree, or an impulse joint between two free bodies
/// (`physics.joints`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ServoJoint {
    /// A multibody joint (the default, reduced coordinates).
    Multibody(MultibodyJointHandle),
    /// An impulse joint (maximal coordinates, [`super::build_impulse`]).
    Impulse(ImpulseJointHandle),
}

impl ServoJoint {
    /// The multibody joint, if the robot is a multibody.
    pub fn multibody(self) -> Option<MultibodyJointHandle> {
        match self {
            ServoJoint::Multibody(h) => Some(h),
            ServoJoint::Impulse(_) => None,
        }
    }

    /// The impulse joint, if the robot is built of impulse joints.
    pub fn impulse(self) -> Option<ImpulseJointHandle> {
        match self {
            ServoJoint::Impulse(h) => Some(h),
            ServoJoint::Multibody(_) => None,
        }
    }
}

/// The rapier handles of one built robot.
#[derive(Clone, Debug)]
pub struct RobotHandles {
    /// Body structure (the multibody's root).
    pub body: RigidBodyHandle,
    /// Part 1 of each leg.
    pub thighs: [RigidBodyHandle; 4],
    /// Part 2 (with sensor and Part 3) of each leg.
    pub shanks: [RigidBodyHandle; 4],
    /// The toe (Part 3) colliders, whose floor contact is what the sensors read (section 3.2).
    pub toes: [ColliderHandle; 4],
    /// Hip joints (body → Part 1).
    pub hips: [ServoJoint; 4],
    /// Knee joints (Part 1 → Part 2).
    pub knees: [ServoJoint; 4],
    /// The floor.
    pub floor: ColliderHandle,
    /// Every collider with the part it was made from and the body it hangs on, for rendering.
    pub parts: Vec<(PartKind, Option<Leg>, ColliderHandle)>,
}

fn v(mm: [f64; 3]) -> Vec3 {
    Vec3::new(mm[0] as f32, mm[1] as f32, mm[2] as f32) * 1e-3
}

/// Collision groups: the robot's parts touch only the floor, never each other (the paper's legs
/// never meet; skipping those pairs also saves the broad phase work).
fn robot_groups() -> InteractionGroups {
    InteractionGroups::new(Group::GROUP_1, Group::GROUP_2, InteractionTestMode::And)
}

fn floor_groups() -> InteractionGroups {
    InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And)
}

/// A convex-hull collider of `mesh` with total `mass_kg`; its inertia is the hull's, scaled to that
/// mass, and its centre of mass is the hull's unless `com` overrides it (both in the mesh frame).
fn hull_collider(mesh: &TriMesh, mass_kg: f64, com: Option<Vec3>) -> ColliderBuilder {
    let builder = ColliderBuilder::convex_hull(&mesh.hull_points())
        // `Robot::load` already rejected meshes with no hull; a ball keeps this total.
        .unwrap_or_else(|| ColliderBuilder::ball(0.001));
    let unit = builder.shape.mass_properties(1.0);
    let mass = mass_kg as f32;
    let scale = mass / unit.mass().max(f32::EPSILON);
    let props = MassProperties::with_principal_inertia_frame(
        com.unwrap_or(unit.local_com),
        mass,
        unit.principal_inertia() * scale,
        unit.principal_inertia_local_frame,
    );
    builder
        .mass_properties(props)
        .collision_groups(robot_groups())
}

/// The toe's collider: Part 3's convex hull, or the sphere that fits it (see [`ToeCollider`]).
fn toe_collider(robot: &Robot, mass_kg: f64) -> ColliderBuilder {
    let mesh = robot.mesh(PartKind::Toe);
    match robot.config.leg.toe_collider {
        ToeCollider::Hull => hull_collider(mesh, mass_kg, None),
        ToeCollider::Sphere => {
            let (lo, hi) = mesh.aabb();
            let centre = (lo + hi) * 0.5;
            let radius = mesh
                .vertices
                .iter()
                .map(|v| v.distance(centre))
                .fold(0.0f32, f32::max);
            ColliderBuilder::ball(radius)
                .translation(centre)
                .mass(mass_kg as f32)
                .collision_groups(robot_groups())
        }
    }
}

/// Builds the robot standing with joint angles `start_joints_rad[leg] = [hip, knee]`, its body
/// frame (the hip axes' height) at `body_height_m` above the floor. The parts are inserted in a
/// fixed order (floor, body, weight, then each leg's links, hulls and joints), which fixes the
/// solver's order and so the run.
pub fn build_world(
    robot: &Robot,
    start_joints_rad: [[f32; 2]; 4],
    body_height_m: f32,
) -> Result<(PhysicsWorld, RobotHandles), ConfigError> {
    let cfg = &robot.config;
    if cfg.physics.joints == JointModel::Impulse {
        return super::build_impulse::build_world_impulse(robot, start_joints_rad, body_height_m);
    }
    let mut world = empty_world(cfg);
    let floor = insert_floor(&mut world, cfg);
    let mut parts = Vec::new();
    let body_pos = Vec3::new(0.0, 0.0, body_height_m);
    let body = insert_body(&mut world, robot, body_pos, &mut parts);
    let mut legs = Vec::with_capacity(4);
    for leg in Leg::ALL {
        let start = start_joints_rad[leg.index()];
        legs.push(insert_leg(
            &mut world,
            robot,
            leg,
            (body, body_pos),
            start,
            &mut parts,
        ));
    }
    let joints = |j: fn(&LegHandles) -> Option<MultibodyJointHandle>| {
        let v: Option<Vec<_>> = legs.iter().map(j).collect();
        v.and_then(|v| <[MultibodyJointHandle; 4]>::try_from(v).ok())
            .ok_or_else(|| ConfigError::Model("rapier refused a leg joint (kinematic loop)".into()))
    };
    let handles = RobotHandles {
        body,
        thighs: std::array::from_fn(|i| legs[i].thigh),
        shanks: std::array::from_fn(|i| legs[i].shank),
        toes: std::array::from_fn(|i| legs[i].toe),
        hips: joints(|l| l.hip)?.map(ServoJoint::Multibody),
        knees: joints(|l| l.knee)?.map(ServoJoint::Multibody),
        floor,
        parts,
    };
    pose_multibody(&mut world, &handles, start_joints_rad, &cfg.servo);
    Ok((world, handles))
}

/// The floor: "a wide enough plane" (section 4), the config's friction and restitution.
pub(super) fn insert_floor(
    world: &mut PhysicsWorld,
    cfg: &super::config::RobotConfig,
) -> ColliderHandle {
    world.colliders.insert(
        ColliderBuilder::cuboid(FLOOR_HALF_SIZE_M, FLOOR_HALF_SIZE_M, 0.5)
            .translation(Vec3::new(0.0, 0.0, -0.5))
            .friction(cfg.contact.friction as f32)
            .restitution(cfg.contact.restitution as f32)
            .collision_groups(floor_groups()),
    )
}

/// A world with the config's gravity, step, solver iterations and contact spring. The floor is
/// fixed, so toe contacts use the static softness; both are set so that every contact has the
/// config's stated spring.
pub(super) fn empty_world(cfg: &super::config::RobotConfig) -> PhysicsWorld {
    let mut world = PhysicsWorld::new();
    world.gravity = Vec3::new(0.0, 0.0, -cfg.physics.gravity_m_s2 as f32);
    let p = &mut world.integration_parameters;
    p.dt = cfg.physics.physics_dt_s() as f32;
    p.num_solver_iterations = cfg.physics.solver_iterations;
    p.num_internal_pgs_iterations = cfg.physics.internal_pgs_iterations;
    let softness = SpringCoefficients::new(
        cfg.contact.natural_frequency_hz as f32,
        cfg.contact.damping_ratio as f32,
    );
    p.contact_softness = softness;
    p.static_contact_softness = softness;
    world
}

/// The body structure at `body_pos` with its hull and the weight's.
pub(super) fn insert_body(
    world: &mut PhysicsWorld,
    robot: &Robot,
    body_pos: Vec3,
    parts: &mut Vec<(PartKind, Option<Leg>, ColliderHandle)>,
) -> RigidBodyHandle {
    let cfg = &robot.config;
    let body = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(body_pos)
            .can_sleep(false),
    );
    let body_collider = hull_collider(
        robot.mesh(PartKind::Body),
        cfg.body.mass_kg,
        Some(v(cfg.body.com_mm)),
    )
    .friction(cfg.contact.friction as f32)
    .restitution(cfg.contact.restitution as f32);
    let c = world
        .colliders
        .insert_with_parent(body_collider, body, &mut world.bodies);
    parts.push((PartKind::Body, None, c));
    let weight_collider = hull_collider(robot.mesh(PartKind::Weight), cfg.weight.mass_kg, None)
        .translation(v(cfg.weight.position_mm));
    let c = world
        .colliders
        .insert_with_parent(weight_collider, body, &mut world.bodies);
    parts.push((PartKind::Weight, None, c));
    body
}

/// A servo joint at `anchor1` on its parent, as the config's servo model drives it.
pub(super) fn servo_joint(servo: &ServoConfig, anchor1: Vec3, target: f32) -> RevoluteJointBuilder {
    let joint = RevoluteJointBuilder::new(JOINT_AXIS)
        .local_anchor1(anchor1)
        .local_anchor2(Vec3::ZERO)
        .contacts_enabled(false);
    let max_torque = servo.max_torque_nm as f32;
    match servo.model {
        ServoModel::Spring => joint,
        ServoModel::Motor => joint
            .motor_model(MotorModel::ForceBased)
            .motor_position(
                target,
                servo.stiffness_nm_per_rad as f32,
                servo.damping_nms_per_rad as f32,
            )
            .motor_max_force(max_torque),
        // Starts at rest; `Simulation` sets the loop's target speed before every step.
        ServoModel::PositionLoop => joint
            .motor_model(MotorModel::ForceBased)
            .motor_velocity(0.0, servo.loop_velocity_gain_nms_per_rad as f32)
            .motor_max_force(max_torque),
    }
}

/// Where `leg`'s hip axis is on the body structure.
pub(super) fn hip_anchor(cfg: &super::config::RobotConfig, leg: Leg) -> Vec3 {
    Vec3::new(
        leg.fore_aft_sign() * (cfg.body.hip_x_mm * 1e-3) as f32,
        leg.side_sign() * (cfg.body.leg_plane_y_mm * 1e-3) as f32,
        0.0,
    )
}

/// What the thighs and shanks collide with. Their floor contacts only matter once the robot has
/// fallen, yet their hulls produce ~33 speculative contact points per step against the floor
/// (measured), 8x the toes' 4, each a multibody constraint: `contact.leg_links_collide = false`
/// skips them.
fn leg_link_groups(cfg: &super::config::RobotConfig) -> InteractionGroups {
    if cfg.contact.leg_links_collide {
        robot_groups()
    } else {
        InteractionGroups::none()
    }
}

/// One leg's links, toe and joints as inserted.
struct LegHandles {
    thigh: RigidBodyHandle,
    shank: RigidBodyHandle,
    toe: ColliderHandle,
    hip: Option<MultibodyJointHandle>,
    knee: Option<MultibodyJointHandle>,
}

/// One leg's links and toe as inserted, before their joints.
pub(super) struct LegLinks {
    /// Part 1.
    pub(super) thigh: RigidBodyHandle,
    /// Part 2 with the sensor and the toe.
    pub(super) shank: RigidBodyHandle,
    /// The toe's collider.
    pub(super) toe: ColliderHandle,
}

/// One leg on `body` (at `body_pos`): thigh and shank with their hulls, the sensor and the toe,
/// the hip and knee servos at the start angles `[hip, knee]`.
fn insert_leg(
    world: &mut PhysicsWorld,
    robot: &Robot,
    leg: Leg,
    (body, body_pos): (RigidBodyHandle, Vec3),
    [q_hip, q_knee]: [f32; 2],
    parts: &mut Vec<(PartKind, Option<Leg>, ColliderHandle)>,
) -> LegHandles {
    let cfg = &robot.config;
    let thigh_m = (cfg.leg.thigh_length_mm * 1e-3) as f32;
    let hip_anchor = hip_anchor(cfg, leg);
    // Initial placements are refined by forward kinematics (`pose_multibody`).
    let poses = [
        Pose::from_translation(body_pos + hip_anchor),
        Pose::from_translation(body_pos + hip_anchor - Vec3::Z * thigh_m),
    ];
    let LegLinks { thigh, shank, toe } = insert_leg_links(world, robot, leg, poses, parts);
    let hip = world.multibody_joints.insert(
        body,
        thigh,
        servo_joint(&cfg.servo, hip_anchor, q_hip),
        true,
    );
    let knee = world.multibody_joints.insert(
        thigh,
        shank,
        servo_joint(&cfg.servo, Vec3::new(0.0, 0.0, -thigh_m), q_knee),
        true,
    );
    LegHandles {
        thigh,
        shank,
        toe,
        hip,
        knee,
    }
}

/// One leg's thigh and shank at `[thigh_pose, shank_pose]` with their hulls, the sensor and the
/// toe, in the order that fixes the solver's.
pub(super) fn insert_leg_links(
    world: &mut PhysicsWorld,
    robot: &Robot,
    leg: Leg,
    [thigh_pose, shank_pose]: [Pose; 2],
    parts: &mut Vec<(PartKind, Option<Leg>, ColliderHandle)>,
) -> LegLinks {
    let cfg = &robot.config;
    let l = &cfg.leg;
    let shank_m = (l.shank_length_mm * 1e-3) as f32;
    let leg_link_groups = leg_link_groups(cfg);
    let mut attach = |world: &mut PhysicsWorld, kind, collider, link| {
        let c = world
            .colliders
            .insert_with_parent(collider, link, &mut world.bodies);
        parts.push((kind, Some(leg), c));
        c
    };
    let thigh = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .pose(thigh_pose)
            .can_sleep(false),
    );
    let thigh_hull = hull_collider(robot.mesh(PartKind::Thigh), l.thigh_mass_kg, None)
        .collision_groups(leg_link_groups);
    attach(world, PartKind::Thigh, thigh_hull, thigh);
    let shank = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .pose(shank_pose)
            .can_sleep(false),
    );
    let toe_centre = Vec3::new(0.0, 0.0, -shank_m);
    let shank_com = Vec3::new(0.0, 0.0, -(l.shank_com_below_knee_mm * 1e-3) as f32);
    let shank_hull = hull_collider(
        robot.mesh(PartKind::Shank),
        l.shank_mass_kg,
        Some(shank_com),
    )
    .collision_groups(leg_link_groups);
    attach(world, PartKind::Shank, shank_hull, shank);
    if l.sensor_mass_kg > 0.0 {
        let sensor = hull_collider(robot.mesh(PartKind::Sensor), l.sensor_mass_kg, None)
            .translation(toe_centre)
            // The sensor sits just above the toe sphere, always inside rapier's 2 cm
            // contact-prediction band: its speculative floor contacts cost a quarter of the step
            // (measured 10.9k → 14.4k steps/s at 1 iteration) and it can never touch the floor
            // before the toe does.
            .collision_groups(InteractionGroups::none());
        attach(world, PartKind::Sensor, sensor, shank);
    }
    let toe_ball = toe_collider(robot, l.toe_mass_kg)
        .translation(toe_centre)
        .friction(cfg.contact.friction as f32)
        .restitution(cfg.contact.restitution as f32);
    let toe = attach(world, PartKind::Toe, toe_ball, shank);
    LegLinks { thigh, shank, toe }
}

/// Sets the start joint angles, the armature, and zero passive damping, then moves every link to
/// its place by forward kinematics (multibody links are placed from joint coordinates, not from
/// the bodies' initial translations).
fn pose_multibody(
    world: &mut PhysicsWorld,
    handles: &RobotHandles,
    start_joints_rad: [[f32; 2]; 4],
    servo: &ServoConfig,
) {
    let Some((multibody, _)) = handles.hips[0]
        .multibody()
        .and_then(|h| world.multibody_joints.get_mut(h))
    else {
        return;
    };
    let ndofs = multibody.ndofs();
    let mut displacement = vec![0.0f32; ndofs];
    let mut dof_of = Vec::new();
    for leg in Leg::ALL {
        for (j, body) in [handles.thighs[leg.index()], handles.shanks[leg.index()]]
            .into_iter()
            .enumerate()
        {
            let q0 = start_joints_rad[leg.index()][j];
            if let Some(link) = multibody
                .links_mut()
                .find(|l| l.rigid_body_handle() == body)
            {
                let dof = link.assembly_id();
                displacement[dof] = q0;
                dof_of.push(dof);
                if servo.model == ServoModel::Spring {
                    link.joint
                        .set_spring(SERVO_DOF_AXIS, servo.stiffness_nm_per_rad as f32, q0);
                }
            }
        }
    }
    multibody.apply_displacements(&displacement);
    // rapier's default multibody damping (0.1) would add an unmodelled viscous joint friction;
    // the spring servo model puts its derivative gain here instead.
    multibody.damping_mut().fill(0.0);
    for dof in dof_of {
        multibody.armature_mut()[dof] = servo.armature_kgm2 as f32;
        if servo.model == ServoModel::Spring {
            multibody.damping_mut()[dof] = servo.damping_nms_per_rad as f32;
        }
    }
    multibody.forward_kinematics(&world.bodies, true);
    multibody.update_rigid_bodies(&mut world.bodies, true);
}
