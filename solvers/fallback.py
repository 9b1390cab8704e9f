"""Fast planning solvers: every pure equilibrium if there is one, else a fallback.

``pure-then-replicator`` falls back to replicator dynamics; ``pure-or-least-regret`` (the
planner's default) to the pure profiles of least regret, so that its answer depends on the
game alone — never on a seed — and is always one pure profile every robot can take.

For planners that must decide in a millisecond. Pure-strategy enumeration is exact and
takes ~20 µs on an 8x8 game; when the game has a pure equilibrium it returns *all* of
them, so the planner's selection rule chooses among the complete set, independent of
any seed. Only a game without a pure equilibrium pays for replicator dynamics.
"""

from __future__ import annotations

import numpy as np

from egta_core.games.metagame import DEFAULT_TOLERANCE, MetaGame
from egta_core.plugins.options import check_options
from egta_core.solving.contract import SolverOutput

from .pure_equilibria import PureEquilibria
from .replicator_dynamics import ReplicatorDynamics


class PureThenReplicator:
    """All pure equilibria when any exist; otherwise replicator dynamics (N players)."""

    name = "pure-then-replicator"
    summary = "every pure equilibrium if the game has one, else replicator dynamics (N players; fast planning)"
    requirement = "any complete game"
    checks_deadline = True

    def __init__(self, **replicator_parameters) -> None:
        self.pure = PureEquilibria()
        check_options("solver", self.name, ReplicatorDynamics, replicator_parameters)  # it passes them on
        self.replicator = ReplicatorDynamics(**replicator_parameters)

    def supports(self, game: MetaGame) -> bool:
        """Applies to every complete game."""
        return True

    def solve(self, game: MetaGame, *, seed: int = 0, deadline: float | None = None) -> SolverOutput:
        """Pure equilibria, or replicator dynamics' answer with a note saying so."""
        output = self.pure.solve(game, seed=seed, deadline=deadline)
        if not output.is_empty:
            return output
        fallback = self.replicator.solve(game, seed=seed, deadline=deadline)
        fallback.notes.insert(0, "no pure equilibrium: replicator dynamics was used")
        return fallback


class PureThenExact:
    """All pure equilibria when any exist; otherwise one exact equilibrium (Lemke–Howson or support search).

    A 2-player game without a pure equilibrium gets Lemke–Howson from label 0 — exact (regret
    ~1e-15 of the cost range) and deterministic, in microseconds; with more players
    ``support-search`` runs (small supports solved in closed form, exact; replicator-newton where
    no small support holds an equilibrium).
    """

    name = "pure-then-exact"
    summary = "every pure equilibrium if the game has one, else Lemke-Howson (2 players) or support search (3+)"
    requirement = "any complete game"
    checks_deadline = True

    def __init__(self, **fallback_parameters) -> None:
        from .lemke_howson import LemkeHowson
        from .support_search import SupportSearch

        self.pure = PureEquilibria()
        self.exact = LemkeHowson()
        self.search = SupportSearch(**fallback_parameters)

    def supports(self, game: MetaGame) -> bool:
        """Applies to every complete game."""
        return True

    def prepare(self) -> None:
        """Load the compiled pivoting loop before the timed call."""
        self.exact.prepare()

    def solve(self, game: MetaGame, *, seed: int = 0, deadline: float | None = None) -> SolverOutput:
        """Pure equilibria, or the fallback's answer with a note saying which ran."""
        output = self.pure.solve(game, seed=seed, deadline=deadline)
        if not output.is_empty or game.num_players == 1:
            return output
        if self.exact.supports(game):
            fallback = self.exact.solve(game, seed=seed, deadline=deadline)
            fallback.notes.insert(0, "no pure equilibrium: Lemke-Howson was used")
        else:
            fallback = self.search.solve(game, seed=seed, deadline=deadline)
            fallback.notes.insert(0, "no pure equilibrium: support search was used")
        return fallback


def pure_regrets(costs: np.ndarray) -> np.ndarray:
    """Each pure profile's regret: the most any player saves by deviating alone, shape ``costs.shape[:-1]``."""
    regret = np.zeros(costs.shape[:-1])
    for i in range(costs.ndim - 1):
        own = costs[..., i]
        np.maximum(regret, own - own.min(axis=i, keepdims=True), out=regret)
    return regret


class PureOrLeastRegret:
    """All pure equilibria when any exist; otherwise the pure profiles of least regret (N players).

    A game without a pure equilibrium still gets a *pure* answer: every profile whose
    regret is within ``tolerance`` (relative to the cost range) of the least, in row-major
    order — an ε-equilibrium with the smallest ε any pure profile has, reported as not
    converged with ε in a note. No random number is drawn, so robots that build the same
    game select the same profile whatever their seeds, and never have to draw roles from
    a mixed strategy.
    """

    name = "pure-or-least-regret"
    summary = "every pure equilibrium, else the pure profiles of least regret (N players; seed-free planning)"
    requirement = "any complete game"
    checks_deadline = True

    def __init__(self, *, tolerance: float = DEFAULT_TOLERANCE) -> None:
        self.pure = PureEquilibria(tolerance=tolerance)
        self.tolerance = tolerance

    def supports(self, game: MetaGame) -> bool:
        """Applies to every complete game."""
        return True

    def solve(self, game: MetaGame, *, seed: int = 0, deadline: float | None = None) -> SolverOutput:
        """Pure equilibria, or the least-regret pure profiles with a note giving their regret (``seed`` unused)."""
        output = self.pure.solve(game, seed=seed, deadline=deadline)
        if not output.is_empty:
            return output
        regret = pure_regrets(game.costs)
        least = float(regret.min())
        found = np.nonzero(regret <= least + self.tolerance * game.cost_scale)
        note = (
            f"no pure equilibrium: {len(found[0])} pure profile(s) of least regret {least:.4g} "
            f"({least / game.cost_scale:.2%} of the cost range), an epsilon-equilibrium"
        )
        return SolverOutput([], converged=False, notes=[note], pure=np.stack(found, axis=1))
