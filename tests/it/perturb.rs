//! Pushes, the drag spring, warm starts and what a push did to the gait: the physics of the
//! perturbation (impulse = Δ(momentum)), where it is recorded, and the recovery verdicts.

use std::sync::atomic::AtomicBool;

use glam::DVec3;
use quadgait::analysis::recovery::{Outcome, Recovery};
use quadgait::analysis::{Cycle, Gait};
use quadgait::controller::GaitParams;
use quadgait::run::experiment::run_condition_scheduled;
use quadgait::run::script::{RunEvent, Script};
use quadgait::sim::{Push, Simulation};

use crate::common::{assert_clean_failure, quadgait, robot_with, stdout};

/// The robot's linear momentum over its mass: the velocity of its centre of mass.
fn com_velocity_m_s(sim: &Simulation) -> DVec3 {
    let h = sim.handles();
    let bodies = std::iter::once(h.body).chain(h.thighs).chain(h.shanks);
    let momentum: DVec3 = bodies
        .map(|b| {
            let rb = &sim.world().bodies[b];
            rb.linvel().as_dvec3() * f64::from(rb.mass())
        })
        .sum();
    momentum / sim.robot_mass_kg()
}

#[test]
fn a_scripted_push_changes_the_robots_velocity_by_impulse_over_mass() {
    // The robot's velocity is its centre of mass's: momentum over the total mass.
    // No gravity and the servos holding the start pose; a first push lifts the robot 10 cm
    // clear of the floor, so nothing but the second push changes its momentum.
    let robot = robot_with(&["physics.gravity_m_s2=0"]);
    let mut sim = Simulation::new(&robot, GaitParams::PAPER_WALK).expect("sim");
    let lift = Push::parse("0.05:0,0,3").expect("push");
    let push = Push::parse("0.5:2,1,0.5").expect("push");
    let script = Script {
        events: vec![RunEvent::Push(lift), RunEvent::Push(push)],
        warm_start_s: 0.0,
    };
    let mut cursor = script.cursor(sim.dt_s());
    let (mut before, mut body_before) = (DVec3::ZERO, DVec3::ZERO);
    while sim.time_s() < 0.8 - 1e-9 {
        if sim.step_index() == 50 {
            before = com_velocity_m_s(&sim);
            body_before = sim.world().bodies[sim.handles().body].linvel().as_dvec3();
        }
        cursor.apply_due(&mut sim);
        sim.step_physics_only();
    }
    let dv = com_velocity_m_s(&sim) - before;
    let want = push.impulse_ns() / sim.robot_mass_kg();
    let error = (dv - want).length() / want.length();
    assert!(
        error < 0.02,
        "Δv {dv} vs impulse/mass {want}: {:.2} %",
        error * 1e2
    );
    // The body structure alone rocks against the servo-held legs (a push on its own centre of
    // mass, not the robot's), so it is its direction, not its speed, that follows the push.
    let body_dv = sim.world().bodies[sim.handles().body].linvel().as_dvec3() - body_before;
    assert!(
        body_dv.normalize().dot(want.normalize()) > 0.97,
        "{body_dv} vs {want}"
    );
}

#[test]
fn a_warm_start_is_the_same_run_not_recorded_until_its_end() {
    let robot = robot_with(&[]);
    let stop = AtomicBool::new(false);
    let collect = |script: &Script, duration_s: f64| {
        let mut out = Vec::new();
        let r = run_condition_scheduled(
            &robot,
            GaitParams::PAPER_WALK,
            script,
            duration_s,
            &stop,
            |s| {
                out.push(*s);
                Ok(())
            },
        )
        .expect("runs");
        (out, r)
    };
    let push = RunEvent::Push(Push::parse("2.5:0,3,0").expect("push"));
    let whole = Script {
        events: vec![push],
        warm_start_s: 0.0,
    };
    let warm = Script {
        events: vec![push],
        warm_start_s: 3.0,
    };
    let (all, _) = collect(&whole, 5.0);
    let (tail, r) = collect(&warm, 2.0);
    assert_eq!(tail.len(), 200);
    assert_eq!(tail[0].t_s, 3.0);
    // Bit for bit: every recorded step is the step the uninterrupted run took.
    assert_eq!(&all[300..], &tail[..]);
    assert_eq!((r.steps, r.warm_start_steps), (500, 300));
    assert_eq!(
        r.pushes().count(),
        1,
        "the push before the warm start's end still applied"
    );
}

#[test]
fn run_records_pushes_in_the_csv_and_sidecar_and_reports_the_gait_after_each() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("pushed.csv");
    let o = quadgait(&[
        "run",
        "--theta-deg",
        "1.0",
        "--warm-start-s",
        "40",
        "--duration-s",
        "30",
        "--push",
        "50:0,-6,0",
        "--out",
        csv.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = stdout(&o);
    assert!(text.contains("warm start: the first 40.0 s"), "{text}");
    assert!(text.contains("after the push at 50.00 s:"), "{text}");
    let mut pushed = Vec::new();
    let columns = quadgait::output::run_csv::for_each_run_sample(&csv, |s, _| {
        if s.external_force_n != DVec3::ZERO {
            pushed.push((s.t_s, s.external_force_n));
        }
    })
    .expect("reads");
    assert!(columns.force);
    assert_eq!(pushed.len(), 10, "{pushed:?}");
    assert!((pushed[0].0 - 50.0).abs() < 1e-9);
    assert!(
        pushed
            .iter()
            .all(|(_, f)| (*f - DVec3::new(0.0, -6.0, 0.0)).length() < 1e-4)
    );
    let meta = std::fs::read_to_string(dir.path().join("pushed.csv.meta.toml")).expect("sidecar");
    assert!(meta.contains("pushes = [\"50:0,-6,0:0.1\"]"), "{meta}");
    assert!(meta.contains("warm_start_s = 40.0"), "{meta}");
}

/// The `[[recovery]]` tables of a run sidecar (none when the key is absent).
fn recoveries(sidecar: &std::path::Path) -> Vec<toml::Table> {
    let text = std::fs::read_to_string(sidecar).expect("sidecar");
    let doc: toml::Table = toml::from_str(&text).expect("the sidecar is TOML");
    match doc.get("recovery") {
        None => Vec::new(),
        Some(toml::Value::Array(a)) => a
            .iter()
            .map(|v| v.as_table().expect("a [[recovery]] table").clone())
            .collect(),
        Some(other) => panic!("recovery is not an array of tables: {other}"),
    }
}

#[test]
fn a_run_sidecar_holds_one_recovery_table_per_push_and_none_without() {
    let dir = tempfile::tempdir().expect("tempdir");
    let run = |name: &str, pushes: &[&str]| {
        let csv = dir.path().join(name);
        let mut args = vec![
            "run",
            "--duration-s",
            "4",
            "--out",
            csv.to_str().expect("utf-8"),
        ];
        for p in pushes {
            args.extend(["--push", p]);
        }
        let o = quadgait(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        quadgait::run::provenance::Provenance::sidecar_of(&csv)
    };
    // 1.005 s is applied at the step of 1.01 s, and the table says so.
    let pushed = run("pushed.csv", &["1.005:3,0,0", "2.5:0,-2,0:0.2"]);
    let found = recoveries(&pushed);
    assert_eq!(found.len(), 2, "{found:?}");
    let num = |t: &toml::Table, k: &str| t[k].as_float().unwrap_or_else(|| panic!("{k}: {t}"));
    assert!(
        (num(&found[0], "push_at_s") - 1.01).abs() < 1e-9,
        "{found:?}"
    );
    assert!(
        (num(&found[1], "push_at_s") - 2.5).abs() < 1e-9,
        "{found:?}"
    );
    assert!(
        (num(&found[1], "push_duration_s") - 0.2).abs() < 1e-9,
        "{found:?}"
    );
    let impulse: Vec<f64> = found[0]["push_impulse_ns"]
        .as_array()
        .expect("x, y, z")
        .iter()
        .map(|v| v.as_float().expect("N s"))
        .collect();
    assert!(
        (impulse[0] - 0.3).abs() < 1e-9 && impulse[1] == 0.0,
        "{impulse:?}"
    );
    for t in &found {
        let outcome = t["outcome"].as_str().expect("outcome");
        assert!(
            ["held", "recovered", "changed", "lost", "fell"].contains(&outcome),
            "{t}"
        );
        assert!(t["cycles_after"].as_integer().is_some(), "{t}");
    }
    let settings = quadgait::run::provenance::Provenance::read_for(&dir.path().join("pushed.csv"))
        .expect("reads")
        .expect("a sidecar");
    assert_eq!(
        settings.settings["pushes"].as_array().map(Vec::len),
        Some(2),
        "[settings] is read as before"
    );
    let calm = run("calm.csv", &[]);
    assert!(recoveries(&calm).is_empty(), "no push, no [[recovery]]");
}

#[test]
fn bad_pushes_are_usage_errors_naming_the_problem() {
    for (bad, says) in [
        ("5:1,2", "three forces"),
        ("5:1,x,0", "not a finite force"),
        ("-1:1,0,0", "before the start"),
        ("5:1,0,0:0", "must last more than 0"),
        ("5:2000,0,0", "more than 1000 N"),
        ("nonsense", "expected AT_S:FX,FY,FZ"),
    ] {
        let o = quadgait(&["run", "--duration-s", "1", "--push", bad]);
        assert_clean_failure(&o, 2, says);
    }
    let o = quadgait(&["run", "--duration-s", "1", "--push", "3:1,0,0"]);
    assert_clean_failure(&o, 2, "not before the end of the run");
}

fn cycles(gaits: &[Option<Gait>]) -> Vec<Cycle> {
    gaits
        .iter()
        .enumerate()
        .map(|(i, &gait)| Cycle {
            start_s: i as f64,
            end_s: i as f64 + 1.0,
            mean_dphi: [0.0; 3],
            gait,
        })
        .collect()
}

#[test]
fn recovery_reads_held_recovered_changed_lost_and_fell_from_the_cycles() {
    let t = Some(Gait::Trot);
    let p = Some(Gait::Pace);
    let n = None;
    let verdict = |g: &[Option<Gait>], fell: Option<f64>| Recovery::of(&cycles(g), 6.5, fell);
    let held = verdict(&[t, t, t, t, t, t, t, t, t], None);
    assert_eq!(held.outcome, Outcome::Held);
    assert_eq!(held.before, t);
    let back = verdict(&[t, t, t, t, t, t, t, n, n, t, t, t, t, t, t], None);
    assert_eq!(back.outcome, Outcome::Recovered { cycles: 3 });
    assert_eq!(
        (back.broke_at_s, back.maintained_again_at_s),
        (Some(7.0), Some(9.0))
    );
    let other = verdict(&[t, t, t, t, t, t, t, n, p, p, p, p, p, p], None);
    assert_eq!(
        other.outcome,
        Outcome::Changed {
            to: Gait::Pace,
            cycles: 2
        }
    );
    let lost = verdict(&[t, t, t, t, t, t, t, n, t, t, n, t], None);
    assert_eq!(lost.outcome, Outcome::Lost);
    let fell = verdict(&[t, t, t, t, t, t, t, n], Some(7.2));
    assert_eq!(fell.outcome, Outcome::Fell { at_s: 7.2 });
    // Fewer than six cycles before the push: no gait was maintained to break.
    let early = verdict(&[n, n, t, t, t, t, t, t, t, t, t, t], None);
    assert_eq!(early.before, None);
    assert!(
        early.describe().contains("no gait was maintained"),
        "{}",
        early.describe()
    );
}

#[test]
fn a_push_off_the_step_grid_is_reported_as_applied() {
    // 10 ms steps: 1.005 s starts at 1.01 s; 0.015 s lasts 2 steps (0.02 s); 1e-300 s lasts one.
    for (push, said) in [
        (
            "1.005:3,0,0",
            "push at 1.01 s: (3.00, 0.00, 0.00) N for 0.10 s = 0.300 N s",
        ),
        (
            "1:3,0,0:0.015",
            "push at 1.00 s: (3.00, 0.00, 0.00) N for 0.02 s = 0.060 N s",
        ),
        (
            "1:3,0,0:1e-300",
            "push at 1.00 s: (3.00, 0.00, 0.00) N for 0.01 s = 0.030 N s",
        ),
    ] {
        let o = crate::common::quadgait(&["run", "--duration-s", "2", "--push", push]);
        let text = crate::common::stdout(&o);
        assert!(text.contains(said), "{push}: {text}");
    }
}
