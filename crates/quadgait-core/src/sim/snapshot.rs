//! One instant of a simulation as plain data — what the renderer, the UI and the capture command
//! see of it. No rapier type crosses this boundary: parts are glam transforms, legs carry their
//! joint angles, normal force and phase.

use glam::{Affine3A, Vec3};

use crate::controller::{JointAngles, Phase};
use crate::model::{Leg, PartKind};

use super::Simulation;

/// A rigid part where the simulation has put it: its STL's frame in the world (metres).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PartPose {
    /// Which mesh.
    pub kind: PartKind,
    /// The leg it belongs to (`None` for the body and the weight).
    pub leg: Option<Leg>,
    /// Mesh frame → world.
    pub pose: Affine3A,
}

/// Everything a frame needs, copied out of the simulation after a step.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    /// Simulated time.
    pub t_s: f64,
    /// Steps taken since the start.
    pub step_index: u64,
    /// Every part's pose.
    pub parts: Vec<PartPose>,
    /// Each leg's measured joint angles (LF, LH, RF, RH).
    pub joint_angles: [JointAngles; 4],
    /// Each toe's sensed normal force N_i.
    pub normal_forces_n: [f64; 4],
    /// Each leg's phase φ_i.
    pub phases: [Phase; 4],
    /// The body frame's origin.
    pub body_position_m: Vec3,
    /// The outside forces acting now (a push, the drag spring), to draw as arrows.
    pub applied_forces: Vec<super::AppliedForce>,
}

impl Snapshot {
    /// The pose of the body structure (the robot's frame), if present.
    pub fn body_pose(&self) -> Option<Affine3A> {
        self.parts
            .iter()
            .find(|p| p.kind == PartKind::Body)
            .map(|p| p.pose)
    }
}

impl Simulation {
    /// Copies out the current state for drawing.
    pub fn snapshot(&self) -> Snapshot {
        let world = self.world();
        let parts = self
            .handles()
            .parts
            .iter()
            .filter_map(|&(kind, leg, handle)| {
                let pose = world.colliders.get(handle)?.position();
                Some(PartPose {
                    kind,
                    leg,
                    pose: Affine3A::from_rotation_translation(pose.rotation, pose.translation),
                })
            })
            .collect();
        let sample = self.sample();
        Snapshot {
            t_s: sample.t_s,
            step_index: self.step_index(),
            parts,
            joint_angles: self.joint_angles(),
            normal_forces_n: sample.normal_forces_n,
            phases: sample.phases,
            body_position_m: sample.body_position_m.as_vec3(),
            applied_forces: self.applied_forces(),
        }
    }
}
