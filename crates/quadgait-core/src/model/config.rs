//! The robot configuration file (`assets/robot.toml`): every choice the paper leaves open, with
//! the paper's own numbers as defaults. Parsing and validation only; nothing here touches rapier.

use std::path::PathBuf;

use serde::Deserialize;

pub use super::joints_config::{
    JointModel, RAPIER_JOINT_DAMPING_RATIO, RAPIER_JOINT_NATURAL_FREQUENCY_HZ,
};
pub use super::servo_config::{PositionLoop, ServoConfig, ServoModel};
pub(super) use super::servo_config::{
    default_loop_max_speed_rad_s, default_loop_p_gain, default_loop_step_ms,
    default_loop_velocity_gain, unlimited,
};

/// Which way a knee points (decides the inverse-kinematics branch).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KneeDirection {
    /// Knee behind the hip–toe line, toe ahead of the knee (a dog's elbow).
    Backward,
    /// Knee ahead of the hip–toe line (a dog's stifle).
    Forward,
}

/// How θ' is shared by a leg's two joints (docs/conventions.md, "How θ' is shared").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointStepping {
    /// The joint with the longer way moves θ', the other in proportion; both arrive together.
    Proportional,
    /// Each joint moves θ' toward its own target until it gets there (section 2.2, literally).
    Literal,
}

/// When the next actuation of a leg is due on the 10 ms clock (section 3.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TimingMode {
    /// Next due = previous due + T': the fraction of a step carries over (Eq. 6's mean rate).
    CarryOver,
    /// Next due = the step it fired on + T': periods round up to whole steps.
    RoundUp,
}

/// What the rule's toe sensor reads as "the normal force" N of Eq. 5 (section 3.2: "the
/// normal force that the toes received from the floor"; the robot's three-axis sensor sits
/// between Part 2 and Part 3 and turns with the shank, section 3.1).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SensedForce {
    /// The floor's normal force on the toe: the contact's normal impulse over the step.
    #[default]
    FloorNormal,
    /// The whole contact force on the toe (normal and friction) projected on the sensor's
    /// axis, the shank's line from the toe to the knee: what a load cell in the shank reads.
    SensorAxis,
}

/// The collision shape of the toe (Part 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ToeCollider {
    /// The sphere that fits Part 3's mesh: the "stable convex shape" of a round rubber tip.
    Sphere,
    /// Part 3's convex hull, a 320-face polyhedron: rapier's polyhedral contact with the floor
    /// occasionally kicks the robot over (measured: falls within 30–120 s in 3 of 4 600 s runs).
    Hull,
}

/// The shape of the swing between lift-off and touchdown.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SwingShape {
    /// Joints interpolated from lift-off to touchdown, the knee flexed by `swing_knee_lift_deg ·
    /// sin(πu)` on top: the joint travel of the swing is about the hip's stance travel.
    JointSpace,
    /// The toe on an arc `swing_clearance_mm · sin(πu)` above the stance line, solved by inverse
    /// kinematics: a clean lift, but a long knee travel that makes the swing slow.
    Cartesian,
    /// A quadrilateral like Fig. 6a's: the toe rises `swing_clearance_mm` straight up at the
    /// rear in the swing's first segment, moves forward at that height, and comes straight down
    /// at the front in its last, so it is clear of the floor for all but the two short ends.
    LiftFirst,
}

/// `[body]`: the body structure with the hip servos (Table 1).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyConfig {
    /// STL file, relative to the config file.
    pub mesh: PathBuf,
    /// Mass (paper: 0.525 kg).
    pub mass_kg: f64,
    /// Half the front–rear hip spacing (paper: 175 mm / 2).
    pub hip_x_mm: f64,
    /// Half the left–right hip spacing (paper: 101 mm / 2).
    pub hip_y_mm: f64,
    /// Lateral position of the legs' plane.
    pub leg_plane_y_mm: f64,
    /// Centre of mass relative to the body frame.
    pub com_mm: [f64; 3],
}

/// `[weight]`: the cubic weight on the body (section 3.1).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WeightConfig {
    /// STL file.
    pub mesh: PathBuf,
    /// Mass (paper: 0.092 kg).
    pub mass_kg: f64,
    /// Centre of the cube in the body frame.
    pub position_mm: [f64; 3],
}

/// `[leg]`: one leg unit; all four are the same (section 3.1).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegConfig {
    /// Part 1 STL.
    pub thigh_mesh: PathBuf,
    /// Part 1 mass (paper: 7 g).
    pub thigh_mass_kg: f64,
    /// Hip axis to knee axis.
    pub thigh_length_mm: f64,
    /// Part 2 STL.
    pub shank_mesh: PathBuf,
    /// Part 2 mass (paper: 83 g).
    pub shank_mass_kg: f64,
    /// Knee axis to the toe sphere's centre.
    pub shank_length_mm: f64,
    /// Where Part 2's mass sits, along the shank below the knee.
    pub shank_com_below_knee_mm: f64,
    /// Force sensor STL.
    pub sensor_mesh: PathBuf,
    /// Force sensor mass (not in Table 1).
    pub sensor_mass_kg: f64,
    /// Part 3 STL.
    pub toe_mesh: PathBuf,
    /// Part 3 mass (paper: 1 g).
    pub toe_mass_kg: f64,
    /// Toe tip radius (its lowest point is this far below the toe centre).
    pub toe_radius_mm: f64,
    /// Collision shape of the toe.
    pub toe_collider: ToeCollider,
    /// Knee direction of the front legs.
    pub knee_front: KneeDirection,
    /// Knee direction of the hind legs.
    pub knee_hind: KneeDirection,
}

/// `[contact]`: toe–floor (and every part–floor) contact.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactConfig {
    /// Coulomb friction coefficient.
    pub friction: f64,
    /// Restitution.
    pub restitution: f64,
    /// Do thighs and shanks collide with the floor (they touch it only in a fall)?
    #[serde(default = "default_true")]
    pub leg_links_collide: bool,
    /// Natural frequency of the floor contact's spring. rapier (and MuJoCo's `solref`) soften a
    /// contact as a mass-normalised spring–damper; [`Self::stiffness_n_per_m`] gives it in N/m.
    #[serde(default = "ContactConfig::default_natural_frequency_hz")]
    pub natural_frequency_hz: f64,
    /// Damping ratio of that spring (1: critically damped).
    #[serde(default = "ContactConfig::default_damping_ratio")]
    pub damping_ratio: f64,
}

impl ContactConfig {
    /// rapier 0.36's own softness for contacts with a fixed body (`static_contact_softness`).
    pub const RAPIER_NATURAL_FREQUENCY_HZ: f64 = 60.0;
    /// rapier 0.36's own damping ratio for contacts (`contact_softness`).
    pub const RAPIER_DAMPING_RATIO: f64 = 10.0;

    fn default_natural_frequency_hz() -> f64 {
        Self::RAPIER_NATURAL_FREQUENCY_HZ
    }

    fn default_damping_ratio() -> f64 {
        Self::RAPIER_DAMPING_RATIO
    }

    /// The contact's stiffness in N/m as felt by a toe carrying `mass_kg` (a quarter of the
    /// robot standing): k = m·(2π f)². The engines scale the spring with the constraint's mass,
    /// so this is the figure to compare with a rubber tip's measured stiffness.
    pub fn stiffness_n_per_m(&self, mass_kg: f64) -> f64 {
        mass_kg * (std::f64::consts::TAU * self.natural_frequency_hz).powi(2)
    }

    /// The contact's damping in N·s/m for the same mass: c = 2ζ·m·(2π f).
    pub fn damping_ns_per_m(&self, mass_kg: f64) -> f64 {
        2.0 * self.damping_ratio * mass_kg * std::f64::consts::TAU * self.natural_frequency_hz
    }
}

fn default_true() -> bool {
    true
}

/// `[trajectory]`: the toe trajectory and its target points (Fig. 6a, not in the text).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryConfig {
    /// Hip axis to ground at mid-stance.
    pub stance_height_mm: f64,
    /// Toe travel during stance, front legs.
    pub stance_length_front_mm: f64,
    /// Toe travel during stance, hind legs.
    pub stance_length_hind_mm: f64,
    /// How much lower the toe is at mid-stance than at the stance ends (a sagging stance arc);
    /// negative raises mid-stance. 0: a straight stance line.
    pub stance_sag_mm: f64,
    /// Fore/aft offset of the front legs' mid-stance point.
    pub stance_centre_front_mm: f64,
    /// Fore/aft offset of the hind legs' mid-stance point.
    pub stance_centre_hind_mm: f64,
    /// Swing shape.
    pub swing_shape: SwingShape,
    /// Toe lift in a Cartesian swing.
    pub swing_clearance_mm: f64,
    /// Extra knee flexion at mid-swing in a joint-space swing.
    pub swing_knee_lift_deg: f64,
    /// Target points on the stance line (odd, ≥ 3).
    pub stance_points: usize,
    /// Target points inside the swing arc (≥ 1).
    pub swing_points: usize,
    /// How θ' is shared by the two joints.
    pub joint_stepping: JointStepping,
}

/// Which gait rule drives the legs (`controller.kind`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    /// The paper's rule: θ' per actuation period T' = T1 + N·σ' (Takei et al., Eq. 5–6).
    #[default]
    Paper,
    /// Owaki & Ishiguro's phase oscillators with Tegotae feedback, dφ/dt = ω − σ·N·cos φ
    /// (J. R. Soc. Interface 10:20120669, 2013; Sci. Rep. 7:277, 2017), see `[tegotae]`.
    Tegotae,
}

impl ControllerKind {
    /// Every kind, in a fixed order.
    pub const ALL: [ControllerKind; 2] = [ControllerKind::Paper, ControllerKind::Tegotae];

    /// The name used in the config file and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::Paper => "paper",
            ControllerKind::Tegotae => "tegotae",
        }
    }

    /// Parses a name written by [`ControllerKind::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name.trim())
    }
}

/// `[controller]`: settings of the paper's rule that are not its three parameters.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerConfig {
    /// Which gait rule drives the legs; old files without the key get the paper's rule.
    #[serde(default)]
    pub kind: ControllerKind,
    /// Reading of "the period has elapsed".
    pub timing: TimingMode,
    /// Toe force above which a leg counts as in stance (footfalls, duty factor).
    pub contact_threshold_n: f64,
    /// Each leg's start phase as a lag behind mid-stance, in cycles (LF, LH, RF, RH): leg i
    /// starts at φ = 3π/2 − 2π·lag_i. The paper starts every leg together (all 0, section 4); a
    /// walk or trot pattern here asks whether that gait is an attractor of the body and the rule.
    #[serde(default)]
    pub start_phase_lag_cycles: [f64; 4],
    /// Time constant of the toe-force sensor the rule reads: N passes a first-order low-pass
    /// of this time constant before T' = T1 + N·σ' uses it; 0 reads the last solved contact
    /// force as it is. The paper does not say how N is measured (section 3.2); a real force
    /// sensor and its electronics respond in a finite time. Files without the key get 0.
    #[serde(default)]
    pub force_filter_ms: f64,
    /// What the sensor reads as N ([`SensedForce`]); files without the key read the floor
    /// normal.
    #[serde(default)]
    pub sensed_force: SensedForce,
    /// Amplitude of a seeded perturbation of every joint's start angle (uniform in ±this),
    /// radians: the members of an ensemble (`sweep --ensemble`). 0: the start exactly.
    #[serde(default)]
    pub start_jitter_rad: f64,
    /// Seed of that perturbation: one ensemble member each.
    #[serde(default)]
    pub start_seed: u64,
}

/// `[tegotae]`: the toe trajectory and the two parameters of the Tegotae rule (Owaki & Ishiguro,
/// J. R. Soc. Interface 10:20120669, 2013; Sci. Rep. 7:277, 2017): the toe target
/// is `x = x_c − B·cos φ`, `z = z_ground + A·sin φ` in swing (0 ≤ φ < π) and
/// `z = z_ground + A′·sin φ` in stance, and `dφ/dt = ω − σ·N·cos φ`. Used only when
/// `controller.kind = "tegotae"`; a file without the section gets these defaults.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TegotaeConfig {
    /// A: toe lift at mid-swing above the ground line.
    pub amplitude_swing_mm: f64,
    /// A′: toe depth at mid-stance below the ground line (≥ 0; sin φ < 0 in stance).
    pub amplitude_stance_mm: f64,
    /// B: half the fore–aft toe stroke, about the stance centre of `[trajectory]`.
    pub half_stroke_mm: f64,
    /// ω: the oscillators' intrinsic angular velocity (unloaded leg), rad/s.
    pub omega_rad_s: f64,
    /// σ: Tegotae feedback gain on the leg's own toe normal force, rad/s per newton.
    pub sigma_rad_per_s_per_n: f64,
}

impl TegotaeConfig {
    /// Why each default: see `[tegotae]` in `assets/robot.toml`.
    pub const DEFAULT: TegotaeConfig = TegotaeConfig {
        amplitude_swing_mm: 20.0,
        amplitude_stance_mm: 3.0,
        half_stroke_mm: 30.0,
        omega_rad_s: 2.65,
        sigma_rad_per_s_per_n: 0.75,
    };
}

impl Default for TegotaeConfig {
    fn default() -> Self {
        TegotaeConfig::DEFAULT
    }
}

/// `[physics]`: the simulator.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhysicsConfig {
    /// Time step (paper: 10 ms).
    pub dt_ms: f64,
    /// Gravity.
    pub gravity_m_s2: f64,
    /// rapier's `num_solver_iterations`: its solver *substeps*, each of which rebuilds the
    /// multibody's mass matrix (docs/performance.md), so a step costs about this many times one.
    pub solver_iterations: usize,
    /// rapier's `num_internal_pgs_iterations`: Gauss–Seidel sweeps inside each solver substep
    /// (rapier's default 1), cheaper than substeps because the mass matrix is not rebuilt.
    #[serde(default = "one")]
    pub internal_pgs_iterations: usize,
    /// Physics steps inside each control step of `dt_ms` (CoppeliaSim's default is two 5 ms
    /// dynamics steps per 10 ms frame). The rule still runs once per `dt_ms`; the toe force it
    /// reads is the mean over the sub-steps.
    #[serde(default = "one")]
    pub substeps: usize,
    /// How the links are joined ([`JointModel`]): a multibody tree (the default) or the paper
    /// engine's rigid bodies and constraints (rapier's impulse joints). Files without the key get
    /// the multibody.
    #[serde(default)]
    pub joints: JointModel,
    /// Natural frequency of the impulse joints' locked axes (rapier's joint softness), Hz: how
    /// hard a joint pulls its bodies back together when the solve leaves them apart. Unused by
    /// the multibody, whose joints cannot come apart. Files without the key get rapier's 10⁶ Hz.
    #[serde(default = "super::joints_config::default_joint_natural_frequency_hz")]
    pub joint_natural_frequency_hz: f64,
    /// Damping ratio of the same (rapier's default 1).
    #[serde(default = "super::joints_config::default_joint_damping_ratio")]
    pub joint_damping_ratio: f64,
}

fn one() -> usize {
    1
}

impl PhysicsConfig {
    /// The physics step: `dt_ms / substeps`.
    pub fn physics_dt_s(&self) -> f64 {
        self.dt_ms * 1e-3 / self.substeps as f64
    }
}

/// The whole robot configuration file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotConfig {
    /// Body structure.
    pub body: BodyConfig,
    /// Cubic weight.
    pub weight: WeightConfig,
    /// Leg unit.
    pub leg: LegConfig,
    /// Servos.
    pub servo: ServoConfig,
    /// Contact.
    pub contact: ContactConfig,
    /// Toe trajectory.
    pub trajectory: TrajectoryConfig,
    /// Controller settings.
    pub controller: ControllerConfig,
    /// The Tegotae rule's trajectory and parameters (`controller.kind = "tegotae"`).
    #[serde(default)]
    pub tegotae: TegotaeConfig,
    /// Simulator settings.
    pub physics: PhysicsConfig,
}

impl RobotConfig {
    /// A warning for robots whose gaits are a property of the solver rather than of the body:
    /// one solver iteration is not converged (docs/reproduction.md, "Results per robot").
    pub fn numerics_caveat(&self) -> Option<String> {
        (self.physics.solver_iterations < 2).then(|| {
            format!(
                "{} solver iteration: NOT converged; its gaits change with more iterations \
                 (docs/reproduction.md)",
                self.physics.solver_iterations
            )
        })
    }

    /// Total mass of the robot: body, weight and four leg units.
    pub fn total_mass_kg(&self) -> f64 {
        let l = &self.leg;
        self.body.mass_kg
            + self.weight.mass_kg
            + 4.0 * (l.thigh_mass_kg + l.shank_mass_kg + l.sensor_mass_kg + l.toe_mass_kg)
    }
}
