//! Robustness campaigns (behind `std`): many closed-loop runs over sampled starts, references,
//! speed ratios, plant mismatch, noise and torque limits, for several strategies and controllers,
//! in parallel and identical whatever the number of threads.
//!
//! ```
//! use waylay_core::sim::Scenario;
//! use waylay_core::sweep::{run_campaign, Range, SweepSpec};
//! let mut base = Scenario::<f64>::paper();
//! base.horizon = 2.0;
//! let spec = SweepSpec { cases: 4, start_x: Some(Range::new(4.0, 8.0)), ..SweepSpec::default() };
//! let configs = [(base.strategy, base.controller)];
//! let rows = run_campaign(&spec, &base, &[], &configs);
//! assert_eq!(rows.len(), 4);
//! ```

mod stats;

pub use stats::{quantile, summarize, Distribution, GroupSummary, Loss};

use crate::sim::{Reference, Scenario, Simulation};
use crate::{Controller, HeadingStrategy, Pose};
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
    /// Initial x (m).
    pub start_x: Option<Range>,
    /// Initial y (m).
    pub start_y: Option<Range>,
    /// Initial heading (rad).
    pub start_heading: Option<Range>,
    /// Target speed over the robot's top speed; the robot's wheel-speed limit is set to
    /// `|v_d(0)| / ratio / R` (needs a moving target).
    pub speed_ratio: Option<Range>,
    /// Plant mass over the model's.
    pub mass_scale: Option<Range>,
    /// Plant inertia over the model's.
    pub inertia_scale: Option<Range>,
    /// Plant wheel radius over the model's.
    pub wheel_radius_scale: Option<Range>,
    /// Standard deviation of the measured position (m).
    pub noise_position: Option<Range>,
    /// Standard deviation of the measured heading (rad).
    pub noise_heading: Option<Range>,
    /// Wheel torque limit (N m).
    pub torque_limit: Option<Range>,
}

impl Default for SweepSpec {
    fn default() -> Self {
        Self {
            mode: SweepMode::MonteCarlo,
            cases: 100,
            grid_points: 5,
            seed: 1,
            start_x: None,
            start_y: None,
            start_heading: None,
            speed_ratio: None,
            mass_scale: None,
            inertia_scale: None,
            wheel_radius_scale: None,
            noise_position: None,
            noise_heading: None,
            torque_limit: None,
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
    /// The sampled values in the order of [`DIMENSIONS`], `None` where not varied.
    pub values: [Option<f64>; 10],
}

/// The names of the dimensions, in the order of [`Case::values`].
pub const DIMENSIONS: [&str; 10] = [
    "start_x",
    "start_y",
    "start_heading",
    "speed_ratio",
    "mass_scale",
    "inertia_scale",
    "wheel_radius_scale",
    "noise_position",
    "noise_heading",
    "torque_limit",
];

impl SweepSpec {
    fn ranges(&self) -> [Option<Range>; 10] {
        [
            self.start_x,
            self.start_y,
            self.start_heading,
            self.speed_ratio,
            self.mass_scale,
            self.inertia_scale,
            self.wheel_radius_scale,
            self.noise_position,
            self.noise_heading,
            self.torque_limit,
        ]
    }

    /// The cases of the campaign over `references` references (1 when only the base is used):
    /// Monte-Carlo draws come from a generator seeded by `(seed, index)`, so a case does not depend
    /// on any other; a grid enumerates every combination, references outermost.
    pub fn cases(&self, references: usize) -> Vec<Case> {
        let refs = references.max(1);
        let ranges = self.ranges();
        match self.mode {
            SweepMode::MonteCarlo => (0..self.cases)
                .map(|index| {
                    let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
                    rng.set_stream(index as u64);
                    let reference = rng.random_range(0..refs);
                    let mut values = [None; 10];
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
                let per_ref = n.pow(varied.len() as u32);
                (0..refs * per_ref)
                    .map(|index| {
                        let mut rest = index % per_ref;
                        let mut values = [None; 10];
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
    let v = |i: usize| case.values.get(i).copied().flatten();
    if let Some(x) = v(0) {
        s.initial_pose.x = x;
    }
    if let Some(y) = v(1) {
        s.initial_pose.y = y;
    }
    if let Some(th) = v(2) {
        s.initial_pose.theta = th;
    }
    if let Some(ratio) = v(3) {
        use crate::trajectory::Trajectory;
        let v_d = s.reference.sample(0.0).v.abs();
        if ratio > 0.0 && v_d > 0.0 {
            s.limits.wheel_speed = Some(v_d / ratio / s.model.wheel_radius);
        }
    }
    if let Some(m) = v(4) {
        s.plant.mass = s.model.mass * m;
        s.plant.platform_mass = s.model.platform_mass * m;
    }
    if let Some(i) = v(5) {
        s.plant.inertia = s.model.inertia * i;
    }
    if let Some(r) = v(6) {
        s.plant.wheel_radius = s.model.wheel_radius * r;
    }
    let (np, nh) = (v(7), v(8));
    if np.is_some() || nh.is_some() {
        let seed = base.noise.map_or(0, |n| n.seed) ^ (case.index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        s.noise = Some(crate::sim::Noise { position: np.unwrap_or(0.0), heading: nh.unwrap_or(0.0), seed });
    }
    if let Some(t) = v(9) {
        s.limits.torque = Some(t);
    }
    s
}

/// One run of a campaign.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRow {
    /// The case.
    pub case: Case,
    /// Controller name.
    pub controller: &'static str,
    /// Strategy name.
    pub strategy: &'static str,
    /// The start pose of the case.
    pub start: Pose<f64>,
    /// ITSE on the tracking error (`None` for a failed run).
    pub itse: Option<f64>,
    /// Convergence time of the tracking error (s), `None` if it did not converge.
    pub convergence: Option<f64>,
    /// Mechanical energy (J), `None` for a failed run.
    pub energy: Option<f64>,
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
    let cases = spec.cases(references.len());
    cases
        .par_iter()
        .flat_map_iter(|case| {
            let scenario = apply(base, references, case);
            let rows: Vec<RunRow> = configs
                .iter()
                .map(|(strategy, controller)| {
                    let s = Scenario { strategy: *strategy, controller: *controller, ..scenario.clone() };
                    let start = s.initial_pose;
                    let outcome = Simulation::new(s)
                        .map_err(|e| e.to_string())
                        .and_then(|sim| sim.run(&mut ()).map_err(|e| e.to_string()));
                    match outcome {
                        Ok(r) => RunRow {
                            case: *case,
                            controller: controller.name(),
                            strategy: strategy.name(),
                            start,
                            itse: Some(r.metrics.tracking.itse),
                            convergence: r.metrics.tracking.convergence_time,
                            energy: Some(r.metrics.mechanical_energy),
                            failure: None,
                        },
                        Err(e) => RunRow {
                            case: *case,
                            controller: controller.name(),
                            strategy: strategy.name(),
                            start,
                            itse: None,
                            convergence: None,
                            energy: None,
                            failure: Some(e),
                        },
                    }
                })
                .collect();
            progress();
            rows
        })
        .collect()
}
