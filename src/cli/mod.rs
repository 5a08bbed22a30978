//! The command line: what each subcommand does (`run`, `sweep`, `convergence`, `merge`, `plot`,
//! `robot`, `bench`, `export`, `summarize`, and with the `gui` feature the app and `capture`).
//! The arguments and their value parsers are in `args`, so bad flags are usage errors (exit 2)
//! with one line naming the problem; the end-of-run text is in `report`; the sweep commands are
//! in `sweeps`, the commands over finished files (`plot`, `export`, `summarize`) in `files`.
//! Every failure is one `error:` line; `exit` says which code it gets (2 for the input, 1 for the
//! run).
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Parser;

use quadgait_core::analysis::{DEFAULT_TOLERANCE_RAD, Gait, GaitAnalyzer};
use quadgait_core::controller::GaitParams;
use quadgait_core::model::{Leg, Robot, RobotConfig};
use quadgait_run::output::RunCsvWriter;
use quadgait_run::run::experiment::{
    ConditionResult, Ending, RobotWeight, run_condition, run_condition_scheduled,
};
use quadgait_run::run::sweep::{Shard, SweepAxis};

mod args;
mod command;
mod exit;
mod report;
mod script_args;

pub use args::*;
pub use command::{Cli, Command};
use exit::Usage;
pub use report::{run_summary, summary, summary_body};
pub use script_args::ScriptArgs;

/// Prints a line to stdout; a closed pipe (`quadgait run | head`) is not an error worth a panic.
macro_rules! sayln {
    ($($arg:tt)*) => {
        say(&format!("{}\n", format_args!($($arg)*)))
    };
}

mod files;
#[cfg(feature = "gui")]
mod gui;
#[cfg(feature = "gui")]
mod gui_args;
#[cfg(feature = "gui")]
pub use gui_args::{AppArgs, CaptureArgs};
mod sweeps;

use files::{export, plot, summarize};
#[cfg(feature = "gui")]
use gui::{app, capture};
use sweeps::{convergence, merge, sweep};

/// The first failure to write standard output other than a closed pipe (a full disk, `>
/// /dev/full`): the summary is the only output of a run without `--out`, so losing it fails the
/// command.
static STDOUT_FAILURE: std::sync::Mutex<Option<String>> = std::sync::Mutex::new(None);

fn say(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        note_stdout_failure(&e);
    }
}

/// Remembers a failed write to stdout; a closed pipe (`quadgait run | head`) is not a failure.
fn note_stdout_failure(e: &std::io::Error) {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        return;
    }
    if let Ok(mut f) = STDOUT_FAILURE.lock() {
        f.get_or_insert_with(|| e.to_string());
    }
}

/// A command that finished but could not write its standard output failed (exit 1).
fn with_stdout_checked(code: ExitCode) -> ExitCode {
    use std::io::Write;
    if let Err(e) = std::io::stdout().lock().flush() {
        note_stdout_failure(&e);
    }
    match STDOUT_FAILURE.lock().ok().and_then(|mut f| f.take()) {
        Some(why) => {
            eprintln!("error: cannot write the standard output: {why}");
            ExitCode::FAILURE
        }
        None => code,
    }
}

/// Whether the standard output was closed when quadgait started (`quadgait ... >&-`). Rust's
/// runtime puts /dev/null on a closed descriptor 1 before `main`, read-write; a shell's
/// `>/dev/null` opens it write-only. So on Linux, /dev/null opened read-write on descriptor 1
/// is a closed standard output (`1<>/dev/null` reads the same, and is refused too).
fn stdout_closed() -> bool {
    let fd = std::path::Path::new("/proc/self/fd/1");
    let Ok(target) = std::fs::read_link(fd) else {
        return false;
    };
    if target != std::path::Path::new("/dev/null") {
        return false;
    }
    let info = std::fs::read_to_string("/proc/self/fdinfo/1").unwrap_or_default();
    let flags = info
        .lines()
        .find_map(|l| l.strip_prefix("flags:"))
        .and_then(|f| u32::from_str_radix(f.trim(), 8).ok());
    const ACCESS_MODE: u32 = 0o3;
    const READ_WRITE: u32 = 0o2;
    flags.is_some_and(|f| f & ACCESS_MODE == READ_WRITE)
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
    if stdout_closed() {
        // Every command prints a summary or a report; none is lost silently.
        eprintln!(
            "error: the standard output is closed; give quadgait one (a file, a pipe or /dev/null)"
        );
        return ExitCode::FAILURE;
    }
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return exit::clap_failure(e),
    };
    match dispatch(cli) {
        Ok(code) => with_stdout_checked(code),
        Err(e) => {
            eprintln!("error: {}", exit::one_line(&e));
            exit::exit_code(&e)
        }
    }
}

fn dispatch(cli: Cli) -> Result<ExitCode> {
    let Some(command) = cli.command else {
        #[cfg(feature = "gui")]
        return app(cli.app);
        #[cfg(not(feature = "gui"))]
        return usage_error(
            "this quadgait was built without the `gui` feature (no window): use a subcommand, \
             e.g. `quadgait run` or `quadgait sweep` (`quadgait --help` lists them)",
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

/// `quadgait robot --write DIR`: the embedded robots and meshes, never over existing files.
fn write_shipped_robots(dir: &std::path::Path) -> Result<ExitCode> {
    use quadgait_core::model::assets::SHIPPED;
    let made_dir = !dir.exists();
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let written = write_shipped_into(dir);
    if written.is_err() && made_dir {
        let _ = std::fs::remove_dir(dir);
    }
    written?;
    sayln!(
        "wrote {} files to {}: edit robot.toml and run with --robot {}",
        SHIPPED.len(),
        dir.display(),
        dir.join("robot.toml").display()
    );
    Ok(ExitCode::SUCCESS)
}

/// The shipped files into `dir`, which holds none of them: each written whole to a temp file,
/// all put in place together, none if any fails.
fn write_shipped_into(dir: &std::path::Path) -> Result<()> {
    use quadgait_core::model::assets::SHIPPED;
    if let Some((name, _)) = SHIPPED.iter().find(|(name, _)| dir.join(name).exists()) {
        return Err(Usage::from_msg(format!(
            "{} already exists; write the shipped robots into an empty folder",
            dir.join(name).display()
        )));
    }
    let nothing_read = quadgait_run::output::policy::Inputs::default();
    for (name, _) in &SHIPPED {
        // A dangling link in DIR would otherwise be followed out of it.
        nothing_read.check(&dir.join(name))?;
    }
    let mut pending = Vec::new();
    for (name, bytes) in &SHIPPED {
        let path = dir.join(name);
        let tmp = quadgait_run::output::TempFile::beside(&path, "")
            .and_then(|tmp| std::fs::write(tmp.path(), bytes).map(|()| tmp))
            .map_err(|source| quadgait_run::output::OutputError::Io { path, source })?;
        pending.push(tmp);
    }
    for tmp in pending {
        let path = tmp.dest().to_owned();
        tmp.commit()
            .map_err(|source| quadgait_run::output::OutputError::Io { path, source })?;
    }
    Ok(())
}

/// The robot's input files: its config and the meshes it names (with their sidecars, as
/// [`quadgait_run::output::policy::Inputs`] holds them).
fn robot_inputs(
    robot_path: &std::path::Path,
    config: &RobotConfig,
) -> quadgait_run::output::policy::Inputs {
    let dir = robot_path.parent().unwrap_or(std::path::Path::new("."));
    quadgait_run::output::policy::Inputs::new(
        std::iter::once(robot_path.to_owned()).chain(
            quadgait_core::model::PartKind::ALL
                .into_iter()
                .map(|k| dir.join(config.mesh_path(k))),
        ),
    )
}

/// Refuses an output (and its sidecar) that the output policy refuses: a link, a device, or one
/// of the run's inputs (the robot config or a mesh it names).
fn refuse_overwriting_inputs(
    out: &std::path::Path,
    robot_path: &std::path::Path,
    config: &RobotConfig,
) -> Result<()> {
    Ok(robot_inputs(robot_path, config).check_with_sidecar(out)?)
}

/// A usage error found after parsing: one `error:` line and exit 2, like clap's own.
fn usage_error(why: &str) -> Result<ExitCode> {
    eprintln!("error: {why}");
    Ok(ExitCode::from(2))
}

/// A flag set by Ctrl-C, SIGTERM or SIGHUP (`timeout`, Slurm's time limit, `scancel`,
/// `docker stop`, a closed terminal), so long runs stop cleanly and keep their data.
fn stop_flag() -> Arc<AtomicBool> {
    let stop = Arc::new(AtomicBool::new(false));
    let s = stop.clone();
    // A second handler cannot be installed (tests call this more than once per process).
    let _ = ctrlc::set_handler(move || s.store(true, Ordering::Relaxed));
    stop
}

fn run(args: RunArgs) -> Result<ExitCode> {
    // Read once: the policy, the run and the sidecar see this one reading.
    let resolved = args.params.load_resolved_robot()?;
    let robot = &resolved.robot;
    let params = args.params.params();
    let script = args.script.script();
    let end_s = script.warm_start_s + args.duration_s;
    if let Some(why) = args.script.problem(robot, params, end_s) {
        return usage_error(&why);
    }
    if let Some(path) = &args.out {
        // Before the lock below: the policy probes a live sweep's lock, this one's included.
        refuse_overwriting_inputs(path, &resolved.path, &robot.config)?;
    }
    // A sweep writing the same table holds its lock; this run holds it too while it writes.
    let _sweep_lock = match &args.out {
        Some(path) => quadgait_run::run::table_lock::lock_if_a_sweep_writes(path)?,
        None => None,
    };
    let mut writer = match &args.out {
        Some(path) => {
            let mut p = quadgait_run::run::provenance::Provenance::new("run");
            p.set_resolved_robot(&resolved);
            p.set("theta_deg", params.theta_deg);
            p.set("t1_ms", params.t1_ms);
            p.set("sigma_ms_per_n", params.sigma_ms_per_n);
            p.set("duration_s", args.duration_s);
            script.write_into(&mut p);
            // The sidecar first: a disk too full for it leaves neither file.
            p.write_for(path)?;
            match RunCsvWriter::create(path, DEFAULT_TOLERANCE_RAD) {
                Ok(w) => Some(w),
                Err(e) => {
                    let sidecar = quadgait_run::run::provenance::Provenance::sidecar_of(path);
                    let _ = std::fs::remove_file(sidecar);
                    return Err(e.into());
                }
            }
        }
        None => None,
    };
    let stop = stop_flag();
    let wall = Instant::now();
    let result = run_condition_scheduled(robot, params, &script, args.duration_s, &stop, |s| {
        match &mut writer {
            Some(w) => w.write(s),
            None => Ok(()),
        }
    })
    .context("cannot build the robot")?;
    if let Some(w) = &mut writer
        && let Err(e) = w.flush()
    {
        drop_orphan_sidecar(args.out.as_deref());
        return Err(e.into());
    }
    let wall_s = wall.elapsed().as_secs_f64();
    say(&run_summary(&result, &robot.config, wall_s));
    if let (Some(path), Some(w)) = (&args.out, &writer) {
        sayln!("wrote {} rows to {}", w.rows(), path.display());
        files::record_recoveries(path, &result)?;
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
            drop_orphan_sidecar(args.out.as_deref());
            eprintln!("error: {}", exit::one_line(&anyhow::Error::from(e)));
            ExitCode::FAILURE
        }
    })
}

/// A run CSV the full disk left without a whole row is gone: so is its sidecar, so that the
/// pair is whole or absent.
fn drop_orphan_sidecar(out: Option<&std::path::Path>) {
    if let Some(path) = out.filter(|p| !p.exists()) {
        let _ = std::fs::remove_file(quadgait_run::run::provenance::Provenance::sidecar_of(path));
    }
}

fn bench(args: BenchArgs) -> Result<ExitCode> {
    let robot = args.params.load_robot()?;
    let params = args.params.params();
    if args.render {
        #[cfg(feature = "gui")]
        return bench_render(&robot, params, args.size, args.frames);
        #[cfg(not(feature = "gui"))]
        return usage_error(
            "bench --render needs the renderer: this quadgait was built without the `gui` feature",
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
    let b = quadgait_gui::app::capture::bench_render(robot, params, size, frames)?;
    let ms = &b.ms_per_frame;
    sayln!(
        "bench --render: {} frames of {}x{} (shadow map {}², {}x MSAA), draw + readback, on {}",
        ms.len(),
        size.0,
        size.1,
        quadgait_gui::render::SHADOW_MAP_SIZE,
        quadgait_gui::render::SAMPLE_COUNT,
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

/// `--jobs`, or every core when it is not given.
fn jobs_or_all_cores(jobs: Option<u32>) -> usize {
    jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |j| j as usize,
    )
}

/// Maintained gaits as `walk+trot`, or `none`.
fn gait_list(gaits: &[Gait]) -> String {
    if gaits.is_empty() {
        return "none".to_owned();
    }
    gaits.iter().map(|g| g.name()).collect::<Vec<_>>().join("+")
}

fn describe_robot(args: RobotArgs) -> Result<ExitCode> {
    if let Some(dir) = &args.write {
        return write_shipped_robots(dir);
    }
    if args.list {
        say(&report::catalogue_list());
        return Ok(ExitCode::SUCCESS);
    }
    let path = args.robot.unwrap_or_else(RobotConfig::default_path);
    let robot = Robot::load(&path)?;
    let c = &robot.config;
    sayln!(
        "robot {}: total mass {:.3} kg",
        path.display(),
        c.total_mass_kg()
    );
    describe_contact_and_servo(c);
    sayln!(
        "physics: control step {} ms, {} physics step(s) of {:.3} ms, {} solver iteration(s) of \
         {} Gauss-Seidel sweep(s), {} joints",
        c.physics.dt_ms,
        c.physics.substeps,
        c.physics.physics_dt_s() * 1e3,
        c.physics.solver_iterations,
        c.physics.internal_pgs_iterations,
        c.physics.joints.name()
    );
    describe_trajectories(c)?;
    Ok(ExitCode::SUCCESS)
}

/// `quadgait robot`'s lines on the toe contact and the servo, in the units a builder buys them.
fn describe_contact_and_servo(c: &RobotConfig) {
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
    if c.servo.model == quadgait_core::model::config::ServoModel::PositionLoop {
        let l = c.servo.position_loop();
        sayln!(
            "servo: position loop, target speed P (q* - q) / h with P {}, h {} ms ({:.0} /s, lag \
             {:.0} ms), at most {} rad/s, velocity motor {} N*m*s/rad",
            l.p_gain,
            l.step_ms,
            l.rate_per_s(),
            1e3 / l.rate_per_s(),
            l.max_speed_rad_s,
            l.velocity_gain_nms_per_rad
        );
    }
    sayln!(
        "servo: {} N*m/rad, {} N*m*s/rad, stall torque {} N*m, no-load speed {} rad/s, dead band {} deg, armature {} kg*m^2",
        c.servo.stiffness_nm_per_rad,
        c.servo.damping_nms_per_rad,
        c.servo.max_torque_nm,
        c.servo.no_load_speed_rad_s,
        c.servo.dead_band_deg,
        c.servo.armature_kgm2
    );
}

/// `quadgait robot`'s lines on each leg pair's toe trajectory: joint travel, the phase duty the
/// rule allows with unloaded swings, every target point.
fn describe_trajectories(c: &RobotConfig) -> Result<()> {
    let weight_n = c.total_mass_kg() * c.physics.gravity_m_s2;
    let paper = quadgait_core::controller::GaitParams::PAPER_WALK;
    for leg in [Leg::LF, Leg::LH] {
        let t = quadgait_core::controller::Trajectory::of(c, leg)?;
        let (swing, stance) = t.joint_travel_rad();
        sayln!(
            "{} legs ({}): joint travel swing {:.1} deg, stance {:.1} deg; phase duty with \
             unloaded swings at T1 {} ms, sigma' {} ms/N: {:.2} on four toes, {:.2} on three",
            if leg.is_front() { "front" } else { "hind" },
            t.len(),
            swing.to_degrees(),
            stance.to_degrees(),
            paper.t1_ms,
            paper.sigma_ms_per_n,
            t.unloaded_swing_phase_duty(paper, weight_n / 4.0),
            t.unloaded_swing_phase_duty(paper, weight_n / 3.0)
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
    Ok(())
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
        assert_eq!(p, quadgait_core::controller::GaitParams::PAPER_WALK);
        let given = Cli::try_parse_from(["quadgait", "--theta-deg", "1.2"]).expect("parses");
        assert_eq!(given.app.params.params().theta_deg, 1.2);
        let run = Cli::try_parse_from(["quadgait", "run"]).expect("parses");
        let Some(Command::Run(r)) = run.command else {
            panic!("not run: {:?}", run.command);
        };
        assert_eq!(
            r.params.params(),
            quadgait_core::controller::GaitParams::PAPER_WALK
        );
    }
}
