//! Sweeps: a short coarse θ' sweep writes a well-formed table; an interrupted sweep resumes and
//! ends byte-identical to an uninterrupted one; shards merged equal the unsharded sweep.

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use quadgait::controller::GaitParams;
use quadgait::model::RobotConfig;
use quadgait::run::merge::merge_tables;
use quadgait::run::sweep::{Shard, SweepAxis, header, read_table, write_table};
use quadgait::run::sweep_run::{SweepPlan, run_sweep};

fn plan(dir: &Path, shard: Shard) -> SweepPlan {
    SweepPlan {
        theta: SweepAxis::range("theta_deg", 0.8, 1.2, 0.2).expect("axis"),
        axes: vec![SweepAxis::parse("sigma=6:10:4").expect("axis")],
        base: GaitParams::PAPER_WALK,
        robot_path: RobotConfig::default_path(),
        overrides: Vec::new(),
        duration_s: 8.0,
        shares_after_s: 0.0,
        jobs: 2,
        shard,
        out_dir: dir.to_owned(),
    }
}

#[test]
fn axis_ranges_are_inclusive_and_exact() {
    let a = SweepAxis::range("theta_deg", 0.20, 1.70, 0.01).expect("paper's sweep");
    assert_eq!(a.values.len(), 151, "the paper's 151 conditions");
    assert_eq!(a.values[0], 0.2);
    assert_eq!(a.values[150], 1.7);
    assert_eq!(a.values[79], 0.99);
    assert!(SweepAxis::parse("x=1:0:1").is_err());
    assert!(SweepAxis::parse("x=0:1:0").is_err());
    assert!(SweepAxis::parse("x=0:1").is_err());
}

#[test]
fn coarse_sweep_writes_a_well_formed_table() {
    let dir = tempfile::tempdir().expect("tempdir");
    let stop = AtomicBool::new(false);
    let p = plan(dir.path(), Shard::ALL);
    let out = run_sweep(&p, &stop, &|_, _, _| {}).expect("sweep");
    assert_eq!(out.planned, 6);
    assert_eq!(out.ran, 6);
    assert!(!out.interrupted);
    let (h, rows) = read_table(&dir.path().join("sweep.csv")).expect("table");
    assert_eq!(h, header(&["sigma".to_owned()]));
    assert_eq!(rows.len(), 6);
    // Sorted: θ' outer, σ' inner; ω0 = θ'/T1.
    let keys: Vec<(f64, f64)> = rows.iter().map(|r| (r.theta_deg, r.params[0].1)).collect();
    assert_eq!(
        keys,
        vec![
            (0.8, 6.0),
            (0.8, 10.0),
            (1.0, 6.0),
            (1.0, 10.0),
            (1.2, 6.0),
            (1.2, 10.0)
        ]
    );
    for r in &rows {
        assert!((r.omega0_deg_s - r.theta_deg / 0.020).abs() < 1e-3);
        assert!(r.mean_speed_m_s.is_finite());
        assert!(!r.fell, "{r:?}");
        assert!(r.lf_cycles >= 1, "{r:?}");
        let total: f64 = r.cycle_fraction.iter().sum();
        assert!((0.0..=1.0 + 1e-9).contains(&total));
    }
}

#[test]
fn interrupted_sweep_resumes_to_the_same_table() {
    let whole = tempfile::tempdir().expect("tempdir");
    let stop = AtomicBool::new(false);
    run_sweep(&plan(whole.path(), Shard::ALL), &stop, &|_, _, _| {}).expect("sweep");
    let expected = std::fs::read(whole.path().join("sweep.csv")).expect("table");

    let parts = tempfile::tempdir().expect("tempdir");
    let p = plan(parts.path(), Shard::ALL);
    // Stop after the second finished condition, as Ctrl-C would.
    let stop = AtomicBool::new(false);
    let first = run_sweep(&p, &stop, &|done, _, _| {
        if done >= 2 {
            stop.store(true, Ordering::Relaxed);
        }
    })
    .expect("partial sweep");
    assert!(first.interrupted && first.rows.len() < 6, "{first:?}");
    // A killed writer can also leave half a line: the resume must drop and redo it.
    let table = parts.path().join("sweep.csv");
    let mut text = std::fs::read_to_string(&table).expect("table");
    text.push_str("1.2,6,60.000,tr");
    std::fs::write(&table, text).expect("write");
    let stop = AtomicBool::new(false);
    let second = run_sweep(&p, &stop, &|_, _, _| {}).expect("resumed sweep");
    assert_eq!(second.skipped, first.rows.len());
    assert_eq!(second.ran, 6 - first.rows.len());
    assert_eq!(std::fs::read(&table).expect("table"), expected);
}

#[test]
fn shards_merge_to_the_unsharded_table() {
    let whole = tempfile::tempdir().expect("tempdir");
    let stop = AtomicBool::new(false);
    let all = run_sweep(&plan(whole.path(), Shard::ALL), &stop, &|_, _, _| {}).expect("sweep");
    let dir = tempfile::tempdir().expect("tempdir");
    let mut inputs = Vec::new();
    for k in 0..2 {
        let shard = Shard { index: k, count: 2 };
        let out = run_sweep(&plan(dir.path(), shard), &stop, &|_, _, _| {}).expect("shard");
        assert_eq!(out.rows.len(), 3);
        inputs.push(out.table);
    }
    let keys = plan(dir.path(), Shard::ALL).param_keys();
    let rows = merge_tables(&inputs, &keys).expect("merge");
    let h = header(&keys);
    assert_eq!(rows, all.rows);
    let merged = dir.path().join("merged.csv");
    write_table(&merged, &h, &rows).expect("write");
    assert_eq!(
        std::fs::read(&merged).expect("merged"),
        std::fs::read(whole.path().join("sweep.csv")).expect("whole")
    );
    assert!(Shard::parse("2/2").is_err() && Shard::parse("0/0").is_err());
}

fn png_size(path: &Path) -> (u32, u32) {
    let file = std::fs::File::open(path).expect("png exists");
    let reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .expect("a valid PNG");
    let info = reader.info();
    (info.width, info.height)
}

#[test]
fn sweep_and_plot_commands_write_tables_and_charts() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("sw");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_quadgait"))
        .args([
            "sweep",
            "--from-deg",
            "0.9",
            "--to-deg",
            "1.1",
            "--step-deg",
            "0.1",
            "--duration-s",
            "10",
            "--param",
            "sigma=6:10:4",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (h, rows) = read_table(&out.join("sweep.csv")).expect("table");
    assert_eq!(h, header(&["sigma".to_owned()]));
    assert_eq!(rows.len(), 6);
    assert_eq!(
        png_size(&out.join("fig12.png")),
        quadgait::charts::FIG12_SIZE
    );
    assert_eq!(
        png_size(&out.join("heatmap.png")),
        quadgait::charts::HEATMAP_SIZE_2D
    );

    let csv = dir.path().join("run.csv");
    let png = dir.path().join("run.png");
    let bin = env!("CARGO_BIN_EXE_quadgait");
    let run = std::process::Command::new(bin)
        .args(["run", "--duration-s", "20", "--out"])
        .arg(&csv)
        .output()
        .expect("runs");
    assert!(run.status.success());
    let plot = std::process::Command::new(bin)
        .arg("plot")
        .arg(&csv)
        .arg("--out")
        .arg(&png)
        .output()
        .expect("runs");
    assert!(
        plot.status.success(),
        "{}",
        String::from_utf8_lossy(&plot.stderr)
    );
    assert_eq!(png_size(&png), quadgait::charts::RUN_CHART_SIZE);
}
