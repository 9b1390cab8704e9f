"""The one build engine through executors: equal games, faults retried and reported, Dask, a killed worker."""

import concurrent.futures
import multiprocessing
import sys
from pathlib import Path

import numpy as np
import pytest

from egta_core.building.blackbox import JsonLinesSimulator
from egta_core.building.builder import build_domain_metagame, build_game
from egta_core.building.executors import local_pool
from egta_core.building.sqlite_cache import SQLiteCache
from egtakit_domains.collaborative_transport import CollaborativeTransport

SIMULATOR = Path(__file__).resolve().parents[2] / "data" / "external_simulator.py"
ROLES = [["leader", "follower"], ["leader", "follower"]]


def transport_build(executor=None, **options):
    domain = CollaborativeTransport()
    return build_game(
        domain.simulator,
        domain.roles,
        domain.initial_state(),
        k=3,
        steps_per_role=10,
        players=domain.players,
        executor=executor,
        **options,
    )


@pytest.mark.parametrize("unit_size", [1, 5, 16, 64])
def test_units_of_any_size_give_the_game_of_one_whole_tree(unit_size):
    game, report = transport_build(unit_size=unit_size)
    reference = build_domain_metagame(CollaborativeTransport(), k=3, steps_per_role=10)
    np.testing.assert_array_equal(game.costs, reference.costs)
    assert report.simulated == 64 and not report.failed
    assert report.units == {1: 64, 5: 16, 16: 4, 64: 1}[unit_size]  # whole sub-trees of 4 leaves, at most unit_size


@pytest.mark.parametrize("method", ["fork", "spawn"])
def test_a_process_pool_gives_the_same_game(method):
    with concurrent.futures.ProcessPoolExecutor(2, mp_context=multiprocessing.get_context(method)) as pool:
        game, _ = transport_build(pool, unit_size=8)
    np.testing.assert_array_equal(game.costs, transport_build()[0].costs)


def test_the_local_pool_gives_the_same_game():
    with local_pool(2) as pool:
        game, report = transport_build(pool, parallelism=2)
    np.testing.assert_array_equal(game.costs, transport_build()[0].costs)
    assert report.units == 8  # 4 units per worker


def external(*options, time_limit=10.0):
    return JsonLinesSimulator([sys.executable, str(SIMULATOR), *options], ROLES, time_limit=time_limit)


def test_failing_profiles_are_retried_then_reported_and_the_game_is_incomplete(tmp_path):
    sim = external("--fail", "leader>follower|follower>leader", "--flaky", str(tmp_path / "seen"))
    try:
        game, report = build_game(sim, ROLES, np.zeros(1), k=2, steps_per_role=1, retries=2, unit_size=4)
    finally:
        sim.close()
    assert report.failed == {"(leader>follower, follower>leader)": "the program reported: asked to fail"}
    assert report.retried > 16  # every profile failed once (flaky), the bad one three times
    assert not game.is_complete
    assert game.missing_profiles() == [(1, 2)]
    assert np.isfinite(game.costs[0, 0]).all()


def test_a_flaky_profile_that_succeeds_on_retry_is_kept(tmp_path):
    sim = external("--flaky", str(tmp_path / "seen"))
    try:
        game, report = build_game(sim, ROLES, np.zeros(1), k=1, steps_per_role=1, retries=1)
    finally:
        sim.close()
    assert game.is_complete and not report.failed and report.retried == 4


def test_a_hanging_profile_hits_its_time_limit_and_is_reported():
    sim = external("--hang", "leader|follower", time_limit=0.5)
    try:
        game, report = build_game(sim, ROLES, np.zeros(1), k=1, steps_per_role=1, retries=1)
    finally:
        sim.close()
    assert list(report.failed) == ["(leader, follower)"]
    assert "no answer within 0.5 s" in report.failed["(leader, follower)"]
    assert game.missing_profiles() == [(0, 1)]


def test_a_simulator_that_raises_is_reported_per_profile():
    class Broken:
        num_players = 2
        state_size = 1
        version = "broken"

        def advance(self, states, roles, steps):
            raise RuntimeError("boom")

    game, report = build_game(Broken(), ROLES, np.zeros(1), k=1, steps_per_role=1, retries=0)
    assert len(report.failed) == 4 and all("RuntimeError: boom" in m for m in report.failed.values())
    assert len(game.missing_profiles()) == 4


def test_finished_batches_go_to_the_cache_and_are_not_simulated_again(tmp_path):
    log = tmp_path / "log"
    with SQLiteCache(tmp_path / "c.sqlite") as cache:
        sim = external("--log", str(log))
        try:
            first, _ = build_game(sim, ROLES, np.zeros(1), k=2, steps_per_role=1, cache=cache, cache_context="ctx")
            second, report = build_game(
                sim, ROLES, np.zeros(1), k=2, steps_per_role=1, cache=cache, cache_context="ctx"
            )
        finally:
            sim.close()
    assert first == second and report.from_cache == 16 and report.simulated == 0
    assert len(log.read_text().splitlines()) == 16


@pytest.fixture(scope="module")
def dask_client():
    import distributed  # part of the test install (egtakit[test]): a missing Dask is a failure, not a skip

    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = distributed.Client(cluster)
    yield client
    client.close()
    cluster.close()


def test_a_dask_local_cluster_gives_the_same_game(dask_client):
    game, report = transport_build(dask_client.get_executor(), unit_size=8)
    np.testing.assert_array_equal(game.costs, transport_build()[0].costs)
    assert report.simulated == 64


def test_a_dask_worker_killed_during_a_build_does_not_change_the_game(dask_client, tmp_path):
    import os
    import signal
    import threading
    import time

    sim = external("--sleep", "0.05")
    pids = list(dask_client.run(os.getpid).values())

    def kill_one_worker():
        time.sleep(0.4)
        os.kill(pids[0], signal.SIGKILL)

    killer = threading.Thread(target=kill_one_worker)
    killer.start()
    game, report = build_game(
        sim, ROLES, np.zeros(1), k=3, steps_per_role=1, executor=dask_client.get_executor(), unit_size=4
    )
    killer.join()
    reference, _ = build_game(external(), ROLES, np.zeros(1), k=3, steps_per_role=1)
    assert game == reference and not report.failed
