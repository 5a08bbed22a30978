//! `quadgait export --urdf`: the configured robot as URDF, for tools that read URDF rather than
//! MJCF (ROS, PyBullet, Drake). Like the MJCF it is read from the rapier world quadgait builds:
//! each link's mass, CoM and inertia tensor, the hull meshes (shared with the MJCF writer), the
//! joint frames. URDF has no place for what the MJCF also carries — servo gains, armature,
//! contact softness and friction, the rule's tables — so those are written as XML comments, and
//! the cross-engine check (tools/mujoco_check.py) uses the MJCF.

use std::path::{Path, PathBuf};

use glam::{Mat3, Quat};

use super::export_model::{ExportError, mesh_dir_of, refuse_input, vec3, write_hulls};
use super::export_model::{ExportedGeom, ExportedJoint, ExportedLink, ExportedRobot};
use super::xml::Xml;
use quadgait_core::controller::GaitParams;
use quadgait_core::model::Robot;
use quadgait_core::model::config::ServoConfig;
use quadgait_core::sim::Simulation;

/// Roll, pitch, yaw (URDF's fixed-axis x-y-z convention) of a rotation.
fn rpy(q: Quat) -> String {
    let (z, y, x) = q.to_euler(glam::EulerRot::ZYX);
    // + 0.0 writes −0 as 0.
    format!("{} {} {}", x + 0.0, y + 0.0, z + 0.0)
}

/// The URDF of `robot`, written to `urdf_path`, with its hulls in [`mesh_dir_of`] (shared with
/// an MJCF export of the same stem); never over one of `inputs`.
pub fn write_urdf(
    robot: &Robot,
    params: GaitParams,
    urdf_path: &Path,
    inputs: &[PathBuf],
) -> Result<Vec<PathBuf>, ExportError> {
    let cfg = &robot.config;
    let sim = Simulation::new(robot, params)?;
    refuse_input(urdf_path, inputs)?;
    let mesh_dir = mesh_dir_of(urdf_path);
    let meshes = write_hulls(&sim, &mesh_dir, inputs)?;
    let model = ExportedRobot::read(&sim, &cfg.servo)?;
    let mesh_rel = mesh_dir
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let mut x = Xml::default();
    x.raw("<?xml version=\"1.0\"?>");
    let s = &cfg.servo;
    x.raw(&format!(
        "<!-- Written by `quadgait export --urdf` from the rapier world quadgait builds \
         (docs/cross-engine.md). Not expressible in URDF, so given here: position servos kp {} \
         N m/rad, kd {} N m s/rad, torque limit {} N m, armature {} kg m2; contact friction {}; \
         floor at z = 0; start body height {} m. -->",
        s.stiffness_nm_per_rad,
        s.damping_nms_per_rad,
        s.max_torque_nm,
        s.armature_kgm2,
        cfg.contact.friction,
        model.root_pose.translation.z
    ));
    if let Some(note) = super::export_model::joints_note(cfg) {
        x.raw(&format!("<!-- {note}. -->"));
    }
    x.open("robot", &[("name", &"quadgait")]);
    // MuJoCo's URDF reader looks meshes up by file name in meshdir; other readers ignore this.
    x.open("mujoco", &[]);
    x.empty(
        "compiler",
        &[("meshdir", &mesh_rel), ("strippath", &"true")],
    );
    x.close("mujoco");
    link(&mut x, &model.links[0], &mesh_rel);
    for j in &model.joints {
        link(&mut x, &model.links[j.child], &mesh_rel);
        joint(&mut x, &model, j, s);
    }
    x.close("robot");
    let model = crate::output::write_text_pending(urdf_path, &x.finish())?;
    meshes.commit(model)
}

/// A link: its inertial (the full tensor about the CoM in the link frame, R diag(I) Rᵀ), a
/// visual per geom and a collision per geom that touches the floor.
fn link(x: &mut Xml, l: &ExportedLink, mesh_rel: &str) {
    let r = Mat3::from_quat(l.inertia_frame);
    let i = r * Mat3::from_diagonal(l.principal_inertia) * r.transpose();
    x.open("link", &[("name", &l.name)]);
    x.open("inertial", &[]);
    x.empty("origin", &[("xyz", &vec3(l.com_m)), ("rpy", &"0 0 0")]);
    x.empty("mass", &[("value", &l.mass_kg)]);
    x.empty(
        "inertia",
        &[
            ("ixx", &i.x_axis.x),
            ("ixy", &i.y_axis.x),
            ("ixz", &i.z_axis.x),
            ("iyy", &i.y_axis.y),
            ("iyz", &i.z_axis.y),
            ("izz", &i.z_axis.z),
        ],
    );
    x.close("inertial");
    for g in &l.geoms {
        geom(x, "visual", g, mesh_rel);
        if g.collides {
            geom(x, "collision", g, mesh_rel);
        }
    }
    x.close("link");
}

/// A geom as a `visual` or `collision` element.
fn geom(x: &mut Xml, element: &str, g: &ExportedGeom, mesh_rel: &str) {
    x.open(element, &[]);
    x.empty(
        "origin",
        &[
            ("xyz", &vec3(g.pose.translation)),
            ("rpy", &rpy(g.pose.rotation)),
        ],
    );
    x.open("geometry", &[]);
    match g.sphere_radius_m {
        Some(r) => x.empty("sphere", &[("radius", &r)]),
        None => {
            let file = format!("{mesh_rel}/{}.stl", g.kind.name());
            x.empty("mesh", &[("filename", &file)]);
        }
    }
    x.close("geometry");
    x.close(element);
}

/// A servo joint: continuous, at its frame, about its axis, with the servo's torque limit and
/// damping.
fn joint(x: &mut Xml, model: &ExportedRobot, j: &ExportedJoint, s: &ServoConfig) {
    x.open("joint", &[("name", &j.name), ("type", &"continuous")]);
    x.empty("parent", &[("link", &model.links[j.parent].name)]);
    x.empty("child", &[("link", &model.links[j.child].name)]);
    x.empty(
        "origin",
        &[
            ("xyz", &vec3(j.frame.translation)),
            ("rpy", &rpy(j.frame.rotation)),
        ],
    );
    x.empty("axis", &[("xyz", &vec3(j.axis))]);
    x.empty("limit", &[("effort", &s.max_torque_nm), ("velocity", &100)]);
    x.empty("dynamics", &[("damping", &s.damping_nms_per_rad)]);
    x.close("joint");
}
