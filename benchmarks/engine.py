"""The one build engine in every mode: serial, a local process pool, Dask — same game, same speed.

Two workloads, in one process, median of ``--repeats`` runs each:

- a *cheap* batch-first simulator, 3 players with 2, 3 and 3 roles, k = 3: 18^3 = 5,832
  profiles whose whole prefix tree simulates in well under a second — the case where
  per-unit overhead (pickling, process start) dominates;
- an *expensive* profile evaluator: 64 profiles (2 players, 2 roles, k = 3), each taking
  ``--sleep`` seconds (50 ms), the case of a slow external simulator.

Pool times include starting the pool (what ``egta game --workers 2`` pays); "warm" rows
reuse a started pool. Ratios are against the serial build of the same run.

Usage::

    python benchmarks/engine.py [--repeats 5] [--sleep 0.05]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from egta_core.building.builder import build_game
from egta_core.building.executors import local_pool, start_method

CHEAP_ROLES = [["a", "b"], ["a", "b", "c"], ["a", "b", "c"]]
SLEEP_ROLES = [["leader", "follower"], ["leader", "follower"]]


class CheapSimulator:
    """A linear 3-player system stepped state by state in Python (a few µs a state-step).

    Each step ``x <- 0.9 x + 0.1 role``, cost ``x^2``: the shape of a simple simulator
    written without vectorising, so the 5,832-profile tree takes about half a second.
    """

    num_players = 3
    state_size = 3
    version = "cheap/1"

    def advance(self, states, roles, steps):
        """Advance ``states (B, 3)`` by ``steps``, one state at a time."""
        out = np.empty_like(states)
        costs = np.zeros((len(states), 3))
        for b in range(len(states)):
            x = [float(v) for v in states[b]]
            r = [float(v) for v in roles[b]]
            total = [0.0, 0.0, 0.0]
            for _ in range(steps):
                x = [0.9 * x[i] + 0.1 * r[i] for i in range(3)]
                total = [total[i] + x[i] * x[i] for i in range(3)]
            out[b] = x
            costs[b] = total
        return out, costs


class SleepEvaluator:
    """Every profile costs ``seconds`` of wall time and returns a fixed function of its schedule."""

    def __init__(self, seconds: float) -> None:
        self.seconds = seconds

    def evaluate(self, state, schedules, steps_per_role):
        """Sleep, then a deterministic cost per profile."""
        time.sleep(self.seconds * len(schedules))
        weights = np.arange(1, schedules.shape[1] + 1)[None, :, None]
        return (schedules * weights).sum(axis=1).astype(float) + state[0], [None] * len(schedules)


def median_seconds(call, repeats: int):
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = call()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def pooled(workers: int, build):
    with local_pool(workers) as pool:
        return build(pool, workers)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--sleep", type=float, default=0.05)
    parser.add_argument("--no-dask", action="store_true")
    args = parser.parse_args()
    print(f"local pools start with {start_method()!r}\n")

    def cheap(executor=None, workers=1):
        return build_game(
            CheapSimulator(), CHEAP_ROLES, np.zeros(3), k=3, steps_per_role=60, executor=executor, parallelism=workers
        )

    def slow(executor=None, workers=1):
        return build_game(
            SleepEvaluator(args.sleep),
            SLEEP_ROLES,
            np.zeros(1),
            k=3,
            steps_per_role=1,
            executor=executor,
            parallelism=workers,
        )

    workloads = (("cheap, 5,832 profiles", cheap, args.repeats), ("64 profiles x 50 ms", slow, 3))
    tables = {}
    for label, build, repeats in workloads:
        serial, (reference, _) = median_seconds(build, repeats)
        rows = [("serial, in process", serial, reference)]
        for workers in (1, 2):
            seconds, (game, _) = median_seconds(lambda w=workers, b=build: pooled(w, b), repeats)
            rows.append((f"--workers {workers} (pool start included, {start_method()})", seconds, game))
        with local_pool(2) as pool:
            pool.submit(int).result()
            seconds, (game, _) = median_seconds(lambda b=build: b(pool, 2), repeats)
        rows.append(("--workers 2, warm pool", seconds, game))
        tables[label] = (serial, reference, rows)
    if not args.no_dask:  # last: Dask's threads would make later local pools spawn instead of fork
        from distributed import Client, LocalCluster

        for label, build, _ in workloads:
            rows = tables[label][2]
            with (
                LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster,
                Client(cluster) as client,
            ):
                seconds, game = median_seconds(lambda b=build: b(client.get_executor(), 2), 1)
            rows.append(("Dask LocalCluster, 2 workers (cluster started)", seconds, game[0]))
    for label, (serial, reference, rows) in tables.items():
        print(f"### {label}\n")
        print("| build | seconds | time / serial | same game |")
        print("|---|---:|---:|---|")
        for name, seconds, game in rows:
            print(f"| {name} | {seconds:.3f} | {seconds / serial:.2f} | {game == reference} |")
        print()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
