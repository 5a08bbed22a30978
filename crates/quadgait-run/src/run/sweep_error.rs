//! Why a sweep did not run to its end, typed so that the command line can tell the input's fault
//! from the run's, and each caller can word a difference of settings for itself.

use std::path::PathBuf;

use crate::output::OutputError;
use crate::run::provenance::{ProvenanceError, SettingsDiff};
use crate::run::sweep::SweepFileError;
use crate::run::table_lock::LockError;
use quadgait_core::model::RobotError;
use quadgait_core::model::input::Malformed;

/// Why a sweep did not run to its end. [`SweepError::is_input`] tells the input's fault from the
/// run's.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The robot does not load.
    #[error(transparent)]
    Robot(#[from] RobotError),
    /// One condition's robot or rule does not build or start.
    #[error("condition {key}: {source}")]
    Condition {
        /// The condition's key.
        key: String,
        /// Why.
        source: RobotError,
    },
    /// The plan sweeps a key twice or plans too many conditions.
    #[error(transparent)]
    Plan(#[from] Malformed),
    /// The table in the folder was made otherwise.
    #[error(
        "{} was made with other settings ({why}); rerun with the same settings, or use another --out",
        .table.display()
    )]
    OtherSettings {
        /// The table.
        table: PathBuf,
        /// How it differs.
        why: Mismatch,
    },
    /// The table holds two different rows for one condition.
    #[error(
        "{} holds two different rows for condition {key}; remove one, or use another --out",
        .table.display()
    )]
    ConflictingRows {
        /// The table.
        table: PathBuf,
        /// The condition.
        key: String,
    },
    /// The table in the folder does not read.
    #[error(transparent)]
    Table(#[from] SweepFileError),
    /// A sidecar does not read, or cannot be made or written.
    #[error(transparent)]
    Sidecar(#[from] ProvenanceError),
    /// The folder cannot be made.
    #[error("cannot create {}: {source}", .path.display())]
    CreateDir {
        /// The folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Writing the table failed.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// Another writer holds the table, or its lock failed.
    #[error(transparent)]
    Lock(#[from] LockError),
    /// The table just written does not read back.
    #[error("{0}")]
    Reread(SweepFileError),
    /// A worker thread panicked.
    #[error("a worker failed")]
    Worker,
}

impl SweepError {
    /// Whether the input was wrong (the robot, the plan, a table in the folder made otherwise)
    /// rather than the run failing (I/O, the table's lock, a worker).
    pub fn is_input(&self) -> bool {
        match self {
            SweepError::Robot(_)
            | SweepError::Condition { .. }
            | SweepError::Plan(_)
            | SweepError::OtherSettings { .. }
            | SweepError::ConflictingRows { .. }
            | SweepError::Table(_) => true,
            SweepError::Sidecar(e) => !matches!(e, ProvenanceError::Write { .. }),
            SweepError::Output(e) => matches!(e, OutputError::Read { .. }),
            SweepError::Lock(e) => e.is_input(),
            SweepError::CreateDir { .. } | SweepError::Reread(_) | SweepError::Worker => false,
        }
    }
}

/// How a table in the sweep's folder differs from what the plan would write.
#[derive(Debug)]
pub enum Mismatch {
    /// It has no sidecar (this one).
    NoSidecar(PathBuf),
    /// Its sidecar records other settings.
    Settings(Box<SettingsDiff>),
    /// It has other columns.
    Columns,
}

impl std::fmt::Display for Mismatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Mismatch::NoSidecar(sidecar) => write!(f, "it has no {}", sidecar.display()),
            Mismatch::Settings(d) => f.write_str(&d.worded("now", "in the table")),
            Mismatch::Columns => f.write_str("other columns"),
        }
    }
}
