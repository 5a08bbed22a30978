//! Forces from outside the robot, the first thing an audience asks of a gait ("does it recover
//! after a push?"): a **push** — a constant force on the body structure's centre of mass for a
//! while, so its impulse is F·Δt — and a **drag spring**, a point of any part pulled toward a
//! target as MuJoCo's viewer (Ctrl+drag) and rapier's testbed (grab) let one do by hand. Both are
//! applied before every physics step, and what they applied is recorded with each step's sample.

use glam::{DVec3, Vec3};
use rapier3d::prelude::*;

use super::Simulation;
use crate::model::input::Malformed;

/// A push: `force_n` on the body's centre of mass from `at_s` for `duration_s` (whole control
/// steps, so the impulse delivered is exactly `force_n × steps × dt`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Push {
    /// When it starts, seconds of simulated time.
    pub at_s: f64,
    /// The force, newtons, world axes (x forward at the start, y to the left, z up).
    pub force_n: DVec3,
    /// How long it lasts, seconds.
    pub duration_s: f64,
}

impl Push {
    /// The duration when none is given: 0.1 s, short against a gait cycle (0.3–1 s) so a push is
    /// an impulse to the gait, long against the 10 ms step so it is resolved.
    pub const DEFAULT_DURATION_S: f64 = 0.1;

    /// The push delivering `impulse_ns` (N·s) over `duration_s`.
    pub fn from_impulse(at_s: f64, impulse_ns: DVec3, duration_s: f64) -> Self {
        Push {
            at_s,
            force_n: impulse_ns / duration_s,
            duration_s,
        }
    }

    /// The control steps it acts for at a step of `dt_s`: its duration rounded to whole steps,
    /// at least one ([`Simulation::start_push`]).
    pub fn steps(&self, dt_s: f64) -> u64 {
        (self.duration_s / dt_s).round().max(1.0) as u64
    }

    /// The push as it is applied when it starts before step `at_step` of `dt_s`: at that step's
    /// time, for its whole steps, so its time, duration and impulse are reported as applied.
    pub fn on_grid(&self, at_step: u64, dt_s: f64) -> Push {
        Push {
            at_s: at_step as f64 * dt_s,
            force_n: self.force_n,
            duration_s: self.steps(dt_s) as f64 * dt_s,
        }
    }

    /// F·Δt, N·s.
    pub fn impulse_ns(&self) -> DVec3 {
        self.force_n * self.duration_s
    }

    /// Parses `AT_S:FX,FY,FZ[:DURATION_S]` (newtons, seconds), e.g. `100:3,0,0` (3 N forward for
    /// 0.1 s) or `100:0,2,0:0.2` (2 N to the left for 0.2 s).
    pub fn parse(s: &str) -> Result<Self, Malformed> {
        let form = "expected AT_S:FX,FY,FZ[:DURATION_S] (newtons, seconds), e.g. 100:3,0,0";
        let parts: Vec<&str> = s.split(':').collect();
        if !(2..=3).contains(&parts.len()) {
            return Err(Malformed(format!("'{s}': {form}")));
        }
        let number = |text: &str, what: &str| -> Result<f64, Malformed> {
            text.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    Malformed(format!(
                        "'{text}' is not a finite {what} (in '{s}'; {form})"
                    ))
                })
        };
        let at_s = number(parts[0], "time")?;
        if at_s < 0.0 {
            return Err(Malformed(format!(
                "a push at {at_s} s is before the start (in '{s}')"
            )));
        }
        let f: Vec<f64> = parts[1]
            .split(',')
            .map(|c| number(c, "force"))
            .collect::<Result<_, _>>()?;
        let [fx, fy, fz] = f[..] else {
            return Err(Malformed(format!(
                "'{}' is not three forces FX,FY,FZ (in '{s}')",
                parts[1]
            )));
        };
        let force_n = DVec3::new(fx, fy, fz);
        if force_n.length() > MAX_PUSH_N {
            return Err(Malformed(format!(
                "a push of {:.0} N is more than {MAX_PUSH_N} N (the robot weighs about 10 N)",
                force_n.length()
            )));
        }
        let duration_s = match parts.get(2) {
            Some(d) => number(d, "duration")?,
            None => Self::DEFAULT_DURATION_S,
        };
        if !(duration_s > 0.0 && duration_s <= MAX_PUSH_S) {
            return Err(Malformed(format!(
                "a push lasting {duration_s} s must last more than 0 and at most {MAX_PUSH_S} s"
            )));
        }
        Ok(Push {
            at_s,
            force_n,
            duration_s,
        })
    }

    /// The push in `--push`'s syntax, read back exactly by [`Push::parse`].
    pub fn to_arg(&self) -> String {
        let f = self.force_n;
        format!("{}:{},{},{}:{}", self.at_s, f.x, f.y, f.z, self.duration_s)
    }

    /// "push at 100.00 s: (3.00, 0.00, 0.00) N for 0.10 s = 0.300 N·s" (times to the 10 ms step).
    pub fn describe(&self) -> String {
        let f = self.force_n;
        format!(
            "push at {:.2} s: ({:.2}, {:.2}, {:.2}) N for {:.2} s = {:.3} N s",
            self.at_s,
            f.x,
            f.y,
            f.z,
            self.duration_s,
            self.impulse_ns().length()
        )
    }
}

/// Largest push force accepted, newtons: 100× the robot's weight.
pub const MAX_PUSH_N: f64 = 1000.0;

/// Longest push accepted, seconds.
pub const MAX_PUSH_S: f64 = 60.0;

/// The drag spring's stiffness, N/m: 1 cm of pull is 1 N, a tenth of the robot's weight — enough
/// to tip it with a hand's movement, gentle at a few millimetres.
pub const DRAG_STIFFNESS_N_PER_M: f64 = 100.0;

/// The drag spring's damping on the grabbed point's velocity, N·s/m: near critical for the 1 kg
/// robot on the spring (2·√(k·m) = 20), halved so the pull still feels springy.
pub const DRAG_DAMPING_N_S_PER_M: f64 = 10.0;

/// The drag spring's force is capped at this, newtons (a far-off target must not fling the robot
/// through the floor).
pub const MAX_DRAG_N: f64 = 20.0;

/// A part's point pulled toward a target by a damped spring.
#[derive(Clone, Copy, Debug)]
struct Drag {
    body: RigidBodyHandle,
    /// The grabbed point in the part's frame.
    local_point: Vec3,
    target_m: DVec3,
}

/// Where an outside force acts now, for drawing it (an arrow from `at_m` along `force_n`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AppliedForce {
    /// The point it acts at, world, metres.
    pub at_m: Vec3,
    /// The force, newtons.
    pub force_n: Vec3,
    /// For a drag, the target the point is pulled toward.
    pub target_m: Option<Vec3>,
}

/// The outside forces a simulation applies: at most one push and one drag at a time.
#[derive(Clone, Debug, Default)]
pub(super) struct Perturbation {
    push_force_n: DVec3,
    push_steps_left: u64,
    drag: Option<Drag>,
    /// The bodies given a force in the last physics step, to clear. Only these are touched:
    /// rapier re-derives every body handed out mutably, which would slow every unpushed step.
    forced: Vec<RigidBodyHandle>,
}

impl Simulation {
    /// Starts `push` now (its `at_s` is the caller's to honour): its force acts for
    /// `round(duration / dt)` control steps, at least one. A new push replaces a running one.
    pub fn start_push(&mut self, push: &Push) {
        let steps = push.steps(self.dt_s());
        self.perturbation.push_force_n = push.force_n;
        self.perturbation.push_steps_left = steps;
    }

    /// Grabs the robot where the ray from `origin_m` along `direction` first hits one of its
    /// parts (the floor is never grabbed), and returns the grabbed point. The point is then
    /// pulled toward [`Simulation::drag_to`]'s target, which starts at the point itself.
    pub fn grab(&mut self, origin_m: DVec3, direction: DVec3) -> Option<DVec3> {
        let world = self.world();
        let ray = Ray::new(origin_m.as_vec3(), direction.normalize_or_zero().as_vec3());
        let (collider, toi) = world.cast_ray(&ray, 100.0, true, QueryFilter::exclude_fixed())?;
        let body = world.colliders.get(collider)?.parent()?;
        let hit = ray.point_at(toi);
        let local_point = world.bodies[body].position().inverse_transform_point(hit);
        self.perturbation.drag = Some(Drag {
            body,
            local_point,
            target_m: hit.as_dvec3(),
        });
        Some(hit.as_dvec3())
    }

    /// Moves the grabbed point's target (nothing when nothing is grabbed).
    pub fn drag_to(&mut self, target_m: DVec3) {
        if let Some(d) = &mut self.perturbation.drag {
            d.target_m = target_m;
        }
    }

    /// Lets go of the grabbed point.
    pub fn release(&mut self) {
        self.perturbation.drag = None;
    }

    /// Whether a point is grabbed.
    pub fn is_grabbed(&self) -> bool {
        self.perturbation.drag.is_some()
    }

    /// The outside forces acting now, for drawing: the drag (at its point) and the push (at the
    /// body's centre of mass).
    pub fn applied_forces(&self) -> Vec<AppliedForce> {
        let mut out = Vec::new();
        if let Some(d) = self.perturbation.drag {
            let (at, force) = self.drag_force(&d);
            out.push(AppliedForce {
                at_m: at,
                force_n: force,
                target_m: Some(d.target_m.as_vec3()),
            });
        }
        if self.perturbation.push_steps_left > 0 {
            let body = &self.world().bodies[self.handles().body];
            out.push(AppliedForce {
                at_m: body.center_of_mass(),
                force_n: self.perturbation.push_force_n.as_vec3(),
                target_m: None,
            });
        }
        out
    }

    /// The drag spring's point (world) and force: k·(target − point) − c·v, capped.
    fn drag_force(&self, d: &Drag) -> (Vec3, Vec3) {
        let body = &self.world().bodies[d.body];
        let at = body.position().transform_point(d.local_point);
        let v = body.velocity_at_point(at);
        let f = (d.target_m - at.as_dvec3()) * DRAG_STIFFNESS_N_PER_M
            - v.as_dvec3() * DRAG_DAMPING_N_S_PER_M;
        (at, f.clamp_length_max(MAX_DRAG_N).as_vec3())
    }

    /// Sets this physics step's outside forces on the bodies (clearing the last step's) and
    /// returns their sum, newtons.
    pub(super) fn apply_perturbation(&mut self) -> DVec3 {
        let body = self.handles().body;
        let drag = self
            .perturbation
            .drag
            .map(|d| (d.body, self.drag_force(&d)));
        let push =
            (self.perturbation.push_steps_left > 0).then_some(self.perturbation.push_force_n);
        let cleared = std::mem::take(&mut self.perturbation.forced);
        let world = &mut self.world;
        for handle in cleared {
            if let Some(rb) = world.bodies.get_mut(handle) {
                rb.reset_forces(false);
                rb.reset_torques(false);
            }
        }
        let mut total = DVec3::ZERO;
        let mut forced = Vec::new();
        if let Some(f) = push {
            world.bodies[body].add_force(f.as_vec3(), true);
            forced.push(body);
            total += f;
        }
        if let Some((handle, (at, f))) = drag {
            world.bodies[handle].add_force_at_point(f, at, true);
            forced.push(handle);
            total += f.as_dvec3();
        }
        self.perturbation.forced = forced;
        total
    }

    /// Counts down the push at the end of a control step.
    pub(super) fn end_perturbation_step(&mut self) {
        let p = &mut self.perturbation;
        p.push_steps_left = p.push_steps_left.saturating_sub(1);
    }
}
