"""Small-support search: exact N-player equilibria in closed form, checked against Gambit and by regret."""

import numpy as np
import pytest

from egta_core.formats import load_game
from egta_core.games.metagame import MetaGame
from egta_core.plugins.host import load_plugins
from egta_core.solving import run_solver
from egta_core.testing import check_solver
from egtakit_solvers import support_search
from egtakit_solvers.support_search import SupportSearch, small_support_equilibria
from tests.conftest import GAMBIT_DIR, GAMBIT_GAMES, gambit_answers, matching_pennies

HOST = load_plugins(strict=True)


def random_game(shape, seed):
    return MetaGame(np.random.default_rng([5, len(shape), shape[0], seed]).normal(size=(*shape, len(shape))))


def test_passes_the_solver_conformance_checks():
    check_solver(SupportSearch())


@pytest.mark.parametrize("name", GAMBIT_GAMES)
def test_answers_are_among_gambits_equilibria(name):
    game = load_game(GAMBIT_DIR / f"{name}.nfg")
    answers = gambit_answers(name)
    expected = answers["enummixed"] if answers["enummixed"] is not None else answers["enumpoly"]
    points = [np.concatenate([np.array(p, float) for p in a["float"]]) for a in expected]
    result = run_solver(HOST.solver("support-search"), game, seed=0, time_limit=30)
    assert result.status == "ok" and result.equilibria
    for e in result.equilibria:
        assert e.regret <= 1e-12 * game.cost_scale
        found = np.concatenate(e.strategies)
        assert min(np.abs(found - p).max() for p in points) <= 1e-6, (name, found)


@pytest.mark.parametrize(
    ("shape", "seed", "kind"),
    [
        ((2, 2, 2), 21, "two mixers"),
        ((2, 2, 2), 143, "three mixers"),
        ((3, 3, 3), 41, "three mixers"),
        ((2, 2, 2, 2), 9, "three mixers"),
        ((4, 4, 4), 25, "three mixers"),
        ((4, 4, 4), 4, "two mixers"),
    ],
)
def test_each_class_solves_to_rounding(shape, seed, kind):
    game = random_game(shape, seed)
    mixed, pure, found = small_support_equilibria(game)
    assert found == kind and pure is None and mixed
    for profile in mixed:
        assert game.regret(profile) <= 1e-13 * game.cost_scale
        sizes = [int((x > 0).sum()) for x in profile]
        assert sizes.count(2) == (3 if kind == "three mixers" else 2) and sizes.count(1) == len(shape) - sizes.count(2)
    result = run_solver(HOST.solver("support-search"), game, seed=0)
    assert result.status == "ok" and kind in result.notes[0]


def test_every_2x2x2_game_is_solved_without_the_fallback():
    """With two strategies each, every support is one of the classes: the search is complete there."""
    for seed in range(150):
        game = random_game((2, 2, 2), seed)
        mixed, _, found = small_support_equilibria(game)
        assert found in ("pure", "two mixers", "three mixers"), seed
        assert all(game.regret(p) <= 1e-12 * game.cost_scale for p in mixed)


def test_batches_give_the_same_answers(monkeypatch):
    game = random_game((4, 4, 4), 25)
    whole = small_support_equilibria(game)[0]
    monkeypatch.setattr(support_search, "BATCH", 7)  # batches of one rest profile and a few supports
    split = small_support_equilibria(game)[0]
    assert len(whole) == len(split)
    for a, b in zip(whole, split, strict=True):
        assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))


def test_larger_supports_go_to_the_fallback_and_say_so():
    game = random_game((3, 3, 3), 23)  # no equilibrium with at most three players mixing two strategies
    assert small_support_equilibria(game)[2] == ""
    result = run_solver(HOST.solver("support-search"), game, seed=0, time_limit=30)
    assert "replicator-newton was used" in result.notes[0]
    assert result.status == "ok" and result.equilibria[0].regret <= 1e-12 * game.cost_scale
    alone = run_solver(SupportSearch(fallback=False), game, seed=0)
    assert alone.status == "not-converged" and not alone.equilibria and "no equilibrium with" in alone.notes[0]


def test_matching_pennies_and_a_sign_error_would_show():
    result = run_solver(HOST.solver("support-search"), matching_pennies(), seed=0)
    np.testing.assert_allclose(np.concatenate(result.equilibria[0].strategies), 0.5, atol=1e-15)
    # 3 players: the first player alone prefers its strategy 0 by 1 whatever the others do (dominance), so
    # any answer puts weight 1 there; a payoff/cost sign error would choose strategy 1
    costs = np.random.default_rng(3).normal(size=(2, 2, 2, 3))
    costs[1, :, :, 0] = costs[0, :, :, 0] + 1.0
    answer = run_solver(HOST.solver("support-search"), MetaGame(costs), seed=0).equilibria
    assert answer and all(e.strategies[0][0] == 1.0 for e in answer)
