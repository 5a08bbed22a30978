//! Files: the output policy (`policy`) and whole-file writes every writer shares, the per-step
//! run CSV (`run_csv`, its writer and reader), the robot for MuJoCo (`mjcf`, `urdf`), and with the
//! `clip` feature animated clips (`clip`).

#[cfg(feature = "clip")]
pub mod clip;
pub mod export_model;
#[cfg(feature = "clip")]
mod gif_palette;
pub mod mjcf;
mod mjcf_custom;
pub use mjcf_custom::{STANDING_AVERAGE_S, STANDING_SETTLE_S, rapier_standing_toe_forces_n};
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

/// Writes a whole text file through a [`TempFile`] renamed over `path`, so a reader never sees
/// it half written. Refuses to replace anything but a regular file (a symlink, a device such as
/// `/dev/full`); the temp file is removed when any step fails.
pub fn write_text_atomic(path: &Path, text: &str) -> Result<(), OutputError> {
    write_text_pending(path, text)?
        .commit()
        .map_err(|source| OutputError::Io {
            path: path.to_owned(),
            source,
        })
}

/// [`write_text_atomic`] up to the rename: the text written whole and flushed to its temp file,
/// for a writer that puts several files in place together (an export and its meshes).
pub fn write_text_pending(path: &Path, text: &str) -> Result<TempFile, OutputError> {
    let io = |source| OutputError::Io {
        path: path.to_owned(),
        source,
    };
    let tmp = TempFile::beside(path, "").map_err(io)?;
    tmp.create()
        .and_then(|mut f| f.write_all(text.as_bytes()).and_then(|()| f.sync_all()))
        .map_err(io)?;
    Ok(tmp)
}

/// Opens `path` for writing as a new file or a regular file truncated, never through a link
/// (`O_NOFOLLOW`) and never waiting on a FIFO (`O_NONBLOCK`: no reader is an error): what closes
/// the window between the output policy's check and the write for a file written in place.
pub fn create_no_follow(path: &Path) -> std::io::Result<std::fs::File> {
    let mut options = std::fs::OpenOptions::new();
    options.write(true).create(true).truncate(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK | libc::O_NOCTTY);
    }
    let file = options.open(path)?;
    if !file.metadata()?.is_file() {
        return Err(std::io::Error::other(
            "is not a regular file; not writing into it",
        ));
    }
    Ok(file)
}

/// A file being written beside its destination under a hidden temp name, renamed over the
/// destination by [`TempFile::commit`] only once it is whole, and removed if dropped before:
/// what every whole-file output (tables, sidecars, charts, clips) is written through, so a failed
/// write, a full disk or a signal never leaves a broken file under the asked-for name.
#[derive(Debug)]
pub struct TempFile {
    tmp: PathBuf,
    dest: PathBuf,
    committed: bool,
}

impl TempFile {
    /// The temp file for `dest` ([`temp_beside`] with `suffix`), if `dest` may be replaced
    /// ([`ensure_replaceable`]). Nothing is created yet.
    pub fn beside(dest: &Path, suffix: &str) -> std::io::Result<Self> {
        ensure_replaceable(dest)?;
        Ok(TempFile {
            tmp: temp_beside(dest, suffix),
            dest: dest.to_owned(),
            committed: false,
        })
    }

    /// Where to write.
    pub fn path(&self) -> &Path {
        &self.tmp
    }

    /// Creates the temp file, which must not exist yet (`O_EXCL`, so nothing planted under its
    /// name is written through).
    pub fn create(&self) -> std::io::Result<std::fs::File> {
        let open = || {
            std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&self.tmp)
        };
        match open() {
            // A regular file left by a killed process of the same pid is stale: replaced.
            Err(e)
                if e.kind() == std::io::ErrorKind::AlreadyExists
                    && std::fs::symlink_metadata(&self.tmp).is_ok_and(|m| m.is_file()) =>
            {
                std::fs::remove_file(&self.tmp)?;
                open()
            }
            other => other,
        }
    }

    /// Where it goes once committed.
    pub fn dest(&self) -> &Path {
        &self.dest
    }

    /// Renames the finished file over the destination.
    pub fn commit(mut self) -> std::io::Result<()> {
        std::fs::rename(&self.tmp, &self.dest)?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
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
fn temp_beside(path: &Path, suffix: &str) -> PathBuf {
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    path.with_file_name(format!(".{name}.tmp-{}{suffix}", std::process::id()))
}

/// Whether `a` and `b` name the same file, as the output policy tells it: by device and inode
/// where they exist (links and hard links included), else by resolved folder and name.
pub fn same_file(a: &Path, b: &Path) -> bool {
    policy::same_file(a, b)
}
