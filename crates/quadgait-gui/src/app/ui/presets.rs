//! What each condition button does on the shipped robots, measured: the tooltips are written
//! from this table, and `tests/it/app_view.rs` reruns every row headless and checks the gait
//! and when it is first maintained, so a button never claims what the robot does not do.

use std::path::PathBuf;

use quadgait_core::analysis::Gait;
use quadgait_core::model::RobotConfig;

/// How long each row was run, seconds of simulated time from a standing start.
pub const MEASURED_FOR_S: f64 = 120.0;

/// One robot at one θ′ (the paper's T1 = 20 ms, σ′ = 8 ms/N), run for [`MEASURED_FOR_S`].
#[derive(Clone, Copy, Debug)]
pub struct Measured {
    /// The robot, as the buttons name it.
    pub robot_name: &'static str,
    /// Its configuration file.
    pub robot: fn() -> PathBuf,
    /// θ′, degrees.
    pub theta_deg: f64,
    /// The gait first maintained (more than five LF cycles), or none within the run.
    pub gait: Option<Gait>,
    /// When that gait's first maintained episode starts, s.
    pub from_s: f64,
}

const DEFAULT: &str = "default robot";
const ONE_ITERATION: &str = "1-iteration robot";

/// Measured with `quadgait run --theta-deg θ --duration-s 120` (and `--robot
/// assets/robot-one-iteration.toml`).
pub const MEASURED: [Measured; 6] = [
    Measured {
        robot_name: DEFAULT,
        robot: RobotConfig::default_path,
        theta_deg: 0.99,
        gait: Some(Gait::Trot),
        from_s: 11.0,
    },
    Measured {
        robot_name: ONE_ITERATION,
        robot: RobotConfig::one_iteration_path,
        theta_deg: 0.99,
        gait: None,
        from_s: 0.0,
    },
    Measured {
        robot_name: DEFAULT,
        robot: RobotConfig::default_path,
        theta_deg: 1.09,
        gait: Some(Gait::Trot),
        from_s: 8.8,
    },
    Measured {
        robot_name: ONE_ITERATION,
        robot: RobotConfig::one_iteration_path,
        theta_deg: 1.09,
        gait: None,
        from_s: 0.0,
    },
    Measured {
        robot_name: ONE_ITERATION,
        robot: RobotConfig::one_iteration_path,
        theta_deg: 0.38,
        gait: Some(Gait::Walk),
        from_s: 65.5,
    },
    Measured {
        robot_name: DEFAULT,
        robot: RobotConfig::default_path,
        theta_deg: 1.40,
        gait: Some(Gait::Trot),
        from_s: 6.9,
    },
];

impl Measured {
    /// "default robot: trot, maintained from 11 s", or "…: no gait maintained in 120 s".
    pub fn sentence(&self) -> String {
        match self.gait {
            Some(g) => format!(
                "{}: {}, maintained from {:.0} s",
                self.robot_name,
                quadgait_run::style::gait_label(g),
                self.from_s
            ),
            None => format!(
                "{}: no gait maintained in {MEASURED_FOR_S:.0} s",
                self.robot_name
            ),
        }
    }
}

/// The rows measured at `theta_deg`.
pub fn measured_at(theta_deg: f64) -> impl Iterator<Item = &'static Measured> {
    MEASURED
        .iter()
        .filter(move |m| (m.theta_deg - theta_deg).abs() < 1e-9)
}

/// A condition button's tooltip: what it sets (`what`), then what each shipped robot does there.
pub fn tooltip(what: &str, theta_deg: f64) -> String {
    let mut lines = vec![what.to_owned()];
    lines.extend(measured_at(theta_deg).map(Measured::sentence));
    lines.push(format!(
        "(from a standing start, {MEASURED_FOR_S:.0} s simulated; docs/reproduction.md)"
    ));
    lines.join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_button_condition_has_a_measurement_and_says_it() {
        for theta in [0.99, 1.09, 0.38, 1.40] {
            assert!(measured_at(theta).count() > 0, "{theta}");
        }
        let t = tooltip("the paper's walk condition", 0.99);
        assert!(
            t.contains("default robot: trot, maintained from 11 s"),
            "{t}"
        );
        assert!(
            t.contains("1-iteration robot: no gait maintained in 120 s"),
            "{t}"
        );
    }
}
