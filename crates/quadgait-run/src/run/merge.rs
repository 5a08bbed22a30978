//! Merging shard tables (`quadgait merge`): only tables whose sidecars record the same settings
//! join, and the merged table says which of the plan's conditions it still lacks.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use crate::output::OutputError;
use crate::run::provenance::{Provenance, ProvenanceError, SettingsDiff};
use crate::run::sweep::{
    SweepAxis, SweepFileError, SweepRow, condition_count, conditions, header, sort_rows,
    write_table_recorded,
};
use crate::run::table_read::{CutLastLine, read_table_file};
use quadgait_core::model::input::Malformed;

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
    /// The sidecars' plan has more conditions than any sweep may plan.
    #[error("the sidecar's plan: {0}")]
    PlanTooLarge(Malformed),
    /// A table's swept-key columns are not the axes its sidecar records.
    #[error(
        "{}: its columns sweep {} but its sidecar records the axes {}",
        .input.display(),
        keys(.columns),
        keys(.axes)
    )]
    OtherAxes {
        /// The table.
        input: PathBuf,
        /// The swept keys its columns name.
        columns: Vec<String>,
        /// The axes the sidecar records.
        axes: Vec<String>,
    },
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
    let (theta, axes) = plan_of(&provenance)?;
    let axis_keys: Vec<String> = axes.iter().map(|a| a.key.clone()).collect();
    let rows = merge_tables(inputs, &axis_keys)?;
    let have: BTreeSet<String> = rows.iter().map(SweepRow::key).collect();
    let planned: Vec<String> = conditions(&theta, &axes).iter().map(|c| c.key()).collect();
    let in_plan: BTreeSet<&String> = planned.iter().collect();
    if let Some(stray) = have.iter().find(|k| !in_plan.contains(k)) {
        return Err(MergeError::NotInPlan(stray.clone()));
    }
    // In the plan's order, so the first missing one named is the plan's first.
    let missing = planned.into_iter().filter(|k| !have.contains(k)).collect();
    // The canonical column order, whatever order the inputs' columns were in.
    write_table_recorded(out, &header(&axis_keys), &rows, &provenance)?;
    Ok(MergeOutcome {
        rows,
        missing,
        notes,
    })
}

/// Keys as a message lists them.
fn keys(k: &[String]) -> String {
    if k.is_empty() {
        "none".into()
    } else {
        k.join(", ")
    }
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

/// Merges tables whose swept-key columns are `axis_keys` (columns found by name, in any order):
/// union by condition, sorted. Conditions present in more than one input must agree (the runs
/// are deterministic), else it is an error; a table with a cut last line is refused.
pub fn merge_tables(inputs: &[PathBuf], axis_keys: &[String]) -> Result<Vec<SweepRow>, MergeError> {
    let mut by_key: BTreeMap<String, SweepRow> = BTreeMap::new();
    let mut premise: Option<bool> = None;
    for path in inputs {
        let table = read_table_file(path, CutLastLine::Refuse)?;
        if table.param_keys != axis_keys {
            return Err(MergeError::OtherAxes {
                input: path.clone(),
                columns: table.param_keys,
                axes: axis_keys.to_vec(),
            });
        }
        if *premise.get_or_insert(table.has_premise) != table.has_premise {
            return Err(MergeError::OtherColumns {
                input: path.clone(),
                first: inputs[0].clone(),
            });
        }
        for r in table.rows {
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
    if inputs.is_empty() {
        return Err(MergeError::NoInputs);
    }
    let mut rows: Vec<SweepRow> = by_key.into_values().collect();
    sort_rows(&mut rows);
    Ok(rows)
}

/// The plan a sidecar records (`theta_deg` and `axes`), checked against the condition cap
/// before anything is expanded.
fn plan_of(p: &Provenance) -> Result<(SweepAxis, Vec<SweepAxis>), MergeError> {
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
    condition_count(&theta, &axes).map_err(MergeError::PlanTooLarge)?;
    Ok((theta, axes))
}
