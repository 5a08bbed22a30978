//! Turning phases into gaits (section 4, Figs. 10–12): phase differences from LF, classification
//! of each LF cycle against the ideal patterns of docs/conventions.md, "maintained" episodes (more than five
//! consecutive cycles, Fig. 12's white circles), duty factors and footfalls (Hildebrand).
//!
//! Pure functions of the samples; it never touches the simulation, and the robot never sees it.

pub mod premise;
pub mod recovery;

use std::f64::consts::{PI, TAU};

use crate::controller::Phase;
use crate::model::Leg;
use crate::sim::StepSample;

/// A gait is maintained when it holds for more than five consecutive LF cycles (section 4).
pub const MAINTAINED_MIN_CYCLES: usize = 6;

/// How far each phase difference may be from a gait's ideal, radians. 30°: the closest two ideal
/// patterns differ by 90° in at least one leg, so no phase pattern can match two gaits.
pub const DEFAULT_TOLERANCE_RAD: f64 = PI / 6.0;

/// The gaits the classifier knows (docs/conventions.md, the table of ideal patterns).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Gait {
    /// Lateral-sequence walk, footfalls LF, RH, RF, LH (Fig. 10).
    Walk,
    /// Trot: LF+RH, then RF+LH (Fig. 11).
    Trot,
    /// Pace: LF+LH, then RF+RH.
    Pace,
    /// Bound: LF+RF, then LH+RH.
    Bound,
    /// Pronk: all together.
    Pronk,
    /// Diagonal-sequence walk, footfalls LF, LH, RF, RH.
    DiagonalWalk,
}

impl Gait {
    /// Every gait, in report order.
    pub const ALL: [Gait; 6] = [
        Gait::Walk,
        Gait::Trot,
        Gait::Pace,
        Gait::Bound,
        Gait::Pronk,
        Gait::DiagonalWalk,
    ];

    /// Ideal phase differences (LH, RF, RH lag behind LF) as fractions of a cycle.
    pub fn ideal_lag_cycles(self) -> [f64; 3] {
        match self {
            Gait::Walk => [0.75, 0.5, 0.25],
            Gait::Trot => [0.5, 0.5, 0.0],
            Gait::Pace => [0.0, 0.5, 0.5],
            Gait::Bound => [0.5, 0.0, 0.5],
            Gait::Pronk => [0.0, 0.0, 0.0],
            Gait::DiagonalWalk => [0.25, 0.5, 0.75],
        }
    }

    /// Lowercase name, as in CSV files.
    pub fn name(self) -> &'static str {
        match self {
            Gait::Walk => "walk",
            Gait::Trot => "trot",
            Gait::Pace => "pace",
            Gait::Bound => "bound",
            Gait::Pronk => "pronk",
            Gait::DiagonalWalk => "diagonal_walk",
        }
    }

    /// Parses [`Gait::name`].
    pub fn from_name(name: &str) -> Option<Gait> {
        Gait::ALL.into_iter().find(|g| g.name() == name)
    }
}

/// Name of an optional gait, `none` when nothing matched.
pub fn gait_name(gait: Option<Gait>) -> &'static str {
    gait.map_or("none", Gait::name)
}

/// Phase differences Δφ_j = (φ_LF − φ_j) mod 2π for j = LH, RF, RH: how far each leg lags LF.
pub fn phase_differences(phases: [Phase; 4]) -> [f64; 3] {
    let lf = phases[Leg::LF.index()].rad();
    [Leg::LH, Leg::RF, Leg::RH].map(|leg| Phase::wrap(lf - phases[leg.index()].rad()).rad())
}

/// Distance between two angles on the circle, in [0, π].
pub fn circular_distance(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d)
}

/// The gait whose ideal pattern every phase difference is within `tolerance_rad` of, if any.
pub fn classify(dphi: [f64; 3], tolerance_rad: f64) -> Option<Gait> {
    Gait::ALL.into_iter().find(|g| {
        g.ideal_lag_cycles()
            .iter()
            .zip(dphi)
            .all(|(ideal, d)| circular_distance(ideal * TAU, d) <= tolerance_rad)
    })
}

/// Circular mean of angles given as summed unit vectors.
#[derive(Clone, Copy, Debug, Default)]
struct CircularMean {
    sin: f64,
    cos: f64,
}

impl CircularMean {
    fn add(&mut self, a: f64) {
        self.sin += a.sin();
        self.cos += a.cos();
    }

    fn mean(&self) -> f64 {
        Phase::wrap(self.sin.atan2(self.cos)).rad()
    }
}

/// One LF cycle: from one LF lift-off (φ_LF wrapping past 2π) to the next.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cycle {
    /// Start of the cycle.
    pub start_s: f64,
    /// End of the cycle.
    pub end_s: f64,
    /// Circular mean of the phase differences over the cycle.
    pub mean_dphi: [f64; 3],
    /// The gait that pattern matches.
    pub gait: Option<Gait>,
}

/// A run of consecutive cycles with the same gait.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Episode {
    /// The gait.
    pub gait: Gait,
    /// Start of its first cycle.
    pub start_s: f64,
    /// From the first cycle's start to the last cycle's end.
    pub duration_s: f64,
    /// Number of LF cycles.
    pub cycles: usize,
}

impl Episode {
    /// Held for more than five cycles (section 4)?
    pub fn maintained(&self) -> bool {
        self.cycles >= MAINTAINED_MIN_CYCLES
    }
}

/// Groups classified cycles into episodes of one gait (cycles matching nothing break episodes).
pub fn episodes(cycles: &[Cycle]) -> Vec<Episode> {
    let mut out: Vec<Episode> = Vec::new();
    let mut prev: Option<Gait> = None;
    for c in cycles {
        match c.gait {
            Some(g) if prev == Some(g) => {
                if let Some(e) = out.last_mut() {
                    e.cycles += 1;
                    e.duration_s = c.end_s - e.start_s;
                }
            }
            Some(g) => out.push(Episode {
                gait: g,
                start_s: c.start_s,
                duration_s: c.end_s - c.start_s,
                cycles: 1,
            }),
            None => {}
        }
        prev = c.gait;
    }
    out
}

/// The (start, end) times of each stance (a run of `true` in `stance`, sampled at `t_s`), merged
/// across swing gaps shorter than `min_gap_s` (0: none merged); a stance still open at the end
/// closes at the last sample. The footfall diagrams of the app and of `plot` both draw these.
pub fn stance_intervals(
    t_s: &[f64],
    stance: impl IntoIterator<Item = bool>,
    min_gap_s: f64,
) -> Vec<(f64, f64)> {
    let mut runs: Vec<(f64, f64)> = Vec::new();
    let mut push = |run: (f64, f64)| match runs.last_mut() {
        Some(last) if run.0 - last.1 < min_gap_s => last.1 = run.1,
        _ => runs.push(run),
    };
    let (mut start, mut last_t) = (None, None);
    for (&t, standing) in t_s.iter().zip(stance) {
        last_t = Some(t);
        match (standing, start) {
            (true, None) => start = Some(t),
            (false, Some(a)) => {
                push((a, t));
                start = None;
            }
            _ => {}
        }
    }
    if let (Some(a), Some(b)) = (start, last_t) {
        push((a, b));
    }
    runs
}
/// Whether each leg is in stance by its toe force (a footfall diagram's row), LF, LH, RF, RH.
pub fn footfalls(normal_forces_n: [f64; 4], threshold_n: f64) -> [bool; 4] {
    normal_forces_n.map(|n| n > threshold_n)
}

/// Streams samples into cycles, episodes and duty factors; holds one record per LF cycle, never
/// the samples themselves (a 5000 s run is 500 000 of them).
#[derive(Clone, Debug)]
pub struct GaitAnalyzer {
    tolerance_rad: f64,
    contact_threshold_n: f64,
    cycles: Vec<Cycle>,
    current: CircularMeanTriple,
    cycle_start_s: Option<f64>,
    last_lf_phase: Option<f64>,
    samples: u64,
    contact_samples: [u64; 4],
    swing_samples: [u64; 4],
    first: Option<StepSample>,
    last: Option<StepSample>,
    forward_m: f64,
    fell_at_s: Option<f64>,
    premise: premise::PremiseStats,
}

#[derive(Clone, Copy, Debug, Default)]
struct CircularMeanTriple([CircularMean; 3]);

impl GaitAnalyzer {
    /// An analyzer with the given classification tolerance and stance threshold.
    pub fn new(tolerance_rad: f64, contact_threshold_n: f64) -> Self {
        GaitAnalyzer {
            tolerance_rad,
            contact_threshold_n,
            cycles: Vec::new(),
            current: CircularMeanTriple::default(),
            cycle_start_s: None,
            last_lf_phase: None,
            samples: 0,
            contact_samples: [0; 4],
            swing_samples: [0; 4],
            first: None,
            last: None,
            forward_m: 0.0,
            fell_at_s: None,
            premise: premise::PremiseStats::new(contact_threshold_n),
        }
    }

    /// Feeds one sample.
    pub fn push(&mut self, s: &StepSample) {
        let lf = s.phases[Leg::LF.index()].rad();
        if let Some(prev) = self.last_lf_phase {
            // LF lift-off: its phase wraps from near 2π to near 0.
            if lf + PI < prev {
                if let Some(start_s) = self.cycle_start_s {
                    let mean_dphi = [0, 1, 2].map(|j| self.current.0[j].mean());
                    self.cycles.push(Cycle {
                        start_s,
                        end_s: s.t_s,
                        mean_dphi,
                        gait: classify(mean_dphi, self.tolerance_rad),
                    });
                }
                self.cycle_start_s = Some(s.t_s);
                self.current = CircularMeanTriple::default();
            }
        }
        self.last_lf_phase = Some(lf);
        self.premise.push(s);
        let dphi = phase_differences(s.phases);
        for (m, d) in self.current.0.iter_mut().zip(dphi) {
            m.add(d);
        }
        self.samples += 1;
        for (i, stance) in footfalls(s.normal_forces_n, self.contact_threshold_n)
            .into_iter()
            .enumerate()
        {
            self.contact_samples[i] += u64::from(stance);
            self.swing_samples[i] += u64::from(s.phases[i].is_swing());
        }
        if self.fell_at_s.is_none() && s.fallen() {
            self.fell_at_s = Some(s.t_s);
        }
        if self.first.is_none() {
            self.first = Some(*s);
        }
        if let Some(prev) = self.last {
            let step = (s.body_position_m - prev.body_position_m).truncate();
            self.forward_m += step.dot(prev.body_heading_xy);
        }
        self.last = Some(*s);
    }

    /// The complete LF cycles so far.
    pub fn cycles(&self) -> &[Cycle] {
        &self.cycles
    }

    /// Episodes of the cycles so far.
    pub fn episodes(&self) -> Vec<Episode> {
        episodes(&self.cycles)
    }

    /// Maintained episodes (more than five cycles).
    pub fn maintained(&self) -> Vec<Episode> {
        self.episodes()
            .into_iter()
            .filter(Episode::maintained)
            .collect()
    }

    /// Fraction of samples each toe touched the floor (force above the threshold).
    pub fn contact_duty(&self) -> [f64; 4] {
        self.contact_samples
            .map(|c| c as f64 / (self.samples.max(1)) as f64)
    }

    /// Fraction of samples each leg's phase was in stance (π ≤ φ < 2π).
    pub fn phase_duty(&self) -> [f64; 4] {
        self.swing_samples
            .map(|c| 1.0 - c as f64 / (self.samples.max(1)) as f64)
    }

    /// Mean forward speed: the body's travel along its own heading (so a robot that turns
    /// still counts its progress), from the first to the last sample.
    pub fn mean_speed_m_s(&self) -> f64 {
        match (self.first, self.last) {
            (Some(a), Some(b)) if b.t_s > a.t_s => self.forward_m / (b.t_s - a.t_s),
            _ => 0.0,
        }
    }

    /// Straight-line distance between the first and last body positions on the floor.
    pub fn net_displacement_m(&self) -> f64 {
        match (self.first, self.last) {
            (Some(a), Some(b)) => (b.body_position_m - a.body_position_m).truncate().length(),
            _ => 0.0,
        }
    }

    /// Did the body tip over at any time?
    pub fn fell(&self) -> bool {
        self.fell_at_s.is_some()
    }

    /// When the body first tipped over, if it did.
    pub fn fell_at_s(&self) -> Option<f64> {
        self.fell_at_s
    }

    /// Samples seen.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// Whether the rule's premise held (swing toes in the air) and what the gait cost, for a
    /// robot of `mass_kg` under `gravity_m_s2` ([`premise`]).
    pub fn premise(&self, mass_kg: f64, gravity_m_s2: f64) -> premise::Premise {
        let duty = premise::Duty {
            contact: self.contact_duty(),
            phase: self.phase_duty(),
        };
        self.premise
            .summary(duty, mass_kg * gravity_m_s2, self.mean_speed_m_s())
    }
}

/// The gait the last LF cycles showed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurrentGait {
    /// The gait of the latest cycle, if it matched one.
    pub gait: Option<Gait>,
    /// Consecutive cycles of it up to now.
    pub cycles: usize,
}

impl CurrentGait {
    /// The gait of the analyzer's latest LF cycle and how many cycles in a row it has held.
    pub fn of(analyzer: &GaitAnalyzer) -> Self {
        let cycles = analyzer.cycles();
        let Some(last) = cycles.last() else {
            return CurrentGait {
                gait: None,
                cycles: 0,
            };
        };
        let held = cycles
            .iter()
            .rev()
            .take_while(|c| c.gait == last.gait)
            .count();
        CurrentGait {
            gait: last.gait,
            cycles: held,
        }
    }
}
