"""Correlated and coarse correlated equilibria: games with known answers, judged by their own gap."""

import numpy as np
import pytest

from egta_core.games.metagame import MetaGame
from egta_core.plugins.host import load_plugins
from egta_core.solving import SolverOutput, run_solver
from egta_core.solving.concepts import CorrelatedEquilibrium, deviation_gains
from egtakit_solvers.correlated import correlated_equilibrium
from tests.conftest import matching_pennies, prisoners_dilemma

HOST = load_plugins(strict=True)


def chicken() -> MetaGame:
    # Aumann's chicken as costs (payoffs negated): (dare, dare) 0, 0; (dare, chicken) 7, 2; (chicken, chicken) 6, 6
    payoffs = np.array([[[0, 0], [7, 2]], [[2, 7], [6, 6]]], dtype=float)
    return MetaGame(-payoffs)


@pytest.mark.parametrize("name", ["correlated-equilibrium", "coarse-correlated-equilibrium"])
def test_chicken_welfare_beats_every_nash_equilibrium(name):
    result = run_solver(HOST.solver(name), chicken())
    assert result.status == "ok" and result.concept == name.removesuffix("-equilibrium")
    (e,) = result.equilibria
    assert e.concept_gap <= 1e-9
    # the best Nash equilibria pay 9 in total (a pure one); the best correlated one 10.5: 1/2 on (chicken,
    # chicken), 1/4 on each asymmetric profile
    # (every correlated equilibrium is a coarse one, so the coarse optimum is at least as good)
    assert -e.costs.sum() >= 10.5 - 1e-7 and -e.costs.sum() > 9.0
    if name == "correlated-equilibrium":
        np.testing.assert_allclose(e.joint, [[0, 0.25], [0.25, 0.5]], atol=1e-9)
        assert e.regret > 0.1  # its marginals' product is no Nash equilibrium: reported beside the gap


def test_costs_are_minimised_prisoners_dilemma_has_one_correlated_equilibrium():
    (e,) = run_solver(HOST.solver("correlated-equilibrium"), prisoners_dilemma()).equilibria
    np.testing.assert_allclose(e.joint, [[0, 0], [0, 1]], atol=1e-9)  # defect, defect — never cooperate
    assert e.regret == pytest.approx(0, abs=1e-9)


def test_matching_pennies_correlated_equilibrium_is_the_nash_product():
    joint = correlated_equilibrium(matching_pennies())
    np.testing.assert_allclose(joint, np.full((2, 2), 0.25), atol=1e-9)


@pytest.mark.parametrize("seed", range(5))
def test_random_three_player_games_every_constraint_holds(seed):
    game = MetaGame(np.random.default_rng([31, seed]).uniform(0, 10, size=(3, 4, 5, 3)))
    for coarse in (False, True):
        joint = correlated_equilibrium(game, coarse=coarse)
        assert joint.min() >= 0 and joint.sum() == pytest.approx(1)
        gains = deviation_gains(game, joint, coarse=coarse)
        assert max(float(g.max()) for g in gains) <= 1e-9 * game.cost_scale
    # every correlated equilibrium is a coarse one, so the coarse optimum is at least as good
    fine = correlated_equilibrium(game)
    coarse = correlated_equilibrium(game, coarse=True)
    welfare = game.costs.sum(axis=-1)
    assert (coarse * welfare).sum() <= (fine * welfare).sum() + 1e-9


def test_a_nash_equilibrium_has_correlated_gap_zero_and_a_bad_joint_is_dropped():
    game = matching_pennies()
    assert CorrelatedEquilibrium().gap(game, [np.array([0.5, 0.5])] * 2) == pytest.approx(0, abs=1e-12)
    assert CorrelatedEquilibrium().gap(game, [np.array([1.0, 0.0])] * 2) > 0.1

    class Bad:
        name, summary, requirement, checks_deadline = "bad-joint", "", "", True
        concept = CorrelatedEquilibrium()

        def supports(self, game):
            return True

        def solve(self, game, *, seed, deadline):
            return SolverOutput([], joint=[np.array([[0.5, 0.6], [0.0, -0.1]]), np.full((2, 2), 0.25)])

    result = run_solver(Bad(), game)
    assert len(result.equilibria) == 1 and "bad-joint returned 1 invalid profile(s)" in result.notes[-1]
