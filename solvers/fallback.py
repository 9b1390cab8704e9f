"""``pure-then-replicator``: every pure equilibrium if there is one, else replicator dynamics.

For planners that must decide in a millisecond. Pure-strategy enumeration is exact and
takes ~20 µs on an 8x8 game; when the game has a pure equilibrium it returns *all* of
them, so the planner's selection rule chooses among the complete set, independent of
any seed. Only a game without a pure equilibrium pays for replicator dynamics.
"""

from __future__ import annotations

from egta_core.game import MetaGame
from egta_core.solver import SolverOutput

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
        self.replicator = ReplicatorDynamics(**replicator_parameters)

    def supports(self, game: MetaGame) -> bool:
        """Applies to every complete game."""
        return True

    def solve(self, game: MetaGame, *, seed: int = 0, deadline: float | None = None) -> SolverOutput:
        """Pure equilibria, or replicator dynamics' answer with a note saying so."""
        output = self.pure.solve(game, seed=seed, deadline=deadline)
        if output.profiles:
            return output
        fallback = self.replicator.solve(game, seed=seed, deadline=deadline)
        fallback.notes.insert(0, "no pure equilibrium: replicator dynamics was used")
        return fallback
