//! Exit codes a script can rely on, decided in one place from the error's type:
//!
//! | code | meaning |
//! | --- | --- |
//! | 0 | done |
//! | 1 | the run itself failed: writing an output, a divergence, a held lock, a missing tool or GPU |
//! | 2 | the input was wrong: a flag, a config value, range, type or key, a plan, a file read as input (config, mesh, run CSV, table, sidecar), an output that would overwrite an input, a table made with other settings |
//! | 130 | interrupted (Ctrl-C, SIGTERM, SIGHUP), with what was computed kept |
//!
//! clap's own parse errors exit 2 as well.

use std::process::ExitCode;

use quadgait_core::controller::rule::OutOfRange;
use quadgait_core::model::input::{Malformed, cut_for_error};
use quadgait_core::model::{ConfigError, MeshError, RobotError};
use quadgait_run::charts::ChartError;
use quadgait_run::output::OutputError;
use quadgait_run::output::mjcf::ExportError;
use quadgait_run::output::policy::Refused;
use quadgait_run::run::merge::MergeError;
use quadgait_run::run::provenance::ProvenanceError;
use quadgait_run::run::sweep::SweepFileError;
use quadgait_run::run::sweep_run::SweepError;
use quadgait_run::run::table_lock::LockError;

/// The input was wrong (exit 2): an error found after parsing, in what the user typed or
/// configured.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Usage(pub String);

impl Usage {
    /// A usage error from any message.
    pub fn from_msg(why: impl Into<String>) -> anyhow::Error {
        Usage(why.into()).into()
    }
}

/// Whether an error is the input's fault (2) or the run's (1): the first cause in its chain that
/// says.
pub fn exit_code(e: &anyhow::Error) -> ExitCode {
    for cause in e.chain() {
        if let Some(input) = is_input(cause) {
            return ExitCode::from(if input { 2 } else { 1 });
        }
    }
    ExitCode::FAILURE
}

/// `Some(true)` for an error in the input, `Some(false)` for a failed run, `None` for an error
/// type that does not say (its cause may).
fn is_input(cause: &(dyn std::error::Error + 'static)) -> Option<bool> {
    if cause.is::<Usage>()
        || cause.is::<ConfigError>()
        || cause.is::<RobotError>()
        || cause.is::<MeshError>()
        || cause.is::<SweepFileError>()
        || cause.is::<Malformed>()
        || cause.is::<OutOfRange>()
    {
        return Some(true);
    }
    if let Some(e) = cause.downcast_ref::<Refused>() {
        // A file of a sweep being written is refused as its held lock is: the run's failure.
        return Some(!e.busy);
    }
    if let Some(e) = cause.downcast_ref::<OutputError>() {
        return Some(matches!(e, OutputError::Read { .. }));
    }
    if let Some(e) = cause.downcast_ref::<ProvenanceError>() {
        return Some(!matches!(e, ProvenanceError::Write { .. }));
    }
    if let Some(e) = cause.downcast_ref::<ExportError>() {
        return Some(!matches!(e, ExportError::Io { .. }));
    }
    if let Some(e) = cause.downcast_ref::<LockError>() {
        return Some(e.is_input());
    }
    if let Some(e) = cause.downcast_ref::<SweepError>() {
        return Some(e.is_input());
    }
    if let Some(e) = cause.downcast_ref::<MergeError>() {
        return Some(e.is_input());
    }
    if let Some(e) = cause.downcast_ref::<ChartError>() {
        return Some(e.is_input());
    }
    None
}

/// Longest text one error line quotes of a cause (a value echoed back is cut around the middle).
const MAX_ERROR_CHARS: usize = 400;

/// The error and its causes on one line: newlines folded, each cause cut to a readable length.
pub fn one_line(e: &anyhow::Error) -> String {
    let mut parts: Vec<String> = Vec::new();
    for cause in e.chain() {
        let text = cut_for_error(
            &cause.to_string().replace(['\n', '\r'], " "),
            MAX_ERROR_CHARS,
        );
        if !parts.iter().any(|p| p.contains(&text)) {
            parts.push(text);
        }
    }
    parts.join(": ")
}

/// clap's own failure: help and version printed as clap prints them; a usage error as clap
/// words it (exit 2), each line cut to a readable length.
pub fn clap_failure(e: clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    if matches!(
        e.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        e.exit();
    }
    let text = e.render().to_string();
    for line in text.lines() {
        eprintln!("{}", cut_for_error(line, MAX_ERROR_CHARS));
    }
    ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2))
}
