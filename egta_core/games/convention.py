"""The one place where costs become payoffs and back.

egtakit stores **costs** (lower is better), as the paper does. Gambit and nashpy
work with **payoffs** (higher is better). Every conversion between the two goes
through these functions, so a sign error can only live here, and the tests that
pin it down (prisoner's dilemma, chicken) guard all of them at once.
"""

from __future__ import annotations

import numpy as np


def payoffs_from_costs(costs: np.ndarray) -> np.ndarray:
    """Return payoffs (higher is better) for ``costs`` (lower is better).

    Parameters
    ----------
    costs : numpy.ndarray
        Any shape; typically ``(|S1|, ..., |SN|, N)``.

    Returns
    -------
    numpy.ndarray
        ``-costs`` as float64 (exactly: the sign of a zero flips too, so costs round-trip
        bit for bit).
    """
    return -np.asarray(costs, dtype=float)


def costs_from_payoffs(payoffs: np.ndarray) -> np.ndarray:
    """Return costs (lower is better) for ``payoffs`` (higher is better).

    The exact inverse of :func:`payoffs_from_costs`.
    """
    return -np.asarray(payoffs, dtype=float)


def positive_payoffs(costs: np.ndarray, margin: float = 1.0) -> np.ndarray:
    """Payoffs shifted so that every one is at least ``margin``, per player.

    Shifting one player's payoffs by a constant leaves every Nash equilibrium
    unchanged; learning dynamics such as discrete replicator dynamics need
    positive payoffs to stay on the simplex (nashpy's and OpenSpiel's drift off
    it when fed negated costs).

    Parameters
    ----------
    costs : numpy.ndarray
        ``(|S1|, ..., |SN|, N)`` cost tensor with no NaN.
    margin : float
        The smallest payoff after the shift.

    Returns
    -------
    numpy.ndarray
        Same shape; for player ``i``, ``max(costs[..., i]) - costs[..., i] + margin``.
    """
    costs = np.asarray(costs, dtype=float)
    axes = tuple(range(costs.ndim - 1))
    return costs.max(axis=axes, keepdims=True) - costs + margin
