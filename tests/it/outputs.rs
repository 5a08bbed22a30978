//! The output policy (crates/quadgait-run/src/output/policy.rs), driven through every command that writes a file:
//! an output that is an input, an input's sidecar, a hard link or a symbolic link to an input, a
//! FIFO or a folder is refused with exit 2, and no input changes.

use std::path::{Path, PathBuf};

use crate::common::{assert_clean_failure, one_condition_sweep, quadgait, succeeds};

/// The ways an output path can stand for something that must not be written.
const KINDS: [&str; 6] = ["input", "sidecar", "hard link", "symlink", "fifo", "folder"];

/// A bad output path of `kind` for `input`, made in `dir`.
fn bad_output(dir: &Path, input: &Path, kind: &str, n: usize) -> PathBuf {
    let fresh = dir.join(format!("out{n}.dat"));
    match kind {
        "input" => input.to_owned(),
        "sidecar" => {
            let mut name = input.file_name().expect("name").to_os_string();
            name.push(".meta.toml");
            input.with_file_name(name)
        }
        "hard link" => {
            std::fs::hard_link(input, &fresh).expect("hard link");
            fresh
        }
        "symlink" => {
            std::os::unix::fs::symlink(input, &fresh).expect("symlink");
            fresh
        }
        "fifo" => {
            let made = std::process::Command::new("mkfifo").arg(&fresh).status();
            assert!(
                made.is_ok_and(|s| s.success()),
                "mkfifo (coreutils) makes a FIFO"
            );
            fresh
        }
        "folder" => {
            std::fs::create_dir(&fresh).expect("folder");
            fresh
        }
        _ => unreachable!("{kind}"),
    }
}

#[test]
fn no_command_writes_over_an_input_its_sidecar_a_link_a_fifo_or_a_folder() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let s = |p: &Path| p.to_string_lossy().into_owned();
    let robot_dir = d.join("robot");
    succeeds(&["robot", "--write", &s(&robot_dir)]);
    let config = robot_dir.join("robot.toml");
    std::fs::write(robot_dir.join("robot.toml.meta.toml"), "# a sidecar\n").expect("sidecar");
    let run_csv = d.join("r.csv");
    succeeds(&["run", "--duration-s", "2", "--out", &s(&run_csv)]);
    let sweep_dir = d.join("sweep");
    one_condition_sweep(&sweep_dir);
    let table = sweep_dir.join("sweep.csv");
    let mut n = 0;
    for kind in KINDS {
        // (input, the command line with OUT where the output goes)
        let commands: [(&Path, Vec<String>); 5] = [
            (
                &config,
                vec!["run", "--duration-s", "1", "--robot", &s(&config), "--out"]
                    .into_iter()
                    .map(String::from)
                    .collect(),
            ),
            (
                &config,
                vec!["export", "--robot", &s(&config), "--mjcf"]
                    .into_iter()
                    .map(String::from)
                    .collect(),
            ),
            (
                &run_csv,
                vec!["plot", &s(&run_csv), "--out"]
                    .into_iter()
                    .map(String::from)
                    .collect(),
            ),
            (
                &run_csv,
                vec!["summarize", "--theta-deg", "0.99", &s(&run_csv), "--out"]
                    .into_iter()
                    .map(String::from)
                    .collect(),
            ),
            (
                &table,
                vec!["merge", &s(&table), "--out"]
                    .into_iter()
                    .map(String::from)
                    .collect(),
            ),
        ];
        for (input, command) in commands {
            n += 1;
            let out = bad_output(d, input, kind, n);
            let sidecar = bad_output(d, input, "sidecar", 0);
            let before = (std::fs::read(input).ok(), std::fs::read(&sidecar).ok());
            let mut args: Vec<String> = command.clone();
            args.push(s(&out));
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let o = quadgait(&args);
            assert_clean_failure(&o, 2, &out.file_name().expect("name").to_string_lossy());
            let after = (std::fs::read(input).ok(), std::fs::read(&sidecar).ok());
            assert!(
                before == after,
                "{kind}: {args:?} changed {}",
                input.display()
            );
        }
    }
}

/// A link planted as a sweep's lock file is neither followed nor truncated.
#[test]
fn a_symlinked_lock_file_is_refused_and_its_target_kept() {
    let dir = tempfile::tempdir().expect("tempdir");
    let target = dir.path().join("target.txt");
    std::fs::write(&target, "keep\n").expect("target");
    let out = dir.path().join("s");
    std::fs::create_dir(&out).expect("folder");
    std::os::unix::fs::symlink(&target, out.join("sweep.csv.lock")).expect("symlink");
    let o = crate::common::small_sweep(&out, "1", &[]);
    assert_clean_failure(&o, 2, "sweep.csv.lock");
    assert_eq!(std::fs::read_to_string(&target).expect("target"), "keep\n");
}

/// A run whose output fills up (here a file-size limit: `ulimit -f`, with SIGXFSZ ignored so the
/// write fails with EFBIG, as a full disk fails with ENOSPC) exits 1 and leaves whole rows only:
/// every reader takes the file as it is.
#[test]
fn a_run_csv_that_cannot_grow_keeps_whole_rows_and_fails() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("r.csv");
    let script = format!(
        "trap '' XFSZ; ulimit -f 64; exec '{}' run --duration-s 30 --out '{}'",
        env!("CARGO_BIN_EXE_quadgait"),
        csv.display()
    );
    let o = std::process::Command::new("sh")
        .args(["-c", &script])
        .output()
        .expect("sh runs");
    assert_clean_failure(&o, 1, "cannot write");
    let size = std::fs::metadata(&csv)
        .expect("the rows before are kept")
        .len();
    assert!(size > 1000 && size <= 64 * 1024, "{size} bytes");
    let text = std::fs::read_to_string(&csv).expect("utf-8");
    assert!(text.ends_with('\n'), "a cut row at the end");
    let c = csv.to_string_lossy();
    let o = quadgait(&["summarize", "--theta-deg", "0.99", &c]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// A chart name `merge` cannot write is refused before the merged table is written, so a failed
/// command leaves no half of its outputs.
#[test]
fn merge_refuses_a_chart_it_cannot_write_before_writing_its_table() {
    let dir = tempfile::tempdir().expect("tempdir");
    let sweep = dir.path().join("s");
    one_condition_sweep(&sweep);
    let out = dir.path().join("m.csv");
    let o = quadgait(&[
        "merge",
        &sweep.join("sweep.csv").to_string_lossy(),
        "--out",
        &out.to_string_lossy(),
        "--chart",
        &dir.path().join("m.jpg").to_string_lossy(),
    ]);
    assert_clean_failure(&o, 2, ".png");
    assert!(
        !out.exists(),
        "the table was written before the chart was refused"
    );
}

/// The run CSV's writer itself (what the app's "export CSV" writes through, under a name it
/// makes up) never follows a link or writes into a FIFO.
#[test]
fn the_run_csv_writer_refuses_a_link_and_a_fifo() {
    let dir = tempfile::tempdir().expect("tempdir");
    let target = dir.path().join("keep.txt");
    std::fs::write(&target, "keep\n").expect("target");
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink(&target, &link).expect("symlink");
    let tol = quadgait::analysis::DEFAULT_TOLERANCE_RAD;
    assert!(quadgait::output::RunCsvWriter::create(&link, tol).is_err());
    assert_eq!(std::fs::read_to_string(&target).expect("target"), "keep\n");
    let fifo = dir.path().join("fifo.csv");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    assert!(made.is_ok_and(|s| s.success()), "mkfifo makes a FIFO");
    assert!(quadgait::output::RunCsvWriter::create(&fifo, tol).is_err());
}
