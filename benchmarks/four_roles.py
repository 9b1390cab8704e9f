"""How close the four-role planner's exploration stays to the full game, where the full game can be built.

    python benchmarks/four_roles.py [SCENARIOS]   (default 10: the tuning set's first 10 scenarios)

Two robots with the four-role library (``leader,follower,yield,detour``: 64 x 64 = 4,096 profiles a
replan at k = 3), team utility and the rollout cost-to-go — the suite's four-role planner. At every
state where its exploring robots replanned, the whole 64 x 64 table is built too and the profile of
least J found: the script counts how often exploration selected that profile (and its first roles),
and the J exploration gave up, relative to the table's least J (the price of anarchy of the search).
It also prints the simulated profiles per replan of each. The tuning set is disjoint from the suite.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from egta_core.building.builder import build_domain_metagame
from egta_core.planning.episode import run_episode
from egta_core.planning.planner import RecedingHorizonPlanner
from egta_core.planning.utilities import team_objective
from egtakit_domains.collaborative_transport import CollaborativeTransport
from egtakit_domains.collaborative_transport.experiment import FOUR_ROLES
from egtakit_domains.collaborative_transport.scenarios import tuning_set

K, STEPS = 3, 5


def main(count: int) -> int:
    base = CollaborativeTransport().parameters
    same = first = replans = 0
    ratios: list[float] = []
    explored: list[int] = []
    start = time.perf_counter()
    for scenario in tuning_set(count):
        parameters = {
            **scenario.parameters(base),
            "roles": FOUR_ROLES,
            "cost_to_go_rollout": 100.0,
            "cost_to_go": 0.0,
        }

        def factory(parameters=parameters):
            return CollaborativeTransport(**parameters)

        domain = factory()
        planners = [
            RecedingHorizonPlanner(
                factory(), i, k=K, steps_per_role=STEPS, search="best-response", utility="team", seed=i
            )
            for i in range(2)
        ]
        episode = run_episode(domain, planners, horizon=100, steps_per_role=STEPS)
        model = factory()
        for record in planners[0].history:
            game = build_domain_metagame(model, episode.states[record.step], k=K, steps_per_role=STEPS)
            j = team_objective(model, game.costs).reshape(-1)
            best = int(np.argmin(j))
            chosen = int(np.ravel_multi_index(record.selected.pure_profile(), game.costs.shape[:-1]))
            same += chosen == best
            size = len(model.roles[0])
            profile = np.unravel_index(best, game.costs.shape[:-1])
            first += all(
                a // size ** (K - 1) == b // size ** (K - 1)
                for a, b in zip(record.selected.pure_profile(), profile, strict=True)
            )
            ratios.append(float(j[chosen] / j[best]))
            explored.append(record.profiles_simulated)
            replans += 1
        print(f"{scenario.name}: {len(planners[0].history)} replans ({time.perf_counter() - start:.0f} s)", flush=True)
    ratios_array = np.array(ratios)
    print(
        f"\n{count} scenarios, {replans} replans: exploration selected the table's least-J profile at {same} "
        f"({same / replans:.0%}), the same first roles at {first} ({first / replans:.0%}); J of its selection over "
        f"the least J: median {np.median(ratios_array):.5f}, mean {ratios_array.mean():.5f}, largest "
        f"{ratios_array.max():.5f}; profiles simulated per replan: median {np.median(explored):.0f} of 4096"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main(int(sys.argv[1]) if len(sys.argv) > 1 else 10))
