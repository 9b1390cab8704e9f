import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from egta_core.errors import IncompleteGameError, InvalidProfileError
from egta_core.games.metagame import MetaGame
from tests.conftest import battle_of_sexes, chicken, matching_pennies, prisoners_dilemma, three_player_coordination


def test_costs_are_read_only(pd_game):
    with pytest.raises(ValueError):
        pd_game.costs[0, 0, 0] = 5.0


def test_deviation_costs_against_a_pure_profile(pd_game):
    alice, bob = pd_game.deviation_costs((0, 1))  # Bob defects
    assert alice.tolist() == [3.0, 2.0]  # Alice's cost of C and D against D
    assert bob.tolist() == [1.0, 0.0]  # Bob's cost of C and D against C


def test_expected_costs_of_a_mixed_profile(pd_game):
    costs = pd_game.expected_costs([[0.5, 0.5], [0.5, 0.5]])
    assert costs.tolist() == [1.5, 1.5]


def test_regret_is_zero_exactly_at_equilibrium(pd_game):
    assert pd_game.regret((1, 1)) == 0.0
    assert pd_game.regret((0, 0)) == 1.0
    assert pd_game.player_regrets((0, 1)).tolist() == [1.0, 0.0]


def test_best_responses(pd_game):
    assert [b.tolist() for b in pd_game.best_responses((0, 0))] == [[1], [1]]


def test_pure_equilibria_of_known_games():
    assert prisoners_dilemma().pure_equilibria() == [(1, 1)]
    assert chicken().pure_equilibria() == [(0, 1), (1, 0)]
    assert matching_pennies().pure_equilibria() == []
    assert battle_of_sexes().pure_equilibria() == [(0, 0), (1, 1)]
    assert three_player_coordination().pure_equilibria() == [(0, 0, 0), (1, 1, 1)]


def test_three_player_deviation_costs_match_a_loop():
    rng = np.random.default_rng(5)
    game = MetaGame(rng.normal(size=(2, 3, 4, 3)))
    mixed = [rng.dirichlet(np.ones(n)) for n in game.shape]
    deviations = game.deviation_costs(mixed)
    for i in range(3):
        expected = np.zeros(game.shape[i])
        for profile in game.profiles():
            weight = np.prod([mixed[j][profile[j]] for j in range(3) if j != i])
            expected[profile[i]] += weight * game.costs[profile][i]
        np.testing.assert_allclose(deviations[i], expected)


def test_social_cost(pd_game):
    assert pd_game.social_cost().tolist() == [[2.0, 3.0], [3.0, 4.0]]
    assert pd_game.social_cost((1, 1)) == 4.0


def test_restrict_by_label_and_index(pd_game):
    sub = pd_game.restrict([["D"], [0, 1]])
    assert sub.shape == (1, 2)
    assert sub.strategies == (("D",), ("C", "D"))
    assert sub.costs.tolist() == [[[0.0, 3.0], [2.0, 2.0]]]


def test_restrict_rejects_unknown_label(pd_game):
    with pytest.raises(InvalidProfileError, match="no strategy 'X'"):
        pd_game.restrict([["X"], ["C"]])


def test_players_may_have_different_numbers_of_strategies():
    game = MetaGame(np.zeros((2, 5, 2)))
    assert game.shape == (2, 5)
    assert game.strategies[1] == ("1", "2", "3", "4", "5")


def test_incomplete_game_is_representable_and_reported():
    costs = np.zeros((2, 2, 2))
    costs[1, 0, 0] = np.nan
    game = MetaGame(costs)
    assert not game.is_complete
    assert game.missing_profiles() == [(1, 0)]
    assert np.isnan(game.costs[1, 0]).all()  # the whole profile is marked missing
    with pytest.raises(IncompleteGameError, match=r"1 of 4 profiles have no costs \(\(2, 1\)\)"):
        game.regret((0, 0))


@pytest.mark.parametrize(
    "profile, message",
    [
        ([[0.5, 0.5]], "one entry per player"),
        ([[0.5, 0.6], [1, 0]], "sum to 1.1"),
        ([[1.5, -0.5], [1, 0]], ">= 0"),
        ([[1.0], [1, 0]], "shape"),
        ((2, 0), "outside 0..1"),
    ],
)
def test_invalid_profiles_are_refused_with_a_reason(pd_game, profile, message):
    with pytest.raises(InvalidProfileError, match=message):
        pd_game.regret(profile)


def test_bad_cost_shapes_are_refused():
    with pytest.raises(InvalidProfileError, match="last axis"):
        MetaGame(np.zeros((2, 2, 3)))
    with pytest.raises(InvalidProfileError, match="finite"):
        MetaGame(np.full((2, 2, 2), np.inf))
    with pytest.raises(InvalidProfileError, match="repeated strategy labels"):
        MetaGame(np.zeros((2, 2, 2)), strategies=[["a", "a"], ["b", "c"]])


games = st.integers(min_value=2, max_value=3).flatmap(
    lambda n: st.tuples(*[st.integers(1, 4)] * n).flatmap(
        lambda shape: st.builds(
            lambda seed: np.random.default_rng(seed).normal(size=shape + (len(shape),)).round(3),
            st.integers(0, 2**32 - 1),
        )
    )
)


@settings(max_examples=60, deadline=None)
@given(costs=games, seed=st.integers(0, 2**32 - 1))
def test_regret_is_never_negative(costs, seed):
    game = MetaGame(costs)
    rng = np.random.default_rng(seed)
    mixed = [rng.dirichlet(np.ones(n)) for n in game.shape]
    assert (game.player_regrets(mixed) >= 0).all()
    assert game.regret(mixed) >= 0


@settings(max_examples=60, deadline=None)
@given(costs=games)
def test_every_pure_equilibrium_has_zero_regret(costs):
    game = MetaGame(costs)
    for profile in game.pure_equilibria():
        assert game.regret(profile) == 0.0
    non_equilibria = set(game.profiles()) - set(game.pure_equilibria())
    for profile in non_equilibria:
        assert game.regret(profile) > 0.0
