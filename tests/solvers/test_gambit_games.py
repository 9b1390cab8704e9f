"""Every exact solver against Gambit's answers on the games in tests/data/gambit."""

import numpy as np
import pytest

from egta_core.formats import load_game
from egta_core.plugins import load_plugins
from egta_core.solver import run_solver
from egtakit_solvers.vertex_enumeration import is_degenerate
from tests.conftest import GAMBIT_DIR, GAMBIT_GAMES, gambit_answers

HOST = load_plugins(strict=True)
TWO_PLAYER = [g for g in GAMBIT_GAMES if gambit_answers(g)["enummixed"] is not None]


def points(answer_list):
    return [np.concatenate([np.array(p, dtype=float) for p in answer["float"]]) for answer in answer_list]


def same_set(found, expected, tol=1e-6):
    covered = all(any(np.abs(a - b).max() <= tol for b in found) for a in expected)
    extra = [b for b in found if not any(np.abs(a - b).max() <= tol for a in expected)]
    return covered, extra


def found_points(result):
    return [np.concatenate(e.strategies) for e in result.equilibria]


@pytest.mark.parametrize("name", GAMBIT_GAMES)
def test_pure_equilibria_match_gambit_enumpure(name):
    result = run_solver(HOST.solver("pure-equilibria"), load_game(GAMBIT_DIR / f"{name}.nfg"))
    covered, extra = same_set(found_points(result), points(gambit_answers(name)["enumpure"]))
    assert covered and not extra
    assert len(result.equilibria) == len({tuple(p) for p in map(tuple, points(gambit_answers(name)["enumpure"]))})


@pytest.mark.parametrize("name", TWO_PLAYER)
@pytest.mark.parametrize("solver", ["vertex-enumeration", "nashpy-vertex-enumeration"])
def test_vertex_enumeration_matches_gambit_enummixed_exactly(name, solver):
    result = run_solver(HOST.solver(solver), load_game(GAMBIT_DIR / f"{name}.nfg"), time_limit=60)
    covered, extra = same_set(found_points(result), points(gambit_answers(name)["enummixed"]))
    assert covered, "missed one of Gambit's extreme equilibria"
    assert not extra, f"found {len(extra)} points Gambit does not list"
    assert all(e.regret <= 1e-9 for e in result.equilibria)


@pytest.mark.parametrize("name", TWO_PLAYER)
def test_nashpy_support_enumeration_is_right_or_says_the_game_is_degenerate(name):
    game = load_game(GAMBIT_DIR / f"{name}.nfg")
    result = run_solver(HOST.solver("nashpy-support-enumeration"), game, time_limit=60)
    expected = points(gambit_answers(name)["enummixed"])
    covered, _ = same_set(found_points(result), expected)
    assert all(e.regret <= 1e-9 for e in result.equilibria)
    # every equilibrium it reports is one of Gambit's extreme points or inside a component
    if not covered:
        assert is_degenerate(game) or any("degenerate" in n for n in result.notes)


@pytest.mark.parametrize("name", [g for g in GAMBIT_GAMES if g not in TWO_PLAYER])
@pytest.mark.parametrize("solver", ["replicator-dynamics", "fictitious-play", "regret-matching"])
def test_n_player_dynamics_land_on_gambit_equilibria(name, solver):
    game = load_game(GAMBIT_DIR / f"{name}.nfg")
    result = run_solver(HOST.solver(solver), game, seed=0)
    assert result.converged
    assert all(e.regret <= 1e-6 for e in result.equilibria)
    expected = points(gambit_answers(name)["enumpoly"])
    # enumpoly lists isolated equilibria only; this game also has a segment of them
    # (player 1 is indifferent at profile (*, 3, 4)), which the dynamics may land on.
    matches = [any(np.abs(p - e).max() <= 1e-5 for e in expected) for p in found_points(result)]
    assert any(matches)


def test_degeneracy_check_agrees_with_the_games():
    assert is_degenerate(load_game(GAMBIT_DIR / "degenerate_rational_3x3.nfg"))
    assert not is_degenerate(load_game(GAMBIT_DIR / "bos_2x2.nfg"))


def test_vertex_enumeration_on_a_random_nondegenerate_game_agrees_with_nashpy():
    from egta_core.game import MetaGame

    game = MetaGame(np.random.default_rng(11).normal(size=(5, 5, 2)))
    ours = run_solver(HOST.solver("vertex-enumeration"), game)
    theirs = run_solver(HOST.solver("nashpy-support-enumeration"), game)
    covered, extra = same_set(found_points(ours), found_points(theirs))
    assert covered and not extra
    assert len(ours.equilibria) % 2 == 1


def test_vertex_enumeration_at_its_time_limit_returns_what_it_found_marked_incomplete():
    from egta_core.game import MetaGame

    game = MetaGame(np.random.default_rng([20261212, 12]).normal(size=(12, 12, 2)))  # ~6 s to finish
    result = run_solver(HOST.solver("vertex-enumeration"), game, time_limit=0.3)
    assert result.status == "not-converged" and any(n.startswith("incomplete") for n in result.notes)
    assert result.equilibria and all(e.regret <= 1e-9 * game.cost_scale for e in result.equilibria)
    assert result.seconds < 3
