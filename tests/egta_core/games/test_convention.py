"""The sign convention: costs in egtakit, payoffs in Gambit and nashpy, one adapter."""

import numpy as np

from egta_core.formats import dumps_nfg, loads_nfg
from egta_core.games.convention import costs_from_payoffs, payoffs_from_costs, positive_payoffs
from egta_core.solving import run_solver
from egtakit_solvers.nashpy_solvers import NashpySupportEnumeration
from egtakit_solvers.vertex_enumeration import VertexEnumeration
from tests.conftest import chicken, prisoners_dilemma


def test_payoffs_are_negated_costs_and_back():
    costs = np.array([[1.5, -2.0], [0.0, 3.0]])
    assert payoffs_from_costs(costs).tolist() == [[-1.5, 2.0], [0.0, -3.0]]
    np.testing.assert_array_equal(costs_from_payoffs(payoffs_from_costs(costs)), costs)
    zeros = np.array([0.0, -0.0])
    assert np.signbit(payoffs_from_costs(zeros)).tolist() == [True, False]  # exact negation, zeros too
    assert np.signbit(costs_from_payoffs(payoffs_from_costs(zeros))).tolist() == [False, True]  # bit for bit


def test_positive_payoffs_keep_the_order_of_each_players_costs():
    costs = chicken().costs
    shifted = positive_payoffs(costs, margin=1.0)
    assert shifted.min() >= 1.0
    for i in range(2):
        # lower cost must mean higher payoff, player by player
        order_costs = np.argsort(costs[..., i].ravel(), kind="stable")
        order_payoffs = np.argsort(-shifted[..., i].ravel(), kind="stable")
        np.testing.assert_array_equal(order_costs, order_payoffs)


def test_nfg_file_holds_payoffs_not_costs():
    text = dumps_nfg(prisoners_dilemma(), version="payoff")
    numbers = text.strip().splitlines()[-4:]
    # profile (C, C) costs (1, 1): the file must say payoffs (-1, -1)
    assert numbers[0] == "-1 -1"
    assert loads_nfg(text).pure_equilibria() == [(1, 1)]


def test_nashpy_sees_payoffs_prisoners_dilemma():
    result = run_solver(NashpySupportEnumeration(), prisoners_dilemma())
    assert len(result.equilibria) == 1
    assert result.equilibria[0].pure_profile() == (1, 1)  # defect, defect; a sign error gives (C, C)


def test_chicken_equilibria_with_nashpy_and_our_enumeration():
    # The pure equilibria are the asymmetric ones; a sign error would produce (straight, straight).
    for solver in (NashpySupportEnumeration(), VertexEnumeration()):
        result = run_solver(solver, chicken())
        pure = sorted(e.pure_profile() for e in result.equilibria if e.is_pure)
        assert pure == [(0, 1), (1, 0)], solver.name
        assert len(result.equilibria) == 3
