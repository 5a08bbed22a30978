//! The output policy every command's outputs go through: an output is refused if it is a link,
//! a device, a FIFO or a folder, a path ending in `/`, one of the command's inputs or an input's
//! sidecar, another output of the same command, or a file of a sweep another quadgait is
//! writing (its table, sidecar, lock, log, charts). Files are compared by device and inode where
//! they exist, so a hard link or a symbolic link to an input is caught as the input itself;
//! paths that do not exist yet are compared by their folder's resolved path and their name.
//!
//! What is checked here is checked before anything is written; the check and the write are two
//! steps, so a file planted between them (docs/cli.md, "Races") is caught only where the writer
//! itself refuses it ([`super::ensure_replaceable`], the lock's `O_NOFOLLOW`).

use std::path::{Path, PathBuf};

/// Why an output path was refused.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {why}")]
pub struct Refused {
    /// The output.
    pub path: PathBuf,
    /// Why, in words.
    pub why: String,
    /// Whether the path belongs to a sweep another quadgait is writing now: the run's failure
    /// (exit 1, as a held lock is), not the input's.
    pub busy: bool,
}

/// What a command reads (its input files and their sidecars, which no output may replace) and
/// what it has claimed to write so far (no two of its outputs may be one file).
#[derive(Debug, Default)]
pub struct Inputs {
    paths: Vec<PathBuf>,
    claimed: Vec<PathBuf>,
}

/// The files a sweep writes into its folder besides its table, its sidecar and its lock.
const SWEEP_FOLDER_FILES: [&str; 5] = [
    "sweep.log",
    "fig12.png",
    "heatmap.png",
    "ensemble.csv",
    "ensemble.csv.meta.toml",
];

impl Inputs {
    /// `paths` and the sidecar of each (`FILE.meta.toml`).
    pub fn new(paths: impl IntoIterator<Item = PathBuf>) -> Self {
        let mut all = Vec::new();
        for p in paths {
            all.push(sidecar_of(&p));
            all.push(p);
        }
        Inputs {
            paths: all,
            claimed: Vec::new(),
        }
    }

    /// Refuses `out` (and so any file a command writes) if it is not a regular file or a new
    /// path, if it is one of the inputs, or if a live sweep owns it.
    pub fn check(&self, out: &Path) -> Result<(), Refused> {
        self.check_kind(out)?;
        refuse_live_sweep_file(out, false)
    }

    /// [`Inputs::check`] for an output and the sidecar written beside it.
    pub fn check_with_sidecar(&self, out: &Path) -> Result<(), Refused> {
        self.check(out)?;
        self.check(&sidecar_of(out))
    }

    /// [`Inputs::check`] for a sweep's `sweep.log`, which every shard of the folder appends to:
    /// a live shard's does not refuse it.
    pub fn check_shared_log(&self, log: &Path) -> Result<(), Refused> {
        self.check_kind(log)?;
        refuse_live_sweep_file(log, true)
    }

    /// [`Inputs::check`], and `out` is not an output this command claimed before (a chart named
    /// as its table, a model inside another model's mesh folder); then it is claimed.
    pub fn claim(&mut self, out: &Path) -> Result<(), Refused> {
        self.check(out)?;
        self.claim_checked(out)
    }

    /// [`Inputs::claim`] for an output and its sidecar.
    pub fn claim_with_sidecar(&mut self, out: &Path) -> Result<(), Refused> {
        self.claim(out)?;
        self.claim(&sidecar_of(out))
    }

    /// Records `out`, already checked, as this command's output.
    fn claim_checked(&mut self, out: &Path) -> Result<(), Refused> {
        if let Some(earlier) = self.claimed.iter().find(|c| same_file(c, out)) {
            return Err(refused(
                out,
                format!(
                    "is also another output of this command ({}); give each output its own file",
                    earlier.display()
                ),
            ));
        }
        self.claimed.push(out.to_owned());
        Ok(())
    }

    /// The kind of file `out` is, and whether it is an input.
    fn check_kind(&self, out: &Path) -> Result<(), Refused> {
        if names_a_folder(out) {
            return Err(refused(
                out,
                "ends in '/', so it names a folder; give a file name".into(),
            ));
        }
        if let Ok(meta) = std::fs::symlink_metadata(out) {
            if meta.file_type().is_symlink() {
                return Err(refused(
                    out,
                    "is a symbolic link; write to a regular file or a new path".into(),
                ));
            }
            if !meta.is_file() {
                return Err(refused(out, "exists and is not a regular file".into()));
            }
        }
        match self.paths.iter().find(|input| same_file(input, out)) {
            Some(input) => Err(refused(
                out,
                format!(
                    "is an input of this command ({}); write to a new file",
                    input.display()
                ),
            )),
            None => Ok(()),
        }
    }
}

fn refused(out: &Path, why: String) -> Refused {
    Refused {
        path: out.to_owned(),
        why,
        busy: false,
    }
}

/// Whether `p` ends in a separator (`t.csv/`, `out/.`): a folder, whatever the name says.
fn names_a_folder(p: &Path) -> bool {
    let text = p.as_os_str().to_string_lossy();
    text.ends_with('/') || text.ends_with("/.") || text == "."
}

/// Refuses `out` if a sweep another process is writing now owns it: a held `TABLE.lock` owns
/// `TABLE`, its sidecar and its lock, and a sweep table's lock also the folder's log, charts
/// and ensemble table ([`SWEEP_FOLDER_FILES`]; the log not when `shared_log`, for the sweep's
/// own shards). Only the locks that could own `out` are probed, so checking each of a long
/// capture's frames stays cheap.
fn refuse_live_sweep_file(out: &Path, shared_log: bool) -> Result<(), Refused> {
    let Some(name) = out.file_name().and_then(|n| n.to_str()) else {
        return Ok(());
    };
    let folder = match out.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut tables: Vec<String> = vec![name.to_owned()];
    for suffix in [".lock", ".meta.toml"] {
        if let Some(table) = name.strip_suffix(suffix) {
            tables.push(table.to_owned());
        }
    }
    let folder_file = SWEEP_FOLDER_FILES.contains(&name) && !(shared_log && name == "sweep.log");
    if folder_file && let Ok(list) = std::fs::read_dir(folder) {
        tables.extend(list.flatten().filter_map(|e| {
            let lock = e.file_name().to_string_lossy().into_owned();
            let table = lock.strip_suffix(".lock")?;
            (table.starts_with("sweep.") && table.ends_with(".csv")).then(|| table.to_owned())
        }));
    }
    for table in tables {
        let lock = folder.join(format!("{table}.lock"));
        if let Some(holder) = crate::run::table_lock::live_holder(&lock) {
            return Err(Refused {
                path: out.to_owned(),
                why: format!(
                    "belongs to {}, which another quadgait ({holder}) is writing; wait for it, or \
                     use another --out",
                    folder.join(table).display()
                ),
                busy: true,
            });
        }
    }
    Ok(())
}

/// Whether `a` and `b` name one file: the same device and inode where both exist, else the same
/// resolved folder and name.
pub fn same_file(a: &Path, b: &Path) -> bool {
    identity(a) == identity(b)
}

/// What a path names: its device and inode where it exists, else its resolved folder and name.
#[derive(Debug, PartialEq)]
enum Identity {
    /// Only Unix gives the device and inode.
    #[cfg(unix)]
    File {
        dev: u64,
        ino: u64,
    },
    New(PathBuf),
}

/// The sidecar every table and run CSV has beside it, `FILE.meta.toml` (what
/// `run::provenance` writes).
fn sidecar_of(p: &Path) -> PathBuf {
    let mut name = p.file_name().unwrap_or_default().to_os_string();
    name.push(".meta.toml");
    p.with_file_name(name)
}

fn identity(p: &Path) -> Identity {
    #[cfg(unix)]
    if let Ok(m) = std::fs::metadata(p) {
        use std::os::unix::fs::MetadataExt;
        return Identity::File {
            dev: m.dev(),
            ino: m.ino(),
        };
    }
    #[cfg(not(unix))]
    if let Ok(c) = std::fs::canonicalize(p) {
        return Identity::New(c);
    }
    let parent = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let dir = std::fs::canonicalize(parent).unwrap_or_else(|_| parent.to_owned());
    Identity::New(dir.join(p.file_name().unwrap_or_default()))
}
