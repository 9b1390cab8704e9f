"""Coverage of egtakit's confidence on answers of sampled games, over seeded trials.

Random 2-player games (costs uniform in [0, 1]) are sampled with Gaussian noise; for each
trial the game is estimated from ``n`` samples per profile, solved with ``pure-or-least-regret``
(the planner's default) and with replicator dynamics, and each returned profile's regret in the
noise-free game is compared with (a) the 95 % bootstrap interval (200 resamples) and (b) the
certified bound regret + 2 epsilon (Hoeffding over the observed sample range, 95 %).

Usage::

    python benchmarks/samples.py [--trials 200]
"""

from __future__ import annotations

import argparse

import numpy as np

from egta_core.api import solve
from egta_core.game import MetaGame


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=200)
    args = parser.parse_args()
    print(
        "| strategies | samples per profile | noise sd | answers | bootstrap 95 % interval covers the true regret "
        "| certified bound holds | median interval width | median epsilon |"
    )
    print("|---:|---:|---:|---:|---:|---:|---:|---:|")
    for size, samples, noise in ((3, 5, 0.1), (3, 20, 0.1), (4, 10, 0.2), (4, 40, 0.2)):
        covered = held = answers = 0
        widths, epsilons = [], []
        for trial in range(args.trials):
            rng = np.random.default_rng([size, samples, trial])
            truth = MetaGame(rng.uniform(size=(size, size, 2)))
            profiles = np.repeat(np.array(list(np.ndindex(size, size))), samples, axis=0)
            costs = truth.costs[tuple(profiles.T)] + rng.normal(0.0, noise, size=(len(profiles), 2))
            game = MetaGame.from_samples((size, size), profiles, costs)
            for name in ("pure-or-least-regret", "replicator-dynamics"):
                result = solve(game, name, seed=trial)
                for e in result.equilibria:
                    true_regret = truth.regret(list(e.strategies))
                    answers += 1
                    covered += e.regret_interval[0] - 1e-12 <= true_regret <= e.regret_interval[1] + 1e-12
                    held += true_regret <= e.regret_bound
                    widths.append(e.regret_interval[1] - e.regret_interval[0])
                    epsilons.append(result.epsilon)
        print(
            f"| {size}x{size} | {samples} | {noise} | {answers} | {100 * covered / answers:.1f} % "
            f"| {100 * held / answers:.1f} % | {np.median(widths):.3f} | {np.median(epsilons):.3f} |"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
