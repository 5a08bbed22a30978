//! One writer per table: the advisory lock a sweep holds on its table (a `.lock` file beside it,
//! holding the writer's process id), which every other writer into the same place takes too.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Why a table's lock could not be taken: the run's failure (exit 1), but for a lock file
/// that is no file ([`LockError::is_input`]).
#[derive(Debug, thiserror::Error)]
pub enum LockError {
    /// Another process holds it.
    #[error(
        "another quadgait ({}) is writing {}; wait for it, or use another --out",
        holder(.pid),
        .table.display()
    )]
    Held {
        /// The holder's process id as its lock file says (`None` while the holder, just started,
        /// has not written it yet).
        pid: Option<String>,
        /// The table it writes.
        table: PathBuf,
    },
    /// Something other than a regular file is where the lock file goes (a FIFO, a device, a
    /// folder): refused as an output the policy refuses is (exit 2).
    #[error("{} is not a regular file; remove it, or use another --out", .path.display())]
    NotAFile {
        /// The lock file's place.
        path: PathBuf,
    },
    /// The lock file could not be opened, locked or written.
    #[error("cannot {action} {path}: {source}")]
    Io {
        /// "open", "lock" or "write".
        action: &'static str,
        /// The lock file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

impl LockError {
    /// Whether the input was wrong (something not a file where the lock goes).
    pub fn is_input(&self) -> bool {
        matches!(self, LockError::NotAFile { .. })
    }
}

/// Takes the advisory lock of `table`, so a second sweep into the same table fails at once
/// instead of interleaving rows. Released when the returned file is dropped (or the process
/// dies). The lock file is opened without following a link, so a link planted there is never
/// truncated.
pub fn lock_table(table: &Path) -> Result<std::fs::File, LockError> {
    let path = lock_path(table);
    let mut options = std::fs::OpenOptions::new();
    options.read(true).write(true).create(true).truncate(false);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        // Not through a link; and not waiting on a FIFO planted there (refused below).
        options.custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK);
    }
    let mut file = options.open(&path).map_err(io("open", &path))?;
    refuse_unless_regular(&file, &path)?;
    try_lock(&mut file, &path, table)?;
    file.set_len(0)
        .and_then(|()| writeln!(file, "{}", std::process::id()))
        .map_err(io("write", &path))?;
    Ok(file)
}

/// For a writer of a whole table (`merge --out`, `summarize --out`, `run --out`) into a place a
/// sweep may be writing: where `out` has a sweep's lock file beside it, takes that lock for the
/// write (returned, released on drop), or fails naming the sweep that holds it.
pub fn lock_if_a_sweep_writes(out: &Path) -> Result<Option<std::fs::File>, LockError> {
    let path = lock_path(out);
    if std::fs::symlink_metadata(&path).is_err() {
        return Ok(None);
    }
    let mut file =
        quadgait_core::model::input::open_without_blocking(&path).map_err(io("open", &path))?;
    refuse_unless_regular(&file, &path)?;
    try_lock(&mut file, &path, out)?;
    Ok(Some(file))
}

/// The holder of lock file `lock` as the messages name it ("pid 123"), if another open file
/// holds it now; `None` for a lock no one holds, or that is no regular file (the policy refuses
/// that on its own). Probed with a shared lock, taken and dropped at once: it never blocks, and
/// never truncates or follows a link. Within one process a lock held on another descriptor
/// reads as held too, so writers probe before they lock.
pub(crate) fn live_holder(lock: &Path) -> Option<String> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK | libc::O_NOCTTY);
    }
    let file = options.open(lock).ok()?;
    if !file.metadata().ok()?.is_file() {
        return None;
    }
    match file.try_lock_shared() {
        Err(std::fs::TryLockError::WouldBlock) => Some(holder(
            // A pid is a few bytes; a lock file holding more names no one.
            &quadgait_core::model::input::read_input_text(lock, 64)
                .ok()
                .map(|text| text.trim().to_owned())
                .filter(|pid| !pid.is_empty()),
        )),
        _ => None,
    }
}

/// A lock file that is a FIFO, device or folder is no lock: refused (the input's fault).
fn refuse_unless_regular(file: &std::fs::File, path: &Path) -> Result<(), LockError> {
    let meta = file.metadata().map_err(io("open", path))?;
    if meta.is_file() {
        Ok(())
    } else {
        Err(LockError::NotAFile {
            path: path.to_owned(),
        })
    }
}

/// The holder as the message names it.
fn holder(pid: &Option<String>) -> String {
    match pid {
        Some(pid) => format!("pid {pid}"),
        None => "starting up, its pid not written yet".into(),
    }
}

fn io(action: &'static str, path: &Path) -> impl FnOnce(std::io::Error) -> LockError {
    let path = path.to_owned();
    move |source| LockError::Io {
        action,
        path,
        source,
    }
}

/// The lock file of `table`: `TABLE.lock` beside it.
pub(crate) fn lock_path(table: &Path) -> PathBuf {
    let mut name = table.file_name().unwrap_or_default().to_os_string();
    name.push(".lock");
    table.with_file_name(name)
}

fn try_lock(file: &mut std::fs::File, path: &Path, table: &Path) -> Result<(), LockError> {
    match file.try_lock() {
        Ok(()) => Ok(()),
        Err(std::fs::TryLockError::WouldBlock) => Err(LockError::Held {
            pid: std::fs::read_to_string(path)
                .ok()
                .map(|text| text.trim().to_owned())
                .filter(|pid| !pid.is_empty()),
            table: table.to_owned(),
        }),
        Err(std::fs::TryLockError::Error(e)) => Err(io("lock", path)(e)),
    }
}
