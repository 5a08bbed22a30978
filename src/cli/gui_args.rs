//! The arguments of the commands that draw: the app and `capture` (feature `gui`).

use quadgait_core::model::input::Malformed;
use std::path::PathBuf;

use clap::Args;

use super::args::{ParamArgs, parse_checked, parse_duration_s, parse_size};
use quadgait_gui::render::CameraPreset;

/// The app (`quadgait` with no subcommand).
#[derive(Debug, Args)]
pub struct AppArgs {
    /// Parameters (preset the sliders) and robot.
    #[command(flatten)]
    pub params: ParamArgs,
    /// Start paused (after the warm start).
    #[arg(long)]
    pub paused: bool,
    /// Warm start and scripted changes and pushes, as for `run`.
    #[command(flatten)]
    pub script: super::script_args::ScriptArgs,
    /// Open fullscreen (F11 toggles).
    #[arg(long)]
    pub fullscreen: bool,
    /// Scale of the panels' text and controls (1 = egui's default; 1.25-1.5 for a projector).
    #[arg(long, default_value_t = 1.0, value_parser = parse_ui_scale)]
    pub ui_scale: f32,
    /// Start speed: a real-time factor (0.25, 1, 4, …) or `max`.
    #[arg(long, default_value = "1", value_parser = parse_speed)]
    pub speed: quadgait_gui::app::worker::Speed,
    /// Window size, WIDTHxHEIGHT (logical pixels).
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Quit after this many frames (for tests and scripted demos).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub exit_after_frames: Option<u64>,
    /// Write the last frame (panels and 3D view, as the window shows them) to this PNG on exit;
    /// needs `--exit-after-frames`.
    #[arg(long, requires = "exit_after_frames")]
    pub screenshot: Option<PathBuf>,
    /// Record the window from its first frame to this clip (.gif, or .mp4 with ffmpeg on PATH),
    /// as the record button does; written when the app exits.
    #[arg(long, value_name = "CLIP", value_parser = parse_clip_path)]
    pub record: Option<PathBuf>,
    /// On exit, report where the frame time went: the frame interval and each part of a frame
    /// (simulation hand-off, UI build, tessellation, 3D scene, texture upload, paint + present,
    /// recording), median and 95th percentile; needs `--exit-after-frames`.
    #[arg(long, requires = "exit_after_frames")]
    pub report_frame_times: bool,
    /// Scrub back to this simulated time, seconds (as the "t, s" slider shows it), once the run
    /// has passed it by a second: the run pauses and shows the robot as it was, as dragging the
    /// slider back does; needs `--exit-after-frames` (a screenshot of the view).
    #[arg(long, requires = "exit_after_frames", value_parser = parse_time_s)]
    pub scrub_to_s: Option<f64>,
    /// The plots' span at start, seconds (0: the whole run), as the span buttons set it.
    #[arg(long, default_value_t = 20.0, value_parser = parse_plot_span_s)]
    pub plot_span_s: f64,
    /// Overlays and panels switched on at start, comma-separated: `contacts` (toe contact
    /// points and force arrows), `com` (centre of mass and support polygon), `joints` (the joint
    /// table).
    #[arg(long, value_delimiter = ',', value_name = "contacts,com,joints")]
    pub show: Vec<Overlay>,
}

/// What `--show` switches on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Overlay {
    /// Toe contact points and normal-force arrows.
    Contacts,
    /// The centre of mass, its floor projection and the support polygon.
    Com,
    /// The joint table.
    Joints,
}

fn parse_ui_scale(s: &str) -> Result<f32, Malformed> {
    parse_checked(s, |v| (0.5..=3.0).contains(&v), "UI scale must be 0.5 to 3").map(|v| v as f32)
}

fn parse_speed(s: &str) -> Result<quadgait_gui::app::worker::Speed, Malformed> {
    if s.eq_ignore_ascii_case("max") {
        return Ok(quadgait_gui::app::worker::Speed::Max);
    }
    parse_checked(
        s,
        |v| v > 0.0 && v <= 1000.0,
        "speed must be in (0, 1000] or `max`",
    )
    .map(quadgait_gui::app::worker::Speed::RealTime)
}

/// `quadgait capture`: frames drawn offscreen.
#[derive(Debug, Args)]
pub struct CaptureArgs {
    /// Parameters and robot.
    #[command(flatten)]
    pub params: ParamArgs,
    /// Simulate to this time, then draw (the first frame of a sequence).
    #[arg(long, default_value_t = 5.0, value_parser = parse_time_s, allow_negative_numbers = true)]
    pub at_s: f64,
    /// With `--until-s`: a frame every this many seconds, written as OUT_0000.png, OUT_0001.png, …
    #[arg(long, requires = "until_s", value_parser = parse_duration_s, allow_negative_numbers = true)]
    pub every_s: Option<f64>,
    /// Last frame time of a sequence.
    #[arg(long, requires = "every_s", value_parser = parse_time_s, allow_negative_numbers = true)]
    pub until_s: Option<f64>,
    /// Frame size, WIDTHxHEIGHT.
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Camera placement, following the robot: side, front, top or three-quarter.
    #[arg(long, default_value = "three-quarter", value_parser = str::parse::<CameraPreset>)]
    pub camera: CameraPreset,
    /// Draw the 3D view alone, without the app's panels and plots.
    #[arg(long)]
    pub no_ui: bool,
    /// The PNG to write (a sequence: OUT_0000.png, …), or a clip: `run.gif`, or `run.mp4` with
    /// ffmpeg on PATH.
    #[arg(long, default_value = "frame.png")]
    pub out: PathBuf,
    /// A clip's frames per second [default: real time, 1 / --every-s]. A GIF plays 100/n fps
    /// (50, 33.3, 25, 20, … 1: its frame delays are whole hundredths of a second, and browsers
    /// slow delays under 2/100 s to 10 fps); an MP4 takes any rate in (0, 100].
    #[arg(long, value_parser = parse_fps)]
    pub fps: Option<f64>,
    /// The panels' plot span, seconds (0: the whole run), as the app's span buttons set it.
    #[arg(long, default_value_t = 20.0, value_parser = parse_plot_span_s)]
    pub plot_span_s: f64,
    /// Warm start, changes and pushes, as for `run`; frame times count from the warm start's end.
    #[command(flatten)]
    pub script: super::script_args::ScriptArgs,
}

fn parse_plot_span_s(s: &str) -> Result<f64, Malformed> {
    parse_checked(
        s,
        |v| (0.0..=1.0e6).contains(&v),
        "plot span must be 0 to 1e6 seconds",
    )
}

fn parse_fps(s: &str) -> Result<f64, Malformed> {
    parse_checked(s, |v| v > 0.0 && v <= 100.0, "fps must be in (0, 100]")
}

fn parse_clip_path(s: &str) -> Result<PathBuf, Malformed> {
    let path = PathBuf::from(s);
    match quadgait_run::output::clip::ClipFormat::of(&path) {
        Some(_) => Ok(path),
        None => Err(Malformed::new(format!(
            "a clip is a .gif or .mp4 file, got {s:?}"
        ))),
    }
}

fn parse_time_s(s: &str) -> Result<f64, Malformed> {
    parse_checked(
        s,
        |v| (0.0..=1.0e7).contains(&v),
        "time must be in [0, 1e7] seconds",
    )
}
