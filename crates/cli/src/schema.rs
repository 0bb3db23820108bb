//! The TOML scenario file: raw serde structs with the paper's defaults. Every field has a default,
//! unknown fields are errors. [`crate::convert`] turns a file into validated core types.

use serde::{Deserialize, Serialize};
use waylay_core::tune::{Aggregate, Metric, SwarmOptions};

/// A whole scenario file.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScenarioFile {
    /// A title for tables and figures.
    pub name: String,
    /// The robot (Table 1), its limits and its start.
    pub robot: RobotSection,
    /// The plant: model, velocity loop, mismatch, noise, disturbance.
    pub plant: PlantSection,
    /// The reference trajectory.
    pub reference: ReferenceSection,
    /// The desired-heading strategy.
    pub heading: HeadingSection,
    /// The kinematic controller and its parameters.
    pub controller: ControllerSection,
    /// Step, horizon, control period.
    pub simulation: SimulationSection,
    /// Thresholds of the metrics.
    pub metrics: MetricsSection,
    /// The PSO tuning.
    pub tune: TuneSection,
    /// A robustness campaign (`waylay sweep`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepSection>,
}

/// Monte-Carlo or grid.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepModeName {
    /// Seeded uniform samples.
    #[default]
    MonteCarlo,
    /// Every combination of `grid_points` values per varied dimension.
    Grid,
}

/// `[sweep]`: what a robustness campaign varies, each as `[min, max]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SweepSection {
    /// `monte_carlo` or `grid`.
    pub mode: SweepModeName,
    /// Monte-Carlo cases (each runs every strategy with every controller).
    pub cases: usize,
    /// Grid points per varied dimension.
    pub grid_points: usize,
    /// Seed of the draws.
    pub seed: u64,
    /// Strategies to compare.
    pub strategies: Vec<StrategyName>,
    /// Controllers to compare (the scenario's parameters for its own kind, defaults otherwise).
    pub controllers: Vec<String>,
    /// Reference trajectories drawn from (default: the scenario's).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub references: Vec<ReferenceSection>,
    /// Initial x (m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub start_x: Option<[f64; 2]>,
    /// Initial y (m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub start_y: Option<[f64; 2]>,
    /// Initial heading (rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub start_heading: Option<[f64; 2]>,
    /// Target speed over the robot's top speed (sets the wheel-speed limit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed_ratio: Option<[f64; 2]>,
    /// Plant mass over the model's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_scale: Option<[f64; 2]>,
    /// Plant inertia over the model's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inertia_scale: Option<[f64; 2]>,
    /// Plant wheel radius over the model's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wheel_radius_scale: Option<[f64; 2]>,
    /// Position noise standard deviation (m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub noise_position_std: Option<[f64; 2]>,
    /// Heading noise standard deviation (rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub noise_heading_std: Option<[f64; 2]>,
    /// Wheel torque limit (N m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub torque_limit: Option<[f64; 2]>,
}

impl Default for SweepSection {
    fn default() -> Self {
        Self {
            mode: SweepModeName::MonteCarlo,
            cases: 100,
            grid_points: 5,
            seed: 1,
            strategies: StrategyName::ALL.to_vec(),
            controllers: vec!["sliding_mode".into(), "backstepping".into()],
            references: Vec::new(),
            start_x: None,
            start_y: None,
            start_heading: None,
            speed_ratio: None,
            mass_scale: None,
            inertia_scale: None,
            wheel_radius_scale: None,
            noise_position_std: None,
            noise_heading_std: None,
            torque_limit: None,
        }
    }
}

/// `[robot]`: the controller's model of the robot (Table 1) and its start.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotSection {
    /// Half track width L (m).
    pub half_track: f64,
    /// Wheel radius R (m).
    pub wheel_radius: f64,
    /// Total mass m (kg).
    pub mass: f64,
    /// Platform mass m_c (kg); defaults to the total mass.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub platform_mass: Option<f64>,
    /// Total inertia I (kg m^2).
    pub inertia: f64,
    /// Wheel inertia I_w (kg m^2).
    pub wheel_inertia: f64,
    /// Centre-of-mass offset d (m).
    pub com_offset: f64,
    /// Wheel torque limit (N m); none by default.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub torque_limit: Option<f64>,
    /// Wheel speed limit (rad/s); none by default.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wheel_speed_limit: Option<f64>,
    /// Initial pose [x m, y m, theta rad].
    pub initial_pose: [f64; 3],
    /// Initial body velocity [v m/s, w rad/s].
    pub initial_velocity: [f64; 2],
}

impl Default for RobotSection {
    fn default() -> Self {
        Self {
            half_track: 0.15,
            wheel_radius: 0.03,
            mass: 4.5,
            platform_mass: None,
            inertia: 3.0,
            wheel_inertia: 0.0,
            com_offset: 0.0,
            torque_limit: None,
            wheel_speed_limit: None,
            initial_pose: [6.0, 2.0, core::f64::consts::PI],
            initial_velocity: [0.0, 0.0],
        }
    }
}

/// Plant model kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlantModel {
    /// Eq. 8 driven by torques.
    #[default]
    Dynamic,
    /// Ideal: v = v_c, w = w_c.
    Kinematic,
}

/// Disturbance kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DisturbanceKind {
    /// None.
    #[default]
    None,
    /// Constant torques.
    Constant,
    /// Gaussian torques held over each control tick.
    Random,
}

/// `[plant]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlantSection {
    /// `dynamic` (eq. 8) or `kinematic` (ideal).
    pub model: PlantModel,
    /// Velocity-loop gain K for both loops (1/s).
    pub velocity_gain: f64,
    /// Linear-speed loop gain K_v (1/s), overriding `velocity_gain`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity_gain_v: Option<f64>,
    /// Angular-speed loop gain K_w (1/s), overriding `velocity_gain`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity_gain_w: Option<f64>,
    /// Plant mass (and platform mass) = robot mass times this.
    pub mass_scale: f64,
    /// Plant inertia = robot inertia times this.
    pub inertia_scale: f64,
    /// Plant wheel radius = robot wheel radius times this.
    pub wheel_radius_scale: f64,
    /// Standard deviation of the measured x, y (m).
    pub noise_position_std: f64,
    /// Standard deviation of the measured theta (rad).
    pub noise_heading_std: f64,
    /// Seed of the noise.
    pub noise_seed: u64,
    /// `none`, `constant` or `random`.
    pub disturbance: DisturbanceKind,
    /// Constant disturbance on the right wheel (N m).
    pub disturbance_right: f64,
    /// Constant disturbance on the left wheel (N m).
    pub disturbance_left: f64,
    /// Standard deviation of the random disturbance (N m).
    pub disturbance_std: f64,
    /// Seed of the random disturbance.
    pub disturbance_seed: u64,
}

impl Default for PlantSection {
    fn default() -> Self {
        Self {
            model: PlantModel::Dynamic,
            velocity_gain: 50.0,
            velocity_gain_v: None,
            velocity_gain_w: None,
            mass_scale: 1.0,
            inertia_scale: 1.0,
            wheel_radius_scale: 1.0,
            noise_position_std: 0.0,
            noise_heading_std: 0.0,
            noise_seed: 1,
            disturbance: DisturbanceKind::None,
            disturbance_right: 0.0,
            disturbance_left: 0.0,
            disturbance_std: 0.0,
            disturbance_seed: 1,
        }
    }
}

/// `[reference]`, tagged by `kind`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ReferenceSection {
    /// A circle (the paper's eq. 27 by default).
    Circle {
        /// Centre [x, y] (m).
        #[serde(default)]
        center: [f64; 2],
        /// Radius (m).
        #[serde(default = "four")]
        radius: f64,
        /// Speed (m/s).
        #[serde(default = "four")]
        speed: f64,
        /// Polar angle of the start about the centre (rad).
        #[serde(default)]
        start_angle: f64,
        /// Clockwise.
        #[serde(default)]
        clockwise: bool,
    },
    /// A straight line.
    Line {
        /// Start [x, y] (m).
        #[serde(default)]
        start: [f64; 2],
        /// Direction (rad).
        #[serde(default)]
        heading: f64,
        /// Speed (m/s).
        #[serde(default = "one")]
        speed: f64,
    },
    /// A lemniscate of Bernoulli.
    Lemniscate {
        /// Centre [x, y] (m).
        #[serde(default)]
        center: [f64; 2],
        /// Half-width (m).
        #[serde(default = "four")]
        a: f64,
        /// Parameter rate (rad/s).
        #[serde(default = "half")]
        rate: f64,
        /// Parameter at t = 0 (rad).
        #[serde(default)]
        phase: f64,
    },
    /// A figure-eight (lemniscate of Gerono).
    FigureEight {
        /// Centre [x, y] (m).
        #[serde(default)]
        center: [f64; 2],
        /// Half-width (m).
        #[serde(default = "four")]
        a: f64,
        /// Height scale (m).
        #[serde(default = "four")]
        b: f64,
        /// Parameter rate (rad/s).
        #[serde(default = "half")]
        rate: f64,
        /// Parameter at t = 0 (rad).
        #[serde(default)]
        phase: f64,
    },
    /// A sinusoid.
    Sinusoid {
        /// Start [x, y] (m).
        #[serde(default)]
        start: [f64; 2],
        /// Mean direction (rad).
        #[serde(default)]
        heading: f64,
        /// Forward speed (m/s).
        #[serde(default = "one")]
        speed: f64,
        /// Lateral amplitude (m).
        #[serde(default = "one")]
        amplitude: f64,
        /// Period (s).
        #[serde(default = "four")]
        period: f64,
    },
    /// A point standing still.
    Stationary {
        /// Pose [x m, y m, theta rad].
        #[serde(default)]
        pose: [f64; 3],
    },
    /// A target driven by (v_d, w_d) knots [t s, v m/s, w rad/s], linear in between.
    Profile {
        /// Start pose [x m, y m, theta rad].
        #[serde(default)]
        start: [f64; 3],
        /// Knots [t, v, w]; the first at t = 0.
        knots: Vec<[f64; 3]>,
    },
    /// A cubic spline through waypoints [x, y] (m) at a constant speed (m/s).
    Spline {
        /// Waypoints.
        waypoints: Vec<[f64; 2]>,
        /// Speed (m/s).
        #[serde(default = "one")]
        speed: f64,
    },
}

fn four() -> f64 {
    4.0
}
fn one() -> f64 {
    1.0
}
fn half() -> f64 {
    0.5
}

impl Default for ReferenceSection {
    fn default() -> Self {
        Self::Circle { center: [0.0, 0.0], radius: 4.0, speed: 4.0, start_angle: 0.0, clockwise: false }
    }
}

/// Heading strategy names.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StrategyName {
    /// theta_r (eq. 9).
    Reference,
    /// theta_TR (eq. 12).
    LineOfSight,
    /// theta_TVR (eqs. 14-16).
    #[default]
    Intercept,
}

impl StrategyName {
    /// All three, in the paper's order.
    pub const ALL: [StrategyName; 3] = [Self::Reference, Self::LineOfSight, Self::Intercept];
    /// The paper's symbol.
    pub fn symbol(&self) -> &'static str {
        match self {
            Self::Reference => "theta_r",
            Self::LineOfSight => "theta_TR",
            Self::Intercept => "theta_TVR",
        }
    }
    /// The snake_case name.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Reference => "reference",
            Self::LineOfSight => "line_of_sight",
            Self::Intercept => "intercept",
        }
    }
}

/// Which rate the controller is fed as w_d.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RateName {
    /// The reference's w_d (the paper).
    #[default]
    Reference,
    /// The desired heading's own rate.
    Heading,
}

/// `[heading]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HeadingSection {
    /// `reference`, `line_of_sight` or `intercept`.
    pub strategy: StrategyName,
    /// `reference` (the paper) or `heading`.
    pub rate: RateName,
    /// v_min of eq. 15 (m/s).
    pub min_speed: f64,
    /// A fixed interceptor speed for eq. 15 (m/s) instead of the measured one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nominal_speed: Option<f64>,
    /// Close-range blend radius (m); 0 for none. Default: 0.05 for `intercept`, none for
    /// `line_of_sight` (NOTES.md, convention 4).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub blend_radius: Option<f64>,
}

impl Default for HeadingSection {
    fn default() -> Self {
        Self {
            strategy: StrategyName::Intercept,
            rate: RateName::Reference,
            min_speed: 0.1,
            nominal_speed: None,
            blend_radius: None,
        }
    }
}

/// `lambda_2` mode of the sliding mode.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Lambda2Mode {
    /// Fixed `lambda2` with the singularity guard.
    #[default]
    Fixed,
    /// `lambda2 = lambda3 kappa / (|x_e| + 1)`.
    StateDependent,
}

/// `[controller]`, tagged by `kind`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ControllerSection {
    /// First-order sliding mode (eqs. 19-21), Table 2 and Table 3 (theta_TVR) by default.
    SlidingMode {
        /// Gain g1.
        #[serde(default = "smc_g1")]
        g1: f64,
        /// Gain g2.
        #[serde(default = "smc_g2")]
        g2: f64,
        /// Boundary layer phi.
        #[serde(default = "half")]
        phi: f64,
        /// lambda_1.
        #[serde(default = "one")]
        lambda1: f64,
        /// lambda_2 (fixed mode).
        #[serde(default = "six")]
        lambda2: f64,
        /// lambda_3.
        #[serde(default = "one")]
        lambda3: f64,
        /// `fixed` or `state_dependent`.
        #[serde(default)]
        lambda2_mode: Lambda2Mode,
        /// kappa in [0, 1] (state-dependent mode).
        #[serde(default = "one")]
        kappa: f64,
        /// Smallest |lambda2 x_e + lambda3| the inversion uses.
        #[serde(default = "margin")]
        singularity_margin: f64,
    },
    /// Backstepping with the shunting model (eqs. 22-23), Table 2 and Table 6 (theta_TVR).
    Backstepping {
        /// k1.
        #[serde(default = "two")]
        k1: f64,
        /// k2.
        #[serde(default = "six")]
        k2: f64,
        /// k3.
        #[serde(default = "six")]
        k3: f64,
        /// A.
        #[serde(default = "bs_a")]
        a: f64,
        /// B = D unless `d` is given.
        #[serde(default = "hundred")]
        b: f64,
        /// D; defaults to B.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        d: Option<f64>,
    },
    /// Kanayama's law.
    Kanayama {
        /// K_x.
        #[serde(default = "two")]
        kx: f64,
        /// K_y.
        #[serde(default = "six")]
        ky: f64,
        /// K_theta.
        #[serde(default = "six")]
        ktheta: f64,
    },
}

fn smc_g1() -> f64 {
    13.1741
}
fn smc_g2() -> f64 {
    32.7398
}
fn six() -> f64 {
    6.0
}
fn two() -> f64 {
    2.0
}
fn margin() -> f64 {
    0.05
}
fn bs_a() -> f64 {
    55.1726
}
fn hundred() -> f64 {
    100.0
}

impl Default for ControllerSection {
    fn default() -> Self {
        Self::SlidingMode {
            g1: smc_g1(),
            g2: smc_g2(),
            phi: 0.5,
            lambda1: 1.0,
            lambda2: 6.0,
            lambda3: 1.0,
            lambda2_mode: Lambda2Mode::Fixed,
            kappa: 1.0,
            singularity_margin: margin(),
        }
    }
}

impl ControllerSection {
    /// The controller's kind name.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::SlidingMode { .. } => "sliding_mode",
            Self::Backstepping { .. } => "backstepping",
            Self::Kanayama { .. } => "kanayama",
        }
    }
    /// Each kind with its defaults.
    pub fn defaults_of(kind: &str) -> Option<Self> {
        Some(match kind {
            "sliding_mode" => Self::default(),
            "backstepping" => Self::Backstepping { k1: 2.0, k2: 6.0, k3: 6.0, a: bs_a(), b: 100.0, d: None },
            "kanayama" => Self::Kanayama { kx: 2.0, ky: 6.0, ktheta: 6.0 },
            _ => return None,
        })
    }
}

/// `[simulation]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationSection {
    /// Integration step (s).
    pub dt: f64,
    /// Horizon (s).
    pub horizon: f64,
    /// The controller runs every this many steps.
    pub control_every: u32,
    /// A run with |v_c| above this (m/s) fails.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub command_bound_v: Option<f64>,
    /// A run with |w_c| above this (rad/s) fails.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub command_bound_w: Option<f64>,
    /// Keep every this many steps in the trace.
    pub trace_decimation: usize,
}

impl Default for SimulationSection {
    fn default() -> Self {
        Self {
            dt: 1e-3,
            horizon: 10.0,
            control_every: 1,
            command_bound_v: None,
            command_bound_w: None,
            trace_decimation: 10,
        }
    }
}

/// `[metrics]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MetricsSection {
    /// |x_e|, |y_e| threshold of convergence (m).
    pub position_threshold: f64,
    /// |theta_e| threshold of convergence (rad).
    pub heading_threshold: f64,
    /// Distance at which the target counts as reached (m).
    pub reach_radius: f64,
}

impl Default for MetricsSection {
    fn default() -> Self {
        Self { position_threshold: 0.05, heading_threshold: 0.05, reach_radius: 0.05 }
    }
}

/// A tuned parameter in `[tune]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamSpec {
    /// The controller parameter's name.
    pub name: String,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

/// `[tune]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TuneSection {
    /// Parameters and bounds; default: the paper's (g1, g2 / a, bd / kx, ky, ktheta) in [0.1, 100].
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub params: Vec<ParamSpec>,
    /// The cost metric.
    pub cost: Metric,
    /// `mean` or `worst` over the scenario set.
    pub aggregate: Aggregate,
    /// Seed of the swarm.
    pub seed: u64,
    /// Cost of a failed run.
    pub penalty: f64,
    /// During tuning, a run with |v_c| above this (m/s) fails (unless the simulation sets a bound).
    pub command_bound_v: f64,
    /// During tuning, a run with |w_c| above this (rad/s) fails.
    pub command_bound_w: f64,
    /// Further initial poses [x, y, theta]: the scenario set is the scenario's start plus these.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub starts: Vec<[f64; 3]>,
    /// Swarm options (MATLAB's defaults).
    pub swarm: SwarmOptions,
}

impl Default for TuneSection {
    fn default() -> Self {
        Self {
            params: Vec::new(),
            cost: Metric::ItseTracking,
            aggregate: Aggregate::Mean,
            seed: 1,
            penalty: 1e6,
            command_bound_v: 100.0,
            command_bound_w: 1000.0,
            starts: Vec::new(),
            swarm: SwarmOptions::default(),
        }
    }
}
