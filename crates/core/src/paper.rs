//! The paper's published numbers, in one place: Table 1 (the robot), Table 2 (the controllers'
//! constants), Tables 3 and 6 (the gains the PSO found and their `J_ITSE`), Table 5 (convergence
//! times), Table 4 (the time reductions) and eq. 27 (the circle and the start).
//!
//! Everything else (the defaults of the controllers and of the scenario file, the reproduction,
//! the examples and the tests) reads these constants; none writes the numbers again. Tables 4 and
//! 6 are the tables as they should be titled (their titles are swapped in print;
//! `docs/CONVENTIONS.md`).
//!
//! ```
//! use waylay_core::paper::{self, Heading};
//! assert_eq!(paper::SLIDING_MODE_GAINS.get(Heading::Intercept).map(|r| r.gains), Some([13.1741, 32.7398]));
//! assert_eq!(paper::ROBOT.mass, 4.5);
//! ```

/// Table 1 and the text: the robot (`L` m, `R` m, `m` kg, `I` kg m^2; `d = 0`, `I_w = 0`).
pub const ROBOT: Robot = Robot { half_track: 0.15, wheel_radius: 0.03, mass: 4.5, inertia: 3.0 };

/// Table 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Robot {
    /// Half track width `L` (m).
    pub half_track: f64,
    /// Wheel radius `R` (m).
    pub wheel_radius: f64,
    /// Total mass `m` (kg).
    pub mass: f64,
    /// Total inertia `I` (kg m^2).
    pub inertia: f64,
}

/// Table 2, FOSMC: boundary layer `phi` and `lambda = (lambda_1, lambda_2, lambda_3)`.
pub const SLIDING_MODE_CONSTANTS: SlidingModeConstants =
    SlidingModeConstants { phi: 0.5, lambda1: 1.0, lambda2: 6.0, lambda3: 1.0 };

/// Table 2, FOSMC constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlidingModeConstants {
    /// Boundary layer `phi`.
    pub phi: f64,
    /// `lambda_1`.
    pub lambda1: f64,
    /// `lambda_2`.
    pub lambda2: f64,
    /// `lambda_3`.
    pub lambda3: f64,
}

/// Table 2, backstepping: `k = (k_1, k_2, k_3)` of eq. 22.
pub const BACKSTEPPING_K: [f64; 3] = [2.0, 6.0, 6.0];

pub use crate::heading::HeadingKind as Heading;

/// One row of Table 3 or Table 6, with Table 5's convergence time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TunedRow {
    /// The tuned gains: `(g_1, g_2)` (Table 3) or `(A, B = D)` (Table 6).
    pub gains: [f64; 2],
    /// `J_ITSE` of eq. 24.
    pub j_itse: f64,
    /// Convergence time (s), Table 5.
    pub convergence_s: f64,
}

/// A table with one row per heading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ByHeading<R> {
    /// `theta_r`.
    pub reference: R,
    /// `theta_TR`.
    pub line_of_sight: R,
    /// `theta_TVR`.
    pub intercept: R,
}

impl<R: Copy> ByHeading<R> {
    /// The row of `heading`; `None` for the headings the paper does not have (the anchors).
    pub const fn get(&self, heading: Heading) -> Option<R> {
        match heading {
            Heading::Reference => Some(self.reference),
            Heading::LineOfSight => Some(self.line_of_sight),
            Heading::Intercept => Some(self.intercept),
            Heading::PurePursuit | Heading::ProportionalNavigation => None,
        }
    }
}

/// Table 3 (FOSMC `g_1, g_2` and J) with Table 5's convergence times.
pub const SLIDING_MODE_GAINS: ByHeading<TunedRow> = ByHeading {
    reference: TunedRow { gains: [32.5166, 44.9584], j_itse: 0.1152, convergence_s: 1.0 },
    line_of_sight: TunedRow { gains: [0.9444, 82.9444], j_itse: 0.4175, convergence_s: 4.0 },
    intercept: TunedRow { gains: [13.1741, 32.7398], j_itse: 0.0588, convergence_s: 0.7 },
};

/// Table 6 (backstepping `A, B = D` and J) with Table 5's convergence times.
pub const BACKSTEPPING_GAINS: ByHeading<TunedRow> = ByHeading {
    reference: TunedRow { gains: [37.2667, 100.0], j_itse: 0.1099, convergence_s: 1.2 },
    line_of_sight: TunedRow { gains: [94.2135, 18.2315], j_itse: 0.4476, convergence_s: 6.0 },
    intercept: TunedRow { gains: [55.1726, 100.0], j_itse: 0.0418, convergence_s: 1.1 },
};

/// Table 4: the convergence-time reduction of `theta_TVR` (%) against `theta_r` and `theta_TR`,
/// for FOSMC and backstepping.
pub const TIME_REDUCTION_PCT: TimeReductions =
    TimeReductions { sliding_mode: [30.0, 82.5], backstepping: [8.33, 81.66] };

/// Table 4's two rows: `[versus theta_r, versus theta_TR]` (%).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeReductions {
    /// FOSMC.
    pub sliding_mode: [f64; 2],
    /// Backstepping.
    pub backstepping: [f64; 2],
}

/// The bounds the paper's PSO searched for every gain (Table 6's `B = D = 100` sits on the upper
/// one; `docs/CONVENTIONS.md`, convention 8).
pub const GAIN_BOUNDS: [f64; 2] = [0.1, 100.0];

/// Eq. 27 corrected: the reference circle's speed `v_d` (m/s) and rate `w_d` (rad/s); its radius
/// is `v_d / w_d = 4 m` about the origin, from `(4, 0, pi/2)`.
pub const CIRCLE: CircleRef = CircleRef { speed: 4.0, rate: 1.0 };

/// Eq. 27's circle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CircleRef {
    /// `v_d` (m/s).
    pub speed: f64,
    /// `w_d` (rad/s).
    pub rate: f64,
}

impl CircleRef {
    /// The radius `v_d / w_d` (m).
    pub const fn radius(&self) -> f64 {
        self.speed / self.rate
    }
}

/// The robot's start in the simulation section: `(x, y, theta) = (6 m, 2 m, pi)`, at rest.
pub const INITIAL_POSE: [f64; 3] = [6.0, 2.0, core::f64::consts::PI];

/// The simulation the paper implies: RK4 step (s) and horizon (s) (`docs/CONVENTIONS.md`,
/// convention 2).
pub const STEP_S: f64 = 1e-3;
/// Horizon (s).
pub const HORIZON_S: f64 = 10.0;
