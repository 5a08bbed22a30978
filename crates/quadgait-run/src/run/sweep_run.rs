//! Running a sweep: conditions spread over worker threads, each finished row appended and
//! flushed to the table at once, rows already in the table skipped (resume), the table rewritten
//! sorted at the end so an interrupted-and-resumed sweep ends byte-identical to an uninterrupted
//! one. Shared by `quadgait sweep` and its tests.

use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use crate::run::experiment::run_condition;
use crate::run::provenance::Provenance;
use crate::run::sweep::{
    Condition, Shard, SweepAxis, SweepRow, conditions, header, read_table, sort_rows, write_table,
};
use quadgait_core::controller::{GaitParams, RuleValues};
use quadgait_core::model::config::ControllerKind;
use quadgait_core::model::{ConfigOverride, Robot, RobotConfig, RobotError};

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
}

impl SweepPlan {
    /// The keys of the extra axes, as table columns.
    pub fn param_keys(&self) -> Vec<String> {
        self.axes.iter().map(|a| a.key.clone()).collect()
    }

    /// The rule's parameters and the robot of one condition.
    pub fn build(
        &self,
        base_robot: &Robot,
        c: &Condition,
    ) -> Result<(GaitParams, Robot), RobotError> {
        let mut params = GaitParams {
            theta_deg: c.theta_deg,
            ..self.base
        };
        let mut overrides = self.overrides.clone();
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
        if let Err(why) = params.validate() {
            return Err(RobotError::Config(
                quadgait_core::model::ConfigError::Model(why),
            ));
        }
        let robot = if overrides.is_empty() {
            base_robot.clone()
        } else {
            let config = RobotConfig::load_with(&self.robot_path, &overrides)?;
            Robot {
                config,
                meshes: base_robot.meshes.clone(),
            }
        };
        Ok((params, robot))
    }
}

/// Why a sweep did not run to its end.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The input was wrong: the robot, the plan, or a table in the folder made otherwise.
    #[error("{0}")]
    Input(String),
    /// The run failed: I/O, the table's lock, a worker.
    #[error("{0}")]
    Failed(String),
}

/// Runs the plan. `progress` is called after each finished condition with (done, total).
pub fn run_sweep(
    plan: &SweepPlan,
    stop: &AtomicBool,
    progress: &(dyn Fn(usize, usize, &SweepRow) + Sync),
) -> Result<SweepOutcome, SweepError> {
    use SweepError::{Failed, Input};
    let base_robot =
        Robot::load_with(&plan.robot_path, &plan.overrides).map_err(|e| Input(e.to_string()))?;
    check_plan(plan).map_err(Input)?;
    std::fs::create_dir_all(&plan.out_dir)
        .map_err(|e| Failed(format!("cannot create {}: {e}", plan.out_dir.display())))?;
    let table = plan.out_dir.join(plan.shard.file_name());
    let head = header(&plan.param_keys());

    let all = conditions(&plan.theta, &plan.axes);
    let mine: Vec<Condition> = all
        .into_iter()
        .filter(|c| plan.shard.owns(c.index))
        .collect();
    // Check every condition builds before spending hours on the first ones.
    for c in &mine {
        plan.build(&base_robot, c)
            .map_err(|e| Input(format!("condition {}: {e}", c.key())))?;
    }

    let _lock = lock_table(&table).map_err(Failed)?;
    let provenance = plan.provenance().map_err(Failed)?;
    let rows = existing_rows(&table, &head, &provenance, &mine).map_err(Input)?;
    let done: BTreeSet<String> = rows.iter().map(SweepRow::key).collect();
    let todo: Vec<&Condition> = mine.iter().filter(|c| !done.contains(&c.key())).collect();
    let skipped = mine.len() - todo.len();
    // Rewrite what is there (without a torn last line or rows foreign to the plan), record what
    // makes the rows, then append.
    write_table(&table, &head, &rows).map_err(Failed)?;
    provenance
        .write_for(&table)
        .map_err(|e| Failed(e.to_string()))?;
    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(&table)
        .map_err(|e| Failed(format!("cannot append to {}: {e}", table.display())))?;
    let sink = Mutex::new((csv::Writer::from_writer(file), rows));

    let next = AtomicUsize::new(0);
    let finished = AtomicUsize::new(skipped);
    let failure: Mutex<Option<SweepError>> = Mutex::new(None);
    let total = mine.len();
    std::thread::scope(|scope| {
        for _ in 0..plan.jobs.max(1).min(todo.len().max(1)) {
            scope.spawn(|| {
                loop {
                    if stop.load(Ordering::Relaxed) {
                        break;
                    }
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(c) = todo.get(i) else { break };
                    // A condition that does not build or whose rule cannot start (a trajectory
                    // point out of reach) is the input's fault.
                    let outcome = plan
                        .build(&base_robot, c)
                        .map_err(|e| Input(format!("condition {}: {e}", c.key())))
                        .and_then(|(params, robot)| {
                            // Fig. 12's x axis is the unloaded angular velocity: θ'/T1 for the
                            // paper's rule, the oscillator's ω (as deg/s of phase) for Tegotae.
                            let omega0_deg_s = match robot.config.controller.kind {
                                ControllerKind::Paper => params.omega0_deg_s(),
                                ControllerKind::Tegotae => {
                                    robot.config.tegotae.omega_rad_s.to_degrees()
                                }
                            };
                            run_condition(&robot, params, plan.duration_s, stop, |_| Ok(()))
                                .map(|r| (r, omega0_deg_s))
                                .map_err(|e| Input(format!("condition {}: {e}", c.key())))
                        });
                    let (result, omega0_deg_s) = match outcome {
                        Ok(r) => r,
                        Err(e) => {
                            if let Ok(mut f) = failure.lock() {
                                f.get_or_insert(e);
                            }
                            stop.store(true, Ordering::Relaxed);
                            break;
                        }
                    };
                    if matches!(result.ending, crate::run::experiment::Ending::Interrupted) {
                        break;
                    }
                    let row =
                        SweepRow::from_result(c.theta_deg, c.params.clone(), omega0_deg_s, &result);
                    let Ok(mut guard) = sink.lock() else { break };
                    let (writer, rows) = &mut *guard;
                    let written = writer
                        .write_record(row.to_record())
                        .map_err(|e| e.to_string())
                        .and_then(|_| writer.flush().map_err(|e| e.to_string()));
                    if let Err(e) = written {
                        if let Ok(mut f) = failure.lock() {
                            f.get_or_insert(Failed(format!(
                                "cannot write {}: {e}",
                                table.display()
                            )));
                        }
                        stop.store(true, Ordering::Relaxed);
                        break;
                    }
                    rows.push(row.clone());
                    let n = finished.fetch_add(1, Ordering::Relaxed) + 1;
                    drop(guard);
                    progress(n, total, &row);
                }
            });
        }
    });
    if let Some(e) = failure.lock().ok().and_then(|mut f| f.take()) {
        return Err(e);
    }
    let (mut writer, mut rows) = sink
        .into_inner()
        .map_err(|_| Failed("a worker failed".to_string()))?;
    let _ = writer.flush();
    drop(writer);
    sort_rows(&mut rows);
    write_table(&table, &head, &rows).map_err(Failed)?;
    // Return the rows as the table holds them (rounded as written), so callers and merges agree.
    let (_, rows) = read_table(&table).map_err(|e| Failed(e.to_string()))?;
    let ran = rows.len() - skipped;
    Ok(SweepOutcome {
        table,
        planned: total,
        skipped,
        ran,
        interrupted: rows.len() < total,
        rows,
    })
}

impl SweepPlan {
    /// What decides this plan's rows: the resolved robot and meshes, the rule's fixed values,
    /// the duration, and every condition's values (θ' and each axis).
    pub fn provenance(&self) -> Result<Provenance, String> {
        let mut p = Provenance::new("sweep");
        p.set_robot(&self.robot_path, &self.overrides)
            .map_err(|e| e.to_string())?;
        p.set("t1_ms", self.base.t1_ms);
        p.set("sigma_ms_per_n", self.base.sigma_ms_per_n);
        p.set("duration_s", self.duration_s);
        p.set("theta_deg", self.theta.values.clone());
        let axes: Vec<toml::Value> = self.axes.iter().map(axis_record).collect();
        p.set("axes", axes);
        Ok(p)
    }
}

/// An axis as the sidecar records it: `{ key = "...", values = [...] }`.
fn axis_record(a: &SweepAxis) -> toml::Value {
    let mut t = toml::Table::new();
    t.insert("key".into(), a.key.clone().into());
    t.insert("values".into(), a.values.clone().into());
    toml::Value::Table(t)
}

/// Most conditions one sweep may plan (a 5000 s Fig. 12 has 151).
pub const MAX_CONDITIONS: usize = 1_000_000;

/// Refuses a plan that sweeps a key twice (the rows would be labelled with values the later
/// axis overrides) or has more than [`MAX_CONDITIONS`] conditions (before allocating them).
fn check_plan(plan: &SweepPlan) -> Result<(), String> {
    let total = std::iter::once(&plan.theta)
        .chain(&plan.axes)
        .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
        .filter(|&n| n <= MAX_CONDITIONS)
        .ok_or_else(|| {
            format!("the sweep plans more than {MAX_CONDITIONS} conditions; narrow a range")
        })?;
    debug_assert!(total <= MAX_CONDITIONS);
    let mut seen = BTreeSet::new();
    for a in std::iter::once(&plan.theta).chain(&plan.axes) {
        let name = quadgait_core::controller::rule_param(&a.key).map_or(a.key.as_str(), |p| p.key);
        if !seen.insert(name) {
            return Err(format!(
                "{} is swept twice; give each --param key once",
                a.key
            ));
        }
    }
    Ok(())
}

/// Takes the advisory lock of `table` (a `.lock` file beside it, holding the writer's process
/// id), so a second sweep into the same table fails at once instead of interleaving rows.
/// Released when the returned file is dropped (or the process dies). The lock file is opened
/// without following a link, so a link planted there is never truncated.
fn lock_table(table: &Path) -> Result<std::fs::File, String> {
    let path = lock_path(table);
    let mut options = std::fs::OpenOptions::new();
    options.read(true).write(true).create(true).truncate(false);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NOFOLLOW);
    }
    let mut file = options
        .open(&path)
        .map_err(|e| format!("cannot open {}: {e}", path.display()))?;
    try_lock(&mut file, &path, table)?;
    file.set_len(0)
        .and_then(|()| writeln!(file, "{}", std::process::id()))
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(file)
}

/// For a writer of a whole table (`merge --out`, `summarize --out`, `run --out`) into a place a
/// sweep may be writing: where `out` has a sweep's lock file beside it, takes that lock for the
/// write (returned, released on drop), or fails naming the sweep that holds it.
pub fn lock_if_a_sweep_writes(out: &Path) -> Result<Option<std::fs::File>, String> {
    let path = lock_path(out);
    if std::fs::symlink_metadata(&path).is_err() {
        return Ok(None);
    }
    let mut file = std::fs::OpenOptions::new()
        .read(true)
        .open(&path)
        .map_err(|e| format!("cannot open {}: {e}", path.display()))?;
    try_lock(&mut file, &path, out)?;
    Ok(Some(file))
}

fn lock_path(table: &Path) -> PathBuf {
    let mut name = table.file_name().unwrap_or_default().to_os_string();
    name.push(".lock");
    table.with_file_name(name)
}

fn try_lock(file: &mut std::fs::File, path: &Path, table: &Path) -> Result<(), String> {
    match file.try_lock() {
        Ok(()) => Ok(()),
        Err(std::fs::TryLockError::WouldBlock) => {
            let holder = std::fs::read_to_string(path).unwrap_or_default();
            Err(format!(
                "another quadgait (pid {}) is writing {}; wait for it, or use another --out",
                holder.trim(),
                table.display()
            ))
        }
        Err(std::fs::TryLockError::Error(e)) => Err(format!("cannot lock {}: {e}", path.display())),
    }
}

/// The rows of an existing `table` that this plan can keep: none if there is no table; else the
/// table must have this plan's columns and sidecar settings (else the error names the first
/// difference), and only rows of the plan's own conditions are kept, each once.
fn existing_rows(
    table: &Path,
    head: &[String],
    provenance: &Provenance,
    mine: &[Condition],
) -> Result<Vec<SweepRow>, String> {
    if !table.exists() {
        return Ok(Vec::new());
    }
    let refuse = |why: String| {
        format!(
            "{} was made with other settings ({why}); rerun with the same settings, \
             or use another --out",
            table.display()
        )
    };
    let Some(before) = Provenance::read_for(table).map_err(|e| e.to_string())? else {
        return Err(refuse(format!(
            "it has no {}",
            Provenance::sidecar_of(table).display()
        )));
    };
    if let Some(d) = provenance.first_difference(&before) {
        return Err(refuse(d));
    }
    if let Some(d) = provenance.origin_difference(&before) {
        eprintln!("note: {}: {d}", table.display());
    }
    let (h, existing) = read_table(table).map_err(|e| e.to_string())?;
    if h != head {
        return Err(refuse("other columns".into()));
    }
    // Two different rows for one condition cannot both be what the plan computes.
    let mut seen: std::collections::BTreeMap<String, &SweepRow> = Default::default();
    for r in &existing {
        if let Some(other) = seen.insert(r.key(), r)
            && other != r
        {
            return Err(format!(
                "{} holds two different rows for condition {}; remove one, or use another --out",
                table.display(),
                r.key()
            ));
        }
    }
    let mut wanted: BTreeSet<String> = mine.iter().map(Condition::key).collect();
    let rows: Vec<SweepRow> = existing
        .into_iter()
        .filter(|r| wanted.remove(&r.key()))
        .collect();
    Ok(rows)
}

/// Flushes a line to a log file beside the table (best effort).
pub fn append_log(dir: &Path, line: &str) {
    if let Ok(mut f) = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(dir.join("sweep.log"))
    {
        let _ = writeln!(f, "{line}");
    }
}
