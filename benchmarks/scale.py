"""Build time when every profile takes a fixed time, serial vs workers vs Dask; cache costs.

Each profile "simulates" by sleeping ``--sleep`` seconds (50 ms by default), the case of
an expensive external simulator. In one run: the in-process serial build, a local
process pool with 1, 2 and 4 workers, a Dask LocalCluster with 4 workers; then the
SQLite cache's cost per profile written and the warm-cache rebuild against the cold one.

Usage::

    python benchmarks/scale.py [--sleep 0.05] [--k 3]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from engine import SleepEvaluator  # benchmarks/engine.py, beside this script

from egta_core.building.builder import (
    build_game,
    role_schedules,
)
from egta_core.building.executors import local_pool
from egta_core.building.sqlite_cache import SQLiteCache

ROLES = [["leader", "follower"], ["leader", "follower"]]


def timed(call):
    start = time.perf_counter()
    result = call()
    return time.perf_counter() - start, result


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sleep", type=float, default=0.05)
    parser.add_argument("--k", type=int, default=3)
    args = parser.parse_args()
    evaluator = SleepEvaluator(args.sleep)
    state = np.zeros(1)

    def build(executor=None, unit_size=1, **options):
        return build_game(
            evaluator, ROLES, state, k=args.k, steps_per_role=1, executor=executor, unit_size=unit_size, **options
        )

    serial, (reference, report) = timed(build)
    rows = [("in-process, serial", serial, reference)]
    for workers in (1, 2, 4):
        with local_pool(workers) as pool:
            pool.submit(int).result()  # start the workers outside the timing
            size = max(1, 64 // (4 * workers))
            seconds, (game, _) = timed(lambda pool=pool, size=size: build(pool, unit_size=size))
        rows.append((f"process pool, {workers} worker(s)", seconds, game))
    try:
        from distributed import Client, LocalCluster

        with (
            LocalCluster(n_workers=4, threads_per_worker=1, processes=True, dashboard_address=None) as cluster,
            Client(cluster) as client,
        ):
            seconds, (game, _) = timed(lambda: build(client.get_executor(), unit_size=4))
        rows.append(("Dask LocalCluster, 4 workers", seconds, game))
    except ImportError:
        print("Dask not installed: pip install 'egtakit[dask]'", file=sys.stderr)
    print(f"{report.total} profiles, {args.sleep * 1e3:.0f} ms each\n")
    print("| build | seconds | speed-up vs serial | same game |")
    print("|---|---:|---:|---|")
    for label, seconds, game in rows:
        print(f"| {label} | {seconds:.2f} | {serial / seconds:.2f}x | {game == reference} |")

    with tempfile.TemporaryDirectory() as folder:
        cache = SQLiteCache(Path(folder) / "c.sqlite")
        schedules = role_schedules([2, 2, 2], 4)  # 4096 distinct profiles
        costs = np.random.default_rng(0).random((len(schedules), 3))
        written, _ = timed(
            lambda: [
                cache.put_many("bench", schedules[i : i + 16], costs[i : i + 16]) for i in range(0, len(schedules), 16)
            ]
        )
        read, _ = timed(lambda: cache.get_many("bench", schedules))
        single, _ = timed(
            lambda: [cache.put_many("single", schedules[i : i + 1], costs[i : i + 1]) for i in range(256)]
        )
        cold, _ = timed(lambda: build(cache=cache, cache_context="scale"))
        warm, (game, warm_report) = timed(lambda: build(cache=cache, cache_context="scale"))
        cache.close()
    print()
    print("| cache | value |")
    print("|---|---:|")
    print(f"| write, per profile (batches of 16, 4096 profiles) | {written / len(schedules) * 1e3:.3f} ms |")
    print(f"| write, per profile, one transaction each (256 profiles) | {single / 256 * 1e3:.3f} ms |")
    print(f"| read, per profile (4096 in one lookup) | {read / len(schedules) * 1e3:.4f} ms |")
    print(f"| cold build with cache (serial) | {cold:.2f} s |")
    print(f"| warm rebuild ({warm_report.from_cache} from the cache) | {warm * 1e3:.2f} ms |")
    print(f"| warm / cold | {cold / warm:.0f}x faster |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
