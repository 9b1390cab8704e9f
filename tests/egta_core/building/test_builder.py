import numpy as np
import pytest

from egta_core.building.builder import build_domain_metagame, build_metagame, build_metagame_naive, sequence_labels
from egta_core.building.cache import MemoryCache, context_key
from egta_core.errors import EgtaError
from egtakit_domains.collaborative_transport import CollaborativeTransport


class Counter:
    """A toy 2-player simulator: state = one number per player; a role adds its index + 1 per step.

    Costs depend on the whole history, so any mix-up of prefixes shows.
    """

    num_players = 2
    state_size = 3
    version = "counter/1"

    def __init__(self):
        self.calls = 0
        self.simulated = 0

    def advance(self, states, roles, steps):
        self.calls += 1
        self.simulated += len(states)
        states = states.copy()
        costs = np.zeros((len(states), 2))
        for _ in range(steps):
            states[:, 0:2] += roles + 1
            states[:, 2] += 1
            costs += states[:, 0:2] * (1 + states[:, 2:3]) + roles[:, ::-1]
        return states, costs

    def terminal_cost(self, states):
        return states[:, 0:2] * 0.5


ROLES = (("a", "b"), ("x", "y", "z"))


def test_labels_read_like_role_sequences():
    assert sequence_labels(["leader", "follower"], 2) == [
        "leader>leader",
        "leader>follower",
        "follower>leader",
        "follower>follower",
    ]


@pytest.mark.parametrize("k", [1, 2, 3])
def test_prefix_sharing_gives_the_same_game_as_the_naive_build(k):
    fast = build_metagame(Counter(), ROLES, np.zeros(3), k=k, steps_per_role=2)
    slow = build_metagame_naive(Counter(), ROLES, np.zeros(3), k=k, steps_per_role=2)
    assert fast.shape == (2**k, 3**k)
    np.testing.assert_allclose(fast.costs, slow.costs, rtol=0, atol=1e-12)
    assert fast.strategies == slow.strategies


def test_prefix_sharing_simulates_each_prefix_once():
    simulator = Counter()
    build_metagame(simulator, ROLES, np.zeros(3), k=3, steps_per_role=1)
    joint = 2 * 3
    assert simulator.simulated == joint + joint**2 + joint**3
    assert simulator.calls == 3


def test_transport_prefix_sharing_equals_naive():
    domain = CollaborativeTransport()
    fast = build_domain_metagame(domain, k=2, steps_per_role=4)
    slow = build_metagame_naive(domain.simulator, domain.roles, domain.initial_state(), k=2, steps_per_role=4)
    np.testing.assert_allclose(fast.costs, slow.costs, rtol=1e-12, atol=1e-9)
    assert fast.strategies[0][1] == "leader>follower"


def test_cache_serves_a_second_build_without_simulating():
    cache = MemoryCache()
    context = context_key("counter", {"p": 1.0}, "counter/1", np.zeros(3), 2)
    first = build_metagame(Counter(), ROLES, np.zeros(3), k=2, steps_per_role=2, cache=cache, cache_context=context)
    simulator = Counter()
    second = build_metagame(simulator, ROLES, np.zeros(3), k=2, steps_per_role=2, cache=cache, cache_context=context)
    assert simulator.calls == 0 and cache.hits == 36
    assert first == second


def test_cache_key_changes_with_everything_that_changes_the_value():
    base = dict(domain="d", parameters={"a": 1.0}, version="v1", state=np.zeros(3), steps_per_role=5)
    key = context_key(**base)
    for change in (
        {"domain": "e"},
        {"parameters": {"a": 1.0000001}},
        {"version": "v2"},
        {"state": np.array([0.0, 0.0, 1e-12])},
        {"steps_per_role": 6},
    ):
        assert context_key(**{**base, **change}) != key, change


def test_changed_parameter_never_reuses_a_stale_entry():
    cache = MemoryCache()
    build_domain_metagame(CollaborativeTransport(), k=1, steps_per_role=3, cache=cache)
    other = build_domain_metagame(CollaborativeTransport(control_cost=5.0), k=1, steps_per_role=3, cache=cache)
    fresh = build_domain_metagame(CollaborativeTransport(control_cost=5.0), k=1, steps_per_role=3)
    assert other == fresh
    assert cache.hits == 0


def test_partial_cache_simulates_only_the_missing_profiles():
    cache = MemoryCache()
    context = "ctx"
    full = build_metagame(Counter(), ROLES, np.zeros(3), k=2, steps_per_role=1, cache=cache, cache_context=context)
    key = next(iter(cache._entries))
    del cache._entries[key]
    simulator = Counter()
    again = build_metagame(simulator, ROLES, np.zeros(3), k=2, steps_per_role=1, cache=cache, cache_context=context)
    assert again == full
    assert simulator.simulated == 2  # one prefix of length 1, one of length 2


def test_progress_is_reported():
    seen = []
    build_metagame(Counter(), ROLES, np.zeros(3), k=2, steps_per_role=1, progress=lambda d, t: seen.append((d, t)))
    assert seen[0] == (0, 36) and seen[-1] == (36, 36)


def test_bad_arguments_are_refused():
    with pytest.raises(EgtaError, match="at least 1"):
        build_metagame(Counter(), ROLES, np.zeros(3), k=0, steps_per_role=1)
    with pytest.raises(EgtaError, match="start state has shape"):
        build_metagame(Counter(), ROLES, np.zeros(4), k=1, steps_per_role=1)


def test_role_sets_are_validated_and_may_differ_between_players():
    from egta_core.building.roles import RoleSet

    roles = RoleSet([["leader", "follower"], ["scout"]])
    assert roles.sizes == (2, 1)
    with pytest.raises(EgtaError, match="repeated role names"):
        RoleSet([["a", "a"]])
    with pytest.raises(EgtaError, match="has no roles"):
        RoleSet([["a"], []])


class DiesAfter(Counter):
    """Raises a BaseException-like interrupt after ``calls`` advance calls (as a kill would stop it)."""

    def __init__(self, calls):
        super().__init__()
        self.limit = calls

    def advance(self, states, roles, steps):
        if self.calls >= self.limit:
            raise KeyboardInterrupt
        return super().advance(states, roles, steps)


def test_an_interrupted_in_process_build_keeps_its_finished_units_and_the_rerun_does_the_rest():
    from egta_core.building.builder import build_game

    roles = [["a", "b"], ["a", "b", "c"]]  # J = 6, k = 4: 1296 profiles, cut into about 64 units
    cache = MemoryCache()
    reference, _ = build_game(Counter(), roles, np.zeros(3), k=4, steps_per_role=1)
    with pytest.raises(KeyboardInterrupt):
        build_game(DiesAfter(100), roles, np.zeros(3), k=4, steps_per_role=1, cache=cache, cache_context="c")
    kept = len(cache)
    assert 0 < kept < 1296  # finished units were committed before the interruption
    again, report = build_game(Counter(), roles, np.zeros(3), k=4, steps_per_role=1, cache=cache, cache_context="c")
    assert report.from_cache == kept and report.simulated == 1296 - kept
    assert again == reference
