"""Spend samples where they decide the answer: adaptive sampling of a noisy meta-game.

Uniform sampling gives every profile as many samples as the noisiest decision needs. The answer a
planner takes, though — a pure profile and whether any player would leave it — depends only on
that profile and its unilateral deviations (``1 + sum_i (|S_i| - 1)`` profiles of ``prod |S_i|``).
:func:`adaptive_sample` is a **successive-elimination** rule on that neighbourhood:

1. every profile gets ``initial`` samples (2: a mean and a spread);
2. the *candidate* is the mean game's selected pure profile (a pure equilibrium of least social
   cost; else the pure profile of least regret);
3. each mean gets a confidence interval ``mean ± z sd / sqrt(n)`` (normal quantile ``z`` at
   ``1 - delta / (2 m)``, a Bonferroni bound over the ``m`` means of the neighbourhood: a
   variance-based bound, far tighter than Hoeffding's on these costs). The regret's upper bound is
   ``max_i (upper cost of the candidate - min over deviations of the lower cost)``;
4. if it is at most ``epsilon`` the candidate is an ``epsilon``-equilibrium with the stated
   confidence and sampling stops; if the regret's *lower* bound exceeds ``epsilon`` the candidate
   is eliminated and the next one taken (successive elimination); otherwise more samples go to the
   candidate and to every deviation that is still *in contention* (its lower bound below the candidate's upper bound for
   that player) — the others are eliminated for this round; each gets an eighth as many samples again
   as it has, so the intervals shrink geometrically — and the loop repeats, until the budget is
   spent.

Why this rule: the planner needs one pure profile it can certify, not every equilibrium, and a
successive-elimination rule spends samples only on the deviations that could still overturn the
certificate; progressive sampling with pruning (Areyan Viqueira et al.) bounds *every* profile's
error, which a single certified answer does not need. :func:`uniform_sample` is the baseline: a
round of one more sample for every profile until the same stopping rule holds.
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
        return (self.sums / np.maximum(self.count, 1)[:, None]).reshape(*self.shape, -1)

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

    def samples_of(self, profile: tuple[int, ...]) -> int:
        return int(self.count[int(np.ravel_multi_index(profile, self.shape))])


def _deviations(profile: tuple[int, ...], shape: Sequence[int]) -> list[list[tuple[int, ...]]]:
    return [
        [profile[:i] + (s,) + profile[i + 1 :] for s in range(size) if s != profile[i]] for i, size in enumerate(shape)
    ]


def _candidate(means: np.ndarray, excluded: Set[tuple[int, ...]] = frozenset()) -> tuple[int, ...] | None:
    """The selected pure profile of a mean game ``(|S1|, ..., |SN|, N)``: a pure equilibrium of least social
    cost, else the least-regret pure profile."""
    players = means.shape[-1]
    regrets = np.zeros(means.shape[:-1])
    for i in range(players):
        own = means[..., i]
        regrets = np.maximum(regrets, own - own.min(axis=i, keepdims=True))
    span = float(means.max() - means.min()) or 1.0
    key = np.round(regrets / span, 9) * 1e6 + np.round(means.sum(axis=-1) / span, 9)
    for profile in excluded:
        key[profile] = np.inf
    if not np.isfinite(key).any():
        return None
    return tuple(int(i) for i in np.unravel_index(int(np.argmin(key)), means.shape[:-1]))


def _regret_upper(pool: _Pool, candidate: tuple[int, ...], confidence: float):
    shape = pool.shape
    groups = _deviations(candidate, shape)
    means = (1 + sum(len(g) for g in groups)) * len(shape)
    z = float(norm.ppf(1 - (1 - confidence) / (2 * means)))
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


def _finish(pool: _Pool, candidate, upper, epsilon, rounds) -> tuple[MetaGame, SamplingReport]:
    game = pool.game()
    return game, SamplingReport(
        pool.total, candidate, float(game.regret(candidate)), float(upper), upper <= epsilon, rounds
    )


def _first_round(
    draw: Draw, shape: Sequence[int], *, epsilon: float, budget: int, initial: int
) -> tuple[_Pool, list[tuple[int, ...]]]:
    """``initial`` samples of every profile (both samplers start so), after checking the arguments."""
    if epsilon <= 0 or budget < 1 or initial < 2:
        raise EgtaError("sampling needs epsilon > 0, a budget >= 1 and at least 2 initial samples")
    everything = list(np.ndindex(*(int(s) for s in shape)))
    if initial * len(everything) > budget:
        raise EgtaError(
            f"the budget of {budget} samples is below the {initial * len(everything)} the first round needs "
            f"({initial} of each of {len(everything)} profiles)"
        )
    pool = _Pool(draw, shape)
    for _ in range(initial):
        pool.add(everything)
    return pool, everything


def adaptive_sample(
    draw: Draw,
    shape: Sequence[int],
    *,
    epsilon: float,
    budget: int,
    confidence: float = 0.95,
    initial: int = 2,
) -> tuple[MetaGame, SamplingReport]:
    """Sample until the selected pure profile's regret is certified ``<= epsilon`` or ``budget`` samples are spent.

    Returns the game of every sample drawn (means as costs) and the report; see the module docstring.
    """
    pool, _ = _first_round(draw, shape, epsilon=epsilon, budget=budget, initial=initial)
    rounds = 0
    eliminated: set[tuple[int, ...]] = set()
    best: tuple[tuple[int, ...], float] | None = None
    while True:
        rounds += 1
        candidate = _candidate(pool.means(), eliminated)
        if candidate is None:  # every profile is surely worse than epsilon: keep the least upper bound seen
            assert best is not None
            return _finish(pool, best[0], best[1], epsilon, rounds)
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
            return _finish(pool, candidate, upper, epsilon, rounds)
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
    pool, everything = _first_round(draw, shape, epsilon=epsilon, budget=budget, initial=initial)
    rounds = 0
    while True:
        rounds += 1
        candidate = _candidate(pool.means())
        assert candidate is not None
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
