//! What made a table: a sidecar `FILE.meta.toml` beside every sweep table and run CSV. Its
//! `[settings]` hold everything that decides the rows — the resolved robot config (after
//! `--set`, every default written out), a SHA-256 of each mesh, the rule's fixed parameters, the
//! duration, the plan's conditions; its `[origin]` says which quadgait (version, git commit) read
//! which config file. Resume and merge compare `[settings]` and refuse a difference in one line
//! naming the first differing key; a different origin is reported, not refused (a rebuilt binary
//! or a moved config file changes no setting, and each table says what wrote it).
//!
//! The CSV itself stays plain (pandas: `pd.read_csv("sweep.csv")`); the sidecar is TOML
//! (`tomllib.load(open("sweep.csv.meta.toml", "rb"))`).

use std::path::{Path, PathBuf};

use quadgait_core::analysis::Gait;
use quadgait_core::analysis::recovery::{Outcome, Recovery};
use quadgait_core::model::{ConfigOverride, PartKind, ResolvedRobot};
use quadgait_core::sim::Push;

/// The commit this binary was built from (`build.rs`; "unknown" outside a git checkout).
pub const GIT_COMMIT: &str = env!("QUADGAIT_GIT_COMMIT");

/// A table's provenance: the settings that decide its rows and the origin that wrote it.
#[derive(Clone, Debug, PartialEq)]
pub struct Provenance {
    /// What decides the rows; compared on resume and merge.
    pub settings: toml::Table,
    /// Which quadgait wrote it (version, commit); reported, not compared.
    pub origin: toml::Table,
}

/// Errors reading, writing or comparing a sidecar; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum ProvenanceError {
    /// The sidecar could not be read or parsed.
    #[error("cannot read {path}: {why}")]
    Read {
        /// The sidecar.
        path: PathBuf,
        /// Why.
        why: String,
    },
    /// The sidecar could not be written.
    #[error("cannot write {path}: {why}")]
    Write {
        /// The sidecar.
        path: PathBuf,
        /// Why.
        why: String,
    },
    /// The robot config or a mesh could not be read for the record.
    #[error("{0}")]
    Robot(String),
}

impl Provenance {
    /// Empty settings, with this binary as the origin; `kind` says what the table is ("sweep", "run").
    pub fn new(kind: &str) -> Self {
        let mut settings = toml::Table::new();
        settings.insert("table".into(), kind.into());
        // The engine decides the rows as much as the robot does: tables from another engine
        // (the published rapier3d, a later patch) neither resume nor merge with these.
        settings.insert("engine".into(), quadgait_core::sim::PHYSICS_ENGINE.into());
        let mut origin = toml::Table::new();
        origin.insert("quadgait_version".into(), env!("CARGO_PKG_VERSION").into());
        origin.insert("git_commit".into(), GIT_COMMIT.into());
        Provenance { settings, origin }
    }

    /// Records one setting.
    pub fn set(&mut self, key: &str, value: impl Into<toml::Value>) {
        self.settings.insert(key.into(), value.into());
    }

    /// Records the robot: the config at `path` resolved with `overrides` (every value the run
    /// reads, the shipped defaults included) as `[settings.robot]`, a SHA-256 of each mesh file
    /// as `[settings.meshes]`, and the path it came from in `[origin]`. A command that has its
    /// robot already records it with [`Provenance::set_resolved_robot`] instead of reading again.
    pub fn set_robot(
        &mut self,
        path: &Path,
        overrides: &[ConfigOverride],
    ) -> Result<(), ProvenanceError> {
        let robot = ResolvedRobot::load(path, overrides)
            .map_err(|e| ProvenanceError::Robot(e.to_string()))?;
        self.set_resolved_robot(&robot);
        Ok(())
    }

    /// Records the robot this command read ([`Provenance::set_robot`]'s record, from the value).
    pub fn set_resolved_robot(&mut self, robot: &ResolvedRobot) {
        let mut meshes = toml::Table::new();
        for (kind, hash) in PartKind::ALL.iter().zip(&robot.mesh_sha256) {
            meshes.insert(kind.name().into(), hash.clone().into());
        }
        self.origin
            .insert("robot_path".into(), robot.path.display().to_string().into());
        self.set("robot", toml::Value::Table(robot.table.clone()));
        self.set("meshes", toml::Value::Table(meshes));
    }

    /// The sidecar of `table`: `FILE.meta.toml` beside it.
    pub fn sidecar_of(table: &Path) -> PathBuf {
        let mut name = table.file_name().unwrap_or_default().to_os_string();
        name.push(".meta.toml");
        table.with_file_name(name)
    }

    /// The sidecar's text: a comment naming the table, `[settings]`, `[origin]`.
    pub fn to_text(&self, table: &Path) -> String {
        let mut doc = toml::Table::new();
        doc.insert("settings".into(), toml::Value::Table(self.settings.clone()));
        doc.insert("origin".into(), toml::Value::Table(self.origin.clone()));
        let name = table.file_name().unwrap_or_default().to_string_lossy();
        format!(
            "# What made {name}: quadgait's provenance sidecar. Resume and merge compare\n\
             # [settings] and refuse any difference; [origin] is reported.\n{}",
            toml::to_string(&doc).unwrap_or_default()
        )
    }

    /// Writes the sidecar of `table` (via a temp file renamed over it, so it is never torn).
    pub fn write_for(&self, table: &Path) -> Result<(), ProvenanceError> {
        let path = Self::sidecar_of(table);
        crate::output::write_text_atomic(&path, &self.to_text(table)).map_err(|e| {
            ProvenanceError::Write {
                path: path.clone(),
                why: reason(&e),
            }
        })
    }

    /// Writes `table_text` to `table` and this record to its sidecar together: both whole in temp
    /// files first, then the sidecar renamed into place, then the table, so a failure (a full
    /// disk, a name too long for the sidecar) leaves neither half of the pair.
    pub fn write_with(&self, table: &Path, table_text: &str) -> Result<(), ProvenanceError> {
        let fail = |path: &Path, why: String| ProvenanceError::Write {
            path: path.to_owned(),
            why,
        };
        let sidecar = Self::sidecar_of(table);
        let record = crate::output::write_text_pending(&sidecar, &self.to_text(table))
            .map_err(|e| fail(&sidecar, reason(&e)))?;
        let rows = crate::output::write_text_pending(table, table_text)
            .map_err(|e| fail(table, reason(&e)))?;
        record.commit().map_err(|e| fail(&sidecar, e.to_string()))?;
        rows.commit().map_err(|e| fail(table, e.to_string()))
    }

    /// Reads the sidecar of `table`; `Ok(None)` when there is none.
    pub fn read_for(table: &Path) -> Result<Option<Self>, ProvenanceError> {
        let path = Self::sidecar_of(table);
        let text = match quadgait_core::model::input::read_input_text(
            &path,
            quadgait_core::model::input::MAX_CONFIG_BYTES,
        ) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => {
                return Err(ProvenanceError::Read {
                    path,
                    why: e.to_string(),
                });
            }
        };
        let err = |why: String| ProvenanceError::Read {
            path: path.clone(),
            why,
        };
        let mut doc: toml::Table = toml::from_str(&text)
            .map_err(|e| err(quadgait_core::model::input::toml_error_line(&text, &e)))?;
        let mut section = |name: &str| match doc.remove(name) {
            Some(toml::Value::Table(t)) => Ok(t),
            _ => Err(err(format!("no [{name}] table"))),
        };
        Ok(Some(Provenance {
            settings: section("settings")?,
            origin: section("origin")?,
        }))
    }

    /// Adds what a run found out about its pushes to the sidecar of `table`: one `[[recovery]]`
    /// table per push ([`recovery_entry`]), after `[settings]` and `[origin]`, which stay as
    /// written, byte for byte (resume, merge and `plot` read only those). Without entries the
    /// sidecar is left alone.
    pub fn append_recoveries(table: &Path, entries: &[toml::Table]) -> Result<(), ProvenanceError> {
        if entries.is_empty() {
            return Ok(());
        }
        let path = Self::sidecar_of(table);
        let write = |why: String| ProvenanceError::Write {
            path: path.clone(),
            why,
        };
        let text = quadgait_core::model::input::read_input_text(
            &path,
            quadgait_core::model::input::MAX_CONFIG_BYTES,
        )
        .map_err(|e| write(format!("cannot read it back: {e}")))?;
        let mut doc = toml::Table::new();
        let list = entries.iter().cloned().map(toml::Value::Table).collect();
        doc.insert("recovery".into(), toml::Value::Array(list));
        let tables = toml::to_string(&doc).map_err(|e| write(e.to_string()))?;
        crate::output::write_text_atomic(&path, &format!("{text}\n{tables}"))
            .map_err(|e| write(e.to_string()))
    }

    /// The first setting that differs from `other`'s, as "KEY: A here, B there", if any.
    pub fn first_difference(&self, other: &Provenance) -> Option<SettingsDiff> {
        first_difference("", &self.settings, &other.settings)
    }

    /// How the origin differs from `other`'s, if it does ("written by quadgait 0.1.0 abc, now 0.1.0 def").
    pub fn origin_difference(&self, other: &Provenance) -> Option<String> {
        (self.origin != other.origin).then(|| {
            let show = |b: &toml::Table| {
                let get = |k: &str| b.get(k).and_then(|v| v.as_str()).unwrap_or("?").to_owned();
                format!("{} {}", get("quadgait_version"), get("git_commit"))
            };
            format!(
                "written by quadgait {}, now {}",
                show(&other.origin),
                show(&self.origin)
            )
        })
    }
}

/// The first setting (in key order) in which two sidecars differ: its dotted key, with our value
/// and theirs (`None`: absent). Each caller words it for its own two sides.
#[derive(Clone, Debug, PartialEq)]
pub struct SettingsDiff {
    /// Dotted key, e.g. `robot.servo.stiffness_nm_per_rad`.
    pub key: String,
    /// The value on our side.
    pub ours: Option<toml::Value>,
    /// The value on the other side.
    pub theirs: Option<toml::Value>,
}

impl SettingsDiff {
    /// A side's value as the messages print it.
    pub fn show(v: &Option<toml::Value>) -> String {
        v.as_ref().map_or("(absent)".into(), |v| v.to_string())
    }

    /// "key: OURS OUR_SIDE, THEIRS THEIR_SIDE", e.g. `duration_s: 40.0 now, 20.0 in the table`.
    pub fn worded(&self, our_side: &str, their_side: &str) -> String {
        format!(
            "{}: {} {our_side}, {} {their_side}",
            self.key,
            Self::show(&self.ours),
            Self::show(&self.theirs)
        )
    }
}

/// One push and what it did to the gait, as a run sidecar's `[[recovery]]` table: the push as
/// applied (`push_at_s`, `push_duration_s`, `push_force_n` and `push_impulse_ns`, world x, y, z),
/// then [`Recovery`]'s fields — `before` (the gait maintained when it came), `broke_at_s`,
/// `maintained_again_at_s`, `gait_again` (each absent where there is none), `cycles_after` — and
/// its [`Outcome`]: `outcome` = "held", "recovered", "changed", "lost" or "fell", with `cycles`
/// (LF cycles from the push to the re-formed gait) for "recovered" and "changed", `fell_at_s`
/// for "fell".
pub fn recovery_entry(push: &Push, r: &Recovery) -> toml::Table {
    let mut t = toml::Table::new();
    let mut put = |key: &str, value: toml::Value| {
        t.insert(key.into(), value);
    };
    let vector = |v: glam::DVec3| toml::Value::from(v.to_array().to_vec());
    put("push_at_s", r.push_at_s.into());
    put("push_duration_s", push.duration_s.into());
    put("push_force_n", vector(push.force_n));
    put("push_impulse_ns", vector(push.impulse_ns()));
    let gait = |g: Gait| toml::Value::from(g.name());
    for (key, value) in [
        ("before", r.before.map(gait)),
        ("broke_at_s", r.broke_at_s.map(toml::Value::from)),
        (
            "maintained_again_at_s",
            r.maintained_again_at_s.map(toml::Value::from),
        ),
        ("gait_again", r.gait_again.map(gait)),
    ] {
        if let Some(v) = value {
            put(key, v);
        }
    }
    put("cycles_after", (r.cycles_after as i64).into());
    let (outcome, cycles, fell_at_s) = match r.outcome {
        Outcome::Held => ("held", None, None),
        Outcome::Recovered { cycles } => ("recovered", Some(cycles), None),
        Outcome::Changed { cycles, .. } => ("changed", Some(cycles), None),
        Outcome::Lost => ("lost", None, None),
        Outcome::Fell { at_s } => ("fell", None, Some(at_s)),
    };
    put("outcome", outcome.into());
    if let Some(c) = cycles {
        put("cycles", (c as i64).into());
    }
    if let Some(at_s) = fell_at_s {
        put("fell_at_s", at_s.into());
    }
    t
}

fn first_difference(prefix: &str, a: &toml::Table, b: &toml::Table) -> Option<SettingsDiff> {
    let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
    keys.sort();
    keys.dedup();
    for key in keys {
        let name = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        match (a.get(key), b.get(key)) {
            (Some(toml::Value::Table(x)), Some(toml::Value::Table(y))) => {
                if let Some(d) = first_difference(&name, x, y) {
                    return Some(d);
                }
            }
            (x, y) if x != y => {
                return Some(SettingsDiff {
                    key: name,
                    ours: x.cloned(),
                    theirs: y.cloned(),
                });
            }
            _ => {}
        }
    }
    None
}

/// Why a write failed, without the path [`ProvenanceError`] names itself.
fn reason(e: &crate::output::OutputError) -> String {
    match e {
        crate::output::OutputError::Io { source, .. } => source.to_string(),
        crate::output::OutputError::Read { why, .. } => why.clone(),
    }
}
