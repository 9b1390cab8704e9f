"""Fictitious play and regret matching (N players, several seeded starts).

Both are learning dynamics whose *time average* approaches equilibrium; each start
reports whichever of its average and its current play has the lower regret, so a
run that has locked into a pure equilibrium reports it exactly.

Fictitious play (Brown, 1951): every player best-responds, simultaneously, to the
empirical mix of the others' past play; ties go to the lowest index.

Regret matching (Hart & Mas-Colell, 2000): every player plays each strategy with
probability proportional to its positive cumulative regret (uniform when none is
positive); the average play converges to a coarse correlated equilibrium, and in
many games to a Nash equilibrium.
"""

from __future__ import annotations

import numpy as np

from egta_core.games.metagame import MetaGame, deviation_costs
from egta_core.games.role_symmetric import RoleSymmetricGame
from egta_core.solving.iterative import IterativeSolver, batch_regrets


def _one_hot_argmin(values: np.ndarray) -> np.ndarray:
    out = np.zeros_like(values)
    out[np.arange(values.shape[0]), np.argmin(values, axis=1)] = 1.0
    return out


def _lower_regret(costs: np.ndarray, first: list[np.ndarray], second: list[np.ndarray]) -> list[np.ndarray]:
    take_second = batch_regrets(costs, second) < batch_regrets(costs, first)
    return [np.where(take_second[:, None], b, a) for a, b in zip(first, second, strict=True)]


class FictitiousPlay(IterativeSolver):
    """Simultaneous fictitious play from several seeded starts (N players)."""

    name = "fictitious-play"
    summary = "simultaneous fictitious play from seeded random starts (N players)"

    def start(self, game: MetaGame | RoleSymmetricGame, rng: np.random.Generator):
        """Beliefs start at the seeded initial mixes, with weight one."""
        costs = np.ascontiguousarray(game.costs)
        beliefs = self.initial_profiles(game, rng)
        return costs, beliefs, beliefs, 1

    def step(self, game: MetaGame | RoleSymmetricGame, state, iteration: int):
        """Each player best-responds to the others' empirical mix; the mix absorbs the play."""
        costs, beliefs, _, count = state
        play = [_one_hot_argmin(d) for d in deviation_costs(costs, beliefs)]
        count += 1
        beliefs = [b + (p - b) / count for b, p in zip(beliefs, play, strict=True)]
        return costs, beliefs, play, count

    def current(self, state):
        """Per start, the empirical mix or the last play, whichever has the lower regret."""
        costs, beliefs, play, _ = state
        return _lower_regret(costs, beliefs, play)


class RegretMatching(IterativeSolver):
    """Regret matching from several seeded starts (N players)."""

    name = "regret-matching"
    summary = "regret matching, average play from seeded random starts (N players)"
    default_stall_iterations = 10**9  # its average improves like 1/sqrt(t): slow but steady, never "stalled"

    def start(self, game: MetaGame | RoleSymmetricGame, rng: np.random.Generator):
        """Cumulative regrets start at zero; the first play is the seeded initial mix."""
        costs = np.ascontiguousarray(game.costs)
        play = self.initial_profiles(game, rng)
        cumulative = [np.zeros_like(p) for p in play]
        return costs, cumulative, [p.copy() for p in play], play, 1

    def step(self, game: MetaGame | RoleSymmetricGame, state, iteration: int):
        """Accumulate regrets against the current play and play proportionally to them."""
        costs, cumulative, average, play, count = state
        deviations = deviation_costs(costs, play)
        updated = []
        for total, d, p in zip(cumulative, deviations, play, strict=True):
            expected = np.einsum("rs,rs->r", d, p)[:, None]
            updated.append(total + (expected - d))  # regret of not having played s
        play = []
        for total in updated:
            positive = np.maximum(total, 0.0)
            sums = positive.sum(axis=1, keepdims=True)
            uniform = np.full_like(positive, 1.0 / positive.shape[1])
            play.append(np.where(sums > 0, positive / np.where(sums > 0, sums, 1.0), uniform))
        count += 1
        average = [a + (p - a) / count for a, p in zip(average, play, strict=True)]
        return costs, updated, average, play, count

    def current(self, state):
        """Per start, the average play or the current play, whichever has the lower regret."""
        costs, _, average, play, _ = state
        return _lower_regret(costs, average, play)
