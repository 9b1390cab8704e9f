"""Tolerances are relative to the game: scaling every cost by 1e-10 or 1e300 changes no answer."""

from __future__ import annotations

import numpy as np
import pytest

from egta_core.games.metagame import MetaGame
from egta_core.plugins.host import load_plugins
from egta_core.solving import run_solver
from tests.conftest import (
    battle_of_sexes,
    chicken,
    matching_pennies,
    prisoners_dilemma,
    rock_paper_scissors,
    three_player_coordination,
)

HOST = load_plugins(strict=True)
GAMES = {
    "prisoners-dilemma": prisoners_dilemma,
    "chicken": chicken,
    "battle-of-sexes": battle_of_sexes,
    "matching-pennies": matching_pennies,
    "rock-paper-scissors": rock_paper_scissors,
    "three-player": three_player_coordination,
    "random-5x4": lambda: MetaGame(np.random.default_rng(7).normal(size=(5, 4, 2)).round(3)),
}
SOLVERS = [
    "pure-equilibria",
    "vertex-enumeration",
    "replicator-dynamics",
    "fictitious-play",
    "pure-then-replicator",
    "pure-or-least-regret",
]


def _answer(game: MetaGame, solver: str):
    result = run_solver(HOST.solver(solver), game, seed=3, time_limit=30)
    profiles = sorted(tuple(np.round(np.concatenate(e.strategies), 4)) for e in result.equilibria)
    return result.status, result.converged, profiles


PAIRS = [(s, g) for s in SOLVERS for g in GAMES if HOST.solver(s).supports(GAMES[g]())]


@pytest.mark.parametrize("factor", [1e-10, 1e300])
@pytest.mark.parametrize(("solver", "game_name"), PAIRS)
def test_scaling_every_cost_changes_no_answer(solver, game_name, factor):
    game = GAMES[game_name]()
    scaled = MetaGame(game.costs * factor, game.strategies, game.players, game.title)
    assert _answer(scaled, solver) == _answer(game, solver)


def test_matching_pennies_near_the_float_limit_keeps_its_equilibrium():
    game = matching_pennies()
    huge = MetaGame(game.costs * 1.7e308, game.strategies)
    result = run_solver(HOST.solver("vertex-enumeration"), huge)
    assert result.status == "ok" and len(result.equilibria) == 1
    np.testing.assert_allclose(np.concatenate(result.equilibria[0].strategies), 0.5)


def test_a_tiny_prisoners_dilemma_has_one_pure_equilibrium():
    tiny = MetaGame(prisoners_dilemma().costs * 1e-10)
    assert tiny.pure_equilibria() == [(1, 1)]  # an absolute tolerance reported all four
