//! The toe sensors: what the rule reads as each toe's "normal force" N (section 3.2;
//! `controller.sensed_force`), and the first-order lag of `controller.force_filter_ms`.

use glam::DVec3;
use rapier3d::prelude::*;

use super::Simulation;

/// The toe-force sensor the rule reads: a first-order low-pass of the contact force, one update
/// per step (`y += a·(N − y)`, `a = dt / (τ + dt)`), starting from the first force it sees;
/// τ = 0 passes N through exactly.
#[derive(Clone, Copy, Debug)]
pub(super) struct ForceSensor {
    gain: f64,
    reading_n: Option<[f64; 4]>,
}

impl ForceSensor {
    pub(super) fn new(time_constant_s: f64, dt_s: f64) -> Self {
        ForceSensor {
            gain: dt_s / (time_constant_s + dt_s),
            reading_n: None,
        }
    }

    /// Updates with this step's contact forces and returns the reading.
    pub(super) fn read(&mut self, forces_n: [f64; 4]) -> [f64; 4] {
        let reading = match self.reading_n {
            Some(mut y) if self.gain < 1.0 => {
                for (y, n) in y.iter_mut().zip(forces_n) {
                    *y += self.gain * (n - *y);
                }
                y
            }
            _ => forces_n,
        };
        self.reading_n = Some(reading);
        reading
    }
}

/// The impulse of the floor on the toe over the last physics step, normal and friction, world
/// axes. rapier stores each contact point's normal impulse (summed over its solver substeps)
/// and the last substep's friction impulse as a world vector; the friction is scaled by the
/// ratio of the two normal impulses, so both cover the same time.
fn toe_impulse(pair: &ContactPair, toe: ColliderHandle) -> glam::Vec3 {
    // Impulses are those applied to the pair's first collider, along the normal that points
    // from the first collider to the second.
    let on_toe = if pair.collider1 == toe { 1.0 } else { -1.0 };
    let mut impulse = glam::Vec3::ZERO;
    for manifold in pair.solver_manifolds() {
        for point in &manifold.points {
            let d = &point.data;
            let normal = -manifold.data.normal * d.impulse;
            let friction = if d.warmstart_impulse > 0.0 {
                d.warmstart_tangent_world * (d.impulse / d.warmstart_impulse)
            } else {
                glam::Vec3::ZERO
            };
            impulse += on_toe * (normal + friction);
        }
    }
    impulse
}

impl Simulation {
    /// The floor's normal force on each toe over the last physics step: what
    /// `controller.sensed_force = "floor_normal"` reads, and whether the toe is on the floor.
    pub(super) fn floor_normal_forces_n(&self) -> [f64; 4] {
        let dt = self.world.integration_parameters.dt;
        self.handles.toes.map(|toe| {
            self.world
                .narrow_phase
                .contact_pair(self.handles.floor, toe)
                .map_or(0.0, |pair| f64::from(pair.total_impulse_magnitude() / dt))
        })
    }

    /// The floor's whole force on each toe over the last physics step projected on the shank's
    /// axis, no less than 0: what `controller.sensed_force = "sensor_axis"` reads.
    pub(super) fn sensor_axis_forces_n(&self) -> [f64; 4] {
        let forces = self.toe_contact_forces_n();
        std::array::from_fn(|i| {
            let axis = self.sensor_axis(i).as_dvec3();
            forces[i].dot(axis).max(0.0)
        })
    }

    /// The floor's whole force on each toe over the last physics step (normal and friction),
    /// world axes, newtons.
    pub fn toe_contact_forces_n(&self) -> [DVec3; 4] {
        let dt = self.world.integration_parameters.dt;
        self.handles.toes.map(|toe| {
            self.world
                .narrow_phase
                .contact_pair(self.handles.floor, toe)
                .map_or(DVec3::ZERO, |pair| (toe_impulse(pair, toe) / dt).as_dvec3())
        })
    }

    /// The unit vector from leg `i`'s toe centre up its shank to the knee: the axis of the
    /// three-axis sensor between Part 2 and Part 3 (section 3.1), which turns with the shank.
    fn sensor_axis(&self, i: usize) -> glam::Vec3 {
        let knee = self.world.bodies[self.handles.shanks[i]].translation();
        let toe = self.world.colliders[self.handles.toes[i]].translation();
        (knee - toe).normalize_or_zero()
    }
}

#[cfg(test)]
mod tests {
    use super::ForceSensor;

    #[test]
    fn force_sensor_passes_through_at_zero_time_constant_and_lags_otherwise() {
        let mut direct = ForceSensor::new(0.0, 0.01);
        for f in [[0.1, 0.3, 2.45, 0.0], [0.3, 0.1, 0.0, 4.9]] {
            assert_eq!(direct.read(f), f);
        }
        // τ = 40 ms at 10 ms steps: a = 0.2; starts at the first reading, then y += 0.2 (N − y).
        let mut filtered = ForceSensor::new(0.04, 0.01);
        assert_eq!(filtered.read([1.0; 4]), [1.0; 4]);
        let y = filtered.read([0.0, 2.0, 1.0, 6.0]);
        for (got, want) in y.iter().zip([0.8, 1.2, 1.0, 2.0]) {
            assert!((got - want).abs() < 1e-12, "{y:?}");
        }
        // A step settles towards the new value with time constant τ: after 4τ within 3 % (0.8^16).
        let mut r = [0.0; 4];
        for _ in 0..16 {
            r = filtered.read([0.0; 4]);
        }
        assert!(r[3] < 0.03 * 2.0 && r[3] > 0.0, "{r:?}");
    }
}
