//! The app's pieces: the worker thread (commands in, telemetry out, faults reported), the panels'
//! logic through egui_kittest; the real window is in `app_window`.

use std::sync::atomic::Ordering;
use std::sync::mpsc::{Receiver, channel};
use std::time::Duration;

use quadgait::app::ui::{Action, Restart, UiState};
use quadgait::app::worker::{Command, SimCommand, Speed, Status, Telemetry, Worker, WorkerStart};
use quadgait::controller::Controller;
use quadgait::controller::GaitParams;
use quadgait::controller::tegotae::TegotaeParams;
use quadgait::model::{Robot, RobotConfig};
use quadgait::sim::Simulation;

/// A worker whose waker signals a channel: tests wait on that, never on a sleep.
pub(crate) fn worker(paused: bool, speed: Speed) -> (Worker, Receiver<()>) {
    let (tx, rx) = channel();
    let robot = Robot::load_default().expect("robot");
    let start = WorkerStart {
        paused,
        speed,
        ..WorkerStart::default()
    };
    let w = Worker::spawn(robot, GaitParams::PAPER_WALK, start, move || {
        let _ = tx.send(());
    })
    .expect("spawns");
    (w, rx)
}

/// Waits (on the waker) for telemetry satisfying `done`; gives up after 60 s of silence.
pub(crate) fn wait_for(
    w: &Worker,
    rx: &Receiver<()>,
    mut done: impl FnMut(&Telemetry) -> bool,
) -> Telemetry {
    loop {
        if let Some(t) = w.take()
            && done(&t)
        {
            return t;
        }
        rx.recv_timeout(Duration::from_secs(60))
            .expect("the worker keeps publishing");
    }
}

#[test]
fn a_parameter_change_reaches_the_running_simulation() {
    let (w, rx) = worker(false, Speed::Max);
    let trot = GaitParams {
        theta_deg: 1.37,
        t1_ms: 25.0,
        sigma_ms_per_n: 11.5,
    };
    w.send(Command::Sim(SimCommand::SetParams(trot)));
    let t = wait_for(&w, &rx, |t| t.params == trot);
    assert_eq!(t.params, trot);
    // And the simulation runs on with them.
    let t0 = t.snapshot.t_s;
    let t = wait_for(&w, &rx, |t| t.snapshot.t_s > t0 + 0.5);
    assert_eq!(t.params, trot);
    // An invalid one is refused, the old ones stay.
    w.send(Command::Sim(SimCommand::SetParams(GaitParams {
        theta_deg: -1.0,
        ..trot
    })));
    w.send(Command::Sim(SimCommand::SetSpeed(Speed::Max)));
    let t = wait_for(&w, &rx, |_| true);
    assert_eq!(t.params, trot);
}

#[test]
fn pause_stops_sim_time_and_step_advances_one_step() {
    let (w, rx) = worker(false, Speed::Max);
    wait_for(&w, &rx, |t| t.snapshot.t_s > 0.3);
    w.send(Command::Sim(SimCommand::Pause));
    let paused = wait_for(&w, &rx, |t| t.status == Status::Paused);
    let t_paused = paused.snapshot.t_s;
    // Any command answers with fresh telemetry; time has not moved.
    w.send(Command::Sim(SimCommand::SetSpeed(Speed::Max)));
    let again = wait_for(&w, &rx, |_| true);
    assert_eq!(again.status, Status::Paused);
    assert_eq!(again.snapshot.t_s, t_paused);
    w.send(Command::Sim(SimCommand::Step));
    let stepped = wait_for(&w, &rx, |_| true);
    assert_eq!(stepped.snapshot.step_index, paused.snapshot.step_index + 1);
    w.send(Command::Sim(SimCommand::Resume));
    let resumed = wait_for(&w, &rx, |t| t.snapshot.t_s > stepped.snapshot.t_s);
    assert_eq!(resumed.status, Status::Running);
}

#[test]
fn reset_restores_the_start_state() {
    let (w, rx) = worker(false, Speed::Max);
    wait_for(&w, &rx, |t| t.snapshot.t_s > 1.0);
    w.send(Command::Sim(SimCommand::Pause));
    w.send(Command::Sim(SimCommand::Reset));
    let t = wait_for(&w, &rx, |t| t.run_id == 1);
    let robot = Robot::load_default().expect("robot");
    let fresh = Simulation::new(&robot, GaitParams::PAPER_WALK).expect("sim");
    assert_eq!(
        t.snapshot,
        fresh.snapshot(),
        "reset gives the start state exactly"
    );
    assert!(t.samples.is_empty(), "the new run has no samples yet");
}

#[test]
fn dropping_the_worker_joins_its_thread() {
    let (w, rx) = worker(false, Speed::RealTime(1.0));
    wait_for(&w, &rx, |_| true);
    let alive = w.alive_flag();
    assert!(alive.load(Ordering::SeqCst));
    drop(w);
    assert!(
        !alive.load(Ordering::SeqCst),
        "the thread ended before drop returned"
    );
}

#[test]
fn a_nan_simulation_is_reported_and_reset_recovers() {
    let (w, rx) = worker(false, Speed::Max);
    wait_for(&w, &rx, |t| t.snapshot.t_s > 0.2);
    w.send(Command::Probe(Box::new(|sim: &mut Simulation| {
        let body = sim.handles().body;
        sim.world_mut().bodies[body].set_translation(glam::Vec3::NAN, false);
    })));
    let t = wait_for(&w, &rx, |t| matches!(t.status, Status::Faulted(_)));
    let Status::Faulted(why) = &t.status else {
        unreachable!()
    };
    assert!(
        why.contains("NaN") || why.contains("diverged") || why.contains("panicked"),
        "{why}"
    );
    assert!(w.is_alive(), "a failed simulation does not end the worker");
    w.send(Command::Sim(SimCommand::Reset));
    let t = wait_for(&w, &rx, |t| {
        t.run_id == 1 && t.status == Status::Running && t.snapshot.t_s > 0.1
    });
    assert!(t.snapshot.body_position_m.is_finite());
}

#[test]
fn a_panicking_simulation_is_reported_not_a_crash() {
    let (w, rx) = worker(true, Speed::RealTime(1.0));
    wait_for(&w, &rx, |_| true);
    w.send(Command::Probe(Box::new(|_: &mut Simulation| {
        panic!("injected failure")
    })));
    let t = wait_for(&w, &rx, |t| matches!(t.status, Status::Faulted(_)));
    assert_eq!(
        t.status,
        Status::Faulted("the simulation panicked: injected failure".into())
    );
    assert!(w.is_alive());
}

#[test]
fn export_writes_the_run_so_far_in_the_run_schema() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("run.csv");
    let (w, rx) = worker(false, Speed::Max);
    wait_for(&w, &rx, |t| t.snapshot.t_s > 0.5);
    w.send(Command::Sim(SimCommand::Pause));
    let t = wait_for(&w, &rx, |t| t.status == Status::Paused);
    w.send(Command::ExportCsv(path.clone()));
    let n = wait_for(&w, &rx, |t| !t.notices.is_empty());
    assert!(n.notices[0].starts_with("wrote"), "{:?}", n.notices);
    let text = std::fs::read_to_string(&path).expect("written");
    let rows = text.lines().count() - 1;
    assert_eq!(rows as u64, t.snapshot.step_index, "one row per step taken");
    assert!(
        text.starts_with("t_s,"),
        "the run CSV's header: {}",
        text.lines().next().unwrap_or_default()
    );
}

// --- The panels, driven through egui_kittest -------------------------------------------------

use egui_kittest::Harness;
use egui_kittest::kittest::{Queryable, by};

pub(crate) struct Panels {
    pub(crate) ui: UiState,
    pub(crate) actions: Vec<Action>,
}

pub(crate) fn harness() -> Harness<'static, Panels> {
    let state = Panels {
        ui: UiState::new(GaitParams::PAPER_WALK, 0.05),
        actions: Vec::new(),
    };
    Harness::builder()
        .with_size(egui::vec2(1280.0, 720.0))
        .with_context_setup(quadgait::app::ui::install_fonts)
        .build_ui_state(
            |ui, s: &mut Panels| {
                let a = s.ui.show(ui, false);
                s.actions.extend(a);
            },
            state,
        )
}

/// Moves the slider labelled `label` to `value` and returns the last action `pick` finds.
fn slide<T>(
    h: &mut Harness<'static, Panels>,
    label: &str,
    value: f64,
    pick: impl Fn(&Action) -> Option<T>,
) -> T {
    h.get(
        by().role(egui::accesskit::Role::Slider)
            .label_contains(label),
    )
    .set_value_accesskit(value);
    h.run();
    let sent: Vec<T> = h.state().actions.iter().filter_map(pick).collect();
    sent.into_iter()
        .last()
        .unwrap_or_else(|| panic!("the {label} slider sent nothing"))
}

#[test]
fn the_theta_slider_sends_new_params_that_the_worker_applies() {
    let mut h = harness();
    h.run();
    let last = slide(&mut h, "θ′", 1.23, |a| match a {
        Action::Sim(SimCommand::SetParams(p)) => Some(*p),
        _ => None,
    });
    assert!((last.theta_deg - 1.23).abs() < 1e-9, "{last:?}");
    assert_eq!((last.t1_ms, last.sigma_ms_per_n), (20.0, 8.0));
    // The worker applies what the UI sent.
    let (w, rx) = worker(true, Speed::RealTime(1.0));
    w.send(Command::Sim(SimCommand::SetParams(last)));
    let t = wait_for(&w, &rx, |t| t.params == last);
    assert_eq!(t.params.theta_deg, 1.23);
}

#[test]
fn the_trot_button_and_keyboard_shortcuts_become_actions() {
    let mut h = harness();
    h.run();
    h.get_by_label("trot 1.09°").click();
    h.run();
    assert!(
        h.state()
            .actions
            .contains(&Action::Sim(SimCommand::SetParams(GaitParams::PAPER_TROT)))
    );
    h.state_mut().actions.clear();
    h.key_press(egui::Key::Space);
    h.run();
    assert_eq!(h.state().actions, vec![Action::Sim(SimCommand::Pause)]);
    assert!(h.state().ui.paused);
    h.state_mut().actions.clear();
    h.key_press(egui::Key::ArrowRight);
    h.run();
    h.key_press(egui::Key::Backspace);
    h.run();
    assert_eq!(
        h.state().actions,
        vec![
            Action::Sim(SimCommand::Step),
            Action::Sim(SimCommand::Reset)
        ]
    );
}

#[test]
fn the_robot_buttons_load_the_one_iteration_variant_which_says_it_is_not_converged() {
    let mut h = harness();
    h.run();
    h.get_by_label("1-iteration robot").click();
    h.run();
    let path = RobotConfig::one_iteration_path();
    assert!(
        h.state().actions.contains(&Action::Restart(Restart {
            robot: path.clone(),
            params: None,
            warm_start_s: 0.0,
        })),
        "{:?}",
        h.state().actions
    );
    let variant = Robot::load(&path).expect("variant loads");
    let caveat = variant
        .config
        .numerics_caveat()
        .expect("one iteration is flagged");
    let default = Robot::load_default().expect("robot");
    assert_eq!(default.config.numerics_caveat(), None);
    // The panel shows the caveat of the robot the app loaded.
    h.state_mut().ui.numerics_caveat = Some(caveat.clone());
    h.run();
    let _shown = h.get_by_label(&caveat);
    // The worker restarts on the robot it is given: a new run from t = 0 on one iteration.
    let (w, rx) = worker(false, Speed::Max);
    let before = wait_for(&w, &rx, |t| t.snapshot.t_s > 0.5);
    w.send(Command::LoadRobot {
        robot: Box::new(variant),
        provenance: Box::new(quadgait::run::provenance::Provenance::new("app run")),
        params: GaitParams::PAPER_WALK,
        script: quadgait::run::script::Script::default(),
    });
    let after = wait_for(&w, &rx, |t| t.run_id > before.run_id);
    w.send(Command::Probe(Box::new(|sim: &mut Simulation| {
        assert_eq!(sim.world().integration_parameters.num_solver_iterations, 1);
    })));
    let probed = wait_for(&w, &rx, |t| t.run_id == after.run_id);
    assert_eq!(probed.status, Status::Running, "{:?}", probed.status);
}

#[test]
fn with_the_tegotae_rule_the_panel_shows_omega_and_sigma_and_the_worker_applies_them() {
    let robot = crate::common::robot_with(&["controller.kind=\"tegotae\""]);
    let mut h = harness();
    h.state_mut().ui.set_robot(&robot.config);
    h.run();
    // The paper rule's sliders are not shown for a rule that does not read them.
    assert!(
        h.query_by_label_contains("θ′").is_none(),
        "θ′ slider shown for Tegotae"
    );
    let last: TegotaeParams = slide(&mut h, "ω (rad/s)", 4.2, |a| match a {
        Action::Sim(SimCommand::SetTegotae(p)) => Some(*p),
        _ => None,
    });
    assert!((last.omega_rad_s - 4.2).abs() < 1e-9, "{last:?}");
    assert_eq!(
        last.sigma_rad_per_s_per_n,
        robot.config.tegotae.sigma_rad_per_s_per_n
    );
    // The worker running the Tegotae rule applies it, and keeps it across a reset.
    let (tx, rx) = channel();
    let w = Worker::spawn(
        robot,
        GaitParams::PAPER_WALK,
        WorkerStart {
            paused: true,
            ..WorkerStart::default()
        },
        move || {
            let _ = tx.send(());
        },
    )
    .expect("spawns");
    w.send(Command::Sim(SimCommand::SetTegotae(last)));
    w.send(Command::Sim(SimCommand::Reset));
    let (seen_tx, seen_rx) = channel();
    w.send(Command::Probe(Box::new(move |sim: &mut Simulation| {
        if let Controller::Tegotae(c) = sim.controller() {
            let _ = seen_tx.send(c.tegotae_params());
        }
    })));
    let _ = wait_for(&w, &rx, |_| true);
    let applied = seen_rx
        .recv_timeout(Duration::from_secs(60))
        .expect("the worker runs the Tegotae rule");
    assert_eq!(applied, last);
}

#[test]
fn a_failed_simulation_shows_in_the_status_bar() {
    let mut h = harness();
    h.run();
    assert!(h.query_by_label_contains("simulation failed").is_none());
    let robot = Robot::load_default().expect("robot");
    let snapshot = Simulation::new(&robot, GaitParams::PAPER_WALK)
        .expect("sim")
        .snapshot();
    h.state_mut().ui.absorb(Telemetry {
        run_id: 0,
        snapshot,
        samples: Vec::new(),
        params: GaitParams::PAPER_WALK,
        status: Status::Faulted("the body's pose is NaN".into()),
        speed: Speed::RealTime(1.0),
        real_time_factor: 0.0,
        steps_per_s: 0.0,
        gait: quadgait::analysis::CurrentGait {
            gait: None,
            cycles: 0,
        },
        notices: Vec::new(),
        cycles: Vec::new(),
        events: Vec::new(),
        fast_forward: false,
        keyframes: Vec::new(),
    });
    h.run();
    h.get_by_label_contains("simulation failed");
    assert!(
        h.query_by_label_contains("the body's pose is NaN")
            .is_some()
    );
}

#[test]
fn after_a_warm_start_the_simulation_runs_on_at_real_time() {
    let (tx, rx) = channel();
    let robot = Robot::load_default().expect("robot");
    let warm_s = 30.0;
    let start = WorkerStart {
        speed: Speed::RealTime(1.0),
        script: quadgait::run::script::Script {
            events: Vec::new(),
            warm_start_s: warm_s,
        },
        ..WorkerStart::default()
    };
    let w = Worker::spawn(robot, GaitParams::PAPER_WALK, start, move || {
        let _ = tx.send(());
    })
    .expect("spawns");
    let first = wait_for(&w, &rx, |t| t.snapshot.t_s >= warm_s - 0.01);
    let wall = std::time::Instant::now();
    // At real time, 0.3 s of simulated time takes 0.3 s of wall time; a schedule that counted
    // from before the warm start would hold the robot still for the warm start's 30 s.
    let later = wait_for(&w, &rx, |t| t.snapshot.t_s > first.snapshot.t_s + 0.3);
    assert!(
        wall.elapsed() < Duration::from_secs(10),
        "0.3 s of simulated time took {:?} of wall time after the warm start",
        wall.elapsed()
    );
    assert!(later.snapshot.t_s > warm_s);
}
