"""The cost-to-go on the tuning set: a hand weight against a rollout value, closed loop, k = 2, 3, 6.

    python benchmarks/cost_to_go.py [SCENARIOS] [--rollout-only] [--ks 2,3,4,5,6]

(default 10 scenarios: the tuning set's first 10; ``--rollout-only`` skips the weights, ``--ks`` the
look-aheads to run, default 2, 3, 6)

For each cost-to-go (weight 0, weight 1, and the rollout with no weight) and each utility (own, team),
how many scenarios arrive and the mean team objective J (the robots' own costs summed, scored).
The tuning set is disjoint from the evaluation suite, so nothing here is tuned on what the docs report.
"""

from __future__ import annotations

import time

import numpy as np

from egta_core.api import default_host
from egta_core.planning.episode import run_episode
from egta_core.planning.planner import RecedingHorizonPlanner
from egtakit_domains.collaborative_transport import CollaborativeTransport
from egtakit_domains.collaborative_transport.report import summarize
from egtakit_domains.collaborative_transport.scenarios import tuning_set

CONFIGURATIONS = {
    "weight 0": {"cost_to_go": 0.0},
    "weight 1": {"cost_to_go": 1.0},
    "rollout 100, no weight": {"cost_to_go_rollout": 100.0, "cost_to_go": 0.0},
}


def run(count: int, ks: tuple[int, ...] = (2, 3, 6), rollout_only: bool = False) -> None:
    """Print one line per (utility, cost-to-go, k)."""
    base = CollaborativeTransport().parameters
    scenarios = tuning_set(count)
    for utility in ("own", "team"):
        for label, extra in CONFIGURATIONS.items():
            if rollout_only and not label.startswith("rollout"):
                continue
            for k in ks:
                arrived, objective, start = 0, [], time.perf_counter()
                for scenario in scenarios:
                    parameters = {**scenario.parameters(base), **extra}
                    planners = [
                        RecedingHorizonPlanner(
                            CollaborativeTransport(**parameters),
                            i,
                            solver=default_host().solver("pure-or-least-regret"),
                            k=k,
                            steps_per_role=5,
                            utility=utility,  # type: ignore[arg-type]
                            seed=1000 * i,
                        )
                        for i in range(2)
                    ]
                    world = CollaborativeTransport(**parameters)
                    summary = summarize(world, run_episode(world, planners, horizon=100, steps_per_role=5))
                    arrived += summary["success"]
                    objective.append(sum(summary["scored_player_costs"]))
                print(
                    f"utility {utility:4s}  {label:22s} k={k}: arrived {arrived}/{len(scenarios)}, "
                    f"mean J {np.mean(objective):.1f}  ({time.perf_counter() - start:.1f} s)",
                    flush=True,
                )


if __name__ == "__main__":
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenarios", type=int, nargs="?", default=10)
    parser.add_argument("--rollout-only", action="store_true", help="only the rollout cost-to-go")
    parser.add_argument("--ks", default="2,3,6", help="look-aheads k, comma-separated (default 2,3,6)")
    args = parser.parse_args()
    run(args.scenarios, tuple(int(k) for k in args.ks.split(",")), args.rollout_only)
