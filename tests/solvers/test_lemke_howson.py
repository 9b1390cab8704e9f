"""Lemke–Howson: exact, never cycling, on Gambit's games, degenerate games and random games."""

import numpy as np
import pytest

from egta_core.formats import load_game
from egta_core.games.metagame import MetaGame
from egta_core.plugins.host import load_plugins
from egta_core.solving import run_solver
from egtakit_solvers import lemke_howson as lh
from tests.conftest import GAMBIT_DIR, GAMBIT_GAMES, battle_of_sexes, gambit_answers, matching_pennies

HOST = load_plugins(strict=True)
TWO_PLAYER = [g for g in GAMBIT_GAMES if gambit_answers(g)["enummixed"] is not None]


def flat(profile):
    return np.concatenate([np.asarray(p) for p in profile])


def inside(point, points, tol=1e-9):
    return any(np.abs(point - p).max() <= tol for p in points)


@pytest.mark.parametrize("name", TWO_PLAYER)
def test_every_label_reaches_one_of_gambits_extreme_equilibria(name):
    game = load_game(GAMBIT_DIR / f"{name}.nfg")
    extreme = [flat(np.array(p, dtype=float) for p in a["float"]) for a in gambit_answers(name)["enummixed"]]
    for label in range(sum(game.shape)):
        answer = lh.lemke_howson(game, label)
        assert answer is not None, f"label {label} broke down"
        assert inside(flat(answer[0]), extreme), f"label {label}: {flat(answer[0])} is not one of Gambit's"


def exact_set(game):
    result = run_solver(HOST.solver("vertex-enumeration"), game, time_limit=60)
    return [flat(e.strategies) for e in result.equilibria]


@pytest.mark.parametrize("seed", range(40))
def test_degenerate_games_with_tied_integer_costs_never_cycle(seed):
    rng = np.random.default_rng([13, seed])
    game = MetaGame(rng.integers(0, 3, size=(int(rng.integers(2, 7)), int(rng.integers(2, 7)), 2)).astype(float))
    extreme = exact_set(game)
    for label in range(sum(game.shape)):
        answer = lh.lemke_howson(game, label)
        assert answer is not None
        assert game.regret(answer[0]) <= 1e-12 * game.cost_scale
        assert inside(flat(answer[0]), extreme, tol=1e-7), "not an extreme equilibrium"


@pytest.mark.parametrize("n", [4, 8, 12, 16])
def test_random_games_regret_at_most_1e_12_of_the_range_and_valid(n):
    for seed in range(25):
        game = MetaGame(np.random.default_rng([n, seed]).uniform(-50, 50, size=(n, n + seed % 3, 2)))
        result = run_solver(HOST.solver("lemke-howson"), game)
        assert result.status == "ok" and len(result.equilibria) == 1
        (e,) = result.equilibria
        assert e.regret <= 1e-12 * game.cost_scale
        for p in e.strategies:
            assert p.min() >= 0 and abs(p.sum() - 1) <= 1e-12


def test_costs_are_minimised_not_maximised():
    # player 1's strategy 0 is cheaper whatever player 2 does; read as payoffs it would be strategy 1
    game = MetaGame(np.array([[[0.0, 5.0], [1.0, 3.0]], [[4.0, 0.0], [5.0, 1.0]]]))
    (x, y), _ = lh.lemke_howson(game, 0)
    assert np.allclose(x, [1, 0]) and np.allclose(y, [0, 1])


def test_known_games():
    (x, y), _ = lh.lemke_howson(matching_pennies(), 0)
    assert np.allclose(x, 0.5) and np.allclose(y, 0.5)
    every = run_solver(lh.LemkeHowson(labels="all"), battle_of_sexes())
    # from the artificial equilibrium every path ends at an equilibrium of index +1: the two pure ones;
    # the mixed one (index -1) is reached only from another equilibrium
    assert sorted(e.pure_profile() for e in every.equilibria) == [(0, 0), (1, 1)]
    assert all(e.is_pure for e in every.equilibria)


def test_the_plain_python_path_gives_the_same_numbers():
    if not lh.COMPILED:
        pytest.skip("numba not installed: only the plain path exists")
    game = MetaGame(np.random.default_rng(3).uniform(0, 10, size=(6, 7, 2)))
    costs = np.ascontiguousarray(game.costs)
    compiled = lh._solve_from(costs, 2, 10_000, lh.PIVOT_TOLERANCE)
    plain = lh._solve_from.py_func(costs, 2, 10_000, lh.PIVOT_TOLERANCE)
    assert np.array_equal(compiled[0], plain[0]) and np.array_equal(compiled[1], plain[1])


def test_bad_label_and_option_are_refused():
    from egta_core.errors import EgtaError

    with pytest.raises(EgtaError, match=r"label 4 is outside 0 \.\. 3"):
        lh.lemke_howson(matching_pennies(), 4)
    with pytest.raises(EgtaError, match="labels must be"):
        lh.LemkeHowson(labels="some")


def test_pure_then_exact_falls_back_to_lemke_howson_then_support_search():
    result = run_solver(HOST.solver("pure-then-exact"), matching_pennies())
    assert result.status == "ok" and "Lemke-Howson" in result.notes[0]
    assert result.equilibria[0].regret <= 1e-12
    assert [e.pure_profile() for e in run_solver(HOST.solver("pure-then-exact"), battle_of_sexes()).equilibria]
    three = MetaGame(np.random.default_rng([5, 3, 2, 143]).normal(size=(2, 2, 2, 3)))  # no pure equilibrium
    out = run_solver(HOST.solver("pure-then-exact"), three, seed=0)
    assert out.status == "ok" and "support search" in out.notes[0] and out.equilibria[0].regret <= 1e-12
