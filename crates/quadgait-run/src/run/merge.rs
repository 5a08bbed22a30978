//! Merging shard tables (`quadgait merge`): only tables whose sidecars record the same settings
//! join, and the merged table says which of the plan's conditions it still lacks.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use crate::run::provenance::Provenance;
use crate::run::sweep::{SweepAxis, SweepRow, conditions, merge_tables, write_table};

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

/// Why a merge wrote nothing.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// The inputs do not join: no sidecar, other settings, other columns, conflicting rows, an
    /// output that is an input.
    #[error("{0}")]
    Input(String),
    /// Writing the merged table or its sidecar failed.
    #[error("{0}")]
    Failed(String),
}

/// Merges `inputs` into `out` (and its sidecar). Every input needs a sidecar with the same
/// settings as the first (else the error names the file and the first difference); `out` may
/// not be one of the inputs.
pub fn merge_shards(inputs: &[PathBuf], out: &Path) -> Result<MergeOutcome, MergeError> {
    use MergeError::{Failed, Input};
    for input in inputs {
        if crate::output::same_file(input, out) {
            return Err(Input(format!(
                "--out {} is one of the inputs; write the merge to a new file",
                out.display()
            )));
        }
    }
    let mut first: Option<Provenance> = None;
    let mut notes = Vec::new();
    for input in inputs {
        if !input.exists() {
            return Err(Input(format!(
                "cannot read {}: no such file",
                input.display()
            )));
        }
        let p = Provenance::read_for(input)
            .map_err(|e| Input(e.to_string()))?
            .ok_or_else(|| {
                Input(format!(
                    "{} has no {}: cannot tell what made it, so it is not merged",
                    input.display(),
                    Provenance::sidecar_of(input).display()
                ))
            })?;
        match &first {
            None => first = Some(p),
            Some(f) => {
                if let Some(d) = p.first_difference(f) {
                    return Err(Input(format!(
                        "{} was made with other settings than {} ({})",
                        input.display(),
                        inputs[0].display(),
                        d.replace("now", "there").replace("in the table", "here")
                    )));
                }
                if let Some(d) = p.origin_difference(f) {
                    notes.push(format!("{}: {d}", input.display()));
                }
            }
        }
    }
    let provenance = first.ok_or_else(|| Input("no input tables".into()))?;
    let (header, rows) = merge_tables(inputs).map_err(Input)?;
    let have: BTreeSet<String> = rows.iter().map(SweepRow::key).collect();
    let planned = planned_keys(&provenance).map_err(Input)?;
    if let Some(stray) = have.iter().find(|k| !planned.contains(*k)) {
        return Err(Input(format!(
            "condition {stray} is not in the plan the inputs' sidecars record; it is not merged"
        )));
    }
    let missing = planned.into_iter().filter(|k| !have.contains(k)).collect();
    write_table(out, &header, &rows).map_err(Failed)?;
    provenance
        .write_for(out)
        .map_err(|e| Failed(e.to_string()))?;
    Ok(MergeOutcome {
        rows,
        missing,
        notes,
    })
}

/// The condition keys of the plan a sidecar records (`theta_deg` and `axes`).
fn planned_keys(p: &Provenance) -> Result<Vec<String>, String> {
    let bad = || "the sidecar's plan (theta_deg, axes) is unreadable".to_string();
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
