"""Spend samples where they decide the answer: adaptive sampling of a noisy meta-game.

Uniform sampling gives every profile as many samples as the noisiest decision needs. The answer a
planner takes, though — a pure profile and whether any player would leave it — depends only on
that profile and its unilateral deviations, its *neighbourhood* (``1 + sum_i (|S_i| - 1)`` profiles
of ``prod |S_i|``). :func:`adaptive_sample` samples neighbourhoods only, by a best-response walk, and
certifies one of them by **successive elimination**:

1. the neighbourhood of a start profile gets ``initial`` samples each; a profile whose whole
   neighbourhood is sampled is *explored*;
2. **paired differences**: what decides a profile ``c``'s regret is, for each unilateral deviation
   ``d`` of player ``i``, the difference ``cost_i(c) - cost_i(d)`` (the deviator's gain). Its
   estimate pairs sample ``s`` of ``c`` with sample ``s`` of ``d`` — with common random numbers (a
   domain draw seeds sample ``s`` of every profile alike) the noise both share cancels, and the
   spread of the difference is often a fraction of either cost's (0 where a deviation does not
   change what happens); with independent draws the pairs are still i.i.d., so the bound holds
   either way. Each difference gets a Student-t interval ``mean ± t sd / sqrt(n)`` over its ``n``
   pairs (``n - 1`` degrees of freedom, each side at ``delta / (2 K)``: Bonferroni over the
   neighbourhood's ``K = sum_i (|S_i| - 1)`` differences). The regret's upper bound is the largest
   upper end (and at least 0), its lower bound the largest lower end;
3. the *candidate* is the explored profile that would be cheapest to certify if the current paired
   means and spreads held (deviation ``d`` needs the least ``n`` with ``t sd / sqrt(n) <=
   epsilon - mean`` pairs; a difference with fewer than 2 pairs takes the median spread measured so
   far, and its one gain counts :data:`ONE_SAMPLE_DOUBT` such spreads less, so a single heavy-tailed
   draw does not write a profile off for good). Where no profile can be certified on the current
   means, the candidate is the one of least *optimistic* regret (each gain at the low end of its
   interval). The candidate is kept until another would cost less than half as much, or, while
   neither can be certified on the means, has a lower optimistic regret: a candidate whose regret
   sits within the noise of ``epsilon`` cannot keep the budget from one that only looked worse on
   few samples, because its optimistic regret rises to its true regret as it is sampled;
4. **walk**: if a player would leave the candidate (on the means), that player's best response is
   explored next. **Explore**: while certifying the candidate would cost more samples than all
   exploring so far, the most promising sampled but unexplored profile (least regret over its
   sampled deviations) is explored — a ski-rental rule: never more than about twice what the better
   of exploring and certifying costs;
5. otherwise, if the candidate's regret upper bound is at most ``epsilon`` it is an
   ``epsilon``-equilibrium with the stated confidence and sampling stops; if its *lower* bound
   exceeds ``epsilon`` it is eliminated; else the candidate gets an eighth as many samples again as
   it has (so the intervals shrink geometrically, with little overshoot) and every deviation still
   *in contention* (the upper end of its gain above ``epsilon``) as many as the candidate then has,
   so all their samples pair — and the loop repeats, until the budget is spent.

Why this rule: the planner needs one pure profile it can certify, not every equilibrium, and its
certificate reads only a neighbourhood; a successive-elimination rule spends samples only on the
deviations that could still overturn it. Progressive sampling with pruning (Areyan Viqueira et al.)
bounds *every* profile's error, which a single certified answer does not need. The confidence is
per neighbourhood: the candidate is chosen from the data, so with several candidates tried the
stated level is nominal (the benchmark measures how often the answer is right). Profiles never
sampled are missing from the returned game unless ``complete=True``. :func:`uniform_sample` is the
baseline: ``initial`` (at least 2) samples of every profile, then one more of every profile per round, with the
candidate chosen from the whole mean game (a pure equilibrium of least social cost, else the
least-regret profile), until the same regret bound holds.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence, Set
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.stats import norm
from scipy.stats import t as student_t

from egta_core.contracts import ProfileCache
from egta_core.errors import EgtaError
from egta_core.games.arrays import unilateral_deviations
from egta_core.games.metagame import MetaGame

#: ``draw(requests) -> costs``: ``requests`` is a list of ``(profile, sample index)`` pairs, the result
#: ``(len(requests), N)``: sample ``index`` of each pure profile (a deterministic function of both).
Draw = Callable[[list[tuple[tuple[int, ...], int]]], np.ndarray]


@dataclass
class SamplingReport:
    """How a sampling run ended."""

    samples: int
    candidate: tuple[int, ...]
    #: the candidate's regret estimated from the sample indices it shares with each deviation (with common
    #: random numbers, a difference over unequal sample sets mixes in noise the pairs cancel)
    regret: float
    regret_upper: float
    certified: bool
    rounds: int
    #: samples drawn after the answer only to complete the table (``adaptive_sample(complete=True)``)
    completion: int = 0


class _Pool:
    """Every sample drawn, in sample-index order per profile, with running sums (a round costs what it samples)."""

    def __init__(self, draw: Draw, shape: Sequence[int]) -> None:
        self.draw = draw
        self.shape = tuple(shape)
        size = int(np.prod(self.shape))
        self.count = np.zeros(size, dtype=np.int64)
        self.sums: np.ndarray | None = None
        self.rows: list[np.ndarray] = []
        self.values: list[np.ndarray] = []
        #: flat profile -> its samples ``(capacity, N)``; row ``s`` is sample index ``s``
        self.by_profile: dict[int, np.ndarray] = {}
        self._paired: dict[tuple[int, int, int], tuple[int, float, float]] = {}

    def add(self, profiles: Sequence[tuple[int, ...]], times: Sequence[int] | None = None) -> None:
        """``times[j]`` more samples of ``profiles[j]`` (one each by default)."""
        times = [1] * len(profiles) if times is None else list(times)
        requests = []
        flats = []
        for profile, extra in zip(profiles, times, strict=True):
            flat = int(np.ravel_multi_index(profile, self.shape))
            requests += [(profile, int(self.count[flat]) + j) for j in range(extra)]
            flats.append((flat, extra))
        costs = np.asarray(self.draw(requests), dtype=float)
        rows = np.repeat(np.array([f for f, _ in flats], dtype=np.int64), [e for _, e in flats])
        if self.sums is None:
            self.sums = np.zeros((len(self.count), costs.shape[1]))
        np.add.at(self.sums, rows, costs)
        start = 0
        for flat, extra in flats:
            have = int(self.count[flat])
            store = self.by_profile.get(flat)
            if store is None or len(store) < have + extra:
                grown = np.empty((max(2 * (have + extra), 8), costs.shape[1]))
                if store is not None:
                    grown[:have] = store[:have]
                store = self.by_profile[flat] = grown
            store[have : have + extra] = costs[start : start + extra]
            self.count[flat] += extra
            start += extra
        self.rows.append(rows)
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

    def paired(self, profile: tuple[int, ...], other: tuple[int, ...], player: int) -> tuple[int, float, float]:
        """``(pairs, mean, sd)`` of ``player``'s cost at ``profile`` minus at ``other``, over their common samples.

        Sample ``s`` of every profile comes from one noise realization when the draw uses common random
        numbers, so the difference's spread is that of the *difference* (often far below either cost's); with
        independent draws the pairs are still independent and identically distributed, so the bound holds
        either way. ``sd`` is inf with fewer than 2 pairs.
        """
        a = int(np.ravel_multi_index(profile, self.shape))
        b = int(np.ravel_multi_index(other, self.shape))
        pairs = int(min(self.count[a], self.count[b]))
        key = (a, b, player)
        known = self._paired.get(key)
        if known is not None and known[0] == pairs:
            return known
        if pairs == 0:
            return (0, np.nan, np.inf)
        diff = self.by_profile[a][:pairs, player] - self.by_profile[b][:pairs, player]
        mean = float(diff.mean())
        sd = float(diff.std(ddof=1)) if pairs >= 2 else np.inf
        self._paired[key] = (pairs, mean, sd)
        return self._paired[key]

    def samples_of(self, profile: tuple[int, ...]) -> int:
        return int(self.count[int(np.ravel_multi_index(profile, self.shape))])

    def typical_sd(self) -> float:
        """The median spread of the differences measured so far (0 before any has two pairs)."""
        sds = [sd for pairs, _, sd in self._paired.values() if pairs >= 2]
        return float(np.median(sds)) if sds else 0.0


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


def _paired_regret(pool: _Pool, profile: tuple[int, ...]) -> float:
    """Regret of ``profile`` estimated from its paired differences (the mean game's, when counts are equal)."""
    gains = [mean for _, pairs, mean, _, _ in _differences(pool, profile, 0.5) if pairs]
    return max(0.0, *gains) if gains else 0.0


def _frontier(
    means: np.ndarray, sampled: np.ndarray, explored: np.ndarray, eliminated: Set[tuple[int, ...]]
) -> tuple[int, ...] | None:
    """The sampled, unexplored profile of least regret over its sampled deviations (then least social cost)."""
    regrets = np.zeros(means.shape[:-1])
    for i in range(means.shape[-1]):
        own = means[..., i]
        # never-sampled profiles (nan) do not count; a line with none sampled has no sampled profile to score
        regrets = np.maximum(regrets, own - np.where(np.isnan(own), np.inf, own).min(axis=i, keepdims=True))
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


@lru_cache(maxsize=4096)
def _quantile(tail: float, pairs: int) -> float:
    """Student's t quantile at ``1 - tail`` with ``pairs - 1`` degrees of freedom (the sd is estimated)."""
    return float(student_t.ppf(1 - tail, pairs - 1))


def _differences(pool: _Pool, candidate: tuple[int, ...], tail: float):
    """Per unilateral deviation ``(deviation, pairs, mean, sd, half-width)`` of the deviator's cost difference,
    candidate minus deviation (positive: the deviator gains by leaving)."""
    out = []
    for i, group in enumerate(unilateral_deviations(candidate, pool.shape)):
        for d in group:
            pairs, mean, sd = pool.paired(candidate, d, i)
            half = np.inf if pairs < 2 else 0.0 if sd == 0 else _quantile(tail, pairs) * sd / np.sqrt(pairs)
            out.append((d, pairs, mean, sd, half))
    return out


def _regret_upper(pool: _Pool, candidate: tuple[int, ...], confidence: float, epsilon: float):
    """``(upper, lower, contenders)``: confidence bounds on the candidate's regret, and the deviations whose
    upper bound on the gain still exceeds ``epsilon`` (those more samples could still decide)."""
    tail = _tail(pool.shape, confidence)
    upper = lower = 0.0
    contenders: list[tuple[int, ...]] = []
    for d, _, mean, _, half in _differences(pool, candidate, tail):
        upper = max(upper, mean + half)
        lower = max(lower, mean - half)
        if mean + half > epsilon:
            contenders.append(d)
    return upper, lower, contenders


def _tail(shape: Sequence[int], confidence: float) -> float:
    """Each side's error probability: a two-sided Bonferroni bound over a neighbourhood's ``sum_i (|S_i| - 1)``
    differences."""
    return (1 - confidence) / (2 * max(1, sum(int(n) - 1 for n in shape)))


#: pair counts up to which :func:`_pairs_needed` reads exact t quantiles (beyond: the quantile at this count)
_EXACT_PAIRS = 1024


@lru_cache(maxsize=64)
def _reach(tail: float) -> np.ndarray:
    """``sqrt(n) / t(n)`` for ``n = 0 ... _EXACT_PAIRS`` (0 below 2 pairs): increasing in ``n``."""
    n = np.arange(_EXACT_PAIRS + 1, dtype=float)
    out = np.zeros_like(n)
    out[2:] = np.sqrt(n[2:]) / student_t.ppf(1 - tail, n[2:] - 1)
    return out


def _pairs_needed(tail: float, ratio: float) -> float:
    """The least ``n >= 2`` with ``t(n) ratio / sqrt(n) <= 1`` (``ratio``: the difference's sd over its room
    below epsilon; ``t(n)``: the t quantile with ``n - 1`` degrees of freedom)."""
    reach = _reach(tail)
    if ratio <= reach[-1]:
        return float(max(2, int(np.searchsorted(reach, ratio))))
    return (_EXACT_PAIRS / reach[-1] * ratio) ** 2 / _EXACT_PAIRS


def _certification_cost(
    pool: _Pool, profile: tuple[int, ...], tail: float, epsilon: float, prior: float, differences=None
) -> float:
    """Samples still needed to certify ``profile``'s regret ``<= epsilon``, if the paired means and spreads held.

    Deviation ``d`` needs the least ``n`` with ``t sd / sqrt(n) <= epsilon - mean`` pairs (``mean``, ``sd``:
    of the deviator's cost difference, profile minus ``d``; :func:`_pairs_needed`), so ``n`` samples both of
    it and of the profile (inf if the deviator gains epsilon or more on the means). ``differences``:
    :func:`_differences` of ``profile``, when the caller has them already.
    """
    need_profile = 2.0
    extra = 0.0
    for d, pairs, mean, sd, _ in _differences(pool, profile, tail) if differences is None else differences:
        if pairs < 2:  # no spread yet: the typical one of the differences measured so far, and one sample's
            sd = prior  # gain counts that many spreads less (one heavy-tailed draw must not write a profile off)
            mean -= ONE_SAMPLE_DOUBT * prior
        room = epsilon - mean
        if not room > 0:
            return np.inf
        need = _pairs_needed(tail, sd / room)
        need_profile = max(need_profile, need)
        extra += max(need - pool.samples_of(d), 0.0)
    return extra + max(0.0, need_profile - pool.samples_of(profile))


def _optimistic_regret(
    pool: _Pool, profile: tuple[int, ...], tail: float, z: float, prior: float, differences=None
) -> float:
    """``profile``'s regret if every deviator's gain were at the low end of its interval (at least 0).

    A difference with one pair has no spread of its own: its interval is ``z`` (the normal quantile at
    ``1 - tail``) typical spreads ``prior`` wide. A profile sampled a lot has an optimistic regret close to
    its true regret; one seen on single samples keeps room for doubt. ``differences``: as for
    :func:`_certification_cost`.
    """
    worst = 0.0
    for _, pairs, mean, _, half in _differences(pool, profile, tail) if differences is None else differences:
        if pairs < 2:
            half = z * prior
        worst = max(worst, mean - half)
    return worst


def _finish(pool: _Pool, candidate, upper, epsilon, rounds, fill: int = 0) -> tuple[MetaGame, SamplingReport]:
    """The report; then, with ``fill``, that many samples of every profile never sampled (the completion)."""
    used = pool.total
    regret = _paired_regret(pool, candidate)
    unsampled = [tuple(int(i) for i in p) for p in np.argwhere(pool.count.reshape(pool.shape) == 0)]
    if fill and unsampled:
        pool.add(unsampled, [fill] * len(unsampled))
    return pool.game(), SamplingReport(
        used, candidate, regret, float(upper), bool(upper <= epsilon), rounds, pool.total - used
    )


#: When pricing a profile's certification, a deviation measured on one pair counts its gain this many typical
#: spreads (:meth:`_Pool.typical_sd`) less. Taken at face value, one heavy-tailed draw makes a profile's cost
#: infinite and it is never sampled again, while the sampler sinks its budget into candidates whose regret sits
#: within the noise of epsilon. Chosen on ``benchmarks/sampling.py --tuning-set`` (docs/performance.md).
ONE_SAMPLE_DOUBT = 1.5

#: Samples of each profile never sampled that ``complete=True`` adds (a mean and a spread).
FILL = 2

#: A new candidate replaces the one being certified only if its estimated cost is below this fraction of it.
HYSTERESIS = 0.5


def _check(shape: Sequence[int], *, epsilon: float, budget: int, initial: int, first: int, least: int = 1) -> None:
    if epsilon <= 0 or budget < 1 or initial < least:
        raise EgtaError(f"sampling needs epsilon > 0, a budget >= 1 and at least {least} initial samples")
    if initial * first > budget:
        raise EgtaError(
            f"the budget of {budget} samples is below the {initial * first} the first round needs "
            f"({initial} of each of {first} profiles)"
        )


def _within(room: int, times: list[int]) -> list[int]:
    """``times`` scaled down to fit ``room`` samples (at least one each), so the last round spends what is left
    of the budget; empty when not even one each fits."""
    if sum(times) <= room:
        return times
    if room < len(times):
        return []
    scaled = [max(1, t * room // sum(times)) for t in times]
    while sum(scaled) > room:  # the at-least-one floors can overshoot: trim the largest
        scaled[scaled.index(max(scaled))] -= 1
    return scaled


def adaptive_sample(
    draw: Draw,
    shape: Sequence[int],
    *,
    epsilon: float,
    budget: int,
    confidence: float = 0.95,
    initial: int = 1,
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
        Samples of a profile when it first enters its neighbourhood (default 1: the walk reads means;
        certifying brings the candidate and its deviations to the pairs they need, at least 2).
    start
        The profile the best-response walk starts from (the first strategy of each player by default;
        a planner passes its last equilibrium).
    complete
        Afterwards give every profile never sampled :data:`FILL` (2) samples, so the returned game is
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
        new = [
            p
            for p in [profile, *(d for g in unilateral_deviations(profile, shape) for d in g)]
            if not pool.samples_of(p)
        ]
        if pool.total + initial * len(new) > budget:
            return False
        if new:
            pool.add(new, [initial] * len(new))
        return True

    enter(current)
    tail = _tail(shape, confidence)
    z = float(norm.ppf(1 - tail))
    explore_spent = pool.total
    held: tuple[int, ...] | None = None
    while True:
        rounds += 1
        means = pool.means()
        counts = pool.count.reshape(shape)
        explored = _complete(pool.count, shape)
        for profile in eliminated:
            explored[profile] = False
        # the candidate: the explored profile cheapest to certify; among those none of which can be certified
        # on the current means, the one of least optimistic regret
        options = [tuple(int(i) for i in p) for p in np.argwhere(explored)]
        prior = pool.typical_sd()
        walks = [_differences(pool, p, tail) for p in options]  # each option's deviations, read once for both
        costs = [_certification_cost(pool, p, tail, epsilon, prior, w) for p, w in zip(options, walks, strict=True)]
        hopes = [_optimistic_regret(pool, p, tail, z, prior, w) for p, w in zip(options, walks, strict=True)]
        candidate = min(zip(costs, hopes, options, strict=True))[2] if options else None
        # hysteresis: keep the profile being certified unless another would cost less than half as much more
        # (noisy cost estimates would otherwise switch between near-tied candidates, wasting each one's samples);
        # when neither can be certified on the means, unless another's optimistic regret is lower (the held one's
        # rises to its true regret as it is sampled, so a candidate whose regret sits near epsilon cannot keep
        # the budget from one that only looked worse on few samples)
        if held is not None and held in options and candidate is not None:
            h, c = options.index(held), options.index(candidate)
            if costs[h] == np.inf and costs[c] == np.inf:
                if hopes[c] >= hopes[h]:
                    candidate = held
            elif costs[c] >= HYSTERESIS * costs[h]:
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
            return _finish(pool, best[0], best[1], epsilon, rounds, FILL if complete else 0)
        upper, lower, contenders = _regret_upper(pool, candidate, confidence, epsilon)
        if best is None or upper < best[1]:
            best = (candidate, upper)
        if lower > epsilon:  # surely not an epsilon-equilibrium: eliminate it, try the next
            eliminated.add(candidate)
            continue
        if upper <= epsilon:
            return _finish(pool, candidate, upper, epsilon, rounds, FILL if complete else 0)
        # the candidate gets an eighth as many again as it has (the half-widths shrink geometrically, with
        # little overshoot) and every deviation still in contention as many as the candidate will have, so
        # all of their samples pair with the candidate's
        target = pool.samples_of(candidate) + max(1, pool.samples_of(candidate) // 8)
        wanted = [p for p in dict.fromkeys([candidate, *contenders]) if pool.samples_of(p) < target]
        times = _within(budget - pool.total, [target - pool.samples_of(p) for p in wanted])
        if not times:
            return _finish(pool, candidate, upper, epsilon, rounds, FILL if complete else 0)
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
    _check(shape, epsilon=epsilon, budget=budget, initial=initial, first=len(everything), least=2)
    pool = _Pool(draw, shape)
    pool.add(everything, [initial] * len(everything))
    rounds = 0
    while True:
        rounds += 1
        candidate = _candidate(pool.means())
        upper, _, _ = _regret_upper(pool, candidate, confidence, epsilon)
        if upper <= epsilon or pool.total + len(everything) > budget:
            return _finish(pool, candidate, upper, epsilon, rounds)
        pool.add(everything)


def domain_draw(
    domain, state: np.ndarray, *, k: int, steps_per_role: int, seed: int = 0, cache: ProfileCache | None = None
) -> Draw:
    """The :data:`Draw` of a noisy domain's role-sequence game at ``state``: sample ``s`` of every profile is
    simulated with the noise realization ``sample(sample_seed(seed, s))`` (common random numbers: one
    realization for all profiles), ``egta game --samples``' seeds. Profiles go through the build engine
    (:func:`~egta_core.building.builder.evaluate_profiles`), each sample under the cache key
    ``egta game --samples N`` gives it, so a rerun (or a fixed-sample build) reuses every simulation."""
    from egta_core.building.builder import build_context, domain_source, sample_context, sample_seed
    from egta_core.contracts import Stochastic, implements
    from egta_core.planning.exploration import ProfileOracle

    source = domain_source(domain)
    if not implements(source, Stochastic) or not source.is_stochastic:
        raise EgtaError(f"domain {domain.name!r} is deterministic with these parameters: nothing to sample")
    oracles: dict[int, ProfileOracle] = {}
    base = build_context(domain, np.asarray(state, dtype=float), steps_per_role) if cache is not None else ""

    def draw(requests: list[tuple[tuple[int, ...], int]]) -> np.ndarray:
        out = np.empty((len(requests), len(domain.roles)))
        by_sample: dict[int, list[int]] = {}
        for position, (_, index) in enumerate(requests):
            by_sample.setdefault(index, []).append(position)
        for index, positions in by_sample.items():
            if index not in oracles:
                realization = source.sample(sample_seed(seed, index))
                context = None if cache is None else sample_context(base, seed, index)
                oracles[index] = ProfileOracle(
                    domain,
                    state,
                    k=k,
                    steps_per_role=steps_per_role,
                    source=realization,
                    cache=cache,
                    cache_context=context,
                )
            out[positions] = oracles[index].costs([requests[p][0] for p in positions])
        return out

    return draw


def adaptive_domain_game(
    domain,
    state: np.ndarray,
    *,
    k: int,
    steps_per_role: int,
    epsilon: float,
    budget: int = 100_000,
    seed: int = 0,
    cache: ProfileCache | None = None,
) -> tuple[MetaGame, SamplingReport]:
    """``egta game --samples auto``: a noisy domain's role-sequence game at ``state``, sampled adaptively
    (:func:`adaptive_sample` on :func:`domain_draw`) until the selected pure profile's regret is certified
    ``<= epsilon`` or ``budget`` samples are spent, then completed to one sample per profile; labelled like
    a full build (strategies ``"r1>r2>..."``, the domain's players)."""
    from egta_core.building.builder import sequence_labels

    draw = domain_draw(domain, state, k=k, steps_per_role=steps_per_role, seed=seed, cache=cache)
    sizes = [len(r) ** k for r in domain.roles]
    game, report = adaptive_sample(draw, sizes, epsilon=epsilon, budget=budget, complete=True)
    assert game.samples is not None  # a sampled game
    labelled = MetaGame.from_samples(
        game.shape,
        np.array([np.unravel_index(int(p), game.shape) for p in game.samples.profiles]).reshape(-1, len(sizes)),
        game.samples.costs,
        [sequence_labels(r, k) for r in domain.roles],
        domain.players,
        f"{domain.name} role sequences, k={k}, steps per role={steps_per_role}, adaptive samples (seed {seed})",
    )
    return labelled, report
