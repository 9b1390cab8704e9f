"""Adaptive against uniform sampling: samples to certify the same epsilon, and whether the answer is right.

Both samplers (``egta_core.building.adaptive_sampling``) stop at the same rule: the selected pure profile's regret
is at most ``epsilon`` with 95 % confidence (Student-t intervals on each deviator's gain over paired
samples). Reported per setting: the median samples each used, their ratio (and a seeded bootstrap
interval on the totals' ratio over the runs), how often each certified within the budget, and how
often the profile returned is an ``epsilon``-equilibrium of the noise-free game; with ``--expected
N``, a second table: how often it is within its certified bound in the expected-cost game estimated
from N fresh samples:

- transport: the collaborative-transport meta-game (8x8, k = 3, 33 steps per role; ``--robots 3``: 8x8x8) with
  ``human_noise`` > 0 at the start of the paper's scenario and of suite scenarios; its noise-free
  game is the same domain with ``human_noise = 0``;
- random: 8x8 games with costs uniform in [0, 10] and Gaussian noise (sd 1), seeded; the noise-free
  game is the one the noise was added to.

Usage::

    python benchmarks/sampling.py [--trials 40] [--scenarios 6] [--per-run] [--robots 3 --transport-only]
        [--tuning-set | --validation-set] [--initial N] [--one-sample-doubt K] [--expected N]

Settings are chosen on ``--tuning-set`` (other layouts, other seeds) and reported on the default set;
``--validation-set`` is a third set for checking a change on games that took no part in choosing it.
"""

from __future__ import annotations

import argparse
import statistics

import numpy as np

from egta_core.building import adaptive_sampling as sampling
from egta_core.building.adaptive_sampling import adaptive_sample, domain_draw, uniform_sample
from egta_core.building.builder import build_domain_metagame
from egta_core.games.metagame import MetaGame
from egtakit_domains.collaborative_transport import CollaborativeTransport
from egtakit_domains.collaborative_transport.scenarios import suite

BUDGET = 200_000
#: ``--tuning-set``: the suite seed of its layouts and the offset of its noise seeds and random games
TUNING_SUITE = 7
TUNING_SEEDS = 1000
#: ``--validation-set``: the same for a third set, used neither to choose settings nor for the report
VALIDATION_SUITE = 11
VALIDATION_SEEDS = 2000


#: sample indices of the expected-cost estimate (``--expected``): far above any sampler's, so independent of them
EXPECTED_FROM = 10**6


def expected_game(draw, shape, samples: int) -> MetaGame:
    """The mean game of ``samples`` fresh samples of every profile (indices from :data:`EXPECTED_FROM`)."""
    profiles = list(np.ndindex(*shape))
    total = np.zeros((len(profiles), len(shape)))
    for s in range(EXPECTED_FROM, EXPECTED_FROM + samples):
        total += draw([(p, s) for p in profiles])
    return MetaGame((total / samples).reshape(*shape, len(shape)))


def row(label, adaptive, uniform, truths, epsilon):
    a = [r.samples for r in adaptive]
    u = [r.samples for r in uniform]
    right_a = sum(t.regret(r.candidate) <= epsilon for r, t in zip(adaptive, truths, strict=True))
    right_u = sum(t.regret(r.candidate) <= epsilon for r, t in zip(uniform, truths, strict=True))
    ratios = np.array(u) / np.array(a)
    ratio = statistics.median(ratios)
    total = sum(u) / sum(a)
    n = len(a)
    # 95 % bootstrap interval of the totals' ratio over the runs (seeded: the table is reproducible)
    picks = np.random.default_rng(0).integers(0, n, size=(2000, n))
    low, high = np.quantile(np.array(u)[picks].sum(axis=1) / np.array(a)[picks].sum(axis=1), [0.025, 0.975])
    print(
        f"| {label} | {epsilon:g} | {n} | {statistics.median(a):.0f} | {statistics.median(u):.0f} | {ratio:.1f}x "
        f"| {total:.1f}x [{low:.1f}, {high:.1f}] | {int((ratios >= 5).sum())}/{len(ratios)} "
        f"| {sum(r.certified for r in adaptive)}/{n} | {sum(r.certified for r in uniform)}/{n} "
        f"| {right_a}/{n} | {right_u}/{n} |",
        flush=True,
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=40)
    parser.add_argument("--scenarios", type=int, default=6)
    parser.add_argument("--per-run", action="store_true", help="also print each run's sample counts")
    parser.add_argument(
        "--robots", type=int, default=2, help="robots of the transport meta-game (8 role sequences each; default 2)"
    )
    parser.add_argument("--transport-only", action="store_true", help="skip the random-game rows")
    parser.add_argument(
        "--tuning-set",
        action="store_true",
        help="layouts of another suite seed and other noise seeds (for choosing settings; report on the default set)",
    )
    parser.add_argument(
        "--validation-set",
        action="store_true",
        help="a third set of layouts, noise seeds and random games, for checking a change chosen on the tuning set "
        "on games that took no part in choosing it",
    )
    parser.add_argument("--initial", type=int, default=None, help="the adaptive sampler's initial samples per profile")
    parser.add_argument(
        "--one-sample-doubt",
        type=float,
        default=None,
        metavar="K",
        help=f"the adaptive sampler's sampling.ONE_SAMPLE_DOUBT (default {sampling.ONE_SAMPLE_DOUBT:g})",
    )
    parser.add_argument(
        "--expected",
        type=int,
        default=0,
        metavar="N",
        help="also estimate each transport layout's expected-cost game from N fresh samples per profile and "
        "report how often each answer's regret there is within its certified bound (coverage)",
    )
    args = parser.parse_args()
    if args.one_sample_doubt is not None:
        sampling.ONE_SAMPLE_DOUBT = args.one_sample_doubt
    players = args.robots
    shape = (8,) * players
    print(
        "| game | epsilon | runs | adaptive samples (median) | uniform samples (median) | uniform / adaptive (median) "
        "| uniform / adaptive (totals) [95 % CI over runs] | runs with ratio >= 5x "
        "| adaptive certified | uniform certified | adaptive answer epsilon-NE of the noise-free game | uniform's |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    base = CollaborativeTransport().parameters
    if args.tuning_set and args.validation_set:
        parser.error("--tuning-set and --validation-set are different sets: choose one")
    if args.tuning_set or args.validation_set:
        suite_seed = TUNING_SUITE if args.tuning_set else VALIDATION_SUITE
        layouts = [s.parameters(base) for s in suite(args.scenarios, seed=suite_seed)]
    else:
        layouts = [{}] + [s.parameters(base) for s in suite(args.scenarios - 1)]
    offset = TUNING_SEEDS if args.tuning_set else VALIDATION_SEEDS if args.validation_set else 0
    options = {} if args.initial is None else {"initial": args.initial}
    coverage = []
    for noise in (0.5, 1.0):
        expected: dict[int, MetaGame] = {}
        for epsilon in (2.0, 1.0):
            adaptive, uniform, truths = [], [], []
            for index, layout in enumerate(layouts):
                noisy = CollaborativeTransport(**{**layout, "robots": players, "human_noise": noise})
                calm = CollaborativeTransport(**{**layout, "robots": players, "human_noise": 0.0})
                state = noisy.initial_state()
                truths.append(build_domain_metagame(calm, state, k=3, steps_per_role=33))
                for sampler, out, extra in ((adaptive_sample, adaptive, options), (uniform_sample, uniform, {})):
                    draw = domain_draw(noisy, state, k=3, steps_per_role=33, seed=offset + index)
                    out.append(sampler(draw, shape, epsilon=epsilon, budget=BUDGET, **extra)[1])
                if args.expected and index not in expected:
                    expected[index] = expected_game(draw, shape, args.expected)
            game = "transport" if players == 2 else f"transport, {players} robots"
            row(f"{game}, human_noise {noise}", adaptive, uniform, truths, epsilon)
            if args.expected:
                games = [expected[i] for i in range(len(layouts))]
                coverage.append((f"{game}, human_noise {noise}", epsilon, adaptive, uniform, games))
            if args.per_run:
                print(
                    f"|   per run: adaptive {[r.samples for r in adaptive]}, uniform {[r.samples for r in uniform]} "
                    f"(uniform certified {[r.certified for r in uniform]}) |"
                )
    if coverage:
        print()
        print(
            f"| game | epsilon | runs | adaptive: regret in the expected game ({args.expected} samples) <= its bound "
            "| <= epsilon | uniform: <= its bound | <= epsilon |"
        )
        print("|---|---:|---:|---:|---:|---:|---:|")
        for label, epsilon, adaptive, uniform, games in coverage:
            cells = []
            for runs in (adaptive, uniform):
                regrets = [g.regret(r.candidate) for r, g in zip(runs, games, strict=True)]
                cells += [
                    sum(x <= r.regret_upper for x, r in zip(regrets, runs, strict=True)),
                    sum(x <= epsilon for x in regrets),
                ]
            print(f"| {label} | {epsilon:g} | {len(games)} | " + " | ".join(f"{c}/{len(games)}" for c in cells) + " |")
    for epsilon in () if args.transport_only else (1.0, 0.5):
        adaptive, uniform, truths = [], [], []
        for trial in range(offset, offset + args.trials):
            rng = np.random.default_rng([8, trial])
            truth = MetaGame(rng.uniform(0, 10, size=(8, 8, 2)))

            def draw(requests, truth=truth, trial=trial):
                out = []
                for profile, index in requests:
                    noise = np.random.default_rng([trial, *profile, index]).normal(0.0, 1.0, size=2)
                    out.append(truth.costs[profile] + noise)
                return np.array(out)

            truths.append(truth)
            adaptive.append(adaptive_sample(draw, (8, 8), epsilon=epsilon, budget=BUDGET, **options)[1])
            uniform.append(uniform_sample(draw, (8, 8), epsilon=epsilon, budget=BUDGET)[1])
        row("random 8x8, noise sd 1", adaptive, uniform, truths, epsilon)
        if args.per_run:
            print(f"|   per run: adaptive {[r.samples for r in adaptive]}, uniform {[r.samples for r in uniform]} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
