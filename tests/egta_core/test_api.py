"""egta_core.solve: the default solver is exact and fast on games with and without pure equilibria."""

from __future__ import annotations

import numpy as np

from egta_core import solve
from egta_core.api import DEFAULT_SOLVER
from tests.conftest import matching_pennies, prisoners_dilemma


def test_solve_without_a_solver_is_exact_with_or_without_a_pure_equilibrium():
    assert DEFAULT_SOLVER == "pure-then-exact"
    pennies = solve(matching_pennies())  # no pure equilibrium: Lemke-Howson, not dynamics stopping at 1e-3
    assert pennies.solver == "pure-then-exact" and pennies.status == "ok"
    assert len(pennies.equilibria) == 1 and pennies.equilibria[0].regret <= 1e-12
    for strategy in pennies.equilibria[0].strategies:
        np.testing.assert_allclose(strategy, [0.5, 0.5], rtol=0, atol=1e-15)
    dilemma = solve(prisoners_dilemma())
    assert [e.pure_profile() for e in dilemma.equilibria] == [(1, 1)]  # (D, D): a sign error gives (C, C)
