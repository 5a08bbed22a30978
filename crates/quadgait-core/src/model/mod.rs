//! The robot of the paper (sections 2.1 and 3.1, Table 1): its configuration, its STL parts and
//! their convex hulls, and the rapier bodies, colliders and servo joints built from them.
//!
//! Owns the *body*; knows nothing of the gait rule (`controller`) or of stepping (`sim`).

pub mod assets;
pub mod build;
pub mod build_impulse;
pub mod catalogue;
pub mod config;
mod config_file;
pub mod input;
mod joints_config;
pub mod mesh;
mod ranges;
mod resolved;
mod servo_config;

use std::path::Path;

pub use config::RobotConfig;
pub use config_file::{ConfigError, ConfigOverride, config_reads_of};
pub use mesh::{MeshError, TriMesh};
pub use resolved::ResolvedRobot;

/// A leg, in the order the paper's figures use everywhere: LF, LH, RF, RH.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Leg {
    /// Left fore.
    LF,
    /// Left hind.
    LH,
    /// Right fore.
    RF,
    /// Right hind.
    RH,
}

impl Leg {
    /// All legs in the conventional order.
    pub const ALL: [Leg; 4] = [Leg::LF, Leg::LH, Leg::RF, Leg::RH];

    /// Index into per-leg arrays.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Front leg?
    pub fn is_front(self) -> bool {
        matches!(self, Leg::LF | Leg::RF)
    }

    /// Left leg?
    pub fn is_left(self) -> bool {
        matches!(self, Leg::LF | Leg::LH)
    }

    /// Lowercase name, as in CSV column names.
    pub fn name(self) -> &'static str {
        match self {
            Leg::LF => "lf",
            Leg::LH => "lh",
            Leg::RF => "rf",
            Leg::RH => "rh",
        }
    }

    /// Uppercase name, as in the paper's figures and every plot's labels.
    pub fn label(self) -> &'static str {
        match self {
            Leg::LF => "LF",
            Leg::LH => "LH",
            Leg::RF => "RF",
            Leg::RH => "RH",
        }
    }

    /// +1 for front legs, −1 for hind legs (sign of the hip's x).
    pub fn fore_aft_sign(self) -> f32 {
        if self.is_front() { 1.0 } else { -1.0 }
    }

    /// +1 for left legs, −1 for right legs (sign of the hip's y).
    pub fn side_sign(self) -> f32 {
        if self.is_left() { 1.0 } else { -1.0 }
    }
}

/// A rigid part of the robot, each with its own STL.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PartKind {
    /// Body structure with the hip servos.
    Body,
    /// The cubic weight.
    Weight,
    /// Part 1, the thigh.
    Thigh,
    /// Part 2, the shank with the knee servo.
    Shank,
    /// The toe force sensor.
    Sensor,
    /// Part 3, the toe tip.
    Toe,
}

impl PartKind {
    /// Every part kind, in a fixed order.
    pub const ALL: [PartKind; 6] = [
        PartKind::Body,
        PartKind::Weight,
        PartKind::Thigh,
        PartKind::Shank,
        PartKind::Sensor,
        PartKind::Toe,
    ];

    /// Lowercase name, as in records and messages.
    pub fn name(self) -> &'static str {
        match self {
            PartKind::Body => "body",
            PartKind::Weight => "weight",
            PartKind::Thigh => "thigh",
            PartKind::Shank => "shank",
            PartKind::Sensor => "sensor",
            PartKind::Toe => "toe",
        }
    }
}

/// A validated robot: its configuration and the meshes it names, loaded once and shared by every
/// simulation built from it (a sweep builds hundreds).
#[derive(Clone, Debug)]
pub struct Robot {
    /// The configuration.
    pub config: RobotConfig,
    /// The meshes, indexed like [`PartKind::ALL`].
    pub meshes: [TriMesh; 6],
}

/// Anything that can go wrong loading a robot.
#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    /// The configuration file.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// One of the meshes.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// A geometry key disagrees with the meshes, which are not scaled from the config.
    #[error(
        "robot config: {key} = {config_mm} mm disagrees with {mesh}, which is built for \
         {mesh_mm:.1} mm; the meshes do not follow the config: author them too \
         (tools/author_meshes.py) or keep the value"
    )]
    Geometry {
        /// The config key.
        key: &'static str,
        /// Its value.
        config_mm: f64,
        /// The mesh file it disagrees with.
        mesh: String,
        /// The value the mesh is built for.
        mesh_mm: f64,
    },
}

/// How far a geometry key may be from what its mesh is built for.
pub const GEOMETRY_TOLERANCE_MM: f64 = 0.5;

impl Robot {
    /// Loads the configuration at `path` and the meshes it names (relative to it).
    pub fn load(path: &Path) -> Result<Self, RobotError> {
        Self::load_with(path, &[])
    }

    /// Loads the configuration at `path` with `overrides` applied, and its meshes.
    pub fn load_with(path: &Path, overrides: &[ConfigOverride]) -> Result<Self, RobotError> {
        let config = RobotConfig::load_with(path, overrides)?;
        Self::from_config(config, path.parent().unwrap_or(Path::new(".")))
    }

    /// The shipped robot, `assets/robot.toml`.
    pub fn load_default() -> Result<Self, RobotError> {
        Self::load(&RobotConfig::default_path())
    }

    /// Loads the meshes of an already parsed configuration, relative to `dir`.
    pub fn from_config(config: RobotConfig, dir: &Path) -> Result<Self, RobotError> {
        let mesh = |kind: PartKind| TriMesh::load_stl_mm(&dir.join(config.mesh_path(kind)));
        let meshes = [
            mesh(PartKind::Body)?,
            mesh(PartKind::Weight)?,
            mesh(PartKind::Thigh)?,
            mesh(PartKind::Shank)?,
            mesh(PartKind::Sensor)?,
            mesh(PartKind::Toe)?,
        ];
        let robot = Robot { config, meshes };
        robot.check_geometry()?;
        Ok(robot)
    }

    /// The lengths the joints and the toe contact are built from (config) must be those the
    /// meshes are built for (the conventions of `tools/author_meshes.py`): the thigh spans hip
    /// axis to knee axis inside a bracket of equal margins above and below; the shank reaches
    /// from the knee axis to the sensor, whose top is `sensor.zmax` above the toe centre; the toe
    /// is a sphere about its origin.
    fn check_geometry(&self) -> Result<(), RobotError> {
        let (t_lo, t_hi) = self.mesh(PartKind::Thigh).aabb();
        let (s_lo, _) = self.mesh(PartKind::Shank).aabb();
        let (_, n_hi) = self.mesh(PartKind::Sensor).aabb();
        let toe = self.mesh(PartKind::Toe).aabb_size();
        let l = &self.config.leg;
        let mm = |m: f32| f64::from(m) * 1e3;
        for (key, config_mm, kind, mesh_mm) in [
            (
                "leg.thigh_length_mm",
                l.thigh_length_mm,
                PartKind::Thigh,
                mm(-t_lo.z - t_hi.z),
            ),
            (
                "leg.shank_length_mm",
                l.shank_length_mm,
                PartKind::Shank,
                mm(n_hi.z - s_lo.z),
            ),
            (
                "leg.toe_radius_mm",
                l.toe_radius_mm,
                PartKind::Toe,
                mm(toe.max_element() / 2.0),
            ),
        ] {
            if (config_mm - mesh_mm).abs() > GEOMETRY_TOLERANCE_MM {
                return Err(RobotError::Geometry {
                    key,
                    config_mm,
                    mesh: self.config.mesh_path(kind).display().to_string(),
                    mesh_mm,
                });
            }
        }
        Ok(())
    }

    /// The mesh of a part.
    pub fn mesh(&self, kind: PartKind) -> &TriMesh {
        let i = PartKind::ALL
            .iter()
            .position(|k| *k == kind)
            .unwrap_or_default();
        &self.meshes[i]
    }
}

impl RobotConfig {
    /// The STL file of a part, as written in the configuration.
    pub fn mesh_path(&self, kind: PartKind) -> &Path {
        match kind {
            PartKind::Body => &self.body.mesh,
            PartKind::Weight => &self.weight.mesh,
            PartKind::Thigh => &self.leg.thigh_mesh,
            PartKind::Shank => &self.leg.shank_mesh,
            PartKind::Sensor => &self.leg.sensor_mesh,
            PartKind::Toe => &self.leg.toe_mesh,
        }
    }
}
