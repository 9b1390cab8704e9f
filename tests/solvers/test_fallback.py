import numpy as np
import pytest

from egta_core.api import default_host
from egta_core.games.metagame import MetaGame
from egta_core.planning.planner import select_equilibrium
from egta_core.solving import run_solver
from egtakit_solvers.fallback import pure_regrets

HOST = default_host()


def _solve(game: MetaGame, seed: int):
    return run_solver(HOST.solver("pure-or-least-regret"), game, seed=seed, time_limit=10)


def test_with_pure_equilibria_it_returns_every_one_of_them():
    # coordination game as costs: (0, 0) and (1, 1) are pure equilibria
    game = MetaGame(np.array([[[0, 0], [3, 3]], [[3, 3], [1, 1]]], dtype=float))
    result = _solve(game, 0)
    assert sorted(e.pure_profile() for e in result.equilibria) == [(0, 0), (1, 1)]
    assert result.converged


def test_without_one_it_returns_the_least_regret_pure_profile_and_says_so():
    # costs of a game with no pure equilibrium; profile (0, 0) has the least regret (0.5: player 2 would save 0.5)
    a = np.array([[0.0, 1.0], [2.0, 0.0]])  # player 1 minimises over rows
    b = np.array([[1.0, 0.5], [0.0, 4.0]])  # player 2 minimises over columns
    game = MetaGame(np.stack([a, b], axis=-1))
    assert HOST.solver("pure-equilibria").solve(game).is_empty
    np.testing.assert_allclose(pure_regrets(game.costs), [[0.5, 1.0], [2.0, 4.0]])
    result = _solve(game, 0)
    assert [e.pure_profile() for e in result.equilibria] == [(0, 0)]
    assert not result.converged and "least regret 0.5" in " ".join(result.notes)


@pytest.mark.parametrize("seeds", [(0, 1), (5, 1005), (17, 3)])
def test_the_selection_depends_on_the_game_alone_never_on_the_seed(seeds):
    rng = np.random.default_rng(11)
    for _ in range(20):
        game = MetaGame(rng.normal(size=(6, 5, 2)))
        first, second = (select_equilibrium(_solve(game, s)) for s in seeds)
        assert first.is_pure and first.pure_profile() == second.pure_profile()
