"""waylay's tuners against their peers at equal budget, on the paper's problem: FOSMC's g1, g2 in
[0.1, 100] on `scenarios/paper-circle.toml` (cost: the control error's ITSE). Every evaluation
of every optimizer is counted, through the same `Scenario.cost`, and an optimizer is stopped at
the budget; its result is the best cost it evaluated, relative to the dense search's best
(`cargo run --release -p waylay-core --example dense_search`: 0.0381078). Seeds 1-5; the table
gives each optimizer's median and worst over them. A benchmark, not a test (minutes, not seconds):

    target/python-venv/bin/pip install scipy pyswarms cma optuna
    target/python-venv/bin/python crates/python/bench/peers.py [BUDGET ...]

BUDGET defaults to 2000; `2000 10000` runs both. SEEDS=10 in the environment runs seeds 1-10;
ONLY=TEXT only the optimizers whose name contains TEXT.
"""

import math
import pathlib
import sys
import warnings

import numpy as np
import waylay

ROOT = pathlib.Path(__file__).resolve().parents[3]
PAPER = waylay.load(ROOT / "scenarios" / "paper-circle.toml")
DENSE = 0.0381078
SEEDS = range(1, 1 + int(__import__("os").environ.get("SEEDS", "5")))
BOUNDS = [(lo, hi) for _, lo, hi in PAPER.parameters]


class Spent(Exception):
    """The budget is used up."""


class Counted:
    """The objective with a budget: every call counted, the best cost kept."""

    def __init__(self, budget):
        self.budget, self.used, self.best = budget, 0, math.inf

    def many(self, xs):
        xs = np.atleast_2d(np.asarray(xs, dtype=float))
        allowed = xs[: self.budget - self.used]
        costs = [math.inf if c is None else c for c in PAPER.cost(allowed)] if len(allowed) else []
        self.used += len(costs)
        self.best = min([self.best, *costs])
        if len(allowed) < len(xs):
            raise Spent
        return costs

    def one(self, x):
        return self.many([x])[0]


def section_of(values):
    """The `[tune]` subsection of the optimizer that `values` choose."""
    return "evolution" if values.get("tune.optimizer") == "differential_evolution" else "swarm"


def waylay_tuner(values):
    """A waylay optimizer by ask/tell, on the scenario with `values`, until the budget; the
    stall stop is lifted (SciPy's `tol = 0`), and a swarm that ends early is restarted with the
    next seed, so that every optimizer spends the whole budget."""

    def run(f, seed):
        section = section_of(values)
        s = PAPER.with_values({f"tune.{section}.max_stall_iterations": 100000, **values})
        restart = 0
        while True:
            opt = s.optimizer(seed=seed + 1000 * restart)
            while not opt.done:
                opt.tell(f.many(opt.ask()))
            restart += 1

    return run


def waylay_polished(values, polish, size):
    """waylay's whole tune: the optimizer (`size` members) by ask/tell for as many generations
    as leave at least `polish` evaluations, then `result()`'s Nelder-Mead polish (`[tune]
    polish`) with the rest, counted from its report."""

    def run(f, seed):
        section = section_of(values)
        generations = (f.budget - polish - size) // size
        s = PAPER.with_values(
            {
                f"tune.{section}.max_stall_iterations": 100000,
                f"tune.{section}.max_iterations": generations,
                "tune.polish": "nelder_mead",
                "tune.polish_evaluations": f.budget - size * (1 + generations),
                **values,
            }
        )
        opt = s.optimizer(seed=seed)
        while not opt.done:
            opt.tell(f.many(opt.ask()))
        result = opt.result()
        f.used += result.report["polish"]["evaluations"]
        f.best = min(f.best, result.best_cost)
        raise Spent

    return run


def scipy_de(f, seed):
    from scipy.optimize import differential_evolution

    differential_evolution(f.one, BOUNDS, seed=seed, polish=False, tol=0, maxiter=10**9)


def scipy_de_polished(f, seed):
    """SciPy's evolution as above for as many generations as leave 200 evaluations, then its own
    polish (`polish=True`: L-BFGS-B from the best member) until the budget."""
    from scipy.optimize import differential_evolution

    generations = (f.budget - 200 - 30) // 30
    differential_evolution(f.one, BOUNDS, seed=seed, polish=True, tol=0, maxiter=generations)
    raise Spent


def dual_annealing(f, seed):
    from scipy.optimize import dual_annealing as da

    while True:
        da(f.one, BOUNDS, seed=seed, maxfun=f.budget)
        seed += 1000


def pyswarms_pso(f, seed):
    import contextlib
    import tempfile

    np.random.seed(seed)
    lo, hi = np.array(BOUNDS).T
    options = {"c1": 0.5, "c2": 0.3, "w": 0.9}
    # pyswarms writes report.log into the working folder when imported and when it runs: a
    # folder of its own, not the user's.
    with tempfile.TemporaryDirectory() as scratch, contextlib.chdir(scratch):
        import pyswarms

        optimizer = pyswarms.single.GlobalBestPSO(20, 2, options=options, bounds=(lo, hi))
        optimizer.optimize(lambda xs: np.array(f.many(xs)), iters=10**9, verbose=False)


def cma_ipop(f, seed):
    import cma

    lo, hi = np.array(BOUNDS).T
    x0 = list(lo + (hi - lo) * np.random.default_rng(seed).random(2))
    options = {"bounds": [list(lo), list(hi)], "seed": seed, "verbose": -9, "maxfevals": 10**9}
    cma.fmin(f.one, x0, 0.3 * (hi - lo).max(), options, restarts=9, incpopsize=2)
    raise Spent


def optuna_tpe(f, seed):
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(sampler=optuna.samplers.TPESampler(seed=seed))
    names = [n for n, _, _ in PAPER.parameters]

    def objective(trial):
        return f.one([trial.suggest_float(n, lo, hi) for n, (lo, hi) in zip(names, BOUNDS)])

    study.optimize(objective, n_trials=f.budget, catch=())
    raise Spent


def random_search(f, seed):
    lo, hi = np.array(BOUNDS).T
    rng = np.random.default_rng(seed)
    while True:
        f.many(lo + (hi - lo) * rng.random((100, 2)))


DE = {"tune.optimizer": "differential_evolution"}
PEERS = [
    ("waylay swarm (MATLAB's defaults: 20 particles)", waylay_tuner({})),
    (
        "waylay DE (SciPy's defaults: best1bin, 30 members, F in [0.5, 1], CR = 0.7, Latin-hypercube start; deferred updating)",
        waylay_tuner(DE),
    ),
    ("waylay DE, uniform start", waylay_tuner({**DE, "tune.evolution.initial": "uniform"})),
    (
        "waylay's tune: that DE for all but 200 evaluations, then its Nelder-Mead polish (polish = nelder_mead)",
        waylay_polished(DE, 200, 30),
    ),
    ("waylay's tune: the swarm, then its Nelder-Mead polish", waylay_polished({}, 200, 20)),
    ("SciPy differential_evolution (defaults, Latin hypercube, immediate updating; no polish, tol = 0)", scipy_de),
    ("SciPy differential_evolution, then its L-BFGS-B polish (polish=True) in the last 200", scipy_de_polished),
    ("SciPy dual_annealing (defaults)", dual_annealing),
    ("pyswarms GlobalBestPSO (20 particles, c1 = 0.5, c2 = 0.3, w = 0.9)", pyswarms_pso),
    ("CMA-ES, IPOP (cma: sigma0 = 0.3 of the range, 9 restarts, population x2)", cma_ipop),
    ("Optuna TPE (defaults)", optuna_tpe),
    ("random search", random_search),
]


def relative(cost):
    return 100.0 * (cost / DENSE - 1.0)


def main():
    budgets = [int(a) for a in sys.argv[1:]] or [2000]
    warnings.filterwarnings("ignore")
    print("| optimizer | " + " | ".join(f"{b:,} evaluations: median (worst)" for b in budgets) + " |")
    print("| --- |" + " --- |" * len(budgets))
    only = __import__("os").environ.get("ONLY")
    for name, run in PEERS:
        if only and only not in name:
            continue
        cells = []
        for budget in budgets:
            results = []
            for seed in SEEDS:
                f = Counted(budget)
                try:
                    run(f, seed)
                except Spent:
                    pass
                except Exception as e:  # noqa: BLE001 - a peer's own stop, as CMA-ES's
                    if f.used < budget:
                        print(f"  {name}, seed {seed}: stopped at {f.used} evaluations ({e})", file=sys.stderr)
                results.append(relative(f.best))
            cells.append(f"{np.median(results):+.2f} % ({max(results):+.2f} %)")
        print(f"| {name} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
