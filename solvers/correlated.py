"""Correlated and coarse correlated equilibria (N players), by one linear program (HiGHS).

A correlated equilibrium is a distribution ``p`` over pure profiles under which no player gains by
deviating from its recommendation: for every player ``i`` and strategies ``s != t``,

    sum_{a: a_i = s} p(a) (c_i(a) - c_i(t, a_-i)) <= 0;

a coarse correlated one asks only that no player gains by committing to a strategy ``t`` before
the draw: ``sum_a p(a) (c_i(a) - c_i(t, a_-i)) <= 0``. Both are polytopes (every Nash equilibrium,
as a product distribution, lies in them), so one ``scipy.optimize.linprog`` call finds a point;
the objective picks which: ``"welfare"`` (the default) the least expected social cost,
``"none"`` any feasible point (HiGHS's). Costs are divided by the game's cost range first, so
the constraints are O(1) whatever the units.

The LP has ``prod |S_i|`` variables and ``sum_i |S_i| (|S_i| - 1)`` constraints (``sum_i |S_i|``
for the coarse one), stored sparse: 8x8 takes about a millisecond, 8x8x8 tens.
"""

from __future__ import annotations

import numpy as np

from egta_core.errors import EgtaError
from egta_core.games.metagame import MetaGame
from egta_core.solving.concepts import CorrelatedEquilibrium as Concept
from egta_core.solving.contract import SolverOutput

OBJECTIVES = ("welfare", "none")


def correlated_equilibrium(game: MetaGame, *, coarse: bool = False, objective: str = "welfare") -> np.ndarray:
    """A (coarse) correlated equilibrium of ``game`` as a distribution of shape ``game.shape``."""
    from scipy.optimize import linprog
    from scipy.sparse import coo_matrix

    if objective not in OBJECTIVES:
        raise EgtaError(f"objective must be one of {', '.join(OBJECTIVES)}; got {objective!r}")
    game.require_complete("a correlated equilibrium")
    shape, size = game.shape, game.num_profiles
    costs = game.costs / game.cost_scale
    flat_index = np.arange(size).reshape(shape)
    rows, cols, values = [], [], []
    count = 0
    for i, n in enumerate(shape):
        own = np.moveaxis(costs[..., i], i, 0).reshape(n, -1)  # (|S_i|, rest)
        where = np.moveaxis(flat_index, i, 0).reshape(n, -1)
        if coarse:
            for t in range(n):
                rows.append(np.full(size, count))
                cols.append(where.ravel())
                values.append((own - own[t][None, :]).ravel())
                count += 1
        else:
            for s in range(n):
                for t in range(n):
                    if s == t:
                        continue
                    rows.append(np.full(where.shape[1], count))
                    cols.append(where[s])
                    values.append(own[s] - own[t])
                    count += 1
    if count:
        a_ub = coo_matrix((np.concatenate(values), (np.concatenate(rows), np.concatenate(cols))), shape=(count, size))
        b_ub = np.zeros(count)
    else:
        a_ub, b_ub = None, None
    c = costs.sum(axis=-1).ravel() if objective == "welfare" else np.zeros(size)
    result = linprog(c, A_ub=a_ub, b_ub=b_ub, A_eq=np.ones((1, size)), b_eq=[1.0], bounds=(0, None), method="highs")
    if result.status != 0:  # the polytope is never empty (it holds every Nash equilibrium): a numerical failure
        raise EgtaError(f"the linear program failed: {result.message}")
    joint = np.clip(result.x, 0.0, None)
    return (joint / joint.sum()).reshape(shape)


class _LinearProgram:
    coarse = False
    requirement = "any complete game"
    checks_deadline = True

    def __init__(self, *, objective: str = "welfare") -> None:
        if objective not in OBJECTIVES:
            raise EgtaError(f"objective must be one of {', '.join(OBJECTIVES)}; got {objective!r}")
        self.objective = objective
        self.concept = Concept(coarse=self.coarse)

    def supports(self, game: MetaGame) -> bool:
        """Every complete game."""
        return True

    def prepare(self) -> None:
        """Import scipy's linear programming (a tenth of a second) before the timed call."""
        import scipy.optimize
        import scipy.sparse  # noqa: F401

    def solve(self, game: MetaGame, *, seed: int = 0, deadline: float | None = None) -> SolverOutput:
        """One joint distribution (``seed`` unused; HiGHS is deterministic)."""
        joint = correlated_equilibrium(game, coarse=self.coarse, objective=self.objective)
        note = "least expected social cost among them" if self.objective == "welfare" else "a feasible point"
        return SolverOutput([], converged=True, notes=[f"{self.concept.name} equilibrium: {note}"], joint=[joint])


class CorrelatedEquilibriumSolver(_LinearProgram):
    """A correlated equilibrium of least expected social cost (N players; linear program)."""

    name = "correlated-equilibrium"
    summary = "a correlated equilibrium of least expected social cost, by linear program (N players)"


class CoarseCorrelatedEquilibriumSolver(_LinearProgram):
    """A coarse correlated equilibrium of least expected social cost (N players; linear program)."""

    name = "coarse-correlated-equilibrium"
    summary = "a coarse correlated equilibrium of least expected social cost, by linear program (N players)"
    coarse = True
