//! `quadgait export --mjcf`: the configured robot as a MuJoCo model, for a cross-engine check
//! (`tools/mujoco_check.py`, docs/cross-engine.md).
//!
//! Why it reads the rapier world rather than the config: the question a second engine answers is
//! "does the *simulated* robot behave the same elsewhere", so every mass, centre of mass,
//! inertia, collider shape and joint frame is taken from the world [`Simulation::new`] builds
//! (hull inertias scaled to Table 1's masses, the fitted toe sphere, the merged colliders of a
//! link), never re-derived. The convex hulls rapier collides with are written as STL meshes next
//! to the model, in metres, in each collider's own frame.
//!
//! Everything the paper's rule needs is embedded in `<custom>` (`qg_*` numerics and texts), so
//! the Python side runs the rule from the same target points and start state and never
//! re-derives the geometry: each leg's target-point table from [`Trajectory::of`], its start
//! command and target index, dt, T1, σ', θ', timing, joint stepping, contact threshold, start
//! lags, and rapier's start toe positions and total mass to check the export against.

use std::path::{Path, PathBuf};

pub use super::export_model::{ContactSolref, ExportError, contact_solref, mesh_dir_of};
use super::export_model::{
    ExportedActuator, ExportedLink, ExportedRobot, list, quat, refuse_input, vec3, write_hulls,
};
use super::xml::Xml;
use quadgait_core::controller::GaitParams;
use quadgait_core::model::config::{ControllerKind, ServoModel};
use quadgait_core::model::{PartKind, Robot, RobotConfig};
use quadgait_core::sim::Simulation;

/// What [`write_mjcf`] wrote.
#[derive(Clone, Debug)]
pub struct MjcfExport {
    /// The model.
    pub mjcf_path: PathBuf,
    /// The collision hulls, one per part kind.
    pub mesh_paths: Vec<PathBuf>,
    /// The robot's mass as rapier simulates it.
    pub total_mass_kg: f64,
    /// The contact softness written.
    pub solref: ContactSolref,
}

/// Writes the MuJoCo model of `robot` (the paper's rule with `params`) to `mjcf_path` and its
/// collision hulls to [`mesh_dir_of`]; `inputs` are the files the robot was read from (config
/// and STLs), which are never written over.
pub fn write_mjcf(
    robot: &Robot,
    params: GaitParams,
    mjcf_path: &Path,
    inputs: &[PathBuf],
) -> Result<MjcfExport, ExportError> {
    let cfg = &robot.config;
    if cfg.controller.kind != ControllerKind::Paper {
        return Err(ExportError::Unsupported(
            "the export carries the paper rule's tables; this robot runs tegotae".into(),
        ));
    }
    let sim = Simulation::new(robot, params)?;
    refuse_input(mjcf_path, inputs)?;
    let mesh_dir = mesh_dir_of(mjcf_path);
    let meshes = write_hulls(&sim, &mesh_dir, inputs)?;
    let model = ExportedRobot::read(&sim, &cfg.servo)?;
    let solref = contact_solref(cfg);
    let mut x = Xml::default();
    x.raw(
        "<!-- Written by `quadgait export --mjcf` from the rapier world quadgait builds: masses, \
         CoMs, inertias and hulls are rapier's. See docs/cross-engine.md. -->",
    );
    if let Some(note) = super::export_model::joints_note(cfg) {
        x.raw(&format!("<!-- {note}. -->"));
    }
    x.open("mujoco", &[("model", &"quadgait")]);
    header(&mut x, cfg, &mesh_dir, &meshes.kinds);
    worldbody(&mut x, &model, cfg, solref);
    x.open("actuator", &[]);
    for a in &model.actuators {
        actuator(&mut x, a);
    }
    x.close("actuator");
    keyframe(&mut x, &model);
    super::mjcf_custom::custom(&mut x, robot, params, &sim, solref)?;
    x.close("mujoco");
    let model = crate::output::write_text_pending(mjcf_path, &x.finish())?;
    let mesh_paths = meshes.commit(model)?;
    Ok(MjcfExport {
        mjcf_path: mjcf_path.to_owned(),
        mesh_paths,
        total_mass_kg: sim.robot_mass_kg(),
        solref,
    })
}

/// The compiler, the options and the hull meshes.
fn header(x: &mut Xml, cfg: &RobotConfig, mesh_dir: &Path, hulls: &[PartKind]) {
    let mesh_rel = mesh_dir
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    x.empty(
        "compiler",
        &[
            ("angle", &"radian"),
            ("inertiafromgeom", &"false"),
            ("meshdir", &mesh_rel),
        ],
    );
    let gravity = format!("0 0 {}", -cfg.physics.gravity_m_s2);
    x.empty(
        "option",
        &[
            ("timestep", &cfg.physics.physics_dt_s()),
            ("gravity", &gravity),
            ("integrator", &"implicitfast"),
        ],
    );
    x.open("asset", &[]);
    for kind in hulls {
        let file = format!("{}.stl", kind.name());
        x.empty("mesh", &[("name", &kind.name()), ("file", &file)]);
    }
    x.close("asset");
}

/// The floor and the robot's body tree: the body structure on a free joint, each leg's thigh
/// and shank nested under it on their hinges.
fn worldbody(x: &mut Xml, model: &ExportedRobot, cfg: &RobotConfig, solref: ContactSolref) {
    let sr = format!("{} {}", solref.timeconst_s, solref.dampratio);
    let size = format!(
        "{0} {0} 0.1",
        quadgait_core::model::build::FLOOR_HALF_SIZE_M
    );
    let friction = format!("{} 0 0", cfg.contact.friction);
    x.open("worldbody", &[]);
    x.empty(
        "geom",
        &[
            ("name", &"floor"),
            ("type", &"plane"),
            ("size", &size),
            ("contype", &1),
            ("conaffinity", &2),
            ("condim", &3),
            ("friction", &friction),
            ("solref", &sr),
        ],
    );
    let root = &model.root_pose;
    x.open(
        "body",
        &[
            ("name", &"body"),
            ("pos", &vec3(root.translation)),
            ("quat", &quat(root.rotation)),
        ],
    );
    x.empty("freejoint", &[("name", &"root")]);
    link_contents(x, &model.links[0], &sr);
    // The spring servo (rapier's joint spring, its rest angle clamped so the spring never pulls
    // harder than tau_max) has passive, unclamped damping: joint damping + a kp-only actuator
    // clamped by forcerange is the same law. The other servos damp in their actuators.
    let servo = &cfg.servo;
    let damping = match servo.model {
        ServoModel::Spring => servo.damping_nms_per_rad,
        ServoModel::Motor | ServoModel::PositionLoop => 0.0,
    };
    for leg_joints in model.joints.chunks(2) {
        for j in leg_joints {
            let child = &model.links[j.child];
            x.open(
                "body",
                &[
                    ("name", &child.name),
                    ("pos", &vec3(j.frame.translation)),
                    ("quat", &quat(j.frame.rotation)),
                ],
            );
            x.empty(
                "joint",
                &[
                    ("name", &j.name),
                    ("type", &"hinge"),
                    ("axis", &vec3(j.axis)),
                    ("limited", &"false"),
                    ("armature", &servo.armature_kgm2),
                    ("damping", &damping),
                ],
            );
            link_contents(x, child, &sr);
        }
        for _ in leg_joints {
            x.close("body");
        }
    }
    x.close("body");
    x.close("worldbody");
}

/// A link's inertial and its geoms, in its own frame.
fn link_contents(x: &mut Xml, link: &ExportedLink, solref: &str) {
    x.empty(
        "inertial",
        &[
            ("pos", &vec3(link.com_m)),
            ("quat", &quat(link.inertia_frame)),
            ("mass", &link.mass_kg),
            ("diaginertia", &vec3(link.principal_inertia)),
        ],
    );
    for g in &link.geoms {
        let (ct, ca) = if g.collides { (2, 1) } else { (0, 0) };
        let friction = format!("{} 0 0", g.friction);
        let (shape, size_or_mesh): (&str, (&str, &dyn std::fmt::Display)) = match &g.sphere_radius_m
        {
            Some(r) => ("sphere", ("size", r)),
            None => ("mesh", ("mesh", &g.kind.name())),
        };
        x.empty(
            "geom",
            &[
                ("name", &g.name),
                ("type", &shape),
                size_or_mesh,
                ("pos", &vec3(g.pose.translation)),
                ("quat", &quat(g.pose.rotation)),
                ("contype", &ct),
                ("conaffinity", &ca),
                ("condim", &3),
                ("friction", &friction),
                ("solref", &solref),
            ],
        );
    }
}

/// The start state: the body's pose and the joints' angles, and the rule's start targets.
fn keyframe(x: &mut Xml, model: &ExportedRobot) {
    let r = &model.root_pose;
    let root = [
        r.translation.x,
        r.translation.y,
        r.translation.z,
        r.rotation.w,
        r.rotation.x,
        r.rotation.y,
        r.rotation.z,
    ]
    .map(f64::from);
    let qpos = format!(
        "{} {}",
        list(root),
        list(model.joints.iter().map(|j| j.start_q_rad))
    );
    x.open("keyframe", &[]);
    x.empty(
        "key",
        &[
            ("name", &"start"),
            ("qpos", &qpos),
            ("ctrl", &list(model.start_targets_rad.iter().copied())),
        ],
    );
    x.close("keyframe");
}

/// One servo's actuator. The position-loop servo is MuJoCo's velocity actuator (kv, the force
/// range) whose control `tools/mujoco_check.py` sets before every physics step to
/// `clamp(P/h·(q* − q), ±max speed)` (`qg_servo_loop` in `<custom>`), as `sim` does. The motor
/// servo clamps the whole PD: kv goes into the actuator (MuJoCo >= 3) and forcerange clamps both.
fn actuator(x: &mut Xml, a: &ExportedActuator) {
    let servo = &a.servo;
    let range = format!("{} {}", -servo.max_torque_nm, servo.max_torque_nm);
    let name = &a.joint;
    match servo.model {
        ServoModel::PositionLoop => x.empty(
            "velocity",
            &[
                ("name", name),
                ("joint", name),
                ("kv", &servo.loop_velocity_gain_nms_per_rad),
                ("forcelimited", &"true"),
                ("forcerange", &range),
            ],
        ),
        ServoModel::Spring | ServoModel::Motor => {
            let kv = match servo.model {
                ServoModel::Motor => servo.damping_nms_per_rad,
                _ => 0.0,
            };
            x.empty(
                "position",
                &[
                    ("name", name),
                    ("joint", name),
                    ("kp", &servo.stiffness_nm_per_rad),
                    ("kv", &kv),
                    ("forcelimited", &"true"),
                    ("forcerange", &range),
                ],
            )
        }
    }
}
