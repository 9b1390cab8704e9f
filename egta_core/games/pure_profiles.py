"""Scoring pure profiles: each row checked in range, repeats merged, costs and best-deviation regrets, in one pass.

A pure profile's regrets need, for every player, the costs of its ``|S_i|`` unilateral deviations:
one gather over the flat cost tensor. numpy does it in about a dozen array operations (~30 µs on the
planner's 8×8 game, whatever the number of rows). When numba is already loaded in this process (by a
compiled solver or the transport simulator), one compiled loop does it instead (~3 µs), so scoring
never pays numba's import by itself. Both give the same numbers (``tests/egta_core/games/test_pure_profiles.py``).
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence

import numpy as np

from egta_core.games.pure_profiles_kernel import OUT_OF_RANGE, REPEAT, SCORED

#: The compiled kernel once numba is seen loaded; ``False`` when numba is disabled (``EGTA_NO_NUMBA``).
_kernel: Callable | bool | None = None


def flat_strides(shape: Sequence[int]) -> np.ndarray:
    """Each player's stride in the raveled profile index (row-major): ``prod(shape[i+1:])``."""
    strides = np.ones(len(shape), dtype=np.int64)
    for i in range(len(shape) - 2, -1, -1):
        strides[i] = strides[i + 1] * shape[i + 1]
    return strides


def compiled_kernel() -> Callable | None:
    """The compiled scorer if numba is loaded (and not disabled), else None; never imports numba itself.

    Once numba is seen loaded, compiled code is switched on for the process (:func:`egta_core.jit.activate`).
    """
    global _kernel
    if _kernel is None and "numba" in sys.modules:
        from egta_core.games import pure_profiles_kernel as pure_kernel
        from egta_core.jit import activate

        # numba is paid for: switch compiled code on (egta_core.jit), then take the compiled function
        _kernel = pure_kernel.score_rows_kernel if activate() else False
    return _kernel if callable(_kernel) else None


def score_rows(
    costs: np.ndarray, strides: np.ndarray, rows: np.ndarray, *, merge: bool = False, compiled: bool | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Range check, repeat merging and scoring of pure profiles, in one pass.

    Parameters
    ----------
    costs : numpy.ndarray
        A complete cost tensor, shape ``(|S_1|, ..., |S_N|, N)``.
    strides : numpy.ndarray
        :func:`flat_strides` of its profile shape.
    rows : numpy.ndarray
        Integer array ``(K, N)``: row ``k`` holds each player's strategy index.
    merge : bool
        Score a row that repeats an earlier one only once (the first).
    compiled : bool, optional
        Force the compiled kernel (True; an error without numba) or the numpy path (False);
        default: compiled when numba is loaded.

    Returns
    -------
    status : numpy.ndarray
        ``(K,)`` int8 per row: :data:`SCORED` (0), :data:`REPEAT` (1, only with ``merge``) or
        :data:`OUT_OF_RANGE` (2: a strategy index outside the game).
    costs, regrets : numpy.ndarray
        ``(K_scored, N)`` for the scored rows, in order: every player's cost at the profile and
        what its best unilateral deviation saves (>= 0; NaN for an infinite cost whose best
        deviation is infinite too).
    worst : numpy.ndarray
        ``(K_scored,)``: each scored row's largest regret.
    """
    shape = costs.shape[:-1]
    rows = np.ascontiguousarray(rows, dtype=np.int64)
    kernel = compiled_kernel() if compiled is None else (_require_kernel() if compiled else None)
    if kernel is not None:
        flat = costs.reshape(-1)
        if not flat.flags.c_contiguous or flat.dtype != np.float64:
            flat = np.ascontiguousarray(flat, dtype=np.float64)
        return kernel(flat, _layout(shape)[0], strides, rows, merge)
    return _score_rows_numpy(costs, strides, rows, merge)


def _require_kernel() -> Callable:
    import numba  # noqa: F401  (an ImportError here says what is missing)

    kernel = compiled_kernel()
    if kernel is None:
        raise RuntimeError("the compiled pure scorer is disabled (EGTA_NO_NUMBA)")
    return kernel


def in_range(rows: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """Whether each row of a C-contiguous int64 ``(K, N)`` array names a strategy of every player, ``(K,)``."""
    # as unsigned integers, negative indices are huge: one comparison checks both ends
    return np.asarray((rows.view(np.uint64) < _layout(shape)[1]).all(axis=1))


def _layout(shape: tuple[int, ...]) -> tuple[np.ndarray, ...]:
    """The index arrays for a profile shape, read-only and made once per shape: the shape as int64 (the
    compiled kernel's) and as unsigned integers (:func:`in_range`); for the numpy path, each deviation
    column's owner, the strategy it switches to and the owner's flat cost stride, and where each
    player's columns start."""
    layout = _LAYOUTS.get(shape)
    if layout is None:
        players = len(shape)
        owner = np.repeat(np.arange(players), shape)
        choice = np.concatenate([np.arange(n) for n in shape])
        starts = np.concatenate([[0], np.cumsum(shape)[:-1]]).astype(np.int64)
        layout = (
            np.asarray(shape, dtype=np.int64),
            np.asarray(shape, dtype=np.uint64),
            owner,
            choice,
            flat_strides(shape)[owner] * players,
            starts,
        )
        for array in layout:
            array.flags.writeable = False
        _LAYOUTS[shape] = layout
    return layout


_LAYOUTS: dict[tuple[int, ...], tuple[np.ndarray, ...]] = {}


def _score_rows_numpy(
    costs: np.ndarray, strides: np.ndarray, rows: np.ndarray, merge: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """:func:`score_rows` in numpy: every player's deviations gathered in one indexing."""
    shape = costs.shape[:-1]
    players = len(shape)
    _, _, owner, choice, owner_stride, starts = _layout(shape)
    within = in_range(rows, shape)
    status = np.zeros(len(rows), dtype=np.int8)
    base = rows @ strides  # each profile's flat index
    if not within.all():
        status[~within] = OUT_OF_RANGE
    if merge and len(rows) > 1:
        first: dict[int, int] = {}
        for k, (key, ok) in enumerate(zip(base.tolist(), within.tolist(), strict=True)):
            if ok and first.setdefault(key, k) != k:
                status[k] = REPEAT
    if status.any():
        keep = status == SCORED
        rows, base = rows[keep], base[keep]
    if not len(rows):
        return status, np.empty((0, players)), np.empty((0, players)), np.empty(0)
    # a deviation's flat cost index: the profile with the owner's strategy replaced, times N, plus the owner
    index = (base * players)[:, None] + (choice - rows[:, owner]) * owner_stride + owner
    best = np.minimum.reduceat(costs.reshape(-1)[index], starts, axis=1)
    own = costs.reshape(-1, players)[base]
    with np.errstate(invalid="ignore"):  # an infinite cost and an infinite best deviation: NaN, as compiled
        regrets = np.maximum(own - best, 0.0)
    return status, own, regrets, regrets.max(axis=1)
