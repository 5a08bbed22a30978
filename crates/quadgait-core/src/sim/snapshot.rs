//! One instant of a simulation as plain data — what the renderer, the UI and the capture command
//! see of it. No rapier type crosses this boundary: parts are glam transforms, legs carry their
//! joint angles, normal force and phase.

use glam::{Affine3A, Vec3};

use crate::controller::{GaitRule, JointAngles, Phase};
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
    /// Each leg's joint targets from the rule (what the servos are told), LF, LH, RF, RH.
    pub joint_targets: [JointAngles; 4],
    /// Each joint's servo torque, N·m, `[hip, knee]` per leg.
    pub joint_torques_nm: [[f64; 2]; 4],
    /// The whole robot's centre of mass, world metres.
    pub centre_of_mass_m: Vec3,
    /// Each toe's lowest point, world metres: where it touches the floor in stance.
    pub toe_bottoms_m: [Vec3; 4],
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
    /// The mass-weighted mean of every rigid body's centre of mass (the floor is a collider on
    /// no body), world metres.
    pub fn centre_of_mass_m(&self) -> Vec3 {
        let (mut weighted, mut total) = (Vec3::ZERO, 0.0f32);
        for (_, rb) in self.world().bodies.iter() {
            let m = rb.mass();
            weighted += rb.center_of_mass() * m;
            total += m;
        }
        if total > 0.0 {
            weighted / total
        } else {
            Vec3::ZERO
        }
    }

    /// Each toe's lowest point: below its collider's centre, at the bottom of its bounding box.
    pub fn toe_bottoms_m(&self) -> [Vec3; 4] {
        Leg::ALL.map(|leg| {
            self.world()
                .colliders
                .get(self.handles().toes[leg.index()])
                .map_or(Vec3::ZERO, |c| {
                    let centre = c.position().translation;
                    Vec3::new(centre.x, centre.y, c.compute_aabb().mins.z)
                })
        })
    }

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
            joint_targets: self.controller().joint_targets(),
            joint_torques_nm: self.joint_torques_nm(),
            centre_of_mass_m: self.centre_of_mass_m(),
            toe_bottoms_m: self.toe_bottoms_m(),
        }
    }
}
