//! Does the rule's premise hold? The paper's rule slows a leg by the load on its own toe
//! (Eq. 5): a toe in swing (φ < π) is in the air and reads 0 N, a toe in stance carries the body.
//! These statistics say, per leg, how far a run is from that — the mean toe force in swing, the
//! fraction of swing samples touching, the toe's clearance at mid-swing — and what the gait costs:
//! how many toes support the body, how fast a stance toe slips, the servos' power and the cost of
//! transport P/(m·g·v) (the paper's introduction: animals change gait to move efficiently).
//!
//! Statistics over every analysed sample; those needing the body's state (clearance, slip,
//! power) are `None` when the samples did not carry it (a run CSV read back).

use std::f64::consts::PI;

use crate::sim::StepSample;

/// The swing is "unloaded" when every leg's mean swing force is at most this (issue 20, item 3).
pub const UNLOADED_SWING_MAX_N: f64 = 0.1;

/// ... and every leg touches in at most this fraction of its swing samples.
pub const UNLOADED_SWING_MAX_TOUCHING: f64 = 0.10;

/// Mid-swing: phases within this of π/2 (the middle fifth of the swing).
pub const MID_SWING_HALF_WIDTH_RAD: f64 = PI / 10.0;

/// Streams samples into the premise statistics.
#[derive(Clone, Debug, Default)]
pub struct PremiseStats {
    contact_threshold_n: f64,
    samples: u64,
    swing_samples: [u64; 4],
    swing_force_sum_n: [f64; 4],
    swing_touching: [u64; 4],
    /// Samples with 4, 3, 2 and at most 1 toe touching.
    supports: [u64; 4],
    mid_swing_samples: [u64; 4],
    mid_swing_clearance_sum_m: [f64; 4],
    mid_swing_hip_sum_m: [f64; 4],
    stance_slip_sum_m_s: f64,
    stance_slip_samples: u64,
    power_sum_w: f64,
    power_samples: u64,
}

impl PremiseStats {
    /// Statistics that count a toe as touching above `contact_threshold_n`.
    pub fn new(contact_threshold_n: f64) -> Self {
        PremiseStats {
            contact_threshold_n,
            ..PremiseStats::default()
        }
    }

    /// Feeds one sample. A toe's force is the floor's normal force on it where the sample has
    /// body state ([`crate::sim::LegReadings::floor_normal_n`]): the premise is about the toe being on the
    /// floor, not about what the sensor reads. A sample read back from a run CSV has only the
    /// sensed force (the same thing with the default `controller.sensed_force`).
    pub fn push(&mut self, s: &StepSample) {
        self.samples += 1;
        let mut touching_toes = 0;
        for i in 0..4 {
            let n = s
                .legs
                .as_ref()
                .map_or(s.normal_forces_n[i], |l| l.floor_normal_n[i]);
            let touching = n > self.contact_threshold_n;
            touching_toes += usize::from(touching);
            let phase = s.phases[i].rad();
            if phase < PI {
                self.swing_samples[i] += 1;
                self.swing_force_sum_n[i] += n.max(0.0);
                self.swing_touching[i] += u64::from(touching);
            }
            let Some(legs) = &s.legs else { continue };
            if (phase - PI / 2.0).abs() <= MID_SWING_HALF_WIDTH_RAD {
                self.mid_swing_samples[i] += 1;
                self.mid_swing_clearance_sum_m[i] += legs.toe_clearance_m[i];
                self.mid_swing_hip_sum_m[i] += legs.hip_height_m[i];
            }
            if touching && phase >= PI {
                self.stance_slip_samples += 1;
                self.stance_slip_sum_m_s += legs.toe_slip_m_s[i];
            }
        }
        self.supports[4 - touching_toes.clamp(1, 4)] += 1;
        if let Some(legs) = &s.legs {
            self.power_samples += 1;
            self.power_sum_w += legs.servo_power_w;
        }
    }

    /// The statistics so far, with the run's duty factors and the cost of transport for a
    /// robot of `weight_n` moving at `speed_m_s` (none unless it moves forward).
    pub fn summary(&self, duty: Duty, weight_n: f64, speed_m_s: f64) -> Premise {
        let ratio = |a: u64, b: u64| a as f64 / b.max(1) as f64;
        let mean = |sum: f64, n: u64| (n > 0).then(|| sum / n as f64);
        let servo_power_w = mean(self.power_sum_w, self.power_samples);
        Premise {
            duty,
            swing_force_n: std::array::from_fn(|i| {
                self.swing_force_sum_n[i] / self.swing_samples[i].max(1) as f64
            }),
            swing_touching: std::array::from_fn(|i| {
                ratio(self.swing_touching[i], self.swing_samples[i])
            }),
            support_fraction: self.supports.map(|n| ratio(n, self.samples)),
            mid_swing_clearance_mm: std::array::from_fn(|i| {
                mean(self.mid_swing_clearance_sum_m[i], self.mid_swing_samples[i]).map(|m| m * 1e3)
            }),
            mid_swing_hip_height_mm: std::array::from_fn(|i| {
                mean(self.mid_swing_hip_sum_m[i], self.mid_swing_samples[i]).map(|m| m * 1e3)
            }),
            stance_slip_m_s: mean(self.stance_slip_sum_m_s, self.stance_slip_samples),
            servo_power_w,
            cost_of_transport: servo_power_w
                .filter(|_| speed_m_s > 0.0 && weight_n > 0.0)
                .map(|p| p / (weight_n * speed_m_s)),
        }
    }
}

/// Duty factors of the four legs (LF, LH, RF, RH), by toe force and by phase.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Duty {
    /// Fraction of samples the toe touched the floor.
    pub contact: [f64; 4],
    /// Fraction of samples the leg's phase was in stance (π ≤ φ < 2π).
    pub phase: [f64; 4],
}

/// The premise statistics of one run (see the module's doc), legs LF, LH, RF, RH.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Premise {
    /// Duty factors: a dragging swing shows as a contact duty above the phase duty.
    pub duty: Duty,
    /// Mean toe force over the leg's swing samples (φ < π), newtons.
    pub swing_force_n: [f64; 4],
    /// Fraction of the leg's swing samples in which the toe touches.
    pub swing_touching: [f64; 4],
    /// Fraction of samples with 4, 3, 2 and at most 1 toe touching.
    pub support_fraction: [f64; 4],
    /// Mean height of the toe's lowest point above the floor at mid-swing, millimetres.
    pub mid_swing_clearance_mm: [Option<f64>; 4],
    /// Mean height of the leg's hip axis at its mid-swing: against the stance height, how far
    /// that corner of the body has come down.
    pub mid_swing_hip_height_mm: [Option<f64>; 4],
    /// Mean horizontal speed of a touching stance toe's lowest point.
    pub stance_slip_m_s: Option<f64>,
    /// Mean mechanical power of the servos, Σ|τ·q̇|.
    pub servo_power_w: Option<f64>,
    /// P/(m·g·v): the servos' energy per weight and distance; none unless the robot moves forward.
    pub cost_of_transport: Option<f64>,
}

impl Premise {
    /// The largest mean swing force of the four legs.
    pub fn worst_swing_force_n(&self) -> f64 {
        self.swing_force_n.into_iter().fold(0.0, f64::max)
    }

    /// The largest touching fraction of the four swings.
    pub fn worst_swing_touching(&self) -> f64 {
        self.swing_touching.into_iter().fold(0.0, f64::max)
    }

    /// Does the premise hold: every swing unloaded ([`UNLOADED_SWING_MAX_N`],
    /// [`UNLOADED_SWING_MAX_TOUCHING`])?
    pub fn swing_unloaded(&self) -> bool {
        self.worst_swing_force_n() <= UNLOADED_SWING_MAX_N
            && self.worst_swing_touching() <= UNLOADED_SWING_MAX_TOUCHING
    }
}
