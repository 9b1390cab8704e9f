"""The planner's ``search="explore"``: the exploration loop as a robot's search, seed-free."""

import numpy as np
import pytest

from egta_core.api import default_host
from egta_core.building.builder import build_domain_metagame
from egta_core.planning.episode import run_episode
from egta_core.planning.planner import RecedingHorizonPlanner, miscoordinated_switches
from egta_core.planning.utilities import team_objective, utility_game

HOST = default_host()


@pytest.mark.parametrize("utility", ["own", "team"])
def test_the_explore_search_selects_an_equilibrium_of_the_full_game(utility):
    domain = HOST.domain("collaborative-transport", robots="3")
    state = domain.initial_state()
    planner = RecedingHorizonPlanner(domain, 0, k=2, steps_per_role=5, search="explore", utility=utility)
    planner.role(state, 0)
    record = planner.history[-1]
    full = build_domain_metagame(domain, state, k=2, steps_per_role=5)
    game = utility_game(full, utility, team_objective(domain, full.costs), [])
    assert game.regret(list(record.selected.strategies)) <= 1e-9 * game.cost_scale
    assert record.profiles_simulated < full.num_profiles
    expected = float(team_objective(domain, full.costs)[record.selected.pure_profile()])
    assert record.objective == pytest.approx(expected, rel=1e-12)


def test_independently_seeded_robots_exploring_agree_at_every_switch_with_four_roles():
    domain = HOST.domain("collaborative-transport", robots="3", roles="leader,follower,yield,detour")
    planners = [
        RecedingHorizonPlanner(domain, i, k=2, steps_per_role=5, seed=1000 * i, search="explore", utility="team")
        for i in range(3)
    ]
    episode = run_episode(domain, planners, horizon=30, steps_per_role=5)
    switches, bad = miscoordinated_switches(planners)
    assert switches == 6 and bad == 0
    assert np.isfinite(episode.costs).all()
