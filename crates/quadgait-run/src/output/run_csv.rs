//! The run CSV: one row per 10 ms step (time, phases, phase differences, toe forces, the
//! instantaneous gait), streamed and flushed so an interrupted run keeps what it wrote, and read
//! back for `plot` and `summarize`.

use quadgait_core::model::input::Malformed;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use super::OutputError;
use quadgait_core::analysis::{
    Cycle, DEFAULT_TOLERANCE_RAD, Episode, GaitAnalyzer, classify, gait_name, phase_differences,
};
use quadgait_core::controller::Phase;
use quadgait_core::sim::StepSample;

/// The run CSV's header, in the column order of the issue/README.
pub const RUN_CSV_HEADER: [&str; 13] = [
    "t_s", "phase_lf", "phase_lh", "phase_rf", "phase_rh", "dphi_lh", "dphi_rf", "dphi_rh", "n_lf",
    "n_lh", "n_rf", "n_rh", "gait",
];

/// Optional columns after [`RUN_CSV_HEADER`]: the body's pose, so a run CSV alone gives the
/// speed and the fall of `quadgait summarize`. `quadgait run` does not write them (its summary
/// has them already); `tools/mujoco_check.py` does. Body origin in metres, the cosine of its tilt
/// (1 = level), and its heading (the forward axis projected on the floor), radians from +x.
pub const RUN_CSV_POSE_COLUMNS: [&str; 5] = [
    "body_x_m",
    "body_y_m",
    "body_z_m",
    "body_up_z",
    "heading_rad",
];

/// The outside force on the robot during each step (a push, the app's drag spring; zero
/// otherwise), newtons, world axes: written by `quadgait run` and the app's export after
/// [`RUN_CSV_HEADER`], and read back by `plot` to mark pushes.
pub const RUN_CSV_FORCE_COLUMNS: [&str; 3] = ["ext_fx_n", "ext_fy_n", "ext_fz_n"];

/// The header [`RunCsvWriter`] writes: [`RUN_CSV_HEADER`] then [`RUN_CSV_FORCE_COLUMNS`].
pub fn run_csv_columns() -> Vec<&'static str> {
    RUN_CSV_HEADER
        .iter()
        .chain(&RUN_CSV_FORCE_COLUMNS)
        .copied()
        .collect()
}

/// Flush at least this often (rows), so a killed run loses at most this many steps (1 s).
pub const FLUSH_EVERY_ROWS: u64 = 100;

/// Streams one row per step to a CSV file.
pub struct RunCsvWriter {
    path: PathBuf,
    /// Rows go in whole (one `write_all` of a line each), so every write the buffer passes to the
    /// file ends at a row boundary: a killed run leaves whole rows only. `None` once a write
    /// failed: the buffer is then dropped unwritten and the file cut back to whole rows.
    out: Option<BufWriter<File>>,
    /// Bytes in the file at the last successful flush: whole rows.
    flushed_bytes: u64,
    /// Bytes of whole rows written since.
    pending_bytes: u64,
    /// Rows known to be in the file.
    flushed_rows: u64,
    /// Why the first failed write failed, repeated by every later call.
    first_failure: Option<String>,
    rows: u64,
    tolerance_rad: f64,
}

impl RunCsvWriter {
    /// Creates (truncates) `path` and writes the header. The `gait` column classifies each row's
    /// instantaneous phase differences with `tolerance_rad`.
    pub fn create(path: &Path, tolerance_rad: f64) -> Result<Self, OutputError> {
        let io = |source| OutputError::Io {
            path: path.to_owned(),
            source,
        };
        // Never through a link, into a device, a FIFO or a folder (the app's export names its
        // file itself, so this is its output policy too).
        super::ensure_replaceable(path).map_err(io)?;
        // And not through a link or into a FIFO planted since that check.
        let file = super::create_no_follow(path).map_err(io)?;
        let mut w = RunCsvWriter {
            path: path.to_owned(),
            out: Some(BufWriter::new(file)),
            flushed_bytes: 0,
            pending_bytes: 0,
            flushed_rows: 0,
            first_failure: None,
            rows: 0,
            tolerance_rad,
        };
        w.write_line(format!("{}\n", run_csv_columns().join(",")))?;
        Ok(w)
    }

    /// Appends one sample's row.
    pub fn write(&mut self, s: &StepSample) -> Result<(), OutputError> {
        let dphi = phase_differences(s.phases);
        let mut row: Vec<String> = Vec::with_capacity(16);
        row.push(format!("{:.2}", s.t_s));
        row.extend(s.phases.iter().map(|p| format!("{:.6}", p.rad())));
        row.extend(dphi.iter().map(|d| format!("{d:.6}")));
        row.extend(s.normal_forces_n.iter().map(|n| format!("{n:.4}")));
        row.push(gait_name(classify(dphi, self.tolerance_rad)).to_owned());
        row.extend(s.external_force_n.to_array().map(|f| format!("{f:.4}")));
        let mut line = row.join(",");
        line.push('\n');
        self.write_line(line)?;
        self.rows += 1;
        if self.rows.is_multiple_of(FLUSH_EVERY_ROWS) {
            self.flush()?;
        }
        Ok(())
    }

    fn write_line(&mut self, line: String) -> Result<(), OutputError> {
        let written = match &mut self.out {
            Some(out) => out.write_all(line.as_bytes()),
            None => Err(self.earlier_failure()),
        };
        match written {
            Ok(()) => {
                self.pending_bytes += line.len() as u64;
                Ok(())
            }
            Err(e) => Err(self.failed(e)),
        }
    }

    /// Pushes everything written so far to the file.
    pub fn flush(&mut self) -> Result<(), OutputError> {
        let flushed = match &mut self.out {
            Some(out) => out.flush(),
            None => Err(self.earlier_failure()),
        };
        match flushed {
            Ok(()) => {
                self.flushed_bytes += std::mem::take(&mut self.pending_bytes);
                self.flushed_rows = self.rows;
                Ok(())
            }
            Err(e) => Err(self.failed(e)),
        }
    }

    /// Rows written.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    fn earlier_failure(&self) -> std::io::Error {
        let why = self
            .first_failure
            .as_deref()
            .unwrap_or("an earlier write failed");
        std::io::Error::other(why.to_owned())
    }

    /// What a failed writer left, in words for its error: the whole rows it kept, or nothing.
    fn kept(&self) -> String {
        if self.flushed_rows == 0 {
            "the file was removed: it held no whole row".into()
        } else {
            format!("the file keeps its first {} whole rows", self.flushed_rows)
        }
    }

    /// Whether the file was removed after a failed write (no whole row to keep).
    pub fn removed(&self) -> bool {
        self.first_failure.is_some() && self.flushed_rows == 0
    }

    /// After a failed write (a full disk): drops the buffer unwritten and cuts the file back to
    /// the rows known whole, so no row is left half written; a file without even its header
    /// whole is removed (nothing was computed that it could keep).
    fn failed(&mut self, source: std::io::Error) -> OutputError {
        if self.first_failure.is_none() {
            self.first_failure = Some(format!("{source}; {}", self.kept()));
        }
        let source = std::io::Error::new(
            source.kind(),
            self.first_failure.clone().unwrap_or_default(),
        );
        if let Some(out) = self.out.take() {
            let (file, _unwritten) = out.into_parts();
            // A header without rows is a CSV every reader refuses: nothing to keep.
            if self.flushed_rows == 0 {
                drop(file);
                let _ = std::fs::remove_file(&self.path);
            } else {
                let _ = file.set_len(self.flushed_bytes);
            }
        }
        OutputError::Io {
            path: self.path.clone(),
            source,
        }
    }
}

impl Drop for RunCsvWriter {
    fn drop(&mut self) {
        // Keep what was computed even when the run ends in an error.
        if self.out.is_some() {
            let _ = self.flush();
        }
    }
}

/// One run read back from its CSV, ready to chart: per step the time, the phase differences of
/// LH, RF, RH behind LF and which legs stand, and the maintained gait episodes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunTrace {
    /// Time of each step, s.
    pub t_s: Vec<f64>,
    /// Δφ of LH, RF, RH behind LF at each step, radians in [0, 2π).
    pub dphi: Vec<[f64; 3]>,
    /// Whether each toe (LF, LH, RF, RH) was in stance (force above the threshold) at each step.
    pub stance: Vec<[bool; 4]>,
    /// Whether each toe touched while its leg's phase was in swing (φ < π): the rule's premise
    /// broken at that step.
    pub swing_touch: Vec<[bool; 4]>,
    /// Maintained episodes (more than five LF cycles), in time order.
    pub episodes: Vec<Episode>,
    /// Every LF cycle, classified: the chart's gait band.
    pub cycles: Vec<Cycle>,
    /// Moments to mark with a vertical line and a label, e.g. where `run --change` moved θ'
    /// (the run CSV does not record the parameters, so the plot is told).
    pub marks: Vec<TimeMark>,
}

/// A labelled moment on a run chart.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeMark {
    /// When, seconds of simulated time.
    pub t_s: f64,
    /// What happened then.
    pub label: String,
}

/// Reads a run CSV (header [`RUN_CSV_HEADER`], as `quadgait run --out` writes it) into a
/// [`RunTrace`]: stance where a toe's force exceeds `contact_threshold_n`, and the episodes that a
/// [`GaitAnalyzer`] with the default 30° tolerance finds maintained in the rebuilt samples. A
/// malformed last line (a run killed mid-write) is skipped; one anywhere else is an error.
pub fn read_run_csv(path: &Path, contact_threshold_n: f64) -> Result<RunTrace, OutputError> {
    let mut analyzer = GaitAnalyzer::new(DEFAULT_TOLERANCE_RAD, contact_threshold_n);
    let mut trace = RunTrace::default();
    for_each_run_sample(path, |sample, dphi| {
        analyzer.push(sample);
        trace.t_s.push(sample.t_s);
        trace.dphi.push(dphi);
        let stance = sample.normal_forces_n.map(|n| n > contact_threshold_n);
        trace.stance.push(stance);
        trace.swing_touch.push(std::array::from_fn(|i| {
            stance[i] && sample.phases[i].is_swing()
        }));
    })?;
    trace.episodes = analyzer.maintained();
    trace.cycles = analyzer.cycles().to_vec();
    Ok(trace)
}

/// Which optional column groups a run CSV has after [`RUN_CSV_HEADER`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunCsvColumns {
    /// [`RUN_CSV_FORCE_COLUMNS`] (quadgait's own runs).
    pub force: bool,
    /// [`RUN_CSV_POSE_COLUMNS`] (`tools/mujoco_check.py`).
    pub pose: bool,
}

impl RunCsvColumns {
    /// Recognises a header: the base columns, then the force columns, then the pose columns,
    /// each group optional.
    fn of(header: &csv::StringRecord) -> Option<Self> {
        let mut rest: Vec<&str> = header.iter().collect();
        if rest.len() < RUN_CSV_HEADER.len() || rest[..RUN_CSV_HEADER.len()] != RUN_CSV_HEADER {
            return None;
        }
        rest.drain(..RUN_CSV_HEADER.len());
        let mut take = |group: &[&str]| {
            let found = rest.len() >= group.len() && rest[..group.len()] == *group;
            if found {
                rest.drain(..group.len());
            }
            found
        };
        let columns = RunCsvColumns {
            force: take(&RUN_CSV_FORCE_COLUMNS),
            pose: take(&RUN_CSV_POSE_COLUMNS),
        };
        rest.is_empty().then_some(columns)
    }

    fn count(self) -> usize {
        RUN_CSV_HEADER.len()
            + if self.force {
                RUN_CSV_FORCE_COLUMNS.len()
            } else {
                0
            }
            + if self.pose {
                RUN_CSV_POSE_COLUMNS.len()
            } else {
                0
            }
    }

    fn name(self, i: usize) -> &'static str {
        let force: &[&'static str] = if self.force {
            &RUN_CSV_FORCE_COLUMNS
        } else {
            &[]
        };
        RUN_CSV_HEADER
            .iter()
            .chain(force)
            .chain(RUN_CSV_POSE_COLUMNS.iter())
            .nth(i)
            .copied()
            .unwrap_or("?")
    }
}

/// Streams a run CSV's rows as [`StepSample`]s (with the row's Δφ) to `each`; the one reader
/// behind `plot` and `summarize`. The header is [`RUN_CSV_HEADER`], optionally followed by
/// [`RUN_CSV_FORCE_COLUMNS`] (quadgait's runs) and [`RUN_CSV_POSE_COLUMNS`] (written by
/// `tools/mujoco_check.py`); without the pose the samples' body stays at the origin, level,
/// heading +x. Returns which optional columns were there.
/// Every row must be whole and in the schema: a malformed or non-UTF-8 row, a time that goes
/// back, or a phase outside [0, 2π) is an error naming its line, never dropped. (Rows reach
/// the file whole, so a cut last line is damage, not an interrupted run.)
pub fn for_each_run_sample(
    path: &Path,
    mut each: impl FnMut(&StepSample, [f64; 3]),
) -> Result<RunCsvColumns, OutputError> {
    let err = |why: String| OutputError::Read {
        path: path.to_owned(),
        why,
    };
    let input =
        quadgait_core::model::input::open_input(path, quadgait_core::model::input::MAX_TABLE_BYTES)
            .map_err(|e| err(e.to_string()))?;
    let input = quadgait_core::model::input::LineBounded::new(
        input,
        quadgait_core::model::input::MAX_LINE_BYTES,
    );
    let mut rdr = csv::ReaderBuilder::new().flexible(true).from_reader(input);
    let header = rdr.headers().map_err(|e| err(e.to_string()))?;
    let Some(columns) = RunCsvColumns::of(header) else {
        return Err(err(format!(
            "header is not the run CSV's ({}, optionally then {}, then {})",
            RUN_CSV_HEADER.join(","),
            RUN_CSV_FORCE_COLUMNS.join(","),
            RUN_CSV_POSE_COLUMNS.join(",")
        )));
    };
    let mut rec = csv::StringRecord::new();
    let mut rows = 0_u64;
    let mut last_t_s = f64::NEG_INFINITY;
    loop {
        let line = rdr.position().line();
        match rdr.read_record(&mut rec) {
            Ok(false) => break,
            Ok(true) => {
                let line = rec.position().map_or(line, |p| p.line());
                let (sample, dphi) = parse_run_record(&rec, columns)
                    .map_err(|why| err(format!("line {line}: {why}")))?;
                // Written rounded to the CSV's precision, so equal is allowed; earlier is not.
                if sample.t_s < last_t_s {
                    return Err(err(format!(
                        "line {line}: t_s {} goes back in time (the row before: {last_t_s})",
                        sample.t_s
                    )));
                }
                last_t_s = sample.t_s;
                rows += 1;
                each(&sample, dphi);
            }
            Err(e) if e.is_io_error() => return Err(err(e.to_string())),
            Err(e) => return Err(err(format!("line {line}: {e}"))),
        }
    }
    // Every reader of a run CSV (plot, summarize, the app's import) refuses an empty one alike,
    // rather than report a run that never happened.
    if rows == 0 {
        return Err(err("no rows: a run CSV has one per step".into()));
    }
    Ok(columns)
}

fn parse_run_record(
    rec: &csv::StringRecord,
    columns: RunCsvColumns,
) -> Result<(StepSample, [f64; 3]), Malformed> {
    let count = columns.count();
    if rec.len() != count {
        return Err(Malformed(format!(
            "{} columns, expected {count}",
            rec.len()
        )));
    }
    // Every column but `gait` (the 13th) is a number.
    let mut v = Vec::with_capacity(count - 1);
    for i in (0..count).filter(|&i| i != 12) {
        let cell = rec.get(i).unwrap_or("");
        let x = cell
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| {
                Malformed(format!(
                    "{} '{cell}' is not a finite number",
                    columns.name(i)
                ))
            })?;
        // Phases and phase differences (columns 2-8) are angles in [0, 2π), written rounded.
        if (1..=7).contains(&i) && !(0.0..=std::f64::consts::TAU + 1e-3).contains(&x) {
            return Err(Malformed(format!(
                "{} {x} is not an angle in [0, 2π)",
                columns.name(i)
            )));
        }
        v.push(x);
    }
    let mut next = 12;
    let mut group = |n: usize| {
        next += n;
        &v[next - n..next]
    };
    let external_force_n = if columns.force {
        let f = group(3);
        glam::DVec3::new(f[0], f[1], f[2])
    } else {
        glam::DVec3::ZERO
    };
    let (position, up_z, heading) = if columns.pose {
        let p = group(5);
        (
            glam::DVec3::new(p[0], p[1], p[2]),
            p[3],
            glam::DVec2::new(p[4].cos(), p[4].sin()),
        )
    } else {
        (glam::DVec3::ZERO, 1.0, glam::DVec2::X)
    };
    let sample = StepSample {
        t_s: v[0],
        phases: [v[1], v[2], v[3], v[4]].map(Phase::wrap),
        normal_forces_n: [v[8], v[9], v[10], v[11]],
        body_position_m: position,
        body_up_z: up_z,
        body_heading_xy: heading,
        external_force_n,
        legs: None,
    };
    Ok((sample, [v[5], v[6], v[7]]))
}
