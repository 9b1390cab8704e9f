"""Small-support search for N-player Nash equilibria, exact (closed-form, vectorised).

Porter, Nudelman and Shoham (2008) observed that equilibria of most games, random ones
especially, have small and balanced supports, so a search that tries supports smallest
first finds one quickly. This solver tries, in that order:

1. **pure profiles** (every pure equilibrium, by checking all profiles at once);
2. **two players mixing two strategies each**, every other player pure: each mixer's
   indifference between its two strategies is linear in the other mixer's probability, so each
   candidate support is solved in closed form;
3. **three players mixing two strategies each**, every other player pure: the indifferences are
   bilinear; eliminating two probabilities leaves one quadratic per support, solved in closed form
   (both roots).

Every candidate support of a class is solved at once (numpy over all supports and all pure
profiles of the others), then checked player by player — a mixer's strategies outside its
support and every pure player's alternatives — and the survivors are returned: exact equilibria
(regret ~1e-15 of the cost range), no iteration, no random choice. The search stops at the first
class that holds an equilibrium and returns all of that class's. When no class holds one (the
game's equilibria all have larger supports) the solver says so and falls back to
``replicator-newton`` (replicator dynamics with Newton's method on the indifference equations of
its supports), which is not exact and may fail.

Reference: R. Porter, E. Nudelman, Y. Shoham, "Simple search methods for finding a Nash
equilibrium", Games and Economic Behavior 63 (2008) 642-662 (the support order; the closed-form
solves here replace their general feasibility programs for the small classes).
"""

from __future__ import annotations

import itertools
import time

import numpy as np

from egta_core.games.metagame import MetaGame, pure_equilibrium_indices
from egta_core.solving.contract import SolverOutput
from egta_core.solving.iterative import flag_option

#: A candidate is kept when every player's regret is at most this fraction of the cost range.
ACCEPT = 1e-9
#: Probabilities this far outside [0, 1] (rounding of the closed-form solves) still count as inside.
SLACK = 1e-12


def _pairs(n: int) -> np.ndarray:
    """Every 2-strategy support of a player with ``n`` strategies, shape ``(n (n-1) / 2, 2)``."""
    return np.array(list(itertools.combinations(range(n), 2)), dtype=np.int64).reshape(-1, 2)


def _inside(*probabilities: np.ndarray) -> np.ndarray:
    ok = np.ones(probabilities[0].shape, dtype=bool)
    for p in probabilities:
        ok &= (p >= -SLACK) & (p <= 1 + SLACK)
    return ok


class _Layout:
    """The cost tensors of one mixer set, with the pure ("rest") players' axes first."""

    def __init__(self, costs: np.ndarray, mixers: tuple[int, ...]) -> None:
        players = costs.ndim - 1
        self.shape = costs.shape[:-1]
        self.mixers = mixers
        self.rest = tuple(k for k in range(players) if k not in mixers)
        order = [*self.rest, *mixers]
        # X[t]: player t's costs, axes (rest players..., mixers...)
        self.tensors = [np.moveaxis(costs[..., t], order, range(players)) for t in range(players)]
        rest_shape = tuple(self.shape[k] for k in self.rest)
        self.rest_count = int(np.prod(rest_shape, dtype=np.int64))
        if rest_shape:
            self.rest_index = np.array(np.unravel_index(np.arange(self.rest_count), rest_shape), dtype=np.int64).T
        else:  # every player mixes: one (empty) pure part
            self.rest_index = np.zeros((1, 0), dtype=np.int64)
        self.flat = [x.reshape(self.rest_count, *(self.shape[m] for m in mixers)) for x in self.tensors]

    def regrets_of(self, player: int, rest_rows: np.ndarray, supports: np.ndarray, weights: np.ndarray) -> np.ndarray:
        """``player``'s regret in each candidate.

        ``rest_rows`` (C,) index the pure players' profile; ``supports`` (C, m, 2) and ``weights``
        (C, m, 2) the mixers' two strategies and their probabilities.
        """
        count = len(rest_rows)
        n = self.shape[player]
        own_is_mixer = player in self.mixers
        others = [m for m in range(len(self.mixers)) if self.mixers[m] != player]
        corner_axes = {m: 2 + position for position, m in enumerate(others)}
        ndim = 2 + len(others)

        def placed(values: np.ndarray, axis: int) -> np.ndarray:
            shape = [1] * ndim
            shape[0] = count
            shape[axis] = values.shape[1]
            return values.reshape(shape)

        index = []
        rest_of = self.rest_index[rest_rows]  # (C, len(rest))
        for position, k in enumerate(self.rest):
            if k == player:
                index.append(np.arange(n).reshape([1, n] + [1] * (ndim - 2)))
            else:
                index.append(rest_of[:, position].reshape([count] + [1] * (ndim - 1)))
        for m, k in enumerate(self.mixers):
            if k == player:
                index.append(np.arange(n).reshape([1, n] + [1] * (ndim - 2)))
            else:
                index.append(placed(supports[:, m, :], corner_axes[m]))
        values = self.tensors[player][tuple(index)]  # (C, n, 2, ..., 2)
        for m in others:
            values = values * placed(weights[:, m, :], corner_axes[m])
        expected = values.reshape(count, n, -1).sum(axis=2)  # (C, n): each own strategy's expected cost
        if own_is_mixer:
            m = self.mixers.index(player)
            mine = supports[:, m, :]
            own = (expected[np.arange(count), mine[:, 0]] * weights[:, m, 0]) + (
                expected[np.arange(count), mine[:, 1]] * weights[:, m, 1]
            )
        else:
            own = expected[np.arange(count), rest_of[:, self.rest.index(player)]]
        return own - expected.min(axis=1)


def _check(
    layout: _Layout, rest_rows: np.ndarray, supports: np.ndarray, weights: np.ndarray, tolerance: float
) -> np.ndarray:
    """Indices of the candidates where no player gains more than ``tolerance``; mixers checked first."""
    keep = np.arange(len(rest_rows))
    for player in (*layout.mixers, *layout.rest):
        if not len(keep):
            break
        regret = layout.regrets_of(player, rest_rows[keep], supports[keep], weights[keep])
        keep = keep[regret <= tolerance]
    return keep


def _profiles(
    layout: _Layout, rest_rows: np.ndarray, supports: np.ndarray, weights: np.ndarray
) -> list[list[np.ndarray]]:
    out = []
    rest_of = layout.rest_index[rest_rows]
    for c in range(len(rest_rows)):
        profile: list[np.ndarray] = [np.empty(0)] * len(layout.shape)
        for position, k in enumerate(layout.rest):
            profile[k] = np.eye(layout.shape[k])[rest_of[c, position]]
        for m, k in enumerate(layout.mixers):
            x = np.zeros(layout.shape[k])
            x[supports[c, m]] = np.clip(weights[c, m], 0.0, 1.0)
            profile[k] = x / x.sum()
        out.append(profile)
    return out


#: Candidate supports solved per batch (bounds the memory of one batch to some tens of MB).
BATCH = 1 << 17


def two_mixer_equilibria(costs: np.ndarray, mixers: tuple[int, ...], tolerance: float) -> list[list[np.ndarray]]:
    """Equilibria where ``mixers`` each mix two strategies and every other player is pure."""
    layout = _Layout(costs, mixers)
    i, j = mixers
    first, second = _pairs(layout.shape[i]), _pairs(layout.shape[j])
    step = max(1, BATCH // (len(first) * len(second)))
    found: list[list[np.ndarray]] = []
    for start in range(0, layout.rest_count, step):
        A, B = layout.flat[i][start : start + step], layout.flat[j][start : start + step]  # (R, n_i, n_j)
        # i indifferent between first[u]: its cost difference against each of j's strategies
        dA = A[:, first[:, 0], :] - A[:, first[:, 1], :]  # (R, U, n_j)
        d0, d1 = dA[:, :, second[:, 0]], dA[:, :, second[:, 1]]  # (R, U, V)
        dB = B[:, :, second[:, 0]] - B[:, :, second[:, 1]]  # (R, n_i, V)
        e0, e1 = dB[:, first[:, 0], :], dB[:, first[:, 1], :]  # (R, U, V)
        with np.errstate(divide="ignore", invalid="ignore"):
            q = d1 / (d1 - d0)  # j's probability of second[v, 0]
            p = e1 / (e1 - e0)  # i's probability of first[u, 0]
        rows, u, v = np.nonzero(_inside(p, q))
        if not len(rows):
            continue
        p, q = p[rows, u, v], q[rows, u, v]
        rows = rows + start
        supports = np.stack([first[u], second[v]], axis=1)
        weights = np.stack([np.stack([p, 1 - p], axis=1), np.stack([q, 1 - q], axis=1)], axis=1)
        keep = _check(layout, rows, supports, weights, tolerance)
        found += _profiles(layout, rows[keep], supports[keep], weights[keep])
    return found


def _bilinear(difference: np.ndarray, first: np.ndarray, second: np.ndarray) -> tuple[np.ndarray, ...]:
    """``f(s, t) = a + b s + c t + d s t`` over two other mixers' supports, from a cost-difference table.

    ``difference`` has shape (R, U, n_a, n_b); ``s`` is the probability of ``first[:, 0]``, ``t`` of
    ``second[:, 0]``. Returns ``a, b, c, d``, each (R, U, V_a, V_b).
    """
    v = difference[:, :, first[:, 0], :]
    w = difference[:, :, first[:, 1], :]
    v00, v01 = v[..., second[:, 0]], v[..., second[:, 1]]
    v10, v11 = w[..., second[:, 0]], w[..., second[:, 1]]
    return v11, v01 - v11, v10 - v11, v00 - v01 - v10 + v11


def three_mixer_equilibria(costs: np.ndarray, mixers: tuple[int, ...], tolerance: float) -> list[list[np.ndarray]]:
    """Equilibria where ``mixers`` each mix two strategies and every other player is pure."""
    layout = _Layout(costs, mixers)
    P = [_pairs(layout.shape[m]) for m in mixers]
    per_rest = len(P[0]) * len(P[1]) * len(P[2])
    rest_step = max(1, BATCH // per_rest)
    pair_step = max(1, BATCH // (len(P[1]) * len(P[2])))
    found: list[list[np.ndarray]] = []
    for start in range(0, layout.rest_count, rest_step):
        X = [layout.flat[m][start : start + rest_step] for m in mixers]  # each (R, n_i, n_j, n_k)
        for first in range(0, len(P[0]), pair_step if rest_step == 1 else len(P[0])):
            P0 = P[0][first : first + pair_step] if rest_step == 1 else P[0]
            found += _three_mixer_batch(layout, X, [P0, P[1], P[2]], tolerance, start)
    return found


def _three_mixer_batch(
    layout: _Layout, X: list[np.ndarray], P: list[np.ndarray], tolerance: float, rest_start: int
) -> list[list[np.ndarray]]:
    """One batch of :func:`three_mixer_equilibria`: rest rows from ``rest_start``, first mixer's supports ``P[0]``."""
    # f1(q, r): the first mixer's cost difference over its support, bilinear in the second's q and the
    # third's r; every coefficient array has axes (R, u1, u2, u3)
    D1 = X[0][:, P[0][:, 0]] - X[0][:, P[0][:, 1]]  # (R, U1, n_j, n_k)
    a1, b1, c1, d1 = _bilinear(D1, P[1], P[2])
    D2 = np.moveaxis(X[1], 2, 1)  # (R, n_j, n_i, n_k)
    D2 = D2[:, P[1][:, 0]] - D2[:, P[1][:, 1]]  # (R, U2, n_i, n_k)
    a2, b2, c2, d2 = (np.transpose(x, (0, 2, 1, 3)) for x in _bilinear(D2, P[0], P[2]))  # f2(p, r)
    D3 = np.moveaxis(X[2], 3, 1)  # (R, n_k, n_i, n_j)
    D3 = D3[:, P[2][:, 0]] - D3[:, P[2][:, 1]]  # (R, U3, n_i, n_j)
    a3, b3, c3, d3 = (np.transpose(x, (0, 2, 3, 1)) for x in _bilinear(D3, P[0], P[1]))  # f3(p, q)
    # p = -(a2 + c2 r) / (b2 + d2 r), q = -(a1 + c1 r) / (b1 + d1 r); f3(p, q) = 0 times both denominators:
    quadratic = a3 * d2 * d1 - b3 * c2 * d1 - c3 * c1 * d2 + d3 * c2 * c1
    linear = a3 * (b2 * d1 + d2 * b1) - b3 * (a2 * d1 + c2 * b1) - c3 * (a1 * d2 + c1 * b2) + d3 * (a2 * c1 + c2 * a1)
    constant = a3 * b2 * b1 - b3 * a2 * b1 - c3 * a1 * b2 + d3 * a2 * a1
    found: list[list[np.ndarray]] = []
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        discriminant = linear * linear - 4 * quadratic * constant
        root = np.sqrt(np.where(discriminant >= 0, discriminant, np.nan))
        flat = np.abs(quadratic) <= 1e-12 * (np.abs(linear) + np.abs(constant))
        for sign in (1.0, -1.0):
            if sign < 0:  # a linear equation has one root
                r = np.where(flat, np.nan, (-linear - root) / (2 * quadratic))
            else:
                r = np.where(flat, -constant / linear, (-linear + root) / (2 * quadratic))
            p = -(a2 + c2 * r) / (b2 + d2 * r)
            q = -(a1 + c1 * r) / (b1 + d1 * r)
            rows, u1, u2, u3 = np.nonzero(_inside(p, q, r))
            if not len(rows):
                continue
            probabilities = [x[rows, u1, u2, u3] for x in (p, q, r)]
            supports = np.stack([P[0][u1], P[1][u2], P[2][u3]], axis=1)
            weights = np.stack([np.stack([x, 1 - x], axis=1) for x in probabilities], axis=1)
            rows = rows + rest_start
            keep = _check(layout, rows, supports, weights, tolerance)
            found += _profiles(layout, rows[keep], supports[keep], weights[keep])
    return found


def small_support_equilibria(
    game: MetaGame, *, deadline: float | None = None
) -> tuple[list[list[np.ndarray]], np.ndarray | None, str]:
    """Equilibria of the smallest support class that has one: ``(mixed, pure_rows, class)``.

    ``class`` is ``"pure"``, ``"two mixers"``, ``"three mixers"``, ``""`` (none found) or
    ``"timeout"``.
    """
    costs = game.costs
    players = game.num_players
    found = pure_equilibrium_indices(costs, scale=game.cost_scale)
    if len(found[0]):
        return [], np.stack(found, axis=1), "pure"
    tolerance = ACCEPT * game.cost_scale
    for size, solve, kind in ((2, two_mixer_equilibria, "two mixers"), (3, three_mixer_equilibria, "three mixers")):
        mixed: list[list[np.ndarray]] = []
        for mixers in itertools.combinations(range(players), size):
            if deadline is not None and time.monotonic() > deadline:
                return mixed, None, kind if mixed else "timeout"
            if all(game.shape[m] >= 2 for m in mixers):
                mixed += solve(costs, mixers, tolerance)
        if mixed:
            return mixed, None, kind
    return [], None, ""


class SupportSearch:
    """Exact N-player Nash equilibria by small-support search; ``replicator-newton`` beyond (see the module)."""

    name = "support-search"
    summary = "small supports first (pure, then 2 or 3 players mixing 2 strategies), solved in closed form (N players)"
    requirement = "any complete game with 2 or more players"
    checks_deadline = True

    def __init__(self, *, fallback: bool = True, **fallback_parameters) -> None:
        from .replicator_newton import ReplicatorNewton

        self.fallback = flag_option("fallback", fallback)
        self.fallback_parameters = fallback_parameters
        # built now, so a bad fallback option (starts=0) is refused before any solve, not when used
        self.fallback_solver = ReplicatorNewton(**fallback_parameters)

    def supports(self, game: MetaGame) -> bool:
        """Games of 2 or more players (a 1-player game's answers are its pure optima)."""
        return game.num_players >= 2

    def solve(self, game: MetaGame, *, seed: int = 0, deadline: float | None = None) -> SolverOutput:
        """The equilibria of the smallest support class that has one; else the fallback's answer."""
        game.require_complete(f"solver {self.name!r}")
        mixed, pure, found = small_support_equilibria(game, deadline=deadline)
        if found == "pure":
            return SolverOutput([], converged=True, notes=["pure equilibria"], pure=pure)
        if mixed:
            return SolverOutput(mixed, converged=True, notes=[f"supports: {found}, each mixing 2 strategies"])
        if found == "timeout":
            return SolverOutput(
                [], converged=False, notes=["the time limit passed before any support class held an equilibrium"]
            )
        note = "no equilibrium with pure players and at most 3 players mixing 2 strategies each"
        if not self.fallback:
            return SolverOutput([], converged=False, notes=[note])
        output = self.fallback_solver.solve(game, seed=seed, deadline=deadline)
        output.notes.insert(0, f"{note}: replicator-newton was used")
        return output
