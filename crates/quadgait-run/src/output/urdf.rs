//! `quadgait export --urdf`: the configured robot as URDF, for tools that read URDF rather than
//! MJCF (ROS, PyBullet, Drake). Like the MJCF it is read from the rapier world quadgait builds:
//! each link's mass, CoM and inertia tensor, the hull meshes (shared with the MJCF writer), the
//! joint frames. URDF has no place for what the MJCF also carries — servo gains, armature,
//! contact softness and friction, the rule's tables — so those are written as XML comments, and
//! the cross-engine check (tools/mujoco_check.py) uses the MJCF.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use glam::{Mat3, Quat, Vec3};
use rapier3d::prelude::*;

use super::mjcf::{ExportError, is_input, mesh_dir_of, vec3, write_hulls};
use quadgait_core::controller::GaitParams;
use quadgait_core::model::{Leg, Robot};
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
    let world = sim.world();
    let h = sim.handles();
    if is_input(urdf_path, inputs) {
        return Err(ExportError::WouldOverwrite(urdf_path.to_owned()));
    }
    let mesh_dir = mesh_dir_of(urdf_path);
    let (_, mesh_paths) = write_hulls(&sim, &mesh_dir, inputs)?;
    let mesh_rel = mesh_dir
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());

    let mut x = String::new();
    let s = &cfg.servo;
    let _ = writeln!(
        x,
        "<?xml version=\"1.0\"?>\n<!-- Written by `quadgait export --urdf` from the rapier world \
         quadgait builds (docs/cross-engine.md). Not expressible in URDF, so given here: position \
         servos kp {} N m/rad, kd {} N m s/rad, torque limit {} N m, armature {} kg m2; contact \
         friction {}; floor at z = 0; start body height {} m. -->",
        s.stiffness_nm_per_rad,
        s.damping_nms_per_rad,
        s.max_torque_nm,
        s.armature_kgm2,
        cfg.contact.friction,
        world.bodies[h.body].translation().z
    );
    let _ = writeln!(x, "<robot name=\"quadgait\">");
    // MuJoCo's URDF reader looks meshes up by file name in meshdir; other readers ignore this.
    let _ = writeln!(
        x,
        "  <mujoco><compiler meshdir=\"{mesh_rel}\" strippath=\"true\"/></mujoco>"
    );
    let link = |name: &str, body: RigidBodyHandle| -> String {
        let m = &world.bodies[body].mass_properties().local_mprops;
        // The full tensor about the CoM in the link frame: R diag(I) Rᵀ.
        let r = Mat3::from_quat(m.principal_inertia_local_frame);
        let i = r * Mat3::from_diagonal(m.principal_inertia()) * r.transpose();
        let mut l = format!(
            "  <link name=\"{name}\">\n    <inertial>\n      <origin xyz=\"{}\" rpy=\"0 0 0\"/>\n      \
             <mass value=\"{}\"/>\n      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" \
             iyz=\"{}\" izz=\"{}\"/>\n    </inertial>\n",
            vec3(m.local_com),
            m.mass(),
            i.x_axis.x,
            i.y_axis.x,
            i.z_axis.x,
            i.y_axis.y,
            i.z_axis.y,
            i.z_axis.z
        );
        for (kind, _, c) in &h.parts {
            let col = &world.colliders[*c];
            if col.parent() != Some(body) {
                continue;
            }
            let pose = col.position_wrt_parent().copied().unwrap_or_default();
            let geometry = match col.shape().as_ball() {
                Some(ball) => format!("<sphere radius=\"{}\"/>", ball.radius),
                None => format!("<mesh filename=\"{mesh_rel}/{}.stl\"/>", kind.name()),
            };
            let origin = format!(
                "<origin xyz=\"{}\" rpy=\"{}\"/>",
                vec3(pose.translation),
                rpy(pose.rotation)
            );
            let _ = writeln!(
                l,
                "    <visual>{origin}<geometry>{geometry}</geometry></visual>"
            );
            if col
                .collision_groups()
                .test(world.colliders[h.floor].collision_groups())
            {
                let _ = writeln!(
                    l,
                    "    <collision>{origin}<geometry>{geometry}</geometry></collision>"
                );
            }
        }
        l + "  </link>\n"
    };
    x += &link("body", h.body);
    for leg in Leg::ALL {
        let i = leg.index();
        let chain = [
            ("hip", h.hips[i], "body".to_owned(), h.thighs[i], "thigh"),
            (
                "knee",
                h.knees[i],
                format!("thigh_{}", leg.name()),
                h.shanks[i],
                "shank",
            ),
        ];
        for (joint, jh, parent, body, child) in chain {
            let Some(data) = world
                .multibody_joints
                .get(jh)
                .and_then(|(mb, id)| mb.link(id))
                .map(|l| l.joint.data)
            else {
                return Err(ExportError::Unsupported(format!("{joint} joint missing")));
            };
            let rel = data.local_frame1 * data.local_frame2.inverse();
            let axis: Vec3 = data.local_frame2.rotation * Vec3::X;
            let child = format!("{child}_{}", leg.name());
            x += &link(&child, body);
            let _ = writeln!(
                x,
                "  <joint name=\"{joint}_{}\" type=\"continuous\">\n    <parent link=\"{parent}\"/>\
                 <child link=\"{child}\"/>\n    <origin xyz=\"{}\" rpy=\"{}\"/><axis xyz=\"{}\"/>\n    \
                 <limit effort=\"{}\" velocity=\"100\"/><dynamics damping=\"{}\"/>\n  </joint>",
                leg.name(),
                vec3(rel.translation),
                rpy(rel.rotation),
                vec3(axis),
                s.max_torque_nm,
                s.damping_nms_per_rad
            );
        }
    }
    let _ = writeln!(x, "</robot>");
    std::fs::write(urdf_path, x).map_err(|source| ExportError::Io {
        path: urdf_path.to_owned(),
        source,
    })?;
    Ok(mesh_paths)
}
