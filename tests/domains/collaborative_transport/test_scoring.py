"""Failure is scored: a run that has not reached the goal never looks cheaper than one that has."""

import numpy as np
import pytest

from egta_core.planning.episode import run_episode
from egtakit_domains.collaborative_transport import CollaborativeTransport
from egtakit_domains.collaborative_transport.experiment import STATIC_PAIRS, run_random, run_static
from egtakit_domains.collaborative_transport.report import failure_penalty, summarize


def _runs():
    runs = [summarize(*run_static(CollaborativeTransport, roles)) for roles in STATIC_PAIRS.values()]
    runs += [summarize(*run_random(CollaborativeTransport, seed=s, cadence=33)) for s in range(6)]
    return runs


def test_every_failed_run_scores_worse_than_every_arrived_run():
    runs = _runs()
    arrived = [r for r in runs if r["success"]]
    failed = [r for r in runs if not r["success"]]
    assert arrived and failed  # static F/F never arrives; L/L does
    for key in (0, 1):
        assert min(r["scored_player_costs"][key] for r in failed) > max(r["scored_player_costs"][key] for r in arrived)
    assert min(r["scored_team_cost"] for r in failed) > max(r["scored_team_cost"] for r in arrived)


def test_an_arriving_run_pays_no_penalty_and_a_closer_failure_pays_less():
    domain = CollaborativeTransport()
    goal = np.array([domain.params.goal_x, domain.params.goal_y])
    state = domain.initial_state()
    near, far = state.copy(), state.copy()
    near[0:2] = goal - 0.5
    far[0:2] = goal - 5.0
    for robot in (0, 1):
        assert failure_penalty(domain, near)[0][robot] < failure_penalty(domain, far)[0][robot]
    assert failure_penalty(domain, near)[1] < failure_penalty(domain, far)[1]
    arrived = summarize(*run_static(CollaborativeTransport, (0, 0)))
    assert arrived["success"] and arrived["failure_penalty"] == [0.0, 0.0, 0.0]
    assert arrived["scored_player_costs"] == arrived["player_costs"]


@pytest.mark.parametrize("horizon", [100])
def test_the_penalty_bounds_what_an_arriving_run_can_pay(horizon):
    """Per robot, an arriving run pays at most T (p1 + p2/d_min + p3 max_force); a failed one pays more."""
    domain = CollaborativeTransport()
    p = domain.params
    bound = horizon * (p.time_cost + p.proximity_cost / p.min_distance + p.control_cost * p.max_force)
    stuck = run_episode(domain, [lambda s, t: 1, lambda s, t: 1], horizon=horizon, steps_per_role=5)
    scored = summarize(domain, stuck)
    assert not scored["success"] and min(scored["scored_player_costs"]) > bound
