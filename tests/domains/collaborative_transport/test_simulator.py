import numpy as np
import pytest

from egta_core.errors import EgtaError, UnknownNameError
from egtakit_domains.collaborative_transport import CollaborativeTransport
from egtakit_domains.collaborative_transport.parameters import TransportParameters
from egtakit_domains.collaborative_transport.simulator import DONE, FOLLOWER, LEADER, STATE_SIZE, TransportSimulator


def free_simulator(**overrides):
    """No friction, no controller gains: the rod moves only by what we push."""
    base = dict(
        rod_drag=0.0,
        rod_angular_drag=0.0,
        goal_gain=0.0,
        velocity_damping=0.0,
        orientation_gain=0.0,
        orientation_damping=0.0,
        avoidance_gain=0.0,
    )
    return TransportSimulator(TransportParameters().with_overrides({**base, **overrides}))


def test_without_forces_momentum_and_angular_velocity_are_conserved():
    sim = free_simulator()
    state = sim.initial_state()
    state[2:4] = 0.3, -0.2
    state[5] = 0.4
    out, _ = sim.advance(state[None], np.array([[LEADER, LEADER]]), 20)
    np.testing.assert_allclose(out[0, 2:4], [0.3, -0.2])
    assert out[0, 5] == pytest.approx(0.4)
    np.testing.assert_allclose(out[0, 0:2], state[0:2] + 20 * 0.1 * np.array([0.3, -0.2]))


def test_torque_sign_upward_push_on_the_right_end_turns_the_rod_counterclockwise():
    sim = free_simulator()
    state = sim.initial_state()
    forces = np.array([[[0.0, 0.0], [0.0, 1.0]]])  # robot 2 (right end) pushes up
    sim.controls = lambda states, roles: forces
    out, _ = sim.step(state[None], np.array([[LEADER, LEADER]]))
    assert out[0, 5] > 0  # alpha'' = r x F / I > 0
    assert out[0, 5] == pytest.approx(0.5 * 1.0 / sim.inertia * 0.1)
    assert out[0, 3] == pytest.approx(1.0 / sim.parameters.rod_mass * 0.1)


def test_equal_pushes_at_both_ends_translate_without_turning():
    sim = free_simulator()
    sim.controls = lambda states, roles: np.array([[[1.0, 0.5], [1.0, 0.5]]])
    out, _ = sim.step(sim.initial_state()[None], np.array([[LEADER, LEADER]]))
    assert out[0, 5] == 0.0
    np.testing.assert_allclose(out[0, 2:4], np.array([2.0, 1.0]) / sim.parameters.rod_mass * 0.1)


def test_translating_the_whole_scene_translates_the_trajectory():
    shift = {"x": 3.0, "y": -2.0}
    names = TransportParameters.names()
    moved = {n: getattr(TransportParameters(), n) + shift[n[-1]] for n in names if n.endswith(("_x", "_y"))}
    base, shifted = TransportSimulator(), TransportSimulator(TransportParameters().with_overrides(moved))
    roles = np.array([[LEADER, FOLLOWER]])
    a, cost_a = base.advance(base.initial_state()[None], roles, 40)
    b, cost_b = shifted.advance(shifted.initial_state()[None], roles, 40)
    offset = np.zeros(STATE_SIZE)
    offset[[0, 6, 10, 14]] = shift["x"]
    offset[[1, 7, 11, 15]] = shift["y"]
    np.testing.assert_allclose(b[0], a[0] + offset, atol=1e-9)
    np.testing.assert_allclose(cost_b, cost_a, atol=1e-9)


def test_follower_far_from_the_goal_only_levels_the_rod():
    sim = TransportSimulator()
    state = sim.initial_state()
    state[6:8] = 50.0, 50.0  # humans far away: no avoidance terms
    state[10:12] = -50.0, 50.0
    forces = sim.controls(state[None], np.array([[LEADER, FOLLOWER]]))[0]
    np.testing.assert_allclose(forces[1], 0.0, atol=1e-12)  # w = 0 and the rod is level: nothing to do
    state[4] = 0.2  # tilted: the follower pushes to level it, perpendicular to the rod
    forces = sim.controls(state[None], np.array([[LEADER, FOLLOWER]]))[0]
    direction = np.array([np.cos(0.2), np.sin(0.2)])
    assert abs(forces[1] @ direction) < 1e-12 and np.linalg.norm(forces[1]) > 0


def test_leader_pulls_toward_its_goal_and_follower_does_not_far_from_goal():
    sim = TransportSimulator()
    state = sim.initial_state()
    state[6:8], state[10:12] = (50.0, -50.0), (-50.0, -50.0)
    forces = sim.controls(state[None], np.array([[LEADER, FOLLOWER]]))[0]
    to_goal = sim.robot_goals[0] - sim.robot_positions(state[None])[0, 0]
    assert forces[0] @ to_goal > 0.99 * np.linalg.norm(forces[0]) * np.linalg.norm(to_goal)
    assert np.linalg.norm(forces[0]) == pytest.approx(sim.parameters.goal_gain)


def test_follower_copies_beta_of_its_leader_control_at_the_goal():
    sim = TransportSimulator()
    state = sim.initial_state()
    state[0:2] = sim.goal + np.array([0.0, -0.4])  # w = 1 - 0.4/3 for both ends... close to the goal
    state[6:8], state[10:12] = (50.0, -50.0), (-50.0, -50.0)
    lead = sim.controls(state[None], np.array([[LEADER, LEADER]]))[0]
    follow = sim.controls(state[None], np.array([[FOLLOWER, FOLLOWER]]))[0]
    distance = np.linalg.norm(sim.robot_goals - sim.robot_positions(state[None])[0], axis=1)
    w = np.clip(1 - distance / sim.parameters.weight_distance, 0, 1)[:, None]
    # the rod is level and at rest: u^o = 0, so follower = w * beta * leader
    np.testing.assert_allclose(follow, w * sim.parameters.beta * lead, atol=1e-12)


def test_stage_cost_is_p1_plus_p2_over_distance_plus_p3_control():
    sim = TransportSimulator()
    state = sim.initial_state()
    roles = np.array([[LEADER, FOLLOWER]])
    forces = sim.controls(state[None], roles)[0]
    d = sim.human_distance(state[None])[0]
    _, costs = sim.step(state[None], roles)
    p = sim.parameters
    expected = p.time_cost + p.proximity_cost / d + p.control_cost * np.linalg.norm(forces, axis=1)
    np.testing.assert_allclose(costs[0], expected)


def test_distance_is_to_the_rod_segment_not_its_ends():
    sim = TransportSimulator()
    state = sim.initial_state()
    state[6:8] = 1.0, 1.7  # above the midpoint
    state[10:12] = 30.0, 30.0
    assert sim.human_distance(state[None])[0] == pytest.approx(0.7)


def test_episode_end_is_absorbing():
    sim = TransportSimulator()
    state = sim.initial_state()
    state[DONE] = 1.0
    out, costs = sim.advance(state[None], np.array([[LEADER, LEADER]]), 5)
    np.testing.assert_array_equal(out[0], state)
    assert not costs.any()


def test_reaching_the_goal_sets_done():
    sim = TransportSimulator()
    state = sim.initial_state()
    state[0:2] = sim.goal + 0.05
    out, _ = sim.step(state[None], np.array([[LEADER, LEADER]]))
    assert out[0, DONE] == 1.0


def test_parameters_are_validated_and_overridable_by_name():
    assert CollaborativeTransport(control_cost="2.5").params.control_cost == 2.5
    with pytest.raises(UnknownNameError, match="did you mean 'control_cost'"):
        CollaborativeTransport(contrl_cost=1)
    with pytest.raises(EgtaError, match="'beta' must be strictly between 0 and 1"):
        CollaborativeTransport(beta=1.5)
    with pytest.raises(EgtaError, match="'dt' must be positive"):
        CollaborativeTransport(dt=0)
    with pytest.raises(EgtaError, match="not a number"):
        CollaborativeTransport(dt="fast")


def test_bad_roles_are_refused():
    sim = TransportSimulator()
    with pytest.raises(EgtaError, match=r"roles must be role indices: 0 \(leader\), 1 \(follower\)"):
        sim.advance(sim.initial_state()[None], np.array([[0, 2]]), 1)


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ("leader,walker", "unknown role 'walker'; choose from leader, follower, yield, detour"),
        ("leader", "needs at least two roles"),
        ("leader,follower,leader", "'leader' is listed twice"),
    ],
)
def test_the_role_library_is_a_checked_parameter(value, message):
    with pytest.raises(EgtaError, match=message):
        CollaborativeTransport(roles=value)


def test_the_role_library_names_each_robots_roles_and_defaults_to_the_papers():
    assert CollaborativeTransport().roles[0] == ("leader", "follower")
    four = CollaborativeTransport(roles=" leader, follower,yield ,detour")
    assert [tuple(r) for r in four.roles] == [("leader", "follower", "yield", "detour")] * 2
    assert four.parameters["roles"] == "leader,follower,yield,detour"  # one spelling: one cache key
    reordered = TransportSimulator(TransportParameters().with_overrides({"roles": "follower,leader"}))
    paper = TransportSimulator()
    state = paper.initial_state()[None]
    swapped = reordered.advance(state, np.array([[1, 0]]), 20)  # role 1 is the leader here
    np.testing.assert_array_equal(swapped[1], paper.advance(state, np.array([[0, 1]]), 20)[1])


def _near_human(sim):
    state = sim.initial_state()
    state[6:8] = state[0:2] + np.array([0.0, 1.2])  # a human 1.2 m above the rod's midpoint
    return state[None]


def test_yield_slows_its_push_to_the_goal_as_a_human_comes_near():
    sim = TransportSimulator(TransportParameters().with_overrides({"roles": "leader,follower,yield,detour"}))
    far = sim.initial_state()[None]
    near = _near_human(sim)
    lead_near, yield_near = (sim.controls(near, np.array([[law, law]]))[0] for law in (0, 2))
    lead_far, yield_far = (sim.controls(far, np.array([[law, law]]))[0] for law in (0, 2))
    np.testing.assert_allclose(yield_far, lead_far)  # no human within yield_radius: a leader
    assert np.linalg.norm(yield_near[0]) < np.linalg.norm(lead_near[0])  # slower near the human


def test_detour_pushes_harder_away_from_the_humans_than_the_leader():
    sim = TransportSimulator(TransportParameters().with_overrides({"roles": "leader,follower,yield,detour"}))
    near = _near_human(sim)
    lead, detour = (sim.controls(near, np.array([[law, law]]))[0] for law in (0, 3))
    assert detour[0, 1] < lead[0, 1]  # the human is above: detour pushes further down


HETEROGENEOUS = {
    "humans": 3,
    "human3_start_x": 4.0,
    "human3_start_y": 3.0,
    "robot1_time_cost": 1.3,
    "robot2_proximity_cost": 0.4,
    "robot1_control_cost": 2.0,
    "robot2_max_force": 3.5,
}


FOUR_ROLES = {"roles": "leader,follower,yield,detour", **HETEROGENEOUS}


@pytest.mark.parametrize(
    "overrides",
    [{}, {"humans": 1}, HETEROGENEOUS, FOUR_ROLES],
    ids=["paper", "one-human", "heterogeneous", "four-roles"],
)
def test_compiled_kernel_gives_the_reference_numbers(overrides):
    from egtakit_domains.collaborative_transport import kernel

    if not kernel.AVAILABLE:
        pytest.fail("numba is a dependency: the compiled kernel must be available in the test install")
    rng = np.random.default_rng(4)
    parameters = TransportParameters().with_overrides(overrides)
    reference = TransportSimulator(parameters, compiled=False)
    compiled = TransportSimulator(parameters, compiled=True)
    states = np.repeat(reference.initial_state()[None], 32, axis=0)
    states[:, 0:2] += rng.normal(size=(32, 2))
    states[:, 4] += rng.normal(size=32) * 0.3
    states[:, 6:8] += rng.normal(size=(32, 2))
    states[:, 14:16] += rng.normal(size=(32, 2))
    states[:3, DONE] = 1.0
    roles = rng.integers(0, len(parameters.role_names), (32, 2))
    for steps in (0, 1, 7, 60):
        a_states, a_costs = reference.advance(states, roles, steps)
        b_states, b_costs = compiled.advance(states, roles, steps)
        np.testing.assert_allclose(b_states, a_states, rtol=0, atol=1e-9)
        np.testing.assert_allclose(b_costs, a_costs, rtol=1e-12, atol=1e-9)
    assert reference.version != compiled.version  # their cache entries never mix


def test_both_implementations_pass_the_conformance_check():
    from egta_core.testing import check_simulator

    for compiled in (False, True):
        sim = TransportSimulator(compiled=compiled)
        check_simulator(sim, sim.initial_state())


def test_each_robot_pays_with_its_own_weights_and_pushes_within_its_own_limit():
    both = TransportParameters()
    sim = TransportSimulator(both)
    state = sim.initial_state()[None]
    roles = np.array([[LEADER, LEADER]])
    _, costs = sim.advance(state, roles, 1)
    forces = sim.controls(state, roles)[0]
    distance = max(sim.human_distance(state)[0], both.min_distance)
    mine = TransportSimulator(both.with_overrides({"robot2_time_cost": 3.0, "robot2_proximity_cost": 2.0}))
    _, own = mine.advance(state, roles, 1)
    assert own[0, 0] == pytest.approx(costs[0, 0])  # robot 1's weights did not change
    expected = 3.0 + 2.0 / distance + both.robot2_control_cost * np.linalg.norm(forces[1])
    assert own[0, 1] == pytest.approx(expected)
    weak = TransportSimulator(both.with_overrides({"robot1_max_force": 1.0}))
    limited = weak.controls(state, roles)[0]
    assert np.linalg.norm(limited[0]) == pytest.approx(1.0)  # saturated at robot 1's own limit
    np.testing.assert_allclose(limited[1], forces[1])


def test_a_shorthand_sets_both_robots_and_the_humans_count_is_checked():
    p = TransportParameters().with_overrides({"control_cost": "2", "robot2_max_force": 3})
    assert p.robot("control_cost") == (2.0, 2.0) and p.robot("max_force") == (5.6, 3.0)
    with pytest.raises(EgtaError, match="'humans' must be 1, 2 or 3"):
        TransportParameters().with_overrides({"humans": 4})
    with pytest.raises(UnknownNameError, match="control_cost"):
        TransportParameters().with_overrides({"contrl_cost": 1})


def test_an_absent_human_is_seen_by_nobody():
    """With humans = 1, human 2's slot neither moves nor enters the distance, the avoidance or the costs."""
    one = TransportSimulator(TransportParameters().with_overrides({"humans": 1}))
    state = one.initial_state()
    state[10:12] = state[0:2] + 0.05  # human 2's slot right on the rod: ignored
    out, costs = one.advance(state[None], np.array([[LEADER, FOLLOWER]]), 10)
    far = state.copy()
    far[10:12] = 100.0
    out_far, costs_far = one.advance(far[None], np.array([[LEADER, FOLLOWER]]), 10)
    np.testing.assert_allclose(costs, costs_far)
    np.testing.assert_allclose(out[0, :10], out_far[0, :10])
    assert one.human_positions(out).shape == (1, 1, 2)
