//! The command line's top: the subcommands and, with no subcommand, the app's options. It is
//! the one place that knows both the headless commands' arguments (`args`) and the app's
//! (`gui_args`).

use clap::{Parser, Subcommand};

use super::args::{
    BenchArgs, ConvergenceArgs, ExportArgs, MergeArgs, PlotArgs, RobotArgs, RunArgs, SummarizeArgs,
    SweepArgs,
};

/// quadgait: Takei et al.'s rule T' = T1 + N·σ', simulated and analysed; at converged numerics it
/// trots and does not walk (docs/reproduction.md).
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
    pub app: super::gui_args::AppArgs,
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
    /// Simulate headless and draw the robot offscreen: a PNG, a numbered PNG sequence, or a clip
    /// (GIF, or MP4 with ffmpeg on PATH) in simulated time.
    #[cfg(feature = "gui")]
    Capture(super::gui_args::CaptureArgs),
    /// The same θ' sweep at the shipped numerics, twice the solver iterations and half the
    /// physics step: which maintained gaits survive refining the solve (resumable).
    Convergence(ConvergenceArgs),
    /// Write the configured robot as a MuJoCo model (MJCF + hull meshes) with the rule's tables,
    /// for tools/mujoco_check.py (docs/cross-engine.md).
    Export(ExportArgs),
    /// Classify run CSVs (e.g. MuJoCo's, from tools/mujoco_check.py) and print sweep rows.
    Summarize(SummarizeArgs),
}
