//! Files: the per-step run CSV (`run_csv`, its writer and reader), the charts (`charts`), and the
//! robot for MuJoCo (`mjcf`, `urdf`).

pub mod charts;
pub mod mjcf;
pub mod run_csv;
pub mod urdf;

use std::io::Write;
use std::path::{Path, PathBuf};

pub use run_csv::{RUN_CSV_HEADER, RUN_CSV_POSE_COLUMNS, RunCsvWriter};

/// Errors writing or reading a file; each names it.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// Could not create or write the file.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A file could not be read or parsed.
    #[error("cannot read {path}: {why}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why, with the line where one applies.
        why: String,
    },
}

/// Writes a whole text file (small outputs).
pub fn write_text(path: &Path, text: &str) -> Result<(), OutputError> {
    std::fs::File::create(path)
        .and_then(|mut f| f.write_all(text.as_bytes()))
        .map_err(|source| OutputError::Io {
            path: path.to_owned(),
            source,
        })
}
