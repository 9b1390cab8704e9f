"""Discrete-time replicator dynamics (N players, several seeded starts).

The paper solves its meta-games with replicator dynamics. Each player's payoffs are
``max(cost_i) - cost_i`` rescaled to ``[margin, 1 + margin]`` (a per-player shift
and scale, which leaves every equilibrium unchanged and keeps all payoffs
positive, so the update never leaves the simplex — the failure the peers showed
when fed negated costs). One step, for every player ``i`` at once:

    x_i(s) <- x_i(s) * u_i(s, x_-i) / sum_t x_i(t) u_i(t, x_-i)

(Taylor & Jonker's discrete replicator equation), applied simultaneously to all
players and to all ``starts`` random starts as one batch. Starts: the uniform
profile and seeded Dirichlet draws.

On a role-symmetric game (:class:`~egta_core.games.role_symmetric.RoleSymmetricGame`) the same update runs
on role mixtures: ``u_r(s, x)`` is the rescaled payoff of one player of role ``r`` deviating
to ``s`` while everyone else plays ``x`` (each role's costs rescaled to ``[margin, 1 +
margin]``, so the update sees exactly what it sees on the game's full normal form restricted
to symmetric profiles).
"""

from __future__ import annotations

import numpy as np

from egta_core.games.convention import positive_payoffs
from egta_core.games.metagame import MetaGame, deviation_costs
from egta_core.games.role_symmetric import RoleSymmetricGame
from egta_core.solving.contract import SolverOutput
from egta_core.solving.iterative import IterativeSolver


class ReplicatorDynamics(IterativeSolver):
    """Discrete-time replicator dynamics from several seeded starts (N players).

    Parameters
    ----------
    margin : float
        Smallest payoff after rescaling; smaller is faster and more aggressive.
    floor : float
        Probabilities are kept at least this large before renormalising, so a
        strategy driven to zero by rounding can come back.
    max_iterations, tolerance, starts, check_every
        See :class:`egta_core.solving.iterative.IterativeSolver`.
    """

    name = "replicator-dynamics"
    summary = "discrete-time replicator dynamics from seeded random starts (N players, the paper's solver)"

    def __init__(self, *, margin: float = 0.05, floor: float = 0.0, **loop) -> None:
        super().__init__(**loop)
        if margin <= 0:
            raise ValueError("margin must be positive")
        self.margin = margin
        self.floor = floor

    def solve_role_symmetric(self, game: RoleSymmetricGame, *, seed: int, deadline: float | None) -> SolverOutput:
        """Replicator dynamics on role mixtures (every player of a role plays the role's mixture)."""
        return self.solve(game, seed=seed, deadline=deadline)

    def start(self, game: MetaGame | RoleSymmetricGame, rng: np.random.Generator):
        """Scaled positive payoffs (as negative 'costs' for the shared kernel) and initial mixes."""
        if isinstance(game, RoleSymmetricGame):
            bounds = []
            for r in range(game.num_roles):
                costs = game.costs[:, game.role_slice(r)]
                high, low = float(np.nanmax(costs)), float(np.nanmin(costs))
                bounds.append((high, high - low if high > low else 1.0))
            return (game, bounds), self.initial_profiles(game, rng)
        payoffs = positive_payoffs(game.costs, margin=0.0)
        spans = payoffs.max(axis=tuple(range(game.num_players)), keepdims=True)
        spans[spans == 0] = 1.0
        scaled = payoffs / spans + self.margin
        # deviation_costs contracts any tensor; feed it payoffs, read "costs" as payoffs.
        return np.ascontiguousarray(scaled), self.initial_profiles(game, rng)

    def step(self, game: MetaGame | RoleSymmetricGame, state, iteration: int):
        """One simultaneous replicator update of every player and start."""
        payoffs, mixes = state
        if isinstance(payoffs, tuple):  # a role-symmetric game and each role's (highest cost, cost range)
            rs_game, bounds = payoffs
            deviations = rs_game.deviation_costs_batch(mixes)
            fitness = [(high - d) / span + self.margin for d, (high, span) in zip(deviations, bounds, strict=True)]
        else:
            fitness = deviation_costs(payoffs, mixes)
        updated = []
        for mix, fit in zip(mixes, fitness, strict=True):
            weights = mix * fit
            if self.floor:
                np.maximum(weights, self.floor, out=weights)
            weights /= weights.sum(axis=1, keepdims=True)
            updated.append(weights)
        return payoffs, updated

    def current(self, state):
        """The current mixes of every start."""
        return state[1]
