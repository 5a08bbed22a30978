//! The command line's arguments: the clap structs of every subcommand and the value parsers that
//! check each flag, so a bad flag is a usage error (exit 2) with one line naming the problem.

use quadgait_core::model::input::Malformed;
use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use quadgait_core::controller::GaitParams;
use quadgait_core::model::config::ControllerKind;
use quadgait_core::model::{ConfigOverride, Robot, RobotConfig};
use quadgait_run::output::run_csv::TimeMark;
use quadgait_run::run::sweep::{Shard, SweepAxis};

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
    /// Ensembles of seeded starts: conditions then agree when the same gaits are likely
    /// (maintained in at least half the members) under every refinement.
    #[command(flatten)]
    pub ensemble: EnsembleArgs,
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
    /// θ' of each run, in the same order (comma-separated), degrees [default: each run's
    /// sidecar, RUN.csv.meta.toml, as `quadgait run` writes it].
    #[arg(long, value_delimiter = ',', value_parser = parse_theta_deg)]
    pub theta_deg: Vec<f64>,
    /// T1 of the runs (for ω0), milliseconds.
    #[arg(long, default_value_t = 20.0, value_parser = parse_t1_ms)]
    pub t1_ms: f64,
    /// Toe force above which a leg counts as in stance, newtons.
    #[arg(long, default_value_t = 0.05, value_parser = parse_threshold_n, allow_negative_numbers = true)]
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
    /// T1: actuation period with no load, milliseconds [default: 20, the paper's].
    #[arg(long, value_parser = parse_t1_ms, allow_negative_numbers = true)]
    pub t1_ms: Option<f64>,
    /// σ': extra actuation period per newton of toe force, ms/N [default: 8, the paper's].
    #[arg(long, value_parser = parse_sigma, allow_negative_numbers = true)]
    pub sigma: Option<f64>,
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
    /// The robot config file: `--robot`, or the shipped one.
    pub fn robot_path(&self) -> std::path::PathBuf {
        self.robot
            .clone()
            .unwrap_or_else(quadgait_core::model::RobotConfig::default_path)
    }

    /// [`ParamArgs::load_robot`] as the value a command passes down: read once, with what its
    /// sidecar records ([`quadgait_core::model::ResolvedRobot`]).
    pub fn load_resolved_robot(&self) -> Result<quadgait_core::model::ResolvedRobot> {
        let robot = quadgait_core::model::ResolvedRobot::load(
            &self.robot_path(),
            &self.config_overrides(),
        )?;
        if let Some(why) = self.foreign_rule_param(&[], robot.robot.config.controller.kind) {
            return Err(super::exit::Usage::from_msg(why));
        }
        Ok(robot)
    }

    /// As the rule's parameters; θ' is the paper's walk condition unless given.
    pub fn params(&self) -> GaitParams {
        self.params_or(GaitParams::PAPER_WALK.theta_deg)
    }

    /// As the rule's parameters, with `default_theta_deg` where `--theta-deg` is not given.
    pub fn params_or(&self, default_theta_deg: f64) -> GaitParams {
        GaitParams {
            theta_deg: self.theta_deg.unwrap_or(default_theta_deg),
            t1_ms: self.t1_ms.unwrap_or(GaitParams::PAPER_WALK.t1_ms),
            sigma_ms_per_n: self.sigma.unwrap_or(GaitParams::PAPER_WALK.sigma_ms_per_n),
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

    /// Loads the robot named by `--robot` (or the default), with every config change applied;
    /// a flag of a rule the robot does not run is refused ([`ParamArgs::foreign_rule_param`]).
    pub fn load_robot(&self) -> Result<Robot> {
        let path = self.robot.clone().unwrap_or_else(RobotConfig::default_path);
        let robot = Robot::load_with(&path, &self.config_overrides())?;
        if let Some(why) = self.foreign_rule_param(&[], robot.config.controller.kind) {
            return Err(super::exit::Usage::from_msg(why));
        }
        Ok(robot)
    }

    /// A flag (`--omega-rad-s`, `--sigma-tegotae`) or swept key (`--param omega_rad_s=…`) of a
    /// rule other than `kind`, the one that runs: it would be ignored, and rows labelled with a
    /// value that changed nothing. Names it and the rule that runs.
    pub fn foreign_rule_param(
        &self,
        axes: &[quadgait_run::run::sweep::SweepAxis],
        kind: quadgait_core::model::config::ControllerKind,
    ) -> Option<String> {
        let flags = [
            ("--omega-rad-s", "omega_rad_s", self.omega_rad_s.is_some()),
            (
                "--sigma-tegotae",
                "sigma_tegotae",
                self.sigma_tegotae.is_some(),
            ),
        ];
        let given = flags
            .iter()
            .filter(|f| f.2)
            .map(|f| (f.0.to_owned(), f.1.to_owned()))
            .chain(
                axes.iter()
                    .map(|a| (format!("--param {}", a.key), a.key.clone())),
            );
        for (flag, key) in given {
            let owner = quadgait_core::controller::rule::RULES
                .iter()
                .find(|r| r.param(&key).is_some());
            if let Some(rule) = owner.filter(|r| r.kind != kind) {
                return Some(format!(
                    "{flag} is a parameter of the {} rule, and this robot runs the {} rule, which \
                     would ignore it; add --controller {} or leave it out",
                    rule.kind.name(),
                    kind.name(),
                    rule.kind.name()
                ));
            }
        }
        None
    }
}

/// `quadgait run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Parameters and robot.
    #[command(flatten)]
    pub params: ParamArgs,
    /// Simulated time, seconds (after the warm start).
    #[arg(long, default_value_t = 600.0, value_parser = parse_duration_s, allow_negative_numbers = true)]
    pub duration_s: f64,
    /// Per-step CSV output (t_s, phases, phase differences, toe forces, gait, outside force).
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Changes, pushes, warm start.
    #[command(flatten)]
    pub script: super::script_args::ScriptArgs,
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
    /// Count the `frac_*` shares over LF cycles starting at or after this many simulated
    /// seconds (the gait's formation left out); 0 counts every cycle.
    #[arg(long, default_value_t = 0.0, value_parser = parse_shares_after_s, allow_negative_numbers = true)]
    pub shares_after_s: f64,
    /// Also sweep KEY=FROM:TO:STEP: `t1_ms`, `sigma`, or any numeric robot-config key such as
    /// `trajectory.stance_centre_hind_mm`. Once for a line, twice for a 2-D map.
    #[arg(long = "param", value_name = "KEY=FROM:TO:STEP", value_parser = SweepAxis::parse)]
    pub axes: Vec<SweepAxis>,
    /// Ensembles of seeded starts.
    #[command(flatten)]
    pub ensemble: EnsembleArgs,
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

/// `--ensemble K` and its perturbation, for `sweep` and `convergence`.
#[derive(Debug, Args, Clone, Copy)]
pub struct EnsembleArgs {
    /// Run each condition K times from seeded start perturbations (`controller.start_seed`
    /// 0..K-1, every joint's start angle within ±`--jitter-rad`) and report each condition as
    /// the probability of maintaining each gait with a 95 % interval (ensemble.csv).
    #[arg(long = "ensemble", value_name = "K", value_parser = clap::value_parser!(u32).range(2..=1000))]
    pub members: Option<u32>,
    /// The ensemble's start perturbation, radians.
    #[arg(long, default_value_t = quadgait_run::run::ensemble::DEFAULT_JITTER_RAD, value_parser = parse_jitter_rad, requires = "members")]
    pub jitter_rad: f64,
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
    #[arg(long, value_name = "FROM:TO", allow_hyphen_values = true)]
    pub window_s: Option<String>,
    /// Toe force above which a leg counts as in stance, newtons.
    #[arg(long, default_value_t = 0.05, value_parser = parse_threshold_n, allow_negative_numbers = true)]
    pub contact_threshold_n: f64,
    /// Mark a moment with a dashed line and a label, `AT_S[:LABEL]` (e.g. where `run --change`
    /// moved θ': `--mark "400:theta' 0.40 -> 1.50"`); repeatable.
    #[arg(long = "mark", value_name = "AT_S[:LABEL]", value_parser = parse_mark, allow_hyphen_values = true)]
    pub marks: Vec<TimeMark>,
}

fn parse_jitter_rad(s: &str) -> Result<f64, Malformed> {
    parse_checked(
        s,
        |v| v > 0.0 && v <= 0.1,
        "the start perturbation must be in (0, 0.1] rad",
    )
}

fn parse_threshold_n(s: &str) -> Result<f64, Malformed> {
    parse_checked(
        s,
        |v| (0.0..=1000.0).contains(&v),
        "the contact threshold must be in [0, 1000] N",
    )
}

fn parse_mark(s: &str) -> Result<TimeMark, Malformed> {
    let (at, label) = s.split_once(':').unwrap_or((s, ""));
    let t_s = at
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| {
            Malformed(format!(
                "'{at}' is not a time in seconds (expected AT_S[:LABEL])"
            ))
        })?;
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
    /// Write the shipped robots and their meshes (compiled into this binary) into DIR, to edit
    /// and pass back with `--robot DIR/robot.toml`. Files already in DIR are not replaced.
    #[arg(long, value_name = "DIR", conflicts_with = "robot")]
    pub write: Option<PathBuf>,
    /// List the shipped robots: what each shows, whether its gaits are converged, its measured
    /// gaits and the command that measured them.
    #[arg(long, conflicts_with_all = ["robot", "write"])]
    pub list: bool,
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

/// Largest frame side accepted: wgpu's guaranteed 2D texture limit.
pub const MAX_FRAME_SIDE: u32 = 8192;

pub(super) fn parse_size(s: &str) -> Result<(u32, u32), Malformed> {
    let bad = || {
        Malformed(format!(
            "size must be WIDTHxHEIGHT, each 1..={MAX_FRAME_SIDE}, got {s:?}"
        ))
    };
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if !(1..=MAX_FRAME_SIDE).contains(&w) || !(1..=MAX_FRAME_SIDE).contains(&h) {
        return Err(bad());
    }
    Ok((w, h))
}

fn parse_f64(s: &str) -> Result<f64, Malformed> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| Malformed(format!("'{s}' is not a number")))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Malformed(format!("'{s}' is not a finite number")))
    }
}

/// A value of the rule parameter `key` ([`quadgait_core::controller::rule_param`]), checked against the
/// range the rule itself checks.
fn parse_rule_param(s: &str, key: &str) -> Result<f64, Malformed> {
    let param = quadgait_core::controller::rule_param(key)
        .ok_or_else(|| Malformed(format!("no rule parameter {key}")))?;
    param
        .check(parse_f64(s)?)
        .map_err(|e| Malformed(e.to_string()))
}

/// A number that `valid` accepts, or the usage error `why, got <value>`.
pub(super) fn parse_checked(s: &str, valid: fn(f64) -> bool, why: &str) -> Result<f64, Malformed> {
    let v = parse_f64(s)?;
    if valid(v) {
        Ok(v)
    } else {
        Err(Malformed(format!(
            "{why}, got {}",
            quadgait_core::model::input::show_number(v)
        )))
    }
}

fn parse_theta_deg(s: &str) -> Result<f64, Malformed> {
    parse_rule_param(s, "theta_deg")
}

fn parse_t1_ms(s: &str) -> Result<f64, Malformed> {
    parse_rule_param(s, "t1_ms")
}

fn parse_sigma(s: &str) -> Result<f64, Malformed> {
    parse_rule_param(s, "sigma")
}

fn parse_controller(s: &str) -> Result<ControllerKind, Malformed> {
    // Exactly a rule's name: 'tegotae ' is a typo to point out, not a rule.
    ControllerKind::from_name(s)
        .filter(|k| k.name() == s)
        .ok_or_else(|| {
            Malformed(format!(
                "controller must be 'paper' or 'tegotae', got '{s}'"
            ))
        })
}

fn parse_omega_rad_s(s: &str) -> Result<f64, Malformed> {
    parse_rule_param(s, "omega_rad_s")
}

fn parse_sigma_tegotae(s: &str) -> Result<f64, Malformed> {
    parse_rule_param(s, "sigma_tegotae")
}

/// The shortest duration a run, sweep or bench may ask for: one 10 ms control step, the least
/// that yields a row (1e-300 s ran no step and wrote a CSV every reader refuses).
pub(super) const MIN_DURATION_S: f64 = 0.01;

pub(super) fn parse_duration_s(s: &str) -> Result<f64, Malformed> {
    parse_checked(
        s,
        |v| (MIN_DURATION_S..=1.0e7).contains(&v),
        "duration must be in [0.01, 1e7] seconds (at least one 10 ms control step)",
    )
}

fn parse_shares_after_s(s: &str) -> Result<f64, Malformed> {
    parse_checked(
        s,
        |v| (0.0..1.0e7).contains(&v),
        "the shares' warm-up must be in [0, 1e7) seconds",
    )
}
