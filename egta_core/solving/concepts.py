"""Solution concepts a solver may declare, each with the measure its answers are judged by.

A solver computes Nash equilibria unless it says otherwise with a ``concept`` attribute
(:class:`~egta_core.contracts.SolutionConcept`). :func:`egta_core.solving.run_solver` then
decides ``converged`` by the concept's ``gap`` (≤ tolerance), and reports Nash regret for
every profile as well, so a quantal-response answer is neither mistaken for a Nash
equilibrium nor called "not converged" for failing to be one.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from egta_core.games.metagame import MetaGame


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


def _as_joint(game: MetaGame, profile) -> np.ndarray:
    """A joint distribution over pure profiles: ``profile`` itself (shape ``game.shape``), or the product of
    a list of per-player mixtures."""
    if isinstance(profile, np.ndarray) and profile.shape == game.shape:
        return profile
    mixed = game.mixed_profile(list(profile))
    joint = mixed[0]
    for x in mixed[1:]:
        joint = np.multiply.outer(joint, x)
    return joint


def deviation_gains(game: MetaGame, joint: np.ndarray, *, coarse: bool) -> list[np.ndarray]:
    """Each player's gain from deviating under the joint distribution ``joint`` (costs saved; > 0 = gains).

    ``coarse``: entry ``i`` has shape ``(|S_i|,)``, the gain of committing to ``t`` before the draw,
    ``E[c_i] - E[c_i(t, a_-i)]``. Otherwise ``(|S_i|, |S_i|)``: ``[s, t]`` the gain of playing ``t``
    whenever ``s`` is recommended, ``sum_{a: a_i = s} p(a) (c_i(a) - c_i(t, a_-i))``.
    """
    gains = []
    for i in range(game.num_players):
        own = np.moveaxis(game.costs[..., i], i, 0).reshape(game.shape[i], -1)  # (|S_i|, rest)
        weights = np.moveaxis(joint, i, 0).reshape(game.shape[i], -1)
        if coarse:
            others = weights.sum(axis=0)
            gains.append(float((weights * own).sum()) - own @ others)
        else:
            cross = weights @ own.T  # [s, t]: sum over the rest of p(s, r) c_i(t, r)
            gains.append(np.diag(cross)[:, None] - cross)
    return gains


@dataclass(frozen=True)
class CorrelatedEquilibrium:
    """(Coarse) correlated equilibrium (Aumann, 1974; Hannan / Moulin–Vial for the coarse one).

    An answer is a joint distribution over pure profiles (``SolverOutput.joint``); a list of mixtures is
    read as their product. The gap is the largest gain any player has from a deviation (after seeing its
    recommendation; ``coarse``: before), over the game's cost range.
    """

    coarse: bool = False

    @property
    def name(self) -> str:
        """``"correlated"`` or ``"coarse-correlated"``."""
        return "coarse-correlated" if self.coarse else "correlated"

    def gap(self, game: MetaGame, profile) -> float:
        """Largest deviation gain over the cost range (0 exactly at a solution)."""
        joint = _as_joint(game, profile)
        worst = max(float(g.max()) for g in deviation_gains(game, joint, coarse=self.coarse))
        return max(worst, 0.0) / game.cost_scale


#: The default concept: what a solver without a ``concept`` attribute computes.
NASH = Nash()
