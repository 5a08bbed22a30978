//! The shipped robots and their meshes, compiled into the binary so that a copied binary (a demo
//! laptop, a cluster node) runs without the source tree. Inside the source tree the files of
//! `assets/` are used as they are (edit them and rerun); elsewhere the embedded copies are written
//! once to a content-addressed folder under the system's temp directory and read from there, so
//! every later step (mesh loading, provenance hashes, `--robot` siblings) sees plain files.

use std::io::Write;
use std::path::{Path, PathBuf};

#[cfg(not(target_arch = "wasm32"))]
use sha2::{Digest, Sha256};

macro_rules! shipped {
    ($($name:literal),* $(,)?) => {
        [$(($name, include_bytes!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/", $name)) as &[u8])),*]
    };
}

/// Every shipped file: the robot configs and the STL parts they name.
pub static SHIPPED: [(&str, &[u8]); 14] = shipped![
    "robot.toml",
    "robot-one-iteration.toml",
    "robot-dead-band.toml",
    "robot-order-closest.toml",
    "robot-trot.toml",
    "robot-walk.toml",
    "robot-both.toml",
    "robot-fig12.toml",
    "body.stl",
    "weight.stl",
    "part1.stl",
    "part2.stl",
    "sensor.stl",
    "part3.stl",
];

/// Set (to anything) to use the embedded copies even where the source tree is present: what a
/// copied binary does, on the build machine.
pub const EMBEDDED_ENV: &str = "QUADGAIT_EMBEDDED_ASSETS";

/// The repository's root, where `assets/` and `shaders/` are: this crate sits at
/// `crates/quadgait-core` inside it.
pub fn source_tree() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest
        .ancestors()
        .nth(2)
        .unwrap_or(manifest)
        .to_path_buf()
}

/// Where the shipped files are on the web (wasm32), which has no filesystem and no temp folder:
/// a folder that does not exist, whose files [`embedded`] answers from the binary instead.
pub const WEB_DIR: &str = "/quadgait-shipped";

/// The shipped file at `path` if `path` names one inside [`WEB_DIR`]: how the web build reads
/// its robots and meshes (`input::read_input_text`, the STL reader), the same bytes a native
/// build writes out to its temp folder.
pub fn embedded(path: &Path) -> Option<&'static [u8]> {
    if path.parent() != Some(Path::new(WEB_DIR)) {
        return None;
    }
    let name = path.file_name()?.to_str()?;
    SHIPPED.iter().find(|(n, _)| *n == name).map(|(_, b)| *b)
}

/// The folder of the shipped files on the web: [`WEB_DIR`], read through [`embedded`].
#[cfg(target_arch = "wasm32")]
pub fn shipped_dir() -> PathBuf {
    PathBuf::from(WEB_DIR)
}

/// The folder of the shipped files: the source tree's `assets/` where it is there, else the
/// embedded copies written out (once) to `TMP/quadgait-assets-HASH/`.
#[cfg(not(target_arch = "wasm32"))]
pub fn shipped_dir() -> PathBuf {
    let source = source_tree().join("assets");
    if std::env::var_os(EMBEDDED_ENV).is_none() && source.join("robot.toml").is_file() {
        return source;
    }
    let mut hasher = Sha256::new();
    for (name, bytes) in &SHIPPED {
        hasher.update(name.as_bytes());
        hasher.update(bytes);
    }
    let hash: String = hasher.finalize()[..8]
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    let dir = std::env::temp_dir().join(format!("quadgait-assets-{hash}"));
    // A failure here surfaces as the config's own "cannot read" error, naming the path.
    let _ = write_shipped(&dir);
    dir
}

/// Writes every shipped file into `dir` (created if needed), each through a temp file renamed
/// into place, so concurrent processes never see a half-written file. Files already there with
/// the right content are left alone.
pub fn write_shipped(dir: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    for (name, bytes) in &SHIPPED {
        let path = dir.join(name);
        if std::fs::read(&path).is_ok_and(|b| b == *bytes) {
            continue;
        }
        let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
        let written = std::fs::File::create(&tmp)
            .and_then(|mut f| f.write_all(bytes))
            .and_then(|()| std::fs::rename(&tmp, &path));
        if written.is_err() {
            let _ = std::fs::remove_file(&tmp);
        }
        written?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_web_folder_answers_with_the_shipped_bytes_and_nothing_else() {
        let robot = embedded(&Path::new(WEB_DIR).join("robot.toml")).expect("robot.toml");
        assert_eq!(robot, SHIPPED[0].1);
        assert!(embedded(&Path::new(WEB_DIR).join("body.stl")).is_some());
        assert!(embedded(&Path::new(WEB_DIR).join("nothing.toml")).is_none());
        // Only the web folder: a real folder's file of the same name is read from disk.
        assert!(embedded(&source_tree().join("assets").join("robot.toml")).is_none());
        assert!(embedded(Path::new("robot.toml")).is_none());
    }
}
