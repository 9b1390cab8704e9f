"""The meta-game: an N-player normal-form game stored as costs.

Array conventions, fixed once for the whole package:

- A game with ``N`` players, player ``i`` having ``|S_i|`` strategies, stores a
  cost tensor ``costs`` of shape ``(|S1|, ..., |SN|, N)``: ``costs[s1, ..., sN, i]``
  is player ``i``'s cost when player ``j`` plays its strategy ``sj``. Lower is
  better. A missing profile holds NaN in every player's entry.
- A *mixed profile* is a sequence of ``N`` one-dimensional arrays, the ``i``-th of
  length ``|S_i|``, each non-negative and summing to one.
- A *pure profile* is a tuple of ``N`` strategy indices.

Every array a :class:`MetaGame` hands out is read-only.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from typing import Any

import numpy as np

from egta_core.errors import IncompleteGameError, InvalidProfileError
from egta_core.games.arrays import (
    DEFAULT_TOLERANCE,
    PureProfile,
    cost_scale,
    deviation_costs,
    pair_costs,
    pure_equilibria,
    pure_equilibrium_indices,
    strategy_subsets,
)
from egta_core.games.convention import payoffs_from_costs
from egta_core.games.pure_profiles import flat_strides, score_rows
from egta_core.games.samples import Samples

MixedProfile = Sequence[np.ndarray]
#: How far a mixed strategy's sum may stray from one before it is refused.
PROFILE_SUM_TOLERANCE = 1e-6


def _readonly(array: np.ndarray) -> np.ndarray:
    array = np.array(array, dtype=float, copy=True)
    array.flags.writeable = False
    return array


class MetaGame:
    """An N-player normal-form game whose entries are costs (lower is better).

    Parameters
    ----------
    costs : array_like
        Cost tensor of shape ``(|S1|, ..., |SN|, N)``. NaN marks a missing profile.
    strategies : sequence of sequence of str, optional
        Strategy labels per player; defaults to ``"1"``, ``"2"``, ... as Gambit does.
    players : sequence of str, optional
        Player names; defaults to ``"P1"``, ``"P2"``, ...
    title : str
        A free-text title (written to ``.nfg`` and JSON files).
    samples : Samples, optional
        Every cost sample behind ``costs`` (:mod:`egta_core.games.samples`); ``costs`` must then be their
        means (build such a game with :meth:`from_samples`). Without it the game is one
        deterministic value per profile.

    Examples
    --------
    >>> import numpy as np
    >>> pd_costs = np.array([[[1, 1], [3, 0]], [[0, 3], [2, 2]]])
    >>> game = MetaGame(pd_costs, strategies=[["C", "D"], ["C", "D"]])
    >>> game.pure_equilibria()
    [(1, 1)]
    """

    def __init__(
        self,
        costs: np.ndarray,
        strategies: Sequence[Sequence[str]] | None = None,
        players: Sequence[str] | None = None,
        title: str = "",
        samples: Samples | None = None,
    ) -> None:
        costs = np.asarray(costs, dtype=float)
        if costs.ndim < 2:
            raise InvalidProfileError(f"costs must have shape (|S1|, ..., |SN|, N); got shape {costs.shape}")
        num_players = costs.ndim - 1
        if costs.shape[-1] != num_players:
            raise InvalidProfileError(
                f"costs of shape {costs.shape} describe {num_players} players, so the last "
                f"axis must have length {num_players} (one cost per player)"
            )
        if any(size < 1 for size in costs.shape[:-1]):
            raise InvalidProfileError(f"every player needs at least one strategy; got {costs.shape}")
        if np.isinf(costs).any():
            raise InvalidProfileError("costs must be finite (NaN marks a missing profile; inf is refused)")
        shape = costs.shape[:-1]
        if players is None:
            players = [f"P{i + 1}" for i in range(num_players)]
        players = tuple(str(p) for p in players)
        if len(players) != num_players:
            raise InvalidProfileError(f"{len(players)} player names given for {num_players} players")
        if len(set(players)) != num_players:
            raise InvalidProfileError(f"player names must be distinct; got {list(players)}")
        if strategies is None:
            strategies = [[str(k + 1) for k in range(size)] for size in shape]
        strategies = tuple(tuple(str(s) for s in labels) for labels in strategies)
        if len(strategies) != num_players:
            raise InvalidProfileError(f"{len(strategies)} strategy lists given for {num_players} players")
        for player, labels, size in zip(players, strategies, shape, strict=True):
            if len(labels) != size:
                raise InvalidProfileError(
                    f"player {player!r} has {size} strategies in the cost tensor but {len(labels)} labels"
                )
            if len(set(labels)) != size:
                raise InvalidProfileError(f"player {player!r} has repeated strategy labels: {list(labels)}")
        # A profile is missing when any of its entries is NaN: make all of its entries NaN.
        missing = np.isnan(costs).any(axis=-1)
        if missing.any():
            costs = costs.copy()
            costs[missing] = np.nan
        self._costs = _readonly(costs)
        self._missing = missing
        self._scale: float | None = None
        self._strides: np.ndarray | None = None
        self._missing.flags.writeable = False
        self._complete = not bool(missing.any())
        self.players: tuple[str, ...] = players
        self.strategies: tuple[tuple[str, ...], ...] = strategies
        self.title = str(title)
        #: Free-text comment (a Gambit file's comment line; not part of equality).
        self.comment = ""
        self.samples: Samples | None = None
        if samples is not None:
            size = int(np.prod(shape))
            if samples.costs.shape[1] != num_players:
                raise InvalidProfileError(
                    f"samples have {samples.costs.shape[1]} costs each; the game has {num_players} players"
                )
            if len(samples) and (samples.profiles.min() < 0 or samples.profiles.max() >= size):
                raise InvalidProfileError(f"a sample's profile index is outside 0..{size - 1}")
            means = samples.means(size).reshape(costs.shape)
            if not np.allclose(means, self._costs, rtol=1e-12, atol=0.0, equal_nan=True):
                raise InvalidProfileError("costs must be the means of the samples (use MetaGame.from_samples)")
            self.samples = samples

    @classmethod
    def from_samples(
        cls,
        shape: Sequence[int],
        profiles: np.ndarray | Sequence[Sequence[int]],
        costs: np.ndarray | Sequence[Sequence[float]],
        strategies: Sequence[Sequence[str]] | None = None,
        players: Sequence[str] | None = None,
        title: str = "",
    ) -> MetaGame:
        """A game whose costs are the means of samples: ``profiles (K, N)`` pure profiles, ``costs (K, N)``.

        A profile may appear any number of times (each row one sample); a profile with none is missing.
        """
        shape = tuple(int(n) for n in shape)
        rows = np.asarray(profiles, dtype=np.int64).reshape(-1, len(shape))
        if len(rows) and ((rows < 0) | (rows >= np.array(shape))).any():
            raise InvalidProfileError(f"a sampled profile is outside the game's shape {shape}")
        flat = np.asarray(np.ravel_multi_index(tuple(rows.T), shape) if len(rows) else [], dtype=np.int64)
        samples = Samples(flat, np.asarray(costs, dtype=float).reshape(len(rows), len(shape)))
        means = samples.means(int(np.prod(shape))).reshape(*shape, len(shape))
        return cls(means, strategies, players, title, samples=samples)

    @property
    def sample_counts(self) -> np.ndarray | None:
        """Samples per profile, shape ``(|S1|, ..., |SN|)``; None for a game without samples."""
        if self.samples is None:
            return None
        return self.samples.counts(self.num_profiles).reshape(self.shape)

    @property
    def sample_spread(self) -> np.ndarray | None:
        """Sample standard deviation per (profile, player), shape of :attr:`costs`; None without samples."""
        if self.samples is None:
            return None
        return self.samples.spread(self.num_profiles).reshape(self._costs.shape)

    #: A normal-form game: a profile is one strategy per player (:class:`~egta_core.games.protocol.Game`).
    role_symmetric = False

    @property
    def sampled(self) -> bool:
        """Whether some profile has two or more cost samples (answers then get an interval and a bound)."""
        return self.samples is not None and bool((self.samples.counts(self.num_profiles) > 1).any())

    # ------------------------------------------------------------------ basics
    @property
    def costs(self) -> np.ndarray:
        """Read-only cost tensor, shape ``(|S1|, ..., |SN|, N)``."""
        return self._costs

    @property
    def payoffs(self) -> np.ndarray:
        """Read-only payoff tensor (``-costs``), for solvers that maximise."""
        payoffs = payoffs_from_costs(self._costs)
        payoffs.flags.writeable = False
        return payoffs

    @property
    def num_players(self) -> int:
        """Number of players ``N``."""
        return len(self.players)

    @property
    def shape(self) -> tuple[int, ...]:
        """Number of strategies of each player, ``(|S1|, ..., |SN|)``."""
        return self._costs.shape[:-1]

    @property
    def num_profiles(self) -> int:
        """Number of pure profiles, ``|S1| * ... * |SN|``."""
        return int(np.prod(self.shape))

    @property
    def is_complete(self) -> bool:
        """Whether every profile has costs (no NaN)."""
        return self._complete

    def missing_profiles(self) -> list[PureProfile]:
        """Pure profiles without costs, in row-major order."""
        return [tuple(int(i) for i in idx) for idx in np.argwhere(self._missing)]

    def require_complete(self, purpose: str = "this operation") -> None:
        """Raise :class:`IncompleteGameError` if any profile lacks costs."""
        if not self._complete:
            missing = self.missing_profiles()
            shown = ", ".join(self.profile_label(p) for p in missing[:5])
            more = f" and {len(missing) - 5} more" if len(missing) > 5 else ""
            raise IncompleteGameError(
                f"the game is incomplete: {len(missing)} of {self.num_profiles} profiles have "
                f"no costs ({shown}{more}); {purpose} needs every profile"
            )

    def profile_label(self, profile: PureProfile) -> str:
        """Human-readable label of a pure profile, e.g. ``"(C, D)"``."""
        return "(" + ", ".join(self.strategies[i][s] for i, s in enumerate(profile)) + ")"

    def __repr__(self) -> str:
        shape = "x".join(str(s) for s in self.shape)
        state = "" if self._complete else f", {len(self.missing_profiles())} missing"
        return f"MetaGame({self.num_players} players, {shape}{state}, title={self.title!r})"

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, MetaGame):
            return NotImplemented
        return (
            self.players == other.players
            and self.strategies == other.strategies
            and self.title == other.title
            and np.array_equal(self._costs, other._costs, equal_nan=True)
            and (self.samples is None) == (other.samples is None)
            and (
                self.samples is None
                or other.samples is None
                or (
                    np.array_equal(np.sort(self.samples.profiles), np.sort(other.samples.profiles))
                    and np.allclose(
                        self.samples.costs[np.lexsort((*self.samples.costs.T[::-1], self.samples.profiles))],
                        other.samples.costs[np.lexsort((*other.samples.costs.T[::-1], other.samples.profiles))],
                    )
                )
            )
        )

    __hash__ = None  # type: ignore[assignment]  # mutable-looking value object

    # --------------------------------------------------------------- profiles
    def mixed_profile(self, profile: MixedProfile | PureProfile) -> list[np.ndarray]:
        """Validate ``profile`` and return it as a list of float arrays.

        Accepts a mixed profile (one probability vector per player), a pure
        profile (one index per player) or a flat vector of all probabilities.

        Raises
        ------
        InvalidProfileError
            When lengths, signs or sums are wrong.
        """
        if isinstance(profile, np.ndarray) and profile.ndim == 1 and profile.size == sum(self.shape):
            splits = np.cumsum(self.shape)[:-1]
            profile = np.split(profile.astype(float), splits)
        if len(profile) != self.num_players:
            raise InvalidProfileError(f"a profile needs one entry per player ({self.num_players}); got {len(profile)}")
        mixed = []
        entry: Any
        for i, (entry, size) in enumerate(zip(profile, self.shape, strict=True)):
            if np.ndim(entry) == 0:
                index = int(entry)
                if not 0 <= index < size or index != entry:
                    raise InvalidProfileError(
                        f"player {self.players[i]!r}: strategy index {entry!r} outside 0..{size - 1}"
                    )
                vector = np.zeros(size)
                vector[index] = 1.0
            else:
                vector = np.asarray(entry, dtype=float)
                if vector.shape != (size,):
                    raise InvalidProfileError(
                        f"player {self.players[i]!r}: mixed strategy has shape {vector.shape}, expected ({size},)"
                    )
                if not np.isfinite(vector).all() or (vector < -PROFILE_SUM_TOLERANCE).any():
                    raise InvalidProfileError(
                        f"player {self.players[i]!r}: probabilities must be finite and >= 0; got {vector}"
                    )
                total = vector.sum()
                if abs(total - 1.0) > PROFILE_SUM_TOLERANCE:
                    raise InvalidProfileError(f"player {self.players[i]!r}: probabilities sum to {total:.9g}, not 1")
                vector = np.clip(vector, 0.0, None) / np.clip(vector, 0.0, None).sum()
            mixed.append(vector)
        return mixed

    # ----------------------------------------------------------------- costs
    def deviation_costs(self, profile: MixedProfile | PureProfile) -> list[np.ndarray]:
        """Each player's cost of each pure strategy against the others' mix.

        Parameters
        ----------
        profile : mixed or pure profile
            The profile the others play (player ``i``'s own entry is ignored).

        Returns
        -------
        list of numpy.ndarray
            Entry ``i`` has shape ``(|S_i|,)``: player ``i``'s expected cost of each of
            its pure strategies when every other player ``j`` plays ``profile[j]``.
        """
        self.require_complete("computing deviation costs")
        mixed = self.mixed_profile(profile)
        return deviation_costs(self._costs, mixed)

    def expected_costs(self, profile: MixedProfile | PureProfile) -> np.ndarray:
        """Each player's expected cost under ``profile``; shape ``(N,)``."""
        mixed = self.mixed_profile(profile)
        deviations = self.deviation_costs(mixed)
        return np.array([d @ m for d, m in zip(deviations, mixed, strict=True)])

    def player_regrets(self, profile: MixedProfile | PureProfile) -> np.ndarray:
        """How much each player gains by its best deviation; shape ``(N,)``, all >= 0."""
        mixed = self.mixed_profile(profile)
        deviations = self.deviation_costs(mixed)
        regrets = [max(0.0, float(d @ m - d.min())) for d, m in zip(deviations, mixed, strict=True)]
        return np.array(regrets)

    def regret(self, profile: MixedProfile | PureProfile) -> float:
        """The most any player gains by deviating unilaterally (0 at a Nash equilibrium)."""
        return float(self.player_regrets(profile).max())

    def best_responses(
        self, profile: MixedProfile | PureProfile, tolerance: float = DEFAULT_TOLERANCE
    ) -> list[np.ndarray]:
        """Indices of each player's pure best responses to the others' mix.

        A strategy counts as a best response when its cost is within ``tolerance`` (relative
        to :attr:`cost_scale`) of the lowest.
        """
        deviations = self.deviation_costs(profile)
        margin = tolerance * self.cost_scale
        return [np.flatnonzero(d <= d.min() + margin) for d in deviations]

    def pure_scores(self, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Expected costs and per-player regrets of many pure profiles at once.

        Parameters
        ----------
        rows : numpy.ndarray
            Integer array of shape ``(K, N)``: row ``k`` holds each player's strategy index.

        Returns
        -------
        costs, regrets : numpy.ndarray
            Each ``(K, N)``: every player's cost at the profile, and what it saves by its best
            unilateral deviation (>= 0). The ``sum |S_i|`` deviations of each row are gathered from the
            flat cost tensor in one pass (:func:`egta_core.games.pure_profiles.score_rows`).

        Raises
        ------
        InvalidProfileError
            When ``rows`` is not ``(K, N)`` integers naming strategies of the game.

        Examples
        --------
        >>> import numpy as np
        >>> pd_costs = np.array([[[1, 1], [3, 0]], [[0, 3], [2, 2]]])
        >>> costs, regrets = MetaGame(pd_costs).pure_scores(np.array([[0, 0], [1, 1]]))
        >>> regrets.tolist()
        [[1.0, 1.0], [0.0, 0.0]]
        """
        self.require_complete("scoring pure profiles")
        rows = np.asarray(rows)
        if rows.ndim != 2 or rows.shape[1] != self.num_players or (rows.size and rows.dtype.kind not in "iu"):
            raise InvalidProfileError(
                f"pure rows must be integers of shape (K, {self.num_players}), not {rows.dtype} {rows.shape}"
            )
        status, costs, regrets, _ = score_rows(self._costs, self.flat_strides, rows)
        if status.any():
            raise InvalidProfileError(f"a pure row names a strategy outside the game's {list(self.shape)}")
        return costs, regrets

    @property
    def flat_strides(self) -> np.ndarray:
        """Each player's stride in the raveled (row-major) profile index, read-only (computed once)."""
        if self._strides is None:
            strides = flat_strides(self.shape)
            strides.flags.writeable = False
            self._strides = strides
        return self._strides

    @property
    def cost_scale(self) -> float:
        """The cost range every tolerance is relative to (:func:`cost_scale`)."""
        if self._scale is None:
            self._scale = cost_scale(self._costs)
        return self._scale

    def social_cost(self, profile: MixedProfile | PureProfile | None = None) -> float | np.ndarray:
        """Sum of all players' costs.

        Without ``profile``, the tensor of social costs of every pure profile,
        shape ``(|S1|, ..., |SN|)``; with one, the expected social cost.
        """
        if profile is None:
            total = self._costs.sum(axis=-1)
            total.flags.writeable = False
            return total
        return float(self.expected_costs(profile).sum())

    def pure_equilibria(self, tolerance: float = DEFAULT_TOLERANCE) -> list[PureProfile]:
        """All pure-strategy Nash equilibria, in row-major order.

        A profile is an equilibrium when no player can lower its cost by more than
        ``tolerance`` by switching strategy. Missing profiles are never equilibria,
        and a profile none of whose deviations is known is not certified either:
        the game must be complete.
        """
        self.require_complete("finding pure equilibria")
        return pure_equilibria(self._costs, tolerance)

    def restrict(self, subsets: Sequence[Sequence[int | str]]) -> MetaGame:
        """The sub-game where player ``i`` may only use the strategies ``subsets[i]``.

        Strategies may be given by index or label; their order is kept as given; a strategy named twice is
        refused.
        """
        indices = strategy_subsets(subsets, self.strategies, self.players, "player")
        costs = self._costs[np.ix_(*indices, range(self.num_players))]
        strategies = [[self.strategies[i][k] for k in chosen] for i, chosen in enumerate(indices)]
        samples = None
        if self.samples is not None:  # keep the samples of the profiles inside the restriction
            keep = np.zeros(self.shape, dtype=bool)
            keep[np.ix_(*indices)] = True
            remap = np.full(self.shape, -1, dtype=np.int64)
            remap[np.ix_(*indices)] = np.arange(int(np.prod(costs.shape[:-1]))).reshape(costs.shape[:-1])
            samples = self.samples.subset(keep.reshape(-1), remap.reshape(-1))
        return MetaGame(costs, strategies, self.players, self.title, samples=samples)

    def profiles(self) -> itertools.product:
        """Iterator over every pure profile, in row-major order (last player fastest)."""
        return itertools.product(*(range(n) for n in self.shape))


__all__ = [
    "DEFAULT_TOLERANCE",
    "PROFILE_SUM_TOLERANCE",
    "MetaGame",
    "MixedProfile",
    "PureProfile",
    "cost_scale",
    "deviation_costs",
    "pair_costs",
    "pure_equilibria",
    "pure_equilibrium_indices",
]
