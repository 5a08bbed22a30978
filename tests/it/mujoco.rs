//! The cross-engine check (docs/cross-engine.md): the robot `quadgait export --mjcf` writes
//! loads in MuJoCo, weighs what rapier's does, and stands on the same toe forces. Runs
//! `tools/mujoco_check.py --selftest`, so it needs python3 and `pip install mujoco` (.ci/run
//! installs it); without them it fails, saying so, rather than passing unchecked.

use std::path::Path;
use std::process::Command;

use quadgait::controller::GaitParams;
use quadgait::model::{Leg, Robot};
use quadgait::sim::Simulation;

fn python() -> String {
    std::env::var("QUADGAIT_PYTHON").unwrap_or_else(|_| "python3".into())
}

/// rapier's standing toe forces (the protocol the script's selftest uses) and its mass.
fn rapier_standing_forces_n(robot: &Robot) -> ([f64; 4], f64) {
    let forces = quadgait::output::rapier_standing_toe_forces_n(robot).expect("stands");
    let sim = Simulation::new(robot, GaitParams::PAPER_WALK).expect("sim");
    (forces, sim.robot_mass_kg())
}

/// `key=value` lines of the selftest.
fn value<'a>(out: &'a str, key: &str) -> &'a str {
    out.lines()
        .find_map(|l| l.strip_prefix(key)?.strip_prefix('='))
        .unwrap_or_else(|| panic!("no {key}= in the selftest output:\n{out}"))
}

fn selftest(mjcf: &Path, substeps: u32) -> String {
    script(mjcf, &["--selftest", "--substeps", &substeps.to_string()])
}

/// Runs tools/mujoco_check.py on `mjcf` with `args`; its stdout.
fn script(mjcf: &Path, args: &[&str]) -> String {
    let py = python();
    let out = Command::new(&py)
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("tools/mujoco_check.py"))
        .arg(mjcf)
        .args(args)
        .output()
        .unwrap_or_else(|e| {
            panic!("cannot run {py} ({e}): the cross-engine test needs python3 with `pip install mujoco` (.ci/run installs both)")
        });
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "tools/mujoco_check.py {args:?} failed (is `pip install mujoco` done? .ci/run does it): {stderr}"
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Exports the default robot into `dir`; the MJCF's path.
fn export(dir: &Path) -> std::path::PathBuf {
    let mjcf = dir.join("robot.xml");
    let o = Command::new(env!("CARGO_BIN_EXE_quadgait"))
        .args(["export", "--mjcf"])
        .arg(&mjcf)
        .output()
        .expect("quadgait runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    mjcf
}

/// The script's port of the rule, fed the toe forces of a rapier run, steps every leg to the
/// phases that run recorded: the MuJoCo runs use quadgait's rule, not a look-alike. The forces and
/// phases are written at full precision (Rust's shortest round-trip form), so that no rounding
/// moves an actuation across a step boundary: the port must agree to floating-point error.
#[test]
fn the_scripts_rule_replays_a_quadgait_run_exactly() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mjcf = export(dir.path());
    let robot = Robot::load_default().expect("robot");
    let params = GaitParams {
        theta_deg: 0.8,
        ..GaitParams::PAPER_WALK
    };
    let mut sim = Simulation::new(&robot, params).expect("sim");
    let mut csv = String::from("t_s,phase_lf,phase_lh,phase_rf,phase_rh,n_lf,n_lh,n_rf,n_rh\n");
    for _ in 0..1000 {
        let s = sim.step().expect("step");
        let cells: Vec<String> = std::iter::once(s.t_s)
            .chain(s.phases.iter().map(|p| p.rad()))
            .chain(s.normal_forces_n)
            .map(|v| format!("{v}"))
            .collect();
        csv.push_str(&cells.join(","));
        csv.push('\n');
    }
    let run = dir.path().join("run.csv");
    std::fs::write(&run, csv).expect("write run");
    let run = run.to_string_lossy().into_owned();
    let out = script(&mjcf, &["--replay", &run, "--theta-deg", "0.8"]);
    assert_eq!(value(&out, "replay_steps"), "1000", "{out}");
    let err: f64 = value(&out, "replay_max_phase_error_rad")
        .parse()
        .expect("error");
    assert!(err < 1e-9, "phases differ by up to {err} rad");
}

#[test]
fn mujoco_loads_the_export_with_rapiers_mass_and_standing_toe_forces() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mjcf = export(dir.path());
    assert!(dir.path().join("robot_meshes/body.stl").exists());

    let robot = Robot::load_default().expect("robot");
    let (rapier_n, rapier_kg) = rapier_standing_forces_n(&robot);
    let rapier_sum: f64 = rapier_n.iter().sum();
    for substeps in [1, 5] {
        let out = selftest(&mjcf, substeps);
        let mass_kg: f64 = value(&out, "mass_kg").parse().expect("mass");
        assert!(
            (mass_kg - rapier_kg).abs() <= 0.02 * rapier_kg,
            "MuJoCo {mass_kg} kg, rapier {rapier_kg} kg"
        );
        let toe_err_mm: f64 = value(&out, "start_toe_error_mm").parse().expect("err");
        assert!(toe_err_mm < 0.01, "start toes {toe_err_mm} mm off rapier's");
        let mujoco_n: Vec<f64> = value(&out, "toe_force_n")
            .split(',')
            .map(|v| v.parse().expect("force"))
            .collect();
        let sum: f64 = mujoco_n.iter().sum();
        let printed: Vec<f64> = value(&out, "rapier_toe_force_n")
            .split(',')
            .map(|v| v.parse().expect("force"))
            .collect();
        for (p, r) in printed.iter().zip(rapier_n) {
            assert!(
                (p - r).abs() < 1e-4,
                "the selftest prints rapier's {printed:?}, not {rapier_n:?}"
            );
        }
        let report: Vec<String> = Leg::ALL
            .iter()
            .map(|l| {
                let (m, r) = (mujoco_n[l.index()], rapier_n[l.index()]);
                format!(
                    "{} {m:.4}/{r:.4} N ({:+.2} %)",
                    l.name(),
                    100.0 * (m / r - 1.0)
                )
            })
            .collect();
        let report = format!(
            "substeps {substeps}: MuJoCo/rapier sum {sum:.4}/{rapier_sum:.4} N; {}",
            report.join(", ")
        );
        eprintln!("{report}");
        assert!((sum - rapier_sum).abs() <= 0.02 * rapier_sum, "{report}");
        for l in Leg::ALL {
            let (m, r) = (mujoco_n[l.index()], rapier_n[l.index()]);
            assert!((m - r).abs() <= 0.02 * r, "{report}");
        }
    }
}
