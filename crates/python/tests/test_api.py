"""waylay in Python against the command line: the same validation, run, tune and campaign."""

import json
import math
import pickle
import subprocess

import numpy as np
import pytest

import waylay


def test_a_run_is_numpy_columns_and_the_clis_summary(paper, cli, root):
    run = paper.simulate()
    assert run.columns[:3] == ["t", "x", "y"]
    x = run["x"]
    assert isinstance(x, np.ndarray) and x.dtype == np.float64 and len(x) == len(run) == 1001
    assert run["t"][-1] == pytest.approx(10.0)
    assert not x.flags.writeable, "the trace is read-only: a run is what it was"
    out = subprocess.run([cli, "simulate", "scenarios/paper-circle.toml", "--json"], cwd=root, check=True, capture_output=True, text=True)
    assert run.summary == json.loads(out.stdout)
    with pytest.raises(KeyError, match="not a trace column"):
        run["nope"]


def test_the_trace_is_the_clis_trace_csv(paper, cli, root, tmp_path):
    subprocess.run([cli, "simulate", "scenarios/paper-circle.toml", "--out", tmp_path / "r"], cwd=root, check=True, capture_output=True)
    text = (tmp_path / "r" / "trace.csv").read_text().splitlines()
    header = text[0].split(",")
    run = paper.simulate()
    assert header == run.columns
    for line in (text[1], text[500], text[-1]):
        cells = line.split(",")
        i = int(round(float(cells[0]) / 0.01))
        for name, cell in zip(header, cells):
            v = run[name][i]
            assert (cell == "" and math.isnan(v)) or float(cell) == v, name


def test_bad_scenarios_raise_scenario_error_with_the_clis_message(tmp_path, cli):
    with pytest.raises(waylay.ScenarioError) as e:
        waylay.loads("[robot]\nmass = -4.5\n", name="my.toml")
    assert (e.value.file, e.value.line, e.value.column, e.value.key) == ("my.toml", 2, 8, "robot.mass")
    assert str(e.value) == "my.toml:2:8: robot.mass: -4.5 is not accepted: expected a number in [1e-6, 1e6] (kg)"
    bad = tmp_path / "bad.toml"
    bad.write_text("[robot]\nmass = -4.5\n")
    out = subprocess.run([cli, "validate", bad], capture_output=True, text=True)
    with pytest.raises(waylay.ScenarioError) as e:
        waylay.load(bad)
    assert str(e.value) in out.stderr
    with pytest.raises(waylay.ScenarioError, match="unknown key|not a key|is not accepted"):
        waylay.loads("[robot]\nmasss = 4.5\n")
    with pytest.raises(FileNotFoundError):
        waylay.load(tmp_path / "missing.toml")
    with pytest.raises(waylay.ScenarioError, match="not a regular file"):
        waylay.load(tmp_path)
    with pytest.raises(TypeError):
        waylay.load(42)
    with pytest.raises(TypeError):
        waylay.loads(b"[robot]")


def test_edits_keep_comments_and_are_validated(paper):
    s = paper.with_values({"controller.g1": 20.0, "simulation.horizon": 2})
    assert "controller" in s.to_toml() and "# The paper's scenario" in s.to_toml()
    assert s.horizon == 2.0 and paper.horizon == 10.0
    assert len(s.simulate()) == 201
    with pytest.raises(waylay.ScenarioError, match="robot.massive"):
        paper.with_values({"robot.massive": 3.0})
    with pytest.raises(ValueError, match="finite"):
        paper.with_values({"controller.g1": float("nan")})
    with pytest.raises(waylay.ScenarioError, match="controller.g1"):
        paper.with_values({"controller.g1": -1.0})
    # An int beyond TOML's is the number it stands for, refused by the key's own range.
    with pytest.raises(waylay.ScenarioError, match=r"robot.mass: 1e30 is not accepted: expected a number in \[1e-6, 1e6\]"):
        paper.with_values({"robot.mass": 10**30})
    with pytest.raises(TypeError, match="not a scenario value"):
        paper.with_values({"controller.g1": object()})
    with pytest.raises(TypeError):
        paper.with_values(["controller.g1"])


def test_a_tune_is_the_clis_bit_for_bit(paper, cli, root):
    seen = []
    result = paper.tune(seed=3, threads=1, progress=seen.append)
    out = subprocess.run([cli, "tune", "scenarios/paper-circle.toml", "--seed", "3", "--json"], cwd=root, check=True, capture_output=True, text=True)
    report = json.loads(out.stdout)
    assert result.best_cost == report["best_cost"]
    assert result.gains == {p["name"]: p["value"] for p in report["params"]}
    assert list(result.history) == report["best_history"]
    assert result.report["best_history"] == report["best_history"]
    assert [s["iteration"] for s in seen] == list(range(1, report["iterations"] + 1))
    tuned = result.scenario.simulate().summary
    assert tuned["itse_control"] == pytest.approx(result.best_cost, rel=1e-12)
    with pytest.raises(ValueError, match="threads"):
        paper.tune(threads=0)
    with pytest.raises(TypeError):
        paper.tune(seed="one")


@pytest.mark.parametrize(
    "call, error, message",
    [
        (lambda s: s.tune(seed=-1), ValueError, "seed: -1 is not accepted: expected a whole number from 0 to 18446744073709551615"),
        (lambda s: s.tune(seed=2**70), ValueError, "seed: 1180591620717411303424 is not accepted"),
        (lambda s: s.tune(seed=1.5), TypeError, "seed: 1.5 is not accepted"),
        (lambda s: s.optimizer(seed=-5), ValueError, "seed: -5 is not accepted"),
        (lambda s: s.tune(threads=10**9), ValueError, "threads: 1000000000 is not accepted: expected a whole number from 1 to 256"),
        (lambda s: s.sweep_part(-1, 2), ValueError, "index: -1 is not accepted"),
        (lambda s: s.sweep_part(0, 0), ValueError, "count: 0 is not accepted"),
        (lambda s: s.sweep(parts=-1), ValueError, "parts: -1 is not accepted"),
    ],
)
def test_a_whole_number_argument_out_of_range_is_named_with_what_is_accepted(paper, call, error, message):
    # Python's own conversion says "can't convert negative int to unsigned" and names nothing; a
    # billion threads would start a billion threads.
    with pytest.raises(error) as raised:
        call(paper)
    assert message in str(raised.value)


def test_a_progress_callback_that_raises_stops_the_tune(paper):
    def stop(_):
        raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        paper.tune(seed=1, progress=stop)


def test_ask_and_tell_driven_to_the_end_equal_tune(paper):
    opt = paper.optimizer(seed=5)
    assert opt.parameters == ["g1", "g2"]
    asked = 0
    while not opt.done:
        xs = opt.ask()
        assert xs.shape == (20, 2)
        assert np.array_equal(opt.ask(), xs), "asking twice moves the swarm once"
        opt.tell(paper.cost(xs))
        asked += 1
    assert opt.ask().shape == (0, 2)
    got = opt.result()
    want = paper.tune(seed=5)
    assert (got.best_cost, got.gains, list(got.history)) == (want.best_cost, want.gains, list(want.history))
    assert asked == want.report["iterations"] + 1


def test_tell_refuses_what_is_not_a_generations_costs(paper):
    opt = paper.optimizer(seed=1)
    n = len(opt.ask())
    with pytest.raises(ValueError, match="3 told for the 20"):
        opt.tell([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"costs\[2\] is NaN"):
        opt.tell([1.0, 1.0, float("nan")] + [1.0] * (n - 3))
    with pytest.raises(ValueError, match="initial swarm has no bound"):
        opt.tell([None] * n)
    with pytest.raises(TypeError):
        opt.tell("costs")
    with pytest.raises(TypeError):
        opt.tell([[1.0]] * n)
    opt.tell([math.inf] * n)
    assert opt.iteration == 0 and not opt.done
    with pytest.raises(ValueError, match="has not stopped"):
        opt.result()


def test_a_cost_is_checked_and_can_stop_at_a_bound(paper):
    c = paper.cost([13.1741, 32.7398])
    assert c == pytest.approx(0.0517722956, rel=1e-8)
    assert paper.cost([13.1741, 32.7398], below=c / 2) is None
    assert paper.cost([13.1741, 32.7398], below=c * 2) == c
    assert paper.cost(np.array([[13.1741, 32.7398], [20.0, 60.0]]))[0] == c
    with pytest.raises(ValueError, match="g2: 500"):
        paper.cost([13.0, 500.0])
    with pytest.raises(ValueError, match=r"g1: 1e308 is not accepted: expected a finite number in \[0.1, 100\]"):
        paper.cost([1e308, 3.0])
    with pytest.raises(ValueError, match="1 values, expected 2"):
        paper.cost([13.0])
    with pytest.raises(ValueError, match="finite"):
        paper.cost([float("nan"), 3.0])
    with pytest.raises(ValueError, match="below"):
        paper.cost([13.0, 30.0], below=float("nan"))
    with pytest.raises(TypeError):
        paper.cost("13, 30")


def test_a_campaign_is_the_clis_runs_csv_byte_for_byte(small_sweep, cli, root, tmp_path):
    (tmp_path / "s.toml").write_text(small_sweep.to_toml())
    subprocess.run([cli, "sweep", tmp_path / "s.toml", "--out", tmp_path / "out", "--quiet"], check=True, capture_output=True)
    campaign = small_sweep.sweep()
    assert campaign.to_csv() == (tmp_path / "out" / "runs.csv").read_text()
    assert campaign.summary["groups"] == json.loads((tmp_path / "out" / "summary.json").read_text())["groups"]
    rows = campaign.rows
    assert len(rows["case"]) == len(campaign) == 24 * 6 and rows["case"].dtype == np.int64
    assert rows["itse_tracking"].dtype == np.float64 and set(rows["strategy"]) >= {"intercept"}
    parts = [small_sweep.sweep_part(k, 5) for k in range(5)]
    assert waylay.merge(small_sweep, parts).to_csv() == campaign.to_csv()
    with pytest.raises(waylay.ScenarioError, match="not the runs of part 1/5"):
        waylay.merge(small_sweep, [parts[0], parts[0], *parts[2:]])
    with pytest.raises(ValueError, match="empty"):
        waylay.merge(small_sweep, [])
    with pytest.raises(ValueError, match="0 <= index < count"):
        small_sweep.sweep_part(5, 5)
    with pytest.raises(waylay.ScenarioError, match=r"no \[sweep\] section"):
        waylay.load(root / "scenarios" / "paper-circle.toml").sweep()


def test_a_scenario_pickles_as_its_text(paper):
    back = pickle.loads(pickle.dumps(paper))
    assert back.to_toml() == paper.to_toml() and back.file == paper.file


@pytest.mark.parametrize(
    "call",
    [
        "tune()",
        "with_values({'simulation.horizon': 100000.0, 'simulation.trace_decimation': 1000}).simulate()",
        # A generation too big to run on the caller's thread (the initial swarm, no bounds).
        "cost(s.optimizer().ask())",
    ],
)
def test_ctrl_c_raises_keyboard_interrupt_within_a_fraction_of_a_second(root, call):
    import signal
    import sys
    import time

    # The child handles Ctrl-C as an interactive Python does, even where this test was started
    # with SIGINT ignored (a job in the background of a shell without job control).
    code = (
        "import signal, sys, time, waylay\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        f"s = waylay.load({str(root / 'scenarios' / 'real-robot.toml')!r})\n"
        "print('started', flush=True)\n"
        "try:\n"
        f"    s.{call}\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', time.monotonic(), flush=True)\n"
        "    sys.exit(3)\n"
    )
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "started"
    time.sleep(1.0)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=30)
    assert p.returncode == 3, out
    took = float(out.split()[1]) - sent
    assert took < 0.5, f"KeyboardInterrupt {took:.3f} s after the signal"
