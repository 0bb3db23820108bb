"""Where ask/tell's extra time goes: the median wall time of one generation's evaluation inside
`Scenario.tune()` (between its progress callbacks) against one `Scenario.cost(xs,
below=opt.bounds())` call of an ask/tell loop, and the Python side of the loop (`ask`,
`bounds`, `tell`). Two rounds; the paper's tune by default, `turtlebot3-burger.toml` as the
first argument for a robust one.

    target/python-venv/bin/python crates/python/bench/per_generation.py [SCENARIO]
"""

import pathlib
import statistics
import sys
import time

import waylay

ROOT = pathlib.Path(__file__).resolve().parents[3]
s = waylay.load(ROOT / "scenarios" / (sys.argv[1] if len(sys.argv) > 1 else "paper-circle.toml"))

for _ in range(2):
    marks = []
    s.tune(progress=lambda _: marks.append(time.perf_counter()))
    generations = [b - a for a, b in zip(marks, marks[1:])]
    opt = s.optimizer()
    calls, python_side = [], 0.0
    while not opt.done:
        a = time.perf_counter()
        xs, bounds = opt.ask(), opt.bounds()
        b = time.perf_counter()
        costs = s.cost(xs, below=bounds)
        c = time.perf_counter()
        opt.tell(costs)
        python_side += (b - a) + (time.perf_counter() - c)
        calls.append(c - b)
    tune_ms, cost_ms = statistics.median(generations) * 1e3, statistics.median(calls) * 1e3
    print(
        f"a generation: {tune_ms:.2f} ms in tune(), {cost_ms:.2f} ms by cost() "
        f"({cost_ms - tune_ms:+.2f} ms); the loop's Python side {python_side * 1e3:.1f} ms in all"
    )
