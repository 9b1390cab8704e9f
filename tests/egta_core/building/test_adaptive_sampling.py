"""Adaptive sampling: it certifies what it claims, with fewer samples than uniform sampling."""

import numpy as np
import pytest

from egta_core.building.adaptive_sampling import adaptive_sample, domain_draw, uniform_sample
from egta_core.errors import EgtaError
from egta_core.games.metagame import MetaGame


def noisy(truth: MetaGame, sd: float, trial: int):
    def draw(requests):
        return np.array(
            [truth.costs[p] + np.random.default_rng([trial, *p, i]).normal(0.0, sd, size=2) for p, i in requests]
        )

    return draw


def test_adaptive_certifies_with_fewer_samples_and_is_right_in_the_true_game():
    used, baseline_used = [], []
    for trial in range(6):
        truth = MetaGame(np.random.default_rng([8, trial]).uniform(0, 10, size=(8, 8, 2)))
        game, report = adaptive_sample(noisy(truth, 1.0, trial), (8, 8), epsilon=1.0, budget=100_000)
        _, baseline = uniform_sample(noisy(truth, 1.0, trial), (8, 8), epsilon=1.0, budget=100_000)
        assert report.certified and report.regret <= report.regret_upper <= 1.0
        assert truth.regret(report.candidate) <= 1.0  # the certificate holds in the noise-free game
        assert baseline.certified and truth.regret(baseline.candidate) <= 1.0
        assert game.samples is not None and len(game.samples) == report.samples
        used.append(report.samples)
        baseline_used.append(baseline.samples)
    # not every run (a walk misled by single samples can cost more), but most, and in total
    assert sum(a < u for a, u in zip(used, baseline_used, strict=True)) >= 5
    assert sum(used) < 0.75 * sum(baseline_used)


def test_common_random_numbers_cancel_in_the_paired_differences():
    # every profile's sample s shifted by the same noise (sd 3): the deviators' gains are exact in every pair,
    # so epsilon 0.1 is certified with fewer samples than one of each profile; independent noise of sd 3 needs
    # thousands
    truth = MetaGame(np.random.default_rng([8, 4]).uniform(0, 10, size=(8, 8, 2)))

    def common(requests):
        return np.array([truth.costs[p] + np.random.default_rng([4, i]).normal(0, 3.0, size=2) for p, i in requests])

    _, report = adaptive_sample(common, (8, 8), epsilon=0.1, budget=100_000)
    assert report.certified and report.regret_upper == 0.0 and report.samples < 64
    assert truth.regret(report.candidate) == 0.0
    _, alone = adaptive_sample(noisy(truth, 3.0, 4), (8, 8), epsilon=0.1, budget=100_000)
    assert alone.samples > 20 * report.samples


def test_a_profile_surely_worse_than_epsilon_is_eliminated():
    # no pure equilibrium; the least-regret profile has regret 0.313 (seed [8, 0])
    truth = MetaGame(np.random.default_rng([8, 0]).uniform(0, 10, size=(8, 8, 2)))
    _, report = adaptive_sample(noisy(truth, 1.0, 0), (8, 8), epsilon=0.5, budget=200_000)
    assert report.certified and truth.regret(report.candidate) <= 0.5


def test_the_budget_bounds_the_work_and_is_reported():
    truth = MetaGame(np.random.default_rng(1).uniform(0, 10, size=(4, 4, 2)))
    _, report = adaptive_sample(noisy(truth, 3.0, 1), (4, 4), epsilon=0.01, budget=200)
    assert not report.certified and report.samples <= 200
    with pytest.raises(EgtaError, match="below the 7"):
        adaptive_sample(noisy(truth, 1.0, 1), (4, 4), epsilon=1.0, budget=5)
    with pytest.raises(EgtaError, match="at least 2 initial"):
        uniform_sample(noisy(truth, 1.0, 1), (4, 4), epsilon=1.0, budget=100, initial=1)


def test_transport_draws_are_common_random_numbers_by_sample_index():
    from egta_core.api import default_host

    domain = default_host().domain("collaborative-transport", human_noise=0.5)
    draw = domain_draw(domain, domain.initial_state(), k=2, steps_per_role=5, seed=3)
    first = draw([((0, 1), 0), ((0, 1), 1)])
    again = domain_draw(domain, domain.initial_state(), k=2, steps_per_role=5, seed=3)([((0, 1), 0)])
    assert np.array_equal(first[0], again[0]) and not np.array_equal(first[0], first[1])
    calm = default_host().domain("collaborative-transport")
    with pytest.raises(EgtaError, match="deterministic"):
        domain_draw(calm, calm.initial_state(), k=2, steps_per_role=5)


def test_egta_game_samples_auto(tmp_path):
    from tests.conftest import run_egta

    out = tmp_path / "auto.csv"
    done = run_egta(
        "game",
        "collaborative-transport",
        "--param",
        "human_noise=0.5",
        "--samples",
        "auto",
        "--epsilon",
        "2",
        "--no-cache",
        "-o",
        str(out),
    )
    assert "certified <= 2" in done.stderr
    assert "regret 95% CI" in run_egta("solve", str(out), "--solver", "pure-equilibria").stdout
    refused = run_egta(
        "game", "collaborative-transport", "--samples", "auto", "-o", str(tmp_path / "x.csv"), check=False
    )
    assert refused.returncode == 2 and "--epsilon" in refused.stderr


def test_the_walk_samples_neighbourhoods_only_and_complete_fills_the_table():
    # noise-free costs with a pure equilibrium: two samples of each profile the walk reaches certify exactly
    truth = MetaGame(np.random.default_rng([8, 4]).uniform(0, 10, size=(8, 8, 2)))
    game, report = adaptive_sample(noisy(truth, 0.0, 4), (8, 8), epsilon=0.1, budget=1_000)
    assert report.certified and truth.regret(report.candidate) <= 0.1
    counts = game.sample_counts
    assert counts is not None and report.samples == counts.sum() < 2 * 64
    assert not game.is_complete and report.completion == 0
    filled, again = adaptive_sample(noisy(truth, 0.0, 4), (8, 8), epsilon=0.1, budget=1_000, complete=True)
    assert filled.is_complete and again.samples == report.samples
    assert again.completion == 2 * len(game.missing_profiles())
    assert np.allclose(filled.costs, truth.costs)


def test_the_start_profile_is_checked():
    truth = MetaGame(np.random.default_rng(1).uniform(0, 10, size=(4, 4, 2)))
    with pytest.raises(EgtaError, match=r"start profile \(0, 4\) is outside"):
        adaptive_sample(noisy(truth, 1.0, 1), (4, 4), epsilon=1.0, budget=100, start=(0, 4))
    _, report = adaptive_sample(noisy(truth, 0.0, 1), (4, 4), epsilon=1.0, budget=100, start=(3, 3))
    assert report.certified and truth.regret(report.candidate) <= 1.0


@pytest.mark.filterwarnings("error")
def test_three_players_certify_without_warnings():
    # with one sample per profile on entry, lines no profile of which is sampled yet must not warn (all-nan min)
    truth = MetaGame(np.random.default_rng(3).uniform(0, 10, size=(6, 6, 6, 3)))

    def draw(requests):
        return np.array([truth.costs[p] + np.random.default_rng([1, *p, i]).normal(0, 1, 3) for p, i in requests])

    _, report = adaptive_sample(draw, (6, 6, 6), epsilon=1.0, budget=100_000)
    assert report.certified is True and truth.regret(report.candidate) <= 1.0
    assert report.samples < 2 * 6**3  # below uniform sampling's first round


def test_the_last_round_is_scaled_to_what_is_left_of_the_budget():
    from egta_core.building.adaptive_sampling import _within

    assert _within(10, [3, 3]) == [3, 3]  # fits: unchanged
    assert _within(7, [100, 1, 1]) == [5, 1, 1]  # scaled, at least one each, all of the room
    assert sum(_within(5, [10, 10, 10])) <= 5 and min(_within(5, [10, 10, 10])) >= 1
    assert _within(2, [5, 5, 5]) == []  # not one each: the run ends


def test_one_heavy_sample_does_not_write_a_profile_off():
    from egta_core.building.adaptive_sampling import ONE_SAMPLE_DOUBT, _certification_cost, _Pool, _tail

    # player 0 gains 3 by leaving (0, 0) for (1, 0) on one sample each; player 1 gains nothing
    costs = {(0, 0): (5.0, 1.0), (1, 0): (2.0, 1.0), (0, 1): (5.0, 1.0), (1, 1): (2.0, 1.0)}
    pool = _Pool(lambda requests: np.array([costs[p] for p, _ in requests]), (2, 2))
    pool.add(list(costs))
    tail = _tail((2, 2), 0.95)
    # with a typical spread of 0.5 the gain still reads 3 - 1.5 * 0.5 >= epsilon 1: written off
    assert _certification_cost(pool, (0, 0), tail, 1.0, prior=0.5) == np.inf
    # with a typical spread of 2 one sample of 3 is within the noise: the profile keeps a finite price
    price = _certification_cost(pool, (0, 0), tail, 1.0, prior=2.0)
    assert ONE_SAMPLE_DOUBT == 1.5 and np.isfinite(price) and price > 0
    # a deviation with two or more pairs is taken at its mean: no doubt once a spread is measured
    pool.add(list(costs))
    assert _certification_cost(pool, (0, 0), tail, 1.0, prior=2.0) == np.inf


def test_a_candidate_with_regret_near_epsilon_does_not_keep_the_budget():
    # seeded random game 32 of benchmarks/sampling.py: (2, 1) has true regret 1.022 at epsilon 1, so its bounds
    # straddle epsilon for tens of thousands of samples (72,046 were spent on it before the optimistic tie-break);
    # (2, 4), true regret 0.40, looked worse on its first samples
    truth = MetaGame(np.random.default_rng([8, 32]).uniform(0, 10, size=(8, 8, 2)))
    assert truth.regret((2, 1)) > 1.0 > truth.regret((2, 4))
    _, report = adaptive_sample(noisy(truth, 1.0, 32), (8, 8), epsilon=1.0, budget=200_000)
    _, baseline = uniform_sample(noisy(truth, 1.0, 32), (8, 8), epsilon=1.0, budget=200_000)
    assert report.certified and truth.regret(report.candidate) <= 1.0
    assert report.samples < baseline.samples
