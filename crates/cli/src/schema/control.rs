//! `[heading]` and `[controller]`.

use super::defaults::{half, one};
use serde::{Deserialize, Serialize};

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
