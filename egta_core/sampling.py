"""Spend samples where they decide the answer: adaptive sampling of a noisy meta-game.

Uniform sampling gives every profile as many samples as the noisiest decision needs. The answer a
planner takes, though — a pure profile and whether any player would leave it — depends only on
that profile and its unilateral deviations, its *neighbourhood* (``1 + sum_i (|S_i| - 1)`` profiles
of ``prod |S_i|``). :func:`adaptive_sample` samples neighbourhoods only, by a best-response walk, and
certifies one of them by **successive elimination**:

1. the neighbourhood of a start profile gets ``initial`` samples each (2: a mean and a spread); a
   profile whose whole neighbourhood is sampled is *explored*;
2. each mean gets a confidence interval ``mean ± z sd / sqrt(n)`` (normal quantile ``z`` at
   ``1 - delta / (2 m)``, a Bonferroni bound over the ``m`` means of a neighbourhood: a
   variance-based bound, far tighter than Hoeffding's on these costs). A profile's regret's upper
   bound is ``max_i (upper cost of the profile - min over deviations of the lower cost)``;
3. the *candidate* is the explored profile that would be cheapest to certify if the current means
   and spreads held (deviation ``d`` needs ``(z (sd_c + sd_d) / (epsilon + mean_d - mean_c))**2``
   samples of itself and of the candidate);
4. **walk**: if a player would leave the candidate (on the means), that player's best response is
   explored next. **Explore**: while certifying the candidate would cost more samples than all
   exploring so far, the most promising sampled but unexplored profile (least regret over its
   sampled deviations) is explored — a ski-rental rule: never more than about twice what the better
   of exploring and certifying costs;
5. otherwise, if the candidate's regret upper bound is at most ``epsilon`` it is an
   ``epsilon``-equilibrium with the stated confidence and sampling stops; if its *lower* bound
   exceeds ``epsilon`` it is eliminated; else more samples go to the candidate and to every deviation
   still *in contention* (its lower bound below the candidate's upper bound for that player) — an
   eighth as many again as each has, so the intervals shrink geometrically — and the loop repeats,
   until the budget is spent.

Why this rule: the planner needs one pure profile it can certify, not every equilibrium, and its
certificate reads only a neighbourhood; a successive-elimination rule spends samples only on the
deviations that could still overturn it. Progressive sampling with pruning (Areyan Viqueira et al.)
bounds *every* profile's error, which a single certified answer does not need. The confidence is
per neighbourhood: the candidate is chosen from the data, so with several candidates tried the
stated level is nominal (the benchmark measures how often the answer is right). Profiles never
sampled are missing from the returned game unless ``complete=True``. :func:`uniform_sample` is the
baseline: ``initial`` samples of every profile, then one more of every profile per round, with the
candidate chosen from the whole mean game (a pure equilibrium of least social cost, else the
least-regret profile), until the same regret bound holds.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence, Set
from dataclasses import dataclass

import numpy as np
from scipy.stats import norm

from egta_core.errors import EgtaError
from egta_core.game import MetaGame

#: ``draw(requests) -> costs``: ``requests`` is a list of ``(profile, sample index)`` pairs, the result
#: ``(len(requests), N)``: sample ``index`` of each pure profile (a deterministic function of both).
Draw = Callable[[list[tuple[tuple[int, ...], int]]], np.ndarray]


@dataclass
class SamplingReport:
    """How a sampling run ended."""

    samples: int
    candidate: tuple[int, ...]
    regret: float
    regret_upper: float
    certified: bool
    rounds: int
    #: samples drawn after the answer only to complete the table (``adaptive_sample(complete=True)``)
    completion: int = 0


class _Pool:
    """Every sample drawn, with running sums per profile (so a round costs what it samples, not the total)."""

    def __init__(self, draw: Draw, shape: Sequence[int]) -> None:
        self.draw = draw
        self.shape = tuple(shape)
        size = int(np.prod(self.shape))
        self.count = np.zeros(size, dtype=np.int64)
        self.sums: np.ndarray | None = None
        self.squares: np.ndarray | None = None
        self.rows: list[np.ndarray] = []
        self.values: list[np.ndarray] = []

    def add(self, profiles: Sequence[tuple[int, ...]], times: Sequence[int] | None = None) -> None:
        """``times[j]`` more samples of ``profiles[j]`` (one each by default)."""
        times = [1] * len(profiles) if times is None else list(times)
        requests = []
        for profile, extra in zip(profiles, times, strict=True):
            flat = int(np.ravel_multi_index(profile, self.shape))
            requests += [(profile, int(self.count[flat]) + j) for j in range(extra)]
            self.count[flat] += extra
        costs = np.asarray(self.draw(requests), dtype=float)
        flats = np.array([np.ravel_multi_index(p, self.shape) for p, _ in requests], dtype=np.int64)
        if self.sums is None:
            self.sums = np.zeros((len(self.count), costs.shape[1]))
            self.squares = np.zeros_like(self.sums)
        assert self.squares is not None
        np.add.at(self.sums, flats, costs)
        np.add.at(self.squares, flats, costs**2)
        self.rows.append(flats)
        self.values.append(costs)

    @property
    def total(self) -> int:
        return int(self.count.sum())

    def means(self) -> np.ndarray:
        assert self.sums is not None
        means = self.sums / np.maximum(self.count, 1)[:, None]
        means[self.count == 0] = np.nan  # never sampled
        return means.reshape(*self.shape, -1)

    def game(self) -> MetaGame:
        rows = np.concatenate(self.rows)
        profiles = np.stack(np.unravel_index(rows, self.shape), axis=1)
        return MetaGame.from_samples(self.shape, profiles, np.concatenate(self.values))

    def bounds(self, profile: tuple[int, ...], z: float) -> tuple[np.ndarray, np.ndarray]:
        assert self.sums is not None and self.squares is not None
        flat = int(np.ravel_multi_index(profile, self.shape))
        n = int(self.count[flat])
        mean = self.sums[flat] / n
        if n < 2:
            return mean - np.inf, mean + np.inf
        variance = np.maximum(self.squares[flat] - n * mean**2, 0.0) / (n - 1)
        half = z * np.sqrt(variance / n)
        return mean - half, mean + half

    def spreads(self) -> np.ndarray:
        """Sample standard deviation per (profile, player), flat profiles; inf with fewer than 2 samples."""
        assert self.sums is not None and self.squares is not None
        n = self.count[:, None].astype(float)
        with np.errstate(invalid="ignore", divide="ignore"):
            variance = np.maximum(self.squares - self.sums**2 / n, 0.0) / (n - 1)
        return np.where(n >= 2, np.sqrt(variance), np.inf)

    def samples_of(self, profile: tuple[int, ...]) -> int:
        return int(self.count[int(np.ravel_multi_index(profile, self.shape))])


def _deviations(profile: tuple[int, ...], shape: Sequence[int]) -> list[list[tuple[int, ...]]]:
    return [
        [profile[:i] + (s,) + profile[i + 1 :] for s in range(size) if s != profile[i]] for i, size in enumerate(shape)
    ]


def _complete(count: np.ndarray, shape: Sequence[int]) -> np.ndarray:
    """Mask of the pure profiles whose neighbourhood (the profile and all its unilateral deviations) is sampled."""
    sampled = count.reshape(tuple(shape)) > 0
    complete = sampled.copy()
    for i in range(len(shape)):
        complete &= sampled.all(axis=i, keepdims=True)
    return complete


def _candidate(means: np.ndarray) -> tuple[int, ...]:
    """The selected pure profile of a mean game ``(|S1|, ..., |SN|, N)``: a pure equilibrium of least social
    cost, else the least-regret pure profile."""
    players = means.shape[-1]
    regrets = np.zeros(means.shape[:-1])
    for i in range(players):
        own = means[..., i]
        regrets = np.maximum(regrets, own - own.min(axis=i, keepdims=True))
    span = float(means.max() - means.min()) or 1.0
    key = np.round(regrets / span, 9) * 1e6 + np.round(means.sum(axis=-1) / span, 9)
    return tuple(int(i) for i in np.unravel_index(int(np.argmin(key)), means.shape[:-1]))


def _mean_regret(means: np.ndarray, profile: tuple[int, ...]) -> float:
    """Regret of ``profile`` on the mean game, over its sampled deviations."""
    return max(
        float(means[profile + (i,)] - np.nanmin(means[profile[:i] + (slice(None),) + profile[i + 1 :] + (i,)]))
        for i in range(means.shape[-1])
    )


def _frontier(
    means: np.ndarray, sampled: np.ndarray, explored: np.ndarray, eliminated: Set[tuple[int, ...]]
) -> tuple[int, ...] | None:
    """The sampled, unexplored profile of least regret over its sampled deviations (then least social cost)."""
    regrets = np.zeros(means.shape[:-1])
    for i in range(means.shape[-1]):
        own = means[..., i]
        regrets = np.maximum(regrets, own - np.nanmin(own, axis=i, keepdims=True))
    key = np.where(sampled & ~explored, regrets * 1e6 + np.nansum(means, axis=-1), np.inf)
    for profile in eliminated:
        key[profile] = np.inf
    if not np.isfinite(key).any():
        return None
    return tuple(int(i) for i in np.unravel_index(int(np.argmin(key)), key.shape))


def _best_deviation(means: np.ndarray, profile: tuple[int, ...]) -> tuple[int, ...] | None:
    """The best response of the player who gains most by leaving ``profile`` (None if no one gains)."""
    gains = []
    for i in range(means.shape[-1]):
        own = means[profile[:i] + (slice(None),) + profile[i + 1 :] + (i,)]
        gains.append((float(own[profile[i]] - own.min()), i, int(np.argmin(own))))
    gain, i, best = max(gains)
    return profile[:i] + (best,) + profile[i + 1 :] if gain > 0 else None


def _regret_upper(pool: _Pool, candidate: tuple[int, ...], confidence: float):
    shape = pool.shape
    groups = _deviations(candidate, shape)
    z = _z(shape, confidence)
    low_c, high_c = pool.bounds(candidate, z)
    upper = lower = 0.0
    contenders: list[tuple[int, ...]] = []
    for i, group in enumerate(groups):
        bounds = [pool.bounds(d, z) for d in group]
        lows = [b[0][i] for b in bounds]
        upper = max(upper, float(high_c[i] - min(lows)) if lows else 0.0)
        lower = max(lower, float(low_c[i] - min(b[1][i] for b in bounds)) if bounds else 0.0)
        contenders += [d for d, low in zip(group, lows, strict=True) if low < high_c[i]]
    return upper, lower, contenders


def _z(shape: Sequence[int], confidence: float) -> float:
    """The normal quantile of the Bonferroni bound over a neighbourhood's means."""
    means = (1 + sum(int(n) - 1 for n in shape)) * len(shape)
    return float(norm.ppf(1 - (1 - confidence) / (2 * means)))


def _certification_cost(
    means: np.ndarray, spreads: np.ndarray, counts: np.ndarray, profile: tuple[int, ...], z: float, epsilon: float
) -> float:
    """Samples still needed to certify ``profile``'s regret ``<= epsilon``, if the means and spreads held.

    Deviation ``d`` of player ``i`` needs ``n >= (z (sd_c + sd_d) / (epsilon + mean_d - mean_c))**2`` samples,
    both of it and of the candidate (inf if the candidate's mean is worse by epsilon or more).
    """
    need_candidate = 0.0
    extra = 0.0
    for i in range(means.shape[-1]):
        line = profile[:i] + (slice(None),) + profile[i + 1 :]
        room = epsilon + means[line + (i,)] - means[profile + (i,)]
        sd = spreads[line + (i,)] + spreads[profile + (i,)]
        with np.errstate(invalid="ignore", divide="ignore"):
            need = np.where(room > 0, (z * sd / np.where(room > 0, room, 1.0)) ** 2, np.inf)
        need[profile[i]] = 0.0
        need = np.nan_to_num(need, nan=np.inf, posinf=np.inf)
        need_candidate = max(need_candidate, float(need.max()))
        extra += float(np.maximum(need - counts[line], 0.0).sum())
    return extra + max(0.0, need_candidate - float(counts[profile]))


def _finish(pool: _Pool, candidate, upper, epsilon, rounds, fill: int = 0) -> tuple[MetaGame, SamplingReport]:
    """The report; then, with ``fill``, that many samples of every profile never sampled (the completion)."""
    used = pool.total
    regret = _mean_regret(pool.means(), candidate)
    unsampled = [tuple(int(i) for i in p) for p in np.argwhere(pool.count.reshape(pool.shape) == 0)]
    if fill and unsampled:
        pool.add(unsampled, [fill] * len(unsampled))
    return pool.game(), SamplingReport(
        used, candidate, regret, float(upper), upper <= epsilon, rounds, pool.total - used
    )


#: A new candidate replaces the one being certified only if its estimated cost is below this fraction of it.
HYSTERESIS = 0.5


def _check(shape: Sequence[int], *, epsilon: float, budget: int, initial: int, first: int) -> None:
    if epsilon <= 0 or budget < 1 or initial < 2:
        raise EgtaError("sampling needs epsilon > 0, a budget >= 1 and at least 2 initial samples")
    if initial * first > budget:
        raise EgtaError(
            f"the budget of {budget} samples is below the {initial * first} the first round needs "
            f"({initial} of each of {first} profiles)"
        )


def adaptive_sample(
    draw: Draw,
    shape: Sequence[int],
    *,
    epsilon: float,
    budget: int,
    confidence: float = 0.95,
    initial: int = 2,
    start: Sequence[int] | None = None,
    complete: bool = False,
) -> tuple[MetaGame, SamplingReport]:
    """Sample until the selected pure profile's regret is certified ``<= epsilon`` or ``budget`` samples are spent.

    Parameters
    ----------
    draw, shape
        The sampled game: :data:`Draw` and the number of strategies per player.
    epsilon, confidence
        Stop once the candidate's regret is ``<= epsilon`` with this confidence.
    budget
        At most this many samples (the first neighbourhood must fit).
    initial
        Samples of a profile when it first enters (at least 2: a mean and a spread).
    start
        The profile the best-response walk starts from (the first strategy of each player by default;
        a planner passes its last equilibrium).
    complete
        Afterwards give every profile never sampled ``initial`` samples, so the returned game is
        complete (solvers refuse a game with missing profiles); these samples are counted apart in
        the report (``completion``), not in ``samples``.

    Returns
    -------
    The game of every sample drawn (means as costs; profiles never sampled are missing unless
    ``complete``) and the report; see the module docstring.
    """
    shape = tuple(int(n) for n in shape)
    _check(shape, epsilon=epsilon, budget=budget, initial=initial, first=1 + sum(n - 1 for n in shape))
    pool = _Pool(draw, shape)
    current = tuple(0 for _ in shape) if start is None else tuple(int(i) for i in start)
    if len(current) != len(shape) or any(not 0 <= i < n for i, n in zip(current, shape, strict=True)):
        raise EgtaError(f"start profile {current} is outside the game's shape {shape}")
    rounds = 0
    eliminated: set[tuple[int, ...]] = set()
    best: tuple[tuple[int, ...], float] | None = None

    def enter(profile: tuple[int, ...]) -> bool:
        """Sample the neighbourhood of ``profile`` ``initial`` times; False if the budget does not allow it."""
        new = [p for p in [profile, *(d for g in _deviations(profile, shape) for d in g)] if not pool.samples_of(p)]
        if pool.total + initial * len(new) > budget:
            return False
        if new:
            pool.add(new, [initial] * len(new))
        return True

    enter(current)
    z = _z(shape, confidence)
    explore_spent = pool.total
    held: tuple[int, ...] | None = None
    while True:
        rounds += 1
        means = pool.means()
        counts = pool.count.reshape(shape)
        explored = _complete(pool.count, shape)
        for profile in eliminated:
            explored[profile] = False
        spreads = pool.spreads().reshape(means.shape)
        # the candidate: the explored profile cheapest to certify (then least social cost)
        options = [tuple(int(i) for i in p) for p in np.argwhere(explored)]
        costs = [_certification_cost(means, spreads, counts, p, z, epsilon) for p in options]
        candidate = (
            min(zip(costs, [float(means[p].sum()) for p in options], options, strict=True))[2] if options else None
        )
        # hysteresis: keep the profile being certified unless another would cost less than half as much more
        # (noisy cost estimates would otherwise switch between near-tied candidates, wasting each one's samples)
        if held is not None and held in options and candidate is not None:
            if costs[options.index(candidate)] >= HYSTERESIS * costs[options.index(held)]:
                candidate = held
        held = candidate
        # the walk: a player who would leave the candidate (on the means) sends the search to that player's
        # best response, whose neighbourhood is sampled first
        step = None if candidate is None else _best_deviation(means, candidate)
        if step is not None and not _complete(pool.count, shape)[step] and enter(step):
            explore_spent = pool.total
            continue
        # exploring further (the most promising sampled profile not yet explored) is worth it while it has
        # cost less than certifying the candidate would (ski rental: at most twice the better choice)
        if candidate is None or min(costs) > explore_spent:
            frontier = _frontier(means, counts > 0, _complete(pool.count, shape), eliminated)
            if frontier is not None and enter(frontier):
                explore_spent = pool.total
                continue
        if candidate is None:  # every explored profile is surely worse than epsilon: keep the least upper bound
            assert best is not None
            return _finish(pool, best[0], best[1], epsilon, rounds, initial if complete else 0)
        upper, lower, contenders = _regret_upper(pool, candidate, confidence)
        if best is None or upper < best[1]:
            best = (candidate, upper)
        if lower > epsilon:  # surely not an epsilon-equilibrium: eliminate it, try the next
            eliminated.add(candidate)
            continue
        wanted = [candidate, *dict.fromkeys(contenders)]
        # an eighth as many again as each has: the half-widths shrink geometrically, with little overshoot
        times = [max(1, pool.samples_of(p) // 8) for p in wanted]
        if upper <= epsilon or pool.total + sum(times) > budget:
            return _finish(pool, candidate, upper, epsilon, rounds, initial if complete else 0)
        pool.add(wanted, times)


def uniform_sample(
    draw: Draw,
    shape: Sequence[int],
    *,
    epsilon: float,
    budget: int,
    confidence: float = 0.95,
    initial: int = 2,
) -> tuple[MetaGame, SamplingReport]:
    """The baseline: one more sample of every profile per round, the same stopping rule as :func:`adaptive_sample`."""
    everything = list(np.ndindex(*(int(s) for s in shape)))
    _check(shape, epsilon=epsilon, budget=budget, initial=initial, first=len(everything))
    pool = _Pool(draw, shape)
    pool.add(everything, [initial] * len(everything))
    rounds = 0
    while True:
        rounds += 1
        candidate = _candidate(pool.means())
        upper, _, _ = _regret_upper(pool, candidate, confidence)
        if upper <= epsilon or pool.total + len(everything) > budget:
            return _finish(pool, candidate, upper, epsilon, rounds)
        pool.add(everything)


def domain_draw(domain, state: np.ndarray, *, k: int, steps_per_role: int, seed: int = 0) -> Draw:
    """The :data:`Draw` of a noisy domain's role-sequence game at ``state``: sample ``s`` of every profile is
    simulated with the noise realization ``sample(sample_seed(seed, s))`` (common random numbers: one
    realization for all profiles), ``egta game --samples``' seeds."""
    from egta_core.builder import domain_source, sample_seed
    from egta_core.contracts import Stochastic, implements
    from egta_core.exploration import ProfileOracle

    source = domain_source(domain)
    if not implements(source, Stochastic) or not source.is_stochastic:
        raise EgtaError(f"domain {domain.name!r} is deterministic with these parameters: nothing to sample")
    oracles: dict[int, ProfileOracle] = {}

    def draw(requests: list[tuple[tuple[int, ...], int]]) -> np.ndarray:
        out = np.empty((len(requests), len(domain.roles)))
        by_sample: dict[int, list[int]] = {}
        for position, (_, index) in enumerate(requests):
            by_sample.setdefault(index, []).append(position)
        for index, positions in by_sample.items():
            if index not in oracles:
                realization = source.sample(sample_seed(seed, index))
                oracles[index] = ProfileOracle(domain, state, k=k, steps_per_role=steps_per_role, source=realization)
            out[positions] = oracles[index].costs([requests[p][0] for p in positions])
        return out

    return draw
