import math

import numpy as np
import pytest

from egta_core.planning.statistics import mean_interval, proportion_interval


def test_the_t_interval_of_a_known_sample():
    # mean 3, sd 1.5811 (ddof 1), n 5: half-width t(0.975, 4) * sd / sqrt 5 = 2.776445 * 0.707107
    mean, low, high = mean_interval([1, 2, 3, 4, 5])
    assert mean == 3.0
    assert high - mean == pytest.approx(2.7764451 * math.sqrt(2.5) / math.sqrt(5), rel=1e-6)
    assert mean - low == pytest.approx(high - mean)


def test_a_t_interval_covers_the_mean_about_95_percent_of_the_time():
    rng = np.random.default_rng(3)
    covered = sum(low <= 1.0 <= high for _, low, high in (mean_interval(rng.normal(1.0, 2.0, 8)) for _ in range(4000)))
    assert 0.94 < covered / 4000 < 0.96


def test_too_few_values_give_nan_bounds_and_nans_are_dropped():
    assert mean_interval([2.0, math.nan])[0] == 2.0 and math.isnan(mean_interval([2.0])[1])
    assert all(math.isnan(v) for v in mean_interval([]))


def test_wilson_interval_at_the_edges_and_a_known_value():
    p, low, high = proportion_interval(50, 50)
    assert p == 1.0 and high == 1.0 and low == pytest.approx(0.9287, abs=1e-4)
    p, low, high = proportion_interval(0, 10)
    assert p == 0.0 and low == 0.0 and high == pytest.approx(0.2775, abs=1e-4)
    assert proportion_interval(5, 10)[1:] == pytest.approx((0.2366, 0.7634), abs=1e-4)
    with pytest.raises(ValueError, match="successes"):
        proportion_interval(3, 2)


def test_a_paired_comparison_sees_a_consistent_loss_that_overlapping_intervals_hide():
    # the reference varies a lot between scenarios; the method is always 1 worse: per-method intervals
    # overlap, the paired difference does not contain 0
    from egta_core.planning.statistics import paired_comparison

    rng = np.random.default_rng(0)
    base = rng.normal(50, 15, size=30)
    reference = {s: [v] for s, v in enumerate(base)}
    method = {s: [v + 1 + rng.normal(0, 0.1)] for s, v in enumerate(base)}
    _, low_a, high_a = mean_interval([v[0] for v in method.values()])
    _, low_b, high_b = mean_interval(base)
    assert low_a < high_b and low_b < high_a  # the unpaired intervals overlap
    paired = paired_comparison(method, reference)
    assert paired.interval == "paired t" and paired.low > 0.9 and paired.high < 1.1
    assert (paired.wins, paired.ties, paired.losses) == (0, 0, 30) and paired.p_value < 1e-6
    assert paired.text().startswith("+1.0") and "0/0/30" in paired.text()


def test_several_runs_a_scenario_get_a_cluster_bootstrap_and_only_shared_scenarios_count():
    from egta_core.planning.statistics import paired_comparison

    method = {"a": [1.0, 3.0], "b": [5.0, 5.0], "c": [2.0, 2.0], "only here": [100.0]}
    reference = {"a": [2.0, 2.0], "b": [5.0, 5.0], "c": [4.0, 4.0]}
    paired = paired_comparison(method, reference, seed=1)
    assert paired.scenarios == 3 and paired.interval == "cluster bootstrap"
    assert paired.mean == pytest.approx(-2 / 3) and (paired.wins, paired.ties, paired.losses) == (1, 2, 0)
    assert paired.low <= paired.mean <= paired.high
    assert paired_comparison(method, reference, seed=1) == paired  # seeded
    assert np.isnan(paired_comparison({"a": [1.0]}, {"a": [1.0]}).p_value)  # all ties: no test


def test_a_rate_over_clustered_runs_is_wider_than_wilson_over_the_runs():
    from egta_core.planning.statistics import cluster_rate_interval

    outcomes = {s: [1] * 5 if s % 5 else [0] * 5 for s in range(50)}  # whole scenarios fail together
    rate, low, high = cluster_rate_interval(outcomes)
    wilson = proportion_interval(200, 250)
    assert rate == pytest.approx(0.8) and wilson[0] == pytest.approx(0.8)
    assert high - low > 1.5 * (wilson[2] - wilson[1])
    assert np.isnan(cluster_rate_interval({"a": [1, 0]})[1])


def test_a_rate_that_never_varies_still_gets_an_interval_from_the_number_of_scenarios():
    from egta_core.planning.statistics import cluster_rate_interval

    rate, low, high = cluster_rate_interval({s: [0, 0, 0, 0, 0] for s in range(3)})
    assert rate == 0.0 and low == 0.0 and high == pytest.approx(proportion_interval(0, 3)[2])
