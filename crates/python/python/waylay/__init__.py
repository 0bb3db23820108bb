"""waylay: interception and trajectory tracking of differential-drive robots.

Scenarios are the command line's TOML files, read and validated by the same code::

    import waylay
    s = waylay.load("scenarios/paper-circle.toml")
    run = s.simulate()                  # run["x"], run["y"]: numpy arrays; run.summary: a dict
    tuned = s.tune(seed=1)              # as `waylay tune`, bit for bit
    campaign = s.with_values({"sweep.cases": 40}).sweep()   # needs a [sweep] section

A campaign or a tune runs on any executor with ``submit`` (``concurrent.futures``, a Dask
``distributed.Client``) or ``apply_async`` (``ray.util.multiprocessing.Pool``)::

    with concurrent.futures.ProcessPoolExecutor() as ex:
        campaign = s.sweep(executor=ex)          # the same runs.csv as `waylay sweep`
        tuned = s.tune(executor=ex)              # the same gains as `waylay tune`
"""

from ._waylay import (  # noqa: F401  (the public names)
    Campaign,
    Optimizer,
    Run,
    RunError,
    Scenario,
    ScenarioError,
    WaylayError,
    __version__,
    load,
    loads,
    merge,
)

# A forked child has none of its parent's threads: waylay then runs on a pool of its own there
# (a process pool's fork start method, as Linux's multiprocessing uses before Python 3.14).
import os as _os

from ._waylay import _after_fork_in_child

if hasattr(_os, "register_at_fork"):
    _os.register_at_fork(after_in_child=_after_fork_in_child)

__all__ = [
    "Campaign",
    "Optimizer",
    "Run",
    "RunError",
    "Scenario",
    "ScenarioError",
    "WaylayError",
    "load",
    "loads",
    "merge",
]


def _from_text(text, name):
    """A pickled Scenario back: its text, validated again (what a worker receives)."""
    return loads(text, name)


def _part(scenario, index, count):
    """Part ``index`` of ``count`` of ``scenario``'s campaign, as runs.csv text (on a worker)."""
    return scenario.sweep_part(index, count)


def _cost(scenario, x, below):
    """The cost of one candidate under ``below`` (on a worker)."""
    return scenario.cost(x, below=below)


def _workers(executor):
    """How many workers an executor reports, if it says."""
    for probe in (
        lambda: executor._max_workers,  # concurrent.futures
        lambda: len(executor.scheduler_info()["workers"]),  # dask.distributed.Client
        lambda: executor._processes,  # ray.util.multiprocessing.Pool
    ):
        try:
            n = int(probe())
            if n > 0:
                return n
        except Exception:  # noqa: BLE001 (each executor has its own way to say)
            continue
    return None


def _map(executor, fn, args):
    """``fn(*a)`` for each ``a`` of ``args`` on ``executor``, the results in order."""
    if hasattr(executor, "submit"):
        futures = [executor.submit(fn, *a) for a in args]
        return [f.result() for f in futures]
    if hasattr(executor, "apply_async"):
        pending = [executor.apply_async(fn, a) for a in args]
        return [p.get() for p in pending]
    raise TypeError(
        f"executor: a {type(executor).__name__} has neither submit (concurrent.futures, "
        "dask.distributed.Client) nor apply_async (ray.util.multiprocessing.Pool)"
    )


def _sweep_on(scenario, executor, parts):
    """``Scenario.sweep(executor=...)``: the campaign in parts on the executor, merged."""
    if parts is None:
        workers = _workers(executor)
        parts = 4 * workers if workers else 8
    if not isinstance(parts, int) or isinstance(parts, bool) or parts < 1:
        raise ValueError(f"parts: {parts!r} is not accepted: expected an int >= 1")
    parts = min(parts, max(scenario.cases, 1))
    texts = _map(executor, _part, [(scenario, k, parts) for k in range(parts)])
    return merge(scenario, texts)


def _tune_on(scenario, executor, seed, progress):
    """``Scenario.tune(executor=...)``: each generation's members evaluated on the executor
    under their bounds (ask/tell), the polish here; the result is ``tune``'s."""
    opt = scenario.optimizer(seed=seed)
    while not opt.done:
        xs = opt.ask()
        bounds = opt.bounds()
        below = [None if b == float("inf") else float(b) for b in bounds]
        opt.tell(_map(executor, _cost, [(scenario, x.tolist(), b) for x, b in zip(xs, below)]))
        if progress is not None:
            progress({"iteration": opt.iteration, "best_cost": opt.best_cost, "evaluations": (opt.iteration + 1) * len(xs)})
    return opt.result()
