//! The exit-code table (src/cli/exit.rs, README "Exit codes"), walked per command: one bad input of
//! each class exits 2, a run that cannot write its output exits 1, each with one `error:` line
//! naming the problem.

use crate::common::{assert_clean_failure, one_condition_sweep, quadgait, succeeds};

/// A config key that does not exist: the same `--set` error for every command that builds the
/// robot.
const BAD_KEY: &str = "body.wings=2";

#[test]
fn a_bad_config_value_exits_2_from_every_command_that_builds_the_robot() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = |name: &str| dir.path().join(name).to_string_lossy().into_owned();
    let (sweep_dir, conv_dir, mjcf) = (out("s"), out("c"), out("r.xml"));
    let commands: Vec<Vec<&str>> = vec![
        vec!["run", "--duration-s", "1"],
        vec!["bench", "--seconds", "1"],
        vec!["sweep", "--duration-s", "1", "--out", &sweep_dir],
        vec!["convergence", "--duration-s", "1", "--out", &conv_dir],
        vec!["export", "--mjcf", &mjcf],
    ];
    for command in commands {
        for set in [BAD_KEY, "body.mass_kg=-1", "physics.solver_iterations=2.5"] {
            let mut args = command.clone();
            args.extend(["--set", set]);
            let o = quadgait(&args);
            assert_clean_failure(&o, 2, set.split('=').next().expect("key"));
        }
    }
}

/// A trajectory the leg cannot reach is found when the rule starts, inside a sweep's worker:
/// still the input's fault.
#[test]
fn an_unreachable_trajectory_exits_2_from_run_and_from_a_sweep() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().to_string_lossy().into_owned();
    let set = "trajectory.stance_height_mm=135";
    let o = quadgait(&["run", "--duration-s", "1", "--set", set]);
    assert_clean_failure(&o, 2, "out of the leg's reach");
    let sweep = crate::common::ONE_CONDITION_SWEEP;
    let o = quadgait(&[&sweep[..], &["--set", set, "--out", &out]].concat());
    assert_clean_failure(&o, 2, "out of the leg's reach");
}

#[test]
fn a_bad_plan_exits_2_from_both_sweep_commands() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().to_string_lossy().into_owned();
    for command in ["sweep", "convergence"] {
        let o = quadgait(&[
            command,
            "--from-deg",
            "1.7",
            "--to-deg",
            "0.2",
            "--out",
            &out,
        ]);
        assert_clean_failure(&o, 2, "from <= to");
    }
    let o = quadgait(&[
        "sweep",
        "--param",
        "sigma=8:9:1",
        "--param",
        "sigma=8:9:1",
        "--out",
        &out,
    ]);
    assert_clean_failure(&o, 2, "swept twice");
}

#[test]
fn a_missing_or_unreadable_input_file_exits_2() {
    let dir = tempfile::tempdir().expect("tempdir");
    let missing = dir.path().join("none.csv").to_string_lossy().into_owned();
    let png = dir.path().join("x.png").to_string_lossy().into_owned();
    let merged = dir.path().join("m.csv").to_string_lossy().into_owned();
    let o = quadgait(&["plot", &missing, "--out", &png]);
    assert_clean_failure(&o, 2, "none.csv");
    let o = quadgait(&["summarize", "--theta-deg", "1", &missing]);
    assert_clean_failure(&o, 2, "none.csv");
    let o = quadgait(&["merge", &missing, "--out", &merged]);
    assert_clean_failure(&o, 2, "none.csv");
    let o = quadgait(&["run", "--duration-s", "1", "--robot", &missing]);
    assert_clean_failure(&o, 2, "none.csv");
}

#[test]
fn an_output_that_cannot_be_written_exits_1() {
    let dir = tempfile::tempdir().expect("tempdir");
    let run_csv = dir.path().join("r.csv").to_string_lossy().into_owned();
    succeeds(&["run", "--duration-s", "2", "--out", &run_csv]);
    let table_dir = dir.path().join("s").to_string_lossy().into_owned();
    one_condition_sweep(std::path::Path::new(&table_dir));
    let table = format!("{table_dir}/sweep.csv");
    // Under a regular file: no folder can be made there, not even by root.
    let nowhere = |name: &str| format!("{run_csv}/{name}");
    let cases: Vec<Vec<String>> = vec![
        vec![
            "run".into(),
            "--duration-s".into(),
            "1".into(),
            "--out".into(),
            nowhere("r.csv"),
        ],
        vec![
            "plot".into(),
            run_csv.clone(),
            "--out".into(),
            nowhere("p.png"),
        ],
        vec![
            "summarize".into(),
            run_csv.clone(),
            "--out".into(),
            nowhere("s.csv"),
        ],
        vec![
            "merge".into(),
            table.clone(),
            "--out".into(),
            nowhere("m.csv"),
        ],
        vec!["export".into(), "--mjcf".into(), nowhere("r.xml")],
    ];
    for case in cases {
        let args: Vec<&str> = case.iter().map(String::as_str).collect();
        let o = quadgait(&args);
        assert_clean_failure(&o, 1, &format!("{run_csv}/"));
    }
}

/// A flag that another flag would override, or that the command does not use, is refused with
/// both named (exit 2), never silently ignored.
#[test]
fn a_flag_that_would_be_ignored_exits_2_naming_both() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("s").to_string_lossy().into_owned();
    let cases: [(&[&str], &str); 5] = [
        (
            &["sweep", "--sigma", "9", "--param", "sigma=8:9:1"],
            "--sigma 9",
        ),
        (
            &["sweep", "--t1-ms", "25", "--param", "t1_ms=20:25:5"],
            "--t1-ms 25",
        ),
        (
            &[
                "sweep",
                "--set",
                "trajectory.stance_sag_mm=1",
                "--param",
                "trajectory.stance_sag_mm=0:1:1",
            ],
            "set (--set or its flag) and swept",
        ),
        (
            &[
                "sweep",
                "--controller",
                "tegotae",
                "--omega-rad-s",
                "3",
                "--param",
                "omega_rad_s=2:3:1",
            ],
            "tegotae.omega_rad_s",
        ),
        (&["convergence", "--theta-deg", "1"], "not --theta-deg"),
    ];
    for (args, names) in cases {
        let mut args = args.to_vec();
        args.extend(["--out", &out]);
        assert_clean_failure(&quadgait(&args), 2, names);
    }
    assert!(!dir.path().join("s").exists(), "nothing was written");
    #[cfg(feature = "gui")]
    {
        let png = dir.path().join("c.png").to_string_lossy().into_owned();
        let o = quadgait(&["capture", "--fps", "5", "--at-s", "1", "--out", &png]);
        assert_clean_failure(&o, 2, "--fps 5");
        // An MP4 of odd sides would come out padded to another size than asked.
        let mp4 = dir.path().join("c.mp4").to_string_lossy().into_owned();
        let o = quadgait(&["capture", "--size", "33x17", "--at-s", "1", "--out", &mp4]);
        assert_clean_failure(&o, 2, "34x18");
    }
}

/// A run without `--out` has its summary as its only output: losing it to a full disk fails the
/// run (exit 1); a reader that closes the pipe early (`| head`) is not a failure.
#[test]
fn a_lost_standard_output_fails_and_a_closed_pipe_does_not() {
    use std::process::{Command, Stdio};
    let full = std::fs::File::create("/dev/full").expect("/dev/full (Linux)");
    let o = Command::new(env!("CARGO_BIN_EXE_quadgait"))
        .args(["run", "--duration-s", "1"])
        .stdout(full)
        .output()
        .expect("runs");
    assert_clean_failure(&o, 1, "cannot write the standard output");
    let mut child = Command::new(env!("CARGO_BIN_EXE_quadgait"))
        .args(["run", "--duration-s", "1"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawns");
    drop(child.stdout.take());
    let o = child.wait_with_output().expect("waits");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}
