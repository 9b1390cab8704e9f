"""Planning under noise, still decentralized: miscoordination and team cost against the noise level.

Over the first ``--scenarios`` suite scenarios, with noisy humans (``human_noise``) in the world,
two robots plan closed loop (k = 3, a switch every 5 steps) with the planner's default solver
(pure-or-least-regret), each with its own seed (robot 1: the scenario's index, robot 2: that plus
1000). Each robot estimates its meta-game from ``--samples`` noise realizations per replan:

- ``shared``: seeded from the observation (``egta_core.planning.planner.observation_seed``: the state
  rounded to 1e-6 and the step) — the planner's default;
- ``own``: seeded from the robot's own seed and the step (independent samples);
- ``noise-free model``: the robots plan as if the humans were deterministic (``human_noise = 0`` in
  their model), in the same noisy world.

Usage::

    python benchmarks/noise_planning.py [--scenarios 20] [--samples 5]
"""

from __future__ import annotations

import argparse

import numpy as np

from egta_core.api import default_host
from egta_core.planning.episode import run_episode
from egta_core.planning.planner import RecedingHorizonPlanner, miscoordinated_switches
from egta_core.planning.statistics import mean_interval
from egtakit_domains.collaborative_transport import CollaborativeTransport
from egtakit_domains.collaborative_transport.report import summarize
from egtakit_domains.collaborative_transport.scenarios import suite


def episode(parameters, model, seeds, samples, index):
    host = default_host()
    world = CollaborativeTransport(**parameters)
    planners = [
        RecedingHorizonPlanner(
            CollaborativeTransport(**model),
            i,
            solver=host.solver("pure-or-least-regret"),
            k=3,
            steps_per_role=5,
            seed=index + 1000 * i,
            samples=samples,
            sample_seeds=seeds,
        )
        for i in range(2)
    ]
    run = run_episode(world, planners, horizon=100, steps_per_role=5)
    switches, missed = miscoordinated_switches(planners)
    return summarize(world, run), switches, missed


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenarios", type=int, default=20)
    parser.add_argument("--samples", type=int, default=5)
    args = parser.parse_args()
    base = CollaborativeTransport().parameters
    layouts = [s.parameters(base) for s in suite(args.scenarios)]
    print("| human_noise | planner samples | switches | miscoordinated | team cost [95 % CI] | success |")
    print("|---:|---|---:|---:|---|---:|")
    for noise in (0.25, 0.5, 1.0):
        for label, seeds, samples, free in (
            ("shared", "shared", args.samples, False),
            ("own", "own", args.samples, False),
            ("noise-free model", "shared", 1, True),
        ):
            costs, switches, missed, success = [], 0, 0, 0
            for index, layout in enumerate(layouts):
                parameters = {**layout, "human_noise": noise}
                model = {**layout, "human_noise": 0.0} if free else parameters
                summary, s, m = episode(parameters, model, seeds, samples, index)
                costs.append(summary["scored_team_cost"])
                switches += s
                missed += m
                success += summary["success"]
            mean, low, high = mean_interval(np.array(costs))
            print(
                f"| {noise} | {label} | {switches} | {missed} ({100 * missed / max(switches, 1):.1f} %) "
                f"| {mean:.1f} [{max(low, 0):.1f}, {high:.1f}] | {success}/{len(layouts)} |",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
