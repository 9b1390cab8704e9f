"""Role-symmetric games, checked against gameanalysis 8.1's answers and against their own normal form."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from egta_core.errors import IncompleteGameError, InvalidProfileError
from egta_core.formats import load_game
from egta_core.formats.gameanalysis_json import game_from_gameanalysis
from egta_core.games.metagame import MetaGame
from egta_core.games.role_symmetric import RoleSymmetricGame, count_profiles, num_count_profiles

DATA = Path(__file__).parents[2] / "data" / "gameanalysis"
GAMES = ["sym_6p_3s", "sym_10p_4s", "rs_4p3s_3p2s", "rs_5p2s_5p3s"]


def game_and_answers(name):
    return load_game(DATA / f"{name}.json"), json.loads((DATA / f"{name}.answers.json").read_text())


def mixture_of(game, mapping):
    return [np.array([mapping[role][s] for s in game.strategies[r]]) for r, role in enumerate(game.roles)]


def random_game(players, strategies, seed):
    shell = RoleSymmetricGame(
        [f"r{k}" for k in range(len(players))],
        players,
        [[f"r{k}s{j}" for j in range(s)] for k, s in enumerate(strategies)],
    )
    rng = np.random.default_rng(seed)
    costs = np.where(shell.counts > 0, rng.normal(size=shell.counts.shape), np.nan)
    return RoleSymmetricGame(shell.roles, shell.role_players, shell.strategies, shell.counts, costs)


@pytest.mark.parametrize("name", GAMES)
def test_profile_count_is_the_product_of_multisets(name):
    game, _ = game_and_answers(name)
    expected = math.prod(num_count_profiles(n, s) for n, s in zip(game.role_players, game.shape, strict=True))
    assert game.num_profiles == expected and game.is_complete
    assert len({row.tobytes() for row in game.counts}) == expected


@pytest.mark.parametrize("name", GAMES)
def test_deviation_costs_and_regret_match_gameanalysis(name):
    game, answers = game_and_answers(name)
    for point in answers["at_mixtures"]:
        mixture = mixture_of(game, point["mixture"])
        expected = mixture_of(game, point["deviation_payoffs"])
        for mine, theirs in zip(game.deviation_costs(mixture), expected, strict=True):
            np.testing.assert_allclose(-mine, theirs, atol=1e-12)  # costs are negated payoffs
        assert game.regret(mixture) == pytest.approx(point["regret"], abs=1e-12)


@pytest.mark.parametrize("name", GAMES)
def test_pure_equilibria_match_gameanalysis(name):
    game, answers = game_and_answers(name)
    mine = sorted(json.dumps(game.count_dict(p), sort_keys=True) for p in game.pure_equilibria())
    theirs = sorted(json.dumps(p, sort_keys=True) for p in answers["pure_equilibria"])
    assert mine == theirs and mine


@pytest.mark.parametrize("name", GAMES)
def test_gameanalysis_mixed_equilibria_have_no_regret_here(name):
    game, answers = game_and_answers(name)
    for equilibrium in answers["mixed_equilibria"]:
        assert game.regret(mixture_of(game, equilibrium["mixture"])) == pytest.approx(equilibrium["regret"], abs=1e-9)


def test_reading_payoffs_as_costs_keeps_the_answer_where_a_sign_error_would_flip_it():
    # A prisoner's dilemma in payoffs: defecting is dominant. Read with the wrong sign,
    # both cooperating would be the only equilibrium.
    document = {
        "players": {"all": 2},
        "strategies": {"all": ["C", "D"]},
        "profiles": [
            {"all": [["C", 2, 3.0]]},
            {"all": [["C", 1, 0.0], ["D", 1, 5.0]]},
            {"all": [["D", 2, 1.0]]},
        ],
    }
    game = game_from_gameanalysis(document)
    assert [game.count_dict(p) for p in game.pure_equilibria()] == [{"all": {"D": 2}}]
    assert game.costs[game.profile_indices([[2, 0]])[0], 0] == -3.0


@pytest.mark.parametrize("name", ["sym_6p_3s", "rs_4p3s_3p2s"])
def test_deviation_costs_equal_the_full_normal_forms(name):
    game, answers = game_and_answers(name)
    full = game.to_metagame()
    assert full.num_players == game.total_players
    for point in answers["at_mixtures"]:
        mixture = mixture_of(game, point["mixture"])
        seats = [mixture[r] for r, n in enumerate(game.role_players) for _ in range(n)]
        normal = full.deviation_costs(seats)
        first_seat = np.cumsum([0, *game.role_players[:-1]])
        for r, seat in enumerate(first_seat):
            np.testing.assert_allclose(game.deviation_costs(mixture)[r], normal[seat], atol=1e-12)
        assert game.regret(mixture) == pytest.approx(full.regret(seats), abs=1e-12)


@pytest.mark.parametrize("name", ["sym_6p_3s", "rs_4p3s_3p2s"])
def test_to_and_from_the_normal_form_round_trip(name):
    game, _ = game_and_answers(name)
    roles = {}
    names = game.player_names()
    start = 0
    for role, n in zip(game.roles, game.role_players, strict=True):
        roles[role] = names[start : start + n]
        start += n
    back = RoleSymmetricGame.from_metagame(game.to_metagame(), roles)
    assert back == game


def test_from_metagame_refuses_a_game_that_is_not_symmetric_and_names_the_profile():
    costs = np.array([[[1, 1], [3, 0]], [[0, 3], [2, 2.5]]])  # (D, D) costs differ between the players
    with pytest.raises(InvalidProfileError, match=r"not role-symmetric: in profile \(2, 2\)"):
        RoleSymmetricGame.from_metagame(MetaGame(costs))


def test_from_metagame_of_a_symmetric_game_gives_the_counts():
    game = RoleSymmetricGame.from_metagame(MetaGame(np.array([[[1, 1], [3, 0]], [[0, 3], [2, 2]]])))
    assert game.role_players == (2,) and [game.count_dict(p) for p in game.pure_equilibria()] == [{"all": {"2": 2}}]


def test_restriction_keeps_the_costs_of_mixtures_inside_it():
    game = random_game([4, 3], [3, 2], seed=5)
    small = game.restrict([["r0s0", "r0s2"], [1]])
    assert small.shape == (2, 1) and small.is_complete
    mixture = [np.array([0.3, 0.7]), np.array([1.0])]
    inside = [np.array([0.3, 0.0, 0.7]), np.array([0.0, 1.0])]
    full_costs = game.deviation_costs(inside)
    np.testing.assert_allclose(small.deviation_costs(mixture)[0], full_costs[0][[0, 2]], atol=1e-12)
    np.testing.assert_allclose(small.deviation_costs(mixture)[1], full_costs[1][[1]], atol=1e-12)


def test_count_regret_and_costs_of_a_pure_profile():
    game = random_game([3], [2], seed=1)
    for row in game.counts:
        # by hand: the gain of moving one player between the two strategies
        regrets = []
        for s, t in ((0, 1), (1, 0)):
            if row[s]:
                moved = row.copy()
                moved[s] -= 1
                moved[t] += 1
                here = game.costs[game.profile_indices([row])[0], s]
                there = game.costs[game.profile_indices([moved])[0], t]
                regrets.append(here - there)
        assert game.count_regrets(row)[0] == pytest.approx(max(0.0, *regrets))
        mean = np.nansum(game.costs[game.profile_indices([row])[0]] * row) / 3
        assert game.count_costs(row)[0] == pytest.approx(mean)


def test_incomplete_games_say_what_is_missing():
    shell = RoleSymmetricGame(["all"], [2], [["a", "b"]], counts=[[2, 0]], costs=[[1.0, 0.0]])
    assert not shell.is_complete and shell.num_known_profiles == 1
    with pytest.raises(IncompleteGameError, match="2 of 3 count profiles have no costs"):
        shell.regret([np.array([0.5, 0.5])])


@pytest.mark.parametrize(
    ("counts", "message"),
    [
        ([[3, 0]], "role 'all' has 2 players, the counts give 3"),
        ([[-1, 3]], "counts must be >= 0"),
        ([[1.5, 0.5]], "whole numbers"),
    ],
)
def test_bad_count_profiles_are_refused(counts, message):
    with pytest.raises(InvalidProfileError, match=message):
        RoleSymmetricGame(["all"], [2], [["a", "b"]], counts=counts, costs=[[0.0, 0.0]])


def test_a_profile_given_twice_is_refused():
    with pytest.raises(InvalidProfileError, match="given twice"):
        RoleSymmetricGame(["all"], [2], [["a", "b"]], counts=[[2, 0], [2, 0]], costs=[[0.0, 0.0], [1.0, 0.0]])


def test_strategy_labels_must_be_unique_across_roles():
    with pytest.raises(InvalidProfileError, match="appears in roles"):
        RoleSymmetricGame(["x", "y"], [1, 1], [["a"], ["a"]])


def test_canonical_order_starts_with_everyone_on_the_first_strategy():
    table = count_profiles([2, 1], [2, 2])
    assert table.tolist()[:2] == [[2, 0, 1, 0], [2, 0, 0, 1]] and len(table) == 6


def test_mixtures_are_validated():
    game = random_game([2], [2], seed=0)
    with pytest.raises(InvalidProfileError, match="sum to"):
        game.regret([np.array([0.5, 0.6])])
    with pytest.raises(InvalidProfileError, match="one entry per role"):
        game.regret([np.array([0.5, 0.5]), np.array([1.0])])


def test_social_cost_weighs_each_role_by_its_players():
    game = random_game([2, 3], [2, 2], seed=3)
    mixture = game.uniform_mixture()
    assert game.social_cost(mixture) == pytest.approx(float(game.expected_costs(mixture) @ np.array([2, 3])))
