//! Files: the output policy (`policy`) and whole-file writes every writer shares, the per-step
//! run CSV (`run_csv`, its writer and reader), the robot for MuJoCo (`mjcf`, `urdf`), and with the
//! `clip` feature animated clips (`clip`).

#[cfg(feature = "clip")]
pub mod clip;
pub mod export_model;
pub mod mjcf;
mod mjcf_custom;
pub mod policy;
pub mod run_csv;
pub mod urdf;
mod xml;

use std::io::Write;
use std::path::{Path, PathBuf};

pub use run_csv::{
    RUN_CSV_FORCE_COLUMNS, RUN_CSV_HEADER, RUN_CSV_POSE_COLUMNS, RunCsvWriter, run_csv_columns,
};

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

/// Writes a whole text file through a temp file in the same folder renamed over `path`, so a
/// reader never sees it half written. Refuses to replace anything but a regular file (a
/// symlink, a device such as `/dev/full`); the temp file is removed when any step fails.
pub fn write_text_atomic(path: &Path, text: &str) -> Result<(), OutputError> {
    let io = |source| OutputError::Io {
        path: path.to_owned(),
        source,
    };
    ensure_replaceable(path).map_err(io)?;
    let tmp = temp_beside(path, "");
    let written = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(text.as_bytes()).and_then(|()| f.sync_all()))
        .and_then(|()| std::fs::rename(&tmp, path));
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(io(e));
    }
    Ok(())
}

/// An error unless `path` is absent or a regular file: what an output may be renamed over (never
/// a link, a device such as `/dev/full`, or a folder).
pub fn ensure_replaceable(path: &Path) -> std::io::Result<()> {
    match std::fs::symlink_metadata(path) {
        Ok(meta) if !meta.file_type().is_file() => Err(std::io::Error::other(
            "exists and is not a regular file; not replacing it",
        )),
        _ => Ok(()),
    }
}

/// The temp file an output of `path` is written to before it is renamed over it: hidden, in the
/// same folder (so the rename is atomic), unique to this process, ending in `suffix`.
pub fn temp_beside(path: &Path, suffix: &str) -> PathBuf {
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    path.with_file_name(format!(".{name}.tmp-{}{suffix}", std::process::id()))
}

/// Whether `a` and `b` name the same file, as the output policy tells it: by device and inode
/// where they exist (links and hard links included), else by resolved folder and name.
pub fn same_file(a: &Path, b: &Path) -> bool {
    policy::same_file(a, b)
}
