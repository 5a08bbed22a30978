//! Statistics for a chaotic system (issue 20, item 5). One run per condition is one sample of
//! chaotic dynamics, so `sweep --ensemble K` runs each condition K times from tiny seeded
//! perturbations of the start (`controller.start_jitter_rad`, `controller.start_seed`: every
//! joint's start angle moved by a uniform draw in ±jitter) and reports each condition as the
//! probability of maintaining each gait, with a 95 % Wilson score interval, and the median and
//! maximum of its longest episodes.
//!
//! The members are ordinary sweep rows, the seed one more swept key, so resume, shards, merge
//! and provenance work on them unchanged; [`ensembles`] groups them back into conditions.

use std::collections::BTreeMap;

use crate::run::sweep::SweepRow;
use quadgait_core::analysis::Gait;

/// The config key that numbers an ensemble's members.
pub const SEED_KEY: &str = "controller.start_seed";

/// The config key of the start perturbation's amplitude.
pub const JITTER_KEY: &str = "controller.start_jitter_rad";

/// The start perturbation `sweep --ensemble` uses unless told otherwise: ±1e-4 rad on every
/// joint, 13 µm at the toe, far below anything the rule or the servos resolve.
pub const DEFAULT_JITTER_RAD: f64 = 1e-4;

/// z of a two-sided 95 % interval.
const Z_95: f64 = 1.959_963_985;

/// k successes in n trials.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Proportion {
    /// Trials with the outcome.
    pub successes: usize,
    /// Trials.
    pub trials: usize,
}

impl Proportion {
    /// k / n (0 for no trials).
    pub fn p(&self) -> f64 {
        self.successes as f64 / self.trials.max(1) as f64
    }

    /// The 95 % Wilson score interval of the probability: unlike p ± 1.96·√(p(1−p)/n) it stays
    /// inside [0, 1] and is not empty at k = 0 or k = n, which matters at ensembles of 5.
    pub fn wilson_95(&self) -> (f64, f64) {
        if self.trials == 0 {
            return (0.0, 1.0);
        }
        let n = self.trials as f64;
        let p = self.p();
        let z2 = Z_95 * Z_95;
        let denominator = 1.0 + z2 / n;
        let centre = (p + z2 / (2.0 * n)) / denominator;
        let half = Z_95 * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denominator;
        ((centre - half).max(0.0), (centre + half).min(1.0))
    }
}

/// One gait over an ensemble.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct GaitOdds {
    /// Members in which the gait was maintained.
    pub maintained: Proportion,
    /// Median over the members of the longest maintained episode (0 where none), seconds.
    pub median_longest_s: f64,
    /// The longest maintained episode of any member, seconds.
    pub max_longest_s: f64,
}

/// One condition over its ensemble.
#[derive(Clone, Debug, PartialEq)]
pub struct EnsembleRow {
    /// θ' of the condition.
    pub theta_deg: f64,
    /// The other swept values, the seed left out.
    pub params: Vec<(String, f64)>,
    /// Each gait's odds, in `Gait::ALL` order.
    pub gaits: [GaitOdds; 6],
    /// Members that fell.
    pub fell: Proportion,
    /// Members whose swings were all unloaded (the rule's premise held).
    pub swing_unloaded: Proportion,
}

impl EnsembleRow {
    /// The odds of `gait`.
    pub fn odds(&self, gait: Gait) -> GaitOdds {
        let i = Gait::ALL.iter().position(|g| *g == gait).unwrap_or(0);
        self.gaits[i]
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    match v.len() {
        0 => 0.0,
        n if n % 2 == 1 => v[m],
        _ => 0.5 * (v[m - 1] + v[m]),
    }
}

/// Groups sweep rows into their conditions (every swept value but [`SEED_KEY`]), in the rows'
/// order of first appearance.
pub fn ensembles(rows: &[SweepRow]) -> Vec<EnsembleRow> {
    let mut groups: BTreeMap<String, (usize, Vec<&SweepRow>)> = BTreeMap::new();
    for (i, row) in rows.iter().enumerate() {
        let params: Vec<(String, f64)> = condition_params(row);
        let key = crate::run::plan::condition_key(row.theta_deg, &params);
        groups.entry(key).or_insert((i, Vec::new())).1.push(row);
    }
    let mut out: Vec<(usize, EnsembleRow)> = groups
        .into_values()
        .map(|(first, members)| (first, summarise(&members)))
        .collect();
    out.sort_by_key(|(first, _)| *first);
    out.into_iter().map(|(_, row)| row).collect()
}

fn condition_params(row: &SweepRow) -> Vec<(String, f64)> {
    row.params
        .iter()
        .filter(|(k, _)| k != SEED_KEY)
        .cloned()
        .collect()
}

fn summarise(members: &[&SweepRow]) -> EnsembleRow {
    let trials = members.len();
    let count = |f: &dyn Fn(&SweepRow) -> bool| Proportion {
        successes: members.iter().filter(|r| f(r)).count(),
        trials,
    };
    let gaits = Gait::ALL.map(|g| {
        let longest: Vec<f64> = members
            .iter()
            .map(|r| r.episodes.get(&g).map_or(0.0, |s| s.longest_s))
            .collect();
        GaitOdds {
            maintained: count(&|r| r.episodes.contains_key(&g)),
            max_longest_s: longest.iter().copied().fold(0.0, f64::max),
            median_longest_s: median(longest),
        }
    });
    EnsembleRow {
        theta_deg: members[0].theta_deg,
        params: condition_params(members[0]),
        gaits,
        fell: count(&|r| r.fell),
        swing_unloaded: count(&|r| r.premise.is_some_and(|p| p.swing_unloaded())),
    }
}

/// The header of `ensemble.csv`.
pub fn header(param_keys: &[String]) -> Vec<String> {
    let mut h = vec!["theta_deg".to_owned()];
    h.extend(param_keys.iter().filter(|k| *k != SEED_KEY).cloned());
    h.push("members".into());
    for g in Gait::ALL {
        let n = g.name();
        h.extend([
            format!("p_{n}"),
            format!("p_{n}_lo95"),
            format!("p_{n}_hi95"),
            format!("median_longest_{n}_s"),
            format!("max_longest_{n}_s"),
        ]);
    }
    h.extend(["p_fell".into(), "p_swing_unloaded".into()]);
    h
}

impl EnsembleRow {
    /// The row's cells, in [`header`] order.
    pub fn to_record(&self) -> Vec<String> {
        let mut r = vec![format!("{}", self.theta_deg)];
        r.extend(self.params.iter().map(|(_, v)| format!("{v}")));
        r.push(self.fell.trials.to_string());
        for odds in &self.gaits {
            let (lo, hi) = odds.maintained.wilson_95();
            r.extend([
                format!("{:.4}", odds.maintained.p()),
                format!("{lo:.4}"),
                format!("{hi:.4}"),
                format!("{:.2}", odds.median_longest_s),
                format!("{:.2}", odds.max_longest_s),
            ]);
        }
        r.push(format!("{:.4}", self.fell.p()));
        r.push(format!("{:.4}", self.swing_unloaded.p()));
        r
    }

    /// "θ' 0.60: walk 0.60 [0.23, 0.88] (longest median 412 s, max 1207 s); fell 0/5;
    /// swing unloaded 0/5".
    pub fn describe(&self) -> String {
        let mut parts = Vec::new();
        for (g, odds) in Gait::ALL.iter().zip(&self.gaits) {
            if odds.maintained.successes == 0 {
                continue;
            }
            let (lo, hi) = odds.maintained.wilson_95();
            parts.push(format!(
                "{} {:.2} [{lo:.2}, {hi:.2}] (longest median {:.0} s, max {:.0} s)",
                g.name(),
                odds.maintained.p(),
                odds.median_longest_s,
                odds.max_longest_s
            ));
        }
        if parts.is_empty() {
            parts.push("no gait maintained".into());
        }
        let params: String = self
            .params
            .iter()
            .map(|(k, v)| format!(", {k} {v}"))
            .collect();
        format!(
            "theta' {:.2}{params}: {}; fell {}/{}; swing unloaded {}/{}",
            self.theta_deg,
            parts.join("; "),
            self.fell.successes,
            self.fell.trials,
            self.swing_unloaded.successes,
            self.swing_unloaded.trials
        )
    }
}
