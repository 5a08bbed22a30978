//! Sweeps: many independent conditions (θ' like the paper's Fig. 12, or any config key in one or
//! two dimensions), one result row each, appended to `sweep.csv` as soon as a condition finishes,
//! so an interrupted sweep resumes where it stopped and shards merge into the same table.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::output::OutputError;
use crate::run::experiment::{ConditionResult, Ending};
use crate::run::premise_columns::{premise_cells, premise_header};
use quadgait_core::analysis::premise::Premise;
use quadgait_core::analysis::{Cycle, Gait};
use quadgait_core::model::input::Malformed;

pub use super::plan::{Condition, MAX_CONDITIONS, Shard, SweepAxis, condition_count, conditions};
use super::plan::{condition_key, num};

/// The result of one condition, as a row of `sweep.csv`.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepRow {
    /// θ' of the condition.
    pub theta_deg: f64,
    /// Values of the other swept keys, in axis order (empty for a θ'-only sweep).
    pub params: Vec<(String, f64)>,
    /// ω0 = θ'/T1, Fig. 12's x axis.
    pub omega0_deg_s: f64,
    /// Gaits maintained (> 5 LF cycles) at any time in the run.
    pub gaits: Vec<Gait>,
    /// Per gait: start of its first maintained episode and its longest maintained episode.
    pub episodes: BTreeMap<Gait, GaitStats>,
    /// Mean forward speed along the heading.
    pub mean_speed_m_s: f64,
    /// Did the robot tip over (or the simulation diverge)?
    pub fell: bool,
    /// Whether the body's pose was measured: false for a run CSV without pose columns read
    /// back (`summarize`), whose speed and fall are then unknown and written as empty cells.
    pub body_measured: bool,
    /// Complete LF cycles in the run.
    pub lf_cycles: usize,
    /// Fraction of those cycles classified as each gait (maintained or not), `Gait::ALL` order.
    pub cycle_fraction: [f64; 6],
    /// Whether the rule's premise held (swings in the air) and what the gait cost; `None` for a
    /// table written without those columns.
    pub premise: Option<Premise>,
}

/// First and longest maintained episode of one gait in one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaitStats {
    /// When its first maintained episode started.
    pub first_s: f64,
    /// Duration of its longest maintained episode.
    pub longest_s: f64,
    /// LF cycles of that longest episode.
    pub longest_cycles: usize,
}

impl SweepRow {
    /// Summarises a finished condition.
    pub fn from_result(
        theta_deg: f64,
        params: Vec<(String, f64)>,
        omega0_deg_s: f64,
        r: &ConditionResult,
    ) -> Self {
        let mut episodes: BTreeMap<Gait, GaitStats> = BTreeMap::new();
        for e in r.analyzer.maintained() {
            let s = episodes.entry(e.gait).or_insert(GaitStats {
                first_s: e.start_s,
                longest_s: 0.0,
                longest_cycles: 0,
            });
            if e.duration_s > s.longest_s {
                s.longest_s = e.duration_s;
                s.longest_cycles = e.cycles;
            }
        }
        let cycles = r.analyzer.cycles();
        let cycle_fraction = shares(cycles, 0.0);
        SweepRow {
            theta_deg,
            params,
            omega0_deg_s,
            gaits: episodes.keys().copied().collect(),
            episodes,
            mean_speed_m_s: r.analyzer.mean_speed_m_s(),
            fell: r.analyzer.fell() || matches!(r.ending, Ending::Diverged(_)),
            body_measured: true,
            lf_cycles: cycles.len(),
            cycle_fraction,
            premise: Some(r.premise()),
        }
    }

    /// The row with its `frac_*` shares counted over the LF cycles that start at or after
    /// `after_s` (0: every cycle, as [`SweepRow::from_result`] counts them).
    pub fn with_shares_after(mut self, after_s: f64, r: &ConditionResult) -> Self {
        if after_s > 0.0 {
            self.cycle_fraction = shares(r.analyzer.cycles(), after_s);
        }
        self
    }

    /// The longest maintained episode's gait (the "gait held" of a heat map).
    pub fn dominant(&self) -> Option<(Gait, GaitStats)> {
        self.episodes
            .iter()
            .max_by(|a, b| a.1.longest_s.total_cmp(&b.1.longest_s))
            .map(|(g, s)| (*g, *s))
    }
}

/// What a user reads first after a sweep: for each gait maintained anywhere in `rows`, in how
/// many conditions, over which ω0 (Fig. 12's x axis) and its longest episode; then the falls.
pub fn summary_lines(rows: &[SweepRow]) -> Vec<String> {
    let mut lines = Vec::new();
    for gait in Gait::ALL {
        let held: Vec<&SweepRow> = rows
            .iter()
            .filter(|r| r.episodes.contains_key(&gait))
            .collect();
        let mut omega0: Vec<f64> = held.iter().map(|r| r.omega0_deg_s).collect();
        omega0.sort_by(f64::total_cmp);
        let (Some(lo), Some(hi)) = (omega0.first(), omega0.last()) else {
            continue;
        };
        let m = omega0.len() / 2;
        let median = if omega0.len() % 2 == 1 {
            omega0[m]
        } else {
            0.5 * (omega0[m - 1] + omega0[m])
        };
        let longest = held
            .iter()
            .filter_map(|r| r.episodes.get(&gait))
            .map(|s| s.longest_cycles)
            .max()
            .unwrap_or(0);
        lines.push(format!(
            "{:<13} maintained in {} of {} conditions, ω0 {lo:.1}–{hi:.1} °/s (median {median:.1}), longest {longest} cycles",
            gait.name(),
            held.len(),
            rows.len(),
        ));
    }
    if lines.is_empty() {
        lines.push(format!(
            "no gait maintained in any of {} conditions",
            rows.len()
        ));
    }
    lines.push(format!(
        "fell: {} of {} conditions",
        rows.iter().filter(|r| r.fell).count(),
        rows.len()
    ));
    lines
}

/// Fraction of the cycles starting at or after `after_s` that are classified as each gait,
/// `Gait::ALL` order (all 0 where no cycle starts then).
fn shares(cycles: &[Cycle], after_s: f64) -> [f64; 6] {
    let counted: Vec<&Cycle> = cycles.iter().filter(|c| c.start_s >= after_s).collect();
    let n = counted.len().max(1) as f64;
    Gait::ALL.map(|g| counted.iter().filter(|c| c.gait == Some(g)).count() as f64 / n)
}

/// Header of `sweep.csv` for the given extra keys.
pub fn header(param_keys: &[String]) -> Vec<String> {
    let mut h = vec!["theta_deg".to_owned()];
    h.extend(param_keys.iter().cloned());
    h.push("omega0_deg_s".into());
    h.push("gaits".into());
    for g in Gait::ALL {
        h.push(format!("first_{}_s", g.name()));
        h.push(format!("longest_{}_s", g.name()));
        h.push(format!("longest_{}_cycles", g.name()));
    }
    h.push("mean_speed_m_s".into());
    h.push("fell".into());
    h.push("lf_cycles".into());
    for g in Gait::ALL {
        h.push(format!("frac_{}", g.name()));
    }
    h.extend(premise_header());
    h
}

impl SweepRow {
    /// The row's cells, in [`header`] order.
    pub fn to_record(&self) -> Vec<String> {
        let mut r = vec![num(self.theta_deg)];
        r.extend(self.params.iter().map(|(_, v)| num(*v)));
        r.push(format!("{:.3}", self.omega0_deg_s));
        let names: Vec<&str> = self.gaits.iter().map(|g| g.name()).collect();
        r.push(if names.is_empty() {
            "none".into()
        } else {
            names.join(";")
        });
        for g in Gait::ALL {
            match self.episodes.get(&g) {
                Some(s) => {
                    r.push(format!("{:.2}", s.first_s));
                    r.push(format!("{:.2}", s.longest_s));
                    r.push(s.longest_cycles.to_string());
                }
                None => r.extend(["".into(), "".into(), "".into()]),
            }
        }
        if self.body_measured {
            r.push(format!("{:.5}", self.mean_speed_m_s));
            r.push(if self.fell { "1" } else { "0" }.into());
        } else {
            r.extend([String::new(), String::new()]);
        }
        r.push(self.lf_cycles.to_string());
        r.extend(self.cycle_fraction.iter().map(|f| format!("{f:.4}")));
        // A row without premise statistics (read from an older table) keeps its cells empty.
        match &self.premise {
            Some(p) => r.extend(premise_cells(p)),
            None => r.extend(premise_header().iter().map(|_| String::new())),
        }
        r
    }

    /// Parses a row written by [`SweepRow::to_record`] under `header`, as the strict reader
    /// does ([`crate::run::table_read`]).
    pub fn from_record(header: &[String], rec: &[String]) -> Result<Self, Malformed> {
        crate::run::table_read::row_from_cells(header, rec)
    }

    /// The identity of the condition: θ' and every swept value, as written.
    pub fn key(&self) -> String {
        condition_key(self.theta_deg, &self.params)
    }
}

/// The extra parameter columns of a `sweep.csv` header (between `theta_deg` and `omega0_deg_s`).
pub fn param_keys_of(header: &[String]) -> Vec<String> {
    let end = header.iter().position(|h| h == "omega0_deg_s").unwrap_or(1);
    header
        .get(1..end)
        .map(<[String]>::to_vec)
        .unwrap_or_default()
}

/// Errors reading a sweep table: the input's fault (exit 2), each naming the file.
#[derive(Debug, thiserror::Error)]
pub enum SweepFileError {
    /// The file cannot be opened or read, or is no table at all.
    #[error("cannot read {path}: {why}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        why: String,
    },
    /// A header name or a cell is missing, extra, empty or outside its column's domain.
    #[error("{path}, line {line}, column {column}: {why}")]
    Cell {
        /// The file.
        path: PathBuf,
        /// The line, from 1 (the header).
        line: u64,
        /// The column's name (`-` for the whole line).
        column: String,
        /// What is wrong.
        why: String,
    },
}

/// Reads a `sweep.csv`: its header as in the file and its rows, by column name and strictly
/// ([`crate::run::table_read`]); a last line cut off mid-write is dropped (a resume reruns it).
pub fn read_table(path: &Path) -> Result<(Vec<String>, Vec<SweepRow>), SweepFileError> {
    use crate::run::table_read::{CutLastLine, read_table_file};
    let t = read_table_file(path, CutLastLine::Drop)?;
    Ok((t.header, t.rows))
}

/// Sort key of a row: θ' then each swept value (the generation order of [`conditions`]).
pub fn sort_rows(rows: &mut [SweepRow]) {
    rows.sort_by(|a, b| {
        let ka = std::iter::once(a.theta_deg).chain(a.params.iter().map(|p| p.1));
        let kb = std::iter::once(b.theta_deg).chain(b.params.iter().map(|p| p.1));
        ka.zip(kb)
            .map(|(x, y)| x.total_cmp(&y))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
}

/// Writes a whole table (header + sorted rows) atomically: to a temp file in the same folder,
/// then renamed over `path` — only over a regular file or a new path (never a link or a device);
/// the temp file is removed when any step fails.
pub fn write_table(path: &Path, header: &[String], rows: &[SweepRow]) -> Result<(), OutputError> {
    crate::output::write_text_atomic(path, &table_text(path, header, rows)?)
}

/// [`write_table`] with its sidecar: both written whole first, the sidecar put in place, then the
/// table ([`Provenance::write_with`]), so the table is never without the record of what made it.
pub fn write_table_recorded(
    path: &Path,
    header: &[String],
    rows: &[SweepRow],
    provenance: &crate::run::provenance::Provenance,
) -> Result<(), crate::run::provenance::ProvenanceError> {
    let text = table_text(path, header, rows).map_err(|e| {
        crate::run::provenance::ProvenanceError::Write {
            path: path.to_owned(),
            why: e.to_string(),
        }
    })?;
    provenance.write_with(path, &text)
}

/// A table's CSV text: header, then the rows as given.
fn table_text(path: &Path, header: &[String], rows: &[SweepRow]) -> Result<String, OutputError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let encoded = std::iter::once(header.to_vec())
        .chain(rows.iter().map(SweepRow::to_record))
        .try_for_each(|r| w.write_record(r))
        .map_err(std::io::Error::other)
        .and_then(|()| w.into_inner().map_err(std::io::Error::other))
        .and_then(|bytes| String::from_utf8(bytes).map_err(std::io::Error::other));
    encoded.map_err(|source| OutputError::Io {
        path: path.to_owned(),
        source,
    })
}

#[cfg(test)]
mod summary_tests {
    use super::{GaitStats, SweepRow, summary_lines};
    use quadgait_core::analysis::Gait;

    fn row(theta_deg: f64, held: &[(Gait, usize)], fell: bool) -> SweepRow {
        SweepRow {
            theta_deg,
            params: Vec::new(),
            omega0_deg_s: theta_deg / 0.02,
            gaits: held.iter().map(|h| h.0).collect(),
            episodes: held
                .iter()
                .map(|&(g, cycles)| {
                    let stats = GaitStats {
                        first_s: 10.0,
                        longest_s: cycles as f64,
                        longest_cycles: cycles,
                    };
                    (g, stats)
                })
                .collect(),
            mean_speed_m_s: 0.01,
            fell,
            body_measured: true,
            lf_cycles: 100,
            cycle_fraction: [0.0; 6],
            premise: None,
        }
    }

    #[test]
    fn the_summary_gives_each_gaits_conditions_range_median_and_longest_episode() {
        let rows = [
            row(0.3, &[(Gait::Walk, 40)], false),
            row(0.5, &[(Gait::Walk, 900)], false),
            row(0.7, &[], false),
            row(1.5, &[(Gait::Trot, 12), (Gait::Walk, 6)], false),
            row(1.6, &[(Gait::Trot, 20)], true),
        ];
        let lines = summary_lines(&rows);
        assert_eq!(
            lines,
            [
                "walk          maintained in 3 of 5 conditions, ω0 15.0–75.0 °/s (median 25.0), longest 900 cycles",
                "trot          maintained in 2 of 5 conditions, ω0 75.0–80.0 °/s (median 77.5), longest 20 cycles",
                "fell: 1 of 5 conditions",
            ]
        );
        assert_eq!(
            summary_lines(&rows[2..3]),
            [
                "no gait maintained in any of 1 conditions",
                "fell: 0 of 1 conditions"
            ]
        );
    }
}
