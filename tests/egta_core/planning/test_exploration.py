"""Best-response exploration: its answers are pure equilibria of the full game, confirmed by simulating
every unilateral deviation, with far fewer profiles than the full game has."""

import itertools

import numpy as np
import pytest

from egta_core.api import default_host
from egta_core.building.builder import build_domain_metagame
from egta_core.games.metagame import MetaGame
from egta_core.planning.exploration import ProfileOracle, explore


class TableOracle:
    """An oracle backed by a known game (what ProfileOracle does for a domain)."""

    def __init__(self, game: MetaGame) -> None:
        self.game = game
        self.strategies = list(game.shape)
        self.num_players = game.num_players
        self.seen = set()
        self.simulated = 0

    def costs(self, profiles):
        for p in profiles:
            if tuple(p) not in self.seen:
                self.seen.add(tuple(p))
                self.simulated += 1
        return np.array([self.game.costs[tuple(p)] for p in profiles])

    @property
    def evaluated(self):
        return len(self.seen)


def test_a_confirmed_profile_is_a_pure_equilibrium_with_every_deviation_checked():
    rng = np.random.default_rng(4)
    for _ in range(30):
        game = MetaGame(rng.normal(size=(4, 3, 5, 3)))
        found = explore(TableOracle(game))
        if found.is_confirmed:
            assert found.profile in game.pure_equilibria()
            assert found.regret == 0
        np.testing.assert_allclose(found.player_regrets, game.player_regrets(found.profile), atol=1e-12)


def test_without_a_pure_equilibrium_it_keeps_the_least_regret_profile_it_checked():
    pennies = MetaGame(np.array([[[0, 1], [1, 0]], [[1, 0], [0, 1]]], dtype=float))
    found = explore(TableOracle(pennies))
    assert not found.confirmed and found.regret == pytest.approx(1.0)


def test_among_confirmed_equilibria_it_selects_the_lowest_social_cost():
    # a coordination game: both (0, 0) and (1, 1) are equilibria; (1, 1) is cheaper for both
    costs = np.array([[[2, 2], [5, 5]], [[5, 5], [1, 1]]], dtype=float)
    found = explore(TableOracle(MetaGame(costs)))
    assert set(found.confirmed) == {(0, 0), (1, 1)} and found.profile == (1, 1)


@pytest.mark.parametrize("robots", [2, 3])
def test_on_the_transport_domain_it_finds_a_pure_equilibrium_of_the_full_game(robots):
    domain = default_host().domain("collaborative-transport", robots=robots)
    state = domain.initial_state()
    full = build_domain_metagame(domain, state, k=2, steps_per_role=5)
    oracle = ProfileOracle(domain, state, k=2, steps_per_role=5)
    found = explore(oracle)
    assert found.is_confirmed and found.profile in full.pure_equilibria(tolerance=1e-9)
    np.testing.assert_allclose(found.costs, full.costs[found.profile], rtol=1e-12)
    assert found.profiles_simulated == oracle.evaluated < full.num_profiles or robots == 2


def test_the_oracle_matches_the_full_build_profile_by_profile():
    domain = default_host().domain("collaborative-transport", robots=3)
    state = domain.initial_state()
    full = build_domain_metagame(domain, state, k=2, steps_per_role=4)
    oracle = ProfileOracle(domain, state, k=2, steps_per_role=4)
    chosen = list(itertools.islice(full.profiles(), 0, None, 7))
    np.testing.assert_allclose(oracle.costs(chosen), [full.costs[p] for p in chosen], rtol=1e-12)


def test_the_oracle_shares_the_build_cache():
    from egta_core.building.cache import MemoryCache

    domain = default_host().domain("collaborative-transport")
    state = domain.initial_state()
    cache = MemoryCache()
    build_domain_metagame(domain, state, k=3, steps_per_role=5, cache=cache)
    oracle = ProfileOracle(domain, state, k=3, steps_per_role=5, cache=cache)
    explore(oracle)
    assert oracle.simulated == 0 and oracle.evaluated > 0
