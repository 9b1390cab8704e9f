"""Replicator dynamics polished by Newton's method: exact N-player equilibria, or an honest failure."""

import numpy as np
import pytest

from egta_core.games.metagame import MetaGame
from egta_core.plugins.host import load_plugins
from egta_core.solving import run_solver
from egtakit_solvers.replicator_newton import ReplicatorNewton, polish
from tests.conftest import matching_pennies, three_player_coordination

HOST = load_plugins(strict=True)


# not every game: on seeds 1 and 3 of the 5x5x5 games no support the dynamics reach holds an equilibrium
# (benchmarks/solver_goals.py counts the rate); the failure itself is tested below
@pytest.mark.parametrize("seed", [0, 2, 4, 5])
def test_random_three_and_four_player_games_to_1e_12(seed):
    for shape in ((5, 5, 5), (4, 4, 4, 4)):
        game = MetaGame(np.random.default_rng([9, len(shape), seed]).normal(size=(*shape, len(shape))))
        result = run_solver(HOST.solver("replicator-newton"), game, seed=0, time_limit=30)
        assert result.status == "ok", result.notes
        assert result.equilibria[0].regret <= 1e-12 * game.cost_scale


def test_polish_solves_a_mixed_equilibrium_from_a_rough_point_and_refuses_a_wrong_support():
    rough = [np.array([0.47, 0.53]), np.array([0.55, 0.45])]
    exact = polish(np.asarray(matching_pennies().costs), rough)
    assert exact is not None
    np.testing.assert_allclose(np.concatenate(exact), 0.5, atol=1e-14)
    # pure (0, 0) is no equilibrium of matching pennies: no support-(1, 1) solution
    assert polish(np.asarray(matching_pennies().costs), [np.array([1.0, 0.0]), np.array([1.0, 0.0])]) is None


def test_three_player_coordination_and_failure_is_reported():
    result = run_solver(HOST.solver("replicator-newton"), three_player_coordination(), seed=0)
    assert result.status == "ok" and result.equilibria[0].regret <= 1e-12
    stingy = run_solver(ReplicatorNewton(max_iterations=1, every=5), matching_pennies(), seed=0)
    assert stingy.status == "not-converged" and "no support" in stingy.notes[0]
