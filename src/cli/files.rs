//! The commands that read or write files of a finished run: `plot` (a run CSV as Figs. 10–11),
//! `export` (the robot for MuJoCo) and `summarize` (run CSVs classified like `sweep`).

use super::*;

pub(super) fn plot(args: PlotArgs) -> Result<ExitCode> {
    use quadgait_run::charts::run_chart;
    use quadgait_run::output::run_csv::read_run_csv;
    quadgait_run::output::policy::Inputs::new([args.run_csv.clone()]).check(&args.out)?;
    let mut trace = read_run_csv(&args.run_csv, args.contact_threshold_n)?;
    trace.marks = args.marks.clone();
    trace.marks.extend(recorded_marks(&args.run_csv, &trace)?);
    if let Some(w) = &args.window_s {
        let (a, b) = w
            .split_once(':')
            .and_then(|(a, b)| Some((a.trim().parse::<f64>().ok()?, b.trim().parse::<f64>().ok()?)))
            .filter(|(a, b)| a < b)
            .ok_or_else(|| {
                Usage::from_msg(format!("--window-s '{w}' is not FROM:TO with FROM < TO"))
            })?;
        let keep: Vec<usize> = (0..trace.t_s.len())
            .filter(|&i| (a..=b).contains(&trace.t_s[i]))
            .collect();
        if keep.is_empty() {
            return Err(Usage::from_msg(format!(
                "--window-s {w}: the run has no samples in that window"
            )));
        }
        trace.dphi = keep.iter().map(|&i| trace.dphi[i]).collect();
        trace.stance = keep.iter().map(|&i| trace.stance[i]).collect();
        trace.t_s = keep.iter().map(|&i| trace.t_s[i]).collect();
        trace
            .episodes
            .retain(|e| e.start_s + e.duration_s >= a && e.start_s <= b);
        trace.cycles.retain(|c| c.end_s >= a && c.start_s <= b);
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

/// The marks a run's sidecar implies: each recorded slider move and push, and after each push
/// where the gait broke and where a gait was maintained again.
fn recorded_marks(
    run_csv: &std::path::Path,
    trace: &quadgait_run::output::run_csv::RunTrace,
) -> Result<Vec<quadgait_run::output::run_csv::TimeMark>> {
    use quadgait_core::analysis::recovery::Recovery;
    use quadgait_run::output::run_csv::TimeMark;
    use quadgait_run::run::script::{RunEvent, Script};
    let Some(p) = quadgait_run::run::provenance::Provenance::read_for(run_csv)? else {
        return Ok(Vec::new());
    };
    let mut marks = Vec::new();
    for e in Script::events_of(&p.settings) {
        marks.push(TimeMark {
            t_s: e.at_s(),
            label: e.label(),
        });
        let RunEvent::Push(push) = e else { continue };
        let r = Recovery::of(&trace.cycles, push.at_s, None);
        let name = |g: Option<Gait>| g.map_or("no gait", Gait::name);
        if let (Some(t), Some(_)) = (r.broke_at_s, r.before) {
            marks.push(TimeMark {
                t_s: t,
                label: format!("{} broke", name(r.before)),
            });
        }
        if let Some(t) = r.maintained_again_at_s {
            marks.push(TimeMark {
                t_s: t,
                label: format!("{} maintained", name(r.gait_again)),
            });
        }
    }
    Ok(marks)
}

/// Adds what each push of a finished run did to the gait to the sidecar of its CSV, as
/// `[[recovery]]` tables ([`Recovery`] as the summary reads it); the CSV is not touched, and a
/// run without pushes keeps its sidecar as written.
///
/// [`Recovery`]: quadgait_core::analysis::recovery::Recovery
pub(super) fn record_recoveries(run_csv: &std::path::Path, result: &ConditionResult) -> Result<()> {
    use quadgait_core::analysis::recovery::Recovery;
    use quadgait_run::run::provenance::{Provenance, recovery_entry};
    let a = &result.analyzer;
    let entries: Vec<toml::Table> = result
        .pushes()
        .map(|p| recovery_entry(p, &Recovery::of(a.cycles(), p.at_s, a.fell_at_s())))
        .collect();
    Ok(Provenance::append_recoveries(run_csv, &entries)?)
}

pub(super) fn export(args: ExportArgs) -> Result<ExitCode> {
    let robot = args.params.load_robot()?;
    let params = args.params.params();
    params.validate()?;
    let config_path = args
        .params
        .robot
        .clone()
        .unwrap_or_else(RobotConfig::default_path);
    let dir = config_path.parent().unwrap_or(std::path::Path::new("."));
    let mut inputs = vec![config_path.clone()];
    inputs.extend(quadgait_core::model::PartKind::ALL.map(|k| dir.join(robot.config.mesh_path(k))));
    claim_export_outputs(
        super::robot_inputs(&config_path, &robot.config),
        args.mjcf.as_deref(),
        args.urdf.as_deref(),
    )?;
    if let Some(note) = quadgait_run::output::export_model::joints_note(&robot.config) {
        sayln!("note: {note}");
    }
    if let Some(urdf) = &args.urdf {
        let meshes = quadgait_run::output::urdf::write_urdf(&robot, params, urdf, &inputs)?;
        sayln!("wrote {} and {} hull meshes", urdf.display(), meshes.len());
    }
    let Some(mjcf) = &args.mjcf else {
        return Ok(ExitCode::SUCCESS);
    };
    let e = quadgait_run::output::mjcf::write_mjcf(&robot, params, mjcf, &inputs)?;
    let dt_s = robot.config.physics.dt_ms * 1e-3;
    let s = e.solref;
    sayln!(
        "wrote {} and {} hull meshes in {}: total mass {:.4} kg (rapier's)",
        e.mjcf_path.display(),
        e.mesh_paths.len(),
        quadgait_run::output::mjcf::mesh_dir_of(mjcf).display(),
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

/// Every file an export writes through the output policy, each claimed once: the MJCF, the URDF
/// and each one's hull meshes (`STEM_meshes/PART.stl`), so neither model lands in the other's
/// mesh folder nor on the other. An MJCF and a URDF of one stem share their meshes.
fn claim_export_outputs(
    mut outputs: quadgait_run::output::policy::Inputs,
    mjcf: Option<&std::path::Path>,
    urdf: Option<&std::path::Path>,
) -> Result<()> {
    use quadgait_run::output::mjcf::mesh_dir_of;
    let meshes = |model: &std::path::Path| {
        quadgait_core::model::PartKind::ALL
            .map(|k| mesh_dir_of(model).join(format!("{}.stl", k.name())))
    };
    for model in mjcf.iter().chain(&urdf) {
        outputs.claim(model)?;
    }
    let mut mesh_dirs: Vec<std::path::PathBuf> = Vec::new();
    for model in mjcf.iter().chain(&urdf) {
        let dir = mesh_dir_of(model);
        if mesh_dirs
            .iter()
            .any(|d| quadgait_run::output::same_file(d, &dir))
        {
            continue;
        }
        for mesh in meshes(model) {
            outputs.claim(&mesh)?;
        }
        mesh_dirs.push(dir);
    }
    Ok(())
}

/// Each run CSV through the analysis `quadgait run` and `sweep` use, as a sweep row.
pub(super) fn summarize(args: SummarizeArgs) -> Result<ExitCode> {
    use quadgait_run::run::sweep::{SweepRow, header, summary_lines};
    if !args.theta_deg.is_empty() && args.theta_deg.len() != args.runs.len() {
        return usage_error(&format!(
            "{} runs but {} --theta-deg values: give one per run, in order",
            args.runs.len(),
            args.theta_deg.len()
        ));
    }
    let mut recorded = Vec::new();
    for (i, path) in args.runs.iter().enumerate() {
        match recorded_params(path, args.theta_deg.get(i).copied()) {
            Ok(p) => recorded.push(p),
            Err(why) => return usage_error(&why),
        }
    }
    if let Some(out) = &args.out {
        quadgait_run::output::policy::Inputs::new(args.runs.clone()).check_with_sidecar(out)?;
    }
    let mut rows = Vec::new();
    for (path, &(theta_deg, sigma_ms_per_n)) in args.runs.iter().zip(&recorded) {
        let mut analyzer = GaitAnalyzer::new(DEFAULT_TOLERANCE_RAD, args.contact_threshold_n);
        let mut last_t_s = 0.0;
        let has_pose = quadgait_run::output::run_csv::for_each_run_sample(path, |s, _| {
            analyzer.push(s);
            last_t_s = s.t_s;
        })?
        .pose;
        let params = GaitParams {
            theta_deg,
            t1_ms: args.t1_ms,
            sigma_ms_per_n,
        };
        let steps = analyzer.samples();
        let result = ConditionResult {
            params,
            events: Vec::new(),
            analyzer,
            steps,
            warm_start_steps: 0,
            dt_s: last_t_s / steps.saturating_sub(1).max(1) as f64,
            ending: Ending::Completed,
            // A run CSV does not say what the robot weighed: no cost of transport.
            weight: RobotWeight {
                mass_kg: f64::NAN,
                gravity_m_s2: f64::NAN,
            },
        };
        let mut row = SweepRow::from_result(theta_deg, Vec::new(), params.omega0_deg_s(), &result);
        row.body_measured = has_pose;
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
        let _lock = quadgait_run::run::table_lock::lock_if_a_sweep_writes(out)?;
        let provenance = summary_provenance(&args, recorded.iter().map(|p| p.0).collect())?;
        quadgait_run::run::sweep::write_table_recorded(out, &head, &rows, &provenance)?;
        sayln!("wrote {}", out.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// θ' and σ' of the run `path`: θ' as given, else as its sidecar records it (σ' from the
/// sidecar, NaN without one). A θ' given that differs from the recorded one is refused: the row
/// would carry a condition the run did not run.
fn recorded_params(
    path: &std::path::Path,
    given_theta_deg: Option<f64>,
) -> Result<(f64, f64), String> {
    let sidecar =
        quadgait_run::run::provenance::Provenance::read_for(path).map_err(|e| e.to_string())?;
    let setting = |key: &str| {
        sidecar
            .as_ref()
            .and_then(|p| p.settings.get(key))
            .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
    };
    let sigma = setting("sigma_ms_per_n").unwrap_or(f64::NAN);
    match (given_theta_deg, setting("theta_deg")) {
        (Some(given), Some(rec)) if (given - rec).abs() > 1e-9 => Err(format!(
            "--theta-deg {given} for {}, but its sidecar records theta_deg = {rec}",
            path.display()
        )),
        (Some(theta), _) | (None, Some(theta)) => Ok((theta, sigma)),
        (None, None) => Err(format!(
            "{} has no sidecar recording theta_deg ({}): give --theta-deg",
            path.display(),
            quadgait_run::run::provenance::Provenance::sidecar_of(path).display()
        )),
    }
}

/// What made a `summarize --out` table: the run CSVs it classified (each with its SHA-256, so a
/// changed input is a different table), their θ' (the plan `merge` reads) and the analysis'
/// settings.
fn summary_provenance(
    args: &SummarizeArgs,
    theta_deg: Vec<f64>,
) -> Result<quadgait_run::run::provenance::Provenance> {
    use sha2::Digest;
    let mut p = quadgait_run::run::provenance::Provenance::new("summary");
    let mut inputs = Vec::new();
    for path in &args.runs {
        let mut hash = sha2::Sha256::new();
        quadgait_core::model::input::open_input(path, quadgait_core::model::input::MAX_TABLE_BYTES)
            .and_then(|mut f| std::io::copy(&mut f, &mut hash))
            .with_context(|| format!("cannot read {}", path.display()))?;
        let mut input = toml::Table::new();
        input.insert("path".into(), path.display().to_string().into());
        input.insert("sha256".into(), format!("{:x}", hash.finalize()).into());
        inputs.push(toml::Value::Table(input));
    }
    p.set("runs", inputs);
    p.set("theta_deg", theta_deg);
    p.set("axes", Vec::<toml::Value>::new());
    p.set("t1_ms", args.t1_ms);
    p.set("contact_threshold_n", args.contact_threshold_n);
    Ok(p)
}
