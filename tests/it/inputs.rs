//! Bad input gets one clear line: physical ranges, geometry the meshes do not follow, sizes
//! bounded before allocating, type and syntax errors named, usage errors exit 2; outputs never
//! replace inputs; the binary runs on its embedded robot.

use std::path::Path;
use std::process::Command;

use crate::common::{assert_clean_failure, quadgait, small_sweep, stdout, temp_files};

#[test]
fn run_refuses_to_write_over_its_robot_config() {
    let dir = tempfile::tempdir().expect("tempdir");
    let config = dir.path().join("v.toml");
    let shipped = quadgait::model::RobotConfig::default_path();
    let text = std::fs::read_to_string(&shipped).expect("config");
    // Mesh paths are relative to the config: point them at the shipped assets.
    let assets = shipped.parent().expect("assets").display().to_string();
    let text = text.replace("mesh = \"", &format!("mesh = \"{assets}/"));
    std::fs::write(&config, &text).expect("write");
    let c = config.to_str().expect("utf-8");
    let o = quadgait(&["run", "--robot", c, "--duration-s", "1", "--out", c]);
    assert_clean_failure(&o, 2, "is an input of this command");
    assert_eq!(std::fs::read_to_string(&config).expect("config"), text);
}

#[test]
fn the_binary_runs_on_its_embedded_robot_without_the_source_tree() {
    let o = Command::new(env!("CARGO_BIN_EXE_quadgait"))
        .args(["run", "--duration-s", "1"])
        .env(quadgait::model::assets::EMBEDDED_ENV, "1")
        .output()
        .expect("run");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = Command::new(env!("CARGO_BIN_EXE_quadgait"))
        .arg("robot")
        .env(quadgait::model::assets::EMBEDDED_ENV, "1")
        .output()
        .expect("robot");
    assert!(stdout(&o).contains("quadgait-assets-"), "{}", stdout(&o));
    // The embedded robot is the shipped one.
    let shipped = quadgait(&["robot"]);
    let body = |o: &std::process::Output| stdout(o).lines().skip(1).collect::<Vec<_>>().join("\n");
    assert_eq!(body(&o), body(&shipped));
}

#[test]
fn robot_write_puts_the_shipped_files_in_a_folder_and_never_over_files() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path().join("mine");
    let ds = d.to_str().expect("utf-8");
    let o = quadgait(&["robot", "--write", ds]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let config = d.join("robot.toml");
    let o = quadgait(&["robot", "--robot", config.to_str().expect("utf-8")]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_clean_failure(&quadgait(&["robot", "--write", ds]), 2, "already exists");
}

#[test]
fn physically_absurd_config_values_are_refused_with_their_range() {
    for (set, key) in [
        ("body.mass_kg=1e308", "body.mass_kg"),
        ("body.mass_kg=1e-300", "body.mass_kg"),
        ("physics.gravity_m_s2=1e6", "physics.gravity_m_s2"),
        ("contact.friction=1e9", "contact.friction"),
        ("leg.thigh_length_mm=1e12", "leg.thigh_length_mm"),
        (
            "servo.stiffness_nm_per_rad=1e300",
            "servo.stiffness_nm_per_rad",
        ),
    ] {
        let o = quadgait(&["run", "--duration-s", "1", "--set", set]);
        assert_clean_failure(&o, 2, key);
        assert!(
            String::from_utf8_lossy(&o.stderr).contains("must be in"),
            "{set}: no range"
        );
    }
}

#[test]
fn the_config_accepts_exactly_the_tegotae_rules_ranges() {
    use quadgait::controller::rule::TEGOTAE_RULE;
    for p in TEGOTAE_RULE.params {
        let key = p
            .config_key
            .expect("Tegotae keeps its values in the config");
        let set = |v: f64| {
            let o = format!("{key}={v}");
            quadgait::model::RobotConfig::load_with(
                &quadgait::model::RobotConfig::default_path(),
                &[quadgait::model::ConfigOverride::parse(&o).expect("override")],
            )
        };
        assert!(set(p.max).is_ok(), "{key} = max {}", p.max);
        assert!(set(p.max * 1.01).is_err(), "{key} above max");
        assert_eq!(set(p.min).is_ok(), p.min_inclusive, "{key} = min");
    }
}

#[test]
fn sizes_from_input_are_bounded_before_anything_is_allocated() {
    let dir = tempfile::tempdir().expect("tempdir");
    let o = small_sweep(
        dir.path(),
        "1",
        &["--param", "sigma=0:500:0.01", "--param", "t1_ms=1:500:0.01"],
    );
    assert_clean_failure(&o, 2, "conditions");
    for mesh in ["/dev/zero", "/dev/urandom"] {
        let o = quadgait(&[
            "run",
            "--duration-s",
            "1",
            "--set",
            &format!("weight.mesh=\"{mesh}\""),
        ]);
        assert_clean_failure(&o, 2, "not a regular file");
    }
}

#[cfg(feature = "gui")]
#[test]
fn a_capture_of_absurdly_many_frames_is_a_usage_error() {
    let o = quadgait(&[
        "capture",
        "--every-s",
        "1e-7",
        "--until-s",
        "1e6",
        "--out",
        "x.png",
    ]);
    // Refused by --every-s's floor (one control step) or by the frame count.
    assert_clean_failure(&o, 2, "every-s");
}

#[cfg(feature = "gui")]
#[test]
fn a_gif_rate_its_delays_cannot_play_is_refused_and_help_names_the_clip_formats() {
    let o = quadgait(&["capture", "--fps", "30", "--out", "x.gif"]);
    assert_clean_failure(&o, 2, "nearest is 33.33");
    let help = crate::common::stdout(&crate::common::succeeds(&["capture", "--help"]));
    assert!(help.contains("GIF") && help.contains("MP4"), "{help}");
    let help = crate::common::stdout(&crate::common::succeeds(&["--help"]));
    assert!(help.contains("clip (GIF, or MP4"), "{help}");
}

#[test]
fn negative_values_given_as_separate_arguments_reach_their_parsers() {
    let o = quadgait(&["plot", "x.csv", "--out", "x.png", "--window-s", "-5:0.005"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("unexpected argument"), "{err}");
    let o = quadgait(&[
        "plot",
        "x.csv",
        "--out",
        "x.png",
        "--contact-threshold-n",
        "-1",
    ]);
    assert_clean_failure(&o, 2, "contact threshold");
}

#[test]
fn geometry_keys_that_the_meshes_do_not_follow_are_refused() {
    for (set, key) in [
        ("leg.toe_radius_mm=12", "leg.toe_radius_mm"),
        ("leg.thigh_length_mm=80", "leg.thigh_length_mm"),
        ("leg.shank_length_mm=60", "leg.shank_length_mm"),
    ] {
        let o = quadgait(&["run", "--duration-s", "1", "--set", set]);
        assert_clean_failure(&o, 2, key);
        assert!(String::from_utf8_lossy(&o.stderr).contains("disagrees with"));
    }
    // Within the tolerance, the mesh's own value runs.
    let o = quadgait(&["run", "--duration-s", "1", "--set", "leg.toe_radius_mm=8.2"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// A closed sphere of about 80 000 triangles (an icosphere, 6 subdivisions), 22 mm across.
fn fine_sphere_stl(path: &Path) {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let mut v: Vec<[f32; 3]> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .to_vec();
    let mut f: Vec<[usize; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..6 {
        let mut cache = std::collections::HashMap::new();
        let mut mid = |a: usize, b: usize, v: &mut Vec<[f32; 3]>| {
            *cache.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let p = [0, 1, 2].map(|i| (v[a][i] + v[b][i]) / 2.0);
                v.push(p);
                v.len() - 1
            })
        };
        f = f
            .iter()
            .flat_map(|&[a, b, c]| {
                let (ab, bc, ca) = (mid(a, b, &mut v), mid(b, c, &mut v), mid(c, a, &mut v));
                [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
            })
            .collect();
    }
    let on_sphere = |p: [f32; 3]| {
        let n = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        p.map(|x| x / n * 11.0)
    };
    let mut bytes = vec![0u8; 80];
    bytes.extend((f.len() as u32).to_le_bytes());
    for tri in &f {
        bytes.extend([0u8; 12]);
        for &i in tri {
            for x in on_sphere(v[i]) {
                bytes.extend(x.to_le_bytes());
            }
        }
        bytes.extend([0u8; 2]);
    }
    std::fs::write(path, bytes).expect("write STL");
}

#[test]
fn a_fine_closed_mesh_is_a_valid_part_with_its_true_hull() {
    let dir = tempfile::tempdir().expect("tempdir");
    let stl = dir.path().join("sphere.stl");
    fine_sphere_stl(&stl);
    let mesh = quadgait::model::mesh::TriMesh::load_stl_mm(&stl).expect("a valid fine sphere");
    assert!(mesh.triangles.len() >= 80_000);
    let hull = mesh.hull_volume_m3().expect("hull");
    let sphere = 4.0 / 3.0 * std::f64::consts::PI * 0.011f64.powi(3);
    assert!(
        (hull / sphere - 1.0).abs() < 0.02,
        "hull {hull} vs sphere {sphere}"
    );
    let o = quadgait(&[
        "run",
        "--duration-s",
        "1",
        "--set",
        &format!("weight.mesh=\"{}\"", stl.display()),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn config_errors_name_the_key_the_type_and_the_line() {
    let o = quadgait(&["run", "--duration-s", "1", "--set", "body.mass_kg=abc"]);
    assert_clean_failure(&o, 2, "body.mass_kg takes a float");
    let o = quadgait(&[
        "run",
        "--duration-s",
        "1",
        "--set",
        "physics.solver_iterations=2.5",
    ]);
    assert_clean_failure(&o, 2, "physics.solver_iterations = 2.5");
    let dir = tempfile::tempdir().expect("tempdir");
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "# a robot\n[body]\nmass_kg = = 1\n").expect("write");
    let o = quadgait(&["run", "--robot", bad.to_str().expect("utf-8")]);
    assert_clean_failure(&o, 2, "line 3, column");
    assert!(String::from_utf8_lossy(&o.stderr).contains("(in [body])"));
}

#[test]
fn a_huge_mesh_is_named_for_its_size_and_a_bogus_backend_for_itself() {
    let dir = tempfile::tempdir().expect("tempdir");
    let stl = dir.path().join("huge.stl");
    // A cube 1e9 mm across (twelve triangles).
    let s = 5e8f32;
    let c = |i: u8| {
        [
            if i & 1 != 0 { s } else { -s },
            if i & 2 != 0 { s } else { -s },
            if i & 4 != 0 { s } else { -s },
        ]
    };
    let faces: [[u8; 3]; 12] = [
        [0, 2, 1],
        [1, 2, 3],
        [4, 5, 6],
        [5, 7, 6],
        [0, 1, 4],
        [1, 5, 4],
        [2, 6, 3],
        [3, 6, 7],
        [0, 4, 2],
        [2, 4, 6],
        [1, 3, 5],
        [3, 7, 5],
    ];
    let mut bytes = vec![0u8; 80];
    bytes.extend(12u32.to_le_bytes());
    for f in faces {
        bytes.extend([0u8; 12]);
        for i in f {
            for x in c(i) {
                bytes.extend(x.to_le_bytes());
            }
        }
        bytes.extend([0u8; 2]);
    }
    std::fs::write(&stl, bytes).expect("write");
    let o = quadgait(&[
        "run",
        "--duration-s",
        "1",
        "--set",
        &format!("weight.mesh=\"{}\"", stl.display()),
    ]);
    assert_clean_failure(&o, 2, "m across");
    #[cfg(feature = "gui")]
    {
        let o = Command::new(env!("CARGO_BIN_EXE_quadgait"))
            .args(["capture", "--no-ui", "--out"])
            .arg(dir.path().join("x.png"))
            .env("WGPU_BACKEND", "bogus")
            .output()
            .expect("capture");
        assert_clean_failure(&o, 1, "WGPU_BACKEND=\"bogus\" names no backend");
    }
}

#[test]
fn usage_errors_found_after_parsing_exit_2() {
    let o = quadgait(&["run", "--duration-s", "5", "--change", "4.95:theta_deg=1.5"]);
    assert_clean_failure(&o, 2, "may never act");
    let o = quadgait(&["run", "--duration-s", "5", "--change", "4.5:theta_deg=1.5"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = quadgait(&[
        "run",
        "--duration-s",
        "5",
        "--controller",
        "tegotae",
        "--change",
        "1:theta_deg=1.5",
    ]);
    assert_clean_failure(&o, 2, "this robot runs tegotae");
    let o = quadgait(&["summarize", "a.csv", "b.csv", "--theta-deg", "0.5"]);
    assert_clean_failure(&o, 2, "give one per run");
    #[cfg(feature = "gui")]
    {
        let o = quadgait(&[
            "capture",
            "--at-s",
            "5",
            "--every-s",
            "1",
            "--until-s",
            "2",
            "--out",
            "x.png",
        ]);
        assert_clean_failure(&o, 2, "is before --at-s");
    }
}

#[test]
fn plot_refuses_to_write_over_the_csv_it_plots() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("run.png");
    let c = csv.to_str().expect("utf-8");
    assert!(
        quadgait(&["run", "--duration-s", "1", "--out", c])
            .status
            .success()
    );
    let before = std::fs::read(&csv).expect("csv");
    assert_clean_failure(&quadgait(&["plot", c, "--out", c]), 2, "is an input");
    assert_eq!(std::fs::read(&csv).expect("csv"), before);
}

#[test]
fn a_chart_is_never_written_over_a_link_or_a_device_and_leaves_no_temp_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("run.csv");
    let c = csv.to_str().expect("utf-8");
    assert!(
        quadgait(&["run", "--duration-s", "2", "--out", c])
            .status
            .success()
    );
    let link = dir.path().join("full.png");
    std::os::unix::fs::symlink("/dev/full", &link).expect("symlink");
    let o = quadgait(&["plot", c, "--out", link.to_str().expect("utf-8")]);
    assert_clean_failure(&o, 2, "symbolic link");
    assert!(
        std::fs::symlink_metadata(&link)
            .expect("link")
            .file_type()
            .is_symlink()
    );
    let good = dir.path().join("fig.png");
    let o = quadgait(&["plot", c, "--out", good.to_str().expect("utf-8")]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let leftovers = temp_files(dir.path());
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn endless_inputs_are_refused_before_they_are_read() {
    // /dev/zero never ends: a reader that does not check would grow until killed. `timeout`
    // turns such a regression into a failure instead of a hung test.
    for args in [
        vec!["summarize", "/dev/zero", "--theta-deg", "1"],
        vec![
            "plot",
            "/dev/zero",
            "--out",
            "/tmp/quadgait-never-written.png",
        ],
        vec!["run", "--robot", "/dev/zero", "--duration-s", "1"],
    ] {
        let o = Command::new("timeout")
            .arg("20")
            .arg(env!("CARGO_BIN_EXE_quadgait"))
            .args(&args)
            .output()
            .expect("timeout(1) runs");
        assert_clean_failure(&o, 2, "not a regular file");
    }
}

#[test]
fn a_run_csv_without_rows_is_refused_by_every_reader_alike() {
    let dir = tempfile::tempdir().expect("tmp");
    let empty = dir.path().join("empty.csv");
    std::fs::write(&empty, quadgait::output::run_csv_columns().join(",") + "\n").expect("write");
    let csv = empty.to_str().expect("utf-8");
    let png = dir.path().join("e.png");
    for args in [
        vec!["summarize", csv, "--theta-deg", "1"],
        vec!["plot", csv, "--out", png.to_str().expect("utf-8")],
    ] {
        assert_clean_failure(&quadgait(&args), 2, "no rows");
    }
    assert!(!png.exists(), "no chart of a run that never happened");
}

#[test]
fn export_refuses_one_file_for_both_formats_and_a_vanishing_time_step_is_out_of_range() {
    let dir = tempfile::tempdir().expect("tmp");
    let x = dir.path().join("x.xml");
    let x = x.to_str().expect("utf-8");
    let o = quadgait(&["export", "--mjcf", x, "--urdf", x]);
    assert_clean_failure(&o, 2, "another output of this command");
    assert!(!Path::new(x).exists(), "nothing written");
    let o = quadgait(&["run", "--set", "physics.dt_ms=1e-300", "--duration-s", "1"]);
    assert_clean_failure(&o, 2, "physics.dt_ms");
}
