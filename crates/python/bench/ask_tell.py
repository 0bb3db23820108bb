"""What ask/tell adds to a tune of 20 members: the tune through `Scenario.tune()` and through
an ask/tell loop in Python evaluating each generation with `Scenario.cost(xs,
below=opt.bounds())`, the same result; alternated, `REPEATS` times each, the best of each
compared. The paper's tune (121 generations of about 10 ms) by default, where a generation's
own cost is smallest; `turtlebot3-burger.toml` as the first argument for a robust one.

    target/python-venv/bin/python crates/python/bench/ask_tell.py [SCENARIO] [REPEATS]
"""

import pathlib
import sys
import time

import waylay

ROOT = pathlib.Path(__file__).resolve().parents[3]
s = waylay.load(ROOT / "scenarios" / (sys.argv[1] if len(sys.argv) > 1 else "paper-circle.toml"))
REPEATS = int(sys.argv[2]) if len(sys.argv) > 2 else 15


def ask_tell():
    opt = s.optimizer()
    while not opt.done:
        xs = opt.ask()
        opt.tell(s.cost(xs, below=opt.bounds()))
    return opt.result()


timed = {"tune()": [], "ask/tell": []}
for _ in range(REPEATS):
    for name, f in (("tune()", s.tune), ("ask/tell", ask_tell)):
        t = time.perf_counter()
        r = f()
        timed[name].append(time.perf_counter() - t)
        timed.setdefault(name + " result", r.best_cost)
assert timed["tune() result"] == timed["ask/tell result"]
for name in ("tune()", "ask/tell"):
    print(f"{name}: best {min(timed[name]):.3f} s of {', '.join(f'{t:.3f}' for t in timed[name])}")
print(f"ask/tell adds {100 * (min(timed['ask/tell']) / min(timed['tune()']) - 1):+.2f} % (best of {REPEATS})")
