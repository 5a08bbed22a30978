//! What a sweep runs: its axes (θ' and up to two config keys or rule parameters), the
//! conditions they span in the table's order, and which of them one shard of a job array takes.

use quadgait_core::model::input::Malformed;

use std::fmt::Write as _;

/// One swept axis: a config key (or `theta_deg`, `t1_ms`, `sigma`) from `from` to `to` by `step`.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepAxis {
    /// `theta_deg`, `t1_ms`, `sigma`, or a dotted robot-config key.
    pub key: String,
    /// Values, in order.
    pub values: Vec<f64>,
}

impl SweepAxis {
    /// `from..=to` by `step` (inclusive of `to` within half a step), rounded to 1e-9 so that
    /// 0.20 + 150·0.01 is written as 1.70.
    pub fn range(key: &str, from: f64, to: f64, step: f64) -> Result<Self, Malformed> {
        if !(from.is_finite() && to.is_finite() && step.is_finite()) || step <= 0.0 || to < from {
            return Err(Malformed(format!(
                "sweep range for {key} must have from <= to and step > 0, got {from}:{to}:{step}"
            )));
        }
        let n = ((to - from) / step + 0.5).floor() as u64;
        if n > 100_000 {
            return Err(Malformed(format!(
                "sweep range for {key} has {n} values, at most 100000"
            )));
        }
        let values = (0..=n)
            .map(|i| ((from + i as f64 * step) * 1e9).round() / 1e9)
            .collect();
        Ok(SweepAxis {
            key: key.to_owned(),
            values,
        })
    }

    /// Parses `KEY=FROM:TO:STEP`.
    pub fn parse(text: &str) -> Result<Self, Malformed> {
        let (key, range) = text
            .split_once('=')
            .ok_or_else(|| Malformed(format!("'{text}' is not KEY=FROM:TO:STEP")))?;
        let parts: Vec<&str> = range.split(':').collect();
        let [from, to, step] = parts[..] else {
            return Err(Malformed(format!("'{range}' is not FROM:TO:STEP")));
        };
        let num = |s: &str| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| Malformed(format!("'{s}' in '{text}' is not a number")))
        };
        // One name per setting: a rule parameter's alias or config key becomes its key.
        let key = key.trim();
        let key = quadgait_core::controller::rule_param(key).map_or(key, |p| p.key);
        Self::range(key, num(from)?, num(to)?, num(step)?)
    }
}

/// One condition of a sweep: θ', the rule's other parameters, and config overrides.
#[derive(Clone, Debug, PartialEq)]
pub struct Condition {
    /// Position in the full (unsharded) sweep.
    pub index: usize,
    /// θ'.
    pub theta_deg: f64,
    /// Values of the `--param` axes, in order.
    pub params: Vec<(String, f64)>,
}

impl Condition {
    /// The key this condition's row will have in `sweep.csv`.
    pub fn key(&self) -> String {
        condition_key(self.theta_deg, &self.params)
    }
}

/// Most conditions one sweep may plan (a 5000 s Fig. 12 has 151).
pub const MAX_CONDITIONS: usize = 1_000_000;

/// How many conditions θ' × `axes` span, or why they are too many ([`MAX_CONDITIONS`]): what
/// every plan, typed or read from a sidecar, is checked against before it is expanded.
pub fn condition_count(theta: &SweepAxis, axes: &[SweepAxis]) -> Result<usize, Malformed> {
    std::iter::once(theta)
        .chain(axes)
        .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
        .filter(|&n| n <= MAX_CONDITIONS)
        .ok_or_else(|| {
            Malformed(format!(
                "the sweep plans more than {MAX_CONDITIONS} conditions; narrow a range"
            ))
        })
}

/// Every condition of θ' values × each axis, θ' outermost (the order rows are sorted in).
pub fn conditions(theta: &SweepAxis, axes: &[SweepAxis]) -> Vec<Condition> {
    let mut out: Vec<Condition> = theta
        .values
        .iter()
        .map(|t| Condition {
            index: 0,
            theta_deg: *t,
            params: Vec::new(),
        })
        .collect();
    for axis in axes {
        out = out
            .into_iter()
            .flat_map(|c| {
                axis.values.iter().map(move |v| {
                    let mut c = c.clone();
                    c.params.push((axis.key.clone(), *v));
                    c
                })
            })
            .collect();
    }
    for (i, c) in out.iter_mut().enumerate() {
        c.index = i;
    }
    out
}

/// Which part of a sweep this process runs: every `count`-th condition starting at `index`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// K of K/N.
    pub index: usize,
    /// N of K/N.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `K/N` with 0 ≤ K < N.
    pub fn parse(text: &str) -> Result<Self, Malformed> {
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| Malformed(format!("'{text}' is not K/N")))?;
        let k: usize = k
            .trim()
            .parse()
            .map_err(|_| Malformed(format!("'{k}' is not a shard index")))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| Malformed(format!("'{n}' is not a shard count")))?;
        if n == 0 || k >= n {
            return Err(Malformed(format!("shard {k}/{n}: need 0 <= K < N")));
        }
        Ok(Shard { index: k, count: n })
    }

    /// From a Slurm job array, if one is set: shard `SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN`
    /// of `SLURM_ARRAY_TASK_COUNT`, so `--array=1-8` and `--array=0-7` both run shards 0–7.
    /// (An array with a step, `--array=0-15:2`, is refused: its IDs do not number the shards.)
    pub fn from_slurm_env() -> Option<Result<Self, Malformed>> {
        let var = |name| std::env::var(name).ok();
        let id = var("SLURM_ARRAY_TASK_ID")?;
        let count = var("SLURM_ARRAY_TASK_COUNT")?;
        Some(Self::from_slurm(
            &id,
            var("SLURM_ARRAY_TASK_MIN").as_deref(),
            &count,
        ))
    }

    /// The shard of Slurm task `id` in an array of `count` tasks numbered from `min` (0 if unset).
    pub fn from_slurm(id: &str, min: Option<&str>, count: &str) -> Result<Self, Malformed> {
        let num = |name: &str, v: &str| {
            v.trim()
                .parse::<usize>()
                .map_err(|_| Malformed(format!("{name}='{v}' is not a whole number")))
        };
        let id = num("SLURM_ARRAY_TASK_ID", id)?;
        let min = min.map_or(Ok(0), |m| num("SLURM_ARRAY_TASK_MIN", m))?;
        let count = num("SLURM_ARRAY_TASK_COUNT", count)?;
        let index = id.checked_sub(min).ok_or_else(|| {
            Malformed(format!(
                "SLURM_ARRAY_TASK_ID {id} is below SLURM_ARRAY_TASK_MIN {min}"
            ))
        })?;
        if count == 0 || index >= count {
            return Err(Malformed(format!(
                "Slurm task {id} of an array of {count} from {min} is not a shard (use \
                 --array=0-{} or 1-{count}, without a step)",
                count.saturating_sub(1)
            )));
        }
        Ok(Shard { index, count })
    }

    /// Does this shard run condition `index`?
    pub fn owns(&self, index: usize) -> bool {
        index % self.count == self.index
    }

    /// The table's file name: `sweep.csv`, or `sweep.shard-K-of-N.csv` for a part.
    pub fn file_name(&self) -> String {
        if self.count == 1 {
            "sweep.csv".into()
        } else {
            format!("sweep.shard-{}-of-{}.csv", self.index, self.count)
        }
    }
}

/// A swept value as the table writes it: up to 9 decimals, no trailing zeros.
pub(super) fn num(v: f64) -> String {
    let mut s = format!("{v:.9}");
    while s.contains('.') && (s.ends_with('0') || s.ends_with('.')) {
        s.pop();
    }
    s
}

/// A condition's identity: θ' and every swept value, as written in the table.
pub(super) fn condition_key(theta_deg: f64, params: &[(String, f64)]) -> String {
    let mut k = num(theta_deg);
    for (name, v) in params {
        let _ = write!(k, ",{name}={}", num(*v));
    }
    k
}
