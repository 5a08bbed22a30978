//! The physical range of every robot-config value: wide enough for any small legged robot a
//! user might model (the paper's is 1.0 kg, legs of 60 mm), narrow enough that an absurd value
//! (a 1e308 kg body, 1e6 m/s² gravity) is refused with its range instead of "running".

use super::ConfigError;
use super::config::RobotConfig;

/// An allowed interval; `open_min` excludes `min` itself.
#[derive(Clone, Copy)]
struct Bounds {
    min: f64,
    open_min: bool,
    max: f64,
}

/// `(min, max]`.
const fn above(min: f64, max: f64) -> Bounds {
    Bounds {
        min,
        open_min: true,
        max,
    }
}

/// `[min, max]`.
const fn within(min: f64, max: f64) -> Bounds {
    Bounds {
        min,
        open_min: false,
        max,
    }
}

/// A mass of a part, kg: from a milligram to 100 kg.
const MASS_KG: Bounds = within(1e-6, 100.0);
/// A length, mm: from a micrometre to a metre.
const LENGTH_MM: Bounds = within(1e-3, 1000.0);
/// A position, mm: within a metre of the origin.
const POSITION_MM: Bounds = within(-1000.0, 1000.0);

fn check(key: &str, value: f64, b: Bounds) -> Result<(), ConfigError> {
    let above_min = if b.open_min {
        value > b.min
    } else {
        value >= b.min
    };
    if value.is_finite() && above_min && value <= b.max {
        return Ok(());
    }
    let open = if b.open_min { '(' } else { '[' };
    Err(ConfigError::Range {
        key: key.to_owned(),
        value,
        why: format!("must be in {open}{}, {}]", b.min, b.max),
    })
}

impl RobotConfig {
    /// Checks every value against its physical range; the error names the key and the range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.validate_body()?;
        self.validate_actuation()?;
        self.validate_gait()?;
        self.validate_physics()
    }

    fn validate_body(&self) -> Result<(), ConfigError> {
        let b = &self.body;
        check("body.mass_kg", b.mass_kg, MASS_KG)?;
        check("body.hip_x_mm", b.hip_x_mm, LENGTH_MM)?;
        check("body.hip_y_mm", b.hip_y_mm, LENGTH_MM)?;
        check(
            "body.leg_plane_y_mm",
            b.leg_plane_y_mm,
            within(b.hip_y_mm, 1000.0),
        )?;
        for (i, c) in b.com_mm.iter().enumerate() {
            check(&format!("body.com_mm[{i}]"), *c, POSITION_MM)?;
        }
        check("weight.mass_kg", self.weight.mass_kg, within(0.0, 100.0))?;
        for (i, c) in self.weight.position_mm.iter().enumerate() {
            check(&format!("weight.position_mm[{i}]"), *c, POSITION_MM)?;
        }
        let l = &self.leg;
        check("leg.thigh_mass_kg", l.thigh_mass_kg, MASS_KG)?;
        check("leg.thigh_length_mm", l.thigh_length_mm, LENGTH_MM)?;
        check("leg.shank_mass_kg", l.shank_mass_kg, MASS_KG)?;
        check("leg.shank_length_mm", l.shank_length_mm, LENGTH_MM)?;
        check(
            "leg.shank_com_below_knee_mm",
            l.shank_com_below_knee_mm,
            within(0.0, 1000.0),
        )?;
        check("leg.sensor_mass_kg", l.sensor_mass_kg, within(0.0, 100.0))?;
        check("leg.toe_mass_kg", l.toe_mass_kg, MASS_KG)?;
        check("leg.toe_radius_mm", l.toe_radius_mm, above(0.0, 100.0))
    }

    fn validate_actuation(&self) -> Result<(), ConfigError> {
        let s = &self.servo;
        check(
            "servo.stiffness_nm_per_rad",
            s.stiffness_nm_per_rad,
            above(0.0, 10_000.0),
        )?;
        check(
            "servo.damping_nms_per_rad",
            s.damping_nms_per_rad,
            within(0.0, 1000.0),
        )?;
        check("servo.max_torque_nm", s.max_torque_nm, above(0.0, 1000.0))?;
        check("servo.armature_kgm2", s.armature_kgm2, within(0.0, 1.0))?;
        // inf (no speed limit) is the one non-finite value allowed here.
        if s.no_load_speed_rad_s != f64::INFINITY {
            check(
                "servo.no_load_speed_rad_s",
                s.no_load_speed_rad_s,
                above(0.0, 10_000.0),
            )?;
        }
        check("servo.dead_band_deg", s.dead_band_deg, within(0.0, 10.0))?;
        check("servo.loop_p_gain", s.loop_p_gain, above(0.0, 10.0))?;
        check("servo.loop_step_ms", s.loop_step_ms, above(0.01, 1000.0))?;
        check(
            "servo.loop_max_speed_rad_s",
            s.loop_max_speed_rad_s,
            above(0.0, 10_000.0),
        )?;
        check(
            "servo.loop_velocity_gain_nms_per_rad",
            s.loop_velocity_gain_nms_per_rad,
            above(0.0, 100_000.0),
        )?;
        let c = &self.contact;
        check(
            "contact.natural_frequency_hz",
            c.natural_frequency_hz,
            above(0.0, 10_000.0),
        )?;
        check(
            "contact.damping_ratio",
            c.damping_ratio,
            within(0.0, 1000.0),
        )?;
        check("contact.friction", c.friction, within(0.0, 10.0))?;
        check("contact.restitution", c.restitution, within(0.0, 1.0))
    }

    fn validate_gait(&self) -> Result<(), ConfigError> {
        let t = &self.trajectory;
        check("trajectory.stance_height_mm", t.stance_height_mm, LENGTH_MM)?;
        check(
            "trajectory.stance_length_front_mm",
            t.stance_length_front_mm,
            LENGTH_MM,
        )?;
        check(
            "trajectory.stance_length_hind_mm",
            t.stance_length_hind_mm,
            LENGTH_MM,
        )?;
        check(
            "trajectory.stance_centre_front_mm",
            t.stance_centre_front_mm,
            POSITION_MM,
        )?;
        check(
            "trajectory.stance_centre_hind_mm",
            t.stance_centre_hind_mm,
            POSITION_MM,
        )?;
        check(
            "trajectory.swing_clearance_mm",
            t.swing_clearance_mm,
            within(0.0, 1000.0),
        )?;
        check(
            "trajectory.swing_knee_lift_deg",
            t.swing_knee_lift_deg,
            within(0.0, 90.0),
        )?;
        if t.stance_points.is_multiple_of(2) {
            return Err(ConfigError::Range {
                key: "trajectory.stance_points".into(),
                value: t.stance_points as f64,
                why: "must be odd".into(),
            });
        }
        check(
            "trajectory.stance_points",
            t.stance_points as f64,
            within(3.0, 1001.0),
        )?;
        check(
            "trajectory.swing_points",
            t.swing_points as f64,
            within(1.0, 1000.0),
        )?;
        self.validate_controllers()
    }

    fn validate_controllers(&self) -> Result<(), ConfigError> {
        for (i, lag) in self.controller.start_phase_lag_cycles.iter().enumerate() {
            check(
                &format!("controller.start_phase_lag_cycles[{i}]"),
                *lag,
                within(0.0, 0.999_999_999),
            )?;
        }
        check(
            "controller.contact_threshold_n",
            self.controller.contact_threshold_n,
            within(0.0, 1000.0),
        )?;
        check(
            "controller.force_filter_ms",
            self.controller.force_filter_ms,
            within(0.0, 10_000.0),
        )?;
        check(
            "controller.start_jitter_rad",
            self.controller.start_jitter_rad,
            within(0.0, 0.1),
        )?;
        // The Tegotae section is checked whichever rule runs, so a bad value never waits for the
        // day it is used. Reach is checked against the leg when the controller is built. ω's and
        // σ's ranges are those of `controller::rule::TEGOTAE_RULE` (a test keeps them equal).
        let g = &self.tegotae;
        check(
            "tegotae.amplitude_swing_mm",
            g.amplitude_swing_mm,
            within(0.0, 200.0),
        )?;
        check(
            "tegotae.amplitude_stance_mm",
            g.amplitude_stance_mm,
            within(0.0, 200.0),
        )?;
        check(
            "tegotae.half_stroke_mm",
            g.half_stroke_mm,
            above(0.0, 200.0),
        )?;
        check("tegotae.omega_rad_s", g.omega_rad_s, above(0.0, 1000.0))?;
        check(
            "tegotae.sigma_rad_per_s_per_n",
            g.sigma_rad_per_s_per_n,
            within(0.0, 1000.0),
        )
    }

    fn validate_physics(&self) -> Result<(), ConfigError> {
        let p = &self.physics;
        // From a tenth of a millisecond (a step of 1e-300 ms passed a (0, 100] check and never
        // finished) to 100 ms; the paper's is 10 ms.
        check("physics.dt_ms", p.dt_ms, within(0.1, 100.0))?;
        // From none to five times the Earth's (a centrifuge, a heavy planet).
        check("physics.gravity_m_s2", p.gravity_m_s2, within(0.0, 50.0))?;
        check(
            "physics.solver_iterations",
            p.solver_iterations as f64,
            within(1.0, 100.0),
        )?;
        check(
            "physics.internal_pgs_iterations",
            p.internal_pgs_iterations as f64,
            within(1.0, 100.0),
        )?;
        check("physics.substeps", p.substeps as f64, within(1.0, 100.0))?;
        // From a joint that gives a little under a servo's load (1 Hz) to rapier's rigid default.
        check(
            "physics.joint_natural_frequency_hz",
            p.joint_natural_frequency_hz,
            within(1.0, 1.0e7),
        )?;
        check(
            "physics.joint_damping_ratio",
            p.joint_damping_ratio,
            within(0.0, 1000.0),
        )
    }
}
