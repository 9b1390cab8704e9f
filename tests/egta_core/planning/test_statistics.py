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
