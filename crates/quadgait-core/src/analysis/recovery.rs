//! What a push did to the gait, read from the LF cycles around it: the gait maintained when it
//! came (> 5 cycles in a row, section 4's criterion), when the cycles first stopped matching it,
//! and when (if) a gait was maintained again — the same one (recovered) or another (changed).

use super::{Cycle, Gait, MAINTAINED_MIN_CYCLES, gait_name};

/// How the gait came out of a push.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Outcome {
    /// No cycle after the push differed from the gait maintained before it.
    Held,
    /// The gait broke and the same gait was maintained again, `cycles` LF cycles after the push.
    Recovered {
        /// LF cycles from the push to the start of the re-formed gait.
        cycles: usize,
    },
    /// The gait broke and another one was maintained, `cycles` LF cycles after the push.
    Changed {
        /// The gait maintained after.
        to: Gait,
        /// LF cycles from the push to its start.
        cycles: usize,
    },
    /// The gait broke and none was maintained again by the end of the run.
    Lost,
    /// The body tipped over after the push.
    Fell {
        /// When.
        at_s: f64,
    },
}

/// The gait around one push.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Recovery {
    /// When the push came.
    pub push_at_s: f64,
    /// The gait maintained when it came, if any.
    pub before: Option<Gait>,
    /// The start of the first cycle after the push that did not match `before`.
    pub broke_at_s: Option<f64>,
    /// When a gait was maintained again: the start of its first cycle.
    pub maintained_again_at_s: Option<f64>,
    /// The gait maintained again.
    pub gait_again: Option<Gait>,
    /// What came of it.
    pub outcome: Outcome,
    /// LF cycles completed after the push (how much of the aftermath the run saw).
    pub cycles_after: usize,
}

impl Recovery {
    /// Reads the cycles around a push at `push_at_s`; `fell_at_s` is the run's first fall.
    pub fn of(cycles: &[Cycle], push_at_s: f64, fell_at_s: Option<f64>) -> Self {
        let first_after = cycles.partition_point(|c| c.end_s <= push_at_s);
        let (done, after) = cycles.split_at(first_after);
        let before = held_gait(done);
        let broke = after
            .iter()
            .position(|c| c.gait != before || before.is_none());
        let again = broke.and_then(|b| first_maintained(&after[b..]).map(|i| b + i));
        let fell = fell_at_s.filter(|&t| t >= push_at_s);
        let outcome = match (fell, broke, again) {
            (Some(at_s), _, _) => Outcome::Fell { at_s },
            (None, None, _) => Outcome::Held,
            (None, Some(_), None) => Outcome::Lost,
            (None, Some(_), Some(i)) => match after[i].gait {
                Some(g) if Some(g) == before => Outcome::Recovered { cycles: i },
                Some(to) => Outcome::Changed { to, cycles: i },
                None => Outcome::Lost,
            },
        };
        Recovery {
            push_at_s,
            before,
            broke_at_s: broke.map(|i| after[i].start_s),
            maintained_again_at_s: again.map(|i| after[i].start_s),
            gait_again: again.and_then(|i| after[i].gait),
            outcome,
            cycles_after: after.len(),
        }
    }

    /// One line for the run summary: "trot broke at 100.4 s, trot maintained again at 103.2 s
    /// (7 LF cycles after the push)".
    pub fn describe(&self) -> String {
        let before = self.before.map_or("no gait", Gait::name);
        let broke = |s: &str| match self.broke_at_s {
            Some(t) if self.before.is_some() => format!("{before} broke at {t:.1} s, {s}"),
            _ => format!("no gait was maintained at the push; {s}"),
        };
        match self.outcome {
            Outcome::Held => format!(
                "{before} held through the {} LF cycles after it",
                self.cycles_after
            ),
            Outcome::Recovered { cycles } => broke(&format!(
                "{before} maintained again at {:.1} s ({cycles} LF cycles after the push)",
                self.maintained_again_at_s.unwrap_or(f64::NAN)
            )),
            Outcome::Changed { to, cycles } => broke(&format!(
                "{} maintained from {:.1} s ({cycles} LF cycles after the push)",
                to.name(),
                self.maintained_again_at_s.unwrap_or(f64::NAN)
            )),
            Outcome::Lost => broke("no gait maintained again by the end of the run"),
            Outcome::Fell { at_s } => format!("the robot fell at {at_s:.1} s"),
        }
    }

    /// "held", "recovered in 7 cycles", "changed to pace", "lost", "fell": a table cell.
    pub fn verdict(&self) -> String {
        match self.outcome {
            Outcome::Held => "held".into(),
            Outcome::Recovered { cycles } => format!("recovered in {cycles} cycles"),
            Outcome::Changed { to, .. } => format!("changed to {}", gait_name(Some(to))),
            Outcome::Lost => "lost".into(),
            Outcome::Fell { .. } => "fell".into(),
        }
    }
}

/// The gait of the last cycles if they hold it maintained (at least the criterion's run).
fn held_gait(cycles: &[Cycle]) -> Option<Gait> {
    let last = cycles.last()?.gait?;
    let run = cycles
        .iter()
        .rev()
        .take_while(|c| c.gait == Some(last))
        .count();
    (run >= MAINTAINED_MIN_CYCLES).then_some(last)
}

/// The index of the first cycle that starts a maintained run of one gait.
fn first_maintained(cycles: &[Cycle]) -> Option<usize> {
    let mut start = 0;
    for (i, c) in cycles.iter().enumerate() {
        if c.gait.is_none() || c.gait != cycles[start].gait {
            start = i;
        }
        if c.gait.is_some() && i + 1 - start >= MAINTAINED_MIN_CYCLES {
            return Some(start);
        }
    }
    None
}
