"""Replicator dynamics' one-population path: the same dynamics as the role-symmetric path, answers scored."""

import numpy as np
import pytest

from egta_core.games.metagame import MetaGame
from egta_core.games.role_symmetric import RoleSymmetricGame
from egta_core.solving.running import run_solver
from egtakit_solvers.replicator_dynamics import ReplicatorDynamics, one_population_step


def symmetric(seed: int, size: int = 8) -> MetaGame:
    costs = np.random.default_rng(seed).standard_normal((size, size))
    return MetaGame(np.stack([costs, costs.T], axis=-1))


@pytest.mark.parametrize("seed", range(4))
def test_one_population_follows_the_role_symmetric_dynamics_step_for_step(seed):
    game = symmetric(seed)
    role_symmetric = RoleSymmetricGame.from_metagame(game)
    fast = run_solver(ReplicatorDynamics(population="auto", max_iterations=400), role_symmetric, seed=3)
    general = run_solver(ReplicatorDynamics(population="each", max_iterations=400), role_symmetric, seed=3)
    for a, b in zip(fast.equilibria, general.equilibria, strict=True):
        np.testing.assert_allclose(a.strategies[0], b.strategies[0], atol=1e-9)
        assert a.regret == pytest.approx(b.regret, abs=1e-9)


def test_a_symmetric_normal_form_game_gets_symmetric_answers_on_request():
    game = MetaGame(np.stack([c := np.array([[2.0, 0.0], [3.0, 1.0]]), c.T], axis=-1))  # prisoner's dilemma costs
    result = run_solver(ReplicatorDynamics(population="one"), game, seed=0)
    assert result.converged and result.status == "ok"
    for e in result.equilibria:
        np.testing.assert_array_equal(e.strategies[0], e.strategies[1])
    # hawk-dove (as costs): the one-population answer is the symmetric mixed equilibrium, not a pure asymmetric one
    payoff = np.array([[-1.0, 2.0], [0.0, 1.0]])  # hawk-dove, V = 2, C = 4: hawks mix at V / C = 1/2
    game = MetaGame(np.stack([-payoff, -payoff.T], axis=-1))
    answer = run_solver(ReplicatorDynamics(population="one"), game, seed=0).equilibria[0]
    np.testing.assert_allclose(answer.strategies[0], [0.5, 0.5], atol=1e-6)


def test_one_population_is_refused_for_a_game_that_is_not_symmetric():
    game = MetaGame(np.random.default_rng(0).standard_normal((3, 3, 2)))
    result = run_solver(ReplicatorDynamics(population="one"), game, seed=0)
    assert result.status == "error" and "not C1 transposed" in result.message
    with pytest.raises(ValueError, match="population must be one of auto, one, each"):
        ReplicatorDynamics(population="both")


def test_the_step_keeps_a_batch_on_the_simplex():
    matrix = np.random.default_rng(1).uniform(0.05, 1.05, (5, 5))
    mixes = np.random.default_rng(2).dirichlet(np.ones(5), size=4)
    stepped = one_population_step(matrix, mixes)
    np.testing.assert_allclose(stepped.sum(axis=1), 1.0)
    assert (stepped >= 0).all()
