//! `[sweep]`: a robustness campaign.

use super::{ReferenceSection, StrategyName};
use serde::{Deserialize, Serialize};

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
