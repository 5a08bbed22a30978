//! The Tegotae rule (Owaki & Ishiguro, J. R. Soc. Interface 2013; Sci. Rep. 2017) in isolation
//! and on the robot: dφ/dt = ω − σ·N·cos φ integrated by explicit Euler, each leg on its own
//! force only; the toe path x = x_c − B·cos φ, z = z_ground + A·sin φ (swing) / A′·sin φ (stance)
//! in the paper rule's phase convention; inverse kinematics that reproduces it; the CLI.

use crate::common::{config_with, quadgait};
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::path::{Path, PathBuf};

use glam::DVec2;
use quadgait::controller::Controller;
use quadgait::controller::tegotae::{ToePath, reachable_toe};
use quadgait::controller::{
    GaitParams, GaitRule, LegGeometry, Phase, TegotaeController, TegotaeParams, Trajectory,
};
use quadgait::model::config::{ControllerKind, TegotaeConfig};
use quadgait::model::{ConfigError, ConfigOverride, Leg, Robot, RobotConfig};
use quadgait::output::run_csv_columns;
use quadgait::run::sweep::{Condition, SweepAxis};
use quadgait::run::sweep_run::SweepPlan;
use quadgait::sim::Simulation;

fn controller(config: &RobotConfig) -> TegotaeController {
    TegotaeController::new(config, GaitParams::PAPER_WALK).expect("controller")
}

/// Steps one leg under a constant own load from `phi0` until its phase has advanced by `span`
/// (no wrap is lost: the advance is accumulated), returning the time it took, or None.
fn time_to_advance(c: &mut TegotaeController, phi0: f64, span: f64, load_n: f64) -> Option<f64> {
    c.set_phase(Leg::LF, phi0);
    let mut advanced = 0.0;
    let mut t = 0.0;
    let dt = c.dt_s();
    for _ in 0..1_000_000 {
        let before = c.leg(Leg::LF).phase().rad();
        c.actuate(t, [load_n, 0.0, 0.0, 0.0]);
        t += dt;
        advanced += (c.leg(Leg::LF).phase().rad() - before).rem_euclid(TAU);
        if advanced >= span {
            return Some(t);
        }
    }
    None
}

#[test]
fn one_step_is_the_explicit_euler_value() {
    let config = config_with(&[]);
    let mut c = controller(&config);
    let p = c.tegotae_params();
    let dt = config.physics.dt_ms * 1e-3;
    assert_eq!(c.dt_s(), dt);
    // Known φ and N on every leg, including one across the 2π wrap.
    let phi0 = [4.0, 1.0, 6.275, 3.5];
    let forces = [2.0, 0.7, 0.5, 0.0];
    for leg in Leg::ALL {
        c.set_phase(leg, phi0[leg.index()]);
    }
    c.actuate(0.0, forces);
    for leg in Leg::ALL {
        let (phi, n) = (phi0[leg.index()], forces[leg.index()]);
        let rate = p.omega_rad_s - p.sigma_rad_per_s_per_n * n * phi.cos();
        let expected = (phi + dt * rate).rem_euclid(TAU);
        let got = c.leg(leg).phase().rad();
        assert!(
            (got - expected).abs() < 1e-12,
            "{leg:?}: phase {got} after one step, Euler gives {expected}"
        );
        assert!((0.0..TAU).contains(&got));
        assert_eq!(c.phases()[leg.index()], c.leg(leg).phase());
    }
    // RF went past 2π and was wrapped into [0, 2π).
    assert!(c.leg(Leg::RF).phase().rad() < 1.0);
    // The helper and the rate agree with the same formula.
    assert_eq!(
        p.phase_rate_rad_s(4.0, 2.0),
        p.omega_rad_s - p.sigma_rad_per_s_per_n * 2.0 * 4.0f64.cos()
    );
    assert_eq!(
        c.euler_step(4.0, 2.0),
        Phase::wrap(4.0 + dt * p.phase_rate_rad_s(4.0, 2.0))
    );
}

#[test]
fn each_leg_sees_only_its_own_force() {
    let config = config_with(&[]);
    let mut a = controller(&config);
    let mut b = controller(&config);
    for k in 0..500 {
        let t = k as f64 * 0.01;
        let own = 1.0 + (k as f64 * 0.1).sin();
        // Same LF force, wildly different forces on the other legs.
        a.actuate(t, [own, 0.0, 0.0, 0.0]);
        b.actuate(t, [own, 9.0, 4.0 + (k % 7) as f64, 2.5]);
        assert_eq!(
            a.leg(Leg::LF).phase().rad().to_bits(),
            b.leg(Leg::LF).phase().rad().to_bits()
        );
        assert_eq!(a.joint_targets()[0], b.joint_targets()[0]);
    }
}

#[test]
fn an_unloaded_leg_advances_at_exactly_omega() {
    let config = config_with(&["tegotae.omega_rad_s=3.7"]);
    let mut c = controller(&config);
    let dt = c.dt_s();
    assert_eq!(c.tegotae_params().omega_rad_s, 3.7);
    // Zero, negative (solver noise) and NaN readings are all "no load".
    for n in [0.0, -0.5, f64::NAN] {
        for phi in [0.3, 2.0, 3.5, 4.712, 5.9] {
            c.set_phase(Leg::LH, phi);
            c.actuate(0.0, [0.0, n, 0.0, 0.0]);
            let got = c.leg(Leg::LH).phase().rad();
            assert!(
                ((got - phi).rem_euclid(TAU) - 3.7 * dt).abs() < 1e-12,
                "N = {n}, φ = {phi}"
            );
        }
    }
    // Over many steps: φ(t) = φ0 + ω t, a cycle in 2π/ω.
    c.set_phase(Leg::RH, 1.0);
    for _ in 0..1000 {
        c.actuate(0.0, [0.0; 4]);
    }
    let expected = (1.0 + 1000.0 * 3.7 * dt).rem_euclid(TAU);
    assert!((c.leg(Leg::RH).phase().rad() - expected).abs() < 1e-9);
}

#[test]
fn load_speeds_early_stance_slows_late_stance_and_delays_lift_off() {
    let config = config_with(&["tegotae.omega_rad_s=4", "tegotae.sigma_rad_per_s_per_n=1.5"]);
    let mut c = controller(&config);
    let p = c.tegotae_params();
    let (omega, n) = (p.omega_rad_s, 2.0);
    let a = p.sigma_rad_per_s_per_n * n; // 3 rad/s < ω: the leg still lifts off.
    // Early stance (π < φ < 3π/2, cos φ < 0): faster than ω. Late stance: slower. Mid: ω.
    for phi in [1.01 * PI, 1.25 * PI, 1.49 * PI] {
        assert!(p.phase_rate_rad_s(phi, n) > omega, "early stance φ = {phi}");
    }
    for phi in [1.51 * PI, 1.75 * PI, 1.99 * PI] {
        assert!(p.phase_rate_rad_s(phi, n) < omega, "late stance φ = {phi}");
    }
    assert!((p.phase_rate_rad_s(1.5 * PI, n) - omega).abs() < 1e-12);
    // Touchdown → mid-stance is shortened, mid-stance → lift-off lengthened, by the load.
    let early_loaded = time_to_advance(&mut c, PI, FRAC_PI_2, n).expect("reaches mid-stance");
    let early_free = time_to_advance(&mut c, PI, FRAC_PI_2, 0.0).expect("reaches mid-stance");
    let late_loaded = time_to_advance(&mut c, 1.5 * PI, FRAC_PI_2, n).expect("lifts off");
    let late_free = time_to_advance(&mut c, 1.5 * PI, FRAC_PI_2, 0.0).expect("lifts off");
    assert!(
        early_loaded < 0.8 * early_free,
        "{early_loaded} vs {early_free}"
    );
    assert!(
        late_loaded > 1.5 * late_free,
        "{late_loaded} vs {late_free}"
    );
    // The whole stance lasts π/√(ω² − (σN)²) (∫ dφ/(ω − a cos φ) over (π, 2π)), longer than π/ω.
    let stance = time_to_advance(&mut c, PI, PI, n).expect("stance ends");
    let exact = PI / (omega * omega - a * a).sqrt();
    assert!(stance > PI / omega);
    assert!(
        (stance - exact).abs() < 0.02 * exact,
        "{stance} s vs {exact} s"
    );

    // With σN > ω a loaded leg stops in late stance (cos φ* = ω/(σN)) until it is unloaded.
    let heavy = 4.0; // σN = 6 rad/s > ω = 4
    c.set_phase(Leg::LF, 1.5 * PI);
    for k in 0..10_000 {
        c.actuate(k as f64 * 0.01, [heavy, 0.0, 0.0, 0.0]);
        let phi = c.leg(Leg::LF).phase().rad();
        assert!(
            (1.5 * PI..TAU).contains(&phi),
            "left stance under load: φ = {phi}"
        );
    }
    let stuck = c.leg(Leg::LF).phase().rad();
    let fixed = TAU - (omega / (p.sigma_rad_per_s_per_n * heavy)).acos();
    assert!((stuck - fixed).abs() < 1e-6, "{stuck} vs {fixed}");
    // From beyond φ* (σN·cos φ > ω) the phase runs backward, down to φ*.
    c.set_phase(Leg::LF, 1.95 * PI);
    c.actuate(0.0, [heavy, 0.0, 0.0, 0.0]);
    assert!(c.leg(Leg::LF).phase().rad() < 1.95 * PI);
    for k in 0..10_000 {
        c.actuate(k as f64 * 0.01, [heavy, 0.0, 0.0, 0.0]);
    }
    assert!((c.leg(Leg::LF).phase().rad() - fixed).abs() < 1e-6);
    let released = time_to_advance(&mut c, stuck, TAU - stuck, 0.0).expect("lifts off unloaded");
    // Unloaded, it covers the rest of the stance at ω (to within the step it crosses on).
    let free = (TAU - stuck) / omega;
    assert!(
        released >= free - 1e-9 && released < free + 0.011,
        "{released} s vs {free} s"
    );
}

#[test]
fn toe_path_follows_the_phase_convention() {
    let config = config_with(&[
        "tegotae.amplitude_swing_mm=18",
        "tegotae.amplitude_stance_mm=4",
        "tegotae.half_stroke_mm=25",
        "trajectory.stance_centre_front_mm=5",
        "trajectory.stance_centre_hind_mm=-7",
    ]);
    let z_ground = -(config.trajectory.stance_height_mm - config.leg.toe_radius_mm) * 1e-3;
    for (leg, x_c) in [
        (Leg::LF, 5e-3),
        (Leg::RF, 5e-3),
        (Leg::LH, -7e-3),
        (Leg::RH, -7e-3),
    ] {
        let path = ToePath::of(&config, leg);
        let near = |a: DVec2, x: f64, z: f64| (a - DVec2::new(x, z)).length() < 1e-12;
        // Lift-off at the rear, touchdown at the front, both on the ground line.
        assert!(
            near(path.target(0.0), x_c - 0.025, z_ground),
            "{leg:?} lift-off"
        );
        assert!(
            near(path.target(PI), x_c + 0.025, z_ground),
            "{leg:?} touchdown"
        );
        // Mid-swing A above the ground line, mid-stance A′ below it, both over the centre.
        assert!(
            near(path.target(FRAC_PI_2), x_c, z_ground + 0.018),
            "{leg:?} mid-swing"
        );
        assert!(
            near(path.target(1.5 * PI), x_c, z_ground - 0.004),
            "{leg:?} mid-stance"
        );
        // Swing goes forward, stance backward.
        assert!(path.target(1.0).x < path.target(2.0).x);
        assert!(path.target(4.0).x > path.target(5.0).x);
        // The swing is above the ground line, the stance at or below it.
        for k in 1..100 {
            let u = k as f64 / 100.0;
            assert!(path.target(PI * u).y > z_ground);
            assert!(path.target(PI + PI * u).y < z_ground);
        }
    }
}

#[test]
fn lift_off_and_touchdown_match_the_paper_trajectory() {
    // B = half the stance length: the same stroke as the paper rule's trajectory.rs, whose
    // lift-off (φ = 0) is at the rear of the stance line and touchdown (φ = π) at the front.
    let config = config_with(&[
        "tegotae.half_stroke_mm=30",
        "trajectory.stance_length_front_mm=60",
        "trajectory.stance_length_hind_mm=60",
        "trajectory.stance_sag_mm=0",
    ]);
    for leg in Leg::ALL {
        let t = Trajectory::of(&config, leg).expect("trajectory");
        let path = ToePath::of(&config, leg);
        let touchdown = t
            .points
            .iter()
            .find(|p| p.phase_rad == PI)
            .expect("touchdown");
        assert!(
            (path.target(0.0) - t.points[0].toe_m).length() < 1e-12,
            "{leg:?}"
        );
        assert!(
            (path.target(PI) - touchdown.toe_m).length() < 1e-12,
            "{leg:?}"
        );
        let mid = t.points[t.mid_stance];
        assert_eq!(mid.phase_rad, 1.5 * PI);
        let depth = config.tegotae.amplitude_stance_mm * 1e-3;
        assert!((path.target(1.5 * PI) - (mid.toe_m - DVec2::new(0.0, depth))).length() < 1e-12);
    }
}

#[test]
fn toe_target_is_continuous_at_lift_off_touchdown_and_the_wrap() {
    let config = config_with(&[]);
    for leg in Leg::ALL {
        let path = ToePath::of(&config, leg);
        for at in [0.0, PI, TAU] {
            for eps in [1e-3, 1e-6, 1e-9] {
                let jump = (path.target(at + eps) - path.target(at - eps)).length();
                // Lipschitz: |dp/dφ| ≤ √(B² + max(A, A′)²) < 0.05 m/rad.
                assert!(
                    jump < 0.05 * 2.0 * eps,
                    "{leg:?} at φ = {at}, ε = {eps}: {jump} m"
                );
            }
        }
        // 2π is the same point as 0.
        assert!((path.target(TAU) - path.target(0.0)).length() < 1e-15);
        assert!((path.target(-0.1) - path.target(TAU - 0.1)).length() < 1e-15);
    }
}

#[test]
fn joint_targets_reproduce_the_toe_targets() {
    let config = config_with(&[]);
    let mut c = controller(&config);
    for leg in Leg::ALL {
        let geometry = LegGeometry::of(&config, leg);
        for k in 0..720 {
            let phi = TAU * k as f64 / 720.0;
            c.set_phase(leg, phi);
            let q = c.joint_targets()[leg.index()];
            let toe = geometry.forward(q);
            let want = c.leg(leg).toe_target_m();
            assert!(
                (toe - want).length() < 1e-9,
                "{leg:?} φ = {phi}: {toe} vs {want}"
            );
            // The knee stays on the configured branch.
            assert!(q.knee_rad * geometry.knee_sign >= 0.0);
        }
        assert_eq!(
            c.leg(leg).clamped_steps(),
            0,
            "the default config never clamps"
        );
    }
    // And through actuate: a run of mixed loads never clamps and stays on the path.
    for k in 0..2000 {
        c.actuate(
            k as f64 * 0.01,
            [0.0, 1.0, 2.0, 3.0].map(|n| n * (k % 3) as f64),
        );
    }
    for leg in Leg::ALL {
        let toe = c.leg(leg).geometry().forward(c.leg(leg).command());
        assert!((toe - c.leg(leg).toe_target_m()).length() < 1e-9);
        assert_eq!(c.leg(leg).clamped_steps(), 0);
    }
}

#[test]
fn start_phases_are_mid_stance_or_the_configured_lags() {
    let c = controller(&config_with(&[]));
    for leg in Leg::ALL {
        assert_eq!(c.leg(leg).phase(), Phase::MID_STANCE);
    }
    let c = controller(&config_with(&[
        "controller.start_phase_lag_cycles=[0, 0.75, 0.5, 0.25]",
    ]));
    // φ = 3π/2 − 2π·lag: LH at lift-off (0), RF at mid-swing, RH at touchdown.
    let want = [1.5 * PI, 0.0, 0.5 * PI, PI];
    for leg in Leg::ALL {
        let got = c.leg(leg).phase().rad();
        assert!((0.0..TAU).contains(&got));
        let off = (got - want[leg.index()]).rem_euclid(TAU);
        assert!(off.min(TAU - off) < 1e-12, "{leg:?}: {got}");
    }
    // The paper parameters are stored untouched and settable; the Tegotae ones have their own setter.
    let mut c = controller(&config_with(&[]));
    assert_eq!(c.params(), GaitParams::PAPER_WALK);
    c.set_params(GaitParams::PAPER_TROT);
    assert_eq!(c.params(), GaitParams::PAPER_TROT);
    let new = TegotaeParams {
        omega_rad_s: 5.0,
        sigma_rad_per_s_per_n: 0.25,
    };
    c.set_tegotae_params(new);
    assert_eq!(c.tegotae_params(), new);
    assert!(
        TegotaeParams {
            omega_rad_s: 0.0,
            sigma_rad_per_s_per_n: 1.0
        }
        .validate()
        .is_err()
    );
    assert!(
        TegotaeParams {
            omega_rad_s: 1.0,
            sigma_rad_per_s_per_n: -1.0
        }
        .validate()
        .is_err()
    );
}

#[test]
fn unreachable_targets_are_refused_at_construction_and_clamped_at_run_time() {
    // A′ = 60 mm asks for the toe 177 mm below the hip; the leg reaches 130 mm.
    let config = config_with(&["tegotae.amplitude_stance_mm=60"]);
    match TegotaeController::new(&config, GaitParams::PAPER_WALK) {
        Err(ConfigError::Unreachable { x_mm, z_mm }) => {
            assert!(
                x_mm.hypot(z_mm) > 130.0,
                "({x_mm}, {z_mm}) mm is within reach"
            );
            assert!(z_mm < -117.0, "({x_mm}, {z_mm}) mm is not a stance point");
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
    let geometry = LegGeometry::of(&config, Leg::LF);
    let reach = geometry.thigh_m + geometry.shank_m;
    for toe in [
        DVec2::new(0.0, -0.2),
        DVec2::new(0.3, -0.3),
        DVec2::new(-0.5, 0.1),
        DVec2::new(0.001, -0.001),
        DVec2::ZERO,
        DVec2::new(f64::NAN, 0.0),
    ] {
        let fixed = reachable_toe(&geometry, toe);
        assert!(fixed.length() <= reach, "{toe} -> {fixed}");
        assert!(
            geometry.inverse(fixed).is_some(),
            "{toe} -> {fixed} still out of reach"
        );
        if toe.length() > reach {
            // Toward the hip, on the same ray.
            assert!(fixed.normalize().dot(toe.normalize()) > 1.0 - 1e-12);
        }
    }
    let inside = DVec2::new(0.02, -0.11);
    assert_eq!(reachable_toe(&geometry, inside), inside);
}

#[test]
fn config_section_parses_validates_and_defaults() {
    let config = config_with(&[]);
    assert_eq!(config.controller.kind, ControllerKind::Paper);
    // The code's defaults are the values chosen on the first model, and its file documents them.
    let first_model = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/robot-trot.toml");
    let first = RobotConfig::load(&first_model).expect("first model");
    assert_eq!(first.tegotae, TegotaeConfig::default());
    // The default robot differs only in B, which is half the front stance length on both.
    assert_eq!(
        TegotaeConfig {
            half_stroke_mm: TegotaeConfig::default().half_stroke_mm,
            ..config.tegotae.clone()
        },
        TegotaeConfig::default()
    );
    for c in [&config, &first] {
        assert_eq!(
            c.tegotae.half_stroke_mm,
            c.trajectory.stance_length_front_mm / 2.0
        );
    }
    // Old files without `kind` or `[tegotae]` parse to the defaults, and --set still reaches them.
    let text = std::fs::read_to_string(RobotConfig::default_path()).expect("config");
    let start = text.find("\n[tegotae]").expect("section");
    let old: String = text[..start]
        .lines()
        .filter(|l| !l.starts_with("kind ="))
        .map(|l| format!("{l}\n"))
        .collect();
    let path = PathBuf::from("old.toml");
    let parsed = RobotConfig::from_toml(&old, &path).expect("old file parses");
    assert_eq!(parsed.controller.kind, ControllerKind::Paper);
    assert_eq!(parsed.tegotae, TegotaeConfig::default());
    let set = [
        ConfigOverride::parse("controller.kind=tegotae").expect("o"),
        ConfigOverride::parse("tegotae.omega_rad_s=4.5").expect("o"),
    ];
    let parsed = RobotConfig::from_toml_with(&old, &path, &set).expect("old file + --set");
    assert_eq!(parsed.controller.kind, ControllerKind::Tegotae);
    assert_eq!(parsed.tegotae.omega_rad_s, 4.5);
    // Out-of-range values name their key.
    for (set, key) in [
        ("tegotae.omega_rad_s=0", "tegotae.omega_rad_s"),
        (
            "tegotae.sigma_rad_per_s_per_n=-1",
            "tegotae.sigma_rad_per_s_per_n",
        ),
        (
            "tegotae.amplitude_stance_mm=-2",
            "tegotae.amplitude_stance_mm",
        ),
        ("tegotae.half_stroke_mm=0", "tegotae.half_stroke_mm"),
        (
            "tegotae.amplitude_swing_mm=nan",
            "tegotae.amplitude_swing_mm",
        ),
    ] {
        let o = ConfigOverride::parse(set).expect("override");
        let e = RobotConfig::load_with(&RobotConfig::default_path(), &[o])
            .expect_err(set)
            .to_string();
        assert!(e.contains(key), "{set}: {e}");
    }
    let bad = ConfigOverride::parse("controller.kind=cpg").expect("override");
    assert!(RobotConfig::load_with(&RobotConfig::default_path(), &[bad]).is_err());
}

#[test]
fn simulation_runs_the_rule_the_config_names() {
    let overrides = [ConfigOverride::parse("controller.kind=tegotae").expect("o")];
    let robot = Robot::load_with(&RobotConfig::default_path(), &overrides).expect("robot");
    let mut sim = Simulation::new(&robot, GaitParams::PAPER_WALK).expect("sim");
    assert!(matches!(sim.controller(), Controller::Tegotae(_)));
    assert_eq!(sim.controller().kind(), ControllerKind::Tegotae);
    assert_eq!(sim.controller().phases(), [Phase::MID_STANCE; 4]);
    assert_eq!(sim.params(), GaitParams::PAPER_WALK);
    let omega = robot.config.tegotae.omega_rad_s;
    let s = sim.step().expect("step");
    // The first step: no contact yet, so every leg moved ω·dt.
    for p in s.phases {
        assert!((p.rad() - (1.5 * PI + omega * 0.01)).abs() < 1e-12);
    }
    for _ in 0..300 {
        sim.step().expect("step");
    }
    assert!(!sim.sample().fallen());
    let paper = Simulation::new(
        &Robot::load_default().expect("robot"),
        GaitParams::PAPER_WALK,
    )
    .expect("sim");
    assert!(matches!(paper.controller(), Controller::Paper(_)));
}

#[test]
fn sweep_routes_omega_and_sigma_into_the_tegotae_config() {
    let plan = SweepPlan {
        theta: SweepAxis::range("theta_deg", 0.99, 0.99, 0.01).expect("axis"),
        axes: vec![
            SweepAxis::parse("omega_rad_s=2:3:1").expect("axis"),
            SweepAxis::parse("sigma_tegotae=0:0.5:0.5").expect("axis"),
        ],
        base: GaitParams::PAPER_WALK,
        robot_path: RobotConfig::default_path(),
        overrides: vec![ConfigOverride::parse("controller.kind=tegotae").expect("o")],
        duration_s: 1.0,
        shares_after_s: 0.0,
        jobs: 1,
        shard: quadgait::run::sweep::Shard::ALL,
        out_dir: PathBuf::from("unused"),
    };
    let base =
        quadgait::model::ResolvedRobot::load(&plan.robot_path, &plan.overrides).expect("robot");
    let c = Condition {
        index: 0,
        theta_deg: 0.99,
        params: vec![("omega_rad_s".into(), 3.0), ("sigma_tegotae".into(), 0.5)],
    };
    let (params, robot) = plan.build(&base, &c).expect("builds");
    assert_eq!(params, GaitParams::PAPER_WALK);
    assert_eq!(robot.config.controller.kind, ControllerKind::Tegotae);
    assert_eq!(robot.config.tegotae.omega_rad_s, 3.0);
    assert_eq!(robot.config.tegotae.sigma_rad_per_s_per_n, 0.5);
}

#[test]
fn cli_runs_tegotae_for_20_s_with_the_paper_rules_csv_header() {
    let dir = tempfile::tempdir().expect("tempdir");
    let teg = dir.path().join("tegotae.csv");
    let paper = dir.path().join("paper.csv");
    let o = quadgait(&[
        "run",
        "--controller",
        "tegotae",
        "--duration-s",
        "20",
        "--out",
        teg.to_str().expect("utf8"),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.starts_with("controller tegotae"), "{out}");
    assert!(out.contains("fell: no"), "{out}");
    // The flags reach the rule (and the summary names them).
    let o = quadgait(&[
        "run",
        "--controller",
        "tegotae",
        "--omega-rad-s",
        "6",
        "--sigma-tegotae",
        "1.5",
        "--duration-s",
        "1",
    ]);
    assert!(o.status.success());
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("omega = 6 rad/s") && out.contains("sigma = 1.5 rad/s/N"),
        "{out}"
    );
    let o = quadgait(&[
        "run",
        "--duration-s",
        "1",
        "--out",
        paper.to_str().expect("utf8"),
    ]);
    assert!(o.status.success());
    let header = |p: &PathBuf| {
        std::fs::read_to_string(p)
            .expect("csv")
            .lines()
            .next()
            .map(str::to_owned)
    };
    assert_eq!(header(&teg), header(&paper));
    assert_eq!(header(&teg), Some(run_csv_columns().join(",")));
    let rows = std::fs::read_to_string(&teg).expect("csv").lines().count() - 1;
    assert_eq!(rows, 2000);
    // Bad values are usage errors naming the flag's meaning.
    for (args, mentions) in [
        (vec!["run", "--controller", "cpg"], "controller"),
        (vec!["run", "--omega-rad-s", "0"], "omega"),
        (vec!["run", "--sigma-tegotae", "-1"], "sigma"),
    ] {
        let o = quadgait(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr).to_lowercase();
        assert!(err.contains(mentions) && !err.contains("panicked"), "{err}");
    }
}

#[test]
fn a_rule_parameter_has_one_name_in_a_sweep_whichever_spelling_is_given() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("s");
    let out = out.to_str().expect("utf-8");
    let base = [
        "sweep",
        "--from-deg",
        "1",
        "--to-deg",
        "1",
        "--step-deg",
        "1",
        "--duration-s",
        "1",
        "--controller",
        "tegotae",
        "--jobs",
        "1",
        "--quiet",
        "--out",
        out,
    ];
    let twice = [
        &base[..],
        &[
            "--param",
            "omega_rad_s=2:3:1",
            "--param",
            "tegotae.omega_rad_s=2:3:1",
        ],
    ]
    .concat();
    crate::common::assert_clean_failure(&crate::common::quadgait(&twice), 2, "swept twice");
    let by_config_key = [
        &base[..],
        &["--param", "tegotae.sigma_rad_per_s_per_n=0.5:0.75:0.25"],
    ]
    .concat();
    assert!(crate::common::quadgait(&by_config_key).status.success());
    let table = std::fs::read_to_string(Path::new(out).join("sweep.csv")).expect("table");
    assert!(
        table.starts_with("theta_deg,sigma_tegotae,omega0_deg_s,"),
        "{table}"
    );
}
