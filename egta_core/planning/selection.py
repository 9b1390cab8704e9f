"""The equilibrium every robot selects from a solver's answer — one rule, seed-free.

Pure before mixed, then the least team objective (rounded to 1e-9 of its scale so that
floating-point noise cannot split robots), then the lexicographically smallest profile. The
planner (:mod:`egta_core.planning.planner`) and the exploration loop
(:mod:`egta_core.exploring.loop`) both select with it.
"""

from __future__ import annotations

import numpy as np

from egta_core.errors import EgtaError
from egta_core.planning.utilities import expected_objective
from egta_core.solving.contract import EQUILIBRIUM_TOLERANCE
from egta_core.solving.results import Equilibrium, SolverResult


def select_equilibrium(
    result: SolverResult, tolerance: float = EQUILIBRIUM_TOLERANCE, objective: np.ndarray | None = None
) -> Equilibrium:
    """The equilibrium every robot selects from ``result``; see the module docstring.

    Pure before mixed, then the least team objective — ``objective`` (``J`` of every profile, the
    game's shape) in expectation, or the sum of the players' costs in the solved game when it is not
    given — then the smallest profile: no seed enters.
    """
    if not result.equilibria:
        raise EgtaError(f"solver {result.solver!r} returned no profile ({result.status}: {result.message})")
    candidates = [e for e in result.equilibria if e.concept_gap <= tolerance]
    if not candidates:
        candidates = [min(result.equilibria, key=lambda e: e.regret)]
    if objective is None:
        team = {id(e): float(e.costs.sum()) for e in candidates}
    else:
        team = {id(e): expected_objective(objective, e.strategies) for e in candidates}
    scale = max(1e-300, max(float(np.abs(e.costs).max()) for e in candidates))
    if objective is not None:
        scale = max(1e-300, max(abs(v) for v in team.values()))

    def key(e: Equilibrium) -> tuple:
        return (not e.is_pure, round(team[id(e)] / scale, 9), e.pure_profile())

    return min(candidates, key=key)


__all__ = ["select_equilibrium"]
