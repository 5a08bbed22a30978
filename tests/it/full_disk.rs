//! The output policy under a full disk and against every kind of bad output, as a property: a
//! command writing to a random one of {an input, an input's sidecar, a hard link or a symbolic
//! link to an input, a FIFO, a folder, a small filesystem that is full or nearly so} changes no
//! input and leaves no partial output — nothing at all, or (for what `run` and `sweep` stream)
//! whole rows only, and never a temp file.
//!
//! The full filesystem is a 512 KiB tmpfs mounted for the test (Linux, as root: CI runs so).
//! Where it cannot be mounted the test fails, saying why, unless `QUADGAIT_NO_MOUNT` is set.

use std::path::{Path, PathBuf};

use proptest::prelude::*;

use crate::common::{ONE_CONDITION_SWEEP, entries, one_condition_sweep, quadgait, succeeds};

/// A small tmpfs, unmounted on drop.
struct SmallFs {
    dir: tempfile::TempDir,
}

impl SmallFs {
    fn mount() -> Result<Self, String> {
        let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
        let out = std::process::Command::new("mount")
            .args(["-t", "tmpfs", "-o", "size=512k", "tmpfs"])
            .arg(dir.path())
            .output()
            .map_err(|e| format!("mount(8) does not run: {e}"))?;
        if !out.status.success() {
            return Err(String::from_utf8_lossy(&out.stderr).trim().to_owned());
        }
        Ok(SmallFs { dir })
    }

    fn path(&self) -> &Path {
        self.dir.path()
    }

    /// Empties it, then fills it up to `free_bytes` of room (0: full).
    fn fill(&self, free_bytes: u64) {
        for e in std::fs::read_dir(self.path()).expect("tmpfs") {
            let p = e.expect("entry").path();
            let _ = std::fs::remove_dir_all(&p).or_else(|_| std::fs::remove_file(&p));
        }
        use std::io::Write;
        let mut filler = std::fs::File::create(self.path().join("filler")).expect("filler");
        let chunk = vec![0u8; 4096];
        while filler.write_all(&chunk).is_ok() {}
        drop(filler);
        let len = std::fs::metadata(self.path().join("filler"))
            .expect("filler")
            .len();
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(self.path().join("filler"))
            .expect("filler");
        f.set_len(len.saturating_sub(free_bytes)).expect("room");
    }
}

impl Drop for SmallFs {
    fn drop(&mut self) {
        let _ = std::process::Command::new("umount")
            .arg(self.dir.path())
            .status();
    }
}

/// The inputs every command reads, made once: a robot written out, a run CSV, a sweep table.
struct Inputs {
    dir: tempfile::TempDir,
    config: PathBuf,
    run_csv: PathBuf,
    table: PathBuf,
}

impl Inputs {
    fn new() -> Self {
        let dir = tempfile::tempdir().expect("tempdir");
        let robot = dir.path().join("robot");
        succeeds(&["robot", "--write", &s(&robot)]);
        let config = robot.join("robot.toml");
        let run_csv = dir.path().join("r.csv");
        succeeds(&["run", "--duration-s", "3", "--out", &s(&run_csv)]);
        let sweep = dir.path().join("sweep");
        one_condition_sweep(&sweep);
        Inputs {
            config,
            run_csv,
            table: sweep.join("sweep.csv"),
            dir,
        }
    }

    /// Every input file with its sidecar, and their bytes.
    fn snapshot(&self) -> Vec<(PathBuf, Option<Vec<u8>>)> {
        entries(self.dir.path())
            .into_iter()
            .filter(|p| p.is_file())
            .map(|p| {
                let bytes = std::fs::read(&p).ok();
                (p, bytes)
            })
            .collect()
    }

    /// Command `i` writing `out`, and the input it reads (for the bad kinds of output).
    fn command(&self, i: usize, out: &Path) -> (Vec<String>, PathBuf) {
        let (config, run_csv, table) = (s(&self.config), s(&self.run_csv), s(&self.table));
        let (args, input): (Vec<&str>, &Path) = match i {
            0 => (
                vec!["run", "--duration-s", "4", "--robot", &config, "--out"],
                &self.config,
            ),
            1 => (vec!["plot", &run_csv, "--out"], &self.run_csv),
            2 => (
                vec!["summarize", "--theta-deg", "0.99", &run_csv, "--out"],
                &self.run_csv,
            ),
            3 => (vec!["merge", &table, "--out"], &self.table),
            4 => (vec!["export", "--robot", &config, "--mjcf"], &self.config),
            5 => (vec!["export", "--robot", &config, "--urdf"], &self.config),
            6 => (
                [&ONE_CONDITION_SWEEP[..], &["--robot", &config, "--out"]].concat(),
                &self.config,
            ),
            7 => (vec!["robot", "--write"], &self.config),
            _ => (
                vec![
                    "capture", "--robot", &config, "--at-s", "0.1", "--size", "64x48", "--no-ui",
                    "--out",
                ],
                &self.config,
            ),
        };
        let mut args: Vec<String> = args.into_iter().map(String::from).collect();
        args.push(s(out));
        (args, input.to_owned())
    }
}

/// A path as a command-line argument.
fn s(p: &Path) -> String {
    p.to_string_lossy().into_owned()
}

/// Commands in [`Inputs::command`]: run, plot, summarize, merge, export (MJCF, URDF), sweep,
/// robot --write, and with the app's renderer capture. Sweep and robot --write write folders,
/// so only the full filesystem is theirs.
const COMMANDS: usize = if cfg!(feature = "gui") { 9 } else { 8 };

/// A bad output for `input` of `kind` (0 input, 1 its sidecar, 2 hard link, 3 symlink, 4 FIFO,
/// 5 folder), made in `dir`.
fn bad_output(dir: &Path, input: &Path, kind: usize, ext: &str) -> PathBuf {
    let fresh = dir.join(format!("bad{kind}.{ext}"));
    match kind {
        0 => input.to_owned(),
        1 => quadgait::run::provenance::Provenance::sidecar_of(input),
        2 => {
            std::fs::hard_link(input, &fresh).expect("hard link");
            fresh
        }
        3 => {
            std::os::unix::fs::symlink(input, &fresh).expect("symlink");
            fresh
        }
        4 => {
            let made = std::process::Command::new("mkfifo").arg(&fresh).status();
            assert!(made.is_ok_and(|s| s.success()), "mkfifo makes a FIFO");
            fresh
        }
        _ => {
            std::fs::create_dir(&fresh).expect("folder");
            fresh
        }
    }
}

/// The extension each command's output wants.
fn extension(command: usize) -> &'static str {
    match command {
        1 | 8 => "png",
        4 => "xml",
        6 | 7 => "d",
        5 => "urdf",
        _ => "csv",
    }
}

/// What is left under a full filesystem after a failed command: whole files only.
fn assert_nothing_partial(fs: &Path, command: usize, args: &[String]) {
    for p in entries(fs) {
        let name = p.file_name().map(|n| n.to_string_lossy().into_owned());
        let name = name.unwrap_or_default();
        if name == "filler" {
            continue;
        }
        assert!(
            !name.starts_with('.'),
            "{args:?} left a temp file {}",
            p.display()
        );
        // Only `run` and `sweep` keep what they streamed: whole rows of their tables, under their
        // sidecars (and a sweep's lock and log), which a rerun resumes.
        assert!(
            command == 0 || command == 6,
            "{args:?} left {}",
            p.display()
        );
        // Whole pairs or nothing: a sidecar left is the sidecar of a table left.
        if let Some(table) = name.strip_suffix(".meta.toml") {
            assert!(
                p.with_file_name(table).exists(),
                "{args:?} left {} without its table",
                p.display()
            );
        }
        if name.ends_with(".csv") {
            let text = std::fs::read_to_string(&p).expect("utf-8");
            assert!(
                text.ends_with('\n'),
                "{args:?} left a cut row in {}",
                p.display()
            );
        }
    }
}

fn small_fs() -> Option<SmallFs> {
    match SmallFs::mount() {
        Ok(fs) => Some(fs),
        Err(why) if std::env::var_os("QUADGAIT_NO_MOUNT").is_some() => {
            eprintln!("full-disk cases not run (QUADGAIT_NO_MOUNT): cannot mount a tmpfs: {why}");
            None
        }
        Err(why) => panic!(
            "the full-disk cases mount a small tmpfs (root, Linux) and could not: {why}; set \
             QUADGAIT_NO_MOUNT=1 to run the other cases only"
        ),
    }
}

/// One case: `command` writing an output of `kind` (0–5: [`bad_output`]; 6: a full filesystem;
/// 7: one with `free_kb` of room).
fn case(
    inputs: &Inputs,
    fs: Option<&SmallFs>,
    (command, kind, free_kb): (usize, usize, u64),
) -> Result<(), TestCaseError> {
    let before = inputs.snapshot();
    // The folder writers take only the full filesystem.
    let kind = if (6..8).contains(&command) && kind < 6 {
        6
    } else {
        kind
    };
    let work = tempfile::tempdir().expect("tempdir");
    if kind >= 6 {
        let Some(fs) = fs else { return Ok(()) };
        fs.fill(if kind == 6 { 0 } else { free_kb * 1024 });
        let out = fs.path().join(format!("out.{}", extension(command)));
        let (args, _) = inputs.command(command, &out);
        let argv: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = quadgait(&argv);
        let err = String::from_utf8_lossy(&o.stderr);
        prop_assert!(!err.contains("panicked"), "{args:?}: {err}");
        if !o.status.success() {
            prop_assert_eq!(o.status.code(), Some(1), "{:?}: {}", args, err);
            assert_nothing_partial(fs.path(), command, &args);
        }
    } else {
        let (_, input) = inputs.command(command, Path::new("unused"));
        let out = bad_output(work.path(), &input, kind, extension(command));
        let listed = entries(work.path());
        let (args, _) = inputs.command(command, &out);
        let argv: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = quadgait(&argv);
        let err = String::from_utf8_lossy(&o.stderr);
        prop_assert_eq!(o.status.code(), Some(2), "{:?}: {}", args, err);
        prop_assert_eq!(entries(work.path()), listed, "{:?} left something", args);
    }
    prop_assert!(inputs.snapshot() == before, "an input changed");
    Ok(())
}

#[test]
fn no_output_kind_changes_an_input_or_leaves_a_partial_file() {
    let inputs = Inputs::new();
    let fs = small_fs();
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        cases: 40,
        ..ProptestConfig::default()
    });
    let cases = (
        0..COMMANDS,
        0usize..8,
        prop_oneof![Just(0u64), Just(8), Just(40)],
    );
    let result = runner.run(&cases, |c| case(&inputs, fs.as_ref(), c));
    if let Err(e) = result {
        panic!("{e}");
    }
}

/// ffmpeg exits 0 with an MP4 it could not finish on a full disk (no `moov` index): capture
/// checks the file and fails, leaving nothing (ffmpeg with its ffprobe, as CI installs).
#[cfg(feature = "gui")]
#[test]
fn an_mp4_ffmpeg_could_not_finish_is_refused_and_removed() {
    let Some(fs) = small_fs() else { return };
    fs.fill(20 * 1024);
    let out = fs.path().join("c.mp4");
    let o = quadgait(&[
        "capture",
        "--at-s",
        "0",
        "--every-s",
        "0.5",
        "--until-s",
        "20",
        "--size",
        "320x240",
        "--no-ui",
        "--out",
        &out.to_string_lossy(),
    ]);
    crate::common::assert_clean_failure(&o, 1, "moov");
    assert_nothing_partial(fs.path(), 8, &[]);
}
