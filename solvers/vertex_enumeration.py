"""All extreme Nash equilibria of a bimatrix game, by walking the best-response polytopes' graphs.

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

1. rescale each player's payoffs into ``[1, 2]`` (equilibria unchanged; tolerances get a fixed scale);
2. every vertex of ``P``: a breadth-first walk over the simplex bases of ``P`` in slack form, from
   the origin, pivoting each non-basic variable in by the *lexicographic* ratio test. The bases the
   test admits are the vertices of ``P`` with its right-hand side perturbed by ``(eps, eps^2, ...)``,
   a simple polytope whose graph is connected and each of whose vertices tends to a vertex of ``P``
   (every vertex of ``P`` is reached, in a degenerate game through one or several bases) — the idea of
   lrs's lexicographic reverse search, walked with a hash table of bases instead of the reverse
   search's parent rule. Each basis's tableau is recomputed from the basis (one solve, no drift);
   compiled with numba when installed;
3. the same for ``Q``;
4. label every vertex (a bit mask) and keep the pairs whose labels cover all ``m + n``: a vertex with
   exactly ``m`` (``n``) labels pairs only with the vertex carrying the complementary mask (found by
   sorting), vertices with more labels (degenerate games) are tested against all.

The work grows with the number of vertices, not with ``C(m + n, m)`` as enumerating every basis
does: a random 12 x 12 game has a few thousand. The walks run in slices of 256 bases, alternating
between the polytopes, so the deadline is read often and a time limit returns the equilibria among
the vertices found so far; ``max_bases`` caps the bases walked per polytope (memory).
"""

from __future__ import annotations

import time

import numpy as np

from egta_core.game import MetaGame
from egta_core.jit import COMPILED, njit  # noqa: F401 - COMPILED: whether the walk is compiled
from egta_core.solver import SolverOutput

from .lemke_howson import leaving_row

#: Tightness tolerance on the rescaled polytopes (a label is a constraint within this of tight).
TOLERANCE = 1e-9
#: A tableau entry at or below this is no pivot, and ratios closer than this are a tie (broken
#: lexicographically).
PIVOT = 1e-12
#: Bases processed per compiled call between two looks at the deadline.
SLICE = 256
#: Bases walked per polytope at most (memory: ~(m + n + 2) * 8 bytes each).
MAX_BASES = 2_000_000
#: Labels fit one 64-bit mask.
MAX_LABELS = 62


def _rescale(matrix: np.ndarray) -> np.ndarray:
    size = float(np.abs(matrix).max())
    if size == 0 or not np.isfinite(size):
        return np.ones_like(matrix)
    matrix = matrix / size  # first into [-1, 1]: (high - low) overflows for payoffs near the float limit
    low, high = matrix.min(), matrix.max()
    if high - low <= 1e-15:
        return np.ones_like(matrix)
    return 1.0 + (matrix - low) / (high - low)


@njit(cache=True)
def _slot(table: np.ndarray, key: int) -> int:
    """Open addressing: the slot holding ``key``, or the empty slot where it belongs."""
    mask = len(table) - 1
    mixed = key ^ (key >> 31)
    mixed ^= mixed >> 13
    slot = (mixed ^ (mixed >> 7)) & mask
    while table[slot] != -1 and table[slot] != key:
        slot = (slot + 1) & mask
    return slot


@njit(cache=True)
def _walk(tight, bases, keys, points, table, count, head, steps, max_bases):
    """Process up to ``steps`` queued bases of ``{z >= 0, tight^T z <= 1}``; returns the grown state.

    ``bases[v]`` are basis ``v``'s variables (``z`` is 0..k-1, the slacks k..k+rows-1), ``keys[v]``
    its bit set, ``points[v]`` its vertex, ``table`` the hash set of keys; ``count`` bases found, the
    first ``head`` processed.
    """
    k, rows = tight.shape
    full = np.zeros((rows, k + rows + 1))
    full[:, :k] = tight.T
    for r in range(rows):
        full[r, k + r] = 1.0
        full[r, -1] = 1.0
    matrix = np.empty((rows, rows))
    in_basis = np.zeros(k + rows, dtype=np.bool_)
    limit = head + steps
    while head < count and head < limit:
        basis = bases[head]
        for r in range(rows):
            matrix[:, r] = full[:, basis[r]]
        tableau = np.linalg.solve(matrix, full)
        in_basis[:] = False
        for r in range(rows):
            in_basis[basis[r]] = True
            if basis[r] < k:
                points[head, basis[r]] = max(tableau[r, -1], 0.0)
        for entering in range(k + rows):
            if in_basis[entering]:
                continue
            row = leaving_row(tableau, entering, k, rows, PIVOT)  # ties broken by B^-1's rows
            if row < 0:
                continue
            key = (keys[head] & ~(np.int64(1) << basis[row])) | (np.int64(1) << entering)
            slot = _slot(table, key)
            if table[slot] == key or count >= max_bases:
                continue
            if count == len(keys):  # grow the queue
                grown_bases = np.empty((2 * count, rows), dtype=bases.dtype)
                grown_bases[:count] = bases[:count]
                bases = grown_bases
                grown_keys = np.empty(2 * count, dtype=np.int64)
                grown_keys[:count] = keys[:count]
                keys = grown_keys
                grown_points = np.zeros((2 * count, k))
                grown_points[:count] = points[:count]
                points = grown_points
            bases[count] = basis
            bases[count, row] = entering
            keys[count] = key
            table[slot] = key
            count += 1
            if 2 * count > len(table):  # keep the table at most half full
                bigger = np.full(2 * len(table), -1, dtype=np.int64)
                for v in range(count):
                    bigger[_slot(bigger, keys[v])] = keys[v]
                table = bigger
        head += 1
    return bases, keys, points, table, count, head


class _Walk:
    """The state of one polytope's walk, advanced a slice at a time."""

    def __init__(self, tight: np.ndarray, max_bases: int) -> None:
        k, rows = tight.shape
        self.tight = np.ascontiguousarray(tight, dtype=float)
        self.max_bases = int(max_bases)
        self.bases = np.empty((64, rows), dtype=np.int64)
        self.bases[0] = np.arange(k, k + rows)  # the origin: every slack basic
        self.keys = np.zeros(64, dtype=np.int64)
        self.keys[0] = int(sum(1 << int(v) for v in self.bases[0]))
        self.points = np.zeros((64, k))
        self.table = np.full(256, -1, dtype=np.int64)
        self.table[_slot(self.table, self.keys[0])] = self.keys[0]
        self.count, self.head = 1, 0

    @property
    def done(self) -> bool:
        return self.head >= self.count

    def advance(self, steps: int) -> None:
        self.bases, self.keys, self.points, self.table, self.count, self.head = _walk(
            self.tight, self.bases, self.keys, self.points, self.table, self.count, self.head, steps, self.max_bases
        )

    def vertices(self) -> np.ndarray:
        """The non-zero vertices of the processed bases."""
        points = self.points[1 : self.head]
        return points[points.sum(axis=1) > 0]


def _distinct_vertices(vertices: np.ndarray) -> np.ndarray:
    """Indices of the first of each group of equal vertices (several bases of one degenerate vertex)."""
    if not len(vertices):
        return np.zeros(0, dtype=np.int64)
    keys = np.round(vertices / 1e-7).astype(np.int64)
    _, first = np.unique(keys, axis=0, return_index=True)
    return np.sort(first)


def _labelled(points: np.ndarray, tight: np.ndarray, size: int, zero_first: bool) -> tuple[np.ndarray, ...]:
    """Distinct vertices, their labels and label counts.

    Only a vertex with more than ``size`` labels can be reached from several bases, so only those are
    de-duplicated (a nondegenerate game's hundreds of thousands of vertices are never sorted).
    """
    labels, count = _label_masks(points, points @ tight, zero_first)
    rich = np.flatnonzero(count > size)
    if len(rich) > 1:
        keep = np.ones(len(points), dtype=bool)
        keep[rich] = False
        keep[rich[_distinct_vertices(points[rich])]] = True
        points, labels, count = points[keep], labels[keep], count[keep]
    return points, labels, count


def _label_masks(points: np.ndarray, slack: np.ndarray, zero_first: bool) -> tuple[np.ndarray, np.ndarray]:
    """Bit masks of labels and the label count of each vertex."""
    zero = points <= TOLERANCE
    tight = slack >= 1 - TOLERANCE
    labels = np.concatenate([zero, tight] if zero_first else [tight, zero], axis=1)
    return labels, labels.sum(axis=1)


def extreme_equilibria(
    payoff_a: np.ndarray, payoff_b: np.ndarray, deadline: float | None = None, max_bases: int = MAX_BASES
) -> tuple[list[tuple[np.ndarray, np.ndarray]], bool, bool]:
    """All extreme equilibria of the bimatrix game ``(A, B)`` of *payoffs*.

    Both polytopes are walked in alternating slices; if ``deadline`` (:func:`time.monotonic`) passes
    or a walk reaches ``max_bases`` bases, the equilibria among the vertices found so far are returned
    — true equilibria, not necessarily all.

    Returns
    -------
    equilibria : list of (x, y)
        Probability vectors, in a deterministic order.
    degenerate : bool
        Whether the game is degenerate (some vertex carries too many labels; as far as enumerated).
    complete : bool
        False when the deadline or ``max_bases`` stopped the enumeration.
    """
    a, b = _rescale(np.asarray(payoff_a, float)), _rescale(np.asarray(payoff_b, float))
    m, n = a.shape
    if m + n > MAX_LABELS:
        raise ValueError(f"vertex enumeration takes m + n <= {MAX_LABELS} strategies; got {m} + {n}")
    walks = [_Walk(b, max_bases), _Walk(a.T, max_bases)]  # x with B^T x <= 1; y with A y <= 1
    complete = True
    while not all(w.done for w in walks):
        if deadline is not None and time.monotonic() > deadline:
            complete = False
            break
        for w in walks:
            if not w.done:
                w.advance(SLICE)
    complete = complete and all(w.count < max_bases for w in walks)
    vertices_p, labels_p, count_p = _labelled(walks[0].vertices(), b, m, zero_first=True)  # [x_i = 0 | (B^T x)_j = 1]
    vertices_q, labels_q, count_q = _labelled(walks[1].vertices(), a.T, n, zero_first=False)  # [(A y)_i = 1 | y_j = 0]
    degenerate = bool((count_p > m).any() or (count_q > n).any())
    if not len(vertices_p) or not len(vertices_q):
        return [], degenerate, complete
    pairs = _matching_pairs(labels_p, labels_q, m, n)
    xs, ys = vertices_p[pairs[:, 0]], vertices_q[pairs[:, 1]]
    # smallest supports first, then by the supports (as bit masks): an order that does not depend on the walk
    support_x, support_y = (xs > 0) @ (1 << np.arange(m)), (ys > 0) @ (1 << np.arange(n))
    sizes = (xs > 0).sum(axis=1) + (ys > 0).sum(axis=1)
    order = np.lexsort((support_y, support_x, sizes))
    xs = xs[order] / xs[order].sum(axis=1, keepdims=True)
    ys = ys[order] / ys[order].sum(axis=1, keepdims=True)
    return list(zip(xs, ys, strict=True)), degenerate, complete


def _matching_pairs(labels_p: np.ndarray, labels_q: np.ndarray, m: int, n: int) -> np.ndarray:
    """Index pairs ``(i, j)`` whose labels cover all ``m + n``, sorted; no test of every pair."""
    weights = np.int64(1) << np.arange(m + n, dtype=np.int64)
    mask_p, mask_q = labels_p.astype(np.int64) @ weights, labels_q.astype(np.int64) @ weights
    everything = (np.int64(1) << (m + n)) - 1
    count_p, count_q = labels_p.sum(axis=1), labels_q.sum(axis=1)
    pairs = []
    # both with exactly m (n) labels: the labels must be complementary, so one sorted lookup per vertex
    simple_p, simple_q = np.flatnonzero(count_p == m), np.flatnonzero(count_q == n)
    if len(simple_p) and len(simple_q):
        order = simple_q[np.argsort(mask_q[simple_q], kind="stable")]
        wanted = everything ^ mask_p[simple_p]
        where = np.searchsorted(mask_q[order], wanted)
        hit = where < len(order)
        hit[hit] = mask_q[order[where[hit]]] == wanted[hit]
        pairs.append(np.stack([simple_p[hit], order[where[hit]]], axis=1))
    # a vertex with more labels (a degenerate game) may pair with several: test it against all
    for rich, mask, others, swap in (
        (np.flatnonzero(count_p > m), mask_p, mask_q, False),
        (np.flatnonzero(count_q > n), mask_q, mask_p, True),
    ):
        for start in range(0, len(rich), 256):
            chunk = rich[start : start + 256]
            rows, columns = np.nonzero((mask[chunk][:, None] | others[None, :]) == everything)
            found = np.stack([chunk[rows], columns], axis=1)
            pairs.append(found[:, ::-1] if swap else found)
    if not pairs:
        return np.zeros((0, 2), dtype=np.int64)
    if len(pairs) == 1:  # complementary pairs only: each found once
        return pairs[0]
    found = np.concatenate(pairs)
    _, first = np.unique(found[:, 0] * len(labels_q) + found[:, 1], return_index=True)
    return found[first]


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

    def __init__(self, *, max_bases: int = MAX_BASES) -> None:
        self.max_bases = int(max_bases)

    @property
    def requirement(self) -> str:
        """What :meth:`supports` demands."""
        return f"2 players with at most {MAX_LABELS} strategies together"

    def supports(self, game: MetaGame) -> bool:
        """Two players whose labels fit a 64-bit mask (``m + n <= 62``); the time limit bounds the rest."""
        return game.num_players == 2 and sum(game.shape) <= MAX_LABELS

    def prepare(self) -> None:
        """Compile (or load the compiled) walk before the timed call."""
        _Walk(np.ones((1, 1)), 2).advance(1)

    def solve(self, game: MetaGame, *, seed: int = 0, deadline: float | None = None) -> SolverOutput:
        """Every extreme equilibrium (``seed`` unused); at the deadline, those found so far, not converged."""
        game.require_complete(f"solver {self.name!r}")
        payoffs = game.payoffs
        found, degenerate, complete = extreme_equilibria(payoffs[..., 0], payoffs[..., 1], deadline, self.max_bases)
        notes = []
        if not complete:
            why = (
                "the time limit passed"
                if deadline is not None and time.monotonic() > deadline
                else f"a polytope has more than max_bases = {self.max_bases:,} bases"
            )
            notes.append(
                f"incomplete: {why}; these {len(found)} equilibria are those among the vertices enumerated "
                "so far, not all"
            )
        if degenerate:
            notes.append("the game is degenerate: equilibria form connected sets; these are their extreme points")
        return SolverOutput([[x, y] for x, y in found], converged=complete, notes=notes)
