//! Reading a file given as input — a robot config, a sweep table, a sidecar, a run CSV — the one
//! way every reader does: a regular file (not a device, FIFO or directory, which could be
//! endless), under a stated size, read no further than that size. A wrong path such as
//! `/dev/zero` is then one clear error instead of memory growing until the process is killed.

use std::fs::File;
use std::io::{self, Read};
use std::path::Path;

/// Largest robot config or provenance sidecar read (a config is a few kilobytes).
pub const MAX_CONFIG_BYTES: u64 = 1 << 20;

/// Largest table read: a sweep table, or a run CSV (a 5000 s run is about 80 MB).
pub const MAX_TABLE_BYTES: u64 = 4 << 30;

fn refused(why: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, why)
}

/// Opens `path` for reading if it is a regular file of at most `max_bytes`; the reader stops at
/// that size even if the file grows meanwhile.
pub fn open_input(path: &Path, max_bytes: u64) -> io::Result<io::Take<File>> {
    let file = open_without_blocking(path)?;
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(refused("not a regular file".into()));
    }
    if meta.len() > max_bytes {
        return Err(refused(format!(
            "{} bytes, more than the {} MB an input may have",
            meta.len(),
            max_bytes >> 20
        )));
    }
    Ok(file.take(max_bytes))
}

/// Opens `path` read-only without waiting on it: a FIFO with no writer would block `open(2)`
/// forever, so the open is non-blocking and the caller checks the opened descriptor's type
/// (`fstat`) before reading. On a regular file the flag changes nothing.
pub fn open_without_blocking(path: &Path) -> io::Result<File> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY);
    }
    options.open(path)
}

/// The whole of `path` as UTF-8 text, read through [`open_input`].
pub fn read_input_text(path: &Path, max_bytes: u64) -> io::Result<String> {
    #[cfg(target_arch = "wasm32")]
    if let Some(bytes) = super::assets::embedded(path) {
        return String::from_utf8(bytes.to_vec()).map_err(|e| refused(e.to_string()));
    }
    let mut text = String::new();
    open_input(path, max_bytes)?.read_to_string(&mut text)?;
    Ok(text)
}

/// A TOML parse error as one line: where (line, and the `[section]` it is in) and what, without
/// the multi-line snippet and caret of its `Display`.
pub fn toml_error_line(text: &str, e: &toml::de::Error) -> String {
    format!(
        "{}{}",
        where_in(text, e.span()),
        cut_for_error(&e.message().replace('\n', " "), 300)
    )
}

/// "line 12, column 5 (in [servo]): " for a byte range of `text`, or nothing where there is
/// none.
fn where_in(text: &str, span: Option<std::ops::Range<usize>>) -> String {
    let Some(span) = span else {
        return String::new();
    };
    let before = text.get(..span.start).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().unwrap_or("").chars().count() + 1;
    let section = before
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('[') && l.ends_with(']'));
    match section {
        Some(s) => format!(
            "line {line}, column {column} (in {}): ",
            cut_for_error(s, 60)
        ),
        None => format!("line {line}, column {column}: "),
    }
}

/// Text the user gave — a flag's value, a `KEY=VALUE`, a `--push` or `--change` spec, a row of a
/// file read as input — that does not say what it must: always the input's fault (exit 2 in
/// the CLI), with the one line that says what was expected.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct Malformed(pub String);

impl Malformed {
    /// The error `why` describes.
    pub fn new(why: impl Into<String>) -> Self {
        Malformed(why.into())
    }
}

/// A value outside the range in which it is meaningful (a gait rule's parameter): the input's
/// fault, naming the value, its range and where the range comes from.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{param} = {} {unit} must be in {range} ({basis})", show_number(*.value))]
pub struct OutOfRange {
    /// The parameter, as typed (`theta_deg`).
    pub param: &'static str,
    /// The refused value.
    pub value: f64,
    /// Its unit.
    pub unit: &'static str,
    /// The accepted range as text: "(0, 30]".
    pub range: String,
    /// Where the range comes from.
    pub basis: &'static str,
}

/// A number as a person reads it: plain where that is short, else in exponent form (1e308,
/// not three hundred digits).
pub fn show_number(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && a.is_finite() && !(1e-4..1e6).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Longest line a table or run CSV may have (a sweep row is about 1 KB): a file that is one
/// endless line (a device's zeros, NUL bytes) is refused at this length instead of being held
/// whole in memory as one field.
pub const MAX_LINE_BYTES: usize = 1 << 16;

/// A reader that fails once a line grows past `max_bytes` without a newline, naming the line:
/// what bounds a CSV reader's memory by the line, not by the file.
#[derive(Debug)]
pub struct LineBounded<R> {
    inner: R,
    max_bytes: usize,
    line: usize,
    line_bytes: usize,
}

impl<R: Read> LineBounded<R> {
    /// `inner`, its lines bounded to `max_bytes`.
    pub fn new(inner: R, max_bytes: usize) -> Self {
        LineBounded {
            inner,
            max_bytes,
            line: 1,
            line_bytes: 0,
        }
    }
}

impl<R: Read> Read for LineBounded<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        for &b in &buf[..n] {
            if b == b'\n' {
                self.line += 1;
                self.line_bytes = 0;
            } else {
                self.line_bytes += 1;
                if self.line_bytes > self.max_bytes {
                    return Err(refused(format!(
                        "line {} is longer than {} KB: not a CSV file quadgait reads",
                        self.line,
                        self.max_bytes >> 10
                    )));
                }
            }
        }
        Ok(n)
    }
}

/// `text` cut to a readable length for an error line: its start and end around the count of
/// bytes left out (an error echoing a 900 KB value says so in one line).
pub fn cut_for_error(text: &str, max_chars: usize) -> String {
    let chars = text.chars().count();
    if chars <= max_chars {
        return text.to_owned();
    }
    let half = max_chars / 2;
    let head: String = text.chars().take(half).collect();
    let tail: String = text.chars().skip(chars - half).collect();
    let left_out = text.len() - head.len() - tail.len();
    format!("{head}…[{left_out} bytes left out]…{tail}")
}
