"""The double-oracle loop on a complete table, every cell it reads counted as a simulation.

Each iteration: the **restricted game** (every player limited to its population) is solved by the
meta-solver (any solver; the answer every robot of the planner would select,
:func:`~egta_core.planning.planner.select_equilibrium`: pure before mixed, least social cost, smallest
profile — no seed enters); each player's **best response** to the others' restricted equilibrium is
found among *all* its strategies, reading only the cells ``(s_i, profile of the others' supports)``;
its **gain** is the player's expected cost in the restricted equilibrium minus that best response's.
A best response within ``tie`` of a strategy already in the population adds nothing (ties go to the
population: at gain 0 an argmax is not a new strategy).

It stops, and says why, when

- ``converged``: every player's gain is at most ``epsilon`` — a certificate: the restricted
  equilibrium, extended with zeros, is an ``epsilon``-equilibrium of the whole game (each gain was
  measured against every strategy of the table);
- ``noise`` (a sampled game): every gain is at most ``epsilon + 2 b`` but not at most
  ``epsilon - 2 b``, ``b`` the bound on every mean cost's sampling error
  (:func:`~egta_core.games.samples.hoeffding_epsilon`, which holds with the run's confidence): the
  samples cannot tell whether a gain is within ``epsilon``, so the loop stops *without* a certificate
  (sample the cells more, or raise ``epsilon``). On a sampled game ``converged`` needs every gain
  ``+ 2 b <= epsilon``: a gain measured on means is off by at most ``2 b``;
- ``stalled``: some gain exceeds ``epsilon`` but every best response is already in its population
  (the meta-solver's answer is only approximate; its regret in the restricted game is then the gap);
- ``iterations``, ``cells`` or ``time``: a budget ran out before either.

The answer's regret in the whole game is reported too (:attr:`ExplorationRun.regret`), computed from
the whole table — the checking mode's privilege, not counted as cells.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from egta_core.errors import EgtaError
from egta_core.games.metagame import MetaGame

#: Why a run stopped (:attr:`ExplorationRun.stop`).
STOPS = ("converged", "noise", "stalled", "iterations", "cells", "time")


@dataclass(frozen=True)
class ExploreStep:
    """One iteration of the loop: what the restricted game was and what each player gained."""

    iteration: int
    population_sizes: tuple[int, ...]
    #: per player, the strategies added after this iteration (indices of the whole game)
    added: tuple[tuple[int, ...], ...]
    #: per player, its best response's gain over its restricted-equilibrium cost
    gains: tuple[float, ...]
    #: distinct cells of the table read so far
    cells: int
    seconds: float
    #: the restricted equilibrium's regret in the restricted game (what the meta-solver left)
    restricted_regret: float

    def row(self) -> dict[str, Any]:
        """A flat row for ``history.csv``."""
        return {
            "iteration": self.iteration,
            "population": "/".join(str(s) for s in self.population_sizes),
            "added": "/".join(";".join(str(s) for s in a) for a in self.added),
            "largest_gain": max(self.gains),
            "gains": "/".join(f"{g:.6g}" for g in self.gains),
            "cells": self.cells,
            "seconds": self.seconds,
            "restricted_regret": self.restricted_regret,
        }


@dataclass
class ExplorationRun:
    """What a run found: the final populations and equilibrium, why it stopped, and its history."""

    populations: list[list[int]]
    #: the final restricted equilibrium as a mixed profile of the whole game (zeros off the populations)
    strategies: list[np.ndarray]
    stop: str
    epsilon: float
    cells: int
    total_cells: int
    #: regret of :attr:`strategies` in the whole game (from the whole table; not counted in :attr:`cells`)
    regret: float
    history: list[ExploreStep] = field(default_factory=list)
    #: a sampled game: the bound on every mean cost's sampling error (0 for a deterministic table)
    noise_bound: float = 0.0
    #: with an evaluation solver: its answer on the final restricted game, as a mixed profile of the whole
    #: game, and that answer's regret in the whole game (the loop's own answer stays :attr:`strategies`)
    evaluation: dict[str, Any] | None = None

    @property
    def iterations(self) -> int:
        """Iterations run."""
        return len(self.history)

    @property
    def certified(self) -> bool:
        """Whether the stop certifies an ``epsilon``-equilibrium of the whole game."""
        return self.stop == "converged"

    def summary(self, game: Any) -> dict[str, Any]:
        """The JSON summary: ``iterations``, ``cells``, ``regret``, ``stop`` and the rest, labelled by
        ``game``'s (a MetaGame's or a DomainTable's) players and strategies."""
        return {
            "iterations": self.iterations,
            "cells": self.cells,
            "total_cells": self.total_cells,
            "cells_fraction": self.cells / self.total_cells,
            "regret": None if math.isnan(self.regret) else self.regret,
            "epsilon": self.epsilon,
            "noise_bound": self.noise_bound,
            "stop": self.stop,
            "evaluation": None
            if self.evaluation is None
            else {
                "solver": self.evaluation["solver"],
                "regret": None if math.isnan(self.evaluation["regret"]) else self.evaluation["regret"],
                "equilibrium": {
                    player: {game.strategies[i][s]: float(p) for s, p in enumerate(mixed) if p > 0}
                    for i, (player, mixed) in enumerate(zip(game.players, self.evaluation["strategies"], strict=True))
                },
            },
            "certified": self.certified,
            "largest_gain": max(self.history[-1].gains) if self.history else math.nan,
            "population": {
                player: [game.strategies[i][s] for s in pop]
                for i, (player, pop) in enumerate(zip(game.players, self.populations, strict=True))
            },
            "equilibrium": {
                player: {game.strategies[i][s]: float(p) for s, p in enumerate(self.strategies[i]) if p > 0}
                for i, player in enumerate(game.players)
            },
        }


class CountingTable:
    """A complete game's cost table read block by block, each distinct cell counted once."""

    def __init__(self, game: MetaGame) -> None:
        game.require_complete("exploring a table")
        self.game = game
        self.costs = game.costs
        self.seen = np.zeros(game.shape, dtype=bool)
        self.shape = game.shape
        self.players = game.players
        self.strategies = game.strategies
        self.scale = game.cost_scale

    def block(self, indices: Sequence[Sequence[int] | np.ndarray]) -> np.ndarray:
        """Costs of every profile in the product of ``indices`` (one index list per player)."""
        grid = np.ix_(*[np.asarray(i, dtype=np.int64) for i in indices])
        self.seen[grid] = True
        return self.costs[grid]

    @property
    def cells(self) -> int:
        """Distinct cells read."""
        return int(self.seen.sum())

    def regret(self, strategies: Sequence[np.ndarray]) -> float:
        """The regret of a mixed profile in the whole game (from the whole table: not counted as cells)."""
        return float(self.game.regret(list(strategies)))


class DomainTable:
    """A domain's role-sequence game from a state, simulated cell by cell as the loop reads it.

    Cells are evaluated by the one profile-evaluation engine (through
    :class:`~egta_core.planning.exploration.ProfileOracle`: the cache, retries and failures as in
    every build), so a rerun with the same cache simulates nothing new. :attr:`cells` counts the
    distinct profiles read; :attr:`simulated` those simulated now (the rest came from the cache).
    The whole game is never built: :meth:`regret` is NaN unless ``check`` builds it once at the end.
    """

    def __init__(
        self, domain: Any, state: np.ndarray, *, k: int, steps_per_role: int, cache: Any = None, check: bool = False
    ) -> None:
        from egta_core.building.builder import sequence_labels
        from egta_core.planning.exploration import ProfileOracle

        self.domain, self.state, self.k, self.steps_per_role = domain, np.asarray(state, dtype=float), k, steps_per_role
        self.oracle = ProfileOracle(domain, self.state, k=k, steps_per_role=steps_per_role, cache=cache)
        self.shape = tuple(len(r) ** k for r in domain.roles)
        self.players = (
            tuple(domain.players) if hasattr(domain, "players") else tuple(f"P{i + 1}" for i in range(len(self.shape)))
        )
        self.strategies = tuple(tuple(sequence_labels(list(r), k)) for r in domain.roles)
        self.check = check
        self._largest = 0.0

    @property
    def scale(self) -> float:
        """The largest absolute cost read so far (ties are relative to it)."""
        return max(self._largest, 1e-300)

    def block(self, indices: Sequence[Sequence[int] | np.ndarray]) -> np.ndarray:
        """Costs of every profile in the product of ``indices``, simulating those not read before."""
        import itertools

        lists = [[int(s) for s in i] for i in indices]
        profiles = list(itertools.product(*lists))
        costs = self.oracle.costs(profiles).reshape(*[len(i) for i in lists], len(self.shape))
        self._largest = max(self._largest, float(np.abs(costs).max()))
        return costs

    @property
    def cells(self) -> int:
        """Distinct profiles read."""
        return self.oracle.evaluated

    @property
    def simulated(self) -> int:
        """Profiles simulated (not read from the cache)."""
        return self.oracle.simulated

    def regret(self, strategies: Sequence[np.ndarray]) -> float:
        """With ``check``: the regret in the whole game, built once here (not counted as cells); else NaN."""
        if not self.check:
            return math.nan
        from egta_core.building.builder import build_domain_metagame

        game = build_domain_metagame(self.domain, self.state, k=self.k, steps_per_role=self.steps_per_role)
        return float(game.regret(list(strategies)))


def _expected_costs(block: np.ndarray, player: int, others: Sequence[np.ndarray]) -> np.ndarray:
    """Player ``player``'s expected cost of each of its strategies in ``block`` (its axis whole, the others'
    axes their supports) against the others' probabilities ``others`` (in player order, ``player`` skipped)."""
    values = block[..., player]
    axis = 0
    for j in range(values.ndim):
        if j == player:
            axis += 1
            continue
        values = np.tensordot(values, others[j if j < player else j - 1], axes=([axis], [0]))
    return values


def double_oracle(
    game: MetaGame | CountingTable | DomainTable,
    *,
    epsilon: float,
    solver: Any = None,
    starts: Sequence[Sequence[int]] | None = None,
    max_iterations: int = 100,
    max_cells: int | None = None,
    time_limit: float | None = None,
    tie: float = 1e-12,
    seed: int = 0,
    log=None,
    confidence: float = 0.95,
    evaluation_solver: Any = None,
) -> ExplorationRun:
    """Run the loop of the module docstring on the complete ``game``.

    Parameters
    ----------
    game : MetaGame or DomainTable
        A complete game (costs, lower is better), read as a :class:`CountingTable`; or a
        :class:`DomainTable`, simulated as the loop reads it.
    epsilon : float
        The certified stop: every player's gain at most this (in cost units).
    solver : Solver, optional
        The meta-solver for the restricted games (default: ``pure-or-least-regret`` where the
        restricted game has a pure equilibrium, else ``lemke-howson`` for two players and
        ``replicator-dynamics`` beyond — the planner's own choice, :func:`default_meta_solver`).
    starts : sequence of sequence of int, optional
        Each player's first population (default: its first strategy).
    max_iterations, max_cells, time_limit
        Budgets: iterations, distinct cells read, seconds.
    tie : float
        A best response within ``tie`` (relative to the table's cost range) of a population strategy is
        not new.
    seed : int
        Passed to the meta-solver (the loop itself draws nothing).
    log : file, optional
        A progress line per iteration.
    confidence : float
        A sampled game: the confidence of the sampling bound behind ``noise`` and ``converged``.
    evaluation_solver : Solver, optional
        A second solver for the final restricted game, reported beside the loop's answer
        (:attr:`ExplorationRun.evaluation`): evaluating with the solver that drove the exploration can
        mislead, so the answer that is reported may come from another.
    """
    from egta_core.planning.selection import select_equilibrium
    from egta_core.solving.running import run_solver

    if not (math.isfinite(epsilon) and epsilon >= 0):
        raise EgtaError(f"epsilon must be a number >= 0, got {epsilon!r}")
    if max_iterations < 1:
        raise EgtaError(f"max_iterations must be at least 1, got {max_iterations}")
    table = CountingTable(game) if isinstance(game, MetaGame) else game
    shape = table.shape
    n = len(shape)
    total = int(np.prod(shape))
    populations = [list(dict.fromkeys(int(s) for s in start)) for start in starts] if starts else [[0]] * n
    populations = [list(p) for p in populations]
    if len(populations) != n:
        raise EgtaError(f"--start needs one population per player ({n}), got {len(populations)}")
    for i, pop in enumerate(populations):
        bad = [s for s in pop if not 0 <= s < shape[i]]
        if not pop or bad:
            raise EgtaError(f"player {table.players[i]!r}: start strategies must be in 0..{shape[i] - 1}, got {pop}")
    band = 0.0
    if isinstance(game, MetaGame) and game.samples is not None:
        from egta_core.games.samples import hoeffding_epsilon

        band = 2.0 * hoeffding_epsilon(game, confidence=confidence)
    begin = time.perf_counter()
    history: list[ExploreStep] = []
    stop = "iterations"  # unless the loop ends otherwise
    strategies: list[np.ndarray] = []
    solved: list[list[int]] = []  # the populations of the last restricted game solved
    for iteration in range(1, max_iterations + 1):
        solved = [list(p) for p in populations]
        restricted = MetaGame(table.block(populations))
        meta = solver if solver is not None else default_meta_solver(restricted)
        chosen = select_equilibrium(run_solver(meta, restricted, seed=seed, bootstrap=0))
        strategies = []
        for i, pop in enumerate(populations):
            full = np.zeros(shape[i])
            full[pop] = chosen.strategies[i]
            strategies.append(full)
        gains: list[float] = []
        added: list[tuple[int, ...]] = []
        for i in range(n):
            supports = [np.flatnonzero(strategies[j] > 0) for j in range(n)]
            indices = [np.arange(shape[i]) if j == i else supports[j] for j in range(n)]
            block = table.block(indices)
            others = [strategies[j][supports[j]] for j in range(n) if j != i]
            values = _expected_costs(block, i, others)
            own = float(values @ strategies[i])
            best = float(values.min())
            gains.append(max(own - best, 0.0))
            near = np.flatnonzero(values <= best + tie * table.scale)
            known = any(s in populations[i] for s in near) or own - best <= epsilon
            added.append(() if known else (int(near[0]),))
        step = ExploreStep(
            iteration,
            tuple(len(p) for p in populations),
            tuple(added),
            tuple(gains),
            table.cells,
            time.perf_counter() - begin,
            float(chosen.regret),
        )
        history.append(step)
        if log is not None:
            print(
                f"iteration {iteration}: population {'/'.join(str(len(p)) for p in populations)}, largest gain "
                f"{max(gains):.6g}, {table.cells} of {total} cells ({step.seconds:.2f} s)",
                file=log,
                flush=True,
            )
        if max(gains) + band <= epsilon:
            stop = "converged"
            break
        if max(gains) <= epsilon + band:
            stop = "noise"
            break
        if not any(added):
            stop = "stalled"
            break
        for i, new in enumerate(added):
            populations[i].extend(new)
        if max_cells is not None and table.cells >= max_cells:
            stop = "cells"
            break
        if time_limit is not None and time.perf_counter() - begin >= time_limit:
            stop = "time"
            break
    # after a budget stop the populations may have grown past the last solve: the answer stays the last
    # solved restricted equilibrium, whose gains the history's last row holds
    evaluation = None
    if evaluation_solver is not None:
        answer = select_equilibrium(
            run_solver(evaluation_solver, MetaGame(table.block(solved)), seed=seed, bootstrap=0)
        )
        mixed = []
        for i, pop in enumerate(solved):
            full = np.zeros(shape[i])
            full[pop] = answer.strategies[i]
            mixed.append(full)
        evaluation = {
            "solver": getattr(evaluation_solver, "name", type(evaluation_solver).__name__),
            "strategies": mixed,
            "regret": table.regret(mixed),
        }
    return ExplorationRun(
        populations=[sorted(p) for p in populations],
        strategies=strategies,
        stop=stop,
        epsilon=float(epsilon),
        cells=table.cells,
        total_cells=total,
        regret=table.regret(strategies),
        history=history,
        noise_bound=band / 2,
        evaluation=evaluation,
    )


def default_meta_solver(restricted: MetaGame) -> Any:
    """The meta-solver when none is given: pure equilibria where the restricted game has one, else an
    exact mixed solver for two players (``lemke-howson``), replicator dynamics beyond."""
    from egta_core.api import default_host

    host = default_host()
    if restricted.pure_equilibria():
        return host.solver("pure-or-least-regret")
    if restricted.num_players == 2:
        return host.solver("lemke-howson")
    return host.solver("replicator-dynamics")
