"""Discrete-time replicator dynamics (N players, several seeded starts).

The paper solves its meta-games with replicator dynamics. Each player's payoffs are
``max(cost_i) - cost_i`` rescaled to ``[margin, 1 + margin]`` (a per-player shift
and scale, which leaves every equilibrium unchanged and keeps all payoffs
positive, so the update never leaves the simplex — the failure the peers showed
when fed negated costs). One step, for every player ``i`` at once:

    x_i(s) <- x_i(s) * u_i(s, x_-i) / sum_t x_i(t) u_i(t, x_-i)

(Taylor & Jonker's discrete replicator equation), applied simultaneously to all
players and to all ``starts`` random starts as one batch. Starts: the uniform
profile and seeded Dirichlet draws.

On a role-symmetric game (:class:`~egta_core.games.role_symmetric.RoleSymmetricGame`) the same update runs
on role mixtures: ``u_r(s, x)`` is the rescaled payoff of one player of role ``r`` deviating
to ``s`` while everyone else plays ``x`` (each role's costs rescaled to ``[margin, 1 +
margin]``, so the update sees exactly what it sees on the game's full normal form restricted
to symmetric profiles).

**One population.** A symmetric two-player game — a role-symmetric game of one role with two players,
or a normal-form game whose two players share their strategies and ``C2 = C1ᵀ`` — asked for a
symmetric answer has one mixture ``x`` and one payoff matrix ``M`` (``M[s, t]``: the rescaled payoff of
``s`` against ``t``): the step is ``x <- x * (M x) / (x · M x)``, one matrix product for the whole batch
of starts. ``population="auto"`` (default) takes it for such a role-symmetric game (the caller asked for
role mixtures); ``population="one"`` takes it for a symmetric normal-form game too, its answers ``(x,
x)``; ``population="each"`` keeps one mixture per player. :func:`one_population_step` is the step
alone.
"""

from __future__ import annotations

import numpy as np

from egta_core.games.convention import positive_payoffs
from egta_core.games.metagame import MetaGame, deviation_costs
from egta_core.games.role_symmetric import RoleSymmetricGame
from egta_core.jit import njit
from egta_core.solving.contract import SolverOutput
from egta_core.solving.iterative import IterativeSolver


class ReplicatorDynamics(IterativeSolver):
    """Discrete-time replicator dynamics from several seeded starts (N players).

    Parameters
    ----------
    margin : float
        Smallest payoff after rescaling; smaller is faster and more aggressive.
    floor : float
        Probabilities are kept at least this large before renormalising, so a
        strategy driven to zero by rounding can come back.
    max_iterations, tolerance, starts, check_every
        See :class:`egta_core.solving.iterative.IterativeSolver`.
    """

    name = "replicator-dynamics"
    summary = "discrete-time replicator dynamics from seeded random starts (N players, the paper's solver)"

    def __init__(self, *, margin: float = 0.05, floor: float = 0.0, population: str = "auto", **loop) -> None:
        super().__init__(**loop)
        if margin <= 0:
            raise ValueError("margin must be positive")
        if population not in POPULATIONS:
            raise ValueError(f"population must be one of {', '.join(POPULATIONS)}, got {population!r}")
        self.margin = margin
        self.floor = floor
        self.population = population

    def _one_population_matrix(self, game: MetaGame | RoleSymmetricGame) -> np.ndarray | None:
        """``M`` of the one-population path when it applies (see the module docstring), else None."""
        if self.population == "each":
            return None
        if isinstance(game, RoleSymmetricGame):
            if game.num_roles != 1 or game.role_players[0] != 2:
                return None
            size = game.shape[0]
            eye = np.eye(size, dtype=np.int64)
            pairs = (eye[:, None, :] + eye[None, :, :]).reshape(size * size, size)  # one player on s, one on t
            rows = np.asarray(game.profile_indices(pairs)).reshape(size, size)
            costs = np.asarray(game.costs)[rows, np.arange(size)[:, None]]  # the cost of s against t
        else:
            if self.population != "one":
                return None
            if game.num_players != 2 or game.shape[0] != game.shape[1] or game.strategies[0] != game.strategies[1]:
                raise ValueError(
                    "population='one' needs a symmetric two-player game: both players with the same strategies"
                )
            costs = game.costs[:, :, 0]
            if not np.allclose(game.costs[:, :, 1], costs.T, rtol=0, atol=1e-12 * max(game.cost_scale, 1e-300)):
                raise ValueError(
                    "population='one' needs a symmetric game: the second player's costs are not C1 transposed"
                )
        high, low = float(costs.max()), float(costs.min())
        span = high - low if high > low else 1.0
        return np.ascontiguousarray((high - costs) / span + self.margin)

    def solve_role_symmetric(self, game: RoleSymmetricGame, *, seed: int, deadline: float | None) -> SolverOutput:
        """Replicator dynamics on role mixtures (every player of a role plays the role's mixture)."""
        return self.solve(game, seed=seed, deadline=deadline)

    def start(self, game: MetaGame | RoleSymmetricGame, rng: np.random.Generator):
        """Scaled positive payoffs (as negative 'costs' for the shared kernel) and initial mixes."""
        matrix = self._one_population_matrix(game)
        if matrix is not None:
            mixes = self.initial_profiles(game, rng)[0]
            return ("one", matrix, isinstance(game, RoleSymmetricGame)), [mixes]
        if isinstance(game, RoleSymmetricGame):
            bounds = []
            for r in range(game.num_roles):
                costs = game.costs[:, game.role_slice(r)]
                high, low = float(np.nanmax(costs)), float(np.nanmin(costs))
                bounds.append((high, high - low if high > low else 1.0))
            return (game, bounds), self.initial_profiles(game, rng)
        payoffs = positive_payoffs(game.costs, margin=0.0)
        spans = payoffs.max(axis=tuple(range(game.num_players)), keepdims=True)
        spans[spans == 0] = 1.0
        scaled = payoffs / spans + self.margin
        # deviation_costs contracts any tensor; feed it payoffs, read "costs" as payoffs.
        return np.ascontiguousarray(scaled), self.initial_profiles(game, rng)

    def step(self, game: MetaGame | RoleSymmetricGame, state, iteration: int):
        """One simultaneous replicator update of every player and start."""
        payoffs, mixes = state
        if isinstance(payoffs, tuple) and payoffs[0] == "one":
            return payoffs, [one_population_step(payoffs[1], mixes[0], self.floor)]
        if isinstance(payoffs, tuple):  # a role-symmetric game and each role's (highest cost, cost range)
            rs_game, bounds = payoffs
            deviations = rs_game.deviation_costs_batch(mixes)
            fitness = [(high - d) / span + self.margin for d, (high, span) in zip(deviations, bounds, strict=True)]
        else:
            fitness = deviation_costs(payoffs, mixes)
        updated = []
        for mix, fit in zip(mixes, fitness, strict=True):
            weights = mix * fit
            if self.floor:
                np.maximum(weights, self.floor, out=weights)
            weights /= weights.sum(axis=1, keepdims=True)
            updated.append(weights)
        return payoffs, updated

    def current(self, state):
        """The current mixes of every start (one population: the same mixture for both players of a
        normal-form game)."""
        payoffs, mixes = state
        if isinstance(payoffs, tuple) and payoffs[0] == "one" and not payoffs[2]:
            return [mixes[0], mixes[0]]
        return mixes


#: ``population=``: the one-population path where it applies to a role-symmetric game, always, never.
POPULATIONS = ("auto", "one", "each")


def one_population_step(matrix: np.ndarray, mixes: np.ndarray, floor: float = 0.0) -> np.ndarray:
    """One replicator step of one population: ``x <- x * (M x) / (x · M x)`` for each row of ``mixes``.

    ``matrix`` ``(S, S)`` positive payoffs (``M[s, t]``: ``s`` against ``t``); ``mixes`` ``(B, S)``, a
    batch of mixtures (or one, ``(S,)``). A compiled loop once compiled code is on (:mod:`egta_core.jit`).
    """
    if mixes.ndim == 1:
        return _step_one(matrix, mixes, float(floor))
    return _step_batch(matrix, mixes, float(floor))


@njit(cache=True)
def _step_one(matrix, x, floor):  # pragma: no cover - compiled
    size = x.shape[0]
    out = np.empty(size)
    total = 0.0
    for s in range(size):
        fitness = 0.0
        for t in range(size):
            fitness += matrix[s, t] * x[t]
        weight = x[s] * fitness
        if weight < floor:
            weight = floor
        out[s] = weight
        total += weight
    for s in range(size):
        out[s] /= total
    return out


@njit(cache=True)
def _step_batch(matrix, mixes, floor):  # pragma: no cover - compiled
    out = np.empty_like(mixes)
    for b in range(mixes.shape[0]):
        out[b] = _step_one(matrix, mixes[b], floor)
    return out
