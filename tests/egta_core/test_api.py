"""egta_core.solve: the default solver is exact and fast on games with and without pure equilibria."""

from __future__ import annotations

import numpy as np
import pytest

from egta_core import solve
from egta_core.api import DEFAULT_SOLVER
from egta_core.errors import EgtaError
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


def test_compare_without_a_list_runs_the_suite_egta_solve_runs_and_all_runs_every_solver():
    # compare(game) ran all 18 installed solvers while egta solve ran a suite of three
    from egta_core import compare
    from egta_core.api import default_solvers
    from egta_core.games.metagame import MetaGame

    game = MetaGame(np.array([[[3, 3], [0, 5]], [[5, 0], [1, 1]]], dtype=float))
    assert set(compare(game)["solver"]) == set(default_solvers(game))
    every = set(compare(game, "all", time_limit=30)["solver"])
    assert set(default_solvers(game)) < every and len(every) > 10
    with pytest.raises(EgtaError, match="a list of solver names, or 'all'"):
        compare(game, "pure-equilibria")
