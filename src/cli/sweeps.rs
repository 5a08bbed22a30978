//! The sweep commands: `sweep`, `convergence` (the same sweep at refined numerics) and `merge`
//! (shards into one table), and the charts drawn from a finished table.

use super::*;
use quadgait_core::model::{ConfigOverride, ResolvedRobot};

pub(super) fn sweep(args: SweepArgs) -> Result<ExitCode> {
    use quadgait_run::run::sweep_run::{append_log, run_sweep_resolved};
    let plan = sweep_plan(&args)?;
    // The robot is read once here; the policy, the plan's conditions, the resume and the
    // sidecars all see this one reading.
    let robot = ResolvedRobot::load(&plan.robot_path, &plan.overrides)?;
    refuse_sweep_outputs_over_inputs(&plan, &robot.robot.config)?;
    let kind = robot.robot.config.controller.kind;
    if let Some(why) = args.params.foreign_rule_param(&args.axes, kind) {
        return Err(Usage::from_msg(why));
    }
    let stop = stop_flag();
    let bar = progress_bar(args.quiet);
    let wall = Instant::now();
    let dir = args.out.clone();
    let outcome = run_sweep_resolved(&plan, &robot, &stop, &|done, total, row| {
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
    })?;
    bar.finish_and_clear();
    for note in &outcome.notes {
        eprintln!("note: {note}");
    }
    sayln!(
        "{}: {} conditions ({} already there, {} run now) in {:.1} s on {} threads",
        outcome.table.display(),
        outcome.planned,
        outcome.skipped,
        outcome.ran,
        wall.elapsed().as_secs_f64(),
        plan.jobs
    );
    for line in quadgait_run::run::sweep::summary_lines(&outcome.rows) {
        sayln!("  {line}");
    }
    finish_sweep(&args, &plan, &robot, &outcome.rows)?;
    if outcome.interrupted {
        eprintln!("interrupted: rerun the same command to resume");
        return Ok(ExitCode::from(130));
    }
    Ok(ExitCode::SUCCESS)
}

/// The plan `args` ask for, or the one line saying why they do not make one.
fn sweep_plan(args: &SweepArgs) -> Result<quadgait_run::run::sweep_run::SweepPlan> {
    if args.params.theta_deg.is_some() {
        return Err(Usage::from_msg(
            "sweep takes θ' as a range (--from-deg, --to-deg, --step-deg), not --theta-deg",
        ));
    }
    if args.shares_after_s >= args.duration_s {
        return Err(Usage::from_msg(format!(
            "--shares-after-s {} leaves no cycle of a {} s run to count; give less than --duration-s",
            quadgait_core::model::input::show_number(args.shares_after_s),
            quadgait_core::model::input::show_number(args.duration_s)
        )));
    }
    if args.axes.len() > 2 {
        return Err(Usage::from_msg(format!(
            "at most two --param axes (a 2-D map), got {}",
            args.axes.len()
        )));
    }
    if let Some(why) = overridden_by_an_axis(&args.params, &args.axes) {
        return Err(Usage::from_msg(why));
    }
    let theta = SweepAxis::range("theta_deg", args.from_deg, args.to_deg, args.step_deg)?;
    let shard = match args.shard {
        Some(s) => s,
        None => match Shard::from_slurm_env() {
            Some(s) => s?,
            None => Shard::ALL,
        },
    };
    let (axes, overrides) = ensemble_plan(
        args.ensemble,
        args.axes.clone(),
        args.params.config_overrides(),
    )?;
    Ok(quadgait_run::run::sweep_run::SweepPlan {
        theta,
        axes,
        base: args.params.params(),
        robot_path: args
            .params
            .robot
            .clone()
            .unwrap_or_else(RobotConfig::default_path),
        overrides,
        duration_s: args.duration_s,
        shares_after_s: args.shares_after_s,
        jobs: jobs_or_all_cores(args.jobs),
        shard,
        out_dir: args.out.clone(),
    })
}

/// The sweep's progress bar on stderr (hidden with `--quiet`).
fn progress_bar(quiet: bool) -> indicatif::ProgressBar {
    let bar = if quiet {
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
    bar
}

/// What a finished sweep writes from its table: the ensemble table and the charts, for a whole
/// sweep. Shards share the directory on a cluster: one chart per shard would race and show a
/// part of the sweep, so a shard says to merge (`merge --chart` draws the whole).
fn finish_sweep(
    args: &SweepArgs,
    plan: &quadgait_run::run::sweep_run::SweepPlan,
    robot: &ResolvedRobot,
    rows: &[quadgait_run::run::sweep::SweepRow],
) -> Result<()> {
    if plan.shard.count > 1 {
        sayln!(
            "shard {}/{}: merge the shard tables to draw fig12.png",
            plan.shard.index,
            plan.shard.count
        );
        return Ok(());
    }
    if args.ensemble.members.is_some() {
        write_ensemble_table(plan, robot, rows)?;
    }
    draw_sweep_charts(&args.out, &plan.param_keys(), rows)
}

/// Every file a sweep writes into its folder, through the output policy: none may be a link, a
/// device or one of the robot's inputs (a mesh that happens to be named `fig12.png` there).
fn refuse_sweep_outputs_over_inputs(
    plan: &quadgait_run::run::sweep_run::SweepPlan,
    config: &RobotConfig,
) -> Result<()> {
    // The folder itself: something there that is no folder (a file, a FIFO, a link to a
    // file) is refused as an output is, not failed on when the folder cannot be made.
    if std::fs::symlink_metadata(&plan.out_dir).is_ok()
        && !std::fs::metadata(&plan.out_dir).is_ok_and(|m| m.is_dir())
    {
        return Err(quadgait_run::output::policy::Refused {
            path: plan.out_dir.clone(),
            why: "exists and is not a folder; a sweep writes a folder of files".into(),
            busy: false,
        }
        .into());
    }
    let inputs = super::robot_inputs(&plan.robot_path, config);
    let table = plan.out_dir.join(plan.shard.file_name());
    inputs.check_with_sidecar(&table)?;
    let mut lock = table.file_name().unwrap_or_default().to_os_string();
    lock.push(".lock");
    for name in ["fig12.png", "heatmap.png", "ensemble.csv"] {
        inputs.check_with_sidecar(&plan.out_dir.join(name))?;
    }
    // Shards of one sweep share its log: a live shard does not refuse it to another.
    inputs.check_shared_log(&plan.out_dir.join("sweep.log"))?;
    inputs.check(&table.with_file_name(lock))?;
    Ok(())
}

/// A flag that a swept axis would silently override: `--t1-ms` or `--sigma` with `--param t1_ms`
/// or `sigma`, or a `--set` (or `--omega-rad-s`, `--sigma-tegotae`) of a swept key. Names both.
fn overridden_by_an_axis(params: &ParamArgs, axes: &[SweepAxis]) -> Option<String> {
    let swept = |key: &str| {
        axes.iter().find(|a| {
            a.key == key
                || quadgait_core::controller::rule_param(&a.key).is_some_and(|p| p.is_named(key))
        })
    };
    let flags = [
        ("--t1-ms", "t1_ms", params.t1_ms),
        ("--sigma", "sigma", params.sigma),
    ];
    for (flag, key, value) in flags {
        if let (Some(v), Some(a)) = (value, swept(key)) {
            return Some(format!(
                "{flag} {v} would be overridden by --param {}=…: give one of them",
                a.key
            ));
        }
    }
    params.config_overrides().iter().find_map(|o| {
        swept(&o.key).map(|a| {
            format!(
                "{} is set (--set or its flag) and swept (--param {}=…): give one of them",
                o.key, a.key
            )
        })
    })
}

/// The sweep's axes and config overrides with `--ensemble K`'s: one more axis numbering the
/// members ([`quadgait_run::run::ensemble::SEED_KEY`] 0..K−1) and the start perturbation.
fn ensemble_plan(
    ensemble: EnsembleArgs,
    mut axes: Vec<SweepAxis>,
    mut overrides: Vec<ConfigOverride>,
) -> Result<(Vec<SweepAxis>, Vec<ConfigOverride>)> {
    use quadgait_run::run::ensemble::{JITTER_KEY, SEED_KEY};
    let Some(members) = ensemble.members else {
        return Ok((axes, overrides));
    };
    if let Some(clash) = axes
        .iter()
        .map(|a| a.key.as_str())
        .chain(overrides.iter().map(|o| o.key.as_str()))
        .find(|k| *k == SEED_KEY || *k == JITTER_KEY)
    {
        return Err(Usage::from_msg(format!(
            "--ensemble sets {clash} itself: leave it out of --param and --set \
             (the perturbation is --jitter-rad)"
        )));
    }
    if axes.len() > 1 {
        return Err(Usage::from_msg(
            "--ensemble takes at most one --param axis (its members are the second)",
        ));
    }
    axes.push(SweepAxis::range(
        SEED_KEY,
        0.0,
        f64::from(members - 1),
        1.0,
    )?);
    overrides.push(ConfigOverride::number(JITTER_KEY, ensemble.jitter_rad));
    Ok((axes, overrides))
}

/// `ensemble.csv` beside the sweep table: each condition's probability of each gait over its
/// members, with the sweep's provenance (`table = "ensemble"`); its lines on stdout.
fn write_ensemble_table(
    plan: &quadgait_run::run::sweep_run::SweepPlan,
    robot: &ResolvedRobot,
    rows: &[quadgait_run::run::sweep::SweepRow],
) -> Result<()> {
    use quadgait_run::run::ensemble::{ensembles, header};
    let conditions = ensembles(rows);
    for c in &conditions {
        sayln!("  {}", c.describe());
    }
    let path = plan.out_dir.join("ensemble.csv");
    let mut text = header(&plan.param_keys()).join(",") + "\n";
    for c in &conditions {
        text += &(c.to_record().join(",") + "\n");
    }
    let mut provenance = plan.provenance_of(robot);
    provenance.set("table", "ensemble");
    provenance.write_with(&path, &text)?;
    sayln!("wrote {}", path.display());
    Ok(())
}

pub(super) fn convergence(args: ConvergenceArgs) -> Result<ExitCode> {
    use quadgait_run::run::convergence::{
        compare, ensemble_report_lines, refinements, report_lines,
    };
    if args.params.theta_deg.is_some() {
        return usage_error(
            "convergence takes θ' as a range (--from-deg, --to-deg, --step-deg), not --theta-deg",
        );
    }
    let robot_path = args
        .params
        .robot
        .clone()
        .unwrap_or_else(RobotConfig::default_path);
    let user_overrides = args.params.config_overrides();
    // Read once; each refined setting resolves its changes from this reading.
    let robot = ResolvedRobot::load(&robot_path, &user_overrides)?;
    let config = &robot.robot.config;
    if let Some(why) = args.params.foreign_rule_param(&[], config.controller.kind) {
        return Err(Usage::from_msg(why));
    }
    let settings = refinements(config);
    let report = args.out.join("convergence.txt");
    // Every setting's config and every file of every sub-sweep, and the report, are checked
    // before the first condition runs: a setting out of range or an output the policy refuses
    // fails at once, not hours later at the third setting.
    let mut plans = Vec::new();
    for r in &settings {
        let overrides = [user_overrides.clone(), r.overrides.clone()].concat();
        let (axes, overrides) = ensemble_plan(args.ensemble, Vec::new(), overrides)?;
        // ensemble_plan appends to the user's changes, so the setting's own follow them.
        let setting_robot = robot.with_overrides(&overrides[user_overrides.len()..])?;
        let plan = quadgait_run::run::sweep_run::SweepPlan {
            theta: SweepAxis::range("theta_deg", args.from_deg, args.to_deg, args.step_deg)?,
            axes,
            base: args.params.params(),
            robot_path: robot_path.clone(),
            overrides,
            duration_s: args.duration_s,
            shares_after_s: 0.0,
            jobs: jobs_or_all_cores(args.jobs),
            shard: Shard::ALL,
            out_dir: quadgait_run::run::convergence::sweep_dir(&args.out, r),
        };
        refuse_sweep_outputs_over_inputs(&plan, &setting_robot.robot.config)
            .with_context(|| format!("setting {}", r.name))?;
        plans.push((plan, setting_robot));
    }
    super::robot_inputs(&robot_path, config).check(&report)?;
    let stop = stop_flag();
    let mut tables = Vec::new();
    for ((plan, setting_robot), r) in plans.iter().zip(&settings) {
        match refined_sweep(plan, setting_robot, r, &stop)? {
            Some(rows) => tables.push(rows),
            None => {
                eprintln!("interrupted: rerun the same command to resume");
                return Ok(ExitCode::from(130));
            }
        }
    }
    let lines = match args.ensemble.members {
        Some(_) => ensemble_report_lines(&settings, &tables),
        None => report_lines(&settings, &compare(&tables)),
    };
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
    quadgait_run::output::write_text_atomic(&report, &text)?;
    say(&text);
    Ok(ExitCode::SUCCESS)
}

/// One setting's sweep of `convergence`, logged to its folder; its rows, or `None` when it was
/// interrupted.
fn refined_sweep(
    plan: &quadgait_run::run::sweep_run::SweepPlan,
    robot: &ResolvedRobot,
    r: &quadgait_run::run::convergence::Refinement,
    stop: &std::sync::atomic::AtomicBool,
) -> Result<Option<Vec<quadgait_run::run::sweep::SweepRow>>> {
    use quadgait_run::run::sweep_run::{append_log, run_sweep_resolved};
    let wall = Instant::now();
    let dir = plan.out_dir.clone();
    let outcome = run_sweep_resolved(plan, robot, stop, &|done, total, row| {
        append_log(
            &dir,
            &format!("{done}/{total} theta {:.2}: {:?}", row.theta_deg, row.gaits),
        );
    })?;
    for note in &outcome.notes {
        eprintln!("note: {note}");
    }
    sayln!(
        "{} ({}): {} conditions ({} already there) in {:.1} s",
        r.name,
        r.describe,
        outcome.planned,
        outcome.skipped,
        wall.elapsed().as_secs_f64()
    );
    Ok((!outcome.interrupted).then_some(outcome.rows))
}

/// `fig12.png` always (ω0 on x, as the paper); `heatmap.png` over the swept keys when there are
/// any (θ' on x unless it is fixed, then the first key).
fn draw_sweep_charts(
    dir: &std::path::Path,
    keys: &[String],
    rows: &[quadgait_run::run::sweep::SweepRow],
) -> Result<()> {
    use quadgait_run::charts::{fig12_chart, heatmap_chart};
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

pub(super) fn merge(args: MergeArgs) -> Result<ExitCode> {
    let mut outputs = quadgait_run::output::policy::Inputs::new(args.inputs.clone());
    outputs.claim_with_sidecar(&args.out)?;
    if let Some(chart) = &args.chart {
        // A chart named as the table (or its sidecar) would replace it.
        outputs.claim(chart)?;
        // Refused before the merge, not after its table is written.
        if !chart
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("png"))
        {
            return usage_error(&format!(
                "--chart {}: a chart's file name must end in .png",
                chart.display()
            ));
        }
    }
    let _lock = quadgait_run::run::table_lock::lock_if_a_sweep_writes(&args.out)?;
    let outcome = quadgait_run::run::merge::merge_shards(&args.inputs, &args.out)?;
    for note in &outcome.notes {
        eprintln!("note: {note}");
    }
    let rows = outcome.rows;
    sayln!(
        "{}: {} conditions from {} tables",
        args.out.display(),
        rows.len(),
        args.inputs.len()
    );
    if !outcome.missing.is_empty() {
        sayln!(
            "  missing {} of the plan's conditions (a shard not run or not finished), e.g. {}",
            outcome.missing.len(),
            outcome.missing[0]
        );
    }
    for line in quadgait_run::run::sweep::summary_lines(&rows) {
        sayln!("  {line}");
    }
    if let Some(chart) = &args.chart {
        quadgait_run::charts::fig12_chart(
            chart,
            &rows,
            "Gaits maintained (> 5 LF cycles) vs unloaded angular velocity",
        )?;
        sayln!("wrote {}", chart.display());
    }
    Ok(ExitCode::SUCCESS)
}
