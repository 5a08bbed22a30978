//! Trust in the tables: every table has a provenance sidecar; resume and merge refuse other
//! settings; one writer per table; rows reach the file whole, whatever signal ends a run.

use std::path::Path;
use std::process::{Command, Stdio};

use quadgait::run::provenance::Provenance;
use quadgait::run::sweep::Shard;

use crate::common::{assert_clean_failure, quadgait, small_sweep, stdout, temp_files};

/// The table without its last row (an interrupted sweep).
fn drop_last_row(table: &Path) {
    let text = std::fs::read_to_string(table).expect("table");
    let mut lines: Vec<&str> = text.lines().collect();
    lines.pop();
    std::fs::write(table, lines.join("\n") + "\n").expect("write");
}

#[test]
fn a_sweep_writes_its_sidecar_with_the_resolved_robot_and_the_build() {
    let dir = tempfile::tempdir().expect("tempdir");
    let o = small_sweep(dir.path(), "1", &["--set", "contact.friction=0.9"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = dir.path().join("sweep.csv");
    let p = Provenance::read_for(&table)
        .expect("readable")
        .expect("a sidecar");
    let robot = p.settings["robot"].as_table().expect("robot table");
    assert_eq!(robot["contact"]["friction"].as_float(), Some(0.9));
    assert_eq!(p.settings["duration_s"].as_float(), Some(1.0));
    assert_eq!(p.settings["theta_deg"].as_array().map(Vec::len), Some(3));
    let toe = p.settings["meshes"]["toe"].as_str().expect("toe hash");
    assert!(toe.starts_with("sha256:") && toe.len() == 7 + 64, "{toe}");
    assert_eq!(
        p.origin["quadgait_version"].as_str(),
        Some(env!("CARGO_PKG_VERSION"))
    );
}

#[test]
fn resuming_with_other_settings_is_refused_naming_the_setting() {
    let dir = tempfile::tempdir().expect("tempdir");
    assert!(small_sweep(dir.path(), "1", &[]).status.success());
    let table = dir.path().join("sweep.csv");
    drop_last_row(&table);
    let before = std::fs::read(&table).expect("table");
    for (extra, names) in [
        (vec![], "duration_s"),
        (vec!["--set", "body.mass_kg=0.9"], "robot.body.mass_kg"),
        (vec!["--sigma", "4"], "sigma_ms_per_n"),
        (vec!["--t1-ms", "25"], "t1_ms"),
        (vec!["--controller", "tegotae"], "robot.controller.kind"),
    ] {
        let duration = if extra.is_empty() { "2" } else { "1" };
        let o = small_sweep(dir.path(), duration, &extra);
        assert_clean_failure(&o, 2, names);
        assert_eq!(
            std::fs::read(&table).expect("table"),
            before,
            "table untouched"
        );
    }
    // The same settings resume it.
    let o = small_sweep(dir.path(), "1", &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        stdout(&o).contains("2 already there, 1 run now"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn a_resumed_table_drops_a_torn_row_and_rows_foreign_to_the_plan() {
    let dir = tempfile::tempdir().expect("tempdir");
    assert!(small_sweep(dir.path(), "1", &[]).status.success());
    let table = dir.path().join("sweep.csv");
    let whole = std::fs::read_to_string(&table).expect("table");
    // A torn last row: cut inside its last field, so it still parses.
    let cut = whole.trim_end_matches('\n');
    let mut text = cut[..cut.len() - 1].to_owned();
    // And a foreign row before it (another θ', outside the plan).
    let lines: Vec<&str> = whole.lines().collect();
    let foreign = lines[1].replacen("0.5", "0.9", 1);
    text = text.replacen(lines[1], &format!("{}\n{foreign}", lines[1]), 1);
    std::fs::write(&table, &text).expect("write");
    let o = small_sweep(dir.path(), "1", &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        stdout(&o).contains("2 already there, 1 run now"),
        "{}",
        stdout(&o)
    );
    assert_eq!(
        std::fs::read_to_string(&table).expect("table"),
        whole,
        "the resumed table equals the uninterrupted one"
    );
}

#[test]
fn a_second_sweep_into_a_table_being_written_fails_at_once_naming_the_holder() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().to_str().expect("utf-8");
    let mut first = Command::new(env!("CARGO_BIN_EXE_quadgait"))
        .args([
            "sweep",
            "--from-deg",
            "0.5",
            "--to-deg",
            "0.5",
            "--step-deg",
            "0.1",
            "--duration-s",
            "100000",
            "--jobs",
            "1",
            "--quiet",
            "--out",
            out,
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn");
    // The first holds the lock once its pid is in the lock file.
    let lock = dir.path().join("sweep.csv.lock");
    let pid = first.id().to_string();
    while std::fs::read_to_string(&lock)
        .ok()
        .as_deref()
        .map(str::trim)
        != Some(pid.as_str())
    {
        assert!(
            first.try_wait().expect("wait").is_none(),
            "first sweep ended"
        );
        std::thread::yield_now();
    }
    let o = small_sweep(dir.path(), "100000", &[]);
    // Every other writer of that table waits its turn too: merge, summarize and run.
    let table = dir.path().join("sweep.csv").to_string_lossy().into_owned();
    let other = tempfile::tempdir().expect("tempdir");
    let run_csv = other.path().join("r.csv").to_string_lossy().into_owned();
    let ran = quadgait(&["run", "--duration-s", "1", "--out", &run_csv]);
    let shard = other.path().join("s");
    let shard_out = small_sweep(&shard, "1", &[]);
    let shard_table = shard.join("sweep.csv").to_string_lossy().into_owned();
    let writers = [
        quadgait(&["merge", &shard_table, "--out", &table]),
        quadgait(&[
            "summarize",
            "--theta-deg",
            "0.99",
            &run_csv,
            "--out",
            &table,
        ]),
        quadgait(&["run", "--duration-s", "1", "--out", &table]),
    ];
    let _ = first.kill();
    let _ = first.wait();
    assert_clean_failure(&o, 1, &format!("another quadgait (pid {pid})"));
    assert!(ran.status.success() && shard_out.status.success());
    for w in &writers {
        assert_clean_failure(w, 1, &format!("another quadgait (pid {pid})"));
    }
}

#[test]
fn the_same_param_key_twice_and_theta_deg_in_a_sweep_are_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let o = small_sweep(
        dir.path(),
        "1",
        &["--param", "sigma=4:8:4", "--param", "sigma=20:20:1"],
    );
    assert_clean_failure(&o, 2, "swept twice");
    let o = small_sweep(dir.path(), "1", &["--theta-deg", "1.2"]);
    assert_clean_failure(&o, 2, "--from-deg");
    assert!(!dir.path().join("sweep.csv").exists());
}

#[test]
fn merge_refuses_other_settings_and_its_own_input_and_reports_missing_conditions() {
    let dir = tempfile::tempdir().expect("tempdir");
    let a = dir.path().join("a");
    let b = dir.path().join("b");
    assert!(small_sweep(&a, "1", &["--shard", "0/2"]).status.success());
    assert!(small_sweep(&b, "2", &["--shard", "1/2"]).status.success());
    let sa = a.join("sweep.shard-0-of-2.csv");
    let sb = b.join("sweep.shard-1-of-2.csv");
    let merged = dir.path().join("merged.csv");
    let (sa_s, sb_s, m_s) = (
        sa.to_str().expect("utf-8"),
        sb.to_str().expect("utf-8"),
        merged.to_str().expect("utf-8"),
    );
    assert_clean_failure(
        &quadgait(&["merge", sa_s, sb_s, "--out", m_s]),
        2,
        "duration_s",
    );
    assert_clean_failure(
        &quadgait(&["merge", sa_s, "--out", sa_s]),
        2,
        "is an input of this command",
    );
    let o = quadgait(&["merge", sa_s, "--out", m_s]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        stdout(&o).contains("missing 1 of the plan's conditions"),
        "{}",
        stdout(&o)
    );
    assert!(
        Provenance::sidecar_of(&merged).exists(),
        "the merge has a sidecar"
    );
}

#[test]
fn a_table_is_never_renamed_over_a_link_or_a_device() {
    let dir = tempfile::tempdir().expect("tempdir");
    assert!(
        small_sweep(dir.path(), "1", &["--shard", "0/2"])
            .status
            .success()
    );
    let shard = dir.path().join("sweep.shard-0-of-2.csv");
    let link = dir.path().join("full.csv");
    std::os::unix::fs::symlink("/dev/full", &link).expect("symlink");
    let o = quadgait(&[
        "merge",
        shard.to_str().expect("utf-8"),
        "--out",
        link.to_str().expect("utf-8"),
    ]);
    assert_clean_failure(&o, 2, "symbolic link");
    assert!(
        std::fs::symlink_metadata(&link)
            .expect("link")
            .file_type()
            .is_symlink()
    );
    let leftovers = temp_files(dir.path());
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn slurm_arrays_from_0_or_from_1_number_the_shards_from_0() {
    assert_eq!(
        Shard::from_slurm("1", Some("1"), "8"),
        Ok(Shard { index: 0, count: 8 })
    );
    assert_eq!(
        Shard::from_slurm("8", Some("1"), "8"),
        Ok(Shard { index: 7, count: 8 })
    );
    assert_eq!(
        Shard::from_slurm("7", None, "8"),
        Ok(Shard { index: 7, count: 8 })
    );
    assert!(Shard::from_slurm("8", Some("0"), "8").is_err());
    assert!(Shard::from_slurm("0", Some("1"), "8").is_err());
}

/// SIGTERM (what `timeout`, Slurm and `docker stop` send) and SIGKILL at random points of a
/// `run --out`: every row kept is whole (under SIGKILL, all but a last one the kernel cut at a
/// page boundary), and SIGTERM still prints the summary.
#[test]
fn killed_runs_keep_whole_rows_and_sigterm_ends_like_ctrl_c() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
    for trial in 0..20 {
        let csv = dir.path().join(format!("run{trial}.csv"));
        let mut child = Command::new(env!("CARGO_BIN_EXE_quadgait"))
            .args(["run", "--duration-s", "100000", "--out"])
            .arg(&csv)
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("spawn");
        // Wait for a random number of rows (a few hundred to a few thousand) to reach the file.
        seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
        let rows_wanted = 300 + (seed >> 33) % 3000;
        while std::fs::metadata(&csv).map_or(0, |m| m.len()) < rows_wanted * 120 {
            assert!(child.try_wait().expect("wait").is_none(), "run ended early");
            std::thread::yield_now();
        }
        let signal = if trial % 2 == 0 { "-TERM" } else { "-KILL" };
        let killed = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .expect("kill");
        assert!(killed.success());
        let out = child.wait_with_output().expect("wait");
        let text = std::fs::read_to_string(&csv).expect("csv");
        // SIGTERM leaves whole rows only. SIGKILL cannot be caught: the kernel may stop the
        // write in flight at a page boundary of the file, cutting that one row; every row
        // before it is whole.
        let cut = !text.ends_with('\n');
        assert!(
            !cut || (signal == "-KILL" && text.len().is_multiple_of(4096)),
            "trial {trial} ({signal}): a torn last row at {} bytes",
            text.len()
        );
        let whole = if cut {
            &text[..text.rfind('\n').map_or(0, |i| i + 1)]
        } else {
            &text[..]
        };
        assert!(
            whole.lines().all(|l| l.split(',').count() == 16),
            "trial {trial}: a row without 16 fields"
        );
        if signal == "-TERM" {
            assert_eq!(out.status.code(), Some(130), "trial {trial}");
            let summary = String::from_utf8_lossy(&out.stdout);
            assert!(
                summary.contains("wrote"),
                "trial {trial}: no summary: {summary}"
            );
        }
    }
}

/// A sweep killed (SIGTERM or SIGKILL) at random points and resumed each time until it is done
/// gives the table an uninterrupted sweep gives, byte for byte.
#[test]
fn sweeps_killed_at_random_points_resume_to_the_uninterrupted_table() {
    let dir = tempfile::tempdir().expect("tempdir");
    let sweep_args = |out: &Path| -> Vec<String> {
        [
            "sweep",
            "--from-deg",
            "0.4",
            "--to-deg",
            "0.9",
            "--step-deg",
            "0.1",
            "--duration-s",
            "2",
            "--jobs",
            "2",
            "--quiet",
            "--out",
        ]
        .iter()
        .map(|s| s.to_string())
        .chain([out.display().to_string()])
        .collect()
    };
    let reference = dir.path().join("reference");
    let o = Command::new(env!("CARGO_BIN_EXE_quadgait"))
        .args(sweep_args(&reference))
        .output()
        .expect("sweep");
    assert!(o.status.success());
    let want = std::fs::read(reference.join("sweep.csv")).expect("table");
    let mut seed: u64 = 0x2545_F491_4F6C_DD1D;
    for trial in 0..20 {
        let out = dir.path().join(format!("t{trial}"));
        let table = out.join("sweep.csv");
        // Kill once, after a random number (0-4) of the 6 rows are in, then finish.
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        let rows_before_kill = (seed % 5) as usize;
        let mut child = Command::new(env!("CARGO_BIN_EXE_quadgait"))
            .args(sweep_args(&out))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("spawn");
        let rows =
            || std::fs::read_to_string(&table).map_or(0, |t| t.lines().count().saturating_sub(1));
        while rows() < rows_before_kill && child.try_wait().expect("wait").is_none() {
            std::thread::yield_now();
        }
        let signal = if trial % 2 == 0 { "-TERM" } else { "-KILL" };
        let _ = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status();
        let _ = child.wait();
        let o = Command::new(env!("CARGO_BIN_EXE_quadgait"))
            .args(sweep_args(&out))
            .output()
            .expect("resume");
        assert!(
            o.status.success(),
            "trial {trial}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert_eq!(
            std::fs::read(&table).expect("table"),
            want,
            "trial {trial} ({signal} after {rows_before_kill} rows)"
        );
    }
}

/// The physics engine is a setting: a table another engine made (the published rapier3d, a
/// later patch) is not resumed, and the sidecar names the engine.
#[test]
fn a_table_from_another_physics_engine_is_not_resumed() {
    let dir = tempfile::tempdir().expect("tempdir");
    let o = small_sweep(dir.path(), "1", &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let sidecar = dir.path().join("sweep.csv.meta.toml");
    let text = std::fs::read_to_string(&sidecar).expect("sidecar");
    let engine = format!("engine = \"{}\"", quadgait::sim::PHYSICS_ENGINE);
    assert!(text.contains(&engine), "{text}");
    std::fs::write(
        &sidecar,
        text.replace(&engine, "engine = \"rapier3d 0.36.1\""),
    )
    .expect("edit");
    let o = small_sweep(dir.path(), "1", &[]);
    assert_clean_failure(&o, 2, "engine");
}

/// A key the config schema knows is settable whether or not the file spells it out (the shipped
/// robot.toml leaves `controller.force_filter_ms` to its default).
#[test]
fn a_key_the_file_leaves_to_its_default_can_be_set() {
    let o = quadgait(&[
        "run",
        "--duration-s",
        "1",
        "--set",
        "controller.force_filter_ms=20",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = quadgait(&[
        "run",
        "--duration-s",
        "1",
        "--set",
        "controller.force_filter_mss=20",
    ]);
    assert_clean_failure(&o, 2, "unknown config key");
}

/// A table holding two different rows for one condition is refused on resume (one of them is
/// not what the plan computes), and a merge refuses a row its inputs' plan does not hold.
#[test]
fn conflicting_or_stray_rows_are_refused_not_kept() {
    let dir = tempfile::tempdir().expect("tempdir");
    let o = small_sweep(dir.path(), "1", &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = dir.path().join("sweep.csv");
    let text = std::fs::read_to_string(&table).expect("table");
    let row = text.lines().nth(1).expect("a row").to_owned();
    // The same condition again, with another LF cycle count.
    let mut cells: Vec<String> = row.split(',').map(str::to_owned).collect();
    let header: Vec<&str> = text.lines().next().expect("header").split(',').collect();
    let cycles = header
        .iter()
        .position(|h| *h == "lf_cycles")
        .expect("lf_cycles");
    cells[cycles] = "999".into();
    std::fs::write(&table, format!("{text}{}\n", cells.join(","))).expect("append");
    let o = small_sweep(dir.path(), "1", &[]);
    assert_clean_failure(&o, 2, "two different rows");
    // A row of a θ' the plan never had, in a table a merge reads.
    let mut stray: Vec<String> = row.split(',').map(str::to_owned).collect();
    stray[0] = "9.99".into();
    std::fs::write(&table, format!("{text}{}\n", stray.join(","))).expect("append");
    let merged = dir.path().join("m.csv");
    let (t, m) = (table.to_string_lossy(), merged.to_string_lossy());
    let o = quadgait(&["merge", &t, "--out", &m]);
    assert_clean_failure(&o, 2, "not in the plan");
    assert!(!merged.exists(), "nothing written");
}
