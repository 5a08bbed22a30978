//! The vendored rapier3d's tree-structured multibody mass matrix (vendor/rapier3d,
//! docs/performance.md) computes what rapier 0.36.1's dense one does: the plain mass matrix and the
//! augmented one (with the implicit gyroscopic and Coriolis terms), for random configurations and
//! velocities of the robot and of a deeper chain, within 1e-5 relative error in f32.

use glam::{Quat, Vec3};
use quadgait::model::Robot;
use quadgait::model::build::build_world;
use rapier3d::na::DMatrix;
use rapier3d::prelude::*;

/// A small deterministic generator (xorshift64*), so that a failure replays.
struct Rng(u64);

impl Rng {
    fn next_f32(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
        (x >> 40) as f32 / (1u64 << 24) as f32
    }

    /// Uniform in `[-r, r]`.
    fn sym(&mut self, r: f32) -> f32 {
        (2.0 * self.next_f32() - 1.0) * r
    }

    fn vec3(&mut self, r: f32) -> Vec3 {
        Vec3::new(self.sym(r), self.sym(r), self.sym(r))
    }
}

/// The largest error of `a` against the reference `b`, entry by entry, relative to the scale of
/// that entry's row and column in `b`: `max |a_ij - b_ij| / sqrt(max_k |b_ik| · max_k |b_kj|)`.
/// This is blind to the units of each DoF (metres or radians) and does not let the free body's
/// large entries hide an error in a small one, e.g. between two knees.
fn rel_err(a: &DMatrix<f32>, b: &DMatrix<f32>) -> f32 {
    assert_eq!(a.shape(), b.shape());
    let (rows, cols) = b.shape();
    let row_max: Vec<f32> = (0..rows).map(|r| b.row(r).amax()).collect();
    let col_max: Vec<f32> = (0..cols).map(|c| b.column(c).amax()).collect();
    let mut worst = 0.0f32;
    for c in 0..cols {
        for r in 0..rows {
            // An empty row or column of the reference (e.g. the extra terms of a translation of
            // the free body) must be empty in `a` too, up to the same tolerance.
            let scale = (row_max[r] * col_max[c]).sqrt().max(f32::MIN_POSITIVE);
            let err = (a[(r, c)] - b[(r, c)]).abs();
            worst = worst.max(if err == 0.0 { 0.0 } else { err / scale });
        }
    }
    worst
}

const TOLERANCE: f32 = 1e-5;

/// Puts the multibody of `handle` in `samples` random states (coordinates moved by up to
/// `pos_range`, velocities up to `vel_range` per DoF) and checks the two assemblies against each
/// other at the time steps the simulation uses and at a large one, where the gyroscopic and
/// Coriolis terms weigh as much as the inertia. Returns the largest errors seen:
/// `[mass, augmented mass, augmented minus plain]`.
fn check_states(
    world: &mut PhysicsWorld,
    handle: MultibodyJointHandle,
    seed: u64,
    samples: usize,
    pos_range: f32,
    vel_range: f32,
) -> [f32; 3] {
    let mut rng = Rng(seed);
    let mut worst = [0.0f32; 3];
    // Settle the root's kind (a fixed root has no DoF) before sizing the random states.
    if let Some((mb, _)) = world.multibody_joints.get_mut(handle) {
        mb.forward_kinematics(&world.bodies, true);
    }
    for _ in 0..samples {
        let (mb, _) = world
            .multibody_joints
            .get_mut(handle)
            .expect("multibody of the handle");
        let ndofs = mb.ndofs();
        let disp: Vec<f32> = (0..ndofs).map(|_| rng.sym(pos_range)).collect();
        mb.apply_displacements(&disp);
        for v in mb.generalized_velocity_mut().iter_mut() {
            *v = rng.sym(vel_range);
        }
        for dt in [0.002, 0.01, 1.0] {
            let [m, acc, m_ref, acc_ref] =
                mb.mass_matrices_with_dense_reference(&mut world.bodies, dt);
            let errs = [
                rel_err(&m, &m_ref),
                rel_err(&acc, &acc_ref),
                if dt >= 1.0 {
                    // Only meaningful where the extra terms are not swamped by the inertia.
                    rel_err(&(&acc - &m), &(&acc_ref - &m_ref))
                } else {
                    0.0
                },
            ];
            for (w, e) in worst.iter_mut().zip(errs) {
                assert!(e.is_finite(), "non-finite error");
                *w = w.max(e);
            }
            // The plain mass matrix is symmetric in both.
            assert!(rel_err(&m.transpose(), &m) <= TOLERANCE);
        }
    }
    worst
}

#[test]
fn tree_mass_matrix_matches_dense_reference_for_the_robot() {
    let robot = Robot::load_default().expect("shipped robot loads");
    let (mut world, handles) = build_world(&robot, [[0.3, -0.6]; 4], 0.15).expect("world");
    let ndofs = world
        .multibody_joints
        .get(handles.hips[0].multibody().expect("a multibody robot"))
        .map(|(mb, _)| (mb.ndofs(), mb.num_links()))
        .expect("multibody");
    assert_eq!(ndofs, (14, 9), "free body, 4 legs x 2 revolute joints");
    let worst = check_states(
        &mut world,
        handles.hips[0].multibody().expect("a multibody robot"),
        0x5eed_0001,
        200,
        1.5,
        8.0,
    );
    eprintln!(
        "robot: max relative error M {:.2e}, M_aug {:.2e}, M_aug - M {:.2e}",
        worst[0], worst[1], worst[2]
    );
    assert!(worst.iter().all(|e| *e <= TOLERANCE), "{worst:?}");
}

/// A serial chain of `links.len()` links hanging from `root`, with the given joints, every body a
/// box of random size off its joint and tilted, so that inertias are full 3x3 matrices in the
/// world frame and centres of mass are off the joint axes.
fn chain_world(
    root: RigidBodyBuilder,
    joints: &[GenericJoint],
    seed: u64,
) -> (PhysicsWorld, MultibodyJointHandle) {
    let mut rng = Rng(seed);
    let mut world = PhysicsWorld::new();
    let add_body = |world: &mut PhysicsWorld, rb: RigidBodyBuilder, rng: &mut Rng| {
        let h = world.bodies.insert(rb);
        let half = Vec3::new(
            0.02 + 0.1 * rng.next_f32(),
            0.02 + 0.1 * rng.next_f32(),
            0.02 + 0.1 * rng.next_f32(),
        );
        let rot = Quat::from_scaled_axis(rng.vec3(1.5));
        let collider = ColliderBuilder::cuboid(half.x, half.y, half.z)
            .density(500.0 + 2000.0 * rng.next_f32())
            .position(Pose::from_parts(rng.vec3(0.05), rot));
        world
            .colliders
            .insert_with_parent(collider, h, &mut world.bodies);
        h
    };
    let mut parent = add_body(&mut world, root, &mut rng);
    let mut last = None;
    for joint in joints {
        let child = add_body(&mut world, RigidBodyBuilder::dynamic(), &mut rng);
        let mut joint = *joint;
        joint.set_local_anchor1(rng.vec3(0.1) + Vec3::new(0.0, 0.0, -0.15));
        joint.set_local_anchor2(rng.vec3(0.05));
        last = world
            .multibody_joints
            .insert(parent, child, joint, true)
            .or(last);
        parent = child;
    }
    (world, last.expect("chain joints inserted"))
}

fn six_joint_chain() -> Vec<GenericJoint> {
    vec![
        RevoluteJointBuilder::new(Vec3::Y).build().into(),
        SphericalJointBuilder::new().build().into(),
        RevoluteJointBuilder::new(Vec3::new(1.0, 1.0, 0.0).normalize())
            .build()
            .into(),
        PrismaticJointBuilder::new(Vec3::Z).build().into(),
        RevoluteJointBuilder::new(Vec3::X).build().into(),
        SphericalJointBuilder::new().build().into(),
    ]
}

#[test]
fn tree_mass_matrix_matches_dense_reference_for_a_free_six_link_chain() {
    let (mut world, handle) = chain_world(RigidBodyBuilder::dynamic(), &six_joint_chain(), 7);
    let ndofs = world
        .multibody_joints
        .get(handle)
        .map(|(mb, _)| (mb.ndofs(), mb.num_links()))
        .expect("multibody");
    assert_eq!(ndofs, (6 + 1 + 3 + 1 + 1 + 1 + 3, 7));
    let worst = check_states(&mut world, handle, 0x5eed_0002, 200, 1.0, 6.0);
    eprintln!(
        "free chain: max relative error M {:.2e}, M_aug {:.2e}, M_aug - M {:.2e}",
        worst[0], worst[1], worst[2]
    );
    assert!(worst.iter().all(|e| *e <= TOLERANCE), "{worst:?}");
}

#[test]
fn tree_mass_matrix_matches_dense_reference_for_a_fixed_six_link_chain() {
    let (mut world, handle) = chain_world(RigidBodyBuilder::fixed(), &six_joint_chain(), 11);
    let worst = check_states(&mut world, handle, 0x5eed_0003, 200, 1.0, 6.0);
    let ndofs = world
        .multibody_joints
        .get(handle)
        .map(|(mb, _)| mb.ndofs())
        .expect("multibody");
    assert_eq!(ndofs, 1 + 3 + 1 + 1 + 1 + 3, "a fixed root has no DoF");
    eprintln!(
        "fixed chain: max relative error M {:.2e}, M_aug {:.2e}, M_aug - M {:.2e}",
        worst[0], worst[1], worst[2]
    );
    assert!(worst.iter().all(|e| *e <= TOLERANCE), "{worst:?}");
}
