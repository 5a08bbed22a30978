//! The end-of-run report `quadgait run` prints: the parameters, the maintained gaits, duty
//! factors, speed and wall time.

use quadgait_core::analysis::premise::{
    Premise, UNLOADED_SWING_MAX_N, UNLOADED_SWING_MAX_TOUCHING,
};
use quadgait_core::analysis::recovery::Recovery;
use quadgait_core::analysis::{Gait, GaitAnalyzer, gait_name};
use quadgait_core::model::config::ControllerKind;
use quadgait_core::model::{Leg, RobotConfig};
use quadgait_run::run::experiment::ConditionResult;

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
    head + &event_lines(result) + &summary_body(result, wall_s)
}

/// The warm start, then one "then at T s: ..." line per scripted change or push that was
/// applied.
fn event_lines(result: &ConditionResult) -> String {
    let warm = (result.warm_start_steps > 0).then(|| {
        format!(
            "warm start: the first {:.1} s simulated, not recorded\n",
            result.warm_start_steps as f64 * result.dt_s
        )
    });
    warm.into_iter()
        .chain(
            result
                .events
                .iter()
                .map(|e| format!("then {}\n", e.describe())),
        )
        .collect()
}

/// One line per push: what the gait did after it ([`Recovery`]).
fn recovery_lines(result: &ConditionResult) -> String {
    let a = &result.analyzer;
    result
        .pushes()
        .map(|p| {
            let r = Recovery::of(a.cycles(), p.at_s, a.fell_at_s());
            format!("after the push at {:.2} s: {}\n", p.at_s, r.describe())
        })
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
            head + &event_lines(result) + &summary_body(result, wall_s)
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
    out += &recovery_lines(result);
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
    out += &premise_lines(&result.premise());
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

/// What the premise diagnostics say ([`quadgait_core::analysis::premise`]): each swing's load, touching
/// and clearance, the supports, the slip, and what the gait cost.
fn premise_lines(p: &Premise) -> String {
    let per_leg = |f: &dyn Fn(usize) -> String| -> String {
        Leg::ALL
            .iter()
            .map(|l| format!("{} {}", l.name().to_uppercase(), f(l.index())))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let or_na = |v: Option<f64>, f: &dyn Fn(f64) -> String| v.map_or("n/a".to_owned(), f);
    let verdict = if p.swing_unloaded() {
        "yes".to_owned()
    } else {
        format!(
            "no (worst {:.2} N, touching {:.0} % of swing; unloaded is <= {} N and <= {:.0} %)",
            p.worst_swing_force_n(),
            p.worst_swing_touching() * 100.0,
            UNLOADED_SWING_MAX_N,
            UNLOADED_SWING_MAX_TOUCHING * 100.0
        )
    };
    let s = p.support_fraction;
    format!(
        "swing toe force (mean N / touching): {}\n\
         mid-swing toe clearance: {}\n\
         mid-swing hip height: {}\n\
         swing unloaded (the rule's premise): {verdict}\n\
         time on 4/3/2/<=1 toes: {:.0}/{:.0}/{:.0}/{:.0} %\n\
         stance toe slip {}, servo power {}, cost of transport {}\n",
        per_leg(&|i| format!(
            "{:.2}/{:.0}%",
            p.swing_force_n[i],
            p.swing_touching[i] * 100.0
        )),
        per_leg(&|i| or_na(p.mid_swing_clearance_mm[i], &|v| format!("{v:.1} mm"))),
        per_leg(&|i| or_na(p.mid_swing_hip_height_mm[i], &|v| format!("{v:.1} mm"))),
        s[0] * 100.0,
        s[1] * 100.0,
        s[2] * 100.0,
        s[3] * 100.0,
        or_na(p.stance_slip_m_s, &|v| format!("{:.1} mm/s", v * 1e3)),
        or_na(p.servo_power_w, &|v| format!("{v:.3} W")),
        or_na(p.cost_of_transport, &|v| format!("{v:.1}")),
    )
}

/// `quadgait robot --list`: each shipped robot, what it shows, whether its gaits are converged
/// (the claim, with the figure its file's header records), its measured gaits and their source.
pub fn catalogue_list() -> String {
    use quadgait_core::model::catalogue::CATALOGUE;
    let mut out = String::new();
    for e in &CATALOGUE {
        let note = e
            .recorded_convergence()
            .map(|r| r.note().to_owned())
            .unwrap_or_default();
        out.push_str(&format!(
            "assets/{} ({})\n  shows:     {}\n  converged: {}{}{note}\n  gaits:     {}\n  source:    {} ({})\n",
            e.file_name,
            e.name,
            e.shows,
            e.convergence_cell(),
            if note.is_empty() { "" } else { ": " },
            e.measured_gaits,
            e.source_command,
            e.figures_at,
        ));
    }
    out.push_str(
        "converged: the same maintained gaits in >= 13 of 16 conditions at twice the solver \
         iterations and at half the physics step (`quadgait convergence`)\n",
    );
    out
}
