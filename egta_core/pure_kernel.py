"""The compiled loop behind :func:`egta_core.pure_scoring.score_rows` (numba; imported only when numba is loaded)."""

from __future__ import annotations

import numpy as np

from egta_core.jit import njit


@njit(cache=True)
def score_rows_kernel(
    flat: np.ndarray, shape: np.ndarray, strides: np.ndarray, rows: np.ndarray, one_hot: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Costs, regrets and (with ``one_hot``) one-hot strategies of in-range pure rows.

    ``flat`` is the cost tensor raveled (profile-major, then player); ``strides`` the flat
    profile stride of each player's axis. Row ``r``'s player ``i`` deviates to every strategy
    ``j`` by replacing its own index: the lowest of those costs is its best response.
    """
    count, players = rows.shape
    total = 0
    for i in range(players):
        total += shape[i]
    costs = np.empty((count, players))
    regrets = np.empty((count, players))
    hot = np.zeros((count, total if one_hot else 0))
    for r in range(count):
        base = 0
        for i in range(players):
            base += rows[r, i] * strides[i]
        start = 0
        for i in range(players):
            own = flat[base * players + i]
            first = base - rows[r, i] * strides[i]
            best = own
            for j in range(shape[i]):
                value = flat[(first + j * strides[i]) * players + i]
                if value < best:
                    best = value
            gap = own - best
            costs[r, i] = own
            regrets[r, i] = gap if gap > 0.0 or gap != gap else 0.0
            if one_hot:
                hot[r, start + rows[r, i]] = 1.0
            start += shape[i]
    return costs, regrets, hot
