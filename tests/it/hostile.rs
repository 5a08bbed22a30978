//! Issue 32's acceptance, as a property over {command} × {input kind} × {output kind}: every
//! command that reads a file is given each kind of input a hostile or careless user might name
//! (a FIFO, a folder, a link, a device, a file too large, empty, NUL bytes, cut, its columns
//! reordered, a file of another kind) and writes each kind of output, and must finish in
//! bounded time (killed and failed otherwise), change no input (hashed before and after),
//! exit by the table of docs/cli.md and, when it fails, say so in one `error:` line.

use std::path::{Path, PathBuf};
use std::time::Duration;

use sha2::Digest;

use crate::common::{entries, quadgait_bounded, succeeds};

/// Longest a one-second command may take before it counts as a hang.
const LIMIT: Duration = Duration::from_secs(90);

/// The kinds of input given to each command.
const INPUT_KINDS: [&str; 12] = [
    "regular",
    "fifo",
    "folder",
    "symlink",
    "hard link",
    "device",
    "huge",
    "empty",
    "nul",
    "cut",
    "reordered",
    "foreign",
];

/// The kinds of output each command writes.
const OUTPUT_KINDS: [&str; 8] = [
    "new",
    "existing",
    "input",
    "symlink",
    "fifo",
    "folder",
    "trailing slash",
    "input's sidecar",
];

/// What a command reads.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Reads {
    Config,
    RunCsv,
    Table,
}

/// The commands: what each reads, its output's extension (none: it writes nothing), and its
/// command line with IN and OUT where the input and the output go.
const COMMANDS: [(Reads, &str, &[&str]); 7] = [
    (Reads::Config, "", &["robot", "--robot", "IN"]),
    (
        Reads::Config,
        "csv",
        &["run", "--duration-s", "1", "--robot", "IN", "--out", "OUT"],
    ),
    (
        Reads::Config,
        "xml",
        &["export", "--robot", "IN", "--mjcf", "OUT"],
    ),
    (Reads::RunCsv, "png", &["plot", "IN", "--out", "OUT"]),
    (
        Reads::RunCsv,
        "csv",
        &["summarize", "--theta-deg", "0.99", "IN", "--out", "OUT"],
    ),
    (Reads::Table, "csv", &["merge", "IN", "--out", "OUT"]),
    (
        Reads::Config,
        "d",
        &[
            "sweep",
            "--from-deg",
            "1",
            "--to-deg",
            "1",
            "--duration-s",
            "1",
            "--quiet",
            "--robot",
            "IN",
            "--out",
            "OUT",
        ],
    ),
];

/// The files every case reads from: a robot written out, a run CSV, a sweep table, each with
/// its sidecar, all in one folder (the config names its meshes beside it).
struct Originals {
    dir: tempfile::TempDir,
}

impl Originals {
    fn new() -> Self {
        let dir = tempfile::tempdir().expect("tempdir");
        let d = dir.path();
        succeeds(&["robot", "--write", &s(d)]);
        succeeds(&["run", "--duration-s", "1", "--out", &s(&d.join("r.csv"))]);
        let sweep = tempfile::tempdir().expect("tempdir");
        crate::common::one_condition_sweep(sweep.path());
        for name in ["sweep.csv", "sweep.csv.meta.toml"] {
            std::fs::copy(sweep.path().join(name), d.join(name)).expect("copy");
        }
        Originals { dir }
    }

    fn path(&self, reads: Reads) -> PathBuf {
        self.dir.path().join(match reads {
            Reads::Config => "robot.toml",
            Reads::RunCsv => "r.csv",
            Reads::Table => "sweep.csv",
        })
    }

    /// Every file under the folder and a hash of its bytes (`None`: not a regular file).
    fn hashes(&self) -> Vec<(PathBuf, Option<String>)> {
        entries(self.dir.path())
            .into_iter()
            .map(|p| {
                let meta = std::fs::symlink_metadata(&p).ok();
                // A sparse file past every reader's limit is compared by its length.
                let hash = meta.filter(std::fs::Metadata::is_file).and_then(|m| {
                    if m.len() > 64 << 20 {
                        return Some(format!("{} bytes", m.len()));
                    }
                    let bytes = std::fs::read(&p).ok()?;
                    Some(format!("{:x}", sha2::Sha256::digest(&bytes)))
                });
                (p, hash)
            })
            .collect()
    }
}

fn s(p: &Path) -> String {
    p.to_string_lossy().into_owned()
}

/// The input of `kind` for a command reading `reads`, made in the originals' folder (case `n`).
fn make_input(o: &Originals, reads: Reads, kind: &str, n: usize) -> PathBuf {
    let original = o.path(reads);
    let ext = original
        .extension()
        .map(|e| e.to_string_lossy().into_owned())
        .unwrap_or_default();
    let p = o.dir.path().join(format!("in{n}.{ext}"));
    let text = std::fs::read_to_string(&original).expect("original");
    match kind {
        "regular" => return original,
        "fifo" => {
            let made = std::process::Command::new("mkfifo").arg(&p).status();
            assert!(made.is_ok_and(|s| s.success()), "mkfifo makes a FIFO");
        }
        "folder" => std::fs::create_dir(&p).expect("folder"),
        "symlink" => std::os::unix::fs::symlink(&original, &p).expect("symlink"),
        "hard link" => std::fs::hard_link(&original, &p).expect("hard link"),
        "device" => return PathBuf::from("/dev/zero"),
        "huge" => {
            // Sparse: past every reader's limit (4 GB for tables) without using the disk.
            let f = std::fs::File::create(&p).expect("huge");
            f.set_len(5 << 30).expect("sparse");
        }
        "empty" => std::fs::write(&p, "").expect("empty"),
        "nul" => std::fs::write(&p, vec![0u8; 100_000]).expect("nul"),
        "cut" => {
            // Cut in the middle of a line after most of the file: a config just after a
            // key's `=`, a CSV just after a comma.
            let mark = if reads == Reads::Config { "= " } else { "," };
            let at = text[text.len() * 2 / 3..]
                .find(mark)
                .expect("a place to cut");
            std::fs::write(&p, &text[..text.len() * 2 / 3 + at + mark.len()]).expect("cut");
        }
        "reordered" => std::fs::write(&p, reordered(reads, &text)).expect("reordered"),
        "foreign" => {
            // A file of the other kind: a CSV for a config, the config for a CSV.
            let other = if reads == Reads::Config {
                o.path(Reads::RunCsv)
            } else {
                o.path(Reads::Config)
            };
            std::fs::copy(other, &p).expect("foreign");
        }
        _ => unreachable!("{kind}"),
    }
    // A table needs its sidecar to be read at all: every kind gets one.
    if reads == Reads::Table && !p.starts_with("/dev") {
        let sidecar = quadgait::run::provenance::Provenance::sidecar_of(&p);
        std::fs::copy(
            o.path(Reads::Table).with_extension("csv.meta.toml"),
            sidecar,
        )
        .expect("sidecar");
    }
    p
}

/// The same content with its parts in another order: the config's tables reversed, a CSV's
/// last two columns swapped in every line.
fn reordered(reads: Reads, text: &str) -> String {
    if reads == Reads::Config {
        let table: toml::Table = toml::from_str(text).expect("config");
        let (plain, tables): (Vec<_>, Vec<_>) = table.iter().partition(|(_, v)| !v.is_table());
        let mut out = String::new();
        // Plain keys first (after a [table] they would belong to it), then the tables reversed.
        for (k, v) in plain.into_iter().chain(tables.into_iter().rev()) {
            let mut one = toml::Table::new();
            one.insert(k.clone(), v.clone());
            out += &toml::to_string(&one).expect("toml");
        }
        return out;
    }
    text.lines()
        .map(|line| {
            let mut cells: Vec<&str> = line.split(',').collect();
            let n = cells.len();
            cells.swap(n - 1, n - 2);
            cells.join(",") + "\n"
        })
        .collect()
}

/// The output of `kind` for a command writing `ext`, in `dir`, for `input`.
fn make_output(dir: &Path, input: &Path, ext: &str, kind: &str) -> String {
    let p = dir.join(format!("out.{ext}"));
    match kind {
        "new" => {}
        "existing" => std::fs::write(&p, "old\n").expect("existing"),
        "input" => return s(input),
        "input's sidecar" => return s(&quadgait::run::provenance::Provenance::sidecar_of(input)),
        "symlink" => std::os::unix::fs::symlink(input, &p).expect("symlink"),
        "fifo" => {
            let made = std::process::Command::new("mkfifo").arg(&p).status();
            assert!(made.is_ok_and(|s| s.success()), "mkfifo makes a FIFO");
        }
        "folder" => std::fs::create_dir(&p).expect("folder"),
        "trailing slash" => return format!("{}/", s(&p)),
        _ => unreachable!("{kind}"),
    }
    s(&p)
}

/// The exit code the contract gives a command reading an input of `input` and writing an
/// output of `output`.
fn expected_exit(reads: Reads, writes: &str, input: &str, output: &str) -> i32 {
    let input_ok = match input {
        "regular" | "symlink" | "hard link" => true,
        // A config's tables in another order are the same config; a table's columns are read
        // by name; a run CSV's columns are in one order, its header says.
        "reordered" => reads != Reads::RunCsv,
        _ => false,
    };
    if !input_ok {
        return 2;
    }
    let folder_writer = writes == "d";
    match output {
        // A sweep's --out is a folder: an existing one is resumed into, a trailing slash names
        // it, and a file there is refused.
        "folder" | "trailing slash" if folder_writer => 0,
        "existing" if folder_writer => 2,
        "new" | "existing" => 0,
        _ => 2,
    }
}

/// One case; `Err` says what went wrong.
fn case(
    o: &Originals,
    command: usize,
    input_kind: &str,
    output_kind: &str,
    n: usize,
) -> Result<(), String> {
    let (reads, ext, line) = COMMANDS[command];
    // A command without an output takes only the input kinds; a sweep's output is a folder,
    // and one named as an input's sidecar would be made among the inputs.
    if (ext.is_empty() && output_kind != "new") || (ext == "d" && output_kind == "input's sidecar")
    {
        return Ok(());
    }
    let input = make_input(o, reads, input_kind, n);
    let work = tempfile::tempdir().expect("tempdir");
    let out = if ext.is_empty() {
        String::new()
    } else {
        make_output(work.path(), &input, ext, output_kind)
    };
    let args: Vec<String> = line
        .iter()
        .map(|a| match *a {
            "IN" => s(&input),
            "OUT" => out.clone(),
            a => a.to_owned(),
        })
        .collect();
    let argv: Vec<&str> = args.iter().map(String::as_str).collect();
    let before = o.hashes();
    let got = quadgait_bounded(&argv, LIMIT);
    let err = String::from_utf8_lossy(&got.stderr);
    let want = expected_exit(reads, ext, input_kind, output_kind);
    let code = got.status.code();
    if code != Some(want) {
        return Err(format!(
            "{args:?} ({input_kind} → {output_kind}): exit {code:?}, want {want}: {err}"
        ));
    }
    if want != 0 {
        let lines: Vec<&str> = err
            .lines()
            .filter(|l| !l.trim().is_empty())
            .filter(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
            .collect();
        if lines.len() != 1 || !lines[0].starts_with("error:") || err.contains("panicked") {
            return Err(format!("{args:?}: not one error line: {err}"));
        }
    }
    if o.hashes() != before {
        return Err(format!(
            "{args:?} ({input_kind} → {output_kind}) changed an input"
        ));
    }
    Ok(())
}

/// Every command × every input kind (the output new), then every command × every output kind
/// (the input regular): each case as the contract says.
#[test]
fn no_input_or_output_kind_hangs_changes_an_input_or_breaks_the_exit_table() {
    let o = Originals::new();
    let mut failures = Vec::new();
    let mut n = 0;
    for command in 0..COMMANDS.len() {
        for input in INPUT_KINDS {
            n += 1;
            failures.extend(case(&o, command, input, "new", n).err());
        }
        for output in &OUTPUT_KINDS[1..] {
            n += 1;
            failures.extend(case(&o, command, "regular", output, n).err());
        }
    }
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
