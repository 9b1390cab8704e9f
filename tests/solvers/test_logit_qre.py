"""Logit QRE: a fixed point of the logit response, scale-free, and near Nash at low temperature."""

import numpy as np
import pytest

from egta_core.errors import EgtaError
from egta_core.games.metagame import MetaGame
from egta_core.plugins.host import load_plugins
from egta_core.solving import run_solver
from egtakit_solvers.logit_qre import LogitQRE
from tests.conftest import matching_pennies

HOST = load_plugins(strict=True)


@pytest.mark.parametrize("temperature", [1.0, 0.1, 0.03])
@pytest.mark.parametrize("shape", [(5, 6), (3, 4, 3)])
def test_the_answer_is_a_fixed_point_of_the_logit_response(temperature, shape):
    game = MetaGame(np.random.default_rng([7, len(shape)]).uniform(0, 10, size=(*shape, len(shape))))
    result = run_solver(LogitQRE(temperature=temperature), game)
    assert result.status == "ok" and result.concept == "logit-qre"
    assert result.equilibria[0].concept_gap <= 1e-10


def test_matching_pennies_is_uniform_and_scaling_costs_changes_nothing():
    (e,) = run_solver(HOST.solver("logit-qre"), matching_pennies()).equilibria
    np.testing.assert_allclose(np.concatenate(e.strategies), 0.5, atol=1e-12)
    game = MetaGame(np.random.default_rng(3).uniform(0, 10, size=(4, 4, 2)))
    scaled = MetaGame(game.costs * 1e6 + 3e7)
    a = run_solver(LogitQRE(temperature=0.05), game).equilibria[0]
    b = run_solver(LogitQRE(temperature=0.05), scaled).equilibria[0]
    for x, y in zip(a.strategies, b.strategies, strict=True):
        np.testing.assert_allclose(x, y, atol=1e-9)


def test_lower_temperatures_approach_a_nash_equilibrium_until_the_branch_folds():
    game = MetaGame(np.random.default_rng(11).uniform(0, 10, size=(6, 6, 2)))
    results = [run_solver(LogitQRE(temperature=t), game) for t in (1.0, 0.1, 0.01)]
    assert all(r.status == "ok" for r in results)
    regrets = [r.equilibria[0].regret for r in results]
    assert regrets == sorted(regrets, reverse=True) and regrets[-1] <= 0.01 * game.cost_scale
    # below 0.009 this game's principal branch turns back in temperature: said, not hidden
    folded = run_solver(LogitQRE(temperature=0.001), game)
    assert folded.status == "not-converged" and "stopped at temperature 0.00" in folded.notes[0]


def test_bad_parameters_are_refused():
    with pytest.raises(EgtaError, match="temperature must be a positive"):
        LogitQRE(temperature=0)
    with pytest.raises(EgtaError, match="stages"):
        LogitQRE(stages=0)
