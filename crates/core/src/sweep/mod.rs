//! Robustness campaigns (behind `std`): many closed-loop runs over sampled starts, references,
//! speed ratios, plant mismatch, noise and torque limits, for several strategies and controllers,
//! in parallel and identical whatever the number of threads.
//!
//! ```
//! use waylay_core::sim::Scenario;
//! use waylay_core::sweep::{run_campaign, Dimension, Range, SweepSpec};
//! let mut base = Scenario::<f64>::paper();
//! base.closed_loop.horizon = 2.0;
//! let spec = SweepSpec { cases: 4, ..SweepSpec::default() }.with(Dimension::StartX, Range::new(4.0, 8.0));
//! let configs = [(base.closed_loop.strategy, base.closed_loop.controller)];
//! let rows = run_campaign(&spec, &base, &[], &configs);
//! assert_eq!(rows.len(), 4);
//! ```

mod stats;

pub use stats::{head_to_head, quantile, summarize, Distribution, GroupSummary, HeadToHead, Loss};

use crate::sim::{RealPeaks, Reference, Scenario, Simulation};
use crate::{Controller, ControllerKind, HeadingKind, HeadingStrategy, Pose};
use core::sync::atomic::{AtomicBool, Ordering};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::string::{String, ToString};
use std::vec::Vec;

/// A closed interval `[min, max]` sampled uniformly (Monte-Carlo) or at evenly spaced points (grid).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Lower end.
    pub min: f64,
    /// Upper end.
    pub max: f64,
}

impl Range {
    /// `[min, max]`.
    pub const fn new(min: f64, max: f64) -> Self {
        Self { min, max }
    }
    fn at(&self, u: f64) -> f64 {
        self.min + (self.max - self.min) * u
    }
}

/// How the cases are drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SweepMode {
    /// Seeded uniform samples, `cases` of them.
    #[default]
    MonteCarlo,
    /// A full grid with `grid_points` values per varied dimension (`cases` is ignored).
    Grid,
}

/// A dimension a campaign (or a robust tuning) varies: the one list of them, with each one's key
/// in the scenario file, its unit and the values it accepts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Dimension {
    /// Initial x (m).
    StartX,
    /// Initial y (m).
    StartY,
    /// Initial heading (rad).
    StartHeading,
    /// Target speed over the robot's top speed; the robot's wheel-speed limit is set to
    /// `|v_d(0)| / ratio / R` (needs a moving target).
    SpeedRatio,
    /// Plant mass (and platform mass) over the model's.
    MassScale,
    /// Plant inertia over the model's.
    InertiaScale,
    /// Plant wheel radius over the model's.
    WheelRadiusScale,
    /// Standard deviation of the measured position (m).
    NoisePosition,
    /// Standard deviation of the measured heading (rad).
    NoiseHeading,
    /// Wheel torque limit (N m).
    TorqueLimit,
    /// The plant's servo time constant over the scenario's (a servo plant).
    ServoTimeConstantScale,
    /// Command latency (control ticks), rounded to a whole number.
    LatencyTicks,
}

/// The number of dimensions.
pub const DIMENSION_COUNT: usize = 12;

impl Dimension {
    /// Every dimension, in the order of [`Case::values`].
    pub const ALL: [Dimension; DIMENSION_COUNT] = [
        Self::StartX,
        Self::StartY,
        Self::StartHeading,
        Self::SpeedRatio,
        Self::MassScale,
        Self::InertiaScale,
        Self::WheelRadiusScale,
        Self::NoisePosition,
        Self::NoiseHeading,
        Self::TorqueLimit,
        Self::ServoTimeConstantScale,
        Self::LatencyTicks,
    ];

    /// The key in a scenario's `[sweep]` section (and a column of `runs.csv`).
    pub const fn key(self) -> &'static str {
        match self {
            Self::StartX => "start_x",
            Self::StartY => "start_y",
            Self::StartHeading => "start_heading",
            Self::SpeedRatio => "speed_ratio",
            Self::MassScale => "mass_scale",
            Self::InertiaScale => "inertia_scale",
            Self::WheelRadiusScale => "wheel_radius_scale",
            Self::NoisePosition => "noise_position_std",
            Self::NoiseHeading => "noise_heading_std",
            Self::TorqueLimit => "torque_limit",
            Self::ServoTimeConstantScale => "servo_time_constant_scale",
            Self::LatencyTicks => "latency_ticks",
        }
    }

    /// The unit of its values.
    pub const fn unit(self) -> &'static str {
        match self {
            Self::StartX | Self::StartY | Self::NoisePosition => "m",
            Self::StartHeading | Self::NoiseHeading => "rad",
            Self::TorqueLimit => "N m",
            Self::LatencyTicks => "control ticks",
            _ => "",
        }
    }

    /// The values each end of its range accepts.
    pub const fn accepted(self) -> crate::Accepted {
        match self {
            Self::StartX | Self::StartY | Self::StartHeading => crate::Accepted::SignedMagnitude,
            Self::NoisePosition | Self::NoiseHeading => crate::Accepted::MagnitudeOrZero,
            Self::LatencyTicks => crate::Accepted::NonNegative,
            _ => crate::Accepted::Magnitude,
        }
    }

    /// Its position in [`Dimension::ALL`].
    pub const fn index(self) -> usize {
        self as usize
    }
}

/// What a campaign varies. A dimension left `None` keeps the base scenario's value.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSpec {
    /// Monte-Carlo or grid.
    pub mode: SweepMode,
    /// Number of Monte-Carlo cases.
    pub cases: usize,
    /// Points per varied dimension of a grid.
    pub grid_points: usize,
    /// Seed of the Monte-Carlo draws.
    pub seed: u64,
    /// The range of each dimension, in the order of [`Dimension::ALL`]; `None` where not varied.
    pub ranges: [Option<Range>; DIMENSION_COUNT],
}

impl Default for SweepSpec {
    fn default() -> Self {
        Self {
            mode: SweepMode::MonteCarlo,
            cases: 100,
            grid_points: 5,
            seed: 1,
            ranges: [None; DIMENSION_COUNT],
        }
    }
}

/// The values of one case, one per varied dimension, plus the reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Case {
    /// Index of the case.
    pub index: usize,
    /// Index into the list of references (0 for the base scenario's).
    pub reference: usize,
    /// The sampled values in the order of [`Dimension::ALL`], `None` where not varied.
    pub values: [Option<f64>; DIMENSION_COUNT],
}

impl Case {
    /// The value of dimension `d`, if varied.
    pub fn value(&self, d: Dimension) -> Option<f64> {
        self.values.get(d.index()).copied().flatten()
    }
}

impl SweepSpec {
    /// `self` with dimension `d` varied over `range`.
    pub fn with(mut self, d: Dimension, range: Range) -> Self {
        if let Some(r) = self.ranges.get_mut(d.index()) {
            *r = Some(range);
        }
        self
    }

    /// The number of cases over `references` references, without building them (saturating).
    pub fn case_count(&self, references: usize) -> usize {
        let refs = references.max(1);
        match self.mode {
            SweepMode::MonteCarlo => self.cases,
            SweepMode::Grid => {
                let varied = self.ranges.iter().filter(|r| r.is_some()).count() as u32;
                self.grid_points.max(1).saturating_pow(varied).saturating_mul(refs)
            }
        }
    }

    /// The cases of the campaign over `references` references (1 when only the base is used):
    /// Monte-Carlo draws come from a generator seeded by `(seed, index)`, so a case does not depend
    /// on any other; a grid enumerates every combination, references outermost.
    pub fn cases(&self, references: usize) -> Vec<Case> {
        let refs = references.max(1);
        let ranges = self.ranges;
        match self.mode {
            SweepMode::MonteCarlo => (0..self.cases)
                .map(|index| {
                    let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
                    rng.set_stream(index as u64);
                    let reference = rng.random_range(0..refs);
                    let mut values = [None; DIMENSION_COUNT];
                    for (v, r) in values.iter_mut().zip(ranges) {
                        let u: f64 = rng.random();
                        *v = r.map(|r| r.at(u));
                    }
                    Case { index, reference, values }
                })
                .collect(),
            SweepMode::Grid => {
                let n = self.grid_points.max(1);
                let varied: Vec<usize> =
                    ranges.iter().enumerate().filter(|(_, r)| r.is_some()).map(|(i, _)| i).collect();
                let per_ref = n.saturating_pow(varied.len() as u32);
                (0..refs.saturating_mul(per_ref))
                    .map(|index| {
                        let mut rest = index % per_ref;
                        let mut values = [None; DIMENSION_COUNT];
                        for &d in &varied {
                            let k = rest % n;
                            rest /= n;
                            let u = if n == 1 { 0.5 } else { k as f64 / (n - 1) as f64 };
                            if let (Some(v), Some(Some(r))) = (values.get_mut(d), ranges.get(d)) {
                                *v = Some(r.at(u));
                            }
                        }
                        Case { index, reference: index / per_ref, values }
                    })
                    .collect()
            }
        }
    }
}

/// `base` with the case applied (and `references[case.reference]` when given).
pub fn apply(base: &Scenario<f64>, references: &[Reference<f64>], case: &Case) -> Scenario<f64> {
    let mut s = base.clone();
    if let Some(r) = references.get(case.reference) {
        s.reference = r.clone();
    }
    for d in Dimension::ALL {
        if let Some(x) = case.value(d) {
            apply_dimension(&mut s, d, x);
        }
    }
    let (np, nh) = (case.value(Dimension::NoisePosition), case.value(Dimension::NoiseHeading));
    if np.is_some() || nh.is_some() {
        let seed = base.noise.map_or(0, |n| n.seed) ^ (case.index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        s.noise = Some(crate::sim::Noise { position: np.unwrap_or(0.0), heading: nh.unwrap_or(0.0), seed });
    }
    s
}

/// Sets one dimension of `s` to `x` (the noise is set by [`apply`], both axes at once).
fn apply_dimension(s: &mut Scenario<f64>, d: Dimension, x: f64) {
    let c = &mut s.closed_loop;
    match d {
        Dimension::StartX => c.initial.pose.x = x,
        Dimension::StartY => c.initial.pose.y = x,
        Dimension::StartHeading => c.initial.pose.theta = x,
        Dimension::SpeedRatio => {
            use crate::trajectory::Trajectory;
            let v_d = s.reference.sample(0.0).v.abs();
            if x > 0.0 && v_d > 0.0 {
                c.limits.wheel_speed = Some(v_d / x / c.model.wheel_radius);
            }
        }
        Dimension::MassScale => {
            c.plant.mass = c.model.mass * x;
            c.plant.platform_mass = c.model.platform_mass * x;
        }
        Dimension::InertiaScale => c.plant.inertia = c.model.inertia * x,
        Dimension::WheelRadiusScale => c.plant.wheel_radius = c.model.wheel_radius * x,
        Dimension::NoisePosition | Dimension::NoiseHeading => {}
        Dimension::TorqueLimit => c.limits.torque = Some(x),
        Dimension::ServoTimeConstantScale => {
            c.velocity_loop.k_v /= x;
            c.velocity_loop.k_w /= x;
        }
        Dimension::LatencyTicks => {
            let ticks = libm::round(x).clamp(0.0, f64::from(crate::closed_loop::MAX_LATENCY_TICKS));
            c.latency_ticks = ticks as u32;
        }
    }
}

/// One run of a campaign.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRow {
    /// The case.
    pub case: Case,
    /// The controller.
    pub controller: ControllerKind,
    /// The heading strategy.
    pub strategy: HeadingKind,
    /// The start pose of the case.
    pub start: Pose<f64>,
    /// ITSE on the tracking error (`None` for a failed run).
    pub itse: Option<f64>,
    /// Convergence time of the tracking error (s), `None` if it did not converge.
    pub convergence: Option<f64>,
    /// Mechanical energy (J), `None` for a failed run or a plant without torques.
    pub energy: Option<f64>,
    /// Largest wheel torque (N m), `None` for a failed run or a plant without torques.
    pub peak_torque: Option<f64>,
    /// The robot's true peaks, `None` for a failed run.
    pub peaks: Option<RealPeaks<f64>>,
    /// Why the run failed, if it did.
    pub failure: Option<String>,
}

/// Runs every case with every (strategy, controller) pair, in parallel (rayon); the rows are in
/// case order, then in the order of `configs`, whatever the number of threads.
pub fn run_campaign(
    spec: &SweepSpec,
    base: &Scenario<f64>,
    references: &[Reference<f64>],
    configs: &[(HeadingStrategy<f64>, Controller<f64>)],
) -> Vec<RunRow> {
    run_campaign_with_progress(spec, base, references, configs, &|| {})
}

/// As [`run_campaign`], calling `progress` after each case (from any thread).
pub fn run_campaign_with_progress(
    spec: &SweepSpec,
    base: &Scenario<f64>,
    references: &[Reference<f64>],
    configs: &[(HeadingStrategy<f64>, Controller<f64>)],
    progress: &(dyn Fn() + Sync),
) -> Vec<RunRow> {
    run_cases(&spec.cases(references.len()), base, references, configs, progress, None)
}

/// Runs `cases` (a campaign's, or a [`Shard`] of them) with every pair of `configs`, as
/// [`run_campaign`] does; once `cancel` is set the cases not yet started are left out (the rows
/// are then incomplete, for a caller that discards them).
pub fn run_cases(
    cases: &[Case],
    base: &Scenario<f64>,
    references: &[Reference<f64>],
    configs: &[(HeadingStrategy<f64>, Controller<f64>)],
    progress: &(dyn Fn() + Sync),
    cancel: Option<&AtomicBool>,
) -> Vec<RunRow> {
    cases
        .par_iter()
        .flat_map_iter(|case| {
            if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                return Vec::new();
            }
            let scenario = apply(base, references, case);
            let rows: Vec<RunRow> = configs.iter().map(|config| run_row(&scenario, case, config)).collect();
            progress();
            rows
        })
        .collect()
}

/// One case with one (strategy, controller) pair.
fn run_row(
    scenario: &Scenario<f64>,
    case: &Case,
    (strategy, controller): &(HeadingStrategy<f64>, Controller<f64>),
) -> RunRow {
    let mut s = scenario.clone();
    (s.closed_loop.strategy, s.closed_loop.controller) = (*strategy, *controller);
    let start = s.closed_loop.initial.pose;
    let outcome = Simulation::new(s)
        .map_err(|e| e.to_string())
        .and_then(|sim| sim.run(&mut ()).map_err(|e| e.to_string()));
    let row = RunRow {
        case: *case,
        controller: controller.kind(),
        strategy: strategy.kind(),
        start,
        itse: None,
        convergence: None,
        energy: None,
        peak_torque: None,
        peaks: None,
        failure: None,
    };
    match outcome {
        Ok(r) => RunRow {
            itse: Some(r.metrics.tracking.itse),
            convergence: r.metrics.tracking.convergence_time,
            energy: r.metrics.has_torques.then_some(r.metrics.mechanical_energy),
            peak_torque: r.metrics.has_torques.then_some(r.metrics.peak_torque),
            peaks: Some(r.metrics.real),
            ..row
        },
        Err(e) => RunRow { failure: Some(e), ..row },
    }
}

/// Part `index` of `count` of a campaign, for machines that each run one (a batch scheduler's
/// array job, a cluster's tasks): the cases `[index N / count, (index + 1) N / count)` of its
/// `N`, contiguous, so that the parts' rows in order are the whole campaign's. Each case's
/// random draws are its own (its index is its stream), so a part's rows are the whole's.
///
/// ```
/// use waylay_core::sweep::Shard;
/// let parts: Vec<_> = (0..3).map(|k| Shard::new(k, 3).unwrap().range(10)).collect();
/// assert_eq!(parts, [0..3, 3..6, 6..10]);
/// assert!(Shard::new(3, 3).is_none() && Shard::new(0, 0).is_none());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    index: usize,
    count: usize,
}

impl Shard {
    /// Part `index` (from 0) of `count`; `None` unless `index < count`.
    pub fn new(index: usize, count: usize) -> Option<Self> {
        (index < count).then_some(Self { index, count })
    }

    /// Which part it is (from 0).
    pub fn index(&self) -> usize {
        self.index
    }

    /// How many parts there are.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Its case indices of a campaign of `cases`.
    pub fn range(&self, cases: usize) -> core::ops::Range<usize> {
        let at = |k: usize| ((k as u128 * cases as u128) / self.count as u128) as usize;
        at(self.index)..at(self.index + 1)
    }
}
