"""Best-response dynamics: players switch, one at a time, to a best response."""

import time

import numpy as np

from egta_core import SolverOutput


class BestResponseDynamics:
    """Round-robin best responses from a seeded pure profile until no player wants to move.

    Parameters
    ----------
    max_sweeps : int
        Rounds of one best-response step per player.
    tolerance : float
        A switch must lower the player's cost by more than this.
    """

    name = "best-response-dynamics"
    summary = "round-robin best responses from a seeded pure profile (N players; pure equilibria only)"
    requirement = "any complete game"
    checks_deadline = True

    def __init__(self, *, max_sweeps: int = 100, tolerance: float = 1e-9) -> None:
        self.max_sweeps = max_sweeps
        self.tolerance = tolerance

    def supports(self, game):
        """Any complete game."""
        return True

    def solve(self, game, *, seed, deadline):
        """A pure equilibrium if the dynamics reach one, else the last profile (not converged)."""
        game.require_complete(f"solver {self.name!r}")
        rng = np.random.default_rng(seed)
        profile = [int(rng.integers(n)) for n in game.shape]
        converged = False
        for _ in range(self.max_sweeps):
            moved = False
            for player in range(game.num_players):
                costs = game.deviation_costs(tuple(profile))[player]
                best = int(np.argmin(costs))
                if costs[best] < costs[profile[player]] - self.tolerance:
                    profile[player] = best
                    moved = True
            if not moved:
                converged = True
                break
            if deadline is not None and time.monotonic() > deadline:
                break
        notes = [] if converged else [f"no pure equilibrium reached in {self.max_sweeps} sweeps"]
        pure = [np.eye(n)[s] for n, s in zip(game.shape, profile, strict=True)]
        return SolverOutput([pure], converged=converged, notes=notes)
