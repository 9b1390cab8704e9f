import math

import numpy as np

from egtakit_domains.collaborative_transport import CollaborativeTransport
from egtakit_domains.collaborative_transport.scenarios import (
    CLEARANCE,
    PREFERENCE_SPREAD,
    SUITE_SEED,
    TRAVEL,
    draw,
    suite,
    tuning_set,
)


def test_a_scenario_depends_on_its_seed_and_index_alone():
    assert suite(10)[7] == suite(8)[7] == draw(SUITE_SEED, 7)
    assert suite(3) == suite(3)


def test_the_tuning_set_and_the_suite_share_no_scenario():
    layouts = {tuple(sorted(s.overrides.items())) for s in suite(60)}
    assert not layouts & {tuple(sorted(s.overrides.items())) for s in tuning_set(60)}


def test_every_scenario_keeps_its_promises():
    humans = set()
    for scenario in suite(50):
        o = scenario.overrides
        start, goal = np.array([o["start_x"], o["start_y"]]), np.array([o["goal_x"], o["goal_y"]])
        assert TRAVEL[0] <= np.linalg.norm(goal - start) <= TRAVEL[1]
        assert ((0.5 <= np.r_[start, goal]) & (np.r_[start, goal] <= 9.5)).all()
        assert abs(o["start_angle"]) <= math.pi / 6
        humans.add(scenario.humans)
        for h in range(1, scenario.humans + 1):
            for end in ("start", "goal"):
                point = np.array([o[f"human{h}_{end}_x"], o[f"human{h}_{end}_y"]])
                assert min(np.linalg.norm(point - start), np.linalg.norm(point - goal)) >= CLEARANCE
        for name, factor in scenario.scales.items():
            spread = PREFERENCE_SPREAD[name.split("_", 1)[1]]
            assert 1 - spread <= factor <= 1 + spread
    assert humans == {1, 2, 3}


def test_robots_differ_and_their_weights_scale_the_runs_own_parameters():
    scenario = suite(1)[0]
    base = CollaborativeTransport(control_cost=2).parameters
    parameters = scenario.parameters(base)
    assert parameters["robot1_control_cost"] == 2 * scenario.scales["robot1_control_cost"]
    assert parameters["robot1_control_cost"] != parameters["robot2_control_cost"]
    domain = CollaborativeTransport(**parameters)  # a valid domain
    assert domain.simulator.humans == scenario.humans
