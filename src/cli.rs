//! The command line: `quadgait run` (one condition to CSV and a summary) and `quadgait bench`
//! (steps per second of the headless simulation). Argument checking lives here, in clap value
//! parsers, so bad flags are usage errors (exit 2) with one line naming the problem; runtime
//! failures are one `error:` line and exit 1.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};

use crate::analysis::{DEFAULT_TOLERANCE_RAD, Gait, GaitAnalyzer, gait_name};
use crate::controller::GaitParams;
use crate::experiment::{
    ConditionResult, Ending, ParamChange, run_condition, run_condition_scheduled,
};
use crate::model::config::ControllerKind;
use crate::model::{ConfigOverride, Leg, Robot, RobotConfig};
use crate::output::RunCsvWriter;
use crate::output::charts::TimeMark;
#[cfg(feature = "gui")]
use crate::render::CameraPreset;
use crate::sweep::{Shard, SweepAxis};

/// quadgait: gaits that emerge from T' = T1 + N·σ' (Takei et al.), simulated and analysed.
/// With no subcommand, opens the interactive app.
#[derive(Debug, Parser)]
#[command(name = "quadgait", version, about, long_about = None, args_conflicts_with_subcommands = true)]
pub struct Cli {
    /// What to do (none: the app).
    #[command(subcommand)]
    pub command: Option<Command>,
    /// The app's options.
    #[cfg(feature = "gui")]
    #[command(flatten)]
    pub app: AppArgs,
}

/// The app (`quadgait` with no subcommand).
#[cfg(feature = "gui")]
#[derive(Debug, Args)]
pub struct AppArgs {
    /// Parameters (preset the sliders) and robot.
    #[command(flatten)]
    pub params: ParamArgs,
    /// Start paused.
    #[arg(long)]
    pub paused: bool,
    /// Start speed: a real-time factor (0.25, 1, 4, …) or `max`.
    #[arg(long, default_value = "1", value_parser = parse_speed)]
    pub speed: crate::worker::Speed,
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
}

#[cfg(feature = "gui")]
fn parse_speed(s: &str) -> Result<crate::worker::Speed, String> {
    if s.eq_ignore_ascii_case("max") {
        return Ok(crate::worker::Speed::Max);
    }
    parse_checked(
        s,
        |v| v > 0.0 && v <= 1000.0,
        "speed must be in (0, 1000] or `max`",
    )
    .map(crate::worker::Speed::RealTime)
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate one condition headless, stream every step to CSV, print the gaits it maintained.
    Run(RunArgs),
    /// Sweep θ' (the paper's Fig. 12) and optionally any config key, in parallel; resumable.
    Sweep(SweepArgs),
    /// Plot a run's CSV like the paper's Figs. 10-11: phase differences, gait episodes, footfalls.
    Plot(PlotArgs),
    /// Join sweep tables (e.g. the shards of a job array) into one, sorted.
    Merge(MergeArgs),
    /// Describe the robot: masses, toe trajectory target points, joint travel of swing and stance.
    Robot(RobotArgs),
    /// Measure steps per second of the headless simulation (controller + sensing + physics), or
    /// with `--render` the offscreen renderer's milliseconds per frame.
    Bench(BenchArgs),
    /// Simulate headless to a time and draw the robot offscreen to PNG (or a numbered sequence).
    #[cfg(feature = "gui")]
    Capture(CaptureArgs),
    /// The same θ' sweep at the shipped numerics, twice the solver iterations and half the
    /// physics step: which maintained gaits survive refining the solve (resumable).
    Convergence(ConvergenceArgs),
    /// Write the configured robot as a MuJoCo model (MJCF + hull meshes) with the rule's tables,
    /// for tools/mujoco_check.py (docs/cross-engine.md).
    Export(ExportArgs),
    /// Classify run CSVs (e.g. MuJoCo's, from tools/mujoco_check.py) and print sweep rows.
    Summarize(SummarizeArgs),
}

/// `quadgait convergence`.
#[derive(Debug, Args)]
pub struct ConvergenceArgs {
    /// First θ', degrees.
    #[arg(long, default_value_t = 0.20, value_parser = parse_theta_deg, allow_negative_numbers = true)]
    pub from_deg: f64,
    /// Last θ', degrees.
    #[arg(long, default_value_t = 1.70, value_parser = parse_theta_deg, allow_negative_numbers = true)]
    pub to_deg: f64,
    /// θ' step, degrees.
    #[arg(long, default_value_t = 0.10, value_parser = parse_theta_deg, allow_negative_numbers = true)]
    pub step_deg: f64,
    /// Simulated time per condition, seconds.
    #[arg(long, default_value_t = 600.0, value_parser = parse_duration_s, allow_negative_numbers = true)]
    pub duration_s: f64,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub jobs: Option<u32>,
    /// Output directory: one sweep folder per refinement and `convergence.txt`.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Parameters (θ' is swept) and robot.
    #[command(flatten)]
    pub params: ParamArgs,
}

/// `quadgait export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The MJCF file to write; the hulls go to its stem + `_meshes/` beside it.
    #[arg(long, value_name = "FILE.xml", required_unless_present = "urdf")]
    pub mjcf: Option<PathBuf>,
    /// Also (or instead) a URDF: links, inertias, joints, hulls; no servo or contact model.
    #[arg(long, value_name = "FILE.urdf")]
    pub urdf: Option<PathBuf>,
    /// Parameters (T1, σ', θ' are embedded as the defaults of the check) and robot.
    #[command(flatten)]
    pub params: ParamArgs,
}

/// `quadgait summarize`.
#[derive(Debug, Args)]
pub struct SummarizeArgs {
    /// Run CSVs in `quadgait run`'s schema (optionally with the pose columns).
    #[arg(required = true)]
    pub runs: Vec<PathBuf>,
    /// θ' of each run, in the same order (comma-separated), degrees.
    #[arg(long, value_delimiter = ',', required = true, value_parser = parse_theta_deg)]
    pub theta_deg: Vec<f64>,
    /// T1 of the runs (for ω0), milliseconds.
    #[arg(long, default_value_t = 20.0, value_parser = parse_t1_ms)]
    pub t1_ms: f64,
    /// Toe force above which a leg counts as in stance.
    #[arg(long, default_value_t = 0.05)]
    pub contact_threshold_n: f64,
    /// Also write the rows as a sweep table.
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
}

/// The paper's three parameters on the command line.
#[derive(Debug, Args, Clone)]
pub struct ParamArgs {
    /// θ': joint rotation per actuation, degrees (paper: 0.99 walk, 1.09 trot) [default: 0.99,
    /// the paper's walk condition, for the app, `run` and `capture` alike].
    #[arg(long, value_parser = parse_theta_deg, allow_negative_numbers = true)]
    pub theta_deg: Option<f64>,
    /// T1: actuation period with no load, milliseconds.
    #[arg(long, default_value_t = 20.0, value_parser = parse_t1_ms, allow_negative_numbers = true)]
    pub t1_ms: f64,
    /// σ': extra actuation period per newton of toe force, ms/N.
    #[arg(long, default_value_t = 8.0, value_parser = parse_sigma, allow_negative_numbers = true)]
    pub sigma: f64,
    /// Robot configuration (TOML); default: the shipped assets/robot.toml.
    #[arg(long, value_name = "FILE")]
    pub robot: Option<PathBuf>,
    /// Change one robot-config value, e.g. `--set trajectory.stance_length_hind_mm=80` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = ConfigOverride::parse)]
    pub overrides: Vec<ConfigOverride>,
    /// Gait rule: `paper` (T' = T1 + N·σ') or `tegotae` (dφ/dt = ω − σ·N·cos φ, Owaki &
    /// Ishiguro); sets `controller.kind` (default: the config's, `paper` in the shipped one).
    #[arg(long, value_name = "paper|tegotae", value_parser = parse_controller)]
    pub controller: Option<ControllerKind>,
    /// Tegotae ω: intrinsic phase rate, rad/s; sets `tegotae.omega_rad_s`.
    #[arg(long, value_parser = parse_omega_rad_s, allow_negative_numbers = true)]
    pub omega_rad_s: Option<f64>,
    /// Tegotae σ: own-load feedback gain, rad/s per newton; sets `tegotae.sigma_rad_per_s_per_n`.
    #[arg(long, value_parser = parse_sigma_tegotae, allow_negative_numbers = true)]
    pub sigma_tegotae: Option<f64>,
}

impl ParamArgs {
    /// As the rule's parameters; θ' is the paper's walk condition unless given.
    pub fn params(&self) -> GaitParams {
        self.params_or(GaitParams::PAPER_WALK.theta_deg)
    }

    /// As the rule's parameters, with `default_theta_deg` where `--theta-deg` is not given.
    pub fn params_or(&self, default_theta_deg: f64) -> GaitParams {
        GaitParams {
            theta_deg: self.theta_deg.unwrap_or(default_theta_deg),
            t1_ms: self.t1_ms,
            sigma_ms_per_n: self.sigma,
        }
    }

    /// Every config change these flags ask for: the `--set`s in order, then `--controller`,
    /// `--omega-rad-s` and `--sigma-tegotae` (which so win over a `--set` of the same key).
    pub fn config_overrides(&self) -> Vec<ConfigOverride> {
        let mut all = self.overrides.clone();
        if let Some(kind) = self.controller {
            all.push(ConfigOverride {
                key: "controller.kind".into(),
                value: toml::Value::String(kind.name().into()),
            });
        }
        if let Some(v) = self.omega_rad_s {
            all.push(ConfigOverride::number("tegotae.omega_rad_s", v));
        }
        if let Some(v) = self.sigma_tegotae {
            all.push(ConfigOverride::number("tegotae.sigma_rad_per_s_per_n", v));
        }
        all
    }

    /// Loads the robot named by `--robot` (or the default), with every config change applied.
    pub fn load_robot(&self) -> Result<Robot> {
        let path = self.robot.clone().unwrap_or_else(RobotConfig::default_path);
        Ok(Robot::load_with(&path, &self.config_overrides())?)
    }
}

/// `quadgait run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Parameters and robot.
    #[command(flatten)]
    pub params: ParamArgs,
    /// Simulated time, seconds.
    #[arg(long, default_value_t = 600.0, value_parser = parse_duration_s, allow_negative_numbers = true)]
    pub duration_s: f64,
    /// Per-step CSV output (t_s, phases, phase differences, toe forces, gait).
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Change parameters during the run, as the app's sliders do: AT_S:KEY=VALUE[,KEY=VALUE...],
    /// keys theta_deg, t1_ms, sigma (e.g. `--change 300:theta_deg=1.5`); repeatable.
    #[arg(long = "change", value_name = "AT_S:KEY=VALUE", value_parser = ParamChange::parse)]
    pub changes: Vec<ParamChange>,
}

/// `quadgait sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// First θ', degrees.
    #[arg(long, default_value_t = 0.20, value_parser = parse_theta_deg, allow_negative_numbers = true)]
    pub from_deg: f64,
    /// Last θ', degrees.
    #[arg(long, default_value_t = 1.70, value_parser = parse_theta_deg, allow_negative_numbers = true)]
    pub to_deg: f64,
    /// θ' step, degrees.
    #[arg(long, default_value_t = 0.01, value_parser = parse_theta_deg, allow_negative_numbers = true)]
    pub step_deg: f64,
    /// Simulated time per condition, seconds (paper: 5000).
    #[arg(long, default_value_t = 5000.0, value_parser = parse_duration_s, allow_negative_numbers = true)]
    pub duration_s: f64,
    /// Also sweep KEY=FROM:TO:STEP: `t1_ms`, `sigma`, or any numeric robot-config key such as
    /// `trajectory.stance_centre_hind_mm`. Once for a line, twice for a 2-D map.
    #[arg(long = "param", value_name = "KEY=FROM:TO:STEP", value_parser = SweepAxis::parse)]
    pub axes: Vec<SweepAxis>,
    /// Worker threads (default: all cores); the conditions are independent.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub jobs: Option<u32>,
    /// Run every N-th condition starting at K (default: from SLURM_ARRAY_TASK_ID/COUNT, or all).
    #[arg(long, value_name = "K/N", value_parser = Shard::parse)]
    pub shard: Option<Shard>,
    /// Output directory: sweep.csv (or sweep.shard-K-of-N.csv) and the charts.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// No progress bar (logs, CI).
    #[arg(long)]
    pub quiet: bool,
    /// Parameters (θ' is swept; T1, σ' fixed unless swept) and robot.
    #[command(flatten)]
    pub params: ParamArgs,
}

/// `quadgait plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// A CSV written by `quadgait run --out`.
    pub run_csv: PathBuf,
    /// The PNG to write.
    #[arg(long, value_name = "FILE.png")]
    pub out: PathBuf,
    /// Only this window of the run, seconds (e.g. `100:160`); a 5000 s footfall diagram is solid.
    #[arg(long, value_name = "FROM:TO")]
    pub window_s: Option<String>,
    /// Toe force above which a leg counts as in stance.
    #[arg(long, default_value_t = 0.05)]
    pub contact_threshold_n: f64,
    /// Mark a moment with a dashed line and a label, `AT_S[:LABEL]` (e.g. where `run --change`
    /// moved θ': `--mark "400:theta' 0.40 -> 1.50"`); repeatable.
    #[arg(long = "mark", value_name = "AT_S[:LABEL]", value_parser = parse_mark)]
    pub marks: Vec<TimeMark>,
}

fn parse_mark(s: &str) -> Result<TimeMark, String> {
    let (at, label) = s.split_once(':').unwrap_or((s, ""));
    let t_s = at
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| format!("'{at}' is not a time in seconds (expected AT_S[:LABEL])"))?;
    Ok(TimeMark {
        t_s,
        label: label.to_owned(),
    })
}

/// `quadgait merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Sweep tables to join.
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// The merged table.
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
    /// Also draw the Fig. 12-style chart of the merged table.
    #[arg(long, value_name = "FILE.png")]
    pub chart: Option<PathBuf>,
}

/// `quadgait robot`.
#[derive(Debug, Args)]
pub struct RobotArgs {
    /// Robot configuration (TOML); default: the shipped assets/robot.toml.
    #[arg(long, value_name = "FILE")]
    pub robot: Option<PathBuf>,
}

/// `quadgait bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Parameters and robot.
    #[command(flatten)]
    pub params: ParamArgs,
    /// Repeats; the median is reported.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub repeats: u32,
    /// Simulated seconds per repeat.
    #[arg(long, default_value_t = 30.0, value_parser = parse_duration_s, allow_negative_numbers = true)]
    pub seconds: f64,
    /// Measure the offscreen renderer instead: draw and read back frames, print `ms_per_frame`.
    #[arg(long)]
    pub render: bool,
    /// Frame size for `--render`, WIDTHxHEIGHT.
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Frames measured with `--render` (after 3 warm-up frames); the median is reported.
    #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u32).range(1..=100000))]
    pub frames: u32,
}

/// `quadgait capture`: frames drawn offscreen.
#[cfg(feature = "gui")]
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
    /// Camera placement (it follows the robot).
    #[arg(long, value_enum, default_value_t = CameraPreset::ThreeQuarter)]
    pub camera: CameraPreset,
    /// Draw the 3D view alone, without the app's panels and plots.
    #[arg(long)]
    pub no_ui: bool,
    /// The PNG to write.
    #[arg(long, default_value = "frame.png")]
    pub out: PathBuf,
}

/// Largest frame side accepted: wgpu's guaranteed 2D texture limit.
pub const MAX_FRAME_SIDE: u32 = 8192;

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("size must be WIDTHxHEIGHT, each 1..={MAX_FRAME_SIDE}, got {s:?}");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if !(1..=MAX_FRAME_SIDE).contains(&w) || !(1..=MAX_FRAME_SIDE).contains(&h) {
        return Err(bad());
    }
    Ok((w, h))
}

#[cfg(feature = "gui")]
fn parse_time_s(s: &str) -> Result<f64, String> {
    parse_checked(
        s,
        |v| (0.0..=1.0e7).contains(&v),
        "time must be in [0, 1e7] seconds",
    )
}

/// Prints a line to stdout; a closed pipe (`quadgait run | head`) is not an error worth a panic.
macro_rules! sayln {
    ($($arg:tt)*) => {
        say(&format!("{}\n", format_args!($($arg)*)))
    };
}

fn say(text: &str) {
    use std::io::Write;
    let _ = std::io::stdout().lock().write_all(text.as_bytes());
}

fn parse_f64(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("'{s}' is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("'{s}' is not a finite number"))
    }
}

/// A number that `valid` accepts, or the usage error `why, got <value>`.
fn parse_checked(s: &str, valid: fn(f64) -> bool, why: &str) -> Result<f64, String> {
    let v = parse_f64(s)?;
    if valid(v) {
        Ok(v)
    } else {
        Err(format!("{why}, got {v}"))
    }
}

fn parse_theta_deg(s: &str) -> Result<f64, String> {
    parse_checked(
        s,
        GaitParams::theta_deg_valid,
        "theta' must be in (0, 30] degrees (the paper sweeps 0.20-1.70)",
    )
}

fn parse_t1_ms(s: &str) -> Result<f64, String> {
    parse_checked(
        s,
        GaitParams::t1_ms_valid,
        "T1 must be in (0, 10000] ms (paper: 20)",
    )
}

fn parse_sigma(s: &str) -> Result<f64, String> {
    parse_checked(
        s,
        GaitParams::sigma_ms_per_n_valid,
        "sigma' must be in [0, 10000] ms/N (paper: 8.0)",
    )
}

fn parse_controller(s: &str) -> Result<ControllerKind, String> {
    ControllerKind::from_name(s)
        .ok_or_else(|| format!("controller must be 'paper' or 'tegotae', got '{s}'"))
}

fn parse_omega_rad_s(s: &str) -> Result<f64, String> {
    parse_checked(
        s,
        |v| v > 0.0 && v <= 1000.0,
        "omega must be in (0, 1000] rad/s",
    )
}

fn parse_sigma_tegotae(s: &str) -> Result<f64, String> {
    parse_checked(
        s,
        |v| (0.0..=1000.0).contains(&v),
        "Tegotae sigma must be in [0, 1000] rad/s/N",
    )
}

fn parse_duration_s(s: &str) -> Result<f64, String> {
    parse_checked(
        s,
        |v| v > 0.0 && v <= 1.0e7,
        "duration must be in (0, 1e7] seconds",
    )
}

/// Entry point: parses arguments, runs, reports one line on failure.
pub fn main() -> ExitCode {
    // Any panic (a bug, or the physics engine failing) is reported as one line, not a backtrace.
    std::panic::set_hook(Box::new(|info| {
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_default();
        eprintln!("error: internal failure: {msg}");
    }));
    let cli = Cli::parse();
    match dispatch(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {}", one_line(&e));
            ExitCode::FAILURE
        }
    }
}

/// The error and its causes on one line.
fn one_line(e: &anyhow::Error) -> String {
    let mut parts: Vec<String> = Vec::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if !parts.iter().any(|p| p.contains(&text)) {
            parts.push(text);
        }
    }
    parts.join(": ")
}

fn dispatch(cli: Cli) -> Result<ExitCode> {
    let Some(command) = cli.command else {
        #[cfg(feature = "gui")]
        return app(cli.app);
        #[cfg(not(feature = "gui"))]
        anyhow::bail!(
            "this quadgait was built without the `gui` feature (no window): use a subcommand, \
             e.g. `quadgait run` or `quadgait sweep` (`quadgait --help` lists them)"
        );
    };
    match command {
        Command::Run(args) => run(args),
        Command::Bench(args) => bench(args),
        Command::Robot(args) => describe_robot(args),
        Command::Sweep(args) => sweep(args),
        Command::Merge(args) => merge(args),
        Command::Plot(args) => plot(args),
        #[cfg(feature = "gui")]
        Command::Capture(args) => capture(args),
        Command::Convergence(args) => convergence(args),
        Command::Export(args) => export(args),
        Command::Summarize(args) => summarize(args),
    }
}

/// A flag set by Ctrl-C, so long runs stop cleanly and keep their data.
fn stop_flag() -> Arc<AtomicBool> {
    let stop = Arc::new(AtomicBool::new(false));
    let s = stop.clone();
    // A second handler cannot be installed (tests call this more than once per process).
    let _ = ctrlc::set_handler(move || s.store(true, Ordering::Relaxed));
    stop
}

fn run(args: RunArgs) -> Result<ExitCode> {
    if let Some(late) = args.changes.iter().find(|c| c.at_s >= args.duration_s) {
        anyhow::bail!(
            "--change at {} s is not before the end of the run ({} s)",
            late.at_s,
            args.duration_s
        );
    }
    let robot = args.params.load_robot()?;
    if !args.changes.is_empty() && robot.config.controller.kind != ControllerKind::Paper {
        anyhow::bail!("--change sets the paper rule's theta', T1, sigma'; this robot runs tegotae");
    }
    let params = args.params.params();
    let mut writer = match &args.out {
        Some(path) => Some(RunCsvWriter::create(path, DEFAULT_TOLERANCE_RAD)?),
        None => None,
    };
    let stop = stop_flag();
    let wall = Instant::now();
    let result =
        run_condition_scheduled(&robot, params, &args.changes, args.duration_s, &stop, |s| {
            match &mut writer {
                Some(w) => w.write(s).map_err(|e| e.to_string()),
                None => Ok(()),
            }
        })
        .context("cannot build the robot")?;
    if let Some(w) = &mut writer {
        w.flush()?;
    }
    let wall_s = wall.elapsed().as_secs_f64();
    say(&run_summary(&result, &robot.config, wall_s));
    if let (Some(path), Some(w)) = (&args.out, &writer) {
        sayln!("wrote {} rows to {}", w.rows(), path.display());
    }
    Ok(match result.ending {
        Ending::Completed => ExitCode::SUCCESS,
        Ending::Interrupted => {
            eprintln!("interrupted: the rows and summary above cover the steps that ran");
            ExitCode::from(130)
        }
        Ending::Diverged(e) => {
            eprintln!("error: {e}; the rows written so far are kept");
            ExitCode::FAILURE
        }
        Ending::SinkFailed(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    })
}

/// The end-of-run report of the paper's rule: its parameters, then [`summary_body`].
pub fn summary(result: &ConditionResult, wall_s: f64) -> String {
    let p = result.params;
    let sim_s = result.simulated_s();
    let head = format!(
        "theta' = {:.2} deg, T1 = {} ms, sigma' = {} ms/N (omega0 = {:.1} deg/s); {:.0} s simulated\n",
        p.theta_deg,
        p.t1_ms,
        p.sigma_ms_per_n,
        p.omega0_deg_s(),
        sim_s
    );
    head + &changes_lines(result) + &summary_body(result, wall_s)
}

/// One "then at T s: ..." line per scheduled change that was applied.
fn changes_lines(result: &ConditionResult) -> String {
    result
        .changes
        .iter()
        .map(|c| format!("then {}\n", c.describe()))
        .collect()
}

/// The end-of-run report of whichever rule `config` ran: for the paper's rule [`summary`]; for
/// Tegotae a first line naming the rule, ω, σ, A, A′ and B, then [`summary_body`].
pub fn run_summary(result: &ConditionResult, config: &RobotConfig, wall_s: f64) -> String {
    match config.controller.kind {
        ControllerKind::Paper => summary(result, wall_s),
        ControllerKind::Tegotae => {
            let g = &config.tegotae;
            let sim_s = result.simulated_s();
            let head = format!(
                "controller tegotae (dphi/dt = omega - sigma N cos phi): omega = {} rad/s ({:.3} Hz), \
                 sigma = {} rad/s/N, A = {} mm, A' = {} mm, B = {} mm; {:.0} s simulated\n",
                g.omega_rad_s,
                g.omega_rad_s / std::f64::consts::TAU,
                g.sigma_rad_per_s_per_n,
                g.amplitude_swing_mm,
                g.amplitude_stance_mm,
                g.half_stroke_mm,
                sim_s
            );
            head + &summary_body(result, wall_s)
        }
    }
}

/// The rule-independent part of the report: maintained episodes, cycle counts, duty factors,
/// speed, fall, wall time.
pub fn summary_body(result: &ConditionResult, wall_s: f64) -> String {
    use std::fmt::Write;
    let a: &GaitAnalyzer = &result.analyzer;
    let mut out = String::new();
    let maintained = a.maintained();
    if maintained.is_empty() {
        let _ = writeln!(out, "maintained gaits (> 5 LF cycles): none");
    } else {
        let _ = writeln!(out, "maintained gaits (> 5 LF cycles):");
        for e in &maintained {
            let _ = writeln!(
                out,
                "  {:<13} from {:>8.1} s for {:>8.1} s ({} cycles)",
                e.gait.name(),
                e.start_s,
                e.duration_s,
                e.cycles
            );
        }
    }
    let cycles = a.cycles();
    let mut counts: Vec<String> = Gait::ALL
        .iter()
        .map(|g| (g, cycles.iter().filter(|c| c.gait == Some(*g)).count()))
        .filter(|(_, n)| *n > 0)
        .map(|(g, n)| format!("{} {n}", g.name()))
        .collect();
    let none = cycles.iter().filter(|c| c.gait.is_none()).count();
    if none > 0 {
        counts.push(format!("{} {none}", gait_name(None)));
    }
    let _ = writeln!(out, "LF cycles: {} ({})", cycles.len(), counts.join(", "));
    let duty = a.contact_duty();
    let phase_duty = a.phase_duty();
    let legs: Vec<String> = Leg::ALL
        .iter()
        .map(|l| {
            format!(
                "{} {:.2}/{:.2}",
                l.name().to_uppercase(),
                duty[l.index()],
                phase_duty[l.index()]
            )
        })
        .collect();
    let _ = writeln!(out, "duty factor (contact/phase): {}", legs.join(", "));
    let _ = writeln!(
        out,
        "mean forward speed: {:.4} m/s along the heading (net displacement {:.2} m)",
        a.mean_speed_m_s(),
        a.net_displacement_m()
    );
    match a.fell_at_s() {
        Some(t) => {
            let _ = writeln!(out, "fell: yes, at {t:.2} s");
        }
        None => {
            let _ = writeln!(out, "fell: no");
        }
    }
    let _ = writeln!(
        out,
        "wall time: {:.1} s ({:.0} steps/s)",
        wall_s,
        result.steps as f64 / wall_s.max(1e-9)
    );
    out
}

fn bench(args: BenchArgs) -> Result<ExitCode> {
    let robot = args.params.load_robot()?;
    let params = args.params.params();
    if args.render {
        #[cfg(feature = "gui")]
        return bench_render(&robot, params, args.size, args.frames);
        #[cfg(not(feature = "gui"))]
        anyhow::bail!(
            "bench --render needs the renderer: this quadgait was built without the `gui` feature"
        );
    }
    let stop = AtomicBool::new(false);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    sayln!(
        "bench: {} repeats x {} s simulated (dt 10 ms), one thread, {} cores on this machine",
        args.repeats,
        args.seconds,
        cores
    );
    let mut rates = Vec::new();
    for i in 0..args.repeats {
        let wall = Instant::now();
        let result = run_condition(&robot, params, args.seconds, &stop, |_| Ok(()))?;
        let rate = result.steps as f64 / wall.elapsed().as_secs_f64();
        sayln!("  repeat {}: {:.0} steps/s", i + 1, rate);
        rates.push(rate);
    }
    rates.sort_by(f64::total_cmp);
    let median = rates[rates.len() / 2];
    sayln!("steps_per_s: {median:.0}");
    Ok(ExitCode::SUCCESS)
}

#[cfg(feature = "gui")]
fn bench_render(
    robot: &Robot,
    params: GaitParams,
    size: (u32, u32),
    frames: u32,
) -> Result<ExitCode> {
    let b = crate::capture::bench_render(robot, params, size, frames)?;
    let ms = &b.ms_per_frame;
    sayln!(
        "bench --render: {} frames of {}x{} (shadow map {}², {}x MSAA), draw + readback, on {}",
        ms.len(),
        size.0,
        size.1,
        crate::render::SHADOW_MAP_SIZE,
        crate::render::SAMPLE_COUNT,
        b.adapter
    );
    sayln!(
        "  min {:.1} ms, max {:.1} ms; {} triangles per frame (robot in the shadow and MSAA passes, floor x3, blit)",
        ms[0],
        ms[ms.len() - 1],
        b.triangles
    );
    if let Some(r) = b.msaa_rect {
        sayln!(
            "  4x MSAA rectangle around the robot: {}x{} px ({:.0} % of the frame)",
            r.w,
            r.h,
            100.0 * f64::from(r.w * r.h) / f64::from(size.0 * size.1)
        );
    }
    sayln!("ms_per_frame: {:.1}", b.median_ms());
    Ok(ExitCode::SUCCESS)
}

/// Maintained gaits as `walk+trot`, or `none`.
fn gait_list(gaits: &[Gait]) -> String {
    if gaits.is_empty() {
        return "none".to_owned();
    }
    gaits.iter().map(|g| g.name()).collect::<Vec<_>>().join("+")
}

#[cfg(feature = "gui")]
fn app(args: AppArgs) -> Result<ExitCode> {
    let robot = args.params.load_robot()?;
    // The app opens at the condition `run` and `capture` use, the paper's walk condition 0.99°:
    // on the default robot a trot forms there at ≈ 117 s (docs/reproduction.md).
    let params = args.params.params();
    params.validate().map_err(anyhow::Error::msg)?;
    crate::app::run(
        robot,
        crate::app::AppOptions {
            params,
            paused: args.paused,
            speed: args.speed,
            size: args.size,
            exit_after_frames: args.exit_after_frames,
            screenshot: args.screenshot,
        },
    )?;
    Ok(ExitCode::SUCCESS)
}

#[cfg(feature = "gui")]
fn capture(args: CaptureArgs) -> Result<ExitCode> {
    let robot = args.params.load_robot()?;
    let params = args.params.params();
    params.validate().map_err(anyhow::Error::msg)?;
    if let Some(until) = args.until_s
        && until < args.at_s
    {
        anyhow::bail!("--until-s {until} is before --at-s {}", args.at_s);
    }
    let times = crate::capture::capture_times(args.at_s, args.every_s.zip(args.until_s));
    let written = crate::capture::capture(
        &robot,
        params,
        &times,
        args.size,
        args.camera,
        !args.no_ui,
        &args.out,
    )?;
    match written.as_slice() {
        [one] => sayln!(
            "wrote {} ({}x{}, t = {} s)",
            one.display(),
            args.size.0,
            args.size.1,
            args.at_s
        ),
        many => sayln!(
            "wrote {} frames {} … {}",
            many.len(),
            many[0].display(),
            many[many.len() - 1].display()
        ),
    }
    Ok(ExitCode::SUCCESS)
}

fn describe_robot(args: RobotArgs) -> Result<ExitCode> {
    let path = args.robot.unwrap_or_else(RobotConfig::default_path);
    let robot = Robot::load(&path)?;
    let c = &robot.config;
    sayln!(
        "robot {}: total mass {:.3} kg",
        path.display(),
        c.total_mass_kg()
    );
    let quarter_kg = c.total_mass_kg() / 4.0;
    sayln!(
        "toe contact: {} Hz, damping ratio {} = {:.0} N/m, {:.1} N*s/m for a toe carrying a \
         quarter of the robot ({:.3} kg); friction {}",
        c.contact.natural_frequency_hz,
        c.contact.damping_ratio,
        c.contact.stiffness_n_per_m(quarter_kg),
        c.contact.damping_ns_per_m(quarter_kg),
        quarter_kg,
        c.contact.friction
    );
    sayln!(
        "servo: {} N*m/rad, {} N*m*s/rad, stall torque {} N*m, no-load speed {} rad/s, armature {} kg*m^2",
        c.servo.stiffness_nm_per_rad,
        c.servo.damping_nms_per_rad,
        c.servo.max_torque_nm,
        c.servo.no_load_speed_rad_s,
        c.servo.armature_kgm2
    );
    sayln!(
        "physics: control step {} ms, {} physics step(s) of {:.3} ms, {} solver iteration(s)",
        c.physics.dt_ms,
        c.physics.substeps,
        c.physics.physics_dt_s() * 1e3,
        c.physics.solver_iterations
    );
    for leg in [Leg::LF, Leg::LH] {
        let t = crate::controller::Trajectory::of(c, leg)?;
        let (swing, stance) = t.joint_travel_rad();
        sayln!(
            "{} legs ({}): joint travel swing {:.1} deg, stance {:.1} deg",
            if leg.is_front() { "front" } else { "hind" },
            t.len(),
            swing.to_degrees(),
            stance.to_degrees()
        );
        for p in &t.points {
            sayln!(
                "  phase {:5.3} pi  toe ({:6.1}, {:6.1}) mm  hip {:6.1} deg  knee {:6.1} deg",
                p.phase_rad / std::f64::consts::PI,
                p.toe_m.x * 1e3,
                p.toe_m.y * 1e3,
                p.joints.hip_rad.to_degrees(),
                p.joints.knee_rad.to_degrees()
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn sweep(args: SweepArgs) -> Result<ExitCode> {
    use crate::sweep_run::{SweepPlan, append_log, run_sweep};
    if args.axes.len() > 2 {
        anyhow::bail!(
            "at most two --param axes (a 2-D map), got {}",
            args.axes.len()
        );
    }
    let theta = SweepAxis::range("theta_deg", args.from_deg, args.to_deg, args.step_deg)
        .map_err(anyhow::Error::msg)?;
    let shard = match args.shard {
        Some(s) => s,
        None => match Shard::from_slurm_env() {
            Some(s) => s.map_err(anyhow::Error::msg)?,
            None => Shard::ALL,
        },
    };
    let jobs = args.jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |j| j as usize,
    );
    let plan = SweepPlan {
        theta,
        axes: args.axes.clone(),
        base: args.params.params(),
        robot_path: args
            .params
            .robot
            .clone()
            .unwrap_or_else(RobotConfig::default_path),
        overrides: args.params.config_overrides(),
        duration_s: args.duration_s,
        jobs,
        shard,
        out_dir: args.out.clone(),
    };
    let stop = stop_flag();
    let bar = if args.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(0)
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {pos}/{len} conditions, ETA {eta} {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let wall = Instant::now();
    let dir = args.out.clone();
    let outcome = run_sweep(&plan, &stop, &|done, total, row| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
        let line = format!(
            "theta {:.2} {:?}: {} speed {:.4} m/s{}",
            row.theta_deg,
            row.params,
            gait_list(&row.gaits),
            row.mean_speed_m_s,
            if row.fell { " FELL" } else { "" }
        );
        bar.set_message(line.clone());
        append_log(&dir, &line);
    })
    .map_err(anyhow::Error::msg)?;
    bar.finish_and_clear();
    sayln!(
        "{}: {} conditions ({} already there, {} run now) in {:.1} s on {} threads",
        outcome.table.display(),
        outcome.planned,
        outcome.skipped,
        outcome.ran,
        wall.elapsed().as_secs_f64(),
        jobs
    );
    for line in crate::sweep::summary_lines(&outcome.rows) {
        sayln!("  {line}");
    }
    if shard.count > 1 {
        // Shards share the directory on a cluster: one chart per shard would race and show a
        // part of the sweep. `merge --chart` draws the whole.
        sayln!(
            "shard {}/{}: merge the shard tables to draw fig12.png",
            shard.index,
            shard.count
        );
    } else {
        draw_sweep_charts(&args.out, &plan.param_keys(), &outcome.rows)?;
    }
    if outcome.interrupted {
        eprintln!("interrupted: rerun the same command to resume");
        return Ok(ExitCode::from(130));
    }
    Ok(ExitCode::SUCCESS)
}

fn convergence(args: ConvergenceArgs) -> Result<ExitCode> {
    use crate::convergence::{compare, refinements, report_lines, sweep_dir};
    use crate::sweep_run::{SweepPlan, append_log, run_sweep};
    let robot_path = args
        .params
        .robot
        .clone()
        .unwrap_or_else(RobotConfig::default_path);
    let user_overrides = args.params.config_overrides();
    let config = RobotConfig::load_with(&robot_path, &user_overrides)?;
    let settings = refinements(&config);
    let jobs = args.jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |j| j as usize,
    );
    let stop = stop_flag();
    let mut tables = Vec::new();
    for r in &settings {
        let plan = SweepPlan {
            theta: SweepAxis::range("theta_deg", args.from_deg, args.to_deg, args.step_deg)
                .map_err(anyhow::Error::msg)?,
            axes: Vec::new(),
            base: args.params.params(),
            robot_path: robot_path.clone(),
            overrides: [user_overrides.clone(), r.overrides.clone()].concat(),
            duration_s: args.duration_s,
            jobs,
            shard: Shard::ALL,
            out_dir: sweep_dir(&args.out, r),
        };
        let wall = Instant::now();
        let dir = plan.out_dir.clone();
        let outcome = run_sweep(&plan, &stop, &|done, total, row| {
            append_log(
                &dir,
                &format!("{done}/{total} theta {:.2}: {:?}", row.theta_deg, row.gaits),
            );
        })
        .map_err(anyhow::Error::msg)?;
        sayln!(
            "{} ({}): {} conditions ({} already there) in {:.1} s",
            r.name,
            r.describe,
            outcome.planned,
            outcome.skipped,
            wall.elapsed().as_secs_f64()
        );
        if outcome.interrupted {
            eprintln!("interrupted: rerun the same command to resume");
            return Ok(ExitCode::from(130));
        }
        tables.push(outcome.rows);
    }
    let lines = report_lines(&settings, &compare(&tables));
    let text = format!(
        "# quadgait convergence, robot {}{}, {} s per condition\n{}\n",
        robot_path.display(),
        user_overrides
            .iter()
            .map(|o| format!(" --set {}={}", o.key, o.value))
            .collect::<String>(),
        args.duration_s,
        lines.join("\n")
    );
    let report = args.out.join("convergence.txt");
    std::fs::write(&report, &text).with_context(|| format!("cannot write {}", report.display()))?;
    say(&text);
    Ok(ExitCode::SUCCESS)
}

/// `fig12.png` always (ω0 on x, as the paper); `heatmap.png` over the swept keys when there are
/// any (θ' on x unless it is fixed, then the first key).
fn draw_sweep_charts(
    dir: &std::path::Path,
    keys: &[String],
    rows: &[crate::sweep::SweepRow],
) -> Result<()> {
    use crate::output::charts::{fig12_chart, heatmap_chart};
    if rows.is_empty() {
        return Ok(());
    }
    let fig12 = dir.join("fig12.png");
    fig12_chart(
        &fig12,
        rows,
        "Gaits maintained (> 5 LF cycles) vs unloaded angular velocity",
    )?;
    sayln!("wrote {}", fig12.display());
    if !keys.is_empty() {
        let thetas: std::collections::BTreeSet<u64> =
            rows.iter().map(|r| r.theta_deg.to_bits()).collect();
        let (x, y) = if thetas.len() > 1 {
            ("theta_deg", keys.first().map(String::as_str))
        } else if keys.len() == 2 {
            (keys[0].as_str(), Some(keys[1].as_str()))
        } else {
            (keys[0].as_str(), None)
        };
        let heat = dir.join("heatmap.png");
        heatmap_chart(&heat, rows, x, y, "Gait held longest, and its cycles")?;
        sayln!("wrote {}", heat.display());
    }
    Ok(())
}

fn merge(args: MergeArgs) -> Result<ExitCode> {
    let (header, rows) = crate::sweep::merge_tables(&args.inputs).map_err(anyhow::Error::msg)?;
    crate::sweep::write_table(&args.out, &header, &rows).map_err(anyhow::Error::msg)?;
    sayln!(
        "{}: {} conditions from {} tables",
        args.out.display(),
        rows.len(),
        args.inputs.len()
    );
    for line in crate::sweep::summary_lines(&rows) {
        sayln!("  {line}");
    }
    if let Some(chart) = &args.chart {
        crate::output::charts::fig12_chart(
            chart,
            &rows,
            "Gaits maintained (> 5 LF cycles) vs unloaded angular velocity",
        )?;
        sayln!("wrote {}", chart.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn plot(args: PlotArgs) -> Result<ExitCode> {
    use crate::output::charts::{read_run_csv, run_chart};
    let mut trace = read_run_csv(&args.run_csv, args.contact_threshold_n)?;
    trace.marks = args.marks.clone();
    if let Some(w) = &args.window_s {
        let (a, b) = w
            .split_once(':')
            .and_then(|(a, b)| Some((a.trim().parse::<f64>().ok()?, b.trim().parse::<f64>().ok()?)))
            .filter(|(a, b)| a < b)
            .ok_or_else(|| anyhow::anyhow!("--window-s '{w}' is not FROM:TO with FROM < TO"))?;
        let keep: Vec<usize> = (0..trace.t_s.len())
            .filter(|&i| (a..=b).contains(&trace.t_s[i]))
            .collect();
        if keep.is_empty() {
            anyhow::bail!("--window-s {w}: the run has no samples in that window");
        }
        trace.dphi = keep.iter().map(|&i| trace.dphi[i]).collect();
        trace.stance = keep.iter().map(|&i| trace.stance[i]).collect();
        trace.t_s = keep.iter().map(|&i| trace.t_s[i]).collect();
        trace
            .episodes
            .retain(|e| e.start_s + e.duration_s >= a && e.start_s <= b);
    }
    // The file's name, not the directory it happens to be in.
    let title = args.run_csv.file_name().map_or_else(
        || args.run_csv.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    run_chart(&args.out, &trace, &title)?;
    sayln!("wrote {}", args.out.display());
    Ok(ExitCode::SUCCESS)
}

fn export(args: ExportArgs) -> Result<ExitCode> {
    let robot = args.params.load_robot()?;
    let params = args.params.params();
    params.validate().map_err(anyhow::Error::msg)?;
    let config_path = args
        .params
        .robot
        .clone()
        .unwrap_or_else(RobotConfig::default_path);
    let dir = config_path.parent().unwrap_or(std::path::Path::new("."));
    let mut inputs = vec![config_path.clone()];
    inputs.extend(crate::model::PartKind::ALL.map(|k| dir.join(robot.config.mesh_path(k))));
    if let Some(urdf) = &args.urdf {
        let meshes = crate::output::urdf::write_urdf(&robot, params, urdf, &inputs)?;
        sayln!("wrote {} and {} hull meshes", urdf.display(), meshes.len());
    }
    let Some(mjcf) = &args.mjcf else {
        return Ok(ExitCode::SUCCESS);
    };
    let e = crate::output::mjcf::write_mjcf(&robot, params, mjcf, &inputs)?;
    let dt_s = robot.config.physics.dt_ms * 1e-3;
    let s = e.solref;
    sayln!(
        "wrote {} and {} hull meshes in {}: total mass {:.4} kg (rapier's)",
        e.mjcf_path.display(),
        e.mesh_paths.len(),
        crate::output::mjcf::mesh_dir_of(mjcf).display(),
        e.total_mass_kg
    );
    sayln!(
        "contact: rapier {} Hz, zeta {} -> solref ({:.6} s, {}); MuJoCo clamps timeconst to >= 2 \
         timesteps: {:.4} s at {} ms, {:.4} s at {} ms (substeps 5)",
        s.natural_frequency_hz,
        s.damping_ratio,
        s.timeconst_s,
        s.dampratio,
        s.effective_timeconst_s(dt_s),
        dt_s * 1e3,
        s.effective_timeconst_s(dt_s / 5.0),
        dt_s * 1e3 / 5.0
    );
    Ok(ExitCode::SUCCESS)
}

/// Each run CSV through the analysis `quadgait run` and `sweep` use, as a sweep row.
fn summarize(args: SummarizeArgs) -> Result<ExitCode> {
    use crate::sweep::{SweepRow, header, summary_lines};
    if args.theta_deg.len() != args.runs.len() {
        anyhow::bail!(
            "{} runs but {} --theta-deg values: give one per run, in order",
            args.runs.len(),
            args.theta_deg.len()
        );
    }
    let mut rows = Vec::new();
    for (path, &theta_deg) in args.runs.iter().zip(&args.theta_deg) {
        let mut analyzer = GaitAnalyzer::new(DEFAULT_TOLERANCE_RAD, args.contact_threshold_n);
        let mut last_t_s = 0.0;
        let has_pose = crate::output::charts::for_each_run_sample(path, |s, _| {
            analyzer.push(s);
            last_t_s = s.t_s;
        })?;
        let params = GaitParams {
            theta_deg,
            t1_ms: args.t1_ms,
            sigma_ms_per_n: f64::NAN,
        };
        let steps = analyzer.samples();
        let result = ConditionResult {
            params,
            changes: Vec::new(),
            analyzer,
            steps,
            dt_s: last_t_s / steps.saturating_sub(1).max(1) as f64,
            ending: Ending::Completed,
        };
        let row = SweepRow::from_result(theta_deg, Vec::new(), params.omega0_deg_s(), &result);
        sayln!(
            "{}: theta' {:.2}, {:.0} s, {} LF cycles, gaits {}, speed {}, fell {}",
            path.display(),
            theta_deg,
            result.simulated_s(),
            row.lf_cycles,
            gait_list(&row.gaits),
            if has_pose {
                format!("{:.4} m/s", row.mean_speed_m_s)
            } else {
                "n/a (no pose columns)".into()
            },
            if has_pose {
                if row.fell { "yes" } else { "no" }
            } else {
                "n/a"
            }
        );
        rows.push(row);
    }
    let head = header(&[]);
    sayln!("{}", head.join(","));
    for r in &rows {
        sayln!("{}", r.to_record().join(","));
    }
    for line in summary_lines(&rows) {
        sayln!("  {line}");
    }
    if let Some(out) = &args.out {
        crate::sweep::write_table(out, &head, &rows).map_err(anyhow::Error::msg)?;
        sayln!("wrote {}", out.display());
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(all(test, feature = "gui"))]
mod tests {
    use super::{Cli, Command};
    use clap::Parser;

    #[test]
    fn the_app_and_run_open_at_the_papers_walk_condition() {
        let app = Cli::try_parse_from(["quadgait"]).expect("parses");
        assert!(app.command.is_none());
        let p = app.app.params.params();
        assert_eq!(p, crate::controller::GaitParams::PAPER_WALK);
        let given = Cli::try_parse_from(["quadgait", "--theta-deg", "1.2"]).expect("parses");
        assert_eq!(given.app.params.params().theta_deg, 1.2);
        let run = Cli::try_parse_from(["quadgait", "run"]).expect("parses");
        let Some(Command::Run(r)) = run.command else {
            panic!("not run: {:?}", run.command);
        };
        assert_eq!(r.params.params(), crate::controller::GaitParams::PAPER_WALK);
    }
}
