"""Times `Scenario.simulate()` on the paper's 10 s run (1,001 samples kept, the summary), the
Python side of `cargo bench -p waylay-core --bench simulate -- traced_with_summary`.

    target/python-venv/bin/python crates/python/bench/simulate.py
"""

import pathlib
import statistics
import time

import waylay

ROOT = pathlib.Path(__file__).resolve().parents[3]
paper = waylay.load(ROOT / "scenarios" / "paper-circle.toml")
for _ in range(20):
    paper.simulate()
times = []
for _ in range(200):
    t = time.perf_counter()
    paper.simulate()
    times.append(time.perf_counter() - t)
print(f"simulate(): median {statistics.median(times) * 1e3:.3f} ms, min {min(times) * 1e3:.3f} ms over {len(times)} runs")
