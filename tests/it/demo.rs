//! The live demo: the app's pull and push reach the simulation and its export, the warm start
//! opens the worker where a run would be, the gait band shows each cycle's classification, and
//! clips decode to the frames asked for.

use std::path::Path;
use std::sync::atomic::AtomicBool;

use glam::DVec3;
use quadgait::analysis::{DEFAULT_TOLERANCE_RAD, GaitAnalyzer};
use quadgait::app::ui::Action;
use quadgait::app::worker::{Command, Ray, SimCommand, Speed, Worker, WorkerStart};
use quadgait::charts::{gait_band_pixel, run_chart};
use quadgait::controller::GaitParams;
use quadgait::model::Robot;
use quadgait::output::RunCsvWriter;
use quadgait::output::run_csv::{for_each_run_sample, read_run_csv};
use quadgait::render::offscreen::Image;
use quadgait::run::experiment::run_condition;
use quadgait::run::script::Script;
use quadgait::sim::{Push, Simulation};
use quadgait::style::{gait_band, gait_rgb};

use crate::app::{harness, wait_for, worker};
use crate::common::{assert_clean_failure, quadgait};
use egui_kittest::kittest::Queryable;

#[test]
fn the_drag_spring_pulls_only_while_grabbed_and_the_export_records_it() {
    let (w, rx) = worker(true, Speed::RealTime(1.0));
    for _ in 0..20 {
        w.send(Command::Sim(SimCommand::Step));
    }
    let t = wait_for(&w, &rx, |t| t.snapshot.step_index == 20);
    let body = t.snapshot.body_position_m.as_dvec3();
    let down = |lift_m: f64| Ray {
        origin_m: body + DVec3::new(0.0, 0.0, 0.5 + lift_m),
        direction: DVec3::NEG_Z,
    };
    w.send(Command::Sim(SimCommand::Grab(down(0.0))));
    w.send(Command::Sim(SimCommand::DragTo(down(0.03))));
    for _ in 0..30 {
        w.send(Command::Sim(SimCommand::Step));
    }
    let pulled = wait_for(&w, &rx, |t| t.snapshot.step_index == 50);
    assert_eq!(pulled.snapshot.applied_forces.len(), 1, "the pull is drawn");
    assert!(pulled.snapshot.applied_forces[0].force_n.z > 0.5);
    w.send(Command::Sim(SimCommand::Release));
    for _ in 0..30 {
        w.send(Command::Sim(SimCommand::Step));
    }
    let released = wait_for(&w, &rx, |t| t.snapshot.step_index == 80);
    assert!(released.snapshot.applied_forces.is_empty());
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("pulled.csv");
    w.send(Command::ExportCsv(csv.clone()));
    wait_for(&w, &rx, |t| {
        t.notices.iter().any(|n| n.starts_with("wrote"))
    });
    let mut rows = Vec::new();
    for_each_run_sample(&csv, |s, _| rows.push((s.t_s, s.external_force_n))).expect("reads");
    assert_eq!(rows.len(), 80);
    for (i, (t_s, f)) in rows.iter().enumerate() {
        let grabbed = (20..50).contains(&i);
        assert_eq!(*f != DVec3::ZERO, grabbed, "row {i} at {t_s} s: {f}");
    }
    assert!(
        dir.path().join("pulled.csv.meta.toml").exists(),
        "the export has its sidecar"
    );
}

#[test]
fn the_push_button_pushes_along_the_robot_and_the_export_lists_the_push() {
    let mut h = harness();
    h.run();
    h.get_by_label("left").click();
    h.run();
    let push = h.state().ui.push_impulse_ns.max(0.0);
    let sent: Vec<Push> = h
        .state()
        .actions
        .iter()
        .filter_map(|a| match a {
            Action::Sim(SimCommand::Push(p)) => Some(*p),
            _ => None,
        })
        .collect();
    assert_eq!(sent.len(), 1, "{:?}", h.state().actions);
    let impulse = sent[0].impulse_ns();
    assert!((impulse.length() - push).abs() < 1e-9);
    assert!(
        impulse.y > 0.99 * push,
        "left is +y at the start: {impulse}"
    );
    // The worker applies it at its own time and records it for the export.
    let (w, rx) = worker(true, Speed::RealTime(1.0));
    for _ in 0..5 {
        w.send(Command::Sim(SimCommand::Step));
    }
    w.send(Command::Sim(SimCommand::Push(sent[0])));
    w.send(Command::Sim(SimCommand::Step));
    let t = wait_for(&w, &rx, |t| t.snapshot.step_index == 6);
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("pushed.csv");
    w.send(Command::ExportCsv(csv.clone()));
    wait_for(&w, &rx, |t| {
        t.notices.iter().any(|n| n.starts_with("wrote"))
    });
    let meta = std::fs::read_to_string(dir.path().join("pushed.csv.meta.toml")).expect("sidecar");
    assert!(meta.contains("pushes = [\"0.05:"), "{meta}");
    drop(t);
}

#[test]
fn f11_toggles_fullscreen_and_fast_forward_returns_to_the_speed_asked_for() {
    let mut h = harness();
    h.run();
    h.key_press(egui::Key::F11);
    h.run();
    assert!(h.state().actions.contains(&Action::ToggleFullscreen));
    let (w, rx) = worker(false, Speed::RealTime(1.0));
    w.send(Command::Sim(SimCommand::FastForward));
    let racing = wait_for(&w, &rx, |t| t.fast_forward);
    assert_eq!(racing.speed, Speed::Max);
    let done = wait_for(&w, &rx, |t| !t.fast_forward);
    assert_eq!(done.speed, Speed::RealTime(1.0));
    assert!(
        done.gait.gait.is_some() && done.gait.cycles >= 6,
        "{:?}",
        done.gait
    );
}

#[test]
fn a_warm_started_worker_opens_in_the_state_a_run_reaches_there() {
    let robot = Robot::load_default().expect("robot");
    let (tx, rx) = std::sync::mpsc::channel();
    let start = WorkerStart {
        paused: true,
        script: Script {
            events: Vec::new(),
            warm_start_s: 2.0,
        },
        ..WorkerStart::default()
    };
    let w = Worker::spawn(robot.clone(), GaitParams::PAPER_WALK, start, move || {
        let _ = tx.send(());
    })
    .expect("spawns");
    let first = wait_for(&w, &rx, |_| true);
    let mut sim = Simulation::new(&robot, GaitParams::PAPER_WALK).expect("sim");
    for _ in 0..200 {
        sim.step().expect("steps");
    }
    assert_eq!(first.snapshot, sim.snapshot(), "bit-identical state at 2 s");
    assert_eq!(
        first.samples.len(),
        200,
        "the plots get the warm start's samples"
    );
}

#[test]
fn the_gait_band_shows_each_cycles_classification() {
    let robot = Robot::load_default().expect("robot");
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("run.csv");
    let mut writer = RunCsvWriter::create(&csv, DEFAULT_TOLERANCE_RAD).expect("csv");
    let mut analyzer = GaitAnalyzer::new(DEFAULT_TOLERANCE_RAD, 0.05);
    let stop = AtomicBool::new(false);
    run_condition(&robot, GaitParams::PAPER_WALK, 150.0, &stop, |s| {
        analyzer.push(s);
        writer.write(s)
    })
    .expect("runs");
    writer.flush().expect("flush");
    let cycles = analyzer.cycles();
    assert!(
        cycles.iter().any(|c| c.gait.is_some()),
        "some cycle has a gait"
    );
    assert!(
        cycles.iter().any(|c| c.gait.is_none()),
        "some cycle has none"
    );
    // The app's band: each cycle lies in a segment of its own gait.
    let band = gait_band(cycles);
    for c in cycles {
        let mid = 0.5 * (c.start_s + c.end_s);
        let seg = band
            .iter()
            .find(|s| s.start_s <= mid && mid <= s.end_s)
            .expect("covered");
        assert_eq!(seg.gait, c.gait, "cycle at {mid} s");
    }
    // The PNG's band, read back from the CSV: the pixel at each cycle's middle has its colour.
    let trace = read_run_csv(&csv, 0.05).expect("reads");
    // The CSV rounds the phases to 1e-6 rad: the same cycles and gaits, to the step.
    assert_eq!(trace.cycles.len(), cycles.len());
    for (read, ran) in trace.cycles.iter().zip(cycles) {
        assert_eq!(read.gait, ran.gait);
        assert!((read.start_s - ran.start_s).abs() < 1e-6 && (read.end_s - ran.end_s).abs() < 1e-6);
    }
    let png = dir.path().join("run.png");
    run_chart(&png, &trace, "band").expect("chart");
    let image = Image::load_png(&png).expect("png");
    for c in cycles {
        let (x, y) = gait_band_pixel(&trace, 0.5 * (c.start_s + c.end_s));
        let i = ((y as u32 * image.width + x as u32) * 4) as usize;
        assert_eq!(
            image.rgba[i..i + 3],
            gait_rgb(c.gait),
            "cycle {:.1}-{:.1} s",
            c.start_s,
            c.end_s
        );
    }
}

fn capture_clip(out: &Path, path_env: Option<&str>) -> std::process::Output {
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_quadgait"));
    cmd.args([
        "capture",
        "--no-ui",
        "--at-s",
        "0.1",
        "--every-s",
        "0.1",
        "--until-s",
        "0.5",
        "--size",
        "96x64",
        "--out",
    ])
    .arg(out);
    if let Some(p) = path_env {
        cmd.env("PATH", p);
    }
    cmd.output().expect("runs")
}

#[test]
fn a_gif_capture_decodes_to_the_frames_asked_for() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("clip.gif");
    let o = capture_clip(&out, None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (canvas, frames) = crate::common::gif_frame_sizes(&out);
    assert_eq!(canvas, (96, 64));
    assert!(frames.iter().all(|&f| f == (96, 64)), "{frames:?}");
    let frames = frames.len();
    assert_eq!(frames, 5, "0.1 s to 0.5 s every 0.1 s");
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .expect("dir")
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn an_mp4_capture_goes_through_ffmpeg_or_says_it_is_missing() {
    let dir = tempfile::tempdir().expect("tempdir");
    // Without ffmpeg on PATH: one clear line, and no file.
    let empty = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("missing.mp4");
    let o = capture_clip(&out, empty.path().to_str());
    assert_clean_failure(&o, 1, "needs ffmpeg on PATH");
    assert!(!out.exists());
    // With it (`.ci/run` installs it; README: the tests need ffmpeg): 5 frames of 96x64.
    let ffprobe = std::process::Command::new("ffprobe")
        .arg("-version")
        .output();
    assert!(
        ffprobe.is_ok_and(|o| o.status.success()),
        "the mp4 test needs ffmpeg and ffprobe on PATH (apt-get install ffmpeg)"
    );
    let out = dir.path().join("clip.mp4");
    let o = capture_clip(&out, None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let probe = std::process::Command::new("ffprobe")
        .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
        .args([
            "-show_entries",
            "stream=width,height,nb_read_frames",
            "-of",
            "csv=p=0",
        ])
        .arg(&out)
        .output()
        .expect("ffprobe runs");
    let text = String::from_utf8_lossy(&probe.stdout);
    assert_eq!(text.trim(), "96,64,5", "{text}");
}

#[test]
fn the_app_and_capture_refuse_a_script_that_cannot_act() {
    let o = quadgait(&[
        "capture", "--at-s", "1", "--push", "5:1,0,0", "--out", "x.png",
    ]);
    assert_clean_failure(&o, 2, "not before the end of the run");
}

#[test]
fn the_held_trot_button_restarts_with_the_trot_already_maintained() {
    let mut h = harness();
    h.run();
    h.get_by_label("trot, held (1.40°)").click();
    h.run();
    let restart = h
        .state()
        .actions
        .iter()
        .find_map(|a| match a {
            Action::Restart(r) => Some(r.clone()),
            _ => None,
        })
        .expect("a restart");
    let params = restart.params.expect("the demo's parameters");
    assert_eq!(params.theta_deg, 1.4);
    let (w, rx) = worker(true, Speed::RealTime(1.0));
    let before = wait_for(&w, &rx, |_| true);
    w.send(Command::LoadRobot {
        robot: Box::new(Robot::load(&restart.robot).expect("robot")),
        provenance: Box::new(quadgait::run::provenance::Provenance::new("app run")),
        params,
        script: Script {
            events: Vec::new(),
            warm_start_s: restart.warm_start_s,
        },
    });
    let first = wait_for(&w, &rx, |t| t.run_id > before.run_id);
    assert!((first.snapshot.t_s - restart.warm_start_s).abs() < 1e-9);
    assert_eq!(first.params, params);
    assert_eq!(first.gait.gait, Some(quadgait::analysis::Gait::Trot));
    assert!(first.gait.cycles >= 6, "{:?}", first.gait);
}

#[test]
fn the_record_button_s_recorder_writes_every_frame_it_is_handed() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("window.gif");
    let mut r = quadgait::app::record::Recorder::start(&out, (40, 30)).expect("starts");
    assert!(r.due(), "the first frame is due at once");
    for k in 0..6u8 {
        r.push(vec![k * 40; 40 * 30 * 4]);
    }
    let msg = r.finish();
    assert!(
        msg.starts_with("wrote") && msg.contains("6 frames"),
        "{msg}"
    );
    let frames = crate::common::gif_frame_sizes(&out).1.len();
    assert_eq!(frames, 6);
}
