//! The command line as a user meets it: `run` writes the CSV schema and a summary; every bad
//! input gets one clear line and a non-zero exit (2 for usage), never a panic; a diverging
//! simulation stops with a message and keeps the rows already written.

use crate::common::{assert_clean_failure, quadgait};
use std::path::{Path, PathBuf};
use std::process::Output;
use std::sync::atomic::AtomicBool;

use quadgait::controller::GaitParams;
use quadgait::model::{Robot, RobotConfig};
use quadgait::output::{RunCsvWriter, run_csv_columns};
use quadgait::run::experiment::{Ending, run_simulation};
use quadgait::sim::Simulation;

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A copy of the shipped assets in a temp dir, with `edit` applied to the config text.
fn robot_copy(dir: &Path, edit: impl Fn(String) -> String) -> PathBuf {
    let src = RobotConfig::default_path();
    let assets = src.parent().expect("assets dir");
    for entry in std::fs::read_dir(assets).expect("assets") {
        let p = entry.expect("entry").path();
        if p.is_dir() {
            continue;
        }
        std::fs::copy(&p, dir.join(p.file_name().expect("name"))).expect("copy");
    }
    let cfg = dir.join("robot.toml");
    let text = std::fs::read_to_string(&cfg).expect("config");
    std::fs::write(&cfg, edit(text)).expect("write");
    cfg
}

#[test]
fn run_writes_the_csv_schema_and_a_summary() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("run.csv");
    let o = quadgait(&[
        "run",
        "--theta-deg",
        "1.09",
        "--duration-s",
        "3",
        "--out",
        csv.to_str().expect("utf8"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).expect("csv");
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(run_csv_columns().join(",").as_str()));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 300, "one row per 10 ms step");
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), 16);
        assert_eq!(&r[13..], ["0.0000"; 3], "no outside force without a push");
        let t: f64 = r[0].parse().expect("t_s");
        assert!((t - i as f64 * 0.01).abs() < 1e-9);
        for v in &r[1..8] {
            let a: f64 = v.parse().expect("angle");
            assert!((0.0..std::f64::consts::TAU).contains(&a), "{v}");
        }
        for v in &r[8..12] {
            let n: f64 = v.parse().expect("force");
            assert!(n >= 0.0);
        }
        let g = r[12];
        assert!(
            g == "none" || quadgait::analysis::Gait::from_name(g).is_some(),
            "{g}"
        );
    }
    let out = String::from_utf8_lossy(&o.stdout);
    for needle in [
        "maintained gaits",
        "mean forward speed",
        "wall time",
        "fell: no",
    ] {
        assert!(out.contains(needle), "{needle} not in {out}");
    }
}

#[test]
fn bad_parameters_are_usage_errors() {
    for (args, mentions) in [
        (vec!["run", "--theta-deg", "0"], "theta"),
        (vec!["run", "--theta-deg", "-1"], "theta"),
        (vec!["run", "--theta-deg", "NaN"], "theta"),
        (vec!["run", "--theta-deg", "1e9"], "theta"),
        (vec!["run", "--theta-deg", "abc"], "not a number"),
        (vec!["run", "--t1-ms", "-5"], "T1"),
        (vec!["run", "--t1-ms", "1e-300"], "[0.1, 10000]"),
        (vec!["run", "--sigma", "-1"], "sigma"),
        (vec!["run", "--duration-s", "0"], "duration"),
        (vec!["run", "--duration-s", "-10"], "duration"),
        (vec!["frobnicate"], "unrecognized subcommand"),
        (vec!["run", "--set", "nonsense"], "KEY=VALUE"),
        (vec!["run", "--change", "10:speed=2"], "unknown key 'speed'"),
        (
            vec!["run", "--change", "10:theta_deg=99"],
            "theta' = 99 deg must be in (0, 30]",
        ),
        (
            vec!["plot", "x.csv", "--out", "x.png", "--mark", "soon"],
            "not a time",
        ),
    ] {
        let o = quadgait(&args);
        assert_clean_failure(&o, 2, mentions);
    }
    // A change after the end of the run is refused before anything runs.
    let late = quadgait(&["run", "--duration-s", "5", "--change", "5:theta_deg=1.5"]);
    assert_clean_failure(&late, 2, "not before the end of the run");
}

#[test]
fn run_reports_its_parameter_changes() {
    let o = quadgait(&[
        "run",
        "--theta-deg",
        "0.4",
        "--duration-s",
        "4",
        "--change",
        "2:theta_deg=1.5",
        "--change",
        "3:sigma=10,t1_ms=25",
    ]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines[0].starts_with("theta' = 0.40 deg"), "{out}");
    assert_eq!(lines[1], "then at 2.0 s: theta' = 1.50 deg", "{out}");
    assert_eq!(
        lines[2], "then at 3.0 s: T1 = 25 ms, sigma' = 10 ms/N",
        "{out}"
    );
    assert!(lines[0].ends_with("; 4 s simulated"), "{out}");
    assert!(lines[3].starts_with("maintained gaits"), "{out}");
}

#[test]
fn bad_robot_files_are_one_line_errors() {
    let missing = quadgait(&[
        "run",
        "--robot",
        "/nonexistent/robot.toml",
        "--duration-s",
        "1",
    ]);
    assert_clean_failure(&missing, 2, "cannot read robot config");

    let dir = tempfile::tempdir().expect("tempdir");
    let corrupt = dir.path().join("corrupt.toml");
    std::fs::write(&corrupt, "[body\nmass_kg = ").expect("write");
    let o = quadgait(&[
        "run",
        "--robot",
        corrupt.to_str().expect("utf8"),
        "--duration-s",
        "1",
    ]);
    assert_clean_failure(&o, 2, "invalid");

    let negative = dir.path().join("neg");
    std::fs::create_dir(&negative).expect("dir");
    let cfg = robot_copy(&negative, |t| {
        t.replace("mass_kg = 0.525", "mass_kg = -0.525")
    });
    let o = quadgait(&[
        "run",
        "--robot",
        cfg.to_str().expect("utf8"),
        "--duration-s",
        "1",
    ]);
    assert_clean_failure(&o, 2, "body.mass_kg");

    let unknown = quadgait(&["run", "--set", "body.wings=2", "--duration-s", "1"]);
    assert_clean_failure(&unknown, 2, "unknown config key");

    let unreachable = quadgait(&[
        "run",
        "--set",
        "trajectory.stance_height_mm=500",
        "--duration-s",
        "1",
    ]);
    assert_clean_failure(&unreachable, 2, "out of the leg's reach");
}

fn write_binary_stl(path: &Path, triangles: &[[[f32; 3]; 3]]) {
    let mut bytes = vec![0u8; 80];
    bytes.extend((triangles.len() as u32).to_le_bytes());
    for t in triangles {
        bytes.extend([0u8; 12]);
        for v in t {
            for c in v {
                bytes.extend(c.to_le_bytes());
            }
        }
        bytes.extend([0u8; 2]);
    }
    std::fs::write(path, bytes).expect("stl");
}

#[test]
fn bad_meshes_are_one_line_errors() {
    // A corrupt STL: a binary header promising triangles that are not there.
    let dir = tempfile::tempdir().expect("tempdir");
    let cfg = robot_copy(dir.path(), |t| t);
    let mut bytes = vec![0u8; 80];
    bytes.extend(1000u32.to_le_bytes());
    bytes.extend([1u8; 7]);
    std::fs::write(dir.path().join("weight.stl"), bytes).expect("write");
    let o = quadgait(&[
        "run",
        "--robot",
        cfg.to_str().expect("utf8"),
        "--duration-s",
        "1",
    ]);
    assert_clean_failure(&o, 2, "weight.stl");

    // A degenerate mesh: four triangles in one plane.
    let flat = [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [0.0, 10.0, 0.0]];
    write_binary_stl(&dir.path().join("weight.stl"), &[flat; 4]);
    let o = quadgait(&[
        "run",
        "--robot",
        cfg.to_str().expect("utf8"),
        "--duration-s",
        "1",
    ]);
    assert_clean_failure(&o, 2, "flat");

    // A non-convex mesh: two small cubes 100 mm apart — its hull is mostly empty space.
    let cube = |x0: f32| -> Vec<[[f32; 3]; 3]> {
        let v = |i: usize| {
            [
                x0 + 10.0 * ((i >> 2) & 1) as f32,
                10.0 * ((i >> 1) & 1) as f32,
                10.0 * (i & 1) as f32,
            ]
        };
        [
            (0, 1, 3, 2),
            (4, 6, 7, 5),
            (0, 4, 5, 1),
            (2, 3, 7, 6),
            (0, 2, 6, 4),
            (1, 5, 7, 3),
        ]
        .iter()
        .flat_map(|&(a, b, c, d)| [[v(a), v(b), v(c)], [v(a), v(c), v(d)]])
        .collect()
    };
    let mut two = cube(0.0);
    two.extend(cube(100.0));
    write_binary_stl(&dir.path().join("weight.stl"), &two);
    let o = quadgait(&[
        "run",
        "--robot",
        cfg.to_str().expect("utf8"),
        "--duration-s",
        "1",
    ]);
    assert_clean_failure(&o, 2, "far from convex");

    // A missing STL.
    std::fs::remove_file(dir.path().join("weight.stl")).expect("rm");
    let o = quadgait(&[
        "run",
        "--robot",
        cfg.to_str().expect("utf8"),
        "--duration-s",
        "1",
    ]);
    assert_clean_failure(&o, 2, "cannot open STL");
}

#[test]
fn unwritable_output_is_a_one_line_error() {
    let o = quadgait(&[
        "run",
        "--duration-s",
        "1",
        "--out",
        "/nonexistent/dir/run.csv",
    ]);
    assert_clean_failure(&o, 1, "cannot write /nonexistent/dir/run.csv");
}

#[test]
fn a_diverging_simulation_stops_and_keeps_its_rows() {
    let robot = Robot::load_default().expect("robot");
    let mut sim = Simulation::new(&robot, GaitParams::PAPER_WALK).expect("sim");
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("run.csv");
    let mut writer = RunCsvWriter::create(&path, 0.5).expect("csv");
    for _ in 0..50 {
        let s = sim.step().expect("healthy step");
        writer.write(&s).expect("row");
    }
    // Poison the state as a numerical blow-up would leave it: the next step must catch it before
    // handing it to the physics engine again.
    let body = sim.handles().body;
    sim.world_mut().bodies[body].set_translation(glam::Vec3::NAN, false);
    let stop = AtomicBool::new(false);
    let result = run_simulation(sim, 10.0, 0.05, &stop, |s| writer.write(s));
    assert!(
        matches!(result.ending, Ending::Diverged(_)),
        "{:?}",
        result.ending
    );
    assert_eq!(result.steps, 0);
    drop(writer);
    let text = std::fs::read_to_string(&path).expect("csv kept");
    assert_eq!(
        text.lines().count(),
        51,
        "header + the 50 rows before the failure"
    );
}

/// The backticked names of `text`, with `<gait>` and `<leg>` written out for every gait and leg.
fn documented_names(text: &str) -> std::collections::BTreeSet<String> {
    let gaits: Vec<&str> = quadgait::analysis::Gait::ALL
        .iter()
        .map(|g| g.name())
        .collect();
    let legs: Vec<&str> = quadgait::model::Leg::ALL.iter().map(|l| l.name()).collect();
    let mut names = std::collections::BTreeSet::new();
    for name in text.split('`').skip(1).step_by(2) {
        for g in &gaits {
            for l in &legs {
                names.insert(name.replace("<gait>", g).replace("<leg>", l));
            }
        }
    }
    names
}

#[test]
fn docs_cli_lists_the_columns_the_binary_writes() {
    let doc = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/cli.md"))
        .expect("docs/cli.md");
    let after = |marker: &str| {
        let rest = &doc[doc.find(marker).unwrap_or_else(|| panic!("{marker}")) + marker.len()..];
        rest.split('`')
            .nth(1)
            .expect("a backticked list")
            .to_owned()
    };
    assert_eq!(
        after("in this column order:"),
        run_csv_columns().join(","),
        "docs/cli.md's run CSV columns"
    );
    assert_eq!(
        after("add the body's pose after `gait`:"),
        quadgait::output::RUN_CSV_POSE_COLUMNS.join(","),
        "docs/cli.md's pose columns"
    );
    let start = doc
        .find("Its columns are `theta_deg`")
        .expect("the sweep columns");
    let end = start + doc[start..].find("\n\n").expect("paragraph end");
    let documented = documented_names(&doc[start..end]);
    let missing: Vec<String> = quadgait::run::sweep::header(&[])
        .into_iter()
        .filter(|c| !documented.contains(c))
        .collect();
    assert!(
        missing.is_empty(),
        "sweep columns missing from docs/cli.md: {missing:?}"
    );
}
