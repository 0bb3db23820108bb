"""A campaign split by case and a robust tune's generations, on a local process pool, a local
Dask cluster and a local Ray, each with two workers: the same runs.csv as `waylay sweep`, byte
for byte, and the same result as `tune`.

Dask and Ray bind the host's address: these tests run inside a network namespace holding only
the loopback interface (crates/ros/tests/netns.sh, as .ci/run does), and refuse to run outside
one when WAYLAY_REQUIRE_NETNS is set."""

import concurrent.futures
import os
import pathlib
import subprocess

import pytest

import waylay

ROOT = pathlib.Path(__file__).resolve().parents[3]


def only_loopback():
    """Whether this network namespace holds only `lo` (/proc/net/dev is the namespace's own)."""
    with open("/proc/net/dev") as f:
        names = [line.split(":")[0].strip() for line in f.readlines()[2:]]
    return names == ["lo"]


@pytest.fixture(scope="module", autouse=True)
def isolated():
    if only_loopback():
        return
    if os.environ.get("WAYLAY_REQUIRE_NETNS"):
        pytest.fail("not inside a network namespace of its own: run under crates/ros/tests/netns.sh")
    pytest.skip("Dask and Ray bind the host's address: run under crates/ros/tests/netns.sh")


@pytest.fixture(scope="module")
def campaign(cli, small_sweep, tmp_path_factory):
    """The command line's runs.csv of the small campaign."""
    d = tmp_path_factory.mktemp("sweep")
    (d / "s.toml").write_text(small_sweep.to_toml())
    subprocess.run([cli, "sweep", d / "s.toml", "--out", d / "out", "--quiet"], check=True, capture_output=True)
    return (d / "out" / "runs.csv").read_text()


@pytest.fixture(scope="module")
def robust():
    """A short robust tune: the real robot's, fewer cases, members and iterations."""
    s = waylay.load(ROOT / "scenarios" / "real-robot.toml")
    return s.with_values(
        {
            "simulation.horizon": 6.0,
            "tune.robust.cases": 3,
            "tune.swarm.swarm_size": 8,
            "tune.swarm.max_iterations": 3,
            "tune.polish_evaluations": 12,
        }
    )


@pytest.fixture(scope="module")
def tuned(robust):
    return robust.tune()


def same_tune(got, want):
    assert got.best_cost == want.best_cost
    assert got.gains == want.gains
    assert list(got.history) == list(want.history)


def test_a_process_pool(small_sweep, campaign, robust, tuned):
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as ex:
        assert small_sweep.sweep(executor=ex).to_csv() == campaign
        assert small_sweep.sweep(executor=ex, parts=7).to_csv() == campaign
        same_tune(robust.tune(executor=ex), tuned)
    with pytest.raises(ValueError, match="parts"):
        small_sweep.sweep(executor=concurrent.futures.ThreadPoolExecutor(1), parts=0)
    with pytest.raises(TypeError, match="neither submit"):
        small_sweep.sweep(executor=object())


def test_a_dask_cluster(small_sweep, campaign, robust, tuned):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        assert small_sweep.sweep(executor=client).to_csv() == campaign
        same_tune(robust.tune(executor=client), tuned)


def test_ray(small_sweep, campaign, robust, tuned):
    os.environ["RAY_USAGE_STATS_ENABLED"] = "0"
    ray = pytest.importorskip("ray")
    from ray.util.multiprocessing import Pool

    ray.init(num_cpus=2, include_dashboard=False, _node_ip_address="127.0.0.1", log_to_driver=False)
    try:
        with Pool(processes=2) as pool:
            assert small_sweep.sweep(executor=pool).to_csv() == campaign
            same_tune(robust.tune(executor=pool), tuned)
    finally:
        ray.shutdown()
