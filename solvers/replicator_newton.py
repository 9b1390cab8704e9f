"""N-player Nash equilibria to machine precision: replicator dynamics, then Newton on the support.

Replicator dynamics finds *where* an equilibrium is (its support) quickly but converges slowly
(linearly, and slower still near the boundary); Newton's method on the equilibrium's equations
converges quadratically once it knows the support. So replicator dynamics runs from ``starts``
seeded starts as one batch, and every ``every`` iterations each start's current support — the
strategies played with probability above ``support`` times its player's largest — is tried once
(a support already tried is skipped): solve

    c_i(s, x_-i) = v_i   for every player i and s in S_i,     sum_{s in S_i} x_i(s) = 1

for the mixtures on the supports and the values ``v_i`` (``sum_i |S_i| + N`` equations and
unknowns; the Jacobian's blocks are :func:`egta_core.games.metagame.pair_costs`). The answer is kept if
every probability is ≥ 0 and no strategy off the support costs less than ``v_i`` — then it is a
Nash equilibrium up to rounding (regret ~1e-15 of the cost range), returned at once. If no
support qualifies within ``max_iterations``, the dynamics' best point is returned, not
converged, with a note.

Why this method: it is deterministic given the seed, needs no homotopy path-following machinery,
and is exact where it succeeds; its weakness is the dynamics' — a game whose every start stalls
far from an equilibrium is not solved (the benchmark counts how often that happens).
"""

from __future__ import annotations

import time

import numpy as np

from egta_core.games.metagame import MetaGame, deviation_costs, pair_costs
from egta_core.plugins.options import check_options
from egta_core.solving.contract import SolverOutput
from egta_core.solving.iterative import MAX_STARTS, number_option, whole_option

from .replicator_dynamics import ReplicatorDynamics


def polish(
    costs: np.ndarray, profile: list[np.ndarray], *, support: float = 1e-3, iterations: int = 30
) -> list[np.ndarray] | None:
    """The Nash equilibrium on the support of ``profile``, by Newton's method; None if there is none nearby."""
    players = len(profile)
    supports = [np.flatnonzero(x > support * x.max()) for x in profile]
    sizes = [len(s) for s in supports]
    offsets = np.concatenate([[0], np.cumsum(sizes)])
    unknowns = int(offsets[-1]) + players
    x = [p[s] / p[s].sum() for p, s in zip(profile, supports, strict=True)]
    full = [np.zeros(len(p)) for p in profile]

    def expand(parts: list[np.ndarray]) -> list[np.ndarray]:
        out = []
        for base, s, part in zip(full, supports, parts, strict=True):
            vector = base.copy()
            vector[s] = part
            out.append(vector)
        return out

    mixed = expand(x)
    values = np.array([float(d[s] @ xi) for d, s, xi in zip(deviation_costs(costs, mixed), supports, x, strict=True)])
    for step_count in range(iterations):
        mixed = expand(x)
        deviations = deviation_costs(costs, mixed)
        residual = np.concatenate(
            [deviations[i][supports[i]] - values[i] for i in range(players)] + [[xi.sum() - 1.0 for xi in x]]
        )
        size = float(np.abs(residual).max())
        if size <= 1e-14:
            break
        if step_count >= 8 and size > 1e-8:  # Newton from a right support converges in a few steps: this one will not
            return None
        jacobian = np.zeros((unknowns, unknowns))
        for i in range(players):
            rows = slice(offsets[i], offsets[i + 1])
            for j in range(players):
                if j != i:
                    block = pair_costs(costs, mixed, i, j)
                    jacobian[rows, offsets[j] : offsets[j + 1]] = block[np.ix_(supports[i], supports[j])]
            jacobian[rows, offsets[-1] + i] = -1.0
            jacobian[offsets[-1] + i, offsets[i] : offsets[i + 1]] = 1.0
        step = np.linalg.lstsq(jacobian, -residual, rcond=None)[0]
        x = [xi + step[offsets[i] : offsets[i + 1]] for i, xi in enumerate(x)]
        values = values + step[offsets[-1] :]
    mixed = expand(x)
    if any(v.min() < -1e-12 for v in mixed) or any(abs(v.sum() - 1.0) > 1e-9 for v in mixed):
        return None
    mixed = [np.clip(v, 0.0, None) / np.clip(v, 0.0, None).sum() for v in mixed]
    deviations = deviation_costs(costs, mixed)
    span = float(costs.max() - costs.min()) or 1.0
    regret = max(float(d @ v - d.min()) for d, v in zip(deviations, mixed, strict=True))
    return mixed if regret <= 1e-12 * span else None


class ReplicatorNewton:
    """Replicator dynamics from several starts, each start's support polished by Newton's method (N players)."""

    name = "replicator-newton"
    summary = "replicator dynamics, then Newton's method on the support: Nash equilibria to 1e-12 (N players)"
    requirement = "any complete game"
    checks_deadline = True

    def __init__(
        self, *, support: float = 1e-2, starts: int = 16, max_iterations: int = 20_000, every: int = 25, **replicator
    ) -> None:
        self.support = number_option("support", support, strictly=True)
        if not self.support < 1:
            raise ValueError(f"support must be in (0, 1), got {support!r}")
        starts = whole_option("starts", starts, 1, MAX_STARTS)
        self.max_iterations = whole_option("max_iterations", max_iterations, 1)
        self.every = whole_option("every", every, 1)
        check_options("solver", self.name, ReplicatorDynamics, replicator)  # the options it passes on
        self.dynamics = ReplicatorDynamics(starts=starts, **replicator)

    def supports(self, game: MetaGame) -> bool:
        """Every complete game."""
        return True

    def solve(self, game: MetaGame, *, seed: int = 0, deadline: float | None = None) -> SolverOutput:
        """The first equilibrium a start's support yields (``seed`` seeds the starts)."""
        game.require_complete(f"solver {self.name!r}")
        costs = np.asarray(game.costs, dtype=float)
        state = self.dynamics.start(game, np.random.default_rng(seed))
        tried: set[tuple[bytes, ...]] = set()
        for iteration in range(1, self.max_iterations + 1):
            state = self.dynamics.step(game, state, iteration)
            if iteration % self.every:
                continue
            mixes = self.dynamics.current(state)
            for k in range(len(mixes[0])):
                profile = [np.asarray(m[k], dtype=float) for m in mixes]
                key = tuple((x > self.support * x.max()).tobytes() for x in profile)
                if key in tried:  # this support was solved before: nothing new
                    continue
                tried.add(key)
                polished = polish(costs, profile, support=self.support)
                if polished is not None:
                    note = f"support found by replicator dynamics after {iteration} iterations, then Newton"
                    return SolverOutput([polished], converged=True, notes=[note])
            if deadline is not None and time.monotonic() > deadline:
                break
        mixes = self.dynamics.current(state)
        best = min(
            ([np.asarray(m[k], dtype=float) for m in mixes] for k in range(len(mixes[0]))),
            key=lambda p: game.regret(p),
        )
        note = f"no support the dynamics reached in {iteration} iterations held an equilibrium; their best point"
        return SolverOutput([best], converged=False, notes=[note])
