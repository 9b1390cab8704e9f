"""Noisy humans: seeded realizations shared by every profile, samples built under their own cache keys."""

import numpy as np
import pytest

from egta_core.building.builder import build_domain_game, build_metagame_naive, sample_seed
from egta_core.building.cache import MemoryCache
from egta_core.errors import EgtaError
from egtakit_domains.collaborative_transport import CollaborativeTransport
from egtakit_domains.collaborative_transport.parameters import TransportParameters
from egtakit_domains.collaborative_transport.simulator import CLOCK, TransportSimulator
from tests.conftest import run_egta


def test_the_clock_counts_steps_and_stops_with_the_episode():
    sim = TransportSimulator()
    state = sim.initial_state()
    out, _ = sim.advance(state[None], np.zeros((1, 2), dtype=int), 7)
    assert out[0, CLOCK] == 7.0
    reference = TransportSimulator(compiled=False)
    out2, _ = reference.advance(state[None], np.zeros((1, 2), dtype=int), 7)
    assert out2[0, CLOCK] == 7.0


@pytest.mark.parametrize("robots", [2, 4])
def test_noisy_kernel_and_numpy_reference_agree(robots):
    p = TransportParameters().with_overrides({"human_noise": 0.8, "robots": robots, "humans": 3})
    fast, slow = TransportSimulator(p, noise_seed=5), TransportSimulator(p, noise_seed=5, compiled=False)
    states = np.repeat(fast.initial_state()[None], 4, axis=0)
    states[:, CLOCK] = [0, 3, 100, 5000]  # the noise is indexed by the clock (wrapping past its table)
    roles = np.random.default_rng(1).integers(0, 2, size=(4, robots))
    a, ca = fast.advance(states, roles, 30)
    b, cb = slow.advance(states, roles, 30)
    np.testing.assert_allclose(a, b, atol=1e-10)
    np.testing.assert_allclose(ca, cb, atol=1e-9)


def test_realizations_are_seeded_and_differ():
    p = TransportParameters().with_overrides({"human_noise": 0.5})
    state = TransportSimulator(p).initial_state()[None]
    roles = np.zeros((1, 2), dtype=int)
    one = TransportSimulator(p).sample(3).advance(state, roles, 20)[0]
    again = TransportSimulator(p).sample(3).advance(state, roles, 20)[0]
    other = TransportSimulator(p).sample(4).advance(state, roles, 20)[0]
    assert np.array_equal(one, again) and not np.array_equal(one, other)
    calm = TransportSimulator()
    assert not calm.is_stochastic and TransportSimulator(p).is_stochastic
    from egta_core.contracts import Stochastic, implements

    assert implements(calm, Stochastic) and not implements(object(), Stochastic)


def test_without_noise_a_realization_is_the_deterministic_simulator():
    sim = TransportSimulator()
    state = sim.initial_state()[None]
    roles = np.array([[0, 1]])
    assert np.array_equal(sim.advance(state, roles, 40)[1], sim.sample(9).advance(state, roles, 40)[1])


def test_prefix_sharing_is_exact_within_a_realization():
    domain = CollaborativeTransport(human_noise=0.6)
    realization = domain.simulator.sample(sample_seed(0, 2))
    shared, _ = build_domain_game(domain, k=3, steps_per_role=5, samples=3)
    naive = build_metagame_naive(realization, domain.roles, domain.initial_state(), k=3, steps_per_role=5)
    third = shared.samples.costs[shared.samples.profiles.argsort(kind="stable")].reshape(64, 3, 2)[:, 2]
    np.testing.assert_allclose(third, naive.costs.reshape(64, 2), rtol=1e-12)


def test_more_samples_simulate_only_the_new_ones():
    domain = CollaborativeTransport(human_noise=0.4)
    cache = MemoryCache()
    first, report = build_domain_game(domain, k=3, steps_per_role=5, cache=cache, samples=2, seed=7)
    assert report.simulated == 128 and (first.sample_counts == 2).all()
    more, report = build_domain_game(domain, k=3, steps_per_role=5, cache=cache, samples=5, seed=7)
    assert report.from_cache == 128 and report.simulated == 192 and (more.sample_counts == 5).all()
    assert (more.sample_spread > 0).any()


def test_samples_of_a_deterministic_domain_are_refused():
    with pytest.raises(EgtaError, match="deterministic with these parameters"):
        build_domain_game(CollaborativeTransport(), k=2, steps_per_role=5, samples=2)


def test_egta_game_writes_one_row_per_sample(tmp_path):
    out = tmp_path / "g.csv"
    run_egta(
        "game",
        "collaborative-transport",
        "--param",
        "human_noise=0.5",
        "--samples",
        "3",
        "--k",
        "2",
        "--steps-per-role",
        "5",
        "--no-cache",
        "-o",
        str(out),
    )
    lines = out.read_text().splitlines()
    assert len(lines) == 1 + 16 * 3
    refused = run_egta(
        "game", "collaborative-transport", "--samples", "2", "--no-cache", "-o", str(tmp_path / "h.csv"), check=False
    )
    assert refused.returncode == 2 and "--samples must be 1" in refused.stderr


def _noisy_planners(sample_seeds, noise=0.5, samples=3):
    from egta_core.api import default_host
    from egta_core.planning.planner import RecedingHorizonPlanner

    host = default_host()
    return [
        RecedingHorizonPlanner(
            CollaborativeTransport(human_noise=noise),
            i,
            solver=host.solver("pure-or-least-regret"),
            k=3,
            steps_per_role=5,
            seed=17 + 1000 * i,
            samples=samples,
            sample_seeds=sample_seeds,
        )
        for i in range(2)
    ]


def test_the_observation_seed_depends_on_what_robots_see_only():
    from egta_core.planning.planner import observation_seed

    state = CollaborativeTransport().initial_state()
    assert observation_seed(state, 5) == observation_seed(state.copy() + 1e-9, 5)
    assert observation_seed(state, 5) != observation_seed(state, 10)
    negative = state.copy()
    negative[2] = -0.0
    assert observation_seed(negative, 0) == observation_seed(state, 0)


def test_robots_with_their_own_seeds_and_shared_sample_seeds_never_miscoordinate():
    from egta_core.planning.episode import run_episode
    from egta_core.planning.planner import miscoordinated_switches

    planners = _noisy_planners("shared")
    run_episode(CollaborativeTransport(human_noise=0.5), planners, horizon=100, steps_per_role=5)
    switches, missed = miscoordinated_switches(planners)
    assert switches >= 10 and missed == 0
    first = [p.history[0].game for p in planners]
    assert first[0] == first[1] and first[0].samples is not None  # the same samples, the same game


def test_own_sample_seeds_give_each_robot_its_own_game():
    planners = _noisy_planners("own")
    state = CollaborativeTransport(human_noise=0.5).initial_state()
    for planner in planners:
        planner(state, 0)
    games = [p.history[0].game for p in planners]
    assert not np.array_equal(games[0].costs, games[1].costs)


def test_a_planner_never_plans_with_the_worlds_own_noise():
    planners = _noisy_planners("shared", samples=1)
    world = CollaborativeTransport(human_noise=0.5)
    state = world.initial_state()
    planners[0](state, 0)
    game = planners[0].history[0].game
    own = build_domain_game(world, state, k=3, steps_per_role=5)[0]
    assert game.samples is not None and own.samples is not None  # both are seeded realizations
    world_noise = TransportSimulator(world.params)  # realization 0, what the world runs
    assert world_noise.noise_seed == 0 and sample_seed(0, 0) != 0
