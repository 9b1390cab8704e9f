"""Confidence intervals for experiment reports: a mean (Student t) and a proportion (Wilson).

Both take plain sequences and return ``(estimate, low, high)``; with too few values to say
anything the bounds are NaN, never a made-up zero width.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy import stats


def mean_interval(values: Sequence[float], level: float = 0.95) -> tuple[float, float, float]:
    """The mean of ``values`` and its two-sided Student-t confidence interval.

    Parameters
    ----------
    values : sequence of float
        Independent observations (e.g. one per scenario). NaNs are dropped.
    level : float
        Confidence level, in (0, 1).

    Returns
    -------
    (mean, low, high) : tuple of float
        NaN bounds when fewer than two finite values remain; ``(nan, nan, nan)`` for none.
    """
    if not 0 < level < 1:
        raise ValueError(f"level must be in (0, 1), got {level!r}")
    data = np.asarray(values, dtype=float)
    data = data[np.isfinite(data)]
    if data.size == 0:
        return math.nan, math.nan, math.nan
    mean = float(data.mean())
    if data.size < 2:
        return mean, math.nan, math.nan
    half = float(stats.t.ppf(0.5 + level / 2, data.size - 1) * data.std(ddof=1) / math.sqrt(data.size))
    return mean, mean - half, mean + half


def proportion_interval(successes: int, trials: int, level: float = 0.95) -> tuple[float, float, float]:
    """The fraction ``successes / trials`` and its Wilson score interval (sound at 0 and at 1).

    Returns ``(nan, nan, nan)`` for no trials.
    """
    if not 0 < level < 1:
        raise ValueError(f"level must be in (0, 1), got {level!r}")
    if not 0 <= successes <= trials:
        raise ValueError(f"need 0 <= successes <= trials, got {successes} of {trials}")
    if trials == 0:
        return math.nan, math.nan, math.nan
    z = float(stats.norm.ppf(0.5 + level / 2))
    p = successes / trials
    centre = (p + z * z / (2 * trials)) / (1 + z * z / trials)
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / (1 + z * z / trials)
    return p, max(0.0, min(p, centre - half)), min(1.0, max(p, centre + half))
