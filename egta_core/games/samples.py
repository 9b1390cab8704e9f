"""Sampled meta-games: several cost samples per profile, and how sure an answer is.

A simulator with noise (humans are not deterministic) gives a profile's costs as an estimate:
each simulation is one *sample*. :class:`Samples` keeps every sample of a game — its profile
(a flat row-major index) and its cost vector — so a :class:`~egta_core.games.metagame.MetaGame` built from
them holds the **means** as its costs and can say, per (profile, player), how many samples there
are and how spread they are.

How sure is a regret measured on the mean game?

- :func:`bootstrap_regret` — resample the samples with replacement (seeded), rebuild the mean
  game ``B`` times, and take the percentiles of the profile's regret there (as gameanalysis'
  ``bootstrap.mixture_regret`` does): an interval for the regret in the true game. The ``k``-th
  samples of all profiles with the same number of samples are resampled together, as one draw of
  the simulator (with common random numbers they share one noise realization, and resampling each
  profile alone would forget it; ``joint=False`` does that);
- :func:`hoeffding_epsilon` — if every sample of player ``i`` lies in a range of width ``R_i``
  (by default the range observed in the samples: an assumption, said so), Hoeffding's inequality
  with a union bound over all profiles and players bounds every mean's error by ``epsilon`` with
  probability ``1 - delta``. An equilibrium of the estimated game is then a
  ``2 epsilon``-equilibrium of the true one (Tuyls et al., 2020), so ``regret + 2 epsilon`` is a
  **certified** bound on the true regret.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from egta_core.errors import InvalidProfileError

#: Bootstrap resamples ``egta solve`` draws by default for a sampled game.
DEFAULT_BOOTSTRAP = 200
#: Default confidence level of intervals and bounds (1 - delta).
DEFAULT_CONFIDENCE = 0.95


@dataclass(frozen=True)
class Samples:
    """Every sample of a game: ``profiles (K,)`` flat row-major profile indices, ``costs (K, N)``.

    Samples are kept in the order given; a profile's samples are those with its index.
    """

    profiles: np.ndarray
    costs: np.ndarray

    def __post_init__(self) -> None:
        profiles = np.asarray(self.profiles, dtype=np.int64).reshape(-1)
        costs = np.asarray(self.costs, dtype=float)
        if costs.ndim != 2 or len(costs) != len(profiles):
            raise InvalidProfileError(f"samples: costs must have shape ({len(profiles)}, N); got {costs.shape}")
        if not np.isfinite(costs).all():
            raise InvalidProfileError("samples: every sampled cost must be finite")
        profiles.flags.writeable = False
        costs.flags.writeable = False
        object.__setattr__(self, "profiles", profiles)
        object.__setattr__(self, "costs", costs)

    def __len__(self) -> int:
        return len(self.profiles)

    def counts(self, size: int) -> np.ndarray:
        """Samples per profile, ``(size,)`` (flat row-major)."""
        return np.bincount(self.profiles, minlength=size)

    def means(self, size: int) -> np.ndarray:
        """Mean cost per (profile, player), ``(size, N)``; NaN where a profile has no sample."""
        n = self.costs.shape[1]
        total = np.zeros((size, n))
        np.add.at(total, self.profiles, self.costs)
        counts = self.counts(size)[:, None]
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(counts > 0, total / np.maximum(counts, 1), np.nan)

    def spread(self, size: int) -> np.ndarray:
        """Sample standard deviation per (profile, player) (``ddof=1``), ``(size, N)``; NaN below 2 samples."""
        means = self.means(size)
        deviation = self.costs - means[self.profiles]
        total = np.zeros_like(means)
        np.add.at(total, self.profiles, deviation**2)
        counts = self.counts(size)[:, None]
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(counts > 1, np.sqrt(total / np.maximum(counts - 1, 1)), np.nan)

    def subset(self, keep: np.ndarray, remap: np.ndarray) -> Samples:
        """The samples whose profile is in ``keep`` (bool per old profile), re-indexed by ``remap``."""
        chosen = keep[self.profiles]
        return Samples(remap[self.profiles[chosen]], self.costs[chosen])


def resampled_means(samples: Samples, size: int, draws: int, seed: int, *, joint: bool = True) -> np.ndarray:
    """``draws`` bootstrap mean games ``(draws, size, N)``, seeded by ``seed`` alone (NaN: a profile without samples).

    ``joint=True`` (default): the samples are *draws* — among the profiles with the same number of
    samples, the ``k``-th sample of each (in the order given) the ``k``-th draw — and each resample
    picks that many draws with replacement for all of them at once. With common random numbers
    (sample ``k`` of every profile shares one noise realization, as the transport domain and the
    adaptive sampler draw them) that keeps what the profiles share, so the differences a regret is
    made of vary as little as they do in the data; profiles with different numbers of samples are
    resampled independently of each other, which forgets what they share (where common random
    numbers move their costs together, as usual, that widens an interval).
    With independent samples it is as valid as resampling each profile alone. ``joint=False``:
    each profile's samples are resampled on their own (as gameanalysis does). Either way a profile
    with one sample keeps it.
    """
    rng = np.random.default_rng(seed)
    order = np.argsort(samples.profiles, kind="stable")  # by profile, each profile's samples in order
    sorted_profiles = samples.profiles[order]
    sorted_costs = samples.costs[order]
    counts = np.bincount(sorted_profiles, minlength=size)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    n = samples.costs.shape[1]
    out = np.full((draws, size, n), np.nan)
    for count in np.unique(counts[counts > 0]):
        group = np.flatnonzero(counts == count)  # profiles with this many samples, resampled together
        if joint:  # one pick of draws for the whole group
            weights = np.zeros((draws, count))
            np.add.at(weights, (np.arange(draws)[:, None], rng.integers(0, count, size=(draws, count))), 1.0)
            block = sorted_costs[starts[group][:, None] + np.arange(count)]  # (profiles, count, N)
            out[:, group, :] = np.einsum("dj,pjc->dpc", weights, block) / count
        else:
            picks = rng.integers(0, count, size=(draws, len(group), count)) + starts[group][None, :, None]
            out[:, group, :] = sorted_costs[picks].mean(axis=2)
    return out


def bootstrap_regret(
    game,
    profile: Sequence[np.ndarray],
    *,
    draws: int = DEFAULT_BOOTSTRAP,
    seed: int = 0,
    confidence: float = DEFAULT_CONFIDENCE,
    joint: bool = True,
) -> tuple[float, float]:
    """Percentile interval of ``profile``'s regret over ``draws`` bootstrap resamples of ``game``'s samples
    (:func:`resampled_means`; ``joint`` chooses how they are resampled)."""
    if game.samples is None:
        raise InvalidProfileError("the game holds no samples to bootstrap")
    means = resampled_means(game.samples, game.num_profiles, draws, seed, joint=joint)
    return regret_interval(game, profile, means, confidence=confidence)


def regret_interval(
    game, profile: Sequence[np.ndarray], means: np.ndarray, *, confidence: float = DEFAULT_CONFIDENCE
) -> tuple[float, float]:
    """Percentile interval of ``profile``'s regret over resampled mean games ``means`` ``(draws, size, N)``
    (from :func:`resampled_means`: compute them once and score every answer against the same draws)."""
    regrets = resampled_regrets(means.reshape(len(means), *game.shape, game.num_players), game.mixed_profile(profile))
    tail = (1.0 - confidence) / 2
    low, high = np.quantile(regrets, [tail, 1.0 - tail])
    return float(low), float(high)


def resampled_regrets(costs: np.ndarray, mixed: Sequence[np.ndarray]) -> np.ndarray:
    """The regret of one mixed profile in each of a batch of games ``costs`` ``(draws, *shape, N)``: ``(draws,)``.

    One contraction per player over the whole batch (the draws ride along as a leading axis)."""
    players = costs.ndim - 2
    worst = np.zeros(len(costs))
    for i in range(players):
        table = costs[..., i]  # (draws, s_1, ..., s_N)
        for k in range(players - 1, -1, -1):  # the last axis first, so earlier axes keep their positions
            if k != i:
                table = np.tensordot(table, mixed[k], axes=([k + 1], [0]))
        # table: (draws, s_i), player i's deviation costs in each draw
        regret = table @ mixed[i] - table.min(axis=1)
        worst = np.maximum(worst, regret)
    return worst


def hoeffding_epsilon(
    game, *, confidence: float = DEFAULT_CONFIDENCE, cost_range: Sequence[float] | float | None = None
) -> float:
    """A bound on every mean cost's error holding with probability ``confidence`` (Hoeffding, union bound).

    ``cost_range``: the width of each player's sample range (a number for all); default the range
    observed in the samples. Returns ``inf`` when some profile has no sample.
    """
    if game.samples is None:
        raise InvalidProfileError("the game holds no samples")
    counts = game.samples.counts(game.num_profiles)
    if (counts == 0).any():
        return math.inf
    if cost_range is None:
        widths = game.samples.costs.max(axis=0) - game.samples.costs.min(axis=0)
    else:
        widths = np.broadcast_to(np.asarray(cost_range, dtype=float), (game.num_players,))
    delta = 1.0 - confidence
    tests = game.num_profiles * game.num_players
    return float(widths.max() * math.sqrt(math.log(2 * tests / delta) / (2 * counts.min())))
