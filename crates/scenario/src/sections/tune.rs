//! `[tune]`: what the optimizer tunes, on which cost, over which starts and cases; the
//! optimizer's own sections are in `optimizer.rs`.

use crate::key::{choice, int, num, opt_num, Dv, Key, Ty};
use crate::reader::Table;
use crate::InputError;
use waylay_core::closed_loop::{CommandBound, PlantKind};
use waylay_core::spec::Num;
use waylay_core::sweep::SweepSpec;
use waylay_core::tune::{Aggregate, Constraint, Cost, Metric, PolishOptions, SwarmOptions, TunedParam};
use waylay_core::{Accepted, Controller, Parameters, Pose};

/// Most extra starts of a tuning.
pub const MAX_STARTS: usize = 1_000;

const PARAMS: Key = Key {
    name: "params",
    ty: Ty::Tables { max: 16 },
    default: Dv::Empty,
    unit: "",
    doc: crate::key::doc_of("the tuned parameters [{ name, min, max }]; default: the paper's, in [0.1, 100]"),
};
const COST: Key = choice(
    "cost",
    &Metric::NAMES,
    "itse_tracking",
    "the metric minimised (docs/CONVENTIONS.md, convention 5), or a weighted sum: { itse_tracking = 1.0, torque_energy = 1e-5 }",
);
const CONSTRAINT_WEIGHT: Key = num(
    "constraint_weight",
    "",
    1.0,
    Accepted::Positive,
    "cost of a run 100 % beyond a bound of [tune.constraints] (the penalty grows in proportion)",
);
const POLISH: Key = choice(
    "polish",
    &["nelder_mead", "none"],
    "nelder_mead",
    "a local search from the optimizer's best point (MATLAB's HybridFcn): a bounded Nelder-Mead simplex, restarted smaller when it stalls, or none",
);
const POLISH_EVALUATIONS: Key = int(
    "polish_evaluations",
    200,
    2,
    100_000,
    "most objective evaluations of the polish (polish = \"nelder_mead\")",
);
const CVAR_FRACTION: Key = num(
    "cvar_fraction",
    "",
    0.1,
    Accepted::Between(0.0, 1.0),
    "the worst fraction of the scenarios that aggregate = \"cvar\" averages",
);
const ROBUST_CASES: Key = int(
    "cases",
    20,
    1,
    10_000,
    "perturbed scenarios, drawn once with the seed: every evaluation sees the same",
);
const ROBUST_SEED: Key = int("seed", 1, 0, i64::MAX, "seed of the draws");

/// The keys of `[tune.robust]`: the cases, their seed, and the `[sweep]` dimensions.
pub fn robust_keys() -> Vec<Key> {
    let mut k = vec![ROBUST_CASES, ROBUST_SEED];
    k.extend(waylay_core::sweep::Dimension::ALL.map(super::sweep::dimension_key));
    k
}

const AGGREGATE: Key = choice("aggregate", &Aggregate::NAMES, "mean", "how the costs of the starts combine");
const SEED: Key = int("seed", 1, 0, i64::MAX, "seed of the swarm");
const PENALTY: Key =
    num("penalty", "", 1e6, Accepted::Positive, "cost of a failed run (diverged, or beyond a command bound)");
const BOUND_V: Key = num(
    "command_bound_v",
    "m/s",
    100.0,
    Accepted::Magnitude,
    "during tuning, a run with |v_c| above this fails (unless [simulation] sets one)",
);
const BOUND_W: Key = num(
    "command_bound_w",
    "rad/s",
    1000.0,
    Accepted::Magnitude,
    "during tuning, a run with |w_c| above this fails",
);
const STARTS: Key = Key {
    name: "starts",
    ty: Ty::Points { len: 3, max: MAX_STARTS },
    default: Dv::Empty,
    unit: "m, m, rad",
    doc: crate::key::doc_of(
        "further initial poses [x, y, theta]: the cost combines the scenario's start and these",
    ),
};

/// The keys of `[tune]` (with its section `swarm`).
pub const TUNE_KEYS: &[Key] = &[
    PARAMS,
    COST,
    CONSTRAINT_WEIGHT,
    AGGREGATE,
    CVAR_FRACTION,
    SEED,
    PENALTY,
    BOUND_V,
    BOUND_W,
    STARTS,
    POLISH,
    POLISH_EVALUATIONS,
    super::optimizer::OPTIMIZER,
];

/// A metric's key in a weighted cost (`weight`) or in `[tune.constraints]` (`bound`).
fn metric_key(m: Metric, bound: bool) -> Key {
    let (a, doc) = if bound {
        (Accepted::Finite, "the largest value a run may reach; beyond, its cost grows by constraint_weight times the relative excess")
    } else {
        (Accepted::NonNegative, "its weight in the cost")
    };
    Key { name: m.name(), ty: Ty::Num(a), default: Dv::None, unit: "", doc: crate::key::doc_of(doc) }
}

/// The keys of `[tune.constraints]` (and of a weighted `cost`): one per metric.
pub fn metric_keys(bound: bool) -> Vec<Key> {
    Metric::ALL.iter().map(|m| metric_key(*m, bound)).collect()
}

const NAME: Key = Key {
    name: "name",
    ty: Ty::Text { max_len: 64 },
    default: Dv::None,
    unit: "",
    doc: crate::key::doc_of("a parameter of the controller"),
};
const MIN: Key = opt_num("min", "", Accepted::Finite, "lower bound");
const MAX: Key = opt_num("max", "", Accepted::Finite, "upper bound");
const PARAM_KEYS: &[Key] = &[NAME, MIN, MAX];

/// What `[tune]` says.
#[derive(Clone, Debug, PartialEq)]
pub struct TuneSettings {
    /// The tuned parameters as the file lists them (empty: the controller's defaults).
    pub params: Vec<TunedParam>,
    /// The cost: a metric, or a weighted sum of them, with the constraints.
    pub cost: Cost,
    /// How the starts' costs combine.
    pub aggregate: Aggregate,
    /// Seed of the swarm.
    pub seed: u64,
    /// Cost of a failed run.
    pub penalty: f64,
    /// The command bound during tuning.
    pub command_bound: CommandBound<f64>,
    /// Further starts.
    pub starts: Vec<Pose<f64>>,
    /// The optimizer's options (the particle swarm's or differential evolution's).
    pub swarm: SwarmOptions,
    /// The local polish after the swarm, if any.
    pub polish: Option<PolishOptions>,
    /// The worst fraction `aggregate = "cvar"` averages.
    pub cvar_fraction: f64,
    /// Robust tuning: perturbed copies of the scenario, drawn once, that every evaluation runs.
    pub robust: Option<SweepSpec>,
}

pub(crate) fn read(
    t: &Table<'_>,
    controller: &Controller<f64>,
    plant: PlantKind,
) -> Result<TuneSettings, InputError> {
    let mut params = Vec::new();
    for p in t.tables(&PARAMS)? {
        params.push(read_param(&p, controller, &params)?);
    }
    if params.is_empty() && t.has(PARAMS.name) {
        // An empty list would tune the controller's default parameters, which it does not name.
        return Err(t.fail(
            PARAMS.name,
            "[] is not accepted: expected at least one parameter to tune; leave tune.params out to tune the controller's default ones",
        ));
    }
    let settings = TuneSettings {
        params,
        cost: read_cost(t, plant)?,
        aggregate: Aggregate::from_name(t.choice(&AGGREGATE)?).unwrap_or_default(),
        seed: t.uint(&SEED)?,
        penalty: t.num(&PENALTY)?,
        command_bound: CommandBound { v: t.num(&BOUND_V)?, w: t.num(&BOUND_W)? },
        starts: t.points::<3>(&STARTS)?.into_iter().map(|[x, y, th]| Pose::new(x, y, th)).collect(),
        swarm: super::optimizer::read(t)?,
        polish: read_polish(t)?,
        cvar_fraction: 0.1,
        robust: if t.has("robust") { Some(read_robust(&t.section("robust")?)?) } else { None },
    };
    let mut settings = settings;
    if settings.aggregate == Aggregate::Cvar {
        settings.cvar_fraction = t.num(&CVAR_FRACTION)?;
    } else {
        t.forbid(&CVAR_FRACTION, "unless aggregate = \"cvar\"")?;
    }
    t.finish(TUNE_KEYS)?;
    Ok(settings)
}

fn read_robust(t: &Table<'_>) -> Result<SweepSpec, InputError> {
    use waylay_core::sweep::{Dimension, Range, SweepMode, DIMENSION_COUNT};
    let mut ranges = [None; DIMENSION_COUNT];
    for (slot, d) in ranges.iter_mut().zip(Dimension::ALL) {
        *slot = t.opt_interval(&super::sweep::dimension_key(d))?.map(|[lo, hi]| Range::new(lo, hi));
    }
    super::sweep::check_latency(t, &ranges)?;
    let spec = SweepSpec {
        mode: SweepMode::MonteCarlo,
        cases: t.size(&ROBUST_CASES)?,
        grid_points: 1,
        seed: t.uint(&ROBUST_SEED)?,
        ranges,
    };
    t.finish(&robust_keys())?;
    if spec.ranges.iter().all(Option::is_none) {
        return Err(t.fail_here(
            "varies nothing: expected at least one [min, max] of a sweep dimension (mass_scale = [0.8, 1.3], ...)",
        ));
    }
    Ok(spec)
}

fn read_polish(t: &Table<'_>) -> Result<Option<PolishOptions>, InputError> {
    if t.choice(&POLISH)? == "none" {
        t.forbid(&POLISH_EVALUATIONS, "with polish = \"none\"")?;
        return Ok(None);
    }
    Ok(Some(PolishOptions { max_evaluations: t.size(&POLISH_EVALUATIONS)?, ..PolishOptions::default() }))
}

/// Refuses a torque metric for a plant without torques, at the key that names it.
fn applies(table: &Table<'_>, key: &str, m: Metric, plant: PlantKind) -> Result<(), InputError> {
    if m.needs_torques() && !plant.has_torques() {
        let why = format!(
            "{} has no value with plant.model = \"{}\", which has no torques: expected a metric of the robot's motion",
            m.name(),
            plant.name()
        );
        return Err(table.fail(key, why));
    }
    Ok(())
}

fn read_cost(t: &Table<'_>, plant: PlantKind) -> Result<Cost, InputError> {
    let terms = if t.holds_table(COST.name) {
        let w = t.section("cost")?;
        let mut terms = Vec::new();
        for m in Metric::ALL {
            if let Some(v) = w.opt_num(&metric_key(m, false))? {
                applies(&w, m.name(), m, plant)?;
                terms.push((m, v));
            }
        }
        w.finish(&metric_keys(false))?;
        if terms.is_empty() {
            return Err(w.fail_here("{} is not accepted: expected at least one metric with its weight"));
        }
        terms
    } else {
        let m = Metric::from_name(t.choice(&COST)?).unwrap_or_default();
        applies(t, COST.name, m, plant)?;
        vec![(m, 1.0)]
    };
    let c = t.section("constraints")?;
    let mut constraints = Vec::new();
    for m in Metric::ALL {
        if let Some(max) = c.opt_num(&metric_key(m, true))? {
            applies(&c, m.name(), m, plant)?;
            constraints.push(Constraint { metric: m, max });
        }
    }
    c.finish(&metric_keys(true))?;
    Ok(Cost { terms, constraints, constraint_weight: t.num(&CONSTRAINT_WEIGHT)? })
}

fn read_param(
    p: &Table<'_>,
    controller: &Controller<f64>,
    before: &[TunedParam],
) -> Result<TunedParam, InputError> {
    let name = p.text(&NAME)?;
    if !p.has(NAME.name) {
        return Err(p.fail_here(format!("missing name: expected a parameter of {}", controller.name())));
    }
    if controller.param(&name).is_none() {
        // Only the parameters the controller has as configured (kappa only with
        // lambda2_mode = "state_dependent", lambda2 only without).
        let in_effect: Vec<&str> =
            controller.param_names().iter().copied().filter(|n| controller.param(n).is_some()).collect();
        return Err(p.fail(
            NAME.name,
            format!(
                "{} is not accepted: expected a parameter of {} as configured: {} (every command checks \
                 the whole file, [tune] included: after changing controller.kind, change tune.params too)",
                crate::error::quoted(&name),
                controller.name(),
                in_effect.join(", ")
            ),
        ));
    }
    if before.iter().any(|b| b.name == name || overlaps(&b.name, &name)) {
        return Err(p.fail(NAME.name, format!("{} is tuned twice", crate::error::quoted(&name))));
    }
    let [lo, hi] = waylay_core::paper::GAIN_BOUNDS;
    let (min, max) = (p.opt_num(&MIN)?.unwrap_or(lo), p.opt_num(&MAX)?.unwrap_or(hi));
    if min > max {
        return Err(
            p.fail(MAX.name, format!("{} is not accepted: expected max >= min ({})", Num(max), Num(min)))
        );
    }
    let spec = controller.specs().iter().find(|s| s.name == name || (name == "bd" && s.name == "b"));
    if let Some(s) = spec {
        for (key, v) in [(&MIN, min), (&MAX, max)] {
            if !s.accepted.contains(v) {
                return Err(
                    p.fail(key.name, format!("{} is not accepted: {name} must be {}", Num(v), s.accepted))
                );
            }
        }
    }
    p.finish(PARAM_KEYS)?;
    Ok(TunedParam { name, min, max })
}

/// Whether two of backstepping's names set the same value (`bd` is `b` and `d`).
fn overlaps(a: &str, b: &str) -> bool {
    matches!((a, b), ("bd", "b" | "d") | ("b" | "d", "bd"))
}
