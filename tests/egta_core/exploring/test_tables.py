"""The tables the loop reads: role-symmetric populations, a domain's workers and noise seeds."""

import concurrent.futures
from pathlib import Path

import numpy as np
import pytest

from egta_core.api import default_host
from egta_core.building.cache import MemoryCache
from egta_core.errors import EgtaError
from egta_core.exploring import DomainTable, RoleSymmetricTable, double_oracle
from egta_core.formats import load_game
from egta_core.games.metagame import MetaGame
from egta_core.games.role_symmetric import RoleSymmetricGame

GAMES = Path(__file__).resolve().parents[2] / "data" / "gameanalysis"  # gameanalysis' reference games, in the repo


@pytest.mark.parametrize("name", ["rs_4p3s_3p2s", "rs_5p2s_5p3s"])
def test_role_populations_reach_an_equilibrium_of_the_whole_role_symmetric_game(name):
    game = load_game(GAMES / f"{name}.json")
    run = double_oracle(game, epsilon=1e-6)
    assert run.certified and run.regret <= 1e-6  # the regret is the whole game's (gameanalysis-checked code)
    assert run.cells < game.num_profiles == run.total_cells
    assert len(run.populations) == game.num_roles  # one population per role, shared by its players


def test_a_symmetric_game_explored_as_one_role_ends_uniform_on_rock_paper_scissors():
    payoff = np.array([[0, -1, 1], [1, 0, -1], [-1, 1, 0]], dtype=float)  # to the row player
    symmetric = RoleSymmetricGame.from_metagame(MetaGame(np.stack([-payoff, -payoff.T], axis=-1)))
    run = double_oracle(symmetric, epsilon=1e-6)
    assert run.certified and run.populations == [[0, 1, 2]]
    np.testing.assert_allclose(run.strategies[0], [1 / 3] * 3, atol=1e-4)


def test_role_symmetric_cells_count_only_the_profiles_the_loop_needed():
    payoff = np.array([[0, -1, 1], [1, 0, -1], [-1, 1, 0]], dtype=float)
    table = RoleSymmetricTable(RoleSymmetricGame.from_metagame(MetaGame(np.stack([-payoff, -payoff.T], axis=-1))))
    pure = [np.array([1.0, 0.0, 0.0])]
    table.values(0, pure, [0, 1, 2])  # one player deviating from all-rock: rock/rock, rock/paper, rock/scissors
    assert table.cells == 3


def _transport(**parameters):
    return default_host().domain("collaborative-transport", robots="3", **parameters)


def _explore(domain, workers, **options):
    executor = concurrent.futures.ProcessPoolExecutor(workers) if workers > 1 else None
    try:
        table = DomainTable(
            domain,
            domain.initial_state(),
            k=3,
            steps_per_role=5,
            executor=executor,
            parallelism=workers,
            **options,
        )
        run = double_oracle(table, epsilon=1e-6)
    finally:
        if executor is not None:
            executor.shutdown()
    return run, table


@pytest.mark.parametrize("workers", [2, 4])
def test_any_number_of_workers_gives_the_same_populations_and_costs_with_noise_too(workers):
    domain = _transport(human_noise="1.0")
    one, table_one = _explore(domain, 1, samples=3, seed=5)
    two, _ = _explore(domain, workers, samples=3, seed=5)
    assert one.populations == two.populations and one.cells == two.cells
    assert [s.gains for s in one.history] == [s.gains for s in two.history]
    assert table_one.noise_bound > 0 and table_one.simulated == 3 * one.cells


def test_a_noisy_domain_rerun_with_its_cache_simulates_nothing_new():
    domain = _transport(human_noise="1.0")
    cache = MemoryCache()
    first, _ = _explore(domain, 1, samples=2, seed=1, cache=cache)
    again, table = _explore(domain, 1, samples=2, seed=1, cache=cache)
    assert again.populations == first.populations and table.simulated == 0


def test_samples_of_a_deterministic_domain_are_refused():
    with pytest.raises(EgtaError, match=r"deterministic.*samples must be 1"):
        _explore(_transport(), 1, samples=2)
