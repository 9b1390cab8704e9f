"""Pure-strategy equilibrium enumeration (N players, exact).

Checks every pure profile at once: a profile is an equilibrium when each player's
cost there is within ``tolerance`` of the lowest cost along that player's axis
(its best deviation). Vectorised over the whole cost tensor; no loop over profiles.

On a role-symmetric game it checks every count profile: no player of any role gains by
switching strategy (each answer is a count profile, as gameanalysis reports them).
"""

from __future__ import annotations

import numpy as np

from egta_core.games.metagame import DEFAULT_TOLERANCE, MetaGame, pure_equilibrium_indices
from egta_core.games.role_symmetric import RoleSymmetricGame
from egta_core.solving.contract import SolverOutput


class PureEquilibria:
    """Every pure-strategy Nash equilibrium (N players, exact)."""

    name = "pure-equilibria"
    summary = "every pure-strategy Nash equilibrium, by checking all profiles at once (N players, exact)"
    requirement = "any complete game"
    checks_deadline = True

    def __init__(self, *, tolerance: float = DEFAULT_TOLERANCE) -> None:
        self.tolerance = tolerance

    def supports(self, game: MetaGame) -> bool:
        """Applies to every complete game."""
        return True

    def solve(self, game: MetaGame, *, seed: int = 0, deadline: float | None = None) -> SolverOutput:
        """All pure equilibria, as rows of strategy indices (:attr:`SolverOutput.pure`; ``seed`` is unused)."""
        game.require_complete(f"solver {self.name!r}")
        found = pure_equilibrium_indices(game.costs, self.tolerance, scale=game.cost_scale)
        notes = [] if len(found[0]) else ["the game has no pure-strategy equilibrium"]
        return SolverOutput([], converged=True, notes=notes, pure=np.stack(found, axis=1))

    def solve_role_symmetric(
        self, game: RoleSymmetricGame, *, seed: int = 0, deadline: float | None = None
    ) -> SolverOutput:
        """Every pure equilibrium of a role-symmetric game, as count profiles (``seed`` is unused)."""
        found = game.pure_equilibria(self.tolerance)
        notes = [] if found else ["the game has no pure-strategy equilibrium"]
        return SolverOutput([], converged=True, notes=notes, count_profiles=found)
