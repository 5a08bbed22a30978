//! Planar two-link leg kinematics in the leg's plane: x forward and z up from the hip axis, to
//! the toe sphere's centre. Angles are measured from straight down; positive swings the toe
//! forward (the joints turn about −y, see `model::build::JOINT_AXIS`).

use glam::DVec2;

use crate::model::Leg;
use crate::model::config::{KneeDirection, RobotConfig};

/// The two joint angles of one leg.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointAngles {
    /// Hip (body → Part 1), radians from straight down.
    pub hip_rad: f64,
    /// Knee (Part 1 → Part 2), radians relative to the thigh.
    pub knee_rad: f64,
}

impl JointAngles {
    /// As an array `[hip, knee]`.
    pub fn to_array(self) -> [f64; 2] {
        [self.hip_rad, self.knee_rad]
    }

    /// From an array `[hip, knee]`.
    pub fn from_array(a: [f64; 2]) -> Self {
        JointAngles {
            hip_rad: a[0],
            knee_rad: a[1],
        }
    }
}

/// One leg's link lengths and knee branch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegGeometry {
    /// Hip axis to knee axis.
    pub thigh_m: f64,
    /// Knee axis to toe centre.
    pub shank_m: f64,
    /// +1 when the knee points backward (knee angle > 0), −1 forward.
    pub knee_sign: f64,
}

impl LegGeometry {
    /// The geometry of `leg` in a robot configuration.
    pub fn of(config: &RobotConfig, leg: Leg) -> Self {
        let dir = if leg.is_front() {
            config.leg.knee_front
        } else {
            config.leg.knee_hind
        };
        LegGeometry {
            thigh_m: config.leg.thigh_length_mm * 1e-3,
            shank_m: config.leg.shank_length_mm * 1e-3,
            knee_sign: match dir {
                KneeDirection::Backward => 1.0,
                KneeDirection::Forward => -1.0,
            },
        }
    }

    /// Toe centre for the given joint angles.
    pub fn forward(&self, q: JointAngles) -> DVec2 {
        let a = q.hip_rad;
        let b = q.hip_rad + q.knee_rad;
        DVec2::new(
            self.thigh_m * a.sin() + self.shank_m * b.sin(),
            -self.thigh_m * a.cos() - self.shank_m * b.cos(),
        )
    }

    /// Knee position for the given joint angles.
    pub fn knee(&self, q: JointAngles) -> DVec2 {
        DVec2::new(
            self.thigh_m * q.hip_rad.sin(),
            -self.thigh_m * q.hip_rad.cos(),
        )
    }

    /// Joint angles that put the toe centre at `toe`, on this leg's knee branch; `None` when the
    /// point is out of reach (or so close to the hip that the leg would fold onto itself).
    pub fn inverse(&self, toe: DVec2) -> Option<JointAngles> {
        let (l1, l2) = (self.thigh_m, self.shank_m);
        let d2 = toe.length_squared();
        let cos_knee = (d2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
        if !(-1.0..=1.0).contains(&cos_knee) || !cos_knee.is_finite() {
            return None;
        }
        let knee = self.knee_sign * cos_knee.acos();
        let hip = toe.x.atan2(-toe.y) - (l2 * knee.sin()).atan2(l1 + l2 * knee.cos());
        Some(JointAngles {
            hip_rad: hip,
            knee_rad: knee,
        })
    }
}
