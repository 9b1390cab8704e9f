"""One wrapper for every iterative solver: iterations, tolerance, time limit, seed.

An iterative solver subclasses :class:`IterativeSolver` and writes only its update
rule: :meth:`~IterativeSolver.start` builds the initial state from a seeded
generator, :meth:`~IterativeSolver.step` advances it, and
:meth:`~IterativeSolver.current` reads the current profiles (a *batch* of ``R``
profiles, one per random start). The wrapper owns the loop: it checks regret every
``check_every`` iterations, stops when every start's regret is at most
``tolerance``, at ``max_iterations`` or at the deadline, and reports the converged
profiles, or the single best one with ``converged=False``. Each start's reported
point is the lowest-regret point it visited at a check, since dynamics may pass
near an equilibrium and drift away (discrete replicator dynamics spirals out of
rock-paper-scissors' uniform equilibrium). Once one start has
converged (at iteration ``t``), the others get until iteration ``patience * t`` (at
least ``t + 256``) to follow, so a start that cycles does not hold the rest to
``max_iterations``; and when no start has lowered the best regret by 1 % for
``stall_iterations`` iterations (4000), the run stops as not converged.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from egta_core.games.metagame import MetaGame, deviation_costs
from egta_core.games.protocol import is_role_symmetric
from egta_core.games.role_symmetric import RoleSymmetricGame
from egta_core.solving.contract import SolverOutput


def batch_regrets(costs: np.ndarray, batch: list[np.ndarray]) -> np.ndarray:
    """Regret of each profile in a batch; ``batch[i]`` has shape ``(R, |S_i|)``; returns ``(R,)``."""
    return _regrets(deviation_costs(costs, batch), batch)


def _regrets(deviations: list[np.ndarray], batch: list[np.ndarray]) -> np.ndarray:
    regrets = [np.einsum("rs,rs->r", d, m) - d.min(axis=1) for d, m in zip(deviations, batch, strict=True)]
    return np.max(regrets, axis=0)


def batch_deviations(game: MetaGame | RoleSymmetricGame) -> Callable[[list[np.ndarray]], list[np.ndarray]]:
    """The batched deviation-cost function of either kind of game (entry ``i``: shape ``(R, |S_i|)``).

    For a :class:`~egta_core.games.role_symmetric.RoleSymmetricGame` the entries are roles and the profiles
    role mixtures.
    """
    if is_role_symmetric(game):
        return game.deviation_costs_batch
    costs = np.ascontiguousarray(game.costs)
    return lambda batch: deviation_costs(costs, batch)


#: The most starts an iterative solver runs side by side (each holds one profile per player: memory grows with it).
MAX_STARTS = 100_000


def whole_option(name: str, value: object, minimum: int, maximum: int | None = None) -> int:
    """``value`` as an int in ``[minimum, maximum]``; a ``ValueError`` naming the option otherwise."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise ValueError(f"{name} must be a whole number, got {value!r}")
    if value < minimum or (maximum is not None and value > maximum):
        bound = f"at least {minimum}" if maximum is None else f"between {minimum} and {maximum:,}"
        raise ValueError(f"{name} must be {bound}, got {value!r}")
    return int(value)


def number_option(name: str, value: object, *, strictly: bool) -> float:
    """``value`` as a finite float ``> 0`` (``strictly``) or ``>= 0``; a ``ValueError`` naming the option otherwise."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer):
        raise ValueError(f"{name} must be a number, got {value!r}")
    if not math.isfinite(value) or value < 0 or (strictly and value == 0):
        raise ValueError(f"{name} must be a finite number {'> 0' if strictly else '>= 0'}, got {value!r}")
    return float(value)


def flag_option(name: str, value: object) -> bool:
    """``value`` as a bool (``True``/``False`` only: ``"maybe"`` or ``1`` is a ``ValueError`` naming the option)."""
    if not isinstance(value, bool | np.bool_):
        raise ValueError(f"{name} must be true or false, got {value!r}")
    return bool(value)


class IterativeSolver:
    """Base class of iterative solvers.

    Parameters
    ----------
    max_iterations : int
        Upper bound on update steps.
    tolerance : float
        Stop once each start's regret is at most this times the game's cost range.
    starts : int
        Number of random starts run side by side (the first is uniform).
    check_every : int
        Iterations between convergence checks.
    uniform_start : bool
        Whether the first start is the uniform profile (default). ``False``: every start
        is drawn from the seed, so ``starts=1, uniform_start=False`` is the paper's plain
        dynamics from one random start.
    """

    name = "iterative"
    summary = ""
    #: Iterations without a 1 % better regret after which a run counts as stalled.
    default_stall_iterations = 4000
    requirement = "any complete game"
    checks_deadline = True

    def __init__(
        self,
        *,
        max_iterations: int = 20000,
        tolerance: float = 1e-7,
        starts: int = 8,
        check_every: int = 16,
        patience: float = 2.0,
        stall_iterations: int | None = None,
        uniform_start: bool = True,
    ) -> None:
        self.max_iterations = whole_option("max_iterations", max_iterations, 1)
        self.tolerance = number_option("tolerance", tolerance, strictly=False)
        self.starts = whole_option("starts", starts, 1, MAX_STARTS)
        self.check_every = whole_option("check_every", check_every, 1)
        self.patience = number_option("patience", patience, strictly=True)
        stall = self.default_stall_iterations if stall_iterations is None else stall_iterations
        self.stall_iterations = whole_option("stall_iterations", stall, 1)
        self.uniform_start = flag_option("uniform_start", uniform_start)

    def supports(self, game: MetaGame) -> bool:
        """Iterative dynamics apply to any complete game with any number of players."""
        return True

    # -- to be written by subclasses -------------------------------------------------
    def start(self, game: MetaGame | RoleSymmetricGame, rng: np.random.Generator) -> Any:
        """The initial state for ``self.starts`` starts."""
        raise NotImplementedError

    def step(self, game: MetaGame | RoleSymmetricGame, state: Any, iteration: int) -> Any:
        """One update of every start."""
        raise NotImplementedError

    def current(self, state: Any) -> list[np.ndarray]:
        """Current profiles: entry ``i`` of shape ``(R, |S_i|)``."""
        raise NotImplementedError

    # -- the loop ---------------------------------------------------------------------
    def initial_profiles(self, game: MetaGame | RoleSymmetricGame, rng: np.random.Generator) -> list[np.ndarray]:
        """``starts`` seeded initial profiles: Dirichlet(1) draws, the first uniform if ``uniform_start``."""
        batch = []
        for size in game.shape:
            mixes = rng.dirichlet(np.ones(size), size=self.starts)
            if self.uniform_start:
                mixes[0] = 1.0 / size
            batch.append(mixes)
        return batch

    def solve(self, game: MetaGame | RoleSymmetricGame, *, seed: int, deadline: float | None) -> SolverOutput:
        """Run the dynamics; see the module docstring (a role-symmetric game: on role mixtures)."""
        game.require_complete(f"solver {self.name!r}")
        rng = np.random.default_rng(seed)
        deviate = batch_deviations(game)
        target = self.tolerance * game.cost_scale  # regret target, relative to the cost range
        state = self.start(game, rng)
        # Each start's best point so far: dynamics may pass close to an equilibrium and leave it.
        profiles = [p.copy() for p in self.current(state)]
        regrets = _regrets(deviate(profiles), profiles)
        iteration = 0
        stopped_by_clock = stalled = False
        limit = self.max_iterations
        best, best_at = regrets.min(), 0
        while iteration < limit and regrets.max() > target:
            for _ in range(min(self.check_every, limit - iteration)):
                state = self.step(game, state, iteration)
                iteration += 1
            now = self.current(state)
            now_regrets = _regrets(deviate(now), now)
            better = now_regrets < regrets
            if better.any():
                regrets = np.where(better, now_regrets, regrets)
                profiles = [np.where(better[:, None], n, p) for n, p in zip(now, profiles, strict=True)]
            if limit == self.max_iterations and regrets.min() <= target:
                limit = min(self.max_iterations, max(int(self.patience * iteration), iteration + 256))
            if regrets.min() < 0.99 * best:
                best, best_at = regrets.min(), iteration
            elif regrets.min() > target and iteration - best_at >= self.stall_iterations:
                stalled = True  # no start has improved its best regret by 1 % for a while
                break
            if deadline is not None and time.monotonic() > deadline:
                stopped_by_clock = True
                break
        done = np.flatnonzero(regrets <= target)
        notes = []
        if done.size:
            chosen = done
            if done.size < self.starts:
                notes.append(f"{done.size} of {self.starts} starts converged")
        else:
            chosen = np.array([int(np.argmin(regrets))])
            reason = "time limit" if stopped_by_clock else f"{iteration} iterations"
            if stalled:
                reason += f" (stopped: no 1 % improvement in the last {self.stall_iterations})"
            notes.append(f"did not converge within the {reason}; best regret {regrets.min():.3g} > {target:.3g}")
        output = [[profiles[i][r].copy() for i in range(len(game.shape))] for r in chosen]
        return SolverOutput(output, converged=bool(done.size), notes=notes)
