"""Executors a build can run through: a local process pool or Dask — and none left behind.

:func:`open_executor` returns an executor, how many workers it has, and a function that
shuts it down. Local pool workers die with the process that started them: on Linux each
asks the kernel for ``SIGKILL`` when its parent dies (``prctl(PR_SET_PDEATHSIG)``), and
on every system a watchdog thread exits the worker when its parent process is gone, so a
``kill -9`` of ``egta game --workers N`` leaves no worker running.

Start method: ``fork`` on Linux when this process runs a single thread (a worker starts
in milliseconds and inherits the imported modules), ``spawn`` otherwise (safe with
threads; each worker imports numpy and the simulator again, ~0.2 s).
"""

from __future__ import annotations

import concurrent.futures
import ctypes
import multiprocessing
import os
import signal
import socket
import sys
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import Any

from egta_core.errors import EgtaError

_PR_SET_PDEATHSIG = 1


def _die_with_parent(parent: int) -> None:
    """Pool initializer: end this worker as soon as ``parent`` is gone."""
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        except (OSError, AttributeError):  # pragma: no cover - no prctl: the watchdog still works
            pass

    def watch() -> None:
        while True:
            if os.getppid() != parent:
                os._exit(1)
            time.sleep(0.5)

    if os.getppid() != parent:  # the parent died before we could ask
        os._exit(1)
    threading.Thread(target=watch, name="egta-parent-watchdog", daemon=True).start()


def start_method() -> str:
    """``fork`` on a single-threaded Linux process, else ``spawn``."""
    if sys.platform.startswith("linux") and threading.active_count() == 1:
        return "fork"
    return "spawn"


def _refused(address: str) -> str | None:
    """Why a ``tcp://host:port`` (or ``host:port``, dask's default scheme being tcp) scheduler address refuses
    connections, or None (also for other schemes, and when the probe is merely slow: the client then tries,
    and reports, itself)."""
    scheme, separator, rest = address.partition("://")
    if not separator:
        scheme, rest = "tcp", address
    if scheme != "tcp" or not rest:
        return None
    host, _, port = rest.rpartition(":")
    if not host or not port.isdigit():
        return None
    try:
        with socket.create_connection((host.strip("[]"), int(port)), timeout=2):
            return None
    except ConnectionRefusedError:
        return f"connection refused: nothing listens at {host}:{port}"
    except OSError:
        return None


def local_pool(workers: int) -> concurrent.futures.ProcessPoolExecutor:
    """A process pool of ``workers`` processes that die with this one."""
    if workers < 1:
        raise EgtaError(f"--workers must be at least 1, got {workers}")
    return concurrent.futures.ProcessPoolExecutor(
        workers,
        mp_context=multiprocessing.get_context(start_method()),
        initializer=_die_with_parent,
        initargs=(os.getpid(),),
    )


def forked_map(
    function: Callable[[Any], Any], items: Iterable[Any], workers: int, *, ordered: bool = True
) -> Iterator[Any]:
    """``function`` on each item, in ``workers`` forked processes (they inherit this process's modules and
    module-level state, so ``function`` may read what the caller set up; only items and results are pickled),
    or in this process where fork is unsafe (:func:`start_method`), ``workers`` is below 2 or there are
    fewer than two items.

    Results come as they finish: in the items' order when ``ordered``, else in the order they complete.
    """
    items = list(items)
    if workers < 2 or len(items) < 2 or start_method() != "fork":
        yield from map(function, items)
        return
    pool = local_pool(min(workers, len(items)))
    try:
        if ordered:
            yield from pool.map(function, items)
        else:
            futures = [pool.submit(function, item) for item in items]
            for future in concurrent.futures.as_completed(futures):
                yield future.result()
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


@dataclass
class OpenExecutor:
    """An executor chosen from the command line, and how to close it.

    Attributes
    ----------
    executor : concurrent.futures.Executor or None
        ``None``: run in this process.
    workers : int
        Workers behind it (1 in process; unknown scheduler sizes count as 8).
    close : callable
        Shuts it down (idempotent).
    """

    executor: concurrent.futures.Executor | None
    workers: int
    close: Callable[[], None]

    def __enter__(self) -> OpenExecutor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def open_executor(
    workers: int | None = None, dask_local: int | None = None, scheduler: str | None = None
) -> OpenExecutor:
    """The executor that ``--workers``, ``--dask-local`` or ``--scheduler`` asks for (at most one)."""
    chosen = [
        name
        for name, value in (("--workers", workers), ("--dask-local", dask_local), ("--scheduler", scheduler))
        if value
    ]
    if len(chosen) > 1:
        raise EgtaError(f"choose one of --workers, --dask-local and --scheduler (got {' and '.join(chosen)})")
    if workers:
        pool = local_pool(workers)
        return OpenExecutor(pool, workers, lambda: pool.shutdown(wait=True, cancel_futures=True))
    if dask_local or scheduler:
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise EgtaError("Dask is not installed; install it with: pip install 'egtakit[dask]'") from None
        if dask_local:
            if dask_local < 1:
                raise EgtaError(f"--dask-local must be at least 1, got {dask_local}")
            cluster = LocalCluster(n_workers=dask_local, threads_per_worker=1, processes=True, dashboard_address=None)
            client = Client(cluster)

            def close() -> None:
                client.close()
                cluster.close()

            return OpenExecutor(client.get_executor(), dask_local, close)
        refused = _refused(scheduler or "")
        if refused:  # nothing listens there: say so now, rather than after the client's 10 s of retries
            raise EgtaError(f"--scheduler {scheduler}: cannot connect ({refused})")
        try:
            client = Client(scheduler, timeout=10)
        except OSError as error:
            raise EgtaError(f"--scheduler {scheduler}: cannot connect ({error})") from None
        count = len(client.scheduler_info().get("workers", {})) or 8
        return OpenExecutor(client.get_executor(), count, client.close)
    return OpenExecutor(None, 1, lambda: None)
