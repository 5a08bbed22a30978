//! Issue 32's reproducers, one test per class: each gives its exit code and one `error:` line,
//! and leaves its inputs as they were.

use std::path::Path;

use crate::common::{assert_clean_failure, one_condition_sweep, quadgait, succeeds};

fn s(p: &Path) -> String {
    p.to_string_lossy().into_owned()
}

/// A one-condition sweep table with its sidecar, in a new folder.
fn table() -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().expect("tempdir");
    one_condition_sweep(&dir.path().join("sw"));
    let t = dir.path().join("sw/sweep.csv");
    (dir, t)
}

/// `table` rewritten by `edit` (header and rows as cells) into `name` beside it, with its
/// sidecar copied.
fn edited(table: &Path, name: &str, edit: impl Fn(&mut Vec<Vec<String>>)) -> std::path::PathBuf {
    let text = std::fs::read_to_string(table).expect("table");
    let mut cells: Vec<Vec<String>> = text
        .lines()
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    edit(&mut cells);
    let out = table.with_file_name(name);
    let body: String = cells.iter().map(|r| r.join(",") + "\n").collect();
    std::fs::write(&out, body).expect("write");
    let sidecar = quadgait::run::provenance::Provenance::sidecar_of;
    std::fs::copy(sidecar(table), sidecar(&out)).expect("sidecar");
    out
}

fn column(cells: &[Vec<String>], name: &str) -> usize {
    cells[0].iter().position(|c| c == name).expect("column")
}

/// D6: a table whose columns were reordered merges by name into the same table.
#[test]
fn a_reordered_table_merges_by_column_name() {
    let (dir, t) = table();
    let swapped = edited(&t, "swapped.csv", |cells| {
        let (a, b) = (column(cells, "lf_cycles"), column(cells, "mean_speed_m_s"));
        for row in cells.iter_mut() {
            row.swap(a, b);
        }
    });
    let (m1, m2) = (dir.path().join("m1.csv"), dir.path().join("m2.csv"));
    succeeds(&["merge", &s(&t), "--out", &s(&m1)]);
    succeeds(&["merge", &s(&swapped), "--out", &s(&m2)]);
    assert_eq!(
        std::fs::read(&m1).expect("m1"),
        std::fs::read(&m2).expect("m2")
    );
}

/// D7, D8: a cell outside its domain, an extra or a missing column, an empty file, NUL bytes,
/// a cut row, a `gaits` cell that lies: exit 2 naming the line and column; no output written.
#[test]
fn a_malformed_table_is_refused_naming_line_and_column() {
    let (dir, t) = table();
    type Edit = Box<dyn Fn(&mut Vec<Vec<String>>)>;
    let set = |name: &'static str, value: &'static str| -> Edit {
        Box::new(move |cells: &mut Vec<Vec<String>>| {
            let c = column(cells, name);
            cells[1][c] = value.into();
        })
    };
    let cases: Vec<(&str, Edit, &str)> = vec![
        ("fell", set("fell", "yes"), "column fell"),
        ("fell2", set("fell", "2"), "column fell"),
        ("neg", set("lf_cycles", "-5"), "column lf_cycles"),
        ("frac", set("lf_cycles", "2.7"), "column lf_cycles"),
        ("nan", set("frac_trot", "nan"), "column frac_trot"),
        ("lie", set("gaits", "walk"), "column gaits"),
        (
            "extra",
            Box::new(|cells: &mut Vec<Vec<String>>| {
                cells[0].push("extra".into());
                cells[1].push("1".into());
            }),
            "extra",
        ),
        (
            "missing",
            Box::new(|cells: &mut Vec<Vec<String>>| {
                let c = column(cells, "fell");
                for row in cells.iter_mut() {
                    row.remove(c);
                }
            }),
            "column fell",
        ),
        (
            "short",
            Box::new(|cells: &mut Vec<Vec<String>>| {
                cells[1].pop();
            }),
            "line 2",
        ),
    ];
    for (name, edit, mentions) in cases {
        let bad = edited(&t, &format!("{name}.csv"), edit);
        let out = dir.path().join(format!("{name}-m.csv"));
        let o = quadgait(&["merge", &s(&bad), "--out", &s(&out)]);
        assert_clean_failure(&o, 2, mentions);
        assert!(!out.exists(), "{name}: an output was written");
    }
    let raw = |name: &str, bytes: &[u8]| {
        let p = edited(&t, name, |_| {});
        std::fs::write(&p, bytes).expect("write");
        p
    };
    let text = std::fs::read(&t).expect("table");
    for (bad, mentions) in [
        (raw("empty.csv", b""), "empty"),
        (raw("nul.csv", &[0u8; 5000]), "nul.csv"),
        (raw("cut.csv", &text[..text.len() - 7]), "cut"),
    ] {
        let o = quadgait(&["merge", &s(&bad), "--out", &s(&dir.path().join("x.csv"))]);
        assert_clean_failure(&o, 2, mentions);
    }
}

/// D4: a sidecar planning more conditions than any sweep may is refused before it is expanded.
#[test]
fn a_sidecars_plan_is_bounded_by_the_condition_cap() {
    let (dir, t) = table();
    let sidecar = quadgait::run::provenance::Provenance::sidecar_of(&t);
    let mut doc: toml::Table =
        toml::from_str(&std::fs::read_to_string(&sidecar).expect("sidecar")).expect("toml");
    let many: Vec<toml::Value> = (0..30_000)
        .map(|i| toml::Value::Float(f64::from(i)))
        .collect();
    let settings = doc["settings"].as_table_mut().expect("settings");
    settings.insert("theta_deg".into(), many.clone().into());
    let mut axis = toml::Table::new();
    axis.insert("key".into(), "t1_ms".into());
    axis.insert("values".into(), many.into());
    settings.insert("axes".into(), vec![toml::Value::Table(axis)].into());
    std::fs::write(&sidecar, toml::to_string(&doc).expect("toml")).expect("write");
    let o = quadgait(&["merge", &s(&t), "--out", &s(&dir.path().join("m.csv"))]);
    assert_clean_failure(&o, 2, "1000000 conditions");
}

/// D3, D9, D10, D14: convergence's report over its config, a chart named as the table, an
/// URDF inside the MJCF's mesh folder, a trailing slash: refused (exit 2), nothing changed.
#[test]
fn every_output_of_a_command_goes_through_the_policy() {
    let (dir, t) = table();
    let d = dir.path();
    let cv = d.join("cv");
    succeeds(&["robot", "--write", &s(&cv)]);
    let config = cv.join("convergence.txt");
    std::fs::copy(cv.join("robot.toml"), &config).expect("copy");
    let before = std::fs::read(&config).expect("config");
    let o = quadgait(&[
        "convergence",
        "--from-deg",
        "1",
        "--to-deg",
        "1",
        "--duration-s",
        "1",
        "--robot",
        &s(&config),
        "--out",
        &s(&cv),
    ]);
    assert_clean_failure(&o, 2, "convergence.txt");
    assert_eq!(std::fs::read(&config).expect("config"), before);
    let m = d.join("m.png");
    let o = quadgait(&["merge", &s(&t), "--out", &s(&m), "--chart", &s(&m)]);
    assert_clean_failure(&o, 2, "another output");
    assert!(!m.exists());
    let o = quadgait(&[
        "export",
        "--mjcf",
        &s(&d.join("a.xml")),
        "--urdf",
        &s(&d.join("a_meshes/body.stl")),
    ]);
    assert_clean_failure(&o, 2, "another output");
    let o = quadgait(&[
        "merge",
        &s(&t),
        "--out",
        &format!("{}/", s(&d.join("t.csv"))),
    ]);
    assert_clean_failure(&o, 2, "ends in '/'");
    assert!(!d.join("t.csv.meta.toml").exists(), "half a pair left");
}

/// D12: every file of a live sweep is refused to another command (exit 1, as its lock is).
#[test]
fn a_live_sweeps_files_are_refused_to_other_writers() {
    let dir = tempfile::tempdir().expect("tempdir");
    let live = dir.path().join("live");
    let mut sweep = std::process::Command::new(env!("CARGO_BIN_EXE_quadgait"))
        .args([
            "sweep",
            "--from-deg",
            "1",
            "--to-deg",
            "1",
            "--duration-s",
            "100000",
            "--jobs",
            "1",
            "--quiet",
            "--out",
            &s(&live),
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("sweep");
    let sidecar = live.join("sweep.csv.meta.toml");
    for _ in 0..600 {
        if sidecar.exists() && live.join("sweep.csv.lock").exists() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let before = std::fs::read(&sidecar).expect("the sweep wrote its sidecar");
    let results: Vec<_> = ["sweep.csv.meta.toml", "sweep.log", "fig12.png"]
        .iter()
        .map(|name| quadgait(&["run", "--duration-s", "1", "--out", &s(&live.join(name))]))
        .collect();
    let _ = sweep.kill();
    let _ = sweep.wait();
    for o in &results {
        assert_clean_failure(o, 1, "another quadgait");
    }
    assert_eq!(std::fs::read(&sidecar).expect("sidecar"), before);
}

/// D18 and the cheap unclear cases: each refused up front (exit 2) in one line.
#[test]
fn flags_that_would_be_ignored_or_misreported_are_refused() {
    let cases: [&[&str]; 6] = [
        &[
            "run",
            "--duration-s",
            "3",
            "--push",
            "1:3,0,0:1",
            "--push",
            "1.5:0,2,0",
        ],
        &[
            "run",
            "--duration-s",
            "3",
            "--warm-start-s",
            "2",
            "--push",
            "1:3,0,0",
        ],
        &["run", "--controller", "tegotae ", "--duration-s", "1"],
        &["run", "--duration-s", "1e-300"],
        &["run", "--duration-s", "1", "--omega-rad-s", "3"],
        &[
            "convergence",
            "--from-deg",
            "1",
            "--to-deg",
            "1",
            "--duration-s",
            "1",
            "--set",
            "physics.substeps=60",
            "--out",
            "/nonexistent/cv",
        ],
    ];
    for args in cases {
        let o = quadgait(args);
        assert_clean_failure(&o, 2, "");
    }
}

/// D5: a 900 KB value is cut in the error line; a TOML error is one line with its column.
#[test]
fn errors_are_one_readable_line() {
    // One argument may hold at most 128 KiB (Linux), so 100 KB stands for the 900 KB file value.
    let value = "x".repeat(100_000);
    let set = format!("leg.knee_front={value}");
    for args in [
        &["run", "--duration-s", "1", "--set", &set][..],
        &["run", "--theta-deg", &value],
    ] {
        let o = quadgait(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{}", &err[..err.len().min(500)]);
        assert!(err.len() < 3000, "{} bytes of error", err.len());
        assert!(
            err.contains("bytes left out"),
            "{}",
            &err[..err.len().min(500)]
        );
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let x = dir.path().join("x.csv");
    succeeds(&["run", "--duration-s", "1", "--out", &s(&x)]);
    std::fs::write(dir.path().join("x.csv.meta.toml"), "not = [toml\n").expect("sidecar");
    let o = quadgait(&["plot", &s(&x), "--out", &s(&dir.path().join("x.png"))]);
    assert_clean_failure(&o, 2, "column");
    assert_eq!(String::from_utf8_lossy(&o.stderr).lines().count(), 1);
}
