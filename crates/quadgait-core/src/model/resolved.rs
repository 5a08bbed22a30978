//! The robot of one command, read, checked and resolved once and passed down as a value: the
//! output policy, the plan, the resume and the sidecar all see this one reading, so a file
//! edited while a sweep starts cannot give its rows one robot and its sidecar another.

use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

use super::mesh::{TriMesh, read_stl_bytes};
use super::{ConfigError, ConfigOverride, PartKind, Robot, RobotConfig, RobotError};

/// A robot config file with its `--set` changes applied, its meshes loaded and hashed.
#[derive(Clone, Debug)]
pub struct ResolvedRobot {
    /// The config file, as given.
    pub path: PathBuf,
    /// The changes applied to it, in order.
    pub overrides: Vec<ConfigOverride>,
    /// The file's text as read: further changes (a sweep's config axes) resolve from it.
    text: String,
    /// Every value a run reads, the optional sections' defaults written out: the sidecar's
    /// `[settings.robot]`.
    pub table: toml::Table,
    /// The checked config and its meshes.
    pub robot: Robot,
    /// `sha256:HEX` of each mesh file, in [`PartKind::ALL`]'s order: the sidecar's
    /// `[settings.meshes]`.
    pub mesh_sha256: [String; 6],
}

impl ResolvedRobot {
    /// Reads the config at `path` once, applies `overrides`, checks it, and loads its meshes
    /// (relative to it), each file read once for both its triangles and its hash.
    pub fn load(path: &Path, overrides: &[ConfigOverride]) -> Result<Self, RobotError> {
        let text = RobotConfig::read_text(path)?;
        let config = RobotConfig::from_toml_with(&text, path, overrides)?;
        let table = RobotConfig::resolved_table_of(&text, path, overrides)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let mut meshes = Vec::with_capacity(PartKind::ALL.len());
        let mut hashes = Vec::with_capacity(PartKind::ALL.len());
        for kind in PartKind::ALL {
            let file = dir.join(config.mesh_path(kind));
            let bytes = read_stl_bytes(&file)?;
            let hex: String = Sha256::digest(&bytes)
                .iter()
                .map(|b| format!("{b:02x}"))
                .collect();
            hashes.push(format!("sha256:{hex}"));
            meshes.push(TriMesh::from_stl_bytes_mm(&file, bytes)?);
        }
        let robot = Robot {
            config,
            meshes: meshes.try_into().map_err(|_| unreachable_count())?,
        };
        robot.check_geometry()?;
        Ok(ResolvedRobot {
            path: path.to_owned(),
            overrides: overrides.to_vec(),
            text,
            table,
            robot,
            mesh_sha256: hashes.try_into().map_err(|_| unreachable_count())?,
        })
    }

    /// The config with `more` changes after this robot's own, resolved from the text already
    /// read (no file is read again); the meshes stay this robot's.
    pub fn config_with(&self, more: &[ConfigOverride]) -> Result<RobotConfig, ConfigError> {
        let all = [self.overrides.as_slice(), more].concat();
        RobotConfig::from_toml_with(&self.text, &self.path, &all)
    }

    /// [`ResolvedRobot::config_with`] as a robot, with this robot's meshes.
    pub fn robot_with(&self, more: &[ConfigOverride]) -> Result<Robot, RobotError> {
        if more.is_empty() {
            return Ok(self.robot.clone());
        }
        let robot = Robot {
            config: self.config_with(more)?,
            meshes: self.robot.meshes.clone(),
        };
        robot.check_geometry()?;
        Ok(robot)
    }

    /// This file with `more` changes after its own, as a resolved robot of its own (the
    /// convergence check's refined settings), from the text already read.
    pub fn with_overrides(&self, more: &[ConfigOverride]) -> Result<ResolvedRobot, RobotError> {
        let overrides = [self.overrides.as_slice(), more].concat();
        Ok(ResolvedRobot {
            path: self.path.clone(),
            table: RobotConfig::resolved_table_of(&self.text, &self.path, &overrides)?,
            robot: self.robot_with(more)?,
            overrides,
            text: self.text.clone(),
            mesh_sha256: self.mesh_sha256.clone(),
        })
    }
}

/// `PartKind::ALL` has six kinds, so the six meshes always fit; an error, not a panic, if not.
fn unreachable_count() -> RobotError {
    RobotError::Config(ConfigError::Parse {
        path: PathBuf::from("<meshes>"),
        message: "not one mesh per part".into(),
    })
}
