//! Running a sweep: conditions spread over worker threads, each finished row appended and
//! flushed to the table at once, rows already in the table skipped (resume), the table rewritten
//! sorted at the end so an interrupted-and-resumed sweep ends byte-identical to an uninterrupted
//! one. Shared by `quadgait sweep` and its tests.

use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use crate::controller::{GaitParams, RuleValues};
use crate::model::config::ControllerKind;
use crate::model::{ConfigOverride, Robot, RobotConfig, RobotError};
use crate::run::experiment::run_condition;
use crate::run::sweep::{
    Condition, Shard, SweepAxis, SweepRow, conditions, header, read_table, sort_rows, write_table,
};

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
            match crate::controller::rule_param(key).map(|p| p.config_key) {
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
            return Err(RobotError::Config(crate::model::ConfigError::Model(why)));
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

/// Runs the plan. `progress` is called after each finished condition with (done, total).
pub fn run_sweep(
    plan: &SweepPlan,
    stop: &AtomicBool,
    progress: &(dyn Fn(usize, usize, &SweepRow) + Sync),
) -> Result<SweepOutcome, String> {
    let base_robot =
        Robot::load_with(&plan.robot_path, &plan.overrides).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&plan.out_dir)
        .map_err(|e| format!("cannot create {}: {e}", plan.out_dir.display()))?;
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
            .map_err(|e| format!("condition {}: {e}", c.key()))?;
    }

    let mut rows: Vec<SweepRow> = Vec::new();
    if table.exists() {
        let (h, existing) = read_table(&table).map_err(|e| e.to_string())?;
        if h != head {
            return Err(format!(
                "{} was written by a different sweep (other columns); use another --out",
                table.display()
            ));
        }
        rows = existing;
    }
    let done: BTreeSet<String> = rows.iter().map(SweepRow::key).collect();
    let todo: Vec<&Condition> = mine.iter().filter(|c| !done.contains(&c.key())).collect();
    let skipped = mine.len() - todo.len();
    // Rewrite what is there (drops a partial last line of a killed run), then append.
    write_table(&table, &head, &rows)?;
    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(&table)
        .map_err(|e| format!("cannot append to {}: {e}", table.display()))?;
    let sink = Mutex::new((csv::Writer::from_writer(file), rows));

    let next = AtomicUsize::new(0);
    let finished = AtomicUsize::new(skipped);
    let failure: Mutex<Option<String>> = Mutex::new(None);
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
                    let outcome = plan
                        .build(&base_robot, c)
                        .map_err(|e| e.to_string())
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
                                .map_err(|e| e.to_string())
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
                            f.get_or_insert(format!("cannot write {}: {e}", table.display()));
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
        .map_err(|_| "a worker failed".to_string())?;
    let _ = writer.flush();
    drop(writer);
    sort_rows(&mut rows);
    write_table(&table, &head, &rows)?;
    // Return the rows as the table holds them (rounded as written), so callers and merges agree.
    let (_, rows) = read_table(&table).map_err(|e| e.to_string())?;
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
