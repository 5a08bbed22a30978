//! Running a sweep: conditions spread over worker threads, each finished row appended and
//! flushed to the table at once, rows already in the table skipped (resume), the table rewritten
//! sorted at the end so an interrupted-and-resumed sweep ends byte-identical to an uninterrupted
//! one. Shared by `quadgait sweep` and its tests.

use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use crate::output::OutputError;
use crate::run::experiment::{ConditionResult, Ending, run_condition};
use crate::run::provenance::{Provenance, ProvenanceError};
use crate::run::sweep::{
    Condition, Shard, SweepAxis, SweepRow, conditions, header, read_table, sort_rows, write_table,
    write_table_recorded,
};
pub use crate::run::sweep_error::{Mismatch, SweepError};
use crate::run::table_lock::lock_table;
use quadgait_core::controller::{GaitParams, RuleValues};
use quadgait_core::model::config::ControllerKind;
use quadgait_core::model::input::Malformed;
use quadgait_core::model::{ConfigOverride, ResolvedRobot, Robot, RobotError};

/// Everything a sweep needs to know.
#[derive(Clone, Debug)]
pub struct SweepPlan {
    /// θ' values.
    pub theta: SweepAxis,
    /// Further axes (`t1_ms`, `sigma`, or config keys).
    pub axes: Vec<SweepAxis>,
    /// T1 and σ' when not swept (θ' is ignored).
    pub base: GaitParams,
    /// Robot config file.
    pub robot_path: PathBuf,
    /// Fixed config changes applied to every condition.
    pub overrides: Vec<ConfigOverride>,
    /// Simulated seconds per condition.
    pub duration_s: f64,
    /// The `frac_*` columns count the LF cycles that start at or after this time (seconds from
    /// the run's start): the gait's formation from a standing start is left out of the shares.
    /// 0 counts every cycle (and is not recorded in the sidecar, so older tables resume).
    pub shares_after_s: f64,
    /// Threads.
    pub jobs: usize,
    /// Part of the sweep to run.
    pub shard: Shard,
    /// Output directory.
    pub out_dir: PathBuf,
}

/// What a sweep did.
#[derive(Debug)]
pub struct SweepOutcome {
    /// The table written.
    pub table: PathBuf,
    /// Conditions of this shard.
    pub planned: usize,
    /// Already in the table when it started.
    pub skipped: usize,
    /// Run now.
    pub ran: usize,
    /// All rows of the table, sorted.
    pub rows: Vec<SweepRow>,
    /// Stopped by Ctrl-C before finishing.
    pub interrupted: bool,
    /// What differs in the table it resumed but does not matter (another build wrote it).
    pub notes: Vec<String>,
}

impl SweepPlan {
    /// The keys of the extra axes, as table columns.
    pub fn param_keys(&self) -> Vec<String> {
        self.axes.iter().map(|a| a.key.clone()).collect()
    }

    /// The rule's parameters and the robot of one condition: `base_robot` (this plan's robot,
    /// read once) with the condition's config values, resolved without reading the file again.
    pub fn build(
        &self,
        base_robot: &ResolvedRobot,
        c: &Condition,
    ) -> Result<(GaitParams, Robot), RobotError> {
        let mut params = GaitParams {
            theta_deg: c.theta_deg,
            ..self.base
        };
        let mut overrides = Vec::new();
        for (key, v) in &c.params {
            // A rule parameter goes where its rule keeps it: the paper's in the flags' values,
            // Tegotae's in the robot config (`[tegotae]`); any other key is a config key.
            match quadgait_core::controller::rule_param(key).map(|p| p.config_key) {
                Some(None) => {
                    if let Some(slot) = params.value_mut(key) {
                        *slot = *v;
                    }
                }
                Some(Some(config_key)) => overrides.push(ConfigOverride::number(config_key, *v)),
                None => overrides.push(ConfigOverride::number(key, *v)),
            }
        }
        params
            .validate()
            .map_err(|e| RobotError::Config(e.into()))?;
        let robot = if overrides.is_empty() {
            base_robot.robot.clone()
        } else {
            Robot {
                config: base_robot.config_with(&overrides)?,
                meshes: base_robot.robot.meshes.clone(),
            }
        };
        Ok((params, robot))
    }
}

/// Runs the plan, reading its robot (`plan.robot_path` with `plan.overrides`) once.
/// `progress` is called after each finished condition with (done, total).
pub fn run_sweep(
    plan: &SweepPlan,
    stop: &AtomicBool,
    progress: &(dyn Fn(usize, usize, &SweepRow) + Sync),
) -> Result<SweepOutcome, SweepError> {
    let robot = ResolvedRobot::load(&plan.robot_path, &plan.overrides)?;
    run_sweep_resolved(plan, &robot, stop, progress)
}

/// [`run_sweep`] on the robot the command already read (`plan.robot_path` with
/// `plan.overrides`): its conditions, resume and sidecar all use this one value.
pub fn run_sweep_resolved(
    plan: &SweepPlan,
    base_robot: &ResolvedRobot,
    stop: &AtomicBool,
    progress: &(dyn Fn(usize, usize, &SweepRow) + Sync),
) -> Result<SweepOutcome, SweepError> {
    check_plan(plan)?;
    let made_dir = !plan.out_dir.exists();
    std::fs::create_dir_all(&plan.out_dir).map_err(|source| SweepError::CreateDir {
        path: plan.out_dir.clone(),
        source,
    })?;
    let table = plan.out_dir.join(plan.shard.file_name());
    let outcome = sweep_into(plan, base_robot, &table, stop, progress);
    if outcome.is_err() && made_dir && !table.exists() {
        // A folder this sweep made and could not put a table in (a full disk) is not left
        // behind with only the lock file in it.
        let _ = std::fs::remove_file(crate::run::table_lock::lock_path(&table));
        let _ = std::fs::remove_file(Provenance::sidecar_of(&table));
        let _ = std::fs::remove_dir(&plan.out_dir);
    }
    outcome
}

/// [`run_sweep`] once its folder is there: the table's lock, the resume, the workers, the
/// sorted table.
fn sweep_into(
    plan: &SweepPlan,
    base_robot: &ResolvedRobot,
    table: &Path,
    stop: &AtomicBool,
    progress: &(dyn Fn(usize, usize, &SweepRow) + Sync),
) -> Result<SweepOutcome, SweepError> {
    let head = header(&plan.param_keys());
    let mine: Vec<Condition> = conditions(&plan.theta, &plan.axes)
        .into_iter()
        .filter(|c| plan.shard.owns(c.index))
        .collect();
    // Check every condition builds before spending hours on the first ones.
    for c in &mine {
        plan.build(base_robot, c).map_err(condition_error(c))?;
    }
    let _lock = lock_table(table)?;
    let (rows, notes) = resume(plan, base_robot, table, &head, &mine)?;
    let done: BTreeSet<String> = rows.iter().map(SweepRow::key).collect();
    let todo: Vec<&Condition> = mine.iter().filter(|c| !done.contains(&c.key())).collect();
    let skipped = mine.len() - todo.len();
    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(table)
        .map_err(|source| OutputError::Io {
            path: table.to_owned(),
            source,
        })?;
    let workers = Workers {
        plan,
        base_robot,
        todo,
        table,
        stop,
        next: AtomicUsize::new(0),
        finished: AtomicUsize::new(skipped),
        sink: Mutex::new((csv::Writer::from_writer(file), rows)),
        failure: Mutex::new(None),
    };
    workers.run(mine.len(), progress);
    let rows = workers.finish(&head)?;
    let total = mine.len();
    Ok(SweepOutcome {
        table: table.to_owned(),
        planned: total,
        skipped,
        ran: rows.len() - skipped,
        interrupted: rows.len() < total,
        rows,
        notes,
    })
}

fn condition_error(c: &Condition) -> impl FnOnce(RobotError) -> SweepError {
    let key = c.key();
    move |source| SweepError::Condition { key, source }
}

/// The rows of an existing table the plan keeps, rewritten (without a torn last line or rows
/// foreign to the plan) under the plan's sidecar, with notes on what differs but does not
/// matter (another build wrote it).
fn resume(
    plan: &SweepPlan,
    robot: &ResolvedRobot,
    table: &Path,
    head: &[String],
    mine: &[Condition],
) -> Result<(Vec<SweepRow>, Vec<String>), SweepError> {
    let provenance = plan.provenance_of(robot);
    let (rows, notes) = existing_rows(table, head, &provenance, mine)?;
    write_table_recorded(table, head, &rows, &provenance)?;
    Ok((rows, notes))
}

/// What the worker threads share: the conditions still to run, the table's writer and the
/// rows so far, and the first failure, which stops every worker.
struct Workers<'a> {
    plan: &'a SweepPlan,
    base_robot: &'a ResolvedRobot,
    todo: Vec<&'a Condition>,
    table: &'a Path,
    stop: &'a AtomicBool,
    next: AtomicUsize,
    finished: AtomicUsize,
    sink: Mutex<(csv::Writer<std::fs::File>, Vec<SweepRow>)>,
    failure: Mutex<Option<SweepError>>,
}

impl Workers<'_> {
    /// Runs every condition on `plan.jobs` threads (no more than there are conditions).
    fn run(&self, total: usize, progress: &(dyn Fn(usize, usize, &SweepRow) + Sync)) {
        std::thread::scope(|scope| {
            for _ in 0..self.plan.jobs.max(1).min(self.todo.len().max(1)) {
                scope.spawn(|| self.work(total, progress));
            }
        });
    }

    /// One worker: takes the next condition, runs it and appends its row, until none is left,
    /// a stop is asked or any worker failed.
    fn work(&self, total: usize, progress: &(dyn Fn(usize, usize, &SweepRow) + Sync)) {
        while !self.stop.load(Ordering::Relaxed) {
            let i = self.next.fetch_add(1, Ordering::Relaxed);
            let Some(c) = self.todo.get(i) else { break };
            let (result, omega0_deg_s) = match self.run_one(c) {
                Ok(r) => r,
                Err(e) => return self.fail(e),
            };
            if matches!(result.ending, Ending::Interrupted) {
                break;
            }
            let row = SweepRow::from_result(c.theta_deg, c.params.clone(), omega0_deg_s, &result)
                .with_shares_after(self.plan.shares_after_s, &result);
            let Ok(mut guard) = self.sink.lock() else {
                break;
            };
            let (writer, rows) = &mut *guard;
            if let Err(e) = append_row(writer, &row, self.table) {
                return self.fail(e);
            }
            rows.push(row.clone());
            let n = self.finished.fetch_add(1, Ordering::Relaxed) + 1;
            drop(guard);
            progress(n, total, &row);
        }
    }

    /// Runs condition `c`. One that does not build or whose rule cannot start (a trajectory
    /// point out of reach) is the input's fault.
    fn run_one(&self, c: &Condition) -> Result<(ConditionResult, f64), SweepError> {
        let (params, robot) = self
            .plan
            .build(self.base_robot, c)
            .map_err(condition_error(c))?;
        // Fig. 12's x axis is the unloaded angular velocity: θ'/T1 for the paper's rule, the
        // oscillator's ω (as deg/s of phase) for Tegotae.
        let omega0_deg_s = match robot.config.controller.kind {
            ControllerKind::Paper => params.omega0_deg_s(),
            ControllerKind::Tegotae => robot.config.tegotae.omega_rad_s.to_degrees(),
        };
        let result = run_condition(&robot, params, self.plan.duration_s, self.stop, |_| Ok(()))
            .map_err(|e| condition_error(c)(RobotError::Config(e)))?;
        Ok((result, omega0_deg_s))
    }

    /// Keeps the first failure and stops every worker.
    fn fail(&self, e: SweepError) {
        if let Ok(mut f) = self.failure.lock() {
            f.get_or_insert(e);
        }
        self.stop.store(true, Ordering::Relaxed);
    }

    /// The first failure, or the table rewritten sorted and read back (rounded as written, so
    /// callers and merges agree).
    fn finish(self, head: &[String]) -> Result<Vec<SweepRow>, SweepError> {
        if let Some(e) = self.failure.into_inner().ok().flatten() {
            return Err(e);
        }
        let (mut writer, mut rows) = self.sink.into_inner().map_err(|_| SweepError::Worker)?;
        let _ = writer.flush();
        drop(writer);
        sort_rows(&mut rows);
        write_table(self.table, head, &rows)?;
        let (_, rows) = read_table(self.table).map_err(SweepError::Reread)?;
        Ok(rows)
    }
}

/// Appends one row to the table and flushes it: each finished condition is one write.
fn append_row(
    writer: &mut csv::Writer<std::fs::File>,
    row: &SweepRow,
    table: &Path,
) -> Result<(), SweepError> {
    let io = |source| {
        SweepError::Output(OutputError::Io {
            path: table.to_owned(),
            source,
        })
    };
    writer
        .write_record(row.to_record())
        .map_err(|e| io(std::io::Error::other(e)))?;
    writer.flush().map_err(io)
}

impl SweepPlan {
    /// What decides this plan's rows: the resolved robot and meshes, the rule's fixed values,
    /// the duration, and every condition's values (θ' and each axis). Reads the robot; a
    /// command that has it uses [`SweepPlan::provenance_of`].
    pub fn provenance(&self) -> Result<Provenance, ProvenanceError> {
        let robot = ResolvedRobot::load(&self.robot_path, &self.overrides)
            .map_err(|e| ProvenanceError::Robot(e.to_string()))?;
        Ok(self.provenance_of(&robot))
    }

    /// [`SweepPlan::provenance`] of the robot this plan runs, already read
    /// (`self.robot_path` with `self.overrides`).
    pub fn provenance_of(&self, robot: &ResolvedRobot) -> Provenance {
        let mut p = Provenance::new("sweep");
        p.set_resolved_robot(robot);
        p.set("t1_ms", self.base.t1_ms);
        p.set("sigma_ms_per_n", self.base.sigma_ms_per_n);
        p.set("duration_s", self.duration_s);
        if self.shares_after_s > 0.0 {
            p.set("shares_after_s", self.shares_after_s);
        }
        p.set("theta_deg", self.theta.values.clone());
        let axes: Vec<toml::Value> = self.axes.iter().map(axis_record).collect();
        p.set("axes", axes);
        p
    }
}

/// An axis as the sidecar records it: `{ key = "...", values = [...] }`.
fn axis_record(a: &SweepAxis) -> toml::Value {
    let mut t = toml::Table::new();
    t.insert("key".into(), a.key.clone().into());
    t.insert("values".into(), a.values.clone().into());
    toml::Value::Table(t)
}

pub use super::plan::MAX_CONDITIONS;

/// Refuses a plan that sweeps a key twice (the rows would be labelled with values the later
/// axis overrides) or has more than [`MAX_CONDITIONS`] conditions (before allocating them).
fn check_plan(plan: &SweepPlan) -> Result<(), Malformed> {
    super::plan::condition_count(&plan.theta, &plan.axes)?;
    let mut seen = BTreeSet::new();
    for a in std::iter::once(&plan.theta).chain(&plan.axes) {
        let name = quadgait_core::controller::rule_param(&a.key).map_or(a.key.as_str(), |p| p.key);
        if !seen.insert(name) {
            return Err(Malformed(format!(
                "{} is swept twice; give each --param key once",
                a.key
            )));
        }
    }
    Ok(())
}

/// The rows of an existing `table` that this plan can keep: none if there is no table; else the
/// table must have this plan's columns and sidecar settings (else the error names the first
/// difference), and only rows of the plan's own conditions are kept, each once. Also a note
/// when another build wrote it.
fn existing_rows(
    table: &Path,
    head: &[String],
    provenance: &Provenance,
    mine: &[Condition],
) -> Result<(Vec<SweepRow>, Vec<String>), SweepError> {
    if !table.exists() {
        return Ok((Vec::new(), Vec::new()));
    }
    let other = |why| SweepError::OtherSettings {
        table: table.to_owned(),
        why,
    };
    let Some(before) = Provenance::read_for(table)? else {
        return Err(other(Mismatch::NoSidecar(Provenance::sidecar_of(table))));
    };
    if let Some(d) = provenance.first_difference(&before) {
        return Err(other(Mismatch::Settings(Box::new(d))));
    }
    let notes = provenance
        .origin_difference(&before)
        .map(|d| format!("{}: {d}", table.display()))
        .into_iter()
        .collect();
    let (h, existing) = read_table(table)?;
    if h != head {
        return Err(other(Mismatch::Columns));
    }
    // Two different rows for one condition cannot both be what the plan computes.
    let mut seen: std::collections::BTreeMap<String, &SweepRow> = Default::default();
    for r in &existing {
        if let Some(prev) = seen.insert(r.key(), r)
            && prev != r
        {
            return Err(SweepError::ConflictingRows {
                table: table.to_owned(),
                key: r.key(),
            });
        }
    }
    let mut wanted: BTreeSet<String> = mine.iter().map(Condition::key).collect();
    let rows: Vec<SweepRow> = existing
        .into_iter()
        .filter(|r| wanted.remove(&r.key()))
        .collect();
    Ok((rows, notes))
}

/// Flushes a line to a log file beside the table (best effort). Never through a link planted
/// there since the output policy's check, and never waiting on a FIFO: such a log is skipped.
pub fn append_log(dir: &Path, line: &str) {
    let mut options = std::fs::OpenOptions::new();
    options.create(true).append(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK | libc::O_NOCTTY);
    }
    if let Ok(mut f) = options.open(dir.join("sweep.log"))
        && f.metadata().is_ok_and(|m| m.is_file())
    {
        let _ = writeln!(f, "{line}");
    }
}
