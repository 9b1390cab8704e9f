"""Statistics for experiment reports: intervals for a mean and a rate, and paired comparisons.

- :func:`mean_interval` (Student t) and :func:`proportion_interval` (Wilson) for independent values;
- :func:`paired_comparison`: a method against a reference on the same scenarios — the mean
  difference with an interval that respects the clustering of runs in scenarios, win/tie/loss
  counts and a Wilcoxon signed-rank p;
- :func:`cluster_rate_interval`: a rate over runs grouped in scenarios.

With too few values to say anything the bounds are NaN, never a made-up zero width.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Mapping, Sequence
from dataclasses import dataclass
from typing import TypeVar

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


#: A scenario's key (a name, an index): anything hashable.
Key = TypeVar("Key", bound=Hashable)


@dataclass(frozen=True)
class PairedComparison:
    """A method against a reference on the same scenarios: ``method - reference`` (lower is better).

    Attributes
    ----------
    mean, low, high : float
        The mean over scenarios of the per-scenario difference and its 95 % interval (NaN bounds for
        fewer than two scenarios).
    interval : {"paired t", "cluster bootstrap"}
        How the interval was made: a paired t over scenario differences when every scenario has one
        run on each side, else a percentile bootstrap that resamples whole scenarios (the runs of a
        scenario — seeds, world draws — are not independent of each other).
    wins, ties, losses : int
        Scenarios where the method is lower, equal (within ``tie``) or higher.
    p_value : float
        Two-sided Wilcoxon signed-rank test of the scenario differences (NaN when all tie).
    scenarios : int
        Scenarios both sides ran.
    """

    mean: float
    low: float
    high: float
    interval: str
    wins: int
    ties: int
    losses: int
    p_value: float
    scenarios: int

    def text(self, digits: int = 2) -> str:
        """``-5.28 [-13.1, 2.55], 41/2/7, p = 0.004``."""
        interval = "" if math.isnan(self.low) else f" [{self.low:.{digits}f}, {self.high:.{digits}f}]"
        p = "–" if math.isnan(self.p_value) else (f"{self.p_value:.3f}" if self.p_value >= 0.001 else "< 0.001")
        return f"{self.mean:+.{digits}f}{interval}, {self.wins}/{self.ties}/{self.losses}, p {p}"


def paired_comparison(
    method: Mapping[Key, Sequence[float]],
    reference: Mapping[Key, Sequence[float]],
    *,
    level: float = 0.95,
    tie: float = 1e-9,
    draws: int = 2000,
    seed: int = 0,
) -> PairedComparison:
    """``method - reference`` over the scenarios both ran (see :class:`PairedComparison`).

    ``method`` and ``reference`` map a scenario to its runs' values (one or more: seeds, world draws).
    A scenario's difference is the mean of its method runs minus the mean of its reference runs;
    ``tie`` is relative to the larger absolute scenario mean. The bootstrap is seeded by ``seed``.
    """
    if not 0 < level < 1:
        raise ValueError(f"level must be in (0, 1), got {level!r}")
    shared = [s for s in method if s in reference]
    differences, single = [], True
    for scenario in shared:
        a = np.asarray(method[scenario], dtype=float)
        b = np.asarray(reference[scenario], dtype=float)
        a, b = a[np.isfinite(a)], b[np.isfinite(b)]
        if a.size == 0 or b.size == 0:
            continue
        single = single and a.size == 1 and b.size == 1
        scale = max(abs(float(a.mean())), abs(float(b.mean())), 1e-300)
        difference = float(a.mean() - b.mean())
        differences.append(0.0 if abs(difference) <= tie * scale else difference)
    d = np.asarray(differences)
    n = d.size
    if n == 0:
        return PairedComparison(math.nan, math.nan, math.nan, "none", 0, 0, 0, math.nan, 0)
    mean = float(d.mean())
    wins, ties, losses = int((d < 0).sum()), int((d == 0).sum()), int((d > 0).sum())
    if n < 2:
        low = high = math.nan
        kind = "none"
    elif single:
        half = float(stats.t.ppf(0.5 + level / 2, n - 1) * d.std(ddof=1) / math.sqrt(n))
        low, high, kind = mean - half, mean + half, "paired t"
    else:
        rng = np.random.default_rng(seed)
        means = d[rng.integers(0, n, size=(draws, n))].mean(axis=1)
        tail = (1 - level) / 2
        low, high = (float(x) for x in np.quantile(means, [tail, 1 - tail]))
        kind = "cluster bootstrap"
    nonzero = d[d != 0]
    p = math.nan
    if nonzero.size:
        p = float(stats.wilcoxon(nonzero, zero_method="wilcox", alternative="two-sided").pvalue)
    return PairedComparison(mean, low, high, kind, wins, ties, losses, p, n)


def cluster_rate_interval(
    outcomes: Mapping[Key, Sequence[int | bool]], *, level: float = 0.95, draws: int = 2000, seed: int = 0
) -> tuple[float, float, float]:
    """A rate over runs grouped in scenarios, with a bootstrap interval that resamples whole scenarios.

    ``outcomes`` maps a scenario to its runs' 0/1 outcomes. Runs of one scenario share it, so they are
    not independent trials (a Wilson interval over all runs would be too narrow). Returns
    ``(rate, low, high)``: the pooled rate and the percentile interval of the pooled rate over
    scenario resamples, widened where needed to the Wilson interval of one trial per scenario (so
    a rate of 0 over three scenarios is not "[0, 0]"); NaN bounds for fewer than two scenarios,
    all NaN for none.
    """
    groups = [np.asarray(v, dtype=float) for v in outcomes.values() if len(v)]
    if not groups:
        return math.nan, math.nan, math.nan
    hits = np.array([g.sum() for g in groups])
    runs = np.array([g.size for g in groups], dtype=float)
    rate = float(hits.sum() / runs.sum())
    if len(groups) < 2:
        return rate, math.nan, math.nan
    rng = np.random.default_rng(seed)
    picks = rng.integers(0, len(groups), size=(draws, len(groups)))
    rates = hits[picks].sum(axis=1) / runs[picks].sum(axis=1)
    tail = (1 - level) / 2
    low, high = (float(x) for x in np.quantile(rates, [tail, 1 - tail]))
    # never narrower than a Wilson interval with one trial per scenario: a rate of 0 or 1 in every
    # resample would otherwise give a zero-width interval from a handful of scenarios
    m = len(groups)
    z = float(stats.norm.ppf(0.5 + level / 2))
    centre = (rate + z * z / (2 * m)) / (1 + z * z / m)
    half = z * math.sqrt(rate * (1 - rate) / m + z * z / (4 * m * m)) / (1 + z * z / m)
    low, high = min(low, max(0.0, centre - half)), max(high, min(1.0, centre + half))
    return rate, min(low, rate), max(high, rate)
