//! `[reference]`: the reference trajectory.

use super::defaults::{four, half, one};
use serde::{Deserialize, Serialize};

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

impl Default for ReferenceSection {
    fn default() -> Self {
        Self::Circle { center: [0.0, 0.0], radius: 4.0, speed: 4.0, start_angle: 0.0, clockwise: false }
    }
}
