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

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use glam::{Quat, Vec3};
use rapier3d::prelude::*;

use quadgait_core::controller::{GaitController, GaitParams};
use quadgait_core::model::config::{ControllerKind, ServoModel};
use quadgait_core::model::{Leg, PartKind, Robot, RobotConfig};
use quadgait_core::sim::Simulation;

/// What can go wrong exporting.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The robot or its rule could not be built.
    #[error(transparent)]
    Config(#[from] quadgait_core::model::ConfigError),
    /// An output file would replace one of the robot's input files.
    #[error("refusing to overwrite input file {0}")]
    WouldOverwrite(PathBuf),
    /// Something the export needs is not there (a tegotae robot, an unexpected shape).
    #[error("cannot export: {0}")]
    Unsupported(String),
    /// Writing failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

/// MuJoCo's contact softness `solref = (timeconst, dampratio)` mapped from rapier's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactSolref {
    /// rapier's contact natural frequency (toe against the static floor), Hz.
    pub natural_frequency_hz: f64,
    /// rapier's contact damping ratio.
    pub damping_ratio: f64,
    /// MuJoCo's time constant, `1 / (2π f ζ)`, seconds.
    pub timeconst_s: f64,
    /// MuJoCo's damping ratio, `ζ`.
    pub dampratio: f64,
}

impl ContactSolref {
    /// The time constant MuJoCo actually uses at `timestep_s`: it clamps it to at least twice the
    /// time step (`mjENBL_REFSAFE`, on by default), which makes contacts softer than rapier's.
    pub fn effective_timeconst_s(&self, timestep_s: f64) -> f64 {
        self.timeconst_s.max(2.0 * timestep_s)
    }
}

/// The one place rapier's contact softness becomes MuJoCo's `solref`. Both are mass-normalised
/// spring-dampers on the penetration: rapier's `SpringCoefficients { natural_frequency f,
/// damping_ratio ζ }` gives ω = 2πf and damping 2ζω; MuJoCo's `(timeconst τ, dampratio ζ)` gives
/// stiffness 1/(τζ)² and damping 2/τ, so ω = 1/(τζ), i.e. τ = 1/(2πfζ). The floor is a static
/// collider; quadgait sets rapier's contact softness from `contact.natural_frequency_hz` and
/// `contact.damping_ratio` (model::build), so the same two numbers are written here.
pub fn contact_solref(config: &RobotConfig) -> ContactSolref {
    let f = config.contact.natural_frequency_hz;
    let zeta = config.contact.damping_ratio;
    ContactSolref {
        natural_frequency_hz: f,
        damping_ratio: zeta,
        timeconst_s: 1.0 / (std::f64::consts::TAU * f * zeta),
        dampratio: zeta,
    }
}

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

/// The folder the meshes of `mjcf_path` go to: its stem + `_meshes`, beside it.
pub fn mesh_dir_of(mjcf_path: &Path) -> PathBuf {
    let stem = mjcf_path
        .file_stem()
        .map_or_else(|| "robot".into(), |s| s.to_string_lossy().into_owned());
    mjcf_path.with_file_name(format!("{stem}_meshes"))
}

/// `w x y z`, MuJoCo's quaternion order.
pub(crate) fn quat(q: Quat) -> String {
    format!("{} {} {} {}", q.w, q.x, q.y, q.z)
}

pub(crate) fn vec3(v: Vec3) -> String {
    format!("{} {} {}", v.x, v.y, v.z)
}

pub(super) fn list(values: impl IntoIterator<Item = f64>) -> String {
    values
        .into_iter()
        .map(|v| v.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

/// True when `out` names the same file as one of `inputs` (compared canonically, so `./a` and
/// `a` match); an output that does not exist yet cannot be an input.
pub(crate) fn is_input(out: &Path, inputs: &[PathBuf]) -> bool {
    let Ok(out) = out.canonicalize() else {
        return false;
    };
    inputs
        .iter()
        .any(|i| i.canonicalize().is_ok_and(|i| i == out))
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
    let world = sim.world();
    let h = sim.handles();
    let mesh_dir = mesh_dir_of(mjcf_path);
    let io = |path: &Path| {
        let path = path.to_owned();
        move |source| ExportError::Io { path, source }
    };
    if is_input(mjcf_path, inputs) {
        return Err(ExportError::WouldOverwrite(mjcf_path.to_owned()));
    }

    let (written, mesh_paths) = write_hulls(&sim, &mesh_dir, inputs)?;

    let solref = contact_solref(cfg);
    let sr = format!("{} {}", solref.timeconst_s, solref.dampratio);
    let friction = cfg.contact.friction;
    let floor_groups = world.colliders[h.floor].collision_groups();
    let mesh_rel = mesh_dir
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());

    let mut x = String::new();
    let _ = writeln!(
        x,
        "<!-- Written by `quadgait export --mjcf` from the rapier world quadgait builds: masses, \
         CoMs, inertias and hulls are rapier's. See docs/cross-engine.md. -->"
    );
    let _ = writeln!(x, "<mujoco model=\"quadgait\">");
    let _ = writeln!(
        x,
        "  <compiler angle=\"radian\" inertiafromgeom=\"false\" meshdir=\"{mesh_rel}\"/>"
    );
    let _ = writeln!(
        x,
        "  <option timestep=\"{}\" gravity=\"0 0 {}\" integrator=\"implicitfast\"/>",
        cfg.physics.physics_dt_s(),
        -cfg.physics.gravity_m_s2
    );
    let _ = writeln!(x, "  <asset>");
    for kind in &written {
        let n = kind.name();
        let _ = writeln!(x, "    <mesh name=\"{n}\" file=\"{n}.stl\"/>");
    }
    let _ = writeln!(x, "  </asset>");
    let _ = writeln!(x, "  <worldbody>");
    let _ = writeln!(
        x,
        "    <geom name=\"floor\" type=\"plane\" size=\"{0} {0} 0.1\" contype=\"1\" conaffinity=\"2\" \
         condim=\"3\" friction=\"{friction} 0 0\" solref=\"{sr}\"/>",
        quadgait_core::model::build::FLOOR_HALF_SIZE_M
    );

    // Geoms of one rapier body, in its own frame.
    let geoms = |body: RigidBodyHandle, leg: Option<Leg>, indent: &str| -> String {
        let mut g = String::new();
        for (kind, part_leg, c) in &h.parts {
            let col = &world.colliders[*c];
            if col.parent() != Some(body) {
                continue;
            }
            let pose = col.position_wrt_parent().copied().unwrap_or_default();
            let collides = col.collision_groups().test(floor_groups);
            let (ct, ca) = if collides { (2, 1) } else { (0, 0) };
            let name = match part_leg.or(leg) {
                Some(l) => format!("{}_{}", kind.name(), l.name()),
                None => kind.name().to_owned(),
            };
            let shape = if let Some(ball) = col.shape().as_ball() {
                format!("type=\"sphere\" size=\"{}\"", ball.radius)
            } else {
                format!("type=\"mesh\" mesh=\"{}\"", kind.name())
            };
            let _ = writeln!(
                g,
                "{indent}<geom name=\"{name}\" {shape} pos=\"{}\" quat=\"{}\" contype=\"{ct}\" \
                 conaffinity=\"{ca}\" condim=\"3\" friction=\"{} 0 0\" solref=\"{sr}\"/>",
                vec3(pose.translation),
                quat(pose.rotation),
                col.friction()
            );
        }
        g
    };
    let inertial = |body: RigidBodyHandle, indent: &str| -> String {
        let m = &world.bodies[body].mass_properties().local_mprops;
        format!(
            "{indent}<inertial pos=\"{}\" quat=\"{}\" mass=\"{}\" diaginertia=\"{}\"/>\n",
            vec3(m.local_com),
            quat(m.principal_inertia_local_frame),
            m.mass(),
            vec3(m.principal_inertia())
        )
    };

    let body_pose = world.bodies[h.body].position();
    let _ = writeln!(
        x,
        "    <body name=\"body\" pos=\"{}\" quat=\"{}\">",
        vec3(body_pose.translation),
        quat(body_pose.rotation)
    );
    let _ = writeln!(x, "      <freejoint name=\"root\"/>");
    x += &inertial(h.body, "      ");
    x += &geoms(h.body, None, "      ");
    let servo = &cfg.servo;
    // The spring servo (rapier's joint spring, its rest angle clamped so the spring never pulls
    // harder than tau_max) has passive, unclamped damping: joint damping + a kp-only actuator
    // clamped by forcerange is the same law. The motor servo clamps the whole PD: kv goes into
    // the actuator (MuJoCo >= 3) and forcerange clamps both.
    let (joint_damping, actuator_kv) = match servo.model {
        ServoModel::Spring => (servo.damping_nms_per_rad, 0.0),
        ServoModel::Motor => (0.0, servo.damping_nms_per_rad),
        ServoModel::PositionLoop => (0.0, 0.0),
    };
    let mut qpos_joints = Vec::new();
    let mut actuators = String::new();
    for leg in Leg::ALL {
        let i = leg.index();
        let mut indent = String::from("      ");
        let links = [
            ("hip", h.hips[i], h.thighs[i], "thigh"),
            ("knee", h.knees[i], h.shanks[i], "shank"),
        ];
        for (joint_name, jh, bh, body_name) in links {
            let Some((mb, id)) = world.multibody_joints.get(jh) else {
                return Err(ExportError::Unsupported(format!(
                    "{joint_name} joint missing"
                )));
            };
            let Some(link) = mb.link(id) else {
                return Err(ExportError::Unsupported(format!(
                    "{joint_name} link missing"
                )));
            };
            let data = &link.joint.data;
            // The child's frame in its parent's at q = 0, and the hinge axis in the child's frame.
            let rel = data.local_frame1 * data.local_frame2.inverse();
            let axis = data.local_frame2.rotation * Vec3::X;
            qpos_joints.push(f64::from(link.joint.coords()[3]));
            let name = format!("{joint_name}_{}", leg.name());
            let _ = writeln!(
                x,
                "{indent}<body name=\"{body_name}_{}\" pos=\"{}\" quat=\"{}\">",
                leg.name(),
                vec3(rel.translation),
                quat(rel.rotation)
            );
            indent.push_str("  ");
            let _ = writeln!(
                x,
                "{indent}<joint name=\"{name}\" type=\"hinge\" axis=\"{}\" limited=\"false\" \
                 armature=\"{}\" damping=\"{joint_damping}\"/>",
                vec3(axis),
                servo.armature_kgm2
            );
            x += &inertial(bh, &indent);
            x += &geoms(bh, Some(leg), &indent);
            actuators += &actuator(&name, servo, actuator_kv);
        }
        for _ in 0..2 {
            indent.truncate(indent.len() - 2);
            let _ = writeln!(x, "{indent}</body>");
        }
    }
    let _ = writeln!(x, "    </body>");
    let _ = writeln!(x, "  </worldbody>");
    let _ = writeln!(x, "  <actuator>\n{actuators}  </actuator>");
    let root = [
        body_pose.translation.x,
        body_pose.translation.y,
        body_pose.translation.z,
        body_pose.rotation.w,
        body_pose.rotation.x,
        body_pose.rotation.y,
        body_pose.rotation.z,
    ]
    .map(f64::from);
    let starts = sim.controller().joint_targets();
    let _ = writeln!(
        x,
        "  <keyframe>\n    <key name=\"start\" qpos=\"{} {}\" ctrl=\"{}\"/>\n  </keyframe>",
        list(root),
        list(qpos_joints),
        list(starts.iter().flat_map(|q| [q.hip_rad, q.knee_rad]))
    );
    x += &super::mjcf_custom::custom(robot, params, &sim, solref)?;
    let _ = writeln!(x, "</mujoco>");
    std::fs::write(mjcf_path, x).map_err(io(mjcf_path))?;
    Ok(MjcfExport {
        mjcf_path: mjcf_path.to_owned(),
        mesh_paths,
        total_mass_kg: sim.robot_mass_kg(),
        solref,
    })
}

/// One servo's actuator. The position-loop servo is MuJoCo's velocity actuator (kv, the force
/// range) whose control `tools/mujoco_check.py` sets before every physics step to
/// `clamp(P/h·(q* − q), ±max speed)` (`qg_servo_loop` in `<custom>`), as `sim` does.
fn actuator(
    name: &str,
    servo: &quadgait_core::model::config::ServoConfig,
    actuator_kv: f64,
) -> String {
    let range = format!("{} {}", -servo.max_torque_nm, servo.max_torque_nm);
    match servo.model {
        ServoModel::PositionLoop => format!(
            "    <velocity name=\"{name}\" joint=\"{name}\" kv=\"{}\" forcelimited=\"true\" \
             forcerange=\"{range}\"/>\n",
            servo.loop_velocity_gain_nms_per_rad
        ),
        ServoModel::Spring | ServoModel::Motor => format!(
            "    <position name=\"{name}\" joint=\"{name}\" kp=\"{}\" kv=\"{actuator_kv}\" \
             forcelimited=\"true\" forcerange=\"{range}\"/>\n",
            servo.stiffness_nm_per_rad
        ),
    }
}

/// Writes one STL per part kind that collides as a hull into `mesh_dir` (the four legs' hulls
/// are the same shape in the same local frame), never over one of `inputs`.
pub(crate) fn write_hulls(
    sim: &Simulation,
    mesh_dir: &Path,
    inputs: &[PathBuf],
) -> Result<(Vec<PartKind>, Vec<PathBuf>), ExportError> {
    let world = sim.world();
    let mut mesh_paths = Vec::new();
    let mut written: Vec<PartKind> = Vec::new();
    for (kind, _, c) in &sim.handles().parts {
        let Some(hull) = world.colliders[*c].shape().as_convex_polyhedron() else {
            continue;
        };
        if written.contains(kind) {
            continue;
        }
        let path = mesh_dir.join(format!("{}.stl", kind.name()));
        if is_input(&path, inputs) {
            return Err(ExportError::WouldOverwrite(path));
        }
        let io = |source| ExportError::Io {
            path: path.clone(),
            source,
        };
        std::fs::create_dir_all(mesh_dir).map_err(io)?;
        write_hull_stl(&path, hull).map_err(io)?;
        mesh_paths.push(path);
        written.push(*kind);
    }
    Ok((written, mesh_paths))
}

/// A convex hull as a binary STL in metres, outward normals from the winding.
fn write_hull_stl(path: &Path, hull: &ConvexPolyhedron) -> std::io::Result<()> {
    let (vertices, faces) = hull.to_trimesh();
    let tris: Vec<stl_io::Triangle> = faces
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|i| vertices[i as usize]);
            let n = (b - a).cross(c - a).normalize_or_zero();
            stl_io::Triangle {
                normal: stl_io::Vector::new(n.to_array()),
                vertices: [a, b, c].map(|v| stl_io::Vector::new(v.to_array())),
            }
        })
        .collect();
    let mut file = std::io::BufWriter::new(std::fs::File::create(path)?);
    stl_io::write_stl(&mut file, tris.iter())
}
