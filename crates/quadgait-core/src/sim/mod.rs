//! The simulation: owns the rapier world of one robot and its gait rule, and advances both by one
//! 10 ms step at a time in the paper's order (section 3.2, Fig. 9): sense each toe's normal force,
//! run the rule, command the servos, step the physics.
//!
//! Everything outside reads plain data from here (`StepSample`); no rapier type leaves this module
//! except through `world()` for tests.

use glam::DVec3;
use rapier3d::prelude::*;

use crate::controller::{Controller, GaitParams, GaitRule, JointAngles, Phase};
use crate::model::build::{RobotHandles, build_world};
use crate::model::config::{ControllerConfig, SensedForce};
use crate::model::{ConfigError, Leg, Robot};
use sensing::ForceSensor;

mod impulse_joints;
mod perturb;
mod sensing;
mod servo;
mod snapshot;
pub use perturb::{
    AppliedForce, DRAG_DAMPING_N_S_PER_M, DRAG_STIFFNESS_N_PER_M, MAX_DRAG_N, MAX_PUSH_N,
    MAX_PUSH_S, Push,
};
pub use snapshot::{PartPose, Snapshot};

/// Below this height the body has gone through the floor: the simulation has blown up.
pub const BODY_BELOW_FLOOR_M: f64 = -0.05;

/// The body counts as fallen when its up axis tilts more than this from vertical.
pub const FALLEN_TILT_DEG: f64 = 60.0;

/// The simulation stopped being physical.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// NaN/infinite state or a body below the floor.
    #[error("simulation diverged at t = {t_s:.2} s: {why}")]
    Diverged {
        /// Time of the failed step.
        t_s: f64,
        /// What was seen.
        why: String,
    },
}

/// The physics engine every run steps: rapier3d 0.36.1 as vendored in `vendor/rapier3d`, whose
/// multibody mass matrix is built from the tree's structure (docs/performance.md). Recorded in
/// every table's settings.
pub const PHYSICS_ENGINE: &str = "rapier3d 0.36.1 + vendor/rapier3d.patch (tree mass matrix)";

/// What one step produced, as plain data: the row of a run's CSV.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepSample {
    /// Time at which the forces were sensed and the rule ran.
    pub t_s: f64,
    /// Each leg's phase after the rule ran (LF, LH, RF, RH).
    pub phases: [Phase; 4],
    /// Each toe's sensed normal force.
    pub normal_forces_n: [f64; 4],
    /// Body position (its frame's origin, on the hip axes).
    pub body_position_m: DVec3,
    /// Cosine of the body's tilt from upright (1 = level).
    pub body_up_z: f64,
    /// The body's forward (x) axis projected on the floor, normalised: its heading.
    pub body_heading_xy: glam::DVec2,
    /// The outside force (push and drag, [`Push`]) applied during the step that starts here,
    /// newtons, mean over its physics steps; zero when nothing pushes.
    pub external_force_n: DVec3,
    /// What the simulation measured of the legs' bodies (toe heights, slip, servo power);
    /// `None` for samples read back from a run CSV, which does not carry them.
    pub legs: Option<LegReadings>,
}

/// Measured state of the legs at one step: what shows whether the rule's premise holds (a
/// swinging toe is in the air) and what the gait costs (issue 20's diagnostics; see
/// `analysis::premise`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LegReadings {
    /// Height of each toe's lowest point above the floor (negative: pressed into it), LF, LH,
    /// RF, RH.
    pub toe_clearance_m: [f64; 4],
    /// Horizontal speed of each toe's lowest point: its slip when the toe is on the floor.
    pub toe_slip_m_s: [f64; 4],
    /// Height of each hip axis above the floor (the thigh's frame sits on it): how far the body
    /// sags or tips at that corner.
    pub hip_height_m: [f64; 4],
    /// Mechanical power of the eight servos, Σ|τ·q̇|, mean over the physics steps of the step
    /// that starts here (τ from the law of `servo.model` at the state after each physics step).
    pub servo_power_w: f64,
    /// The floor's normal force on each toe, mean over the physics steps before this sample:
    /// whether the toe is on the floor, whatever the sensor reads (`controller.sensed_force`).
    pub floor_normal_n: [f64; 4],
}

impl StepSample {
    /// Has the body tipped over?
    pub fn fallen(&self) -> bool {
        self.body_up_z < FALLEN_TILT_DEG.to_radians().cos()
    }
}

/// One robot in its world, driven by the paper's rule or the Tegotae rule (`controller.kind`).
pub struct Simulation {
    world: PhysicsWorld,
    handles: RobotHandles,
    controller: Controller,
    dt_s: f64,
    step_index: u64,
    /// The servos: their law and what they were last commanded.
    servos: servo::Servos,
    /// Physics steps per control step (`physics.substeps`).
    substeps: usize,
    /// Each toe's contact force averaged over the last control step's physics steps.
    mean_contact_forces_n: [f64; 4],
    /// The floor's normal force on each toe, mean over the last control step's physics steps
    /// (the premise's measure, [`LegReadings::floor_normal_n`]).
    mean_floor_normal_n: [f64; 4],
    /// The servos' mechanical power averaged over the same physics steps.
    mean_servo_power_w: f64,
    /// The toe forces as the rule's sensor reads them (`controller.force_filter_ms`).
    sensor: ForceSensor,
    /// Pushes and the drag spring.
    perturbation: perturb::Perturbation,
    /// What the toe sensor reads (`controller.sensed_force`).
    sensed_force: SensedForce,
}

/// The joints' start angles: the rule's start targets, each moved by a uniform draw in
/// ±`start_jitter_rad` from a xorshift stream seeded by `start_seed` (an ensemble member,
/// `quadgait_run::run::ensemble`); exactly the targets at no jitter.
fn start_joints_rad(targets: [JointAngles; 4], c: &ControllerConfig) -> [[f32; 2]; 4] {
    use rand_core::{Rng, SeedableRng};
    let mut rng = rand_xorshift::XorShiftRng::seed_from_u64(c.start_seed);
    targets.map(|q| {
        [q.hip_rad, q.knee_rad].map(|angle| {
            // 53 random bits as a fraction in [0, 1), then to [-1, 1).
            let unit = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
            (angle + c.start_jitter_rad * (2.0 * unit - 1.0)) as f32
        })
    })
}

impl Simulation {
    /// A robot standing at its start phases (φ = 3π/2 on every leg by default), driven by the
    /// rule `controller.kind` names; `params` are the paper rule's (stored, unused, by Tegotae).
    pub fn new(robot: &Robot, params: GaitParams) -> Result<Self, ConfigError> {
        let config = &robot.config;
        let controller = Controller::of(config, params)?;
        let start = start_joints_rad(controller.joint_targets(), &config.controller);
        // Toes 0.5 mm above the floor: no initial penetration, no noticeable drop.
        let body_height_m = match &controller {
            Controller::Paper(_) => (config.trajectory.stance_height_mm + 0.5) * 1e-3,
            // The lowest start target (A′ below the ground line at mid-stance) 0.5 mm up.
            Controller::Tegotae(c) => {
                let lowest_m = Leg::ALL
                    .iter()
                    .map(|&leg| c.leg(leg).toe_target_m().y)
                    .fold(f64::INFINITY, f64::min);
                0.5e-3 + config.leg.toe_radius_mm * 1e-3 - lowest_m
            }
        };
        let (world, handles) = build_world(robot, start, body_height_m as f32)?;
        Ok(Simulation {
            world,
            handles,
            controller,
            dt_s: config.physics.dt_ms * 1e-3,
            step_index: 0,
            servos: servo::Servos::of(&config.servo),
            substeps: config.physics.substeps,
            mean_contact_forces_n: [0.0; 4],
            mean_floor_normal_n: [0.0; 4],
            mean_servo_power_w: 0.0,
            sensor: ForceSensor::new(
                config.controller.force_filter_ms * 1e-3,
                config.physics.dt_ms * 1e-3,
            ),
            perturbation: perturb::Perturbation::default(),
            sensed_force: config.controller.sensed_force,
        })
    }

    /// Current time: steps taken × dt.
    pub fn time_s(&self) -> f64 {
        self.step_index as f64 * self.dt_s
    }

    /// The time step.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// The rule's parameters.
    pub fn params(&self) -> GaitParams {
        self.controller.params()
    }

    /// Changes θ', T1, σ' on the running simulation.
    pub fn set_params(&mut self, params: GaitParams) {
        self.controller.set_params(params);
    }

    /// The gait rule, whichever it is: a [`GaitRule`] (bring the trait into scope for
    /// `joint_targets()`, `phases()`, ...), and an enum for rule-specific state.
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    /// The gait rule, writable (e.g. to change the Tegotae parameters while it runs).
    pub fn controller_mut(&mut self) -> &mut Controller {
        &mut self.controller
    }

    /// Normal force each toe receives from the floor (section 3.2: "the normal force that the
    /// toes received from the floor"): the solved contact force averaged over the physics steps
    /// of the last control step (with one physics step per control step, that step's force).
    pub fn sense_normal_forces_n(&self) -> [f64; 4] {
        self.mean_contact_forces_n
    }

    /// Measured joint angles of every leg (not the commands): the multibody's coordinates, or
    /// the impulse joints' bodies' relative rotations.
    pub fn joint_angles(&self) -> [JointAngles; 4] {
        Leg::ALL.map(|leg| {
            let angle = |h| self.joint_state(h).map_or(f64::NAN, |(q, _)| f64::from(q));
            JointAngles {
                hip_rad: angle(self.handles.hips[leg.index()]),
                knee_rad: angle(self.handles.knees[leg.index()]),
            }
        })
    }

    /// One step: sense, run the rule, command the servos, advance the physics by dt. Returns the
    /// sample of the time at which it sensed.
    pub fn step(&mut self) -> Result<StepSample, SimError> {
        let t_s = self.time_s();
        let forces = self.sense_normal_forces_n();
        let sensed = self.sensor.read(forces);
        self.controller.actuate(t_s, sensed);
        let targets = self.controller.joint_targets();
        let mut sample = self.sample_with(t_s, forces);
        self.check(&sample)?;
        // rapier panics on some non-finite states instead of returning them; a blow-up must stop
        // the run with a message, not abort it.
        sample.external_force_n =
            self.advance_physics(Some(targets))
                .map_err(|_| SimError::Diverged {
                    t_s,
                    why: "the physics engine failed on a non-finite state".into(),
                })?;
        if let Some(legs) = sample.legs.as_mut() {
            legs.servo_power_w = self.mean_servo_power_w;
        }
        self.step_index += 1;
        Ok(sample)
    }

    /// Advances the physics by one control step with the servos driven toward `targets` before
    /// each physics step, as [`Simulation::step`] does, but without the rule; for tests of the
    /// servos.
    pub fn step_toward(&mut self, targets: [JointAngles; 4]) {
        if let Err(panic) = self.advance_physics(Some(targets)) {
            std::panic::resume_unwind(panic);
        }
        self.step_index += 1;
    }

    /// Advances the physics alone by one control step (servos keep their targets); for tests of
    /// the body.
    pub fn step_physics_only(&mut self) {
        if let Err(panic) = self.advance_physics(None) {
            std::panic::resume_unwind(panic);
        }
        self.step_index += 1;
    }

    /// The physics steps of one control step (`physics.substeps`): before each, the servos
    /// re-apply `targets` (their torque limit follows the joint within the control step); after
    /// each, the toe forces add to the control step's mean, which is what the rule senses.
    /// Returns the mean outside force applied (pushes, the drag spring).
    fn advance_physics(&mut self, targets: Option<[JointAngles; 4]>) -> std::thread::Result<DVec3> {
        let mut sum_n = [0.0; 4];
        let mut floor_sum_n = [0.0; 4];
        let mut external_n = DVec3::ZERO;
        let mut power_w = 0.0;
        for _ in 0..self.substeps {
            if let Some(targets) = targets {
                self.command_servos(targets);
            }
            external_n += self.apply_perturbation();
            let world = &mut self.world;
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| world.step()))?;
            let floor_n = self.floor_normal_forces_n();
            let sensed_n = match self.sensed_force {
                SensedForce::FloorNormal => floor_n,
                SensedForce::SensorAxis => self.sensor_axis_forces_n(),
            };
            for i in 0..4 {
                sum_n[i] += sensed_n[i];
                floor_sum_n[i] += floor_n[i];
            }
            power_w += self.servo_power_w();
        }
        self.mean_servo_power_w = power_w / self.substeps as f64;
        self.mean_contact_forces_n = sum_n.map(|f| f / self.substeps as f64);
        self.mean_floor_normal_n = floor_sum_n.map(|f| f / self.substeps as f64);
        self.end_perturbation_step();
        Ok(external_n / self.substeps as f64)
    }

    fn sample_with(&self, t_s: f64, forces: [f64; 4]) -> StepSample {
        let body = &self.world.bodies[self.handles.body];
        let p = body.translation();
        let up = body.rotation() * glam::Vec3::Z;
        let fwd = body.rotation() * glam::Vec3::X;
        let heading = glam::DVec2::new(fwd.x.into(), fwd.y.into()).normalize_or_zero();
        StepSample {
            t_s,
            phases: self.controller.phases(),
            normal_forces_n: forces,
            body_position_m: DVec3::new(p.x.into(), p.y.into(), p.z.into()),
            body_up_z: up.z.into(),
            body_heading_xy: heading,
            external_force_n: DVec3::ZERO,
            legs: Some(self.leg_readings()),
        }
    }

    /// The toes' clearance and slip now (the servo power is the step's, filled in by `step`).
    fn leg_readings(&self) -> LegReadings {
        let mut readings = LegReadings {
            floor_normal_n: self.mean_floor_normal_n,
            ..LegReadings::default()
        };
        for (i, &toe) in self.handles.toes.iter().enumerate() {
            let collider = &self.world.colliders[toe];
            let aabb = collider.compute_aabb();
            let lowest = glam::Vec3::new(
                0.5 * (aabb.mins.x + aabb.maxs.x),
                0.5 * (aabb.mins.y + aabb.maxs.y),
                aabb.mins.z,
            );
            let slip = collider.parent().map_or(glam::Vec3::ZERO, |b| {
                self.world.bodies[b].velocity_at_point(lowest)
            });
            readings.toe_clearance_m[i] = f64::from(lowest.z);
            readings.toe_slip_m_s[i] = f64::from(slip.truncate().length());
            readings.hip_height_m[i] =
                f64::from(self.world.bodies[self.handles.thighs[i]].translation().z);
        }
        readings
    }

    /// Steps taken since the start.
    pub fn step_index(&self) -> u64 {
        self.step_index
    }

    /// The current state as a sample (phases and forces as they are now).
    pub fn sample(&self) -> StepSample {
        self.sample_with(self.time_s(), self.sense_normal_forces_n())
    }

    fn check(&self, s: &StepSample) -> Result<(), SimError> {
        let t_s = s.t_s;
        if !s.body_position_m.is_finite() || !s.body_up_z.is_finite() {
            return Err(SimError::Diverged {
                t_s,
                why: "the body's pose is NaN".into(),
            });
        }
        if s.normal_forces_n.iter().any(|f| !f.is_finite()) {
            return Err(SimError::Diverged {
                t_s,
                why: "a toe force is NaN".into(),
            });
        }
        if s.body_position_m.z < BODY_BELOW_FLOOR_M {
            return Err(SimError::Diverged {
                t_s,
                why: format!(
                    "the body is {:.0} mm below the floor",
                    -s.body_position_m.z * 1e3
                ),
            });
        }
        Ok(())
    }

    /// The rapier world, read-only (tests, renderer snapshots).
    pub fn world(&self) -> &PhysicsWorld {
        &self.world
    }

    /// The rapier world, writable: for fault-injection tests and tools that perturb the robot
    /// (a push, a NaN). The rule and the analysis never go through here.
    pub fn world_mut(&mut self) -> &mut PhysicsWorld {
        &mut self.world
    }

    /// The robot's handles in the world.
    pub fn handles(&self) -> &RobotHandles {
        &self.handles
    }

    /// The magnitude of the world's gravity.
    pub fn gravity_m_s2(&self) -> f64 {
        f64::from(self.world.gravity.length())
    }

    /// Total mass of the robot's bodies as rapier sees it.
    pub fn robot_mass_kg(&self) -> f64 {
        std::iter::once(self.handles.body)
            .chain(self.handles.thighs)
            .chain(self.handles.shanks)
            .map(|h| f64::from(self.world.bodies[h].mass()))
            .sum()
    }
}
