//! Is a result physics or a property of the solver? The same sweep at the shipped numerics, at
//! twice the solver iterations and at half the physics step; a condition counts as converged
//! when all three maintain the same gaits (the standard of docs/reproduction.md, "Convergence: the standard").

use std::path::{Path, PathBuf};

use crate::run::ensemble::{EnsembleRow, ensembles};
use crate::run::sweep::SweepRow;
use quadgait_core::analysis::Gait;
use quadgait_core::model::{ConfigOverride, RobotConfig};

/// One way of solving the same robot: a name (also its sub-folder) and the config changes.
#[derive(Clone, Debug, PartialEq)]
pub struct Refinement {
    /// Folder and column name, e.g. `iterations_x2`.
    pub name: String,
    /// What it changes, in words.
    pub describe: String,
    /// The config changes on top of the user's.
    pub overrides: Vec<ConfigOverride>,
}

/// The shipped numerics, twice the solver iterations, half the physics step (twice the
/// sub-steps inside the 10 ms control step): the refinements a reviewer tries first.
pub fn refinements(config: &RobotConfig) -> [Refinement; 3] {
    let p = &config.physics;
    let iterations = p.solver_iterations;
    let substeps = p.substeps;
    let step_ms = |substeps: usize| p.dt_ms / substeps as f64;
    [
        Refinement {
            name: "shipped".into(),
            describe: format!(
                "{iterations} iteration(s), physics step {:.2} ms",
                step_ms(substeps)
            ),
            overrides: Vec::new(),
        },
        Refinement {
            name: "iterations_x2".into(),
            describe: format!("{} iterations", 2 * iterations),
            overrides: vec![ConfigOverride::number(
                "physics.solver_iterations",
                (2 * iterations) as f64,
            )],
        },
        Refinement {
            name: "step_half".into(),
            describe: format!("physics step {:.2} ms", step_ms(2 * substeps)),
            overrides: vec![ConfigOverride::number(
                "physics.substeps",
                (2 * substeps) as f64,
            )],
        },
    ]
}

/// Where refinement `r`'s sweep lives under the convergence folder.
pub fn sweep_dir(out: &Path, r: &Refinement) -> PathBuf {
    out.join(&r.name)
}

/// Maintained gaits of a row as a set, `none` when there are none.
fn gait_set(row: &SweepRow) -> String {
    if row.gaits.is_empty() {
        return "none".into();
    }
    let mut names: Vec<&str> = row.gaits.iter().map(|g| g.name()).collect();
    names.sort_unstable();
    names.join("+")
}

/// The longest maintained episode of each gait in a row, as `walk 4950 s`.
fn longest(row: &SweepRow) -> String {
    let parts: Vec<String> = Gait::ALL
        .iter()
        .filter_map(|g| row.episodes.get(g).map(|s| (g, s)))
        .map(|(g, s)| format!("{} {:.0} s/{}", g.name(), s.longest_s, s.longest_cycles))
        .collect();
    if parts.is_empty() {
        "-".into()
    } else {
        parts.join(", ")
    }
}

/// One θ' under every refinement.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// The condition.
    pub theta_deg: f64,
    /// Its row under each refinement, in [`refinements`] order.
    pub rows: Vec<SweepRow>,
}

impl Comparison {
    /// Do all refinements maintain the same set of gaits (including "none")?
    pub fn agrees(&self) -> bool {
        self.rows
            .windows(2)
            .all(|w| gait_set(&w[0]) == gait_set(&w[1]))
    }
}

/// Pairs up the refinements' tables by θ' (each sorted, same plan). Conditions missing from any
/// table are left out: a sweep that did not finish compares only what it has.
pub fn compare(tables: &[Vec<SweepRow>]) -> Vec<Comparison> {
    let Some(first) = tables.first() else {
        return Vec::new();
    };
    first
        .iter()
        .filter_map(|row| {
            let rows: Option<Vec<SweepRow>> = tables
                .iter()
                .map(|t| t.iter().find(|r| r.key() == row.key()).cloned())
                .collect();
            rows.map(|rows| Comparison {
                theta_deg: row.theta_deg,
                rows,
            })
        })
        .collect()
}

/// The table `quadgait convergence` prints and writes: one line per θ', each refinement's
/// maintained gaits and longest episodes, whether they agree; a last line with the count.
pub fn report_lines(refinements: &[Refinement], comparisons: &[Comparison]) -> Vec<String> {
    let mut lines = vec![format!(
        "theta_deg | {} | same",
        refinements
            .iter()
            .map(|r| format!("{} ({})", r.name, r.describe))
            .collect::<Vec<_>>()
            .join(" | ")
    )];
    for c in comparisons {
        let cells: Vec<String> = c
            .rows
            .iter()
            .map(|r| {
                format!(
                    "{} [{}]{}",
                    gait_set(r),
                    longest(r),
                    if r.fell { " FELL" } else { "" }
                )
            })
            .collect();
        lines.push(format!(
            "{:.2} | {} | {}",
            c.theta_deg,
            cells.join(" | "),
            if c.agrees() { "yes" } else { "NO" }
        ));
    }
    let same = comparisons.iter().filter(|c| c.agrees()).count();
    lines.push(format!(
        "same maintained gaits in {same} of {} conditions",
        comparisons.len()
    ));
    lines
}

/// The gaits maintained in at least half of a condition's members: what an ensemble says the
/// condition does.
fn likely_gaits(row: &EnsembleRow) -> String {
    let names: Vec<&str> = Gait::ALL
        .iter()
        .filter(|g| row.odds(**g).maintained.p() >= 0.5)
        .map(|g| g.name())
        .collect();
    if names.is_empty() {
        "none".into()
    } else {
        names.join("+")
    }
}

/// An ensemble row as a report cell: each gait maintained in some member, with its probability
/// and 95 % interval.
fn odds_cell(row: &EnsembleRow) -> String {
    let parts: Vec<String> = Gait::ALL
        .iter()
        .map(|g| (g, row.odds(*g).maintained))
        .filter(|(_, m)| m.successes > 0)
        .map(|(g, m)| {
            let (lo, hi) = m.wilson_95();
            format!(
                "{} {}/{} [{lo:.2}, {hi:.2}]",
                g.name(),
                m.successes,
                m.trials
            )
        })
        .collect();
    if parts.is_empty() {
        "none".into()
    } else {
        parts.join(", ")
    }
}

/// `convergence --ensemble`: one line per θ' with each refinement's odds; a condition agrees
/// when the same gaits are likely (p ≥ 0.5) under every refinement. The last lines give the
/// count and, per gait, its worst-case probability over the refinements at each θ' where any
/// refinement maintains it: the score of issue 20's standard (the worst case, not the best run).
pub fn ensemble_report_lines(refinements: &[Refinement], tables: &[Vec<SweepRow>]) -> Vec<String> {
    let ensembles: Vec<Vec<EnsembleRow>> = tables.iter().map(|t| ensembles(t)).collect();
    let mut lines = vec![format!(
        "theta_deg | {} | same likely gaits",
        refinements
            .iter()
            .map(|r| format!("{} ({})", r.name, r.describe))
            .collect::<Vec<_>>()
            .join(" | ")
    )];
    let (mut same, mut compared) = (0, 0);
    let mut worst: Vec<String> = Vec::new();
    for row in ensembles.first().map_or(&[][..], Vec::as_slice) {
        let Some(rows) = ensembles
            .iter()
            .map(|t| t.iter().find(|r| r.theta_deg == row.theta_deg))
            .collect::<Option<Vec<&EnsembleRow>>>()
        else {
            continue;
        };
        compared += 1;
        let agrees = rows
            .windows(2)
            .all(|w| likely_gaits(w[0]) == likely_gaits(w[1]));
        same += usize::from(agrees);
        let cells: Vec<String> = rows.iter().map(|r| odds_cell(r)).collect();
        lines.push(format!(
            "{:.2} | {} | {}",
            row.theta_deg,
            cells.join(" | "),
            if agrees { "yes" } else { "NO" }
        ));
        for g in Gait::ALL {
            let ps: Vec<f64> = rows.iter().map(|r| r.odds(g).maintained.p()).collect();
            if ps.iter().any(|p| *p > 0.0) {
                let min = ps.iter().copied().fold(1.0, f64::min);
                worst.push(format!("{} {:.2} at {:.2}", g.name(), min, row.theta_deg));
            }
        }
    }
    lines.push(format!(
        "same likely gaits in {same} of {compared} conditions"
    ));
    if !worst.is_empty() {
        lines.push(format!(
            "worst-case probability over the refinements: {}",
            worst.join(", ")
        ));
    }
    lines
}
