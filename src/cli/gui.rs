//! The commands that draw: the app (`quadgait` with no subcommand) and `capture`, both run by
//! the same script flags as `run` (`--warm-start-s`, `--change`, `--push`).

use std::process::ExitCode;

use anyhow::Result;

use super::{AppArgs, CaptureArgs, refuse_overwriting_inputs, say, usage_error};
use quadgait_gui::app::capture::{CaptureSpec, capture_times};
use quadgait_run::run::provenance::Provenance;

/// Most frames one `capture` writes (20 minutes at 30 frames per second).
const MAX_CAPTURE_FRAMES: usize = 36_000;

/// The app, opening at the condition `run` and `capture` use (the paper's walk condition 0.99°,
/// where the default robot forms a trot, docs/reproduction.md), after the warm start.
pub(super) fn app(args: AppArgs) -> Result<ExitCode> {
    // Read once: the app's robot and its provenance are this one reading.
    let resolved = args.params.load_resolved_robot()?;
    let robot = resolved.robot.clone();
    for out in args.record.iter().chain(&args.screenshot) {
        refuse_overwriting_inputs(out, &args.params.robot_path(), &robot.config)?;
    }
    let params = args.params.params();
    params.validate()?;
    if let Some(why) = args.script.problem(&robot, params, f64::INFINITY) {
        return usage_error(&why);
    }
    let mut provenance = Provenance::new("app run");
    provenance.set_resolved_robot(&resolved);
    let end = quadgait_gui::app::run(
        robot,
        quadgait_gui::app::AppOptions {
            params,
            start: quadgait_gui::app::worker::WorkerStart {
                paused: args.paused,
                speed: args.speed,
                script: args.script.script(),
                provenance,
            },
            size: args.size,
            fullscreen: args.fullscreen,
            ui_scale: args.ui_scale,
            exit_after_frames: args.exit_after_frames,
            screenshot: args.screenshot,
            record: args.record,
            report_frame_times: args.report_frame_times,
            scrub_to_s: args.scrub_to_s,
            plot_span_s: (args.plot_span_s > 0.0).then_some(args.plot_span_s),
            overlays: quadgait_gui::app::ui::inspect::Overlays {
                contacts: args.show.contains(&super::gui_args::Overlay::Contacts),
                centre_of_mass: args.show.contains(&super::gui_args::Overlay::Com),
                joints: args.show.contains(&super::gui_args::Overlay::Joints),
            },
        },
    )?;
    for line in &end.report {
        sayln!("{line}");
    }
    match end.error {
        Some(e) => Err(e),
        None => Ok(ExitCode::SUCCESS),
    }
}

/// Frames drawn offscreen: a PNG, a numbered PNG sequence, or a GIF/MP4 clip. `--at-s` and
/// `--until-s` count from the end of the warm start.
pub(super) fn capture(args: CaptureArgs) -> Result<ExitCode> {
    let robot = args.params.load_robot()?;
    refuse_overwriting_inputs(&args.out, &args.params.robot_path(), &robot.config)?;
    let params = args.params.params();
    params.validate()?;
    if let Some(why) = capture_problem(&args) {
        return usage_error(&why);
    }
    let script = args.script.script();
    let warm_s = script.warm_start_s;
    let end_s = warm_s + args.until_s.unwrap_or(args.at_s);
    if let Some(why) = args.script.problem(&robot, params, end_s + 1e-9) {
        return usage_error(&why);
    }
    let times: Vec<f64> = capture_times(args.at_s, args.every_s.zip(args.until_s))
        .into_iter()
        .map(|t| warm_s + t)
        .collect();
    refuse_sequence_frames(&args, &robot, times.len())?;
    // A clip plays in real time unless --fps says otherwise (e.g. a time-lapse).
    let fps = args.fps.unwrap_or_else(|| {
        let real_time = args.every_s.map_or(10.0, |dt| (1.0 / dt).clamp(1.0, 50.0));
        if is_gif(&args.out) {
            gif_fps_nearest(real_time)
        } else {
            real_time
        }
    });
    let spec = CaptureSpec {
        times_s: times,
        size: args.size,
        preset: args.camera,
        with_ui: !args.no_ui,
        out: args.out.clone(),
        fps,
        plot_span_s: (args.plot_span_s > 0.0).then_some(args.plot_span_s),
    };
    let written = quadgait_gui::app::capture::capture(&robot, params, &script, &spec)?;
    report_capture(&written, &spec, fps);
    Ok(ExitCode::SUCCESS)
}

/// A PNG sequence's frames (`OUT_0000.png` …) through the output policy, each as `--out` is:
/// no frame may be the robot's config, a mesh, a link, a FIFO or a folder.
fn refuse_sequence_frames(
    args: &CaptureArgs,
    robot: &quadgait_core::model::Robot,
    frames: usize,
) -> Result<()> {
    let is_png = args
        .out
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !is_png || frames < 2 {
        return Ok(());
    }
    let mut outputs = super::robot_inputs(&args.params.robot_path(), &robot.config);
    for i in 0..frames {
        outputs.claim(&quadgait_gui::app::capture::sequence_path(&args.out, i))?;
    }
    Ok(())
}

/// Why `args` ask for a capture that cannot be written as asked (the format, an MP4's odd
/// size, `--fps` on PNG frames, the frame times), if they do.
fn capture_problem(args: &CaptureArgs) -> Option<String> {
    let extension = args.out.extension().and_then(|e| e.to_str()).unwrap_or("");
    if !["png", "gif", "mp4"].contains(&extension) {
        // The format is the extension's: a .jpg would get PNG bytes, a .webm PNG frames.
        return Some(format!(
            "--out {}: capture writes .png (a frame, or a numbered sequence), .gif or .mp4",
            args.out.display()
        ));
    }
    if extension == "mp4" && (args.size.0 % 2 == 1 || args.size.1 % 2 == 1) {
        // H.264 in yuv420p needs even sides; padding would write another size than asked.
        return Some(format!(
            "--size {}x{}: an MP4 needs even sides (H.264, yuv420p); give e.g. {}x{}",
            args.size.0,
            args.size.1,
            args.size.0 + args.size.0 % 2,
            args.size.1 + args.size.1 % 2
        ));
    }
    if let Some(fps) = args.fps
        && extension == "png"
    {
        return Some(format!(
            "--fps {fps} sets a clip's rate, and --out {} writes PNG frames: give a .gif or .mp4, \
             or drop --fps",
            args.out.display()
        ));
    }
    if let Some(fps) = args.fps
        && is_gif(&args.out)
        && (gif_fps_nearest(fps) - fps).abs() > 1e-3 * fps
    {
        return Some(format!(
            "--fps {fps}: a GIF plays 100/n frames per second (its delays are whole hundredths \
             of a second; browsers slow delays under 2/100 s), so 50, 33.33, 25, 20, … 1; the \
             nearest is {:.2}, or write an .mp4",
            gif_fps_nearest(fps)
        ));
    }
    if let Some(until) = args.until_s
        && until < args.at_s
    {
        return Some(format!("--until-s {until} is before --at-s {}", args.at_s));
    }
    if let (Some(every_s), Some(until_s)) = (args.every_s, args.until_s) {
        let frames = (until_s - args.at_s) / every_s;
        if frames.is_nan() || frames > MAX_CAPTURE_FRAMES as f64 {
            return Some(format!(
                "--every-s {every_s} to --until-s {until_s} asks for {frames:.0} frames, at most \
                 {MAX_CAPTURE_FRAMES}"
            ));
        }
    }
    None
}

fn is_gif(out: &std::path::Path) -> bool {
    out.extension().is_some_and(|e| e == "gif")
}

/// The GIF rate nearest to `fps`: 100/n for a delay of n hundredths, n in 2..=100.
fn gif_fps_nearest(fps: f64) -> f64 {
    100.0 / (100.0 / fps).round().clamp(2.0, 100.0)
}

/// One line saying what a capture wrote.
fn report_capture(written: &[std::path::PathBuf], spec: &CaptureSpec, fps: f64) {
    let frames = spec.times_s.len();
    let (w, h) = spec.size;
    match written {
        [one] if frames > 1 => super::say(&format!(
            "wrote {} ({frames} frames of {w}x{h} at {fps} fps, t = {:.2} … {:.2} s)\n",
            one.display(),
            spec.times_s[0],
            spec.times_s[frames - 1]
        )),
        [one] => super::say(&format!(
            "wrote {} ({w}x{h}, t = {} s)\n",
            one.display(),
            spec.times_s[0]
        )),
        many => super::say(&format!(
            "wrote {} frames {} … {}\n",
            many.len(),
            many[0].display(),
            many[many.len() - 1].display()
        )),
    }
}
