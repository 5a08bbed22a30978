//! The output policy every command's outputs go through: an output is refused if it is a link,
//! a device, a FIFO or a folder, or if it is one of the command's inputs or an input's sidecar.
//! Files are compared by device and inode where they exist, so a hard link or a symbolic link to
//! an input is caught as the input itself; paths that do not exist yet are compared by their
//! folder's resolved path and their name.

use std::path::{Path, PathBuf};

/// Why an output path was refused.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {why}")]
pub struct Refused {
    /// The output.
    pub path: PathBuf,
    /// Why, in words.
    pub why: String,
}

/// What a command reads: its input files and their sidecars, which no output may replace.
#[derive(Debug, Default)]
pub struct Inputs {
    paths: Vec<PathBuf>,
}

impl Inputs {
    /// `paths` and the sidecar of each (`FILE.meta.toml`).
    pub fn new(paths: impl IntoIterator<Item = PathBuf>) -> Self {
        let mut all = Vec::new();
        for p in paths {
            all.push(sidecar_of(&p));
            all.push(p);
        }
        Inputs { paths: all }
    }

    /// Refuses `out` (and so any file a command writes) if it is not a regular file or a new
    /// path, or if it is one of the inputs.
    pub fn check(&self, out: &Path) -> Result<(), Refused> {
        let refuse = |why: String| Refused {
            path: out.to_owned(),
            why,
        };
        if let Ok(meta) = std::fs::symlink_metadata(out) {
            if meta.file_type().is_symlink() {
                return Err(refuse(
                    "is a symbolic link; write to a regular file or a new path".into(),
                ));
            }
            if !meta.is_file() {
                return Err(refuse("exists and is not a regular file".into()));
            }
        }
        match self.paths.iter().find(|input| same_file(input, out)) {
            Some(input) => Err(refuse(format!(
                "is an input of this command ({}); write to a new file",
                input.display()
            ))),
            None => Ok(()),
        }
    }

    /// [`Inputs::check`] for an output and the sidecar written beside it.
    pub fn check_with_sidecar(&self, out: &Path) -> Result<(), Refused> {
        self.check(out)?;
        self.check(&sidecar_of(out))
    }
}

/// Whether `a` and `b` name one file: the same device and inode where both exist, else the same
/// resolved folder and name.
pub fn same_file(a: &Path, b: &Path) -> bool {
    identity(a) == identity(b)
}

/// What a path names: its device and inode where it exists, else its resolved folder and name.
#[derive(Debug, PartialEq)]
enum Identity {
    File { dev: u64, ino: u64 },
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
