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
   search's parent rule. A basis's tableau is its parent's after one pivot (kept for the bases waiting
   in the queue, up to 64 MB), solved afresh from the basis when it was not kept and after every 16
   pivots (so rounding cannot drift); compiled with numba on games above
   :data:`COMPILE_ABOVE` profiles or once compiled code is on (:mod:`egta_core.jit`);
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
from collections.abc import Iterator

import numpy as np

from egta_core.games.metagame import MetaGame
from egta_core.jit import COMPILE_SECONDS, COMPILED, activate, active, is_held, njit
from egta_core.solving.contract import SolverOutput

from .lemke_howson import leaving_row

#: Tightness tolerance on the rescaled polytopes (a label is a constraint within this of tight).
TOLERANCE = 1e-9
#: A tableau entry at or below this is no pivot, and ratios closer than this are a tie (broken
#: lexicographically).
PIVOT = 1e-12
#: Bases processed per compiled call between two looks at the deadline.
SLICE = 256
#: The same as plain Python (about 1 ms a base on 10 x 10), so a short time limit is kept to ~0.02 s.
PLAIN_SLICE = 16
#: Bases walked per polytope at most (memory: ~(m + n + 2) * 8 bytes each).
MAX_BASES = 2_000_000
#: Games with more profiles than this switch compiled code on (:func:`egta_core.jit.activate`) before
#: walking: as plain Python the walk takes ~0.6 s on a random 10 x 10 game and ~4 s on 12 x 12, against
#: about a second to load numba; smaller games run plain (8 x 8: ~0.09 s) unless compiled code is on.
COMPILE_ABOVE = 100


def plain_code_note(m: int, n: int) -> list[str]:
    """One line when an ``m x n`` game above :data:`COMPILE_ABOVE` profiles was walked as plain Python
    (about 50x slower there: 1.5 s against 0.03 s on a random 10 x 10 game): why, and what would compile it."""
    if m * n <= COMPILE_ABOVE or active():
        return []
    if is_held():
        return [
            f"ran as plain Python: compiling (about {COMPILE_SECONDS:g} s once per process) would not fit the "
            "time limit; with a longer limit the walk is compiled, about 50x faster on games this size"
        ]
    if not COMPILED:
        return ["ran as plain Python, about 50x slower on games this size: pip install 'egtakit[fast]' (numba)"]
    return []


def _compiled_if_it_pays(m: int, n: int) -> bool:
    """Switch compiled code on for an ``m x n`` game above :data:`COMPILE_ABOVE` profiles; whether it is on."""
    return m * n > COMPILE_ABOVE and activate()


#: Labels fit one 64-bit mask.
MAX_LABELS = 62
#: Pivots from the last fresh solve after which a basis's tableau is solved anew (bounds rounding drift).
REFRESH = 16
#: Memory for the tableaux of bases waiting in the queue (per polytope; the ring starts at 1024 and
#: grows with the queue), and at most this many of them.
RING_BYTES = 64 * 2**20
MAX_RING = 1 << 16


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
def _walk(tight, bases, keys, points, table, count, head, steps, max_bases, ring, owner, depth):
    """Process up to ``steps`` queued bases of ``{z >= 0, tight^T z <= 1}``; returns the grown state.

    ``bases[v]`` are basis ``v``'s variables (``z`` is 0..k-1, the slacks k..k+rows-1), ``keys[v]``
    its bit set, ``points[v]`` its vertex, ``table`` the hash set of keys; ``count`` bases found, the
    first ``head`` processed. ``ring[v % R]`` holds basis ``v``'s tableau when ``owner[v % R] == v``:
    a child's tableau is its parent's after one pivot (``rows x (k + rows + 1)`` operations instead
    of a solve), kept while fewer than ``R`` bases wait; ``depth`` counts the pivots since the last
    fresh solve, which is redone after :data:`REFRESH` pivots so rounding cannot accumulate.
    """
    k, rows = tight.shape
    width = k + rows + 1
    slots = ring.shape[0]
    full = np.zeros((rows, width))
    full[:, :k] = tight.T
    for r in range(rows):
        full[r, k + r] = 1.0
        full[r, -1] = 1.0
    matrix = np.empty((rows, rows))
    in_basis = np.zeros(k + rows, dtype=np.bool_)
    limit = head + steps
    while head < count and head < limit:
        basis = bases[head]
        slot = head % slots
        if owner[slot] == head and depth[slot] < REFRESH:
            tableau = ring[slot].copy()
            level = depth[slot]
        else:
            for r in range(rows):
                matrix[:, r] = full[:, basis[r]]
            tableau = np.linalg.solve(matrix, full)
            level = 0
        owner[slot] = -1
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
            place = _slot(table, key)
            if table[place] == key or count >= max_bases:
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
            table[place] = key
            if count - head < slots:  # its ring slot is free: keep its tableau, one pivot away
                child = count % slots
                pivot = tableau[row, entering]
                for c in range(width):
                    ring[child, row, c] = tableau[row, c] / pivot
                for r in range(rows):
                    if r == row:
                        continue
                    factor = tableau[r, entering]
                    for c in range(width):
                        ring[child, r, c] = tableau[r, c] - factor * ring[child, row, c]
                owner[child] = count
                depth[child] = level + 1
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
        # tableaux of waiting bases: a ring grown with the queue, up to RING_BYTES
        self.max_slots = int(max(64, min(MAX_RING, RING_BYTES // (8 * rows * (k + rows + 1)))))
        slots = min(1024, self.max_slots)
        self.ring = np.empty((slots, rows, k + rows + 1))
        self.owner = np.full(slots, -1, dtype=np.int64)
        self.depth = np.zeros(slots, dtype=np.int64)

    @property
    def done(self) -> bool:
        return self.head >= self.count

    def advance(self, steps: int) -> None:
        slots = len(self.owner)
        if 2 * (self.count - self.head) > slots and slots < self.max_slots:
            self._grow_ring(min(4 * slots, self.max_slots))
        self.bases, self.keys, self.points, self.table, self.count, self.head = _walk(
            self.tight,
            self.bases,
            self.keys,
            self.points,
            self.table,
            self.count,
            self.head,
            steps,
            self.max_bases,
            self.ring,
            self.owner,
            self.depth,
        )

    def _grow_ring(self, slots: int) -> None:
        """A bigger tableau ring, the tableaux kept so far moved to their new slots."""
        waiting = np.arange(self.head, self.count)
        old = waiting % len(self.owner)
        kept = waiting[self.owner[old] == waiting]
        ring = np.empty((slots, *self.ring.shape[1:]))
        owner = np.full(slots, -1, dtype=np.int64)
        depth = np.zeros(slots, dtype=np.int64)
        ring[kept % slots] = self.ring[kept % len(self.owner)]
        owner[kept % slots] = kept
        depth[kept % slots] = self.depth[kept % len(self.owner)]
        self.ring, self.owner, self.depth = ring, owner, depth

    def vertices(self) -> np.ndarray:
        """The non-zero vertices of the processed bases."""
        points = self.points[1 : self.head]
        return points[points.sum(axis=1) > 0]


def _label_masks(points: np.ndarray, slack: np.ndarray, zero_first: bool) -> tuple[np.ndarray, np.ndarray]:
    """Bit masks of labels and the label count of each vertex."""
    zero = points <= TOLERANCE
    tight = slack >= 1 - TOLERANCE
    labels = np.concatenate([zero, tight] if zero_first else [tight, zero], axis=1)
    return labels, labels.sum(axis=1)


class _Vertices:
    """One polytope's vertices found so far: the walk, and the distinct vertices with their labels.

    Only a vertex with more than ``size`` labels can be reached from several bases, so only those are
    de-duplicated (against every such vertex seen before: a nondegenerate game's hundreds of thousands
    of vertices are never sorted).
    """

    def __init__(self, tight: np.ndarray, size: int, zero_first: bool, max_bases: int) -> None:
        self.walk = _Walk(tight, max_bases)
        self.tight, self.size, self.zero_first = tight, size, zero_first
        self.taken = 1  # bases whose vertex is in the lists below (the origin is never a vertex)
        self.points: list[np.ndarray] = []
        self.labels: list[np.ndarray] = []
        self.rich_seen: set[bytes] = set()
        self.degenerate = False

    def take_new(self) -> tuple[np.ndarray, np.ndarray]:
        """The distinct vertices of the bases processed since the last call, and their labels."""
        points = self.walk.points[self.taken : self.walk.head]
        self.taken = self.walk.head
        points = points[points.sum(axis=1) > 0]
        labels, count = _label_masks(points, points @ self.tight, self.zero_first)
        rich = np.flatnonzero(count > self.size)
        if len(rich):
            self.degenerate = True
            keys = np.round(points[rich] / 1e-7).astype(np.int64)
            keep = np.ones(len(points), dtype=bool)
            seen = self.rich_seen
            for k, row in zip(rich.tolist(), keys, strict=True):  # the first basis of each vertex, in any batch
                signature = row.tobytes()
                if signature in seen:
                    keep[k] = False
                else:
                    seen.add(signature)
            points, labels = points[keep], labels[keep]
        self.points.append(points)
        self.labels.append(labels)
        return points, labels

    def all(self) -> tuple[np.ndarray, np.ndarray]:
        """Every distinct vertex taken so far, and its labels."""
        if not self.points:
            k, rows = self.tight.shape
            return np.zeros((0, k)), np.zeros((0, k + rows), dtype=bool)
        if len(self.points) > 1:
            self.points, self.labels = [np.concatenate(self.points)], [np.concatenate(self.labels)]
        return self.points[0], self.labels[0]


class Enumeration:
    """All extreme equilibria of the bimatrix game ``(A, B)`` of *payoffs*, found batch by batch.

    Iterate :meth:`batches` for the equilibria as they are found (each batch new ones); afterwards
    ``degenerate`` says whether the game is degenerate (as far as enumerated) and ``complete``
    whether every vertex was enumerated (False when ``deadline`` passed or a walk reached
    ``max_bases`` bases: the equilibria found are true ones, not necessarily all).

    Both polytopes are walked in alternating slices. The vertices found since the last batch are
    matched against all vertices of the other polytope whenever the number of bases walked has
    doubled, or ``every`` seconds (and later half the time spent so far) have passed, and at the end —
    so matching runs only logarithmically often, and a long enumeration reports what it has after
    ``every`` seconds, then at 2, 3, 4.5, ... times that (``every=0``: after every slice;
    ``every=None``: one matching, at the end).
    """

    def __init__(
        self,
        payoff_a: np.ndarray,
        payoff_b: np.ndarray,
        deadline: float | None = None,
        max_bases: int = MAX_BASES,
        *,
        every: float | None = 0.25,
    ) -> None:
        a, b = _rescale(np.asarray(payoff_a, float)), _rescale(np.asarray(payoff_b, float))
        self.m, self.n = m, n = a.shape
        if m + n > MAX_LABELS:
            raise ValueError(f"vertex enumeration takes m + n <= {MAX_LABELS} strategies; got {m} + {n}")
        _compiled_if_it_pays(m, n)  # run_solver has done it before its clock (prepare_for); direct callers here
        self.deadline, self.max_bases, self.every = deadline, int(max_bases), every
        # x with B^T x <= 1, labels [x_i = 0 | (B^T x)_j = 1]; y with A y <= 1, labels [(A y)_i = 1 | y_j = 0]
        self.polytopes = (_Vertices(b, m, True, max_bases), _Vertices(a.T, n, False, max_bases))
        self.degenerate = False
        self.complete = True

    def batches(self) -> Iterator[tuple[np.ndarray, np.ndarray]]:
        """Yield ``(xs, ys)``: rows of new equilibrium strategies (probability vectors), once each."""
        p, q = self.polytopes
        walks = (p.walk, q.walk)
        started = last = time.monotonic()
        matched_at = 1
        size = SLICE if active() else PLAIN_SLICE
        while not all(w.done for w in walks):
            if self.deadline is not None and time.monotonic() > self.deadline:
                self.complete = False
                break
            for w in walks:
                if not w.done:
                    w.advance(size)
            if all(w.done for w in walks):
                break  # the final matching below takes everything
            walked = walks[0].count + walks[1].count
            now = time.monotonic()
            # the interval grows with the time spent (half of it), so long walks match only log-many times
            due = self.every is not None and now - last >= (self.every and max(self.every, 0.5 * (now - started)))
            if self.every is not None and (walked >= 2 * matched_at or due):
                found = self._match()
                matched_at, last = walked, time.monotonic()
                if len(found[0]):
                    yield found
        self.complete = self.complete and all(w.count < self.max_bases for w in walks)
        found = self._match()
        self.degenerate = p.degenerate or q.degenerate
        if len(found[0]):
            yield found

    def _match(self) -> tuple[np.ndarray, np.ndarray]:
        """Equilibria among the vertices taken since the last call and all those taken before."""
        p, q = self.polytopes
        old_p, old_labels_p = p.all()
        new_p, new_labels_p = p.take_new()
        new_q, new_labels_q = q.take_new()
        all_q, all_labels_q = q.all()
        xs, ys = [], []
        if len(new_p) and len(all_q):  # new x with every y (the new ones included)
            pairs = _matching_pairs(new_labels_p, all_labels_q, self.m, self.n)
            xs.append(new_p[pairs[:, 0]])
            ys.append(all_q[pairs[:, 1]])
        if len(old_p) and len(new_q):  # the x found before with the new y
            pairs = _matching_pairs(old_labels_p, new_labels_q, self.m, self.n)
            xs.append(old_p[pairs[:, 0]])
            ys.append(new_q[pairs[:, 1]])
        if not xs:
            return np.zeros((0, self.m)), np.zeros((0, self.n))
        x, y = np.concatenate(xs), np.concatenate(ys)
        return x / x.sum(axis=1, keepdims=True), y / y.sum(axis=1, keepdims=True)


def extreme_equilibria(
    payoff_a: np.ndarray, payoff_b: np.ndarray, deadline: float | None = None, max_bases: int = MAX_BASES
) -> tuple[list[tuple[np.ndarray, np.ndarray]], bool, bool]:
    """All extreme equilibria of the bimatrix game ``(A, B)`` of *payoffs* (:class:`Enumeration`, collected).

    Returns
    -------
    equilibria : list of (x, y)
        Probability vectors, smallest supports first, then by the supports: an order that does not
        depend on the walk.
    degenerate : bool
        Whether the game is degenerate (some vertex carries too many labels; as far as enumerated).
    complete : bool
        False when the deadline or ``max_bases`` stopped the enumeration.
    """
    enumeration = Enumeration(payoff_a, payoff_b, deadline, max_bases)
    batches = list(enumeration.batches())
    if not batches:
        return [], enumeration.degenerate, enumeration.complete
    xs, ys = np.concatenate([x for x, _ in batches]), np.concatenate([y for _, y in batches])
    return list(zip(*_by_support(xs, ys), strict=True)), enumeration.degenerate, enumeration.complete


def _by_support(xs: np.ndarray, ys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The pairs sorted by total support size, then by the supports as bit masks."""
    m, n = xs.shape[1], ys.shape[1]
    support_x, support_y = (xs > 0) @ (1 << np.arange(m)), (ys > 0) @ (1 << np.arange(n))
    order = np.lexsort((support_y, support_x, (xs > 0).sum(axis=1) + (ys > 0).sum(axis=1)))
    return xs[order], ys[order]


def _matching_pairs(labels_p: np.ndarray, labels_q: np.ndarray, m: int, n: int) -> np.ndarray:
    """Index pairs ``(i, j)`` whose labels cover all ``m + n``, sorted; no test of every pair."""
    weights = np.int64(1) << np.arange(m + n, dtype=np.int64)
    mask_p, mask_q = labels_p.astype(np.int64) @ weights, labels_q.astype(np.int64) @ weights
    everything = (np.int64(1) << (m + n)) - 1
    if len(mask_p) * len(mask_q) <= 4096:  # few vertices: test every pair at once (simple and rich alike)
        return np.stack(np.nonzero((mask_p[:, None] | mask_q[None, :]) == everything), axis=1)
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


#: Whether :meth:`VertexEnumeration.prepare` has run the compiled walk once in this process.
_prepared = False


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
        """Compile (or load the compiled) walk before the timed call, if compiled code is on (once per process)."""
        global _prepared
        if not _prepared and active():
            _Walk(np.ones((1, 1)), 2).advance(1)
            _prepared = True

    def prepare_for(self, game: MetaGame) -> None:
        """Above :data:`COMPILE_ABOVE` profiles, switch compiled code on and load the walk before the timed call."""
        if game.num_players == 2 and _compiled_if_it_pays(*game.shape):
            self.prepare()

    def solve(self, game: MetaGame, *, seed: int = 0, deadline: float | None = None) -> SolverOutput:
        """Every extreme equilibrium (``seed`` unused); at the deadline, those found so far, not converged."""
        game.require_complete(f"solver {self.name!r}")
        payoffs = game.payoffs
        enumeration = Enumeration(payoffs[..., 0], payoffs[..., 1], deadline, self.max_bases)
        batches = list(enumeration.batches())
        profiles = []
        if batches:
            xs, ys = _by_support(np.concatenate([x for x, _ in batches]), np.concatenate([y for _, y in batches]))
            profiles = [[x, y] for x, y in zip(xs, ys, strict=True)]
        notes = self._notes(enumeration, len(profiles)) + plain_code_note(*game.shape)
        return SolverOutput(profiles, converged=enumeration.complete, notes=notes)

    def solve_stream(self, game: MetaGame, *, seed: int = 0, deadline: float | None = None) -> Iterator[SolverOutput]:
        """:meth:`solve` in parts: each batch of new equilibria as the walks find them (``StreamsAnswers``).

        The last part holds the verdict: ``converged`` False and a note when the enumeration stopped early.
        """
        game.require_complete(f"solver {self.name!r}")
        payoffs = game.payoffs
        enumeration = Enumeration(payoffs[..., 0], payoffs[..., 1], deadline, self.max_bases)
        found = 0
        for xs, ys in enumeration.batches():
            found += len(xs)
            yield SolverOutput([[x, y] for x, y in zip(xs, ys, strict=True)], converged=True)
        notes = self._notes(enumeration, found) + plain_code_note(*game.shape)
        yield SolverOutput([], converged=enumeration.complete, notes=notes)

    def _notes(self, enumeration: Enumeration, found: int) -> list[str]:
        notes = []
        if not enumeration.complete:
            deadline = enumeration.deadline
            why = (
                "the time limit passed"
                if deadline is not None and time.monotonic() > deadline
                else f"a polytope has more than max_bases = {self.max_bases:,} bases"
            )
            notes.append(
                f"incomplete: {why}; these {found} equilibria are those among the vertices enumerated so far, not all"
            )
        if enumeration.degenerate:
            notes.append("the game is degenerate: equilibria form connected sets; these are their extreme points")
        return notes
