//! `quadgait export --mjcf` and `quadgait summarize` without MuJoCo: what the MJCF carries, that
//! bad input is one `error:` line, and that summarize classifies a run CSV like `quadgait run`.

use crate::common::{assert_clean_failure, quadgait};
use quadgait::analysis::{DEFAULT_TOLERANCE_RAD, Gait};
use quadgait::output::{RUN_CSV_HEADER, RUN_CSV_POSE_COLUMNS};

#[test]
fn export_writes_rapiers_robot_and_the_rules_tables() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mjcf = dir.path().join("r.xml");
    let mjcf_s = mjcf.to_string_lossy().into_owned();
    let o = quadgait(&[
        "export",
        "--mjcf",
        &mjcf_s,
        "--set",
        "servo.max_torque_nm=0.8",
        "--set",
        "servo.stiffness_nm_per_rad=5.519",
        "--set",
        "servo.damping_nms_per_rad=0.13",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("total mass 0.9970 kg"), "{stdout}");
    assert!(
        stdout.contains("0.0200 s at 10 ms"),
        "the clamp is reported: {stdout}"
    );
    let x = std::fs::read_to_string(&mjcf).expect("mjcf");
    for part in ["body", "weight", "thigh", "shank", "sensor"] {
        assert!(
            dir.path().join(format!("r_meshes/{part}.stl")).exists(),
            "{part}"
        );
    }
    for want in [
        "integrator=\"implicitfast\"",
        "forcerange=\"-0.8 0.8\"",
        "kp=\"5.519\"",
        "armature=\"0.001\"",
        "damping=\"0.13\"",
        "<geom name=\"toe_rh\" type=\"sphere\"",
        "<numeric name=\"qg_traj_lf\" size=\"36\"",
        "<numeric name=\"qg_start_phase_lag_cycles\" size=\"4\" data=\"0 0 0 0\"/>",
        "<text name=\"qg_timing\" data=\"carry_over\"/>",
        "<key name=\"start\"",
    ] {
        assert!(x.contains(want), "{want} not in the MJCF");
    }
    // The gait table and the run CSV's columns, for tools/mujoco_check.py to read, not re-declare.
    let names: Vec<&str> = Gait::ALL.iter().map(|g| g.name()).collect();
    let lags: Vec<String> = Gait::ALL
        .iter()
        .flat_map(|g| g.ideal_lag_cycles())
        .map(|v| v.to_string())
        .collect();
    for want in [
        format!("<text name=\"qg_gaits\" data=\"{}\"/>", names.join(",")),
        format!(
            "<numeric name=\"qg_gait_lag_cycles\" size=\"18\" data=\"{}\"/>",
            lags.join(" ")
        ),
        format!(
            "<numeric name=\"qg_gait_tolerance_rad\" size=\"1\" data=\"{}\"/>",
            DEFAULT_TOLERANCE_RAD
        ),
        format!(
            "<text name=\"qg_run_csv_header\" data=\"{}\"/>",
            RUN_CSV_HEADER.join(",")
        ),
        format!(
            "<text name=\"qg_run_csv_pose_columns\" data=\"{}\"/>",
            RUN_CSV_POSE_COLUMNS.join(",")
        ),
    ] {
        assert!(x.contains(&want), "{want} not in the MJCF");
    }
    assert!(
        x.contains("data=\"walk,trot,") && x.contains("data=\"0.75 0.5 0.25 0.5 0.5 0 "),
        "walk and trot lead the gait table"
    );
    assert!(
        x.contains("data=\"t_s,phase_lf,phase_lh,phase_rf,phase_rh,dphi_lh,"),
        "the run CSV's header"
    );
    assert_eq!(x.matches("<position ").count(), 8);
    assert_eq!(
        x.matches("type=\"hinge\" axis=\"0 -0.99999994 0\"").count(),
        8
    );
}

#[test]
fn urdf_has_rapiers_links_masses_and_joints() {
    let dir = tempfile::tempdir().expect("tempdir");
    let urdf = dir.path().join("r.urdf");
    let o = quadgait(&["export", "--urdf", &urdf.to_string_lossy()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let x = std::fs::read_to_string(&urdf).expect("urdf");
    assert!(dir.path().join("r_meshes/body.stl").exists());
    assert!(
        !dir.path().join("r.xml").exists(),
        "--urdf alone writes no MJCF"
    );
    assert_eq!(x.matches("<link ").count(), 9);
    assert_eq!(x.matches("type=\"continuous\"").count(), 8);
    let mass_kg: f64 = x
        .split("<mass value=\"")
        .skip(1)
        .map(|t| {
            t.split('"')
                .next()
                .and_then(|v| v.parse::<f64>().ok())
                .expect("mass")
        })
        .sum();
    assert!((mass_kg - 0.997).abs() < 1e-4, "{mass_kg} kg");
    assert_eq!(
        x.matches("<collision>").count(),
        2 + 4,
        "body, weight and the four toes"
    );
}

#[test]
fn export_refuses_bad_input_in_one_line() {
    let dir = tempfile::tempdir().expect("tempdir");
    let config = quadgait::model::RobotConfig::default_path();
    let o = quadgait(&["export", "--mjcf", &config.to_string_lossy()]);
    assert_clean_failure(&o, 2, "is an input of this command");
    let out = dir.path().join("r.xml").to_string_lossy().into_owned();
    let o = quadgait(&["export", "--mjcf", &out, "--set", "body.wings=2"]);
    assert_clean_failure(&o, 2, "unknown config key");
    let o = quadgait(&["export", "--mjcf", &out, "--controller", "tegotae"]);
    assert_clean_failure(&o, 2, "cannot export");
    // A folder where the model would go: refused by the output policy before anything is written.
    let o = quadgait(&["export", "--mjcf", &dir.path().to_string_lossy()]);
    assert_clean_failure(&o, 2, "not a regular file");
    let o = quadgait(&["export"]);
    assert_clean_failure(&o, 2, "--mjcf");
}

#[test]
fn summarize_classifies_a_run_like_run_does() {
    let dir = tempfile::tempdir().expect("tempdir");
    let run = dir.path().join("run.csv").to_string_lossy().into_owned();
    let o = quadgait(&[
        "run",
        "--theta-deg",
        "0.4",
        "--duration-s",
        "120",
        "--out",
        &run,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    let cycles = stdout
        .lines()
        .find_map(|l| l.strip_prefix("LF cycles: "))
        .and_then(|l| l.split_whitespace().next())
        .expect("LF cycles line")
        .to_owned();
    let table = dir.path().join("t.csv").to_string_lossy().into_owned();
    let o = quadgait(&["summarize", "--theta-deg", "0.4", &run, "--out", &table]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = String::from_utf8_lossy(&o.stdout);
    assert!(
        summary.contains(&format!("{cycles} LF cycles")),
        "run: {stdout}\nsummarize: {summary}"
    );
    assert!(summary.contains("speed n/a (no pose columns)"), "{summary}");
    // The walk that `run` reports maintained at 0.40 deg is in the row.
    let maintained = stdout.contains("  walk ");
    let (header, rows) =
        quadgait::run::sweep::read_table(std::path::Path::new(&table)).expect("table");
    assert_eq!(rows.len(), 1);
    // Without pose columns the speed and the fall are unknown: empty cells, as the text says
    // n/a, never a 0 that reads as "did not fall".
    assert!(!rows[0].body_measured, "{:?}", rows[0]);
    let text = std::fs::read_to_string(&table).expect("table text");
    let cells: Vec<&str> = text.lines().nth(1).expect("a row").split(',').collect();
    for column in ["mean_speed_m_s", "fell"] {
        let i = header.iter().position(|h| h == column).expect(column);
        assert_eq!(cells[i], "", "{column} in {text}");
    }
    assert_eq!(
        rows[0].gaits.contains(&quadgait::analysis::Gait::Walk),
        maintained
    );

    let o = quadgait(&["summarize", "--theta-deg", "0.4,0.8", &run]);
    assert_clean_failure(&o, 2, "one per run");
    let missing = dir.path().join("none.csv").to_string_lossy().into_owned();
    let o = quadgait(&["summarize", "--theta-deg", "0.4", &missing]);
    assert_clean_failure(&o, 2, "none.csv");
    let o = quadgait(&["summarize", "--theta-deg", "0.4", &table]);
    assert_clean_failure(&o, 2, "header");
}

#[test]
fn summarize_takes_theta_from_the_runs_sidecar_and_refuses_a_contradiction() {
    let dir = tempfile::tempdir().expect("tempdir");
    let run = dir.path().join("run.csv").to_string_lossy().into_owned();
    crate::common::succeeds(&[
        "run",
        "--theta-deg",
        "0.6",
        "--duration-s",
        "20",
        "--out",
        &run,
    ]);
    let table = dir.path().join("t.csv");
    let out = table.to_string_lossy().into_owned();
    let o = crate::common::succeeds(&["summarize", &run, "--out", &out]);
    assert!(
        crate::common::stdout(&o).contains("theta' 0.60"),
        "{}",
        crate::common::stdout(&o)
    );
    let (_, rows) = quadgait::run::sweep::read_table(&table).expect("table");
    assert_eq!(rows[0].theta_deg, 0.6);
    let o = quadgait(&["summarize", "--theta-deg", "1.2", &run]);
    assert_clean_failure(&o, 2, "records theta_deg = 0.6");
    let bare = dir.path().join("bare.csv");
    std::fs::copy(&run, &bare).expect("copy without its sidecar");
    let o = quadgait(&["summarize", &bare.to_string_lossy()]);
    assert_clean_failure(&o, 2, "give --theta-deg");
}
