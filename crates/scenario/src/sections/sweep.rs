//! `[sweep]`: a robustness campaign (`waylay sweep`): which headings and controllers, over which
//! starts, references, speed ratios, plant mismatch, noise and torque limits.

use super::control::HeadingParams;
use super::reference;
use crate::key::{choice, int, Dv, Key, Ty};
use crate::reader::Table;
use crate::InputError;
use waylay_core::sim::Reference;
use waylay_core::sweep::{Dimension, Range, SweepMode, SweepSpec, DIMENSION_COUNT};
use waylay_core::{Controller, ControllerKind, HeadingKind, HeadingStrategy};

/// The most runs a campaign may ask for (cases times configurations).
pub const MAX_RUNS: usize = 1_000_000;

const MODE: Key = choice(
    "mode",
    &["monte_carlo", "grid"],
    "monte_carlo",
    "seeded uniform draws, or every combination of grid_points values per varied dimension",
);
const CASES: Key = int(
    "cases",
    100,
    1,
    MAX_RUNS as i64,
    "Monte-Carlo cases (each runs every strategy with every controller)",
);
const GRID_POINTS: Key = int("grid_points", 5, 1, 1_000, "values per varied dimension of a grid");
const SEED: Key = int("seed", 1, 0, i64::MAX, "seed of the draws");
const STRATEGIES: Key = Key {
    name: "strategies",
    ty: Ty::Choices { of: &HeadingKind::NAMES, max: 5 },
    default: Dv::None,
    unit: "",
    doc: crate::key::doc_of("the headings compared; default: the paper's three"),
};
const CONTROLLERS: Key = Key { name: "controllers", ty: Ty::Choices { of: &ControllerKind::NAMES, max: 4 }, default: Dv::None, unit: "", doc: "the controllers compared (the file's parameters for its own kind, defaults otherwise); default: sliding_mode, backstepping" };
const REFERENCES: Key = Key {
    name: "references",
    ty: Ty::Tables { max: 100 },
    default: Dv::Empty,
    unit: "",
    doc: crate::key::doc_of("references drawn from, each as a [reference] table; default: the scenario's"),
};

/// The `[min, max]` key of a dimension.
pub fn dimension_key(d: Dimension) -> Key {
    let doc = match d {
        Dimension::StartX => "initial x",
        Dimension::StartY => "initial y",
        Dimension::StartHeading => "initial heading",
        Dimension::SpeedRatio => "target speed over the robot's top speed (sets the wheel-speed limit)",
        Dimension::MassScale => "plant mass over the model's",
        Dimension::InertiaScale => "plant inertia over the model's",
        Dimension::WheelRadiusScale => "plant wheel radius over the model's",
        Dimension::NoisePosition => "standard deviation of the measured position",
        Dimension::NoiseHeading => "standard deviation of the measured heading",
        Dimension::TorqueLimit => "wheel torque limit",
        Dimension::ServoTimeConstantScale => {
            "the plant's velocity-loop time constant (the servo's, or 1/K) over the scenario's"
        }
        Dimension::LatencyTicks => "command latency, rounded to whole control ticks (0 to 8)",
    };
    Key {
        name: d.key(),
        ty: Ty::Interval(d.accepted()),
        default: Dv::None,
        unit: d.unit(),
        doc: crate::key::doc_of(doc),
    }
}

/// A latency range within what the loop holds (0 to 8 control ticks).
pub(crate) fn check_latency(
    t: &Table<'_>,
    ranges: &[Option<Range>; DIMENSION_COUNT],
) -> Result<(), InputError> {
    let max = f64::from(waylay_core::closed_loop::MAX_LATENCY_TICKS);
    match ranges.get(Dimension::LatencyTicks.index()).copied().flatten() {
        Some(r) if r.max > max => {
            let key = Dimension::LatencyTicks.key();
            Err(t.fail(
                key,
                format!("[{}, {}] is not accepted: expected ticks within [0, {max}]", r.min, r.max),
            ))
        }
        _ => Ok(()),
    }
}

/// The keys of `[sweep]`.
pub fn keys() -> Vec<Key> {
    let mut k = vec![MODE, CASES, GRID_POINTS, SEED, STRATEGIES, CONTROLLERS, REFERENCES];
    k.extend(Dimension::ALL.map(dimension_key));
    k
}

/// What `[sweep]` says.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSettings {
    /// The cases.
    pub spec: SweepSpec,
    /// The references drawn from (empty: the scenario's).
    pub references: Vec<Reference<f64>>,
    /// Every (strategy, controller) pair, strategies inner.
    pub configs: Vec<(HeadingStrategy<f64>, Controller<f64>)>,
}

/// Why a campaign is too large.
#[cfg(not(feature = "hints"))]
fn too_many(settings: &SweepSettings) -> String {
    format!("a campaign of {} runs is not accepted: expected at most {MAX_RUNS}", settings.runs())
}

/// Why a campaign is too large, with its size in floating point (a grid's count of cases can be
/// beyond any integer: 100 points over 10 dimensions are 1e20 cases).
#[cfg(feature = "hints")]
fn too_many(settings: &SweepSettings) -> String {
    let spec = &settings.spec;
    let refs = settings.references.len().max(1) as f64;
    let (cases, how) = match spec.mode {
        SweepMode::Grid => {
            let varied = spec.ranges.iter().filter(|r| r.is_some()).count();
            let cases = (spec.grid_points.max(1) as f64).powi(varied as i32) * refs;
            let refs = if refs > 1.0 { format!(" x {refs} references") } else { String::new() };
            (cases, format!(", {} points over {varied} dimensions{refs},", spec.grid_points))
        }
        SweepMode::MonteCarlo => (spec.cases as f64 * refs, String::new()),
    };
    let configs = settings.configs.len();
    format!(
        "a campaign of {:.3e} runs ({cases:.3e} cases{how} x {configs} configurations) is not accepted: expected \
         at most {MAX_RUNS}",
        cases * configs as f64
    )
}

impl SweepSettings {
    /// Runs the campaign asks for.
    pub fn runs(&self) -> usize {
        self.spec.case_count(self.references.len()).saturating_mul(self.configs.len())
    }
}

pub(crate) fn read(
    t: &Table<'_>,
    heading: &HeadingParams,
    controller_of: &dyn Fn(ControllerKind) -> Controller<f64>,
    horizon: f64,
    dt: f64,
) -> Result<SweepSettings, InputError> {
    let mode = if t.choice(&MODE)? == "grid" { SweepMode::Grid } else { SweepMode::MonteCarlo };
    let (cases, grid_points) = match mode {
        SweepMode::Grid => {
            t.forbid(&CASES, "with mode = \"grid\" (the grid sets the cases)")?;
            (0, t.size(&GRID_POINTS)?)
        }
        SweepMode::MonteCarlo => {
            t.forbid(&GRID_POINTS, "with mode = \"monte_carlo\"")?;
            (t.size(&CASES)?, 1)
        }
    };
    let mut ranges = [None; DIMENSION_COUNT];
    for (slot, d) in ranges.iter_mut().zip(Dimension::ALL) {
        *slot = t.opt_interval(&dimension_key(d))?.map(|[lo, hi]| Range::new(lo, hi));
    }
    check_latency(t, &ranges)?;
    let spec = SweepSpec { mode, cases, grid_points, seed: t.uint(&SEED)?, ranges };
    let mut references = Vec::new();
    for r in t.tables(&REFERENCES)? {
        let (path, standoff) = reference::read(&r, horizon, dt)?;
        if standoff != [0.0, 0.0] {
            let why = "a stand-off is the scenario's: set it in [reference], where every case keeps it";
            return Err(r.fail_here(why));
        }
        references.push(path);
    }
    let strategies =
        t.opt_choices(&STRATEGIES)?.unwrap_or(HeadingKind::PAPER.map(HeadingKind::name).to_vec());
    let controllers = t.opt_choices(&CONTROLLERS)?.unwrap_or(vec!["sliding_mode", "backstepping"]);
    let mut configs = Vec::new();
    for c in controllers.iter().filter_map(|c| ControllerKind::from_name(c)) {
        for s in strategies.iter().filter_map(|s| HeadingKind::from_name(s)) {
            configs.push((heading.strategy(s), controller_of(c)));
        }
    }
    let settings = SweepSettings { spec, references, configs };
    if settings.runs() > MAX_RUNS {
        let key = if mode == SweepMode::Grid { GRID_POINTS.name } else { CASES.name };
        return Err(t.fail(key, too_many(&settings)));
    }
    t.finish(&keys())?;
    Ok(settings)
}
