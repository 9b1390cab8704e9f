"""Coverage of egtakit's confidence on answers of sampled games, over seeded trials.

Random 2-player games (costs uniform in [0, 1]) are sampled with Gaussian noise of sd ``s``, either
**independent** per sample or with **common random numbers**: sample ``k`` of every profile shares
one noise draw ``z_k`` (per player) with weight 0.9, plus its own with weight 0.1 (variances; the
way a seeded simulator's shared randomness moves every profile's cost together). For each trial the
game is estimated from ``n`` samples per profile, solved with ``pure-or-least-regret`` (the
planner's default) and with replicator dynamics, and each returned profile's regret in the
noise-free game is compared with (a) the 95 % bootstrap interval (200 resamples) — resampling the
samples of all profiles jointly, as one draw each (the default), and each
profile's alone — and (b) the certified bound regret + 2 epsilon (Hoeffding over the observed sample
range, 95 %).

Usage::

    python benchmarks/samples.py [--trials 200]
"""

from __future__ import annotations

import argparse

import numpy as np

from egta_core.api import solve
from egta_core.games.metagame import MetaGame
from egta_core.games.samples import bootstrap_regret

#: Share of a sample's noise variance drawn in common with every profile's same sample (common random numbers).
SHARED = 0.9


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=200)
    args = parser.parse_args()
    print(
        "| noise | strategies | samples per profile | noise sd | answers "
        "| joint bootstrap covers | its median width | per-profile bootstrap covers | its median width "
        "| certified bound holds | median epsilon |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for kind in ("independent", "common"):
        for size, samples, noise in ((3, 5, 0.1), (3, 20, 0.1), (4, 10, 0.2), (4, 40, 0.2)):
            covered = {"joint": 0, "alone": 0}
            widths: dict[str, list[float]] = {"joint": [], "alone": []}
            held = answers = 0
            epsilons = []
            for trial in range(args.trials):
                rng = np.random.default_rng([size, samples, trial, kind == "common"])
                truth = MetaGame(rng.uniform(size=(size, size, 2)))
                profiles = np.repeat(np.array(list(np.ndindex(size, size))), samples, axis=0)
                own = rng.normal(0.0, noise, size=(len(profiles), 2))
                if kind == "common":  # sample k of every profile: the same shared draw
                    shared = rng.normal(0.0, noise, size=(samples, 2))[np.tile(np.arange(samples), size * size)]
                    own = np.sqrt(SHARED) * shared + np.sqrt(1 - SHARED) * own
                game = MetaGame.from_samples((size, size), profiles, truth.costs[tuple(profiles.T)] + own)
                for name in ("pure-or-least-regret", "replicator-dynamics"):
                    result = solve(game, name, seed=trial)
                    for e in result.equilibria:
                        true_regret = truth.regret(list(e.strategies))
                        answers += 1
                        for scheme, interval in (
                            ("joint", e.regret_interval),
                            ("alone", bootstrap_regret(game, e.strategies, seed=trial, joint=False)),
                        ):
                            covered[scheme] += interval[0] - 1e-12 <= true_regret <= interval[1] + 1e-12
                            widths[scheme].append(interval[1] - interval[0])
                        held += true_regret <= e.regret_bound
                        epsilons.append(result.epsilon)
            print(
                f"| {kind} | {size}x{size} | {samples} | {noise} | {answers} "
                f"| {100 * covered['joint'] / answers:.1f} % | {np.median(widths['joint']):.3f} "
                f"| {100 * covered['alone'] / answers:.1f} % | {np.median(widths['alone']):.3f} "
                f"| {100 * held / answers:.1f} % | {np.median(epsilons):.3f} |",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
