"""All extreme Nash equilibria of a bimatrix game, by batched vertex enumeration.

The method (von Stengel, *Computing equilibria for two-person games*, 2002, §3):
with positive payoff matrices ``A`` (player 1) and ``B`` (player 2), ``m x n``, the
best-response polytopes are

    P = {x in R^m : x >= 0, B^T x <= 1}        Q = {y in R^n : A y <= 1, y >= 0}

A point's *labels* are the constraints it makes tight: ``i`` for ``x_i = 0`` or
``(A y)_i = 1``, ``m + j`` for ``(B^T x)_j = 1`` or ``y_j = 0``. The extreme
equilibria are exactly the pairs of non-zero vertices ``(x, y)`` whose labels
together cover all ``m + n``, normalised to sum to one. This finds every extreme
equilibrium of degenerate games too (as Gambit's ``enummixed`` does), and the game is
degenerate exactly when some vertex has more than ``m`` (or ``n``) labels.

Steps:

1. rescale each player's payoffs into ``[1, 2]`` (equilibria unchanged, and the
   determinant test for singular bases gets a fixed scale);
2. every vertex of ``P`` with support ``S`` (``|S| = s``) solves ``B[S, T]^T x_S = 1``
   for some tight column set ``T`` with ``|T| = s``: for each ``s`` build all
   ``C(m, s) * C(n, s)`` systems as one array and solve them in one batched call
   (singular bases, met in degenerate games, are found by their determinant and
   skipped); keep the feasible solutions; de-duplicate;
3. the same for ``Q``;
4. label every vertex (a bit mask), and keep the pairs whose masks cover all labels
   (one vectorised OR over all pairs).

The work grows as ``C(m + n, m)``; :meth:`VertexEnumeration.supports` refuses
games above ``max_bases`` (3e6 by default: 12 x 12 is 2.7e6; 16 x 16 would need 6e8 systems).
The systems are built and solved a block of 65,536 at a time, so memory stays flat whatever the
size, and the deadline is read between blocks.
"""

from __future__ import annotations

import itertools
import math
import time

import numpy as np

from egta_core.game import MetaGame
from egta_core.solver import SolverOutput

#: Feasibility and tightness tolerance on the rescaled polytopes.
TOLERANCE = 1e-9
#: Determinants below this (entries in [1, 2]) count as singular bases.
SINGULAR = 1e-12
_CHUNK = 1 << 16


def _rescale(matrix: np.ndarray) -> np.ndarray:
    size = float(np.abs(matrix).max())
    if size == 0 or not np.isfinite(size):
        return np.ones_like(matrix)
    matrix = matrix / size  # first into [-1, 1]: (high - low) overflows for payoffs near the float limit
    low, high = matrix.min(), matrix.max()
    if high - low <= 1e-15:
        return np.ones_like(matrix)
    return 1.0 + (matrix - low) / (high - low)


class DeadlinePassedError(Exception):
    """The deadline passed during the enumeration."""


def _check_clock(deadline: float | None) -> None:
    if deadline is not None and time.monotonic() > deadline:
        raise DeadlinePassedError


def _polytope_vertices(tight: np.ndarray, size: int, deadline: float | None = None) -> np.ndarray:
    """Non-zero vertices with support size ``size`` of ``{z >= 0, tight^T z <= 1}`` (``tight``: ``(k, l)``).

    ``z`` has ``k`` coordinates and there are ``rows`` inequality rows (columns of
    ``tight``). Returns an array of shape ``(V, k)``. Raises :class:`DeadlinePassedError` when
    ``deadline`` (a :func:`time.monotonic` value) passes; it is checked per block of bases.
    """
    k, rows = tight.shape
    found = []
    if size <= min(k, rows):
        _check_clock(deadline)
        supports = np.array(list(itertools.combinations(range(k), size)))
        columns = np.array(list(itertools.combinations(range(rows), size)))
        # (support, column set) pairs, a block of supports at a time: never all pairs at once
        # (16 x 16 has 1.7e8 of them at size 8)
        block = max(1, _CHUNK // len(columns))
        for begin in range(0, len(supports), block):
            _check_clock(deadline)
            these = np.arange(begin, min(begin + block, len(supports)))
            rows_s = supports[np.repeat(these, len(columns))]  # (b, size)
            cols_t = columns[np.tile(np.arange(len(columns)), len(these))]  # (b, size)
            # system matrix: M[b, j, r] = tight[S_b[r], T_b[j]]  (i.e. tight[S, T]^T)
            matrices = tight[rows_s[:, None, :], cols_t[:, :, None]]
            try:
                # One LAPACK call; a near-singular basis gives a huge point that fails feasibility.
                solutions = np.linalg.solve(matrices, np.ones((len(matrices), size, 1)))[..., 0]
            except np.linalg.LinAlgError:  # an exactly singular basis: drop those first
                ok = np.abs(np.linalg.det(matrices)) > SINGULAR
                if not ok.any():
                    continue
                rows_s, matrices = rows_s[ok], matrices[ok]
                solutions = np.linalg.solve(matrices, np.ones((len(matrices), size, 1)))[..., 0]
            points = np.zeros((len(matrices), k))
            np.put_along_axis(points, rows_s, solutions, axis=1)
            feasible = (points >= -TOLERANCE).all(axis=1) & ((points @ tight) <= 1 + TOLERANCE).all(axis=1)
            if feasible.any():
                found.append(np.clip(points[feasible], 0.0, None))
    return np.concatenate(found) if found else np.zeros((0, k))


def _distinct_vertices(vertices: np.ndarray) -> np.ndarray:
    """Vertices reached from several bases (degenerate games) are one vertex."""
    if not len(vertices):
        return vertices
    keys = np.round(vertices / 1e-7).astype(np.int64)
    _, first = np.unique(keys, axis=0, return_index=True)
    return vertices[np.sort(first)]


def _label_masks(points: np.ndarray, slack: np.ndarray, zero_first: bool) -> tuple[np.ndarray, np.ndarray]:
    """Bit masks of labels and the label count of each vertex."""
    zero = points <= TOLERANCE
    tight = slack >= 1 - TOLERANCE
    labels = np.concatenate([zero, tight] if zero_first else [tight, zero], axis=1)
    return labels, labels.sum(axis=1)


def extreme_equilibria(
    payoff_a: np.ndarray, payoff_b: np.ndarray, deadline: float | None = None
) -> tuple[list[tuple[np.ndarray, np.ndarray]], bool, bool]:
    """All extreme equilibria of the bimatrix game ``(A, B)`` of *payoffs*.

    Both polytopes are enumerated together, support size by support size; if ``deadline``
    (:func:`time.monotonic`) passes, the equilibria among the vertices found so far are returned —
    true equilibria, every one (in a nondegenerate game) of support size up to the last size finished.

    Returns
    -------
    equilibria : list of (x, y)
        Probability vectors, in a deterministic order.
    degenerate : bool
        Whether the game is degenerate (some vertex carries too many labels; as far as enumerated).
    complete : bool
        False when the deadline stopped the enumeration.
    """
    a, b = _rescale(np.asarray(payoff_a, float)), _rescale(np.asarray(payoff_b, float))
    m, n = a.shape
    found_p, found_q = [np.zeros((0, m))], [np.zeros((0, n))]
    complete = True
    try:
        for size in range(1, min(m, n) + 1):
            found_p.append(_polytope_vertices(b, size, deadline))  # x with B^T x <= 1
            found_q.append(_polytope_vertices(a.T, size, deadline))  # y with A y <= 1
    except DeadlinePassedError:
        complete = False
    vertices_p = _distinct_vertices(np.concatenate(found_p))
    vertices_q = _distinct_vertices(np.concatenate(found_q))
    labels_p, count_p = _label_masks(vertices_p, vertices_p @ b, zero_first=True)  # [x_i = 0 | (B^T x)_j = 1]
    labels_q, count_q = _label_masks(vertices_q, vertices_q @ a.T, zero_first=False)  # [(A y)_i = 1 | y_j = 0]
    degenerate = bool((count_p > m).any() or (count_q > n).any())
    if not len(vertices_p) or not len(vertices_q):
        return [], degenerate, complete
    # pack the m + n labels into bits and test all pairs at once
    weights = (1 << np.arange(m + n, dtype=np.int64)) if m + n < 63 else None
    if weights is not None:
        mask_p = labels_p.astype(np.int64) @ weights
        mask_q = labels_q.astype(np.int64) @ weights
        matched = (mask_p[:, None] | mask_q[None, :]) == (1 << (m + n)) - 1
    else:
        matched = (labels_p[:, None, :] | labels_q[None, :, :]).all(axis=2)
    out = []
    for i, j in np.argwhere(matched):
        x, y = vertices_p[i], vertices_q[j]
        out.append((x / x.sum(), y / y.sum()))
    return out, degenerate, complete


def is_degenerate(game: MetaGame) -> bool:
    """Whether a 2-player game is degenerate.

    That is, some mixed strategy with support size ``k`` has more than ``k`` pure
    best responses.
    """
    payoffs = game.payoffs
    return extreme_equilibria(payoffs[..., 0], payoffs[..., 1])[1]


class VertexEnumeration:
    """All extreme equilibria of a 2-player game, degenerate games included (exact up to floating point)."""

    name = "vertex-enumeration"
    summary = "all extreme equilibria of a 2-player game by batched vertex enumeration (exact, degenerate games too)"
    checks_deadline = True

    def __init__(self, *, max_bases: int = 3_000_000) -> None:
        self.max_bases = max_bases

    @property
    def requirement(self) -> str:
        """What :meth:`supports` demands."""
        return f"2 players and C(m+n, m) <= {self.max_bases:,} bases (about 12 x 12)"

    def supports(self, game: MetaGame) -> bool:
        """Two players, and a number of candidate bases within ``max_bases``."""
        if game.num_players != 2:
            return False
        m, n = game.shape
        return math.comb(m + n, m) <= self.max_bases

    def solve(self, game: MetaGame, *, seed: int = 0, deadline: float | None = None) -> SolverOutput:
        """Every extreme equilibrium (``seed`` unused); at the deadline, those found so far, not converged."""
        game.require_complete(f"solver {self.name!r}")
        payoffs = game.payoffs
        found, degenerate, complete = extreme_equilibria(payoffs[..., 0], payoffs[..., 1], deadline)
        notes = []
        if not complete:
            notes.append(
                f"incomplete: stopped at the time limit; these {len(found)} equilibria are those among the "
                "vertices enumerated so far (smallest supports first), not all"
            )
        if degenerate:
            notes.append("the game is degenerate: equilibria form connected sets; these are their extreme points")
        return SolverOutput([[x, y] for x, y in found], converged=complete, notes=notes)
