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
"""

from __future__ import annotations

import numpy as np

from egta_core.convention import positive_payoffs
from egta_core.game import MetaGame, deviation_costs
from egta_core.iterative import IterativeSolver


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
        See :class:`egta_core.iterative.IterativeSolver`.
    """

    name = "replicator-dynamics"
    summary = "discrete-time replicator dynamics from seeded random starts (N players, the paper's solver)"

    def __init__(self, *, margin: float = 0.05, floor: float = 0.0, **loop) -> None:
        super().__init__(**loop)
        if margin <= 0:
            raise ValueError("margin must be positive")
        self.margin = margin
        self.floor = floor

    def start(self, game: MetaGame, rng: np.random.Generator):
        """Scaled positive payoffs (as negative 'costs' for the shared kernel) and initial mixes."""
        payoffs = positive_payoffs(game.costs, margin=0.0)
        spans = payoffs.max(axis=tuple(range(game.num_players)), keepdims=True)
        spans[spans == 0] = 1.0
        scaled = payoffs / spans + self.margin
        # deviation_costs contracts any tensor; feed it payoffs, read "costs" as payoffs.
        return np.ascontiguousarray(scaled), self.initial_profiles(game, rng)

    def step(self, game: MetaGame, state, iteration: int):
        """One simultaneous replicator update of every player and start."""
        payoffs, mixes = state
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
