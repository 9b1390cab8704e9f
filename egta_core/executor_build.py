"""Build a meta-game through any ``concurrent.futures.Executor``, surviving faults.

The unit of work sent to a worker is a *batch* of profiles (``batch_size`` of them).
A worker evaluates a batch with a *profile evaluator*: :class:`SimulatorEvaluator`
(a batch-first :class:`~egta_core.simulator.Simulator`, vectorised over the batch) or
:class:`~egta_core.blackbox.JsonLinesSimulator` (an external program). Executors:
``None`` (in this process), a ``ProcessPoolExecutor`` (``--workers N``), or a Dask
``Client.get_executor()`` (``--dask-local N`` / ``--scheduler ADDRESS``).

Nothing lost: each finished batch is written to the cache at once, so a killed build
rerun with the same cache simulates only what had not finished. A profile whose
evaluation raises, times out or gives NaN/inf is retried ``retries`` times, then
reported by its label; its costs stay NaN and the game is marked incomplete — never a
wrong number. Dask reschedules the batches of a worker that dies.
"""

from __future__ import annotations

import concurrent.futures
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from egta_core.builder import _leaf_costs_to_tensor, role_schedules, sequence_labels
from egta_core.game import MetaGame
from egta_core.simulator import Simulator, terminal_costs


class SimulatorEvaluator:
    """Evaluates a batch of profiles with a batch-first simulator (no prefix sharing across batches)."""

    def __init__(self, simulator: Simulator) -> None:
        self.simulator = simulator

    def evaluate(self, state: np.ndarray, schedules: np.ndarray, steps_per_role: int) -> tuple[np.ndarray, list]:
        """Costs ``(P, N)`` and per-profile errors (all the same if the simulator raises)."""
        try:
            states = np.repeat(np.asarray(state, dtype=float)[None, :], len(schedules), axis=0)
            total = np.zeros((len(schedules), self.simulator.num_players))
            for segment in range(schedules.shape[1]):
                states, costs = self.simulator.advance(states, schedules[:, segment].astype(np.int64), steps_per_role)
                total += costs
            total += terminal_costs(self.simulator, states)
            return total, [None] * len(schedules)
        except Exception as error:  # a simulator's bug becomes a per-profile failure, retried
            message = f"{type(error).__name__}: {error}"
            return np.full((len(schedules), self.simulator.num_players), np.nan), [message] * len(schedules)


def evaluate_batch(evaluator, state: np.ndarray, schedules: np.ndarray, steps_per_role: int):
    """What a worker runs: ``evaluator.evaluate`` on one batch (module-level, so it pickles)."""
    return evaluator.evaluate(state, schedules, steps_per_role)


@dataclass
class BuildReport:
    """What a build did."""

    total: int
    from_cache: int = 0
    simulated: int = 0
    retried: int = 0
    failed: dict[str, str] = field(default_factory=dict)
    seconds: float = 0.0

    def summary(self) -> str:
        """One line for the command line."""
        text = (
            f"{self.total} profiles: {self.from_cache} from the cache, {self.simulated} simulated"
            f"{f', {self.retried} retries' if self.retried else ''}, {len(self.failed)} failed, "
            f"{self.seconds:.2f} s"
        )
        return text


def profile_label(schedule: np.ndarray, roles: Sequence[Sequence[str]], separator: str = ">") -> str:
    """``(leader>follower, follower>leader)``: each player's role sequence."""
    return (
        "("
        + ", ".join(separator.join(roles[i][int(r)] for r in schedule[:, i]) for i in range(schedule.shape[1]))
        + ")"
    )


def build_with_executor(
    evaluator,
    roles: Sequence[Sequence[str]],
    state: np.ndarray,
    *,
    k: int,
    steps_per_role: int,
    players: Sequence[str] | None = None,
    executor: concurrent.futures.Executor | None = None,
    cache=None,
    cache_context: str | None = None,
    batch_size: int = 16,
    retries: int = 2,
    progress: Callable[[int, int], None] | None = None,
    title: str = "",
) -> tuple[MetaGame, BuildReport]:
    """The role-sequence meta-game, evaluated in batches through ``executor``.

    Parameters
    ----------
    evaluator
        :class:`SimulatorEvaluator`, :class:`~egta_core.blackbox.JsonLinesSimulator`, or
        anything with ``evaluate(state, schedules, steps_per_role) -> (costs, errors)``.
    roles, state, k, steps_per_role, players, title
        As in :func:`egta_core.builder.build_metagame`.
    executor : concurrent.futures.Executor, optional
        Where batches run; ``None`` runs them here, one after another.
    cache, cache_context
        A profile cache and this build's context key; finished batches are stored at once.
    batch_size : int
        Profiles per unit of work.
    retries : int
        Extra attempts for a failed profile (each alone in its batch).
    progress : callable, optional
        ``progress(done, total)`` after every batch.

    Returns
    -------
    (MetaGame, BuildReport)
        The game has NaN (is incomplete) where profiles failed for good.
    """
    start = time.perf_counter()
    sizes = [len(r) for r in roles]
    schedules = role_schedules(sizes, k)
    n_players = len(sizes)
    costs = np.full((len(schedules), n_players), np.nan)
    report = BuildReport(total=len(schedules))
    missing = np.ones(len(schedules), dtype=bool)
    if cache is not None:
        found, cached = cache.get_many(cache_context, schedules)
        costs[found] = cached[found]
        missing = ~found
        report.from_cache = int(found.sum())
    done = report.from_cache
    if progress is not None:
        progress(done, report.total)
    attempts = np.zeros(len(schedules), dtype=int)
    errors: dict[int, str] = {}
    pending = list(np.flatnonzero(missing))
    state = np.asarray(state, dtype=float)
    size = max(1, int(batch_size))
    while pending:
        batches = [np.array(pending[i : i + size]) for i in range(0, len(pending), size)]
        again: list[int] = []

        def handle(batch: np.ndarray, result, again: list[int] = again) -> None:
            nonlocal done
            batch_costs, batch_errors = result
            batch_costs = np.asarray(batch_costs, dtype=float).reshape(len(batch), n_players)
            good = []
            for row, p in enumerate(batch):
                error = batch_errors[row] if row < len(batch_errors) else "no result"
                if error is None and not np.isfinite(batch_costs[row]).all():
                    error = f"non-finite costs {batch_costs[row].tolist()}"
                if error is None:
                    costs[p] = batch_costs[row]
                    good.append(row)
                    errors.pop(int(p), None)
                else:
                    attempts[p] += 1
                    errors[int(p)] = error
                    if attempts[p] <= retries:
                        again.append(int(p))
            if good and cache is not None:
                cache.put_many(cache_context, schedules[batch[good]], costs[batch[good]])
            report.simulated += len(good)
            done += len(good)
            if progress is not None:
                progress(done, report.total)

        if executor is None:
            for batch in batches:
                handle(batch, evaluate_batch(evaluator, state, schedules[batch], steps_per_role))
        else:
            futures = {
                executor.submit(evaluate_batch, evaluator, state, schedules[b], steps_per_role): b for b in batches
            }
            for future in concurrent.futures.as_completed(futures):
                batch = futures[future]
                try:
                    result = future.result()
                except Exception as error:  # a worker died or the task could not run
                    message = f"{type(error).__name__}: {error}"
                    result = (np.full((len(batch), n_players), np.nan), [message] * len(batch))
                handle(batch, result)
        report.retried += len(again)
        pending = again
        size = 1  # retries go one profile at a time, so one bad profile cannot sink others
    for p, message in sorted(errors.items()):
        report.failed[profile_label(schedules[p], roles)] = message
    report.seconds = time.perf_counter() - start
    tensor = _leaf_costs_to_tensor(costs, sizes, k)
    game = MetaGame(tensor, [sequence_labels(r, k) for r in roles], players, title)
    return game, report
