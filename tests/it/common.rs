//! Helpers the integration tests share.

use std::process::{Command, Output};

use quadgait::model::{ConfigOverride, Robot, RobotConfig};

/// Runs the `quadgait` binary with `args` and collects what it did.
pub fn quadgait(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quadgait"))
        .args(args)
        .output()
        .expect("the quadgait binary runs")
}

/// `--set`-style changes (`key=value`) as config overrides.
fn overrides(sets: &[&str]) -> Vec<ConfigOverride> {
    sets.iter()
        .map(|s| ConfigOverride::parse(s).expect("override"))
        .collect()
}

/// The default robot config with `--set`-style changes.
pub fn config_with(sets: &[&str]) -> RobotConfig {
    RobotConfig::load_with(&RobotConfig::default_path(), &overrides(sets)).expect("config")
}

/// The default robot (config and meshes) with `--set`-style changes.
pub fn robot_with(sets: &[&str]) -> Robot {
    Robot::load_with(&RobotConfig::default_path(), &overrides(sets)).expect("robot")
}

/// A failure the way users should see it: the exit code, one line naming the problem, no panic.
pub fn assert_clean_failure(o: &Output, code: i32, mentions: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(code), "stderr: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
    assert!(
        err.to_lowercase().contains(&mentions.to_lowercase()),
        "'{mentions}' not in: {err}"
    );
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    // clap adds a "Usage:" and a "--help" hint to usage errors; the problem is on the first line.
    assert!(lines[0].starts_with("error:"), "{err}");
    if code != 2 {
        assert_eq!(lines.len(), 1, "more than one line: {err}");
    }
}

/// What a run printed.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A 3-condition sweep (θ' 0.5–0.7°) of `duration` seconds into `out`, plus `extra` flags.
pub fn small_sweep(out: &std::path::Path, duration: &str, extra: &[&str]) -> Output {
    let out = out.to_str().expect("utf-8 path");
    let mut args = vec![
        "sweep",
        "--from-deg",
        "0.5",
        "--to-deg",
        "0.7",
        "--step-deg",
        "0.1",
        "--duration-s",
        duration,
        "--jobs",
        "1",
        "--quiet",
        "--out",
        out,
    ];
    args.extend_from_slice(extra);
    quadgait(&args)
}

/// The temp files (`*.tmp*`) left in `dir`: an output written atomically leaves none.
pub fn temp_files(dir: &std::path::Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .expect("dir")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp"))
        .collect()
}

/// Runs `quadgait` with `args` and asserts it succeeded (its stderr in the message).
pub fn succeeds(args: &[&str]) -> Output {
    let o = quadgait(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// The command line of a one-condition sweep (θ' 1°, 1 s), before its `--out` and any flags.
pub const ONE_CONDITION_SWEEP: [&str; 8] = [
    "sweep",
    "--from-deg",
    "1",
    "--to-deg",
    "1",
    "--duration-s",
    "1",
    "--quiet",
];

/// A one-condition sweep ([`ONE_CONDITION_SWEEP`]) into `out`, which must succeed; its table is
/// `out/sweep.csv`.
pub fn one_condition_sweep(out: &std::path::Path) {
    let out = out.to_str().expect("utf-8 path");
    succeeds(&[&ONE_CONDITION_SWEEP[..], &["--out", out]].concat());
}

/// Every path under `dir`, folders included.
pub fn entries(dir: &std::path::Path) -> std::collections::BTreeSet<std::path::PathBuf> {
    let mut all = std::collections::BTreeSet::new();
    let mut todo = vec![dir.to_owned()];
    while let Some(d) = todo.pop() {
        let Ok(list) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in list.flatten() {
            let p = e.path();
            if e.file_type().is_ok_and(|t| t.is_dir()) {
                todo.push(p.clone());
            }
            all.insert(p);
        }
    }
    all
}

/// Runs `quadgait` with `args`, killed after `limit` (a hang fails the test, naming the
/// command, instead of blocking the test run); standard input is closed.
pub fn quadgait_bounded(args: &[&str], limit: std::time::Duration) -> Output {
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_quadgait"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the quadgait binary runs");
    // The pipes are drained on threads, so a chatty command cannot block on a full pipe.
    let drain = |mut r: Box<dyn std::io::Read + Send>| {
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            let _ = r.read_to_end(&mut bytes);
            bytes
        })
    };
    let out = drain(Box::new(child.stdout.take().expect("stdout")));
    let err = drain(Box::new(child.stderr.take().expect("stderr")));
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{args:?} did not finish in {limit:?}: a hang");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    Output {
        status,
        stdout: out.join().unwrap_or_default(),
        stderr: err.join().unwrap_or_default(),
    }
}

/// A GIF's canvas size and each frame's size, decoded in full (a truncated file fails here).
#[cfg(feature = "gui")]
pub fn gif_frame_sizes(path: &std::path::Path) -> ((u16, u16), Vec<(u16, u16)>) {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut decoder = options.read_info(file).expect("decodes");
    let canvas = (decoder.width(), decoder.height());
    let mut frames = Vec::new();
    while let Some(frame) = decoder.read_next_frame().expect("frame") {
        frames.push((frame.width, frame.height));
    }
    (canvas, frames)
}
