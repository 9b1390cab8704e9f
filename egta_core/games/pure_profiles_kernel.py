"""The loop behind :func:`egta_core.games.pure_profiles.score_rows`, compiled by numba once compiled code is on.

It runs as plain Python until then (:mod:`egta_core.jit`); :mod:`egta_core.games.pure_profiles` calls it only
when numba is loaded, and its NumPy path otherwise."""

from __future__ import annotations

import numpy as np

from egta_core.jit import njit

#: :func:`~egta_core.games.pure_profiles.score_rows`'s verdict on each row: scored, a repeat of an earlier row,
#: or out of range.
SCORED, REPEAT, OUT_OF_RANGE = 0, 1, 2


@njit(cache=True)
def score_rows_kernel(
    flat: np.ndarray, shape: np.ndarray, strides: np.ndarray, rows: np.ndarray, merge: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Range check, repeat merging and scoring of pure rows in one pass.

    ``flat`` is the cost tensor raveled (profile-major, then player); ``strides`` the flat
    profile stride of each player's axis. Row ``r``'s player ``i`` deviates to every strategy
    ``j`` by replacing its own index: the lowest of those costs is its best response.

    Returns ``status`` (one of :data:`~egta_core.games.pure_profiles.SCORED`, ``REPEAT`` — only with ``merge`` — and
    ``OUT_OF_RANGE`` per row) and, for the scored rows in order, their costs and regrets
    ``(K, N)`` and largest regret ``(K,)`` (NaN when a regret is: an infinite cost and an
    infinite best deviation).
    """
    count, players = rows.shape
    status = np.zeros(count, np.int8)
    index = np.empty(count, np.int64)
    kept = 0
    for r in range(count):
        base = 0
        for i in range(players):
            value = rows[r, i]
            if value < 0 or value >= shape[i]:
                status[r] = OUT_OF_RANGE
            base += value * strides[i]
        if status[r] == SCORED and merge:
            for q in range(kept):
                if index[q] == base:
                    status[r] = REPEAT
                    break
        if status[r] == SCORED:
            index[kept] = base
            kept += 1
    costs = np.empty((kept, players))
    regrets = np.empty((kept, players))
    worst = np.empty(kept)
    k = 0
    for r in range(count):
        if status[r] != SCORED:
            continue
        base = index[k]
        top = 0.0
        for i in range(players):
            own = flat[base * players + i]
            first = base - rows[r, i] * strides[i]
            best = own
            for j in range(shape[i]):
                value = flat[(first + j * strides[i]) * players + i]
                if value < best:
                    best = value
            gap = own - best
            regret = gap if gap > 0.0 or gap != gap else 0.0
            costs[k, i] = own
            regrets[k, i] = regret
            if regret > top or regret != regret:
                top = regret
        worst[k] = top
        k += 1
    return status, costs, regrets, worst
