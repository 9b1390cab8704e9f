"""The exploration loop — double oracle for two players, PSRO with any meta-solver beyond — on any table.

Each iteration: the **restricted game** (every player, or every role of a role-symmetric game, limited
to its population) is solved by the meta-solver (any solver; the answer every robot of the planner
would select, :func:`~egta_core.planning.selection.select_equilibrium`: pure before mixed, least social
cost, smallest profile — no seed enters); each player's **oracle** proposes a best response to the
others' restricted equilibrium (the default, :class:`~egta_core.exploring.oracles.ExhaustiveOracle`,
searches *all* its strategies, reading only the cells ``(s_i, profile of the others' supports)``); the
proposal's **gain** — the player's expected cost in the restricted equilibrium minus the proposal's —
is measured through the table (the simulator), whatever the oracle computed. A proposal already in the
population adds nothing (ties go to the population: at gain 0 an argmax is not a new strategy).

It stops, and says why, when

- ``converged``: every player's gain is at most ``epsilon`` — with an exhaustive oracle a certificate:
  the restricted equilibrium, extended with zeros, is an ``epsilon``-equilibrium of the whole game
  (each gain was measured against every strategy of the table); with a local oracle (``parametric``)
  only against what it found (:attr:`ExplorationRun.certified` says which);
- ``noise`` (a sampled game): every gain is at most ``epsilon + 2 b`` but not at most
  ``epsilon - 2 b``, ``b`` the bound on every mean cost's sampling error
  (:func:`~egta_core.games.samples.hoeffding_epsilon`, which holds with the run's confidence): the
  samples cannot tell whether a gain is within ``epsilon``, so the loop stops *without* a certificate
  (sample the cells more, or raise ``epsilon``). On a sampled game ``converged`` needs every gain
  ``+ 2 b <= epsilon``: a gain measured on means is off by at most ``2 b``;
- ``stalled``: some gain exceeds ``epsilon`` but every best response is already in its population
  (the meta-solver's answer is only approximate; its regret in the restricted game is then the gap);
- ``iterations``, ``cells`` or ``time``: a budget ran out before either.

The answer's regret in the largest game the table can evaluate is reported too
(:attr:`ExplorationRun.regret`): the whole table of a game file — the checking mode's privilege, not
counted as cells —, the whole domain game with ``check``, every strategy added so far on a function table.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from egta_core.errors import EgtaError
from egta_core.exploring.contract import BestResponseOracle, ExplorableTable
from egta_core.exploring.oracles import ExhaustiveOracle
from egta_core.exploring.tables import CountingTable, RoleSymmetricTable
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
    #: the oracle's name, and whether it searched every strategy (only then is ``converged`` a certificate)
    oracle: str = "exhaustive"
    exhaustive: bool = True

    @property
    def iterations(self) -> int:
        """Iterations run."""
        return len(self.history)

    @property
    def certified(self) -> bool:
        """Whether the stop certifies an ``epsilon``-equilibrium of the whole game (an exhaustive oracle's
        ``converged``; a local oracle's ``converged`` holds only against what it searched)."""
        return self.stop == "converged" and self.exhaustive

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
            "oracle": self.oracle,
            "oracle_exhaustive": self.exhaustive,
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


def double_oracle(
    game: MetaGame | Any,
    *,
    epsilon: float,
    solver: Any = None,
    oracle: BestResponseOracle | None = None,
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
    """Run the loop of the module docstring on ``game``.

    Parameters
    ----------
    game : MetaGame, RoleSymmetricGame or ExplorableTable
        A complete game (costs, lower is better), read as a :class:`CountingTable` (a role-symmetric one
        as a :class:`RoleSymmetricTable`: one population per role); or any table
        (:class:`DomainTable`, simulated as the loop reads it; :class:`FunctionTable`, an open strategy set).
    epsilon : float
        The certified stop: every player's gain at most this (in cost units).
    solver : Solver, optional
        The meta-solver for the restricted games (default: ``pure-or-least-regret`` where the
        restricted game has a pure equilibrium, else ``lemke-howson`` for two players and
        ``support-search`` beyond — :func:`default_meta_solver`).
    oracle : BestResponseOracle, optional
        Proposes each player's next strategy (default: :class:`ExhaustiveOracle`, every strategy of the
        table). Its proposal's gain is measured through the table; a stop certifies an equilibrium of the
        whole game only with an exhaustive oracle.
    starts : sequence of sequence of int, optional
        Each player's first population (default: its first strategy).
    max_iterations, max_cells, time_limit
        Budgets: iterations, distinct cells read, seconds.
    tie : float
        The default oracle's tie: a best response within ``tie`` (relative to the table's cost range) of a
        population strategy is not new.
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
    from egta_core.games.role_symmetric import RoleSymmetricGame
    from egta_core.planning.selection import select_equilibrium
    from egta_core.solving.running import run_solver

    if not (math.isfinite(epsilon) and epsilon >= 0):
        raise EgtaError(f"epsilon must be a number >= 0, got {epsilon!r}")
    if max_iterations < 1:
        raise EgtaError(f"max_iterations must be at least 1, got {max_iterations}")
    table: ExplorableTable
    if isinstance(game, MetaGame):
        table = CountingTable(game, confidence=confidence)
    elif isinstance(game, RoleSymmetricGame):
        table = RoleSymmetricTable(game, confidence=confidence)
    elif isinstance(game, ExplorableTable):
        table = game
    else:
        raise EgtaError(
            f"cannot explore a {type(game).__name__}: give a MetaGame, a RoleSymmetricGame or an ExplorableTable "
            "(egta_core.exploring.contract)"
        )
    if oracle is None:
        oracle = ExhaustiveOracle(tie=tie)
    n = len(table.shape)
    populations = [list(dict.fromkeys(int(s) for s in start)) for start in starts] if starts else [[0]] * n
    populations = [list(p) for p in populations]
    if len(populations) != n:
        raise EgtaError(f"--start needs one population per player ({n}), got {len(populations)}")
    for i, pop in enumerate(populations):
        bad = [s for s in pop if not 0 <= s < table.shape[i]]
        if not pop or bad:
            raise EgtaError(
                f"player {table.players[i]!r}: start strategies must be in 0..{table.shape[i] - 1}, got {pop}"
            )
    begin = time.perf_counter()
    history: list[ExploreStep] = []
    stop = "iterations"  # unless the loop ends otherwise
    strategies: list[np.ndarray] = []
    solved: list[list[int]] = []  # the populations of the last restricted game solved
    band = 0.0
    for iteration in range(1, max_iterations + 1):
        solved = [list(p) for p in populations]
        restricted = table.restricted(populations)
        meta = solver if solver is not None else default_meta_solver(restricted)
        chosen = select_equilibrium(run_solver(meta, restricted, seed=seed, bootstrap=0))
        strategies = _extended(chosen.strategies, populations, table.shape)
        gains: list[float] = []
        added: list[tuple[int, ...]] = []
        for i in range(n):
            pop = populations[i]
            own = float(table.values(i, strategies, pop) @ strategies[i][pop])
            proposal = oracle.best_response(table, i, strategies, list(pop))
            if proposal is None:
                gains.append(0.0)
                added.append(())
                continue
            proposal = int(proposal)
            if not 0 <= proposal < table.shape[i]:
                raise EgtaError(
                    f"oracle {getattr(oracle, 'name', type(oracle).__name__)!r} proposed strategy {proposal} for "
                    f"player {table.players[i]!r}, which has {table.shape[i]} (0..{table.shape[i] - 1})"
                )
            measured = float(table.values(i, strategies, [proposal])[0])  # through the table, not the oracle
            gain = max(own - measured, 0.0)
            gains.append(gain)
            added.append(() if proposal in pop or gain <= epsilon else (proposal,))
        band = 2.0 * table.noise_bound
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
                f"{max(gains):.6g}, {table.cells} cells ({step.seconds:.2f} s)",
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
    cells = table.cells
    total = int(table.total_cells)
    strategies = [np.pad(m, (0, size - len(m))) for m, size in zip(strategies, table.shape, strict=True)]
    evaluation = None
    if evaluation_solver is not None:
        answer = select_equilibrium(run_solver(evaluation_solver, table.restricted(solved), seed=seed, bootstrap=0))
        mixed = _extended(answer.strategies, solved, table.shape)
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
        cells=cells,
        total_cells=total,
        regret=table.regret(strategies),
        history=history,
        noise_bound=band / 2,
        evaluation=evaluation,
        oracle=getattr(oracle, "name", type(oracle).__name__),
        exhaustive=bool(getattr(oracle, "exhaustive", False)),
    )


def _extended(restricted: Sequence[np.ndarray], populations: Sequence[Sequence[int]], shape: Sequence[int]):
    """A restricted game's mixed profile as one of the whole game (zeros off the populations)."""
    mixed = []
    for probabilities, pop, size in zip(restricted, populations, shape, strict=True):
        full = np.zeros(size)
        full[list(pop)] = probabilities
        mixed.append(full)
    return mixed


def default_meta_solver(restricted: MetaGame) -> Any:
    """The meta-solver when none is given: pure equilibria where the restricted game has one, else an
    exact mixed solver for two players (``lemke-howson``), small-support search beyond (``support-search``:
    exact on supports of two strategies for up to three mixing players, else replicator dynamics refined by
    Newton's method). A role-symmetric restricted game: ``replicator-dynamics`` (its answers are role
    mixtures)."""
    from egta_core.api import default_host

    host = default_host()
    if not isinstance(restricted, MetaGame):
        # role-symmetric: a population is a role's mixture, which a pure count profile mixing a role's players
        # over strategies is not; replicator dynamics answers with role mixtures
        return host.solver("replicator-dynamics")
    if restricted.pure_equilibria():
        return host.solver("pure-or-least-regret")
    if restricted.num_players == 2:
        return host.solver("lemke-howson")
    return host.solver("support-search")
