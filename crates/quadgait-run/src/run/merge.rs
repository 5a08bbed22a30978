//! Merging shard tables (`quadgait merge`): only tables whose sidecars record the same settings
//! join, and the merged table says which of the plan's conditions it still lacks.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use crate::output::OutputError;
use crate::run::provenance::{Provenance, ProvenanceError, SettingsDiff};
use crate::run::sweep::{
    SweepAxis, SweepFileError, SweepRow, conditions, read_table, sort_rows, write_table_recorded,
};

/// What a merge wrote.
#[derive(Debug)]
pub struct MergeOutcome {
    /// The merged rows, sorted.
    pub rows: Vec<SweepRow>,
    /// Keys of the plan's conditions that no input holds (a shard not run or not finished).
    pub missing: Vec<String>,
    /// Notes on the inputs (a different build wrote one).
    pub notes: Vec<String>,
}

/// Why a merge wrote nothing. [`MergeError::is_input`] tells the input's fault from the run's.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// `--out` is one of the inputs.
    #[error("--out {} is one of the inputs; write the merge to a new file", .0.display())]
    OutIsInput(PathBuf),
    /// An input does not exist.
    #[error("cannot read {}: no such file", .0.display())]
    NoSuchInput(PathBuf),
    /// An input has no sidecar.
    #[error(
        "{} has no {}: cannot tell what made it, so it is not merged",
        .0.display(),
        Provenance::sidecar_of(.0).display()
    )]
    NoSidecar(PathBuf),
    /// An input was made with other settings than the first.
    #[error(
        "{} was made with other settings than {} ({})",
        .input.display(),
        .first.display(),
        .diff.worded("there", "here")
    )]
    OtherSettings {
        /// The input.
        input: PathBuf,
        /// The first input.
        first: PathBuf,
        /// The first setting in which they differ (ours: `input`'s).
        diff: Box<SettingsDiff>,
    },
    /// An input has other columns than the first.
    #[error("{} has different columns from {}", .input.display(), .first.display())]
    OtherColumns {
        /// The input.
        input: PathBuf,
        /// The first input.
        first: PathBuf,
    },
    /// Two inputs hold different rows for one condition.
    #[error("condition {key} differs between inputs ({})", .input.display())]
    ConflictingRows {
        /// The condition.
        key: String,
        /// The input where the second row was found.
        input: PathBuf,
    },
    /// A row's condition is not in the plan the sidecars record.
    #[error("condition {0} is not in the plan the inputs' sidecars record; it is not merged")]
    NotInPlan(String),
    /// The sidecars' plan cannot be read.
    #[error("the sidecar's plan (theta_deg, axes) is unreadable")]
    PlanUnreadable,
    /// No input was given.
    #[error("no input tables")]
    NoInputs,
    /// An input table does not read.
    #[error(transparent)]
    Table(#[from] SweepFileError),
    /// A sidecar does not read, or the merged one cannot be written.
    #[error(transparent)]
    Sidecar(#[from] ProvenanceError),
    /// Writing the merged table failed.
    #[error(transparent)]
    Output(#[from] OutputError),
}

impl MergeError {
    /// Whether the inputs were wrong (they do not join) rather than the write failing.
    pub fn is_input(&self) -> bool {
        match self {
            MergeError::Sidecar(e) => !matches!(e, ProvenanceError::Write { .. }),
            MergeError::Output(e) => matches!(e, OutputError::Read { .. }),
            _ => true,
        }
    }
}

/// Merges `inputs` into `out` (and its sidecar). Every input needs a sidecar with the same
/// settings as the first (else the error names the file and the first difference); `out` may
/// not be one of the inputs.
pub fn merge_shards(inputs: &[PathBuf], out: &Path) -> Result<MergeOutcome, MergeError> {
    if inputs.iter().any(|i| crate::output::same_file(i, out)) {
        return Err(MergeError::OutIsInput(out.to_owned()));
    }
    let (provenance, notes) = joint_provenance(inputs)?;
    let (header, rows) = merge_tables(inputs)?;
    let have: BTreeSet<String> = rows.iter().map(SweepRow::key).collect();
    let planned = planned_keys(&provenance)?;
    if let Some(stray) = have.iter().find(|k| !planned.contains(*k)) {
        return Err(MergeError::NotInPlan(stray.clone()));
    }
    let missing = planned.into_iter().filter(|k| !have.contains(k)).collect();
    write_table_recorded(out, &header, &rows, &provenance)?;
    Ok(MergeOutcome {
        rows,
        missing,
        notes,
    })
}

/// The sidecar every input shares (the first's, the others checked against it), with notes on
/// what differs but does not matter (another build wrote one).
fn joint_provenance(inputs: &[PathBuf]) -> Result<(Provenance, Vec<String>), MergeError> {
    let mut first: Option<Provenance> = None;
    let mut notes = Vec::new();
    for input in inputs {
        if !input.exists() {
            return Err(MergeError::NoSuchInput(input.clone()));
        }
        let p = Provenance::read_for(input)?.ok_or_else(|| MergeError::NoSidecar(input.clone()))?;
        match &first {
            None => first = Some(p),
            Some(f) => {
                if let Some(diff) = p.first_difference(f) {
                    return Err(MergeError::OtherSettings {
                        input: input.clone(),
                        first: inputs[0].clone(),
                        diff: Box::new(diff),
                    });
                }
                if let Some(d) = p.origin_difference(f) {
                    notes.push(format!("{}: {d}", input.display()));
                }
            }
        }
    }
    Ok((first.ok_or(MergeError::NoInputs)?, notes))
}

/// Merges tables with the same header: union by condition, sorted. Conditions present in more
/// than one input must agree (the runs are deterministic), else it is an error.
pub fn merge_tables(inputs: &[PathBuf]) -> Result<(Vec<String>, Vec<SweepRow>), MergeError> {
    let mut header: Option<Vec<String>> = None;
    let mut by_key: BTreeMap<String, SweepRow> = BTreeMap::new();
    for path in inputs {
        let (h, rows) = read_table(path)?;
        match &header {
            None => header = Some(h),
            Some(h0) if *h0 != h => {
                return Err(MergeError::OtherColumns {
                    input: path.clone(),
                    first: inputs[0].clone(),
                });
            }
            Some(_) => {}
        }
        for r in rows {
            let k = r.key();
            if let Some(prev) = by_key.get(&k) {
                if *prev != r {
                    return Err(MergeError::ConflictingRows {
                        key: k,
                        input: path.clone(),
                    });
                }
                continue;
            }
            by_key.insert(k, r);
        }
    }
    let header = header.ok_or(MergeError::NoInputs)?;
    let mut rows: Vec<SweepRow> = by_key.into_values().collect();
    sort_rows(&mut rows);
    Ok((header, rows))
}

/// The condition keys of the plan a sidecar records (`theta_deg` and `axes`).
fn planned_keys(p: &Provenance) -> Result<Vec<String>, MergeError> {
    let bad = || MergeError::PlanUnreadable;
    let values = |v: &toml::Value| -> Option<Vec<f64>> {
        v.as_array()?
            .iter()
            .map(|x| x.as_float().or_else(|| x.as_integer().map(|i| i as f64)))
            .collect()
    };
    let theta = SweepAxis {
        key: "theta_deg".into(),
        values: p
            .settings
            .get("theta_deg")
            .and_then(values)
            .ok_or_else(bad)?,
    };
    let mut axes = Vec::new();
    for a in p
        .settings
        .get("axes")
        .and_then(|a| a.as_array())
        .ok_or_else(bad)?
    {
        axes.push(SweepAxis {
            key: a
                .get("key")
                .and_then(|k| k.as_str())
                .ok_or_else(bad)?
                .to_owned(),
            values: a.get("values").and_then(values).ok_or_else(bad)?,
        });
    }
    Ok(conditions(&theta, &axes).iter().map(|c| c.key()).collect())
}
