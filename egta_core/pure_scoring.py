"""Scoring pure profiles: each row's costs, best-deviation regrets and one-hot strategies in one pass.

A pure profile's regrets need, for every player, the costs of its ``|S_i|`` unilateral deviations:
one gather over the flat cost tensor. numpy does it in about a dozen array operations (~30 µs on the
planner's 8×8 game, whatever the number of rows). When numba is already loaded in this process (by a
compiled solver or the transport simulator), one compiled loop does it instead (~3 µs), so scoring
never pays numba's import by itself. Both give the same numbers (``tests/egta_core/test_pure_scoring.py``).
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence

import numpy as np

#: The compiled kernel once numba is seen loaded; ``False`` when numba is disabled (``EGTA_NO_NUMBA``).
_kernel: Callable | bool | None = None


def flat_strides(shape: Sequence[int]) -> np.ndarray:
    """Each player's stride in the raveled profile index (row-major): ``prod(shape[i+1:])``."""
    strides = np.ones(len(shape), dtype=np.int64)
    for i in range(len(shape) - 2, -1, -1):
        strides[i] = strides[i + 1] * shape[i + 1]
    return strides


def compiled_kernel() -> Callable | None:
    """The compiled scorer if numba is loaded (and not disabled), else None; never imports numba itself."""
    global _kernel
    if _kernel is None and "numba" in sys.modules:
        from egta_core.jit import COMPILED
        from egta_core.pure_kernel import score_rows_kernel

        _kernel = score_rows_kernel if COMPILED else False
    return _kernel if callable(_kernel) else None


def score_rows(
    costs: np.ndarray, strides: np.ndarray, rows: np.ndarray, *, one_hot: bool = False, compiled: bool | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Costs, regrets and one-hot strategies of pure profiles.

    Parameters
    ----------
    costs : numpy.ndarray
        A complete cost tensor, shape ``(|S_1|, ..., |S_N|, N)``.
    strides : numpy.ndarray
        :func:`flat_strides` of its profile shape.
    rows : numpy.ndarray
        Integer array ``(K, N)`` of in-range strategy indices (the caller checks the range).
    one_hot : bool
        Also return the strategies as one ``(K, sum |S_i|)`` array of 0/1 (player ``i``'s
        columns follow player ``i - 1``'s).
    compiled : bool, optional
        Force the compiled kernel (True; an error without numba) or the numpy path (False);
        default: compiled when numba is loaded.

    Returns
    -------
    costs, regrets : numpy.ndarray
        Each ``(K, N)``: every player's cost at the profile and what its best unilateral
        deviation saves (>= 0).
    hot : numpy.ndarray or None
        The one-hot strategies with ``one_hot``, else None.
    """
    shape = costs.shape[:-1]
    rows = np.ascontiguousarray(rows, dtype=np.int64)
    kernel = compiled_kernel() if compiled is None else (_require_kernel() if compiled else None)
    if kernel is not None:
        flat = costs.reshape(-1)
        if not flat.flags.c_contiguous or flat.dtype != np.float64:
            flat = np.ascontiguousarray(flat, dtype=np.float64)
        own, regrets, hot = kernel(flat, np.array(shape, dtype=np.int64), strides, rows, one_hot)
        return own, regrets, (hot if one_hot else None)
    return _score_rows_numpy(costs, strides, rows, one_hot)


def _require_kernel() -> Callable:
    import numba  # noqa: F401  (an ImportError here says what is missing)

    kernel = compiled_kernel()
    if kernel is None:
        raise RuntimeError("the compiled pure scorer is disabled (EGTA_NO_NUMBA)")
    return kernel


def _score_rows_numpy(
    costs: np.ndarray, strides: np.ndarray, rows: np.ndarray, one_hot: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """:func:`score_rows` in numpy: every player's deviations gathered in one indexing."""
    shape = costs.shape[:-1]
    players = len(shape)
    owner = np.repeat(np.arange(players), shape)  # which player each deviation column belongs to
    choice = np.concatenate([np.arange(n) for n in shape])  # the strategy it switches to
    starts = np.concatenate([[0], np.cumsum(shape)[:-1]]).astype(np.int64)
    owner_stride = strides[owner] * players
    base = rows @ strides  # each profile's flat index
    # a deviation's flat cost index: the profile with the owner's strategy replaced, times N, plus the owner
    index = (base * players)[:, None] + (choice - rows[:, owner]) * owner_stride + owner
    best = np.minimum.reduceat(costs.reshape(-1)[index], starts, axis=1)
    own = costs.reshape(-1, players)[base]
    hot = None
    if one_hot:
        hot = np.zeros((len(rows), int(sum(shape))))
        hot[np.arange(len(rows))[:, None], rows + starts] = 1.0
    with np.errstate(invalid="ignore"):  # an infinite cost and an infinite best deviation: NaN, as compiled
        regrets = np.maximum(own - best, 0.0)
    return own, regrets, hot
