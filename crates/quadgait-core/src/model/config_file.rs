//! Reading a robot configuration file: parsing the TOML, applying `--set` overrides, filling in
//! the defaults of optional keys (so provenance records every value a run reads), and saying in
//! one line where a bad value is. The sections themselves are in `config`.

use std::path::{Path, PathBuf};

use super::input::show_number;
use super::input::{MAX_CONFIG_BYTES, Malformed, read_input_text};

use super::config::{
    ContactConfig, ControllerKind, RobotConfig, TegotaeConfig, default_loop_max_speed_rad_s,
    default_loop_p_gain, default_loop_step_ms, default_loop_velocity_gain, unlimited,
};

/// Errors reading or validating a robot configuration. One line each, naming the problem.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("cannot read robot config {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not valid TOML for this schema.
    #[error("robot config {path} is invalid: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's one-line message.
        message: String,
    },
    /// A value is out of its physical range.
    #[error("robot config: {key} = {} is out of range ({why})", show_number(*.value))]
    Range {
        /// Dotted key, e.g. `leg.thigh_length_mm`.
        key: String,
        /// The offending value.
        value: f64,
        /// The allowed range in words.
        why: String,
    },
    /// The model could not be assembled.
    #[error("robot model: {0}")]
    Model(String),
    /// A gait rule's parameter is out of the rule's range.
    #[error("robot model: {0}")]
    Rule(#[from] super::input::OutOfRange),
    /// The toe trajectory asks for a point the leg cannot reach.
    #[error("robot config: trajectory point ({x_mm:.1}, {z_mm:.1}) mm is out of the leg's reach")]
    Unreachable {
        /// Point, forward of the hip axis.
        x_mm: f64,
        /// Point, above the hip axis (negative: below).
        z_mm: f64,
    },
}

/// One `section.key = value` change to a configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct ConfigOverride {
    /// Dotted key, e.g. `trajectory.stance_length_mm`.
    pub key: String,
    /// The new value.
    pub value: toml::Value,
}

impl ConfigOverride {
    /// Parses `key=value`, the value in TOML syntax (a bare word is taken as a string).
    pub fn parse(text: &str) -> Result<Self, Malformed> {
        let (key, raw) = text
            .split_once('=')
            .ok_or_else(|| Malformed(format!("'{text}' is not KEY=VALUE")))?;
        let key = key.trim();
        if key.is_empty() || key.split('.').any(str::is_empty) {
            return Err(Malformed(format!("'{key}' is not a dotted config key")));
        }
        let raw = raw.trim();
        let value = toml::from_str::<toml::Table>(&format!("v = {raw}"))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| toml::Value::String(raw.to_owned()));
        Ok(ConfigOverride {
            key: key.to_owned(),
            value,
        })
    }

    /// A numeric override.
    pub fn number(key: &str, value: f64) -> Self {
        ConfigOverride {
            key: key.to_owned(),
            value: toml::Value::Float(value),
        }
    }

    fn apply(&self, table: &mut toml::Table) -> Result<(), ConfigError> {
        let unknown = || ConfigError::Parse {
            path: PathBuf::from("--set"),
            message: format!("unknown config key '{}'", self.key),
        };
        // Walk the dotted path; a numeric part indexes an array (`body.com_mm.0`).
        let mut slot: &mut toml::Value = table
            .get_mut(self.key.split('.').next().unwrap_or_default())
            .ok_or_else(unknown)?;
        for part in self.key.split('.').skip(1) {
            slot = match slot {
                toml::Value::Table(t) => t.get_mut(part).ok_or_else(unknown)?,
                toml::Value::Array(a) => {
                    let i: usize = part.parse().map_err(|_| unknown())?;
                    a.get_mut(i).ok_or_else(unknown)?
                }
                _ => return Err(unknown()),
            };
        }
        if slot.is_table() {
            return Err(unknown());
        }
        // Integers in the file stay integers when set from a float that is whole (and back).
        *slot = match (&*slot, &self.value) {
            (toml::Value::Integer(_), toml::Value::Float(f)) if f.fract() == 0.0 => {
                toml::Value::Integer(*f as i64)
            }
            (toml::Value::Float(_), toml::Value::Integer(i)) => toml::Value::Float(*i as f64),
            (old, new)
                if old.type_str() != new.type_str() && !(old.is_integer() && new.is_float()) =>
            {
                let article = |t: &str| if t.starts_with(['a', 'i']) { "an" } else { "a" };
                let (want, got) = (old.type_str(), new.type_str());
                return Err(ConfigError::Parse {
                    path: PathBuf::from("--set"),
                    message: format!(
                        "{} takes {} {want} (like {old}), got {} {got}: {new}",
                        self.key,
                        article(want),
                        article(got)
                    ),
                });
            }
            _ => self.value.clone(),
        };
        Ok(())
    }
}

/// Gives a parsed file the optional keys it leaves out (`controller.kind`, the `[tegotae]`
/// section), with the values serde would default them to, so that `--set tegotae.omega_rad_s=4`
/// and `--set controller.kind=tegotae` work on config files written before those keys existed.
/// Keys the file has are left alone; a file without `[controller]` still fails to parse.
fn insert_optional_defaults(table: &mut toml::Table) {
    let mut default = |section: &str, key: &str, value: toml::Value| {
        if let Some(toml::Value::Table(t)) = table.get_mut(section) {
            t.entry(key).or_insert(value);
        }
    };
    default(
        "servo",
        "no_load_speed_rad_s",
        toml::Value::Float(unlimited()),
    );
    default("servo", "dead_band_deg", toml::Value::Float(0.0));
    for (key, value) in [
        ("loop_p_gain", default_loop_p_gain()),
        ("loop_step_ms", default_loop_step_ms()),
        ("loop_max_speed_rad_s", default_loop_max_speed_rad_s()),
        (
            "loop_velocity_gain_nms_per_rad",
            default_loop_velocity_gain(),
        ),
    ] {
        default("servo", key, toml::Value::Float(value));
    }
    default(
        "contact",
        "natural_frequency_hz",
        toml::Value::Float(ContactConfig::RAPIER_NATURAL_FREQUENCY_HZ),
    );
    default(
        "contact",
        "damping_ratio",
        toml::Value::Float(ContactConfig::RAPIER_DAMPING_RATIO),
    );
    default("physics", "substeps", toml::Value::Integer(1));
    default(
        "physics",
        "joints",
        toml::Value::String(super::config::JointModel::default().name().to_owned()),
    );
    default(
        "physics",
        "joint_natural_frequency_hz",
        toml::Value::Float(super::config::RAPIER_JOINT_NATURAL_FREQUENCY_HZ),
    );
    default(
        "physics",
        "joint_damping_ratio",
        toml::Value::Float(super::config::RAPIER_JOINT_DAMPING_RATIO),
    );
    default(
        "physics",
        "internal_pgs_iterations",
        toml::Value::Integer(1),
    );
    if let Some(toml::Value::Table(controller)) = table.get_mut("controller") {
        controller
            .entry("sensed_force")
            .or_insert_with(|| toml::Value::String("floor_normal".to_owned()));
        controller
            .entry("start_jitter_rad")
            .or_insert(toml::Value::Float(0.0));
        controller
            .entry("start_seed")
            .or_insert(toml::Value::Integer(0));
        controller
            .entry("force_filter_ms")
            .or_insert(toml::Value::Float(0.0));
        controller
            .entry("kind")
            .or_insert_with(|| toml::Value::String(ControllerKind::default().name().to_owned()));
    }
    if let toml::Value::Table(tegotae) = table
        .entry("tegotae")
        .or_insert_with(|| toml::Value::Table(toml::Table::new()))
    {
        let d = TegotaeConfig::DEFAULT;
        for (key, value) in [
            ("amplitude_swing_mm", d.amplitude_swing_mm),
            ("amplitude_stance_mm", d.amplitude_stance_mm),
            ("half_stroke_mm", d.half_stroke_mm),
            ("omega_rad_s", d.omega_rad_s),
            ("sigma_rad_per_s_per_n", d.sigma_rad_per_s_per_n),
        ] {
            tegotae
                .entry(key)
                .or_insert_with(|| toml::Value::Float(value));
        }
    }
}

impl RobotConfig {
    /// The shipped configuration, `assets/robot.toml`: the source tree's, or the copy compiled
    /// into the binary ([`super::assets::shipped_dir`]).
    pub fn default_path() -> PathBuf {
        super::assets::shipped_dir().join("robot.toml")
    }

    /// The one-iteration variant, `assets/robot-one-iteration.toml`: the body whose walk exists
    /// only at rapier's one-iteration solve (docs/reproduction.md, "Results per robot").
    pub fn one_iteration_path() -> PathBuf {
        Self::default_path().with_file_name("robot-one-iteration.toml")
    }

    /// Parses TOML text; `path` only names the source in errors.
    pub fn from_toml(text: &str, path: &Path) -> Result<Self, ConfigError> {
        Self::from_toml_with(text, path, &[])
    }

    /// Parses TOML text, then sets each dotted `key = value` of `overrides` (the value in TOML
    /// syntax, e.g. `0.5` or `"literal"`) before validating. This is how `--set` and sweeps over
    /// any config key work: the file stays the single source of the defaults.
    pub fn from_toml_with(
        text: &str,
        path: &Path,
        overrides: &[ConfigOverride],
    ) -> Result<Self, ConfigError> {
        let parse_error = |message: String| ConfigError::Parse {
            path: path.to_owned(),
            message: message.replace('\n', " "),
        };
        let table = Self::resolve(text, path, overrides)?;
        let config: RobotConfig = toml::Value::Table(table).try_into().map_err(
            |e: toml::de::Error| match Self::culprit(text, path, overrides) {
                Some(o) => ConfigError::Parse {
                    path: PathBuf::from("--set"),
                    message: format!("{} = {}: {}", o.key, o.value, e.message()),
                },
                None => parse_error(e.message().into()),
            },
        )?;
        config.validate()?;
        Ok(config)
    }

    /// The first override that makes a file that reads on its own unreadable, so the error can
    /// name the `--set` rather than the file.
    fn culprit<'a>(
        text: &str,
        path: &Path,
        overrides: &'a [ConfigOverride],
    ) -> Option<&'a ConfigOverride> {
        let reads = |n: usize| {
            Self::resolve(text, path, &overrides[..n])
                .ok()
                .and_then(|t| toml::Value::Table(t).try_into::<RobotConfig>().ok())
                .is_some()
        };
        (1..=overrides.len())
            .find(|&n| !reads(n))
            .filter(|_| reads(0))
            .map(|n| &overrides[n - 1])
    }

    /// The TOML table of `text` with `overrides` applied (and, when there are any, the optional
    /// sections' defaults written out), before it is turned into a config.
    fn resolve(
        text: &str,
        path: &Path,
        overrides: &[ConfigOverride],
    ) -> Result<toml::Table, ConfigError> {
        let mut table: toml::Table =
            toml::from_str(text).map_err(|e: toml::de::Error| ConfigError::Parse {
                path: path.to_owned(),
                message: super::input::toml_error_line(text, &e),
            })?;
        if !overrides.is_empty() {
            insert_optional_defaults(&mut table);
        }
        for o in overrides {
            o.apply(&mut table)?;
        }
        Ok(table)
    }

    /// The file at `path` as a TOML table with `overrides` applied and every optional section's
    /// default written out: what a run reads, for its provenance record.
    pub fn resolved_table(
        path: &Path,
        overrides: &[ConfigOverride],
    ) -> Result<toml::Table, ConfigError> {
        Self::resolved_table_of(&Self::read_text(path)?, path, overrides)
    }

    /// [`RobotConfig::resolved_table`] of a config's text already read from `path`.
    pub fn resolved_table_of(
        text: &str,
        path: &Path,
        overrides: &[ConfigOverride],
    ) -> Result<toml::Table, ConfigError> {
        let mut table = Self::resolve(text, path, overrides)?;
        insert_optional_defaults(&mut table);
        Ok(table)
    }

    /// The text of the config file at `path`, through the input policy; every config read goes
    /// through here, so [`config_reads_of`] counts them.
    pub fn read_text(path: &Path) -> Result<String, ConfigError> {
        count_read(path);
        read_input_text(path, MAX_CONFIG_BYTES).map_err(|source| ConfigError::Read {
            path: path.to_owned(),
            source,
        })
    }

    /// Reads and validates a file.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        Self::load_with(path, &[])
    }

    /// Reads a file, applies `overrides`, validates.
    pub fn load_with(path: &Path, overrides: &[ConfigOverride]) -> Result<Self, ConfigError> {
        Self::from_toml_with(&Self::read_text(path)?, path, overrides)
    }
}

/// Reads of each config file so far in this process, by the path it was read as.
static CONFIG_READS: std::sync::Mutex<Vec<(PathBuf, usize)>> = std::sync::Mutex::new(Vec::new());

fn count_read(path: &Path) {
    let mut reads = CONFIG_READS.lock().unwrap_or_else(|e| e.into_inner());
    match reads.iter_mut().find(|(p, _)| p == path) {
        Some((_, n)) => *n += 1,
        None => reads.push((path.to_owned(), 1)),
    }
}

/// How many times this process has read the config file at `path` (as given): a command reads
/// its robot once ([`super::ResolvedRobot`]), and the tests hold it to that.
pub fn config_reads_of(path: &Path) -> usize {
    let reads = CONFIG_READS.lock().unwrap_or_else(|e| e.into_inner());
    reads.iter().find(|(p, _)| p == path).map_or(0, |(_, n)| *n)
}
