//! The strict reader of sweep tables (`sweep.csv`, shards, `summarize --out`): columns are found
//! by their header name, so a table whose columns were reordered reads as the same rows; every
//! cell is checked against its column's domain (a count is a whole number ≥ 0, a fraction is in
//! [0, 1], a flag is 0 or 1, a measurement is a finite number; nothing is NaN), and a missing,
//! extra, empty or out-of-domain cell is an error naming the file, the line and the column. No
//! row is dropped or rewritten silently; only a last line without its newline (a sweep killed
//! mid-write) is dropped, where the caller says so (a resume reruns it).

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::io::{Read, Seek, SeekFrom};
use std::path::Path;

use quadgait_core::analysis::Gait;
use quadgait_core::model::input::{
    LineBounded, MAX_LINE_BYTES, MAX_TABLE_BYTES, Malformed, cut_for_error, open_input,
};

use crate::run::premise_columns::{premise_from_cells, premise_header};
use crate::run::sweep::{GaitStats, SweepFileError, SweepRow};

/// What to do with a last line that has no newline: rows reach the file whole, newline last,
/// so such a line was cut off mid-write.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CutLastLine {
    /// Drop it: the sweep's resume, which reruns the condition.
    Drop,
    /// Refuse the table, naming the line: `merge`, which would otherwise call the condition
    /// missing.
    Refuse,
}

/// A sweep table as read: its header as in the file, its swept keys (the columns that are not
/// a sweep table's own, in file order), whether it has the premise columns, and its rows.
#[derive(Clone, Debug)]
pub struct TableFile {
    /// The header, in the file's order.
    pub header: Vec<String>,
    /// The swept keys' columns, in the file's order.
    pub param_keys: Vec<String>,
    /// Whether the premise columns are there (a table from before them has none).
    pub has_premise: bool,
    /// The rows, in the file's order.
    pub rows: Vec<SweepRow>,
}

/// What a column's cells may hold.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Domain {
    /// Any finite number.
    Number,
    /// A finite number ≥ 0.
    NonNegative,
    /// A number in [0, 1].
    Fraction,
    /// A whole number ≥ 0.
    Count,
    /// 0 or 1.
    Flag,
}

impl Domain {
    fn check(self, text: &str) -> Result<f64, String> {
        let bad = |what: &str| format!("'{}' is not {what}", cut_for_error(text, 40));
        if self == Domain::Count || self == Domain::Flag {
            let n: u64 = text
                .parse()
                .ok()
                .filter(|_| text.bytes().all(|b| b.is_ascii_digit()))
                .ok_or_else(|| {
                    bad(if self == Domain::Flag {
                        "0 or 1"
                    } else {
                        "a whole number >= 0"
                    })
                })?;
            if self == Domain::Flag && n > 1 {
                return Err(bad("0 or 1"));
            }
            return Ok(n as f64);
        }
        let v: f64 = text
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| bad("a finite number"))?;
        match self {
            Domain::NonNegative if v < 0.0 => Err(bad("a number >= 0")),
            Domain::Fraction if !(0.0..=1.0).contains(&v) => Err(bad("a fraction in [0, 1]")),
            _ => Ok(v),
        }
    }
}

/// The domain of a premise column, by its name.
fn premise_domain(name: &str) -> (Domain, bool) {
    let optional = true;
    if name.starts_with("swing_n_") {
        (Domain::NonNegative, !optional)
    } else if name.starts_with("mid_swing_clear_mm_") || name == "cost_of_transport" {
        (Domain::Number, optional)
    } else if name == "stance_slip_m_s" || name == "servo_power_w" {
        (Domain::NonNegative, optional)
    } else if name == "swing_unloaded" {
        (Domain::Flag, !optional)
    } else {
        (Domain::Fraction, !optional)
    }
}

/// Every column a sweep table has of its own (not a swept key), premise columns aside.
fn own_columns() -> Vec<String> {
    crate::run::sweep::header(&[])
        .into_iter()
        .filter(|c| !premise_header().contains(c))
        .collect()
}

/// Reads a sweep table strictly (see the module's doc).
pub fn read_table_file(path: &Path, cut: CutLastLine) -> Result<TableFile, SweepFileError> {
    let file_err = |why: String| SweepFileError::Read {
        path: path.to_owned(),
        why,
    };
    let cell_err = |line: u64, column: &str, why: String| SweepFileError::Cell {
        path: path.to_owned(),
        line,
        column: cut_for_error(column, 60),
        why,
    };
    let mut input = open_input(path, MAX_TABLE_BYTES).map_err(|e| file_err(e.to_string()))?;
    let ends_whole = ends_with_newline(input.get_mut()).map_err(|e| file_err(e.to_string()))?;
    let mut rdr = csv::ReaderBuilder::new()
        .flexible(true)
        .has_headers(false)
        .from_reader(LineBounded::new(input, MAX_LINE_BYTES));
    let mut records = rdr.byte_records();
    let header: Vec<String> = match records.next() {
        None => {
            return Err(file_err(
                "empty: a sweep table starts with its header".into(),
            ));
        }
        Some(rec) => text_cells(&rec.map_err(|e| file_err(e.to_string()))?)
            .map_err(|why| cell_err(1, "-", why))?,
    };
    let columns = Columns::of(&header).map_err(|(column, why)| cell_err(1, &column, why))?;
    let mut rows = Vec::new();
    let mut held: Option<(u64, csv::ByteRecord)> = None;
    for rec in records {
        let rec = rec.map_err(|e| file_err(e.to_string()))?;
        let line = rec.position().map_or(0, csv::Position::line);
        if let Some((l, r)) = held.replace((line, rec)) {
            rows.push(columns.row(&r).map_err(|(c, why)| cell_err(l, &c, why))?);
        }
    }
    if let Some((line, rec)) = held {
        match (ends_whole, cut) {
            (true, _) => rows.push(
                columns
                    .row(&rec)
                    .map_err(|(c, why)| cell_err(line, &c, why))?,
            ),
            (false, CutLastLine::Drop) => {}
            (false, CutLastLine::Refuse) => {
                return Err(cell_err(
                    line,
                    "-",
                    "the last line is cut off (no newline): a sweep still running or killed; \
                     resume it, or delete the line"
                        .into(),
                ));
            }
        }
    }
    Ok(TableFile {
        header,
        param_keys: columns.param_keys,
        has_premise: columns.has_premise,
        rows,
    })
}

/// One row's cells under `header`, read as the table reader reads a row.
pub fn row_from_cells(header: &[String], rec: &[String]) -> Result<SweepRow, Malformed> {
    let columns =
        Columns::of(header).map_err(|(c, why)| Malformed(format!("column {c}: {why}")))?;
    let rec = csv::ByteRecord::from(rec.to_vec());
    columns
        .row(&rec)
        .map_err(|(c, why)| Malformed(format!("column {c}: {why}")))
}

/// Whether the file's last byte is a newline (an empty file: yes), read from its end.
fn ends_with_newline(file: &mut std::fs::File) -> std::io::Result<bool> {
    let len = file.metadata()?.len();
    if len == 0 {
        return Ok(true);
    }
    file.seek(SeekFrom::Start(len - 1))?;
    let mut last = [0u8; 1];
    file.read_exact(&mut last)?;
    file.seek(SeekFrom::Start(0))?;
    Ok(last[0] == b'\n')
}

/// A record's cells as UTF-8 text.
fn text_cells(rec: &csv::ByteRecord) -> Result<Vec<String>, String> {
    rec.iter()
        .map(|c| {
            std::str::from_utf8(c)
                .map(str::to_owned)
                .map_err(|_| "not UTF-8 text".to_owned())
        })
        .collect()
}

/// A cell's problem: its column's name and what is wrong.
type CellError = (String, String);

/// How a row reads one optional cell (a column's name, its domain).
type OptionalCell<'a> = dyn Fn(&str, Domain) -> Result<Option<f64>, CellError> + 'a;

/// Where each column of a table is.
struct Columns {
    index: HashMap<String, usize>,
    width: usize,
    param_keys: Vec<String>,
    has_premise: bool,
}

impl Columns {
    /// The header's columns: each once, every own column there, the premise columns all or
    /// none; the rest are swept keys. An error names the column.
    fn of(header: &[String]) -> Result<Self, (String, String)> {
        let mut index = HashMap::new();
        for (i, name) in header.iter().enumerate() {
            if name.is_empty() {
                return Err((
                    format!("{}", i + 1),
                    "the header names no column here".into(),
                ));
            }
            if index.insert(name.clone(), i).is_some() {
                return Err((name.clone(), "the header names this column twice".into()));
            }
        }
        if let Some(missing) = own_columns().into_iter().find(|c| !index.contains_key(c)) {
            return Err((missing, "missing: not a sweep table's header".into()));
        }
        let premise = premise_header();
        let present = premise.iter().filter(|c| index.contains_key(*c)).count();
        if present != 0 && present != premise.len() {
            let missing = premise.iter().find(|c| !index.contains_key(*c));
            return Err((
                missing.cloned().unwrap_or_default(),
                "missing: the premise columns are all there or none".into(),
            ));
        }
        let known: BTreeSet<String> = own_columns().into_iter().chain(premise).collect();
        let param_keys = header
            .iter()
            .filter(|c| !known.contains(*c))
            .cloned()
            .collect();
        Ok(Columns {
            index,
            width: header.len(),
            param_keys,
            has_premise: present != 0,
        })
    }

    /// One row, every cell checked.
    fn row(&self, rec: &csv::ByteRecord) -> Result<SweepRow, (String, String)> {
        if rec.len() != self.width {
            return Err((
                "-".into(),
                format!("{} cells, the header has {}", rec.len(), self.width),
            ));
        }
        let cells = text_cells(rec).map_err(|why| ("-".to_owned(), why))?;
        let text = |name: &str| cells[self.index[name]].as_str();
        let value = |name: &str, d: Domain| -> Result<f64, (String, String)> {
            let t = text(name);
            if t.is_empty() {
                return Err((name.into(), "empty".into()));
            }
            d.check(t).map_err(|why| (name.to_owned(), why))
        };
        let optional = |name: &str, d: Domain| -> Result<Option<f64>, (String, String)> {
            if text(name).is_empty() {
                Ok(None)
            } else {
                value(name, d).map(Some)
            }
        };
        let mut params = Vec::new();
        for k in &self.param_keys {
            params.push((k.clone(), value(k, Domain::Number)?));
        }
        let episodes = self.episodes(&optional)?;
        let listed = gaits_listed(text("gaits")).map_err(|why| ("gaits".to_owned(), why))?;
        let held: Vec<Gait> = episodes.keys().copied().collect();
        if listed != held {
            return Err((
                "gaits".into(),
                format!(
                    "'{}' is not the gaits whose episode columns are filled ({})",
                    cut_for_error(text("gaits"), 40),
                    gait_names(&held)
                ),
            ));
        }
        let speed = optional("mean_speed_m_s", Domain::Number)?;
        let fell = optional("fell", Domain::Flag)?;
        if speed.is_some() != fell.is_some() {
            return Err((
                "fell".into(),
                "mean_speed_m_s and fell are both measured or both empty".into(),
            ));
        }
        let mut cycle_fraction = [0.0; 6];
        for (slot, g) in cycle_fraction.iter_mut().zip(Gait::ALL) {
            *slot = value(&format!("frac_{}", g.name()), Domain::Fraction)?;
        }
        let premise = if self.has_premise {
            for name in premise_header() {
                let (d, is_optional) = premise_domain(&name);
                if is_optional {
                    optional(&name, d)?;
                } else {
                    value(&name, d)?;
                }
            }
            premise_from_cells(|name| Some(text(name).to_owned()))
                .map_err(|e| ("-".to_owned(), e.to_string()))?
        } else {
            None
        };
        Ok(SweepRow {
            theta_deg: value("theta_deg", Domain::Number)?,
            params,
            omega0_deg_s: value("omega0_deg_s", Domain::Number)?,
            gaits: held,
            episodes,
            mean_speed_m_s: speed.unwrap_or(f64::NAN),
            fell: fell == Some(1.0),
            body_measured: speed.is_some(),
            lf_cycles: value("lf_cycles", Domain::Count)? as usize,
            cycle_fraction,
            premise,
        })
    }

    /// Each gait's first and longest episode: its three cells all filled or all empty.
    fn episodes(
        &self,
        optional: &OptionalCell<'_>,
    ) -> Result<BTreeMap<Gait, GaitStats>, CellError> {
        let mut episodes = BTreeMap::new();
        for g in Gait::ALL {
            let first = format!("first_{}_s", g.name());
            let cells = (
                optional(&first, Domain::NonNegative)?,
                optional(&format!("longest_{}_s", g.name()), Domain::NonNegative)?,
                optional(&format!("longest_{}_cycles", g.name()), Domain::Count)?,
            );
            match cells {
                (None, None, None) => {}
                (Some(first_s), Some(longest_s), Some(cycles)) => {
                    episodes.insert(
                        g,
                        GaitStats {
                            first_s,
                            longest_s,
                            longest_cycles: cycles as usize,
                        },
                    );
                }
                _ => {
                    return Err((
                        first,
                        format!(
                            "{}'s first, longest and cycles cells are all filled or all empty",
                            g.name()
                        ),
                    ));
                }
            }
        }
        Ok(episodes)
    }
}

/// The gaits a `gaits` cell names (`none`, or names joined by `;`), in [`Gait::ALL`] order.
fn gaits_listed(cell: &str) -> Result<Vec<Gait>, String> {
    if cell == "none" {
        return Ok(Vec::new());
    }
    let mut gaits = Vec::new();
    for name in cell.split(';') {
        let g = Gait::from_name(name)
            .filter(|g| g.name() == name)
            .ok_or_else(|| format!("'{}' is not a gait", cut_for_error(name, 40)))?;
        if gaits.contains(&g) {
            return Err(format!("'{name}' is listed twice"));
        }
        gaits.push(g);
    }
    gaits.sort();
    Ok(gaits)
}

fn gait_names(gaits: &[Gait]) -> String {
    if gaits.is_empty() {
        return "none".into();
    }
    gaits.iter().map(|g| g.name()).collect::<Vec<_>>().join(";")
}
