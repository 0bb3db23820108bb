//! The optimizer of `[tune]`: `optimizer = "particleswarm"` with `[tune.swarm]` (MATLAB's
//! `particleswarm` options; docs/CONVENTIONS.md, convention 8), or `"differential_evolution"`
//! with `[tune.evolution]` (SciPy's defaults). The stops are the same keys in both sections.

use crate::key::{choice, int, num, opt_int, opt_num, Dv, Key, Ty};
use crate::reader::Table;
use crate::InputError;
use waylay_core::tune::{Evolution, InertiaRule, InitialDesign, Mutation, Optimizer, SwarmOptions};
use waylay_core::Accepted;

/// Most particles a swarm (or members a population) may have.
pub const MAX_SWARM: i64 = 10_000;
/// Most iterations a swarm may run.
pub const MAX_ITERATIONS: i64 = 1_000_000;

const M: SwarmOptions = SwarmOptions::MATLAB;

/// `[tune] optimizer`.
pub const OPTIMIZER: Key = choice(
    "optimizer",
    &["particleswarm", "differential_evolution"],
    "particleswarm",
    "MATLAB's particle swarm ([tune.swarm], the paper's), or differential evolution ([tune.evolution])",
);

const SWARM_SIZE: Key = opt_int("swarm_size", 2, MAX_SWARM, "particles; default: min(100, 10 nvars)");
const INERTIA_RANGE: Key = Key {
    name: "inertia_range",
    ty: Ty::Interval(Accepted::NonNegative),
    default: Dv::Nums(&[M.inertia_range.0, M.inertia_range.1]),
    unit: "",
    doc: crate::key::doc_of("range of the adaptive inertia W"),
};
const SELF_WEIGHT: Key =
    num("self_weight", "", M.self_weight, Accepted::NonNegative, "self adjustment weight y_1 of eq. 25");
const SOCIAL_WEIGHT: Key = num(
    "social_weight",
    "",
    M.social_weight,
    Accepted::NonNegative,
    "social adjustment weight y_2 of eq. 25",
);
const MIN_NEIGHBORS: Key = num(
    "min_neighbors_fraction",
    "",
    M.min_neighbors_fraction,
    Accepted::Between(0.0, 1.0),
    "smallest neighbourhood, as a fraction of the swarm",
);
const STALL: Key =
    int("max_stall_iterations", M.max_stall_iterations as i64, 1, 100_000, "iterations of the stall window");
const TOLERANCE: Key = num(
    "function_tolerance",
    "",
    M.function_tolerance,
    Accepted::NonNegative,
    "relative change over the stall window that counts as a stall",
);
const ITERATIONS: Key = opt_int("max_iterations", 1, MAX_ITERATIONS, "most iterations; default: 200 nvars");
const OBJECTIVE_LIMIT: Key =
    opt_num("objective_limit", "", Accepted::Finite, "stop once the best cost is at most this");
const MAX_TIME: Key =
    opt_num("max_time", "s", Accepted::Positive, "stop after this much wall-clock time (breaks determinism)");
const INERTIA_RULE: Key = choice(
    "inertia_rule",
    &["every_iteration", "on_improvement"],
    "every_iteration",
    "when the adaptive inertia rule applies (README, \"Conventions worth knowing\")",
);

/// The keys of `[tune.swarm]`.
pub const SWARM_KEYS: &[Key] = &[
    SWARM_SIZE,
    INERTIA_RANGE,
    SELF_WEIGHT,
    SOCIAL_WEIGHT,
    MIN_NEIGHBORS,
    STALL,
    TOLERANCE,
    ITERATIONS,
    OBJECTIVE_LIMIT,
    MAX_TIME,
    INERTIA_RULE,
];

const POPULATION: Key = opt_int("population", 4, MAX_SWARM, "members; default: 15 nvars (SciPy)");
const MUTATION: Key = choice(
    "mutation",
    &["best1bin", "rand1bin"],
    "best1bin",
    "the mutant's base: the best member (SciPy's default) or a random one (slower, less greedy)",
);
const DIFFERENTIAL_WEIGHT: Key = Key {
    name: "differential_weight",
    ty: Ty::Interval(Accepted::Between(0.0, 2.0)),
    default: Dv::Nums(&[0.5, 1.0]),
    unit: "",
    doc: crate::key::doc_of(
        "range of the weight F of p_r1 - p_r2, drawn anew each generation (SciPy's dither)",
    ),
};
const INITIAL: Key = choice(
    "initial",
    &["latin_hypercube", "uniform"],
    "latin_hypercube",
    "how the initial population is drawn: a Latin hypercube (SciPy's default: each range cut into one stratum per member) or uniform draws",
);
const CROSSOVER: Key = num(
    "crossover",
    "",
    0.7,
    Accepted::Between(0.0, 1.0),
    "probability CR that a component comes from the mutant",
);

/// The keys of `[tune.evolution]`.
pub const EVOLUTION_KEYS: &[Key] = &[
    POPULATION,
    MUTATION,
    DIFFERENTIAL_WEIGHT,
    CROSSOVER,
    INITIAL,
    STALL,
    TOLERANCE,
    ITERATIONS,
    OBJECTIVE_LIMIT,
    MAX_TIME,
];

/// Reads `optimizer` and its section from `[tune]`, refusing the other optimizer's section.
pub(crate) fn read(t: &Table<'_>) -> Result<SwarmOptions, InputError> {
    let de = t.choice(&OPTIMIZER)? == "differential_evolution";
    let (used, unused, why) = if de {
        (
            "evolution",
            "swarm",
            "with optimizer = \"differential_evolution\" (its options are [tune.evolution])",
        )
    } else {
        (
            "swarm",
            "evolution",
            "with optimizer = \"particleswarm\" (set optimizer = \"differential_evolution\")",
        )
    };
    if t.has(unused) {
        return Err(t.fail(unused, format!("[tune.{unused}] has no effect {why}; remove it")));
    }
    let section = t.section(used)?;
    let o = if de { read_evolution(&section)? } else { read_swarm(&section)? };
    o.check().map_err(|e| section.fail_here(e.to_string()))?;
    Ok(o)
}

fn to_usize(v: Option<i64>) -> Option<usize> {
    v.and_then(|v| usize::try_from(v).ok())
}

/// The stops both optimizers share, with the rest MATLAB's defaults.
fn stops(t: &Table<'_>) -> Result<SwarmOptions, InputError> {
    Ok(SwarmOptions {
        max_stall_iterations: t.size(&STALL)?,
        function_tolerance: t.num(&TOLERANCE)?,
        max_iterations: to_usize(t.opt_int(&ITERATIONS)?),
        objective_limit: t.opt_num(&OBJECTIVE_LIMIT)?,
        max_time: t.opt_num(&MAX_TIME)?,
        ..M
    })
}

fn read_evolution(t: &Table<'_>) -> Result<SwarmOptions, InputError> {
    let [lo, hi] = t.opt_interval(&DIFFERENTIAL_WEIGHT)?.unwrap_or([0.5, 1.0]);
    let mutation = if t.choice(&MUTATION)? == "rand1bin" { Mutation::Rand1Bin } else { Mutation::Best1Bin };
    let initial = match t.choice(&INITIAL)? {
        "uniform" => InitialDesign::Uniform,
        _ => InitialDesign::LatinHypercube,
    };
    let e = Evolution { mutation, differential_weight: (lo, hi), crossover: t.num(&CROSSOVER)?, initial };
    let o = SwarmOptions {
        swarm_size: to_usize(t.opt_int(&POPULATION)?),
        optimizer: Optimizer::DifferentialEvolution(e),
        ..stops(t)?
    };
    t.finish(EVOLUTION_KEYS)?;
    Ok(o)
}

fn read_swarm(t: &Table<'_>) -> Result<SwarmOptions, InputError> {
    let [lo, hi] = t.opt_interval(&INERTIA_RANGE)?.unwrap_or([M.inertia_range.0, M.inertia_range.1]);
    let o = SwarmOptions {
        swarm_size: to_usize(t.opt_int(&SWARM_SIZE)?),
        inertia_range: (lo, hi),
        self_weight: t.num(&SELF_WEIGHT)?,
        social_weight: t.num(&SOCIAL_WEIGHT)?,
        min_neighbors_fraction: t.num(&MIN_NEIGHBORS)?,
        inertia_rule: match t.choice(&INERTIA_RULE)? {
            "on_improvement" => InertiaRule::OnImprovement,
            _ => InertiaRule::EveryIteration,
        },
        ..stops(t)?
    };
    t.finish(SWARM_KEYS)?;
    Ok(o)
}
