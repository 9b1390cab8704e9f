"""One profile-evaluation engine: a full build, exploration and adaptive sampling read the cache, simulate
and report failures through the same code, so they give the same outcome on the same bad input."""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest

from egta_core.building.adaptive_sampling import domain_draw
from egta_core.building.builder import (
    build_context,
    build_domain_game,
    evaluate_profiles,
    sample_context,
    schedules_of,
)
from egta_core.building.cache import MemoryCache
from egta_core.building.roles import RoleSet
from egta_core.errors import EgtaError, InvalidCacheRowWarning, PluginBugError, ProfileCacheWarning
from egta_core.planning.exploration import ProfileOracle

ROLES = RoleSet([["a", "b"], ["x", "y"]])
K = 2
STEPS = 1
#: The profile both tests single out: player 1 plays "b" then "a", player 2 "y" throughout.
TARGET = (2, 3)
TARGET_LABEL = "(b>a, y>y)"
TARGET_SCHEDULE = np.array([[1, 1], [0, 1]])


class Walker:
    """Two players; a role adds its index + 1 to the player's position each step; noise scales every cost.

    With ``fail`` set, the second segment of the TARGET profile raises (player 1 on "a", player 2 on "y",
    after a first segment of "b" and "y"): every profile simulated in the same batch fails with it, and
    only the TARGET still fails when each is retried alone.
    """

    num_players = 2
    state_size = 2
    version = "walker/1"

    def __init__(self, scale: float = 1.0, fail: bool = False) -> None:
        self.scale, self.fail, self.is_stochastic = scale, fail, True
        self.calls = 0

    def advance(self, states, roles, steps):
        self.calls += 1
        after_b_y = (states[:, 0] == 2 * steps) & (states[:, 1] == 2 * steps)
        if self.fail and (after_b_y & (roles[:, 0] == 0) & (roles[:, 1] == 1)).any():
            raise RuntimeError("the walker fell")
        states = states + steps * (roles + 1)
        return states, self.scale * states * np.array([1.0, 2.0])

    def sample(self, seed: int) -> Walker:
        return Walker(1.0 + (seed % 7) / 10, self.fail)


class Domain:
    name = "walker"
    players = ("p1", "p2")
    roles = ROLES

    def __init__(self, fail: bool = False) -> None:
        self.simulator = Walker(fail=fail)
        self.version = "walker/1"
        self.parameters = {}

    def initial_state(self):
        return np.zeros(2)


class TamperedCache(MemoryCache):
    """A cache whose row of TARGET fails validation on every read (as a corrupt SQLite row does)."""

    def get_many(self, context, schedules):
        found, costs = super().get_many(context, schedules)
        for p, schedule in enumerate(schedules):
            if found[p] and np.array_equal(schedule, TARGET_SCHEDULE):
                warnings.warn(InvalidCacheRowWarning(p, "3 costs for 2 players"), stacklevel=2)
                found[p] = False
        return found, costs


def _build(domain, cache):
    game, report = build_domain_game(domain, k=K, steps_per_role=STEPS, cache=cache)  # 2 retries, the default
    return game.costs[TARGET], report


def _explore(domain, cache):
    oracle = ProfileOracle(domain, domain.initial_state(), k=K, steps_per_role=STEPS, cache=cache)
    return oracle.costs([TARGET])[0]


def _draw(domain, cache):
    # sample 0 of adaptive sampling: its own noise realization and its own cache key
    draw = domain_draw(domain, domain.initial_state(), k=K, steps_per_role=STEPS, cache=cache)
    return draw([(TARGET, 0)])[0]


def test_the_target_schedule_is_the_target_profile():
    oracle = ProfileOracle(Domain(), np.zeros(2), k=K, steps_per_role=STEPS)
    assert np.array_equal(schedules_of(oracle.leaves(np.array([TARGET])), [2, 2], K)[0], TARGET_SCHEDULE)


@pytest.mark.parametrize("front_end", [_build, _explore, _draw], ids=["build", "exploration", "adaptive sampling"])
def test_every_front_end_names_an_invalid_cached_row_and_simulates_it_again(front_end):
    domain = Domain()
    cache = TamperedCache()
    first = front_end(domain, cache)  # fills the cache (the target's row is stored, then read back as invalid)
    first = first[0] if isinstance(first, tuple) else first
    with pytest.warns(
        ProfileCacheWarning, match=re.escape(f"the cached row of profile {TARGET_LABEL} is invalid (3 costs")
    ):
        again = front_end(domain, cache)
    again = again[0] if isinstance(again, tuple) else again
    np.testing.assert_array_equal(again, first)
    assert np.isfinite(again).all()


def test_every_front_end_reads_finished_profiles_from_the_cache_instead_of_simulating():
    for front_end in (_build, _explore, _draw):
        domain, cache = Domain(), MemoryCache()
        front_end(domain, cache)
        domain.simulator = Walker(fail=True)  # would raise on the target if it were simulated again
        front_end(domain, cache)


@pytest.mark.parametrize("front_end", [_explore, _draw], ids=["exploration", "adaptive sampling"])
def test_a_failing_profile_is_retried_and_reported_by_every_front_end_as_the_build_reports_it(front_end):
    _, report = _build(Domain(fail=True), None)
    assert list(report.failed) == [f"sample 0: {TARGET_LABEL}"]  # a noisy domain's build is its sample 0
    message = report.failed[f"sample 0: {TARGET_LABEL}"]
    assert message == "RuntimeError: the walker fell"
    with pytest.raises(EgtaError, match=re.escape(f"after 2 retries: {TARGET_LABEL}: {message}")):
        front_end(Domain(fail=True), None)


def test_the_engine_returns_costs_in_the_order_asked_whatever_the_order():
    domain = Domain()
    leaves = np.array([9, 0, 15, 3], dtype=np.int64)
    costs, report = evaluate_profiles(domain.simulator, ROLES, np.zeros(2), leaves, k=K, steps_per_role=STEPS)
    each = [
        evaluate_profiles(domain.simulator, ROLES, np.zeros(2), [leaf], k=K, steps_per_role=STEPS)[0][0]
        for leaf in leaves
    ]
    np.testing.assert_array_equal(costs, np.array(each))
    assert report.total == 4 and report.simulated == 4 and not report.failed


def test_adaptive_sampling_caches_each_sample_under_the_key_a_fixed_sample_build_gives_it():
    domain, cache = Domain(), MemoryCache()
    _draw(domain, cache)
    context = sample_context(build_context(domain, domain.initial_state(), STEPS), 0, 0)
    leaf = ProfileOracle(domain, domain.initial_state(), k=K, steps_per_role=STEPS).leaves(np.array([TARGET]))
    found, _ = cache.get_many(context, schedules_of(leaf, [2, 2], K))  # the engine's schedule dtype, as keyed
    assert found.all()


# ------------------------------------------------------------------ the simulator's answer, checked at the boundary
class TeamCost(Walker):
    """Returns one summed cost per state, ``(B,)``: NumPy would broadcast it into every player's column."""

    def advance(self, states, roles, steps):
        states, costs = super().advance(states, roles, steps)
        return states, costs.sum(axis=1)

    def sample(self, seed):
        return TeamCost()


class Transposed(Walker):
    """Returns costs ``(N, B)``."""

    def advance(self, states, roles, steps):
        states, costs = super().advance(states, roles, steps)
        return states, costs.T

    def sample(self, seed):
        return Transposed()


class ShortStates(Walker):
    """Returns states with one number too few."""

    def advance(self, states, roles, steps):
        states, costs = super().advance(states, roles, steps)
        return states[:, :1], costs

    def sample(self, seed):
        return ShortStates()


def _with(simulator):
    domain = Domain()
    domain.simulator = simulator
    return domain


def _episode(domain, cache):
    from egta_core.planning.episode import run_episode
    from egta_core.planning.planner import RecedingHorizonPlanner

    planners = [RecedingHorizonPlanner(domain, i, k=K, steps_per_role=STEPS, mode="random") for i in range(2)]
    return run_episode(domain, planners, horizon=2, steps_per_role=STEPS)


@pytest.mark.parametrize(
    ("simulator", "shape"),
    [(TeamCost, r"costs of shape \(\d+,\); expected \(B, N\)"), (Transposed, r"costs of shape \(2, \d+\); expected")],
    ids=["(B,) costs", "(N, B) costs"],
)
@pytest.mark.parametrize(
    "front_end", [_build, _explore, _draw, _episode], ids=["build", "exploration", "adaptive sampling", "episode"]
)
def test_costs_of_the_wrong_shape_are_the_plugins_bug_on_every_path_never_a_game(simulator, shape, front_end):
    with pytest.raises(PluginBugError, match=rf"test_engine\.{simulator.__name__}\.advance returned {shape}"):
        front_end(_with(simulator()), MemoryCache())


def test_states_of_the_wrong_shape_are_the_plugins_bug():
    with pytest.raises(PluginBugError, match=r"ShortStates\.advance returned states of shape \(\d+, 1\)"):
        _build(_with(ShortStates()), None)
