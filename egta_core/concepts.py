"""Solution concepts a solver may declare, each with the measure its answers are judged by.

A solver computes Nash equilibria unless it says otherwise with a ``concept`` attribute
(:class:`~egta_core.contracts.SolutionConcept`). :func:`egta_core.solver.run_solver` then
decides ``converged`` by the concept's ``gap`` (≤ tolerance), and reports Nash regret for
every profile as well, so a quantal-response answer is neither mistaken for a Nash
equilibrium nor called "not converged" for failing to be one.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from egta_core.game import MetaGame


@dataclass(frozen=True)
class Nash:
    """Nash equilibrium; gap = regret (the most any player gains by deviating) over the game's cost range."""

    name: str = "nash"

    def gap(self, game: MetaGame, profile: Sequence[np.ndarray]) -> float:
        """The profile's regret relative to :attr:`MetaGame.cost_scale` (scale-free)."""
        return game.regret(list(profile)) / game.cost_scale


@dataclass(frozen=True)
class LogitQuantalResponse:
    """Logit quantal response equilibrium at a fixed ``temperature`` (McKelvey & Palfrey, 1995).

    Player ``i`` plays ``x_i(s) ∝ exp(-c_i(s, x_-i) / temperature)``; the gap is the largest
    difference, over players and strategies, between the profile and that logit response
    (0 exactly at the QRE). Costs are divided by the game's cost range first, so the
    temperature is relative to it and the gap does not change when costs are scaled.
    """

    temperature: float = 0.1
    name: str = "logit-qre"

    def __post_init__(self) -> None:
        if not self.temperature > 0 or not np.isfinite(self.temperature):
            raise ValueError(f"temperature must be a positive number, got {self.temperature!r}")

    def response(self, game: MetaGame, profile: Sequence[np.ndarray]) -> list[np.ndarray]:
        """Each player's logit response to the others' part of ``profile``."""
        span = float(np.nanmax(game.costs) - np.nanmin(game.costs)) or 1.0
        responses = []
        for deviation in game.deviation_costs(list(profile)):
            logits = -(deviation / span) / self.temperature
            weights = np.exp(logits - logits.max())
            responses.append(weights / weights.sum())
        return responses

    def gap(self, game: MetaGame, profile: Sequence[np.ndarray]) -> float:
        """Largest |x - logit response(x)| over every player and strategy."""
        mixed = game.mixed_profile(list(profile))
        return float(max(np.max(np.abs(x - r)) for x, r in zip(mixed, self.response(game, mixed), strict=True)))


#: The default concept: what a solver without a ``concept`` attribute computes.
NASH = Nash()
