//! The robot as the rapier world holds it, read once for the MJCF and URDF writers: each link's
//! mass properties and geoms, each joint's frame and axis, each servo's actuator, the start
//! state. The writers only format it, so both exports describe the same simulated robot (why from
//! the world and not the config: [`super::mjcf`]). Also what both share: their error, the
//! contact softness in MuJoCo's terms, the hull meshes and the number formats.

use std::path::{Path, PathBuf};

use super::TempFile;

use glam::{Quat, Vec3};
use rapier3d::prelude::*;

use quadgait_core::controller::GaitRule;
use quadgait_core::model::RobotConfig;
use quadgait_core::model::build::ServoJoint;
use quadgait_core::model::build_impulse::revolute_angle_rad;
use quadgait_core::model::config::{JointModel, ServoConfig};
use quadgait_core::model::{Leg, PartKind};
use quadgait_core::sim::Simulation;

/// What the exports are written from.
#[derive(Clone, Debug)]
pub struct ExportedRobot {
    /// The body structure first, then each leg's thigh and shank (LF, LH, RF, RH).
    pub links: Vec<ExportedLink>,
    /// Each leg's hip (body → thigh) and knee (thigh → shank), in the links' order.
    pub joints: Vec<ExportedJoint>,
    /// The servo driving each joint, in the joints' order.
    pub actuators: Vec<ExportedActuator>,
    /// The body structure's start pose in the world (translation m, rotation).
    pub root_pose: Pose,
    /// The rule's start targets, hip and knee of each leg in the joints' order, radians.
    pub start_targets_rad: Vec<f64>,
}

/// One rigid link: its mass properties in its own frame and the geoms attached to it.
#[derive(Clone, Debug)]
pub struct ExportedLink {
    /// `body`, `thigh_LF`, `shank_RH`, …
    pub name: String,
    /// Mass, kg.
    pub mass_kg: f32,
    /// Centre of mass in the link frame, m.
    pub com_m: Vec3,
    /// The principal axes' frame in the link frame.
    pub inertia_frame: Quat,
    /// Principal moments of inertia, kg·m².
    pub principal_inertia: Vec3,
    /// The colliders on it.
    pub geoms: Vec<ExportedGeom>,
}

/// One collider of a link, in the link's frame.
#[derive(Clone, Debug)]
pub struct ExportedGeom {
    /// `body`, `weight`, `toe_LF`, …
    pub name: String,
    /// The part it is (its hull mesh is named after it).
    pub kind: PartKind,
    /// A sphere of this radius (m), else the part's convex hull.
    pub sphere_radius_m: Option<f32>,
    /// Pose in the link frame.
    pub pose: Pose,
    /// Whether it collides with the floor.
    pub collides: bool,
    /// Its friction coefficient.
    pub friction: f32,
}

/// One servo joint: a hinge from its parent link to its child.
#[derive(Clone, Debug)]
pub struct ExportedJoint {
    /// `hip_LF`, `knee_RH`, …
    pub name: String,
    /// Index of the parent link in [`ExportedRobot::links`].
    pub parent: usize,
    /// Index of the child link.
    pub child: usize,
    /// The child's frame in the parent's at q = 0.
    pub frame: Pose,
    /// The hinge axis in the child's frame.
    pub axis: Vec3,
    /// The start angle, rad.
    pub start_q_rad: f64,
}

/// One joint's servo: the config's class and constants.
#[derive(Clone, Debug)]
pub struct ExportedActuator {
    /// The joint it drives (its name too).
    pub joint: String,
    /// The servo.
    pub servo: ServoConfig,
}

impl ExportedRobot {
    /// Reads `sim`'s world at its start.
    pub fn read(sim: &Simulation, servo: &ServoConfig) -> Result<Self, ExportError> {
        let world = sim.world();
        let h = sim.handles();
        let mut links = vec![link(sim, "body".into(), h.body, None)];
        let mut joints = Vec::new();
        for leg in Leg::ALL {
            let i = leg.index();
            let chain = [
                ("hip", h.hips[i], h.thighs[i], "thigh"),
                ("knee", h.knees[i], h.shanks[i], "shank"),
            ];
            let mut parent = 0;
            for (joint_name, jh, bh, body_name) in chain {
                let child = links.len();
                links.push(link(
                    sim,
                    format!("{body_name}_{}", leg.name()),
                    bh,
                    Some(leg),
                ));
                joints.push(joint(
                    world,
                    jh,
                    format!("{joint_name}_{}", leg.name()),
                    parent,
                    child,
                )?);
                parent = child;
            }
        }
        let actuators = joints
            .iter()
            .map(|j| ExportedActuator {
                joint: j.name.clone(),
                servo: servo.clone(),
            })
            .collect();
        let start_targets_rad = sim
            .controller()
            .joint_targets()
            .iter()
            .flat_map(|q| [q.hip_rad, q.knee_rad])
            .collect();
        Ok(ExportedRobot {
            links,
            joints,
            actuators,
            root_pose: *world.bodies[h.body].position(),
            start_targets_rad,
        })
    }
}

/// The link of rapier body `body` (of `leg`, for its geoms' names).
fn link(sim: &Simulation, name: String, body: RigidBodyHandle, leg: Option<Leg>) -> ExportedLink {
    let world = sim.world();
    let h = sim.handles();
    let m = &world.bodies[body].mass_properties().local_mprops;
    let floor_groups = world.colliders[h.floor].collision_groups();
    let geoms = h
        .parts
        .iter()
        .filter(|(_, _, c)| world.colliders[*c].parent() == Some(body))
        .map(|(kind, part_leg, c)| {
            let col = &world.colliders[*c];
            ExportedGeom {
                name: match part_leg.or(leg) {
                    Some(l) => format!("{}_{}", kind.name(), l.name()),
                    None => kind.name().to_owned(),
                },
                kind: *kind,
                sphere_radius_m: col.shape().as_ball().map(|b| b.radius),
                pose: col.position_wrt_parent().copied().unwrap_or_default(),
                collides: col.collision_groups().test(floor_groups),
                friction: col.friction(),
            }
        })
        .collect();
    ExportedLink {
        name,
        mass_kg: m.mass(),
        com_m: m.local_com,
        inertia_frame: m.principal_inertia_local_frame,
        principal_inertia: m.principal_inertia(),
        geoms,
    }
}

/// The hinge of servo joint `jh`: a multibody link's joint, or an impulse joint, whose start
/// angle is read from its bodies (both describe the same hinge; see [`JOINTS_NOTE`]).
fn joint(
    world: &PhysicsWorld,
    jh: ServoJoint,
    name: String,
    parent: usize,
    child: usize,
) -> Result<ExportedJoint, ExportError> {
    let missing = || ExportError::Unsupported(format!("{name} joint missing"));
    let (data, start_q_rad) = match jh {
        ServoJoint::Multibody(h) => {
            let link = world
                .multibody_joints
                .get(h)
                .and_then(|(mb, id)| mb.link(id))
                .ok_or_else(missing)?;
            let q = link.joint.coords()[quadgait_core::model::build::SERVO_DOF_AXIS];
            (&link.joint.data, q)
        }
        ServoJoint::Impulse(h) => {
            let joint = world.impulse_joints.get(h).ok_or_else(missing)?;
            let rot = |b| {
                world
                    .bodies
                    .get(b)
                    .map(|b| *b.rotation())
                    .ok_or_else(missing)
            };
            let q = revolute_angle_rad(&joint.data, rot(joint.body1())?, rot(joint.body2())?);
            (&joint.data, q)
        }
    };
    Ok(ExportedJoint {
        frame: data.local_frame1 * data.local_frame2.inverse(),
        axis: data.local_frame2.rotation * Vec3::X,
        start_q_rad: f64::from(start_q_rad),
        name,
        parent,
        child,
    })
}

/// What an export says when the robot is built of impulse joints (`physics.joints =
/// "impulse"`): MJCF and URDF describe a tree of links and hinges (reduced coordinates), so they
/// carry the robot's links, hinges and servos but not rapier's joint constraints or their
/// softness; MuJoCo simulates the export as a tree, like the default multibody.
pub const JOINTS_NOTE: &str = "physics.joints = impulse (rapier's maximal-coordinate joints, \
     CoppeliaSim's construction) is not expressible here: this file holds the same links, hinges \
     and servos as a reduced-coordinate tree, as for physics.joints = multibody; the joints' \
     softness (physics.joint_natural_frequency_hz, physics.joint_damping_ratio) is not exported";

/// [`JOINTS_NOTE`] when `cfg` builds impulse joints, else nothing.
pub fn joints_note(cfg: &RobotConfig) -> Option<&'static str> {
    (cfg.physics.joints == JointModel::Impulse).then_some(JOINTS_NOTE)
}

impl From<crate::output::OutputError> for ExportError {
    fn from(e: crate::output::OutputError) -> Self {
        match e {
            crate::output::OutputError::Io { path, source } => ExportError::Io { path, source },
            crate::output::OutputError::Read { path, why } => ExportError::Io {
                path,
                source: std::io::Error::other(why),
            },
        }
    }
}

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

pub(crate) fn list(values: impl IntoIterator<Item = f64>) -> String {
    values
        .into_iter()
        .map(|v| v.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

/// An error when `out` is one of `inputs` (by device and inode, as the output policy tells it:
/// links and hard links included); an output that does not exist yet cannot be an input.
pub(crate) fn refuse_input(out: &Path, inputs: &[PathBuf]) -> Result<(), ExportError> {
    if inputs.iter().any(|i| crate::output::same_file(out, i)) {
        return Err(ExportError::WouldOverwrite(out.to_owned()));
    }
    Ok(())
}

/// The hull meshes of an export: written whole to temp files beside their places, put in place
/// together with the model by [`PendingMeshes::commit`]. Dropped uncommitted (any failure on
/// the way) they leave nothing behind, nor the mesh folder where the export made it.
pub(crate) struct PendingMeshes {
    /// The part kinds written, in order.
    pub kinds: Vec<PartKind>,
    /// Where each goes.
    pub paths: Vec<PathBuf>,
    temps: Vec<TempFile>,
    made_dir: Option<PathBuf>,
}

impl PendingMeshes {
    /// Puts the meshes in place, then `model`: the model never names a mesh that is not there.
    pub fn commit(mut self, model: TempFile) -> Result<Vec<PathBuf>, ExportError> {
        let io = |path: &Path| {
            let path = path.to_owned();
            move |source| ExportError::Io { path, source }
        };
        for (t, path) in std::mem::take(&mut self.temps).into_iter().zip(&self.paths) {
            t.commit().map_err(io(path))?;
        }
        let model_path = model.dest().to_owned();
        model.commit().map_err(io(&model_path))?;
        self.made_dir = None;
        Ok(std::mem::take(&mut self.paths))
    }
}

impl Drop for PendingMeshes {
    fn drop(&mut self) {
        self.temps.clear();
        if let Some(dir) = &self.made_dir {
            let _ = std::fs::remove_dir(dir);
        }
    }
}

/// Writes one STL per part kind that collides as a hull for `mesh_dir` (the four legs' hulls
/// are the same shape in the same local frame), never over one of `inputs`; nothing is in place
/// until the [`PendingMeshes`] are committed.
pub(crate) fn write_hulls(
    sim: &Simulation,
    mesh_dir: &Path,
    inputs: &[PathBuf],
) -> Result<PendingMeshes, ExportError> {
    let world = sim.world();
    let mut pending = PendingMeshes {
        kinds: Vec::new(),
        paths: Vec::new(),
        temps: Vec::new(),
        made_dir: None,
    };
    for (kind, _, c) in &sim.handles().parts {
        let Some(hull) = world.colliders[*c].shape().as_convex_polyhedron() else {
            continue;
        };
        if pending.kinds.contains(kind) {
            continue;
        }
        let path = mesh_dir.join(format!("{}.stl", kind.name()));
        refuse_input(&path, inputs)?;
        let io = |source| ExportError::Io {
            path: path.clone(),
            source,
        };
        if !mesh_dir.exists() {
            std::fs::create_dir_all(mesh_dir).map_err(io)?;
            pending.made_dir = Some(mesh_dir.to_owned());
        }
        let tmp = TempFile::beside(&path, "").map_err(io)?;
        write_hull_stl(tmp.path(), hull).map_err(io)?;
        pending.temps.push(tmp);
        pending.paths.push(path);
        pending.kinds.push(*kind);
    }
    Ok(pending)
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
    stl_io::write_stl(&mut file, tris.iter())?;
    file.into_inner().map_err(|e| e.into_error())?.sync_all()
}
