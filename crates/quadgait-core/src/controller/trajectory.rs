//! The toe trajectory and its target points (Fig. 6a, which the text does not give; the shape is
//! our documented choice in `[trajectory]` of the robot config). Each target point carries its
//! phase and its joint angles, solved once by inverse kinematics: the controller moves between
//! target points in joint space, as the paper's servos do.

use std::f64::consts::PI;

use glam::DVec2;

use super::kinematics::{JointAngles, LegGeometry};
use crate::model::ConfigError;
use crate::model::Leg;
use crate::model::config::{RobotConfig, SwingShape};

/// One target point of the cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetPoint {
    /// Phase of this point, in [0, 2π): swing 0 ≤ φ < π, stance π ≤ φ < 2π.
    pub phase_rad: f64,
    /// Toe centre in the leg plane (x forward, z up from the hip axis).
    pub toe_m: DVec2,
    /// Joint angles that reach it.
    pub joints: JointAngles,
}

/// The closed cycle of target points of one leg, by increasing phase, starting at lift-off (φ = 0).
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// The points; the cycle closes from the last back to the first.
    pub points: Vec<TargetPoint>,
    /// Index of the mid-stance point (φ = 3π/2), where every leg starts (section 4).
    pub mid_stance: usize,
}

impl Trajectory {
    /// The trajectory of `leg` under `config`: lift-off at the rear of the stance line, a raised
    /// swing forward to touchdown (see [`SwingShape`]), then the stance line back, with target
    /// points at equal phase steps within swing and within stance.
    pub fn of(config: &RobotConfig, leg: Leg) -> Result<Self, ConfigError> {
        let t = &config.trajectory;
        let geometry = LegGeometry::of(config, leg);
        let (centre_mm, length_mm) = if leg.is_front() {
            (t.stance_centre_front_mm, t.stance_length_front_mm)
        } else {
            (t.stance_centre_hind_mm, t.stance_length_hind_mm)
        };
        let z_mm = -(t.stance_height_mm - config.leg.toe_radius_mm);
        let (rear_mm, front_mm) = (centre_mm - length_mm / 2.0, centre_mm + length_mm / 2.0);
        let solve = |phase_rad: f64, x_mm: f64, z_mm: f64| {
            let toe_m = DVec2::new(x_mm, z_mm) * 1e-3;
            let joints = geometry
                .inverse(toe_m)
                .ok_or(ConfigError::Unreachable { x_mm, z_mm })?;
            Ok::<_, ConfigError>(TargetPoint {
                phase_rad,
                toe_m,
                joints,
            })
        };
        let lift_off = solve(0.0, rear_mm, z_mm)?;
        let touchdown = solve(PI, front_mm, z_mm)?;
        let mut points = vec![lift_off];
        for k in 1..=t.swing_points {
            let u = k as f64 / (t.swing_points + 1) as f64;
            let phase_rad = PI * u;
            points.push(match t.swing_shape {
                SwingShape::Cartesian => solve(
                    phase_rad,
                    rear_mm + length_mm * u,
                    z_mm + t.swing_clearance_mm * (PI * u).sin(),
                )?,
                SwingShape::LiftFirst => {
                    // u of the inner points spread over the forward move; the first and last
                    // inner points sit straight above lift-off and touchdown.
                    let inner = t.swing_points.max(2) - 1;
                    let along = (k - 1) as f64 / inner as f64;
                    solve(
                        phase_rad,
                        rear_mm + length_mm * along.min(1.0),
                        z_mm + t.swing_clearance_mm,
                    )?
                }
                SwingShape::JointSpace => {
                    let (a, b) = (lift_off.joints, touchdown.joints);
                    let joints = JointAngles {
                        hip_rad: a.hip_rad + (b.hip_rad - a.hip_rad) * u,
                        knee_rad: a.knee_rad
                            + (b.knee_rad - a.knee_rad) * u
                            + geometry.knee_sign
                                * t.swing_knee_lift_deg.to_radians()
                                * (PI * u).sin(),
                    };
                    TargetPoint {
                        phase_rad,
                        toe_m: geometry.forward(joints),
                        joints,
                    }
                }
            });
        }
        points.push(touchdown);
        let segments = t.stance_points - 1;
        for j in 1..segments {
            let u = j as f64 / segments as f64;
            points.push(solve(
                PI + PI * u,
                front_mm - length_mm * u,
                z_mm - t.stance_sag_mm * (PI * u).sin(),
            )?);
        }
        let mid_stance = 1 + t.swing_points + segments / 2;
        Ok(Trajectory { points, mid_stance })
    }

    /// The segment containing phase `phase_rad` and the joint angles there (joint-space
    /// interpolation by phase): `(index of the point the leg is heading to, joints)`.
    pub fn locate(&self, phase_rad: f64) -> (usize, JointAngles) {
        let phi = phase_rad.rem_euclid(2.0 * PI);
        for i in 0..self.points.len() {
            let to = self.next_index(i);
            let (a, b) = (self.points[i].phase_rad, self.phase_at_end(to));
            if phi >= a && phi < b {
                let u = (phi - a) / (b - a);
                let (qa, qb) = (self.points[i].joints, self.points[to].joints);
                let q = JointAngles {
                    hip_rad: qa.hip_rad + (qb.hip_rad - qa.hip_rad) * u,
                    knee_rad: qa.knee_rad + (qb.knee_rad - qa.knee_rad) * u,
                };
                return (to, q);
            }
        }
        (self.next_index(0), self.points[0].joints)
    }

    /// Number of target points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Always false: a trajectory has at least five points.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The point after `index`, cyclically.
    pub fn next_index(&self, index: usize) -> usize {
        (index + 1) % self.points.len()
    }

    /// Phase at the end of the segment that ends at `index` (2π for the closing segment).
    pub fn phase_at_end(&self, index: usize) -> f64 {
        if index == 0 {
            2.0 * PI
        } else {
            self.points[index].phase_rad
        }
    }

    /// The phase duty factor the rule gives this trajectory when the swing is unloaded and the
    /// stance toe carries `stance_force_n` (issue 20's duty bound): the stance takes
    /// `stance travel / θ'` actuations of T1 + N·σ' (Eq. 5), the swing `swing travel / θ'` of T1,
    /// so stance/swing = r·(1 + σ'N/T1) = x with r the travel ratio, and the duty is x/(1 + x),
    /// whatever θ'. A loaded swing only lowers it.
    pub fn unloaded_swing_phase_duty(
        &self,
        params: crate::controller::GaitParams,
        stance_force_n: f64,
    ) -> f64 {
        let (swing, stance) = self.joint_travel_rad();
        let x = stance / swing * params.period_s(stance_force_n) / params.period_s(0.0);
        x / (1.0 + x)
    }

    /// Joint travel of the whole cycle: the sum over segments of the longer joint's way, for
    /// swing (φ < π) and stance. Their ratio sets the duty factor of an unloaded rule.
    pub fn joint_travel_rad(&self) -> (f64, f64) {
        let mut swing = 0.0;
        let mut stance = 0.0;
        for (i, p) in self.points.iter().enumerate() {
            let q = self.points[self.next_index(i)].joints;
            let d = (q.hip_rad - p.joints.hip_rad)
                .abs()
                .max((q.knee_rad - p.joints.knee_rad).abs());
            if p.phase_rad < PI {
                swing += d;
            } else {
                stance += d;
            }
        }
        (swing, stance)
    }
}
