"""Lemke–Howson: one exact Nash equilibrium of a 2-player game, by complementary pivoting.

The game is read as payoffs ``A = max(C1) - C1 + 1`` and ``B = max(C2) - C2 + 1`` (every entry
≥ 1, so both best-response polytopes are bounded):

- ``P = {x >= 0 : B^T x <= 1}`` (player 1's mixtures, scaled; labels ``0 .. m-1`` for ``x_i = 0``,
  ``m + j`` for a tight column ``j``) and ``Q = {y >= 0 : A y <= 1}`` (labels ``i`` for a tight
  row, ``m + j`` for ``y_j = 0``), each a dictionary (tableau) whose columns are indexed by label.
- From the artificial equilibrium ``(0, 0)`` the variable of the dropped label enters its
  tableau; the variable that leaves has a label the other tableau now lacks twice, so *that*
  label's variable enters there; and so on, until the dropped label itself leaves. The pair is
  then completely labelled: normalised, a Nash equilibrium.
- The leaving row is chosen by the **lexicographic** minimum-ratio rule (right-hand side, then
  the columns of the starting basis, each divided by the pivot column), which keeps every basis
  distinct in degenerate games: the path never cycles.

Floating-point pivoting leaves regrets of ~1e-15 of the cost range (at most 3.8e-15 over 2,000
random games up to 16x16); an answer above :data:`POLISH_ABOVE` is *polished*: the indifference
equations on its support are solved directly (least squares) and the polished profile kept if it
is a valid distribution with no larger regret. The pivoting loop is compiled
with numba once compiled code is on in the process (:mod:`egta_core.jit`: a one-off ``egta solve`` of a
small game runs it as plain Python, under a millisecond on 8x8; same numbers).

``labels="first"`` (the default) walks from label 0 only — one equilibrium, the fast path; a
path that fails (a numerical breakdown; never observed) falls through to the next label.
``labels="all"`` walks from every one of the ``m + n`` labels and returns the distinct
equilibria reached (a subset of all equilibria; use ``vertex-enumeration`` for every one).
"""

from __future__ import annotations

import time

import numpy as np

from egta_core.errors import EgtaError
from egta_core.games.metagame import MetaGame
from egta_core.jit import COMPILED, active, njit  # noqa: F401 - COMPILED: whether the pivoting loop can be compiled
from egta_core.solving.contract import SolverOutput

#: Pivot entries at or below this (relative to the tableau's scale, which starts at 1) are zero.
PIVOT_TOLERANCE = 1e-12


@njit(cache=True)
def leaving_row(tableau, column, lex_start, lex_count, tolerance):  # pragma: no cover - compiled
    """The lexicographic minimum-ratio row of ``column`` (-1 if the column has no positive entry).

    Ratios of the last column (right-hand side) to ``column``; ties broken by the columns
    ``lex_start .. lex_start + lex_count - 1`` (the basis inverse's), entries and differences at or below
    ``tolerance`` counting as zero. Shared with vertex enumeration's walk. The best row's ratio is kept,
    not recomputed for every candidate.
    """
    rows, width = tableau.shape
    rhs = width - 1
    best = -1
    best_ratio = 0.0
    for r in range(rows):
        t = tableau[r, column]
        if t <= tolerance:
            continue
        ratio = tableau[r, rhs] / t
        if best < 0:
            best, best_ratio = r, ratio
            continue
        difference = ratio - best_ratio
        if difference < -tolerance:
            best, best_ratio = r, ratio
            continue
        if difference > tolerance:
            continue
        b = tableau[best, column]
        for k in range(lex_start, lex_start + lex_count):
            difference = tableau[r, k] / t - tableau[best, k] / b
            if difference < -tolerance:
                best, best_ratio = r, ratio
                break
            if difference > tolerance:
                break
    return best


@njit(cache=True)
def _pivot(tableau, basis, row, column, buffer):  # pragma: no cover - compiled
    """Pivot ``column`` into the basis at ``row``; returns the label that left.

    The normalised pivot row is copied to ``buffer`` first: the update then reads one array while it
    writes the other, so the compiler may vectorise the inner loop (no aliasing between them).
    """
    rows, width = tableau.shape
    scale = tableau[row, column]
    for k in range(width):
        value = tableau[row, k] / scale
        buffer[k] = value
        tableau[row, k] = value
    for r in range(rows):
        if r == row:
            continue
        factor = tableau[r, column]
        if factor != 0.0:
            for k in range(width):
                tableau[r, k] -= factor * buffer[k]
    leaving = basis[row]
    basis[row] = column
    return leaving


@njit(cache=True)
def _walk(costs, label, max_pivots, tolerance):  # pragma: no cover - compiled
    """The Lemke–Howson path from ``label``; returns ``(x, y, pivots)``, ``pivots = -1`` on failure.

    The tableaux are filled from the costs directly (the payoffs of :func:`_payoffs`, never stored)."""
    m, n = costs.shape[0], costs.shape[1]
    high_1, high_2, scale = _ranges(costs)
    total = m + n
    p_tableau = np.zeros((n, total + 1))
    q_tableau = np.zeros((m, total + 1))
    for i in range(m):
        q_tableau[i, i] = 1.0
        for j in range(n):
            q_tableau[i, m + j] = (high_1 - costs[i, j, 0]) * scale + 1.0
            p_tableau[j, i] = (high_2 - costs[i, j, 1]) * scale + 1.0
        q_tableau[i, total] = 1.0
    for j in range(n):
        p_tableau[j, m + j] = 1.0
        p_tableau[j, total] = 1.0
    p_basis = np.empty(n, dtype=np.int64)
    for j in range(n):
        p_basis[j] = m + j
    q_basis = np.empty(m, dtype=np.int64)
    for i in range(m):
        q_basis[i] = i
    buffer = np.empty(total + 1)
    entering = label
    in_p = label < m
    pivots = 0
    x = np.zeros(m)
    y = np.zeros(n)
    while pivots < max_pivots:
        pivots += 1
        if in_p:
            row = leaving_row(p_tableau, entering, m, n, tolerance)
            if row < 0:
                return x, y, -1
            leaving = _pivot(p_tableau, p_basis, row, entering, buffer)
        else:
            row = leaving_row(q_tableau, entering, 0, m, tolerance)
            if row < 0:
                return x, y, -1
            leaving = _pivot(q_tableau, q_basis, row, entering, buffer)
        if leaving == label:
            for r in range(n):
                if p_basis[r] < m:
                    x[p_basis[r]] = p_tableau[r, total]
            for r in range(m):
                if q_basis[r] >= m:
                    y[q_basis[r] - m] = q_tableau[r, total]
            return x, y, pivots
        entering = leaving
        in_p = not in_p
    return x, y, -1


@njit(cache=True)
def _ranges(costs):  # pragma: no cover - compiled
    """``(highest cost 1, highest cost 2, 1 / cost range)`` of a cost game ``(m, n, 2)``, in one pass."""
    m, n = costs.shape[0], costs.shape[1]
    high_1, low_1, high_2, low_2 = costs[0, 0, 0], costs[0, 0, 0], costs[0, 0, 1], costs[0, 0, 1]
    for i in range(m):
        for j in range(n):
            c1, c2 = costs[i, j, 0], costs[i, j, 1]
            high_1, low_1 = max(high_1, c1), min(low_1, c1)
            high_2, low_2 = max(high_2, c2), min(low_2, c2)
    span = max(high_1 - low_1, high_2 - low_2)
    if span <= 0.0:
        span = 1.0
    return high_1, high_2, 1.0 / span


@njit(cache=True)
def _payoffs(costs):  # pragma: no cover - compiled
    """Positive payoff matrices of a cost game ``(m, n, 2)`` (the one place this solver turns costs into
    payoffs: ``(highest - cost) / range + 1``, every entry in [1, 2] whatever the cost units)."""
    high_1, high_2, scale = _ranges(costs)
    m, n = costs.shape[0], costs.shape[1]
    A = np.empty((m, n))
    B = np.empty((m, n))
    for i in range(m):
        for j in range(n):
            A[i, j] = (high_1 - costs[i, j, 0]) * scale + 1.0
            B[i, j] = (high_2 - costs[i, j, 1]) * scale + 1.0
    return A, B


@njit(cache=True)
def _solve_from(costs, label, max_pivots, tolerance):  # pragma: no cover - compiled
    """The path from ``label``, the normalised pair and its regret (payoff units, range 1)."""
    x, y, pivots = _walk(costs, label, max_pivots, tolerance)
    if pivots < 0 or x.sum() <= 0.0 or y.sum() <= 0.0:
        return x, y, -1, np.inf
    x = np.maximum(x, 0.0)
    y = np.maximum(y, 0.0)
    x /= x.sum()
    y /= y.sum()
    # the regret in payoff units (range 1): a shift of the costs changes no difference, so from the costs
    scale = _ranges(costs)[2]
    m, n = costs.shape[0], costs.shape[1]
    best_1, own_1 = np.inf, 0.0
    for i in range(m):
        value = 0.0
        for j in range(n):
            value += costs[i, j, 0] * y[j]
        best_1 = min(best_1, value)
        own_1 += value * x[i]
    best_2, own_2 = np.inf, 0.0
    for j in range(n):
        value = 0.0
        for i in range(m):
            value += x[i] * costs[i, j, 1]
        best_2 = min(best_2, value)
        own_2 += value * y[j]
    regret = max(own_1 - best_1, own_2 - best_2) * scale
    return x, y, pivots, regret


#: A pair whose regret (relative to the cost range) is above this is polished (never needed on random games).
POLISH_ABOVE = 1e-13


def _regret(A: np.ndarray, B: np.ndarray, x: np.ndarray, y: np.ndarray) -> float:
    row, column = A @ y, x @ B
    return max(float(row.max() - x @ row), float(column.max() - column @ y))


def _polish(A: np.ndarray, B: np.ndarray, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Re-solve the indifference equations on the supports of ``(x, y)``; keep the better profile."""
    rows, columns = np.flatnonzero(x > 0), np.flatnonzero(y > 0)
    better = []
    for own, other, matrix in ((columns, rows, A), (rows, columns, B.T)):
        # the opponent's mixture over `other`... makes every strategy in `other` of this player indifferent
        block = matrix[np.ix_(other, own)]
        system = np.vstack([np.hstack([block, -np.ones((len(other), 1))]), np.append(np.ones(len(own)), 0.0)])
        target = np.append(np.zeros(len(other)), 1.0)
        solution = np.linalg.lstsq(system, target, rcond=None)[0]
        mixture = np.zeros(matrix.shape[1])
        mixture[own] = solution[:-1]
        better.append(mixture)
    y2, x2 = better
    if (x2 < 0).any() or (y2 < 0).any():
        return x, y
    x2, y2 = x2 / x2.sum(), y2 / y2.sum()
    return (x2, y2) if _regret(A, B, x2, y2) <= _regret(A, B, x, y) else (x, y)


def lemke_howson(game: MetaGame, label: int = 0) -> tuple[list[np.ndarray], int] | None:
    """The equilibrium the Lemke–Howson path from ``label`` reaches: ``([x, y], pivots)``, None on failure."""
    m, n = game.shape
    if not 0 <= label < m + n:
        raise EgtaError(f"label {label} is outside 0 .. {m + n - 1} (m + n labels for an {m}x{n} game)")
    costs = np.ascontiguousarray(game.costs, dtype=float)
    # every basis is visited at most once on a lexicographic path: C(m+n, n) bounds it; far fewer in practice
    x, y, pivots, regret = _solve_from(costs, label, 50 * (m + n) ** 2, PIVOT_TOLERANCE)
    if pivots < 0:
        return None
    if regret > POLISH_ABOVE:
        A, B = _payoffs(costs)
        x, y = _polish(A, B, x, y)
    return [x, y], int(pivots)


#: Whether :meth:`LemkeHowson.prepare` has run the compiled loop once in this process.
_prepared = False


class LemkeHowson:
    """One exact equilibrium of a 2-player game by Lemke–Howson with lexicographic pivoting."""

    name = "lemke-howson"
    summary = "one exact equilibrium of a 2-player game by Lemke-Howson, lexicographic pivoting (never cycles)"
    requirement = "exactly 2 players"
    checks_deadline = True

    def __init__(self, *, labels: str = "first") -> None:
        if labels not in ("first", "all"):
            raise EgtaError(f"labels must be 'first' or 'all', got {labels!r}")
        self.labels = labels

    def supports(self, game: MetaGame) -> bool:
        """Two-player games only."""
        return game.num_players == 2

    def prepare(self) -> None:
        """Compile (or load the compiled) pivoting loop before the timed call, if compiled code is on (once per
        process; :mod:`egta_core.jit` says when it is)."""
        global _prepared
        if not _prepared and active():
            _solve_from(np.ones((1, 1, 2)), 0, 4, PIVOT_TOLERANCE)
            _prepared = True

    def solve(self, game: MetaGame, *, seed: int = 0, deadline: float | None = None) -> SolverOutput:
        """The equilibrium from label 0 (``labels="first"``) or from every label (``"all"``); ``seed`` unused."""
        game.require_complete(f"solver {self.name!r}")
        m, n = game.shape
        found: list[list[np.ndarray]] = []
        failed = []
        for label in range(m + n):
            if deadline is not None and found and time.monotonic() > deadline:
                return SolverOutput(found, converged=True, notes=[f"time limit: walked {label} of {m + n} labels"])
            answer = lemke_howson(game, label)
            if answer is None:
                failed.append(label)
                continue
            found.append(answer[0])
            if self.labels == "first":
                break
        notes = [f"the path from label(s) {failed} broke down numerically"] if failed else []
        return SolverOutput(found, converged=bool(found), notes=notes)
