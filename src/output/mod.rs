//! Headless writers: the per-step run CSV, streamed and flushed so an interrupted run keeps what
//! it wrote.

pub mod charts;
pub mod mjcf;
pub mod urdf;

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::analysis::{classify, gait_name, phase_differences};
use crate::sim::StepSample;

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

/// Flush at least this often (rows), so a killed run loses at most this many steps (1 s).
pub const FLUSH_EVERY_ROWS: u64 = 100;

/// Errors writing output.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// Could not create or write the file.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

/// Streams one row per step to a CSV file.
pub struct RunCsvWriter {
    path: PathBuf,
    out: csv::Writer<BufWriter<File>>,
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
        let file = File::create(path).map_err(io)?;
        let mut out = csv::Writer::from_writer(BufWriter::new(file));
        out.write_record(RUN_CSV_HEADER)
            .map_err(|e| io(std::io::Error::other(e)))?;
        Ok(RunCsvWriter {
            path: path.to_owned(),
            out,
            rows: 0,
            tolerance_rad,
        })
    }

    /// Appends one sample's row.
    pub fn write(&mut self, s: &StepSample) -> Result<(), OutputError> {
        let dphi = phase_differences(s.phases);
        let mut row: Vec<String> = Vec::with_capacity(13);
        row.push(format!("{:.2}", s.t_s));
        row.extend(s.phases.iter().map(|p| format!("{:.6}", p.rad())));
        row.extend(dphi.iter().map(|d| format!("{d:.6}")));
        row.extend(s.normal_forces_n.iter().map(|n| format!("{n:.4}")));
        row.push(gait_name(classify(dphi, self.tolerance_rad)).to_owned());
        self.out
            .write_record(&row)
            .map_err(|e| self.io(std::io::Error::other(e)))?;
        self.rows += 1;
        if self.rows.is_multiple_of(FLUSH_EVERY_ROWS) {
            self.flush()?;
        }
        Ok(())
    }

    /// Pushes everything written so far to the file.
    pub fn flush(&mut self) -> Result<(), OutputError> {
        self.out.flush().map_err(|e| self.io(e))
    }

    /// Rows written.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    fn io(&self, source: std::io::Error) -> OutputError {
        OutputError::Io {
            path: self.path.clone(),
            source,
        }
    }
}

impl Drop for RunCsvWriter {
    fn drop(&mut self) {
        // Keep what was computed even when the run ends in an error.
        let _ = self.out.flush();
    }
}

/// Writes a whole text file (small outputs).
pub fn write_text(path: &Path, text: &str) -> Result<(), OutputError> {
    std::fs::File::create(path)
        .and_then(|mut f| f.write_all(text.as_bytes()))
        .map_err(|source| OutputError::Io {
            path: path.to_owned(),
            source,
        })
}
