"""Role-symmetric games: players fall into roles of interchangeable players.

A role-symmetric game has roles ``r = 1..R``; role ``r`` has ``N_r`` players who share the
strategy set ``S_r`` and whose costs depend only on how many players of each role play each
strategy. A *profile* is therefore a **count vector**: for every role, how many of its
players play each strategy (the counts of a role sum to ``N_r``). A game with ``N`` players in
one role and ``S`` strategies has ``C(N + S - 1, N)`` count profiles where the full normal
form has ``S ** N`` — 286 against 1,048,576 for 10 players with 4 strategies.

Array conventions (the same for every function of this module):

- strategies are numbered globally, role after role: role ``r``'s strategies are the columns
  ``role_starts[r] : role_starts[r + 1]``;
- ``counts`` has shape ``(P, S)``: one row per count profile (every profile of the game, in
  the canonical order of :func:`count_profiles`), one column per strategy;
- ``costs`` has shape ``(P, S)``: ``costs[p, s]`` is the cost (lower is better) of a player
  playing ``s`` in profile ``p``; NaN where nobody plays ``s`` (there is no such player) and in
  every entry of a *missing* profile;
- a *mixture* is one probability vector per role (a symmetric mixed profile: every player of
  a role plays the role's mixture). In the solver contract the roles take the place of a
  normal-form game's players: one mixture, one cost and one regret each, so
  :attr:`RoleSymmetricGame.players` are the role names.

gameanalysis (Cassell & Wellman) stores payoffs; egtakit stores costs, their negation
(:mod:`egta_core.formats.gameanalysis_json` converts).
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from egta_core.errors import IncompleteGameError, InvalidProfileError
from egta_core.games.arrays import strategy_subsets
from egta_core.games.metagame import DEFAULT_TOLERANCE, PROFILE_SUM_TOLERANCE, MetaGame, cost_scale

if TYPE_CHECKING:
    from egta_core.games.samples import Samples

#: Count profiles a dense role-symmetric game may hold (the limit protects memory).
MAX_COUNT_PROFILES = 5_000_000
#: Stand-in for log(0) in the exponent of a mixture's probability (0 * it stays 0).
_LOG_ZERO = -1e200


def num_count_profiles(players: int, strategies: int) -> int:
    """Number of ways ``players`` interchangeable players spread over ``strategies`` strategies."""
    return math.comb(players + strategies - 1, players)


@functools.cache
def _compositions(players: int, strategies: int) -> np.ndarray:
    """Every count vector of one role, lexicographically descending (all on the first strategy first)."""
    rows = []
    for cuts in itertools.combinations(range(players + strategies - 1), strategies - 1):
        edges = (-1, *cuts, players + strategies - 1)
        rows.append([edges[k + 1] - edges[k] - 1 for k in range(strategies)])
    table = np.array(rows, dtype=np.int64).reshape(-1, strategies)
    table = table[np.lexsort(table.T[::-1])[::-1]]
    table.flags.writeable = False
    return table


def count_profiles(players: Sequence[int], strategies: Sequence[int]) -> np.ndarray:
    """Every count profile of a role-symmetric game, shape ``(P, sum(strategies))``.

    Roles vary slowest-first (the last role fastest); within a role, lexicographically
    descending. This is the canonical row order of :class:`RoleSymmetricGame`.
    """
    total = math.prod(num_count_profiles(int(n), int(s)) for n, s in zip(players, strategies, strict=True))
    if total > MAX_COUNT_PROFILES:  # counted before any profile is made: 10^9 players is a number, not a list
        raise InvalidProfileError(
            f"{total:,} count profiles is more than egtakit holds densely ({MAX_COUNT_PROFILES:,})"
        )
    per_role = [_compositions(int(n), int(s)) for n, s in zip(players, strategies, strict=True)]
    grids = np.meshgrid(*[np.arange(len(t)) for t in per_role], indexing="ij")
    index = [g.reshape(-1) for g in grids]
    return np.concatenate([t[i] for t, i in zip(per_role, index, strict=True)], axis=1)


def _log_multinomial(counts: np.ndarray) -> np.ndarray:
    """``log(n! / prod c!)`` of count rows (the last axis), ``n`` their sum (whole, non-negative counts).

    From a table of ``log k!`` (``math.lgamma``): scipy.special, for ``gammaln`` alone, took 0.37 s of
    every ``egta`` command's start-up.
    """
    whole = np.asarray(counts).astype(np.int64)
    totals = whole.sum(axis=-1)
    top = int(totals.max()) if totals.size else 0
    log_factorial = np.array([math.lgamma(k + 1.0) for k in range(top + 1)])
    return log_factorial[totals] - log_factorial[whole].sum(axis=-1)


class RoleSymmetricGame:
    """A role-symmetric game stored as costs over count profiles.

    Parameters
    ----------
    roles : sequence of str
        Role names, e.g. ``["robots"]`` or ``["buyers", "sellers"]``.
    players : sequence of int
        Players per role, ``N_r >= 1``.
    strategies : sequence of sequence of str
        Strategy labels per role; a label may appear in one role only.
    counts : array_like, shape (K, S)
        The count profiles that have costs (any order; each at most once).
    costs : array_like, shape (K, S)
        ``costs[k, s]``: the cost of a player playing ``s`` in profile ``counts[k]``; entries
        where ``counts[k, s] == 0`` are ignored. A profile that is not given is missing.
    title : str
        Free text.

    Examples
    --------
    Two players in one role, a prisoner's dilemma (C, D) in costs:

    >>> game = RoleSymmetricGame(["all"], [2], [["C", "D"]],
    ...     counts=[[2, 0], [1, 1], [0, 2]], costs=[[1, 0], [3, 0], [0, 2]])
    >>> [game.count_label(p) for p in game.pure_equilibria()]
    ['all: D x2']
    """

    def __init__(
        self,
        roles: Sequence[str],
        players: Sequence[int],
        strategies: Sequence[Sequence[str]],
        counts: np.ndarray | Sequence[Sequence[int]] | None = None,
        costs: np.ndarray | Sequence[Sequence[float]] | None = None,
        title: str = "",
    ) -> None:
        roles = tuple(str(r) for r in roles)
        if not roles:
            raise InvalidProfileError("a role-symmetric game needs at least one role")
        if len(set(roles)) != len(roles):
            raise InvalidProfileError(f"role names must be distinct; got {list(roles)}")
        if len(players) != len(roles) or len(strategies) != len(roles):
            raise InvalidProfileError(
                f"{len(roles)} roles need {len(roles)} player counts and strategy lists; "
                f"got {len(players)} and {len(strategies)}"
            )
        sizes = []
        for role, n in zip(roles, players, strict=True):
            if int(n) != n or n < 1:
                raise InvalidProfileError(f"role {role!r}: the number of players must be a whole number >= 1, not {n}")
            sizes.append(int(n))
        labels = tuple(tuple(str(s) for s in group) for group in strategies)
        seen: dict[str, str] = {}
        for role, group in zip(roles, labels, strict=True):
            if not group:
                raise InvalidProfileError(f"role {role!r} needs at least one strategy")
            if len(set(group)) != len(group):
                raise InvalidProfileError(f"role {role!r} has repeated strategy labels: {list(group)}")
            for label in group:
                if label in seen:
                    raise InvalidProfileError(f"strategy {label!r} appears in roles {seen[label]!r} and {role!r}")
                seen[label] = role
        self.roles: tuple[str, ...] = roles
        self.role_players: tuple[int, ...] = tuple(sizes)
        self.strategies: tuple[tuple[str, ...], ...] = labels
        self.title = str(title)
        #: The largest difference between seats' costs that :meth:`from_metagame` averaged away
        #: (``average=True``); 0 for every other game.
        self.symmetry_spread = 0.0
        self.role_starts: tuple[int, ...] = tuple(int(x) for x in np.cumsum([0, *(len(g) for g in labels)]))
        self._role_of = np.repeat(np.arange(len(roles)), [len(g) for g in labels])
        all_counts = count_profiles(self.role_players, self.shape)
        all_counts.flags.writeable = False
        self._counts = all_counts
        self._index = {row.tobytes(): k for k, row in enumerate(all_counts)}
        table = np.full(all_counts.shape, np.nan)
        if counts is not None or costs is not None:
            if counts is None or costs is None:
                raise InvalidProfileError("give both counts and costs, or neither")
            given_counts = np.asarray(counts)
            given_costs = np.asarray(costs, dtype=float)
            width = self.num_strategies
            if given_counts.ndim != 2 or given_counts.shape[1] != width or given_costs.shape != given_counts.shape:
                raise InvalidProfileError(
                    f"counts and costs must both have shape (K, {width}); got {given_counts.shape} and "
                    f"{given_costs.shape}"
                )
            rows = self.profile_indices(given_counts)
            if len(set(rows.tolist())) != len(rows):
                duplicate = next(r for r in rows.tolist() if rows.tolist().count(r) > 1)
                raise InvalidProfileError(f"profile {self.count_label(all_counts[duplicate])} is given twice")
            played = given_counts > 0
            if np.isinf(given_costs[played]).any():
                raise InvalidProfileError("costs must be finite (a missing profile is left out; inf is refused)")
            values = np.where(played, given_costs, np.nan)
            incomplete_rows = np.isnan(np.where(played, given_costs, 0.0)).any(axis=1)
            values[incomplete_rows] = np.nan  # a profile missing one played strategy's cost is missing
            table[rows] = values
        table.flags.writeable = False
        self._costs = table
        played = all_counts > 0
        self._missing = ~(np.isfinite(table) | ~played).all(axis=1)
        self._missing.flags.writeable = False
        self._scale: float | None = None
        self._deviation_tables: tuple[np.ndarray, ...] | None = None

    #: A role-symmetric game: a profile counts the players on each strategy (:class:`~egta_core.games.protocol.Game`).
    role_symmetric = True
    #: Role-symmetric games hold exact (mean) costs only: no samples, so never :attr:`sampled`.
    samples: Samples | None = None
    sampled = False

    # ------------------------------------------------------------------ basics
    @property
    def players(self) -> tuple[str, ...]:
        """The role names: the solver contract's 'players' (one mixture, cost and regret each)."""
        return self.roles

    @property
    def num_players(self) -> int:
        """The solver contract's number of 'players': the roles (a mixed profile has one mixture per role)."""
        return len(self.roles)

    @property
    def num_roles(self) -> int:
        """Number of roles ``R``."""
        return len(self.roles)

    @property
    def total_players(self) -> int:
        """Number of players over all roles, ``sum(N_r)``."""
        return int(sum(self.role_players))

    @property
    def shape(self) -> tuple[int, ...]:
        """Strategies per role, ``(|S_1|, ..., |S_R|)``."""
        return tuple(len(g) for g in self.strategies)

    @property
    def num_strategies(self) -> int:
        """Strategies over all roles (the width of a count profile)."""
        return int(sum(self.shape))

    @property
    def counts(self) -> np.ndarray:
        """Every count profile, shape ``(P, S)``, in canonical order (read-only)."""
        return self._counts

    @property
    def costs(self) -> np.ndarray:
        """Costs per (profile, strategy), shape ``(P, S)``; NaN where nobody plays it or the profile is missing."""
        return self._costs

    @property
    def num_profiles(self) -> int:
        """Number of count profiles ``P``."""
        return len(self._counts)

    @property
    def num_known_profiles(self) -> int:
        """Number of count profiles that have costs."""
        return int((~self._missing).sum())

    @property
    def is_complete(self) -> bool:
        """Whether every count profile has costs."""
        return not bool(self._missing.any())

    @property
    def missing(self) -> np.ndarray:
        """Which rows of :attr:`counts` lack costs, shape ``(P,)`` (read-only)."""
        return self._missing

    def require_complete(self, purpose: str = "this operation") -> None:
        """Raise :class:`IncompleteGameError` if any count profile lacks costs."""
        if not self.is_complete:
            missing = np.flatnonzero(self._missing)
            shown = "; ".join(self.count_label(self._counts[k]) for k in missing[:3])
            more = f" and {len(missing) - 3} more" if len(missing) > 3 else ""
            raise IncompleteGameError(
                f"the game is incomplete: {len(missing)} of {self.num_profiles} count profiles have no costs "
                f"({shown}{more}); {purpose} needs every profile"
            )

    @property
    def cost_scale(self) -> float:
        """The cost range every tolerance is relative to (as :attr:`MetaGame.cost_scale`)."""
        if self._scale is None:
            self._scale = cost_scale(self._costs)
        return self._scale

    def role_slice(self, role: int) -> slice:
        """The columns of role ``role``'s strategies."""
        return slice(self.role_starts[role], self.role_starts[role + 1])

    def __repr__(self) -> str:
        roles = ", ".join(
            f"{r}: {n}p x {s}s" for r, n, s in zip(self.roles, self.role_players, self.shape, strict=True)
        )
        state = "" if self.is_complete else f", {int(self._missing.sum())} missing"
        return f"RoleSymmetricGame({roles}; {self.num_profiles} profiles{state}, title={self.title!r})"

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, RoleSymmetricGame):
            return NotImplemented
        return (
            self.roles == other.roles
            and self.role_players == other.role_players
            and self.strategies == other.strategies
            and self.title == other.title
            and np.array_equal(self._costs, other._costs, equal_nan=True)
        )

    __hash__ = None  # type: ignore[assignment]

    # --------------------------------------------------------------- profiles
    def profile_indices(self, counts: np.ndarray | Sequence[Sequence[int]]) -> np.ndarray:
        """Row of each count profile in :attr:`counts`; raises on a vector that is not a profile."""
        rows = np.asarray(counts)
        if rows.ndim != 2 or rows.shape[1] != self.num_strategies:
            raise InvalidProfileError(f"count profiles must have shape (K, {self.num_strategies}); got {rows.shape}")
        if rows.size and (not np.issubdtype(rows.dtype, np.number) or (rows != np.round(rows)).any()):
            raise InvalidProfileError("counts must be whole numbers")
        rows = rows.astype(np.int64)
        out = np.empty(len(rows), dtype=np.int64)
        for k, row in enumerate(rows):
            index = self._index.get(row.tobytes())
            if index is None:
                raise InvalidProfileError(f"{row.tolist()} is not a count profile: {self._profile_problem(row)}")
            out[k] = index
        return out

    def _profile_problem(self, row: np.ndarray) -> str:
        if (row < 0).any():
            return "counts must be >= 0"
        for r, role in enumerate(self.roles):
            total = int(row[self.role_slice(r)].sum())
            if total != self.role_players[r]:
                return f"role {role!r} has {self.role_players[r]} players, the counts give {total}"
        return "unknown"

    def count_profile(self, profile: Mapping[str, Mapping[str, int]]) -> np.ndarray:
        """The count vector of ``{role: {strategy: count}}`` (absent strategies count 0)."""
        row = np.zeros(self.num_strategies, dtype=np.int64)
        for role, entries in profile.items():
            if role not in self.roles:
                raise InvalidProfileError(f"no role {role!r}; the roles are {list(self.roles)}")
            r = self.roles.index(role)
            for label, count in entries.items():
                if label not in self.strategies[r]:
                    raise InvalidProfileError(f"role {role!r} has no strategy {label!r}")
                row[self.role_starts[r] + self.strategies[r].index(label)] = int(count)
        self.profile_indices(row[None])  # validates the sums
        return row

    def count_dict(self, counts: np.ndarray) -> dict[str, dict[str, int]]:
        """``{role: {strategy: count}}`` of a count vector, leaving out zero counts (gameanalysis' form)."""
        counts = np.asarray(counts)
        return {
            role: {
                label: int(counts[self.role_starts[r] + j])
                for j, label in enumerate(self.strategies[r])
                if counts[self.role_starts[r] + j]
            }
            for r, role in enumerate(self.roles)
        }

    def count_label(self, counts: np.ndarray) -> str:
        """Human-readable count profile, e.g. ``"buyers: bid x3, pass x1; sellers: ask x2"``."""
        return "; ".join(
            f"{role}: " + ", ".join(f"{label} x{n}" for label, n in entries.items())
            for role, entries in self.count_dict(counts).items()
        )

    def mixed_profile(self, profile: Sequence[np.ndarray] | np.ndarray) -> list[np.ndarray]:
        """Validate a mixture (one probability vector per role, or one flat vector) and return it."""
        if isinstance(profile, np.ndarray) and profile.ndim == 1 and profile.size == self.num_strategies:
            profile = [profile[self.role_slice(r)].astype(float) for r in range(self.num_roles)]
        if len(profile) != self.num_roles:
            raise InvalidProfileError(f"a mixture needs one entry per role ({self.num_roles}); got {len(profile)}")
        mixed = []
        for r, (entry, size) in enumerate(zip(profile, self.shape, strict=True)):
            vector = np.asarray(entry, dtype=float)
            if vector.shape != (size,):
                raise InvalidProfileError(
                    f"role {self.roles[r]!r}: mixture has shape {vector.shape}, expected ({size},)"
                )
            if not np.isfinite(vector).all() or (vector < -PROFILE_SUM_TOLERANCE).any():
                raise InvalidProfileError(
                    f"role {self.roles[r]!r}: probabilities must be finite and >= 0; got {vector}"
                )
            total = vector.sum()
            if abs(total - 1.0) > PROFILE_SUM_TOLERANCE:
                raise InvalidProfileError(f"role {self.roles[r]!r}: probabilities sum to {total:.9g}, not 1")
            vector = np.clip(vector, 0.0, None)
            mixed.append(vector / vector.sum())
        return mixed

    def uniform_mixture(self) -> list[np.ndarray]:
        """Every role mixing uniformly over its strategies."""
        return [np.full(size, 1.0 / size) for size in self.shape]

    # ----------------------------------------------------------------- costs
    def _tables(self) -> tuple[np.ndarray, ...]:
        """For deviation costs: which rows have a player on each strategy, the others' counts, their coefficients."""
        if self._deviation_tables is None:
            counts = self._counts
            width = self.num_strategies
            # others[p, s, :] = the counts of everyone but one player of strategy s in profile p
            others = np.repeat(counts[:, None, :], width, axis=1) - np.eye(width, dtype=np.int64)[None]
            valid = counts > 0
            others = np.where(valid[:, :, None], others, 0)
            coefficient = np.zeros(counts.shape)
            for r in range(self.num_roles):
                part = others[:, :, self.role_slice(r)]
                coefficient += _log_multinomial(part)
            coefficient = np.where(valid, coefficient, -np.inf)
            values = np.where(valid, np.nan_to_num(self._costs, nan=0.0), 0.0)
            self._deviation_tables = (others.astype(float), coefficient, values, valid)
        return self._deviation_tables

    def deviation_costs_batch(self, mixtures: Sequence[np.ndarray]) -> list[np.ndarray]:
        """:meth:`deviation_costs` of a batch: ``mixtures[r]`` has shape ``(B, |S_r|)``; so does each result."""
        self.require_complete("computing deviation costs")
        others, coefficient, values, _ = self._tables()
        flat = np.concatenate([np.asarray(m, dtype=float) for m in mixtures], axis=1)  # (B, S)
        with np.errstate(divide="ignore"):
            logs = np.where(flat > 0, np.log(np.where(flat > 0, flat, 1.0)), _LOG_ZERO)
        # log probability that the others are in configuration others[p, s]: (B, P, S)
        log_weight = np.einsum("pst,bt->bps", others, logs) + coefficient[None]
        weight = np.exp(log_weight)
        result = np.einsum("bps,ps->bs", weight, values)
        return [result[:, self.role_slice(r)] for r in range(self.num_roles)]

    def deviation_costs(self, mixture: Sequence[np.ndarray] | np.ndarray) -> list[np.ndarray]:
        """Each role's cost of each strategy for one player deviating to it while all others play ``mixture``.

        gameanalysis calls the negation ``deviation_payoffs``: the player's own role mixes
        over its ``N_r - 1`` other players, every other role over all of its players.
        """
        mixed = self.mixed_profile(mixture)
        return [row[0] for row in self.deviation_costs_batch([m[None] for m in mixed])]

    def expected_costs(self, mixture: Sequence[np.ndarray] | np.ndarray) -> np.ndarray:
        """Each role's expected cost per player under ``mixture``; shape ``(R,)``."""
        mixed = self.mixed_profile(mixture)
        return np.array([d @ m for d, m in zip(self.deviation_costs(mixed), mixed, strict=True)])

    def player_regrets(self, mixture: Sequence[np.ndarray] | np.ndarray) -> np.ndarray:
        """Each role's gain from its best unilateral deviation, shape ``(R,)``, all >= 0."""
        mixed = self.mixed_profile(mixture)
        deviations = self.deviation_costs(mixed)
        return np.array([max(0.0, float(d @ m - d.min())) for d, m in zip(deviations, mixed, strict=True)])

    def regret(self, mixture: Sequence[np.ndarray] | np.ndarray) -> float:
        """The most any player gains by deviating from ``mixture`` (gameanalysis' ``mixture_regret``)."""
        return float(self.player_regrets(mixture).max())

    def social_cost(self, mixture: Sequence[np.ndarray] | np.ndarray) -> float:
        """Expected total cost of all players under ``mixture``."""
        return float(self.expected_costs(mixture) @ np.array(self.role_players, dtype=float))

    # ------------------------------------------------------ count profiles (pure)
    def _deviation_rows(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """For every (profile, from-strategy, to-strategy in the same role): the row after the move.

        Returns ``(source, target, rows)``: arrays of shape ``(P, S, S)`` — ``rows[p, s, t]`` is the
        profile reached when one player moves from ``s`` to ``t`` (``-1`` where that is not a
        move: nobody on ``s``, a different role, or ``s == t``).
        """
        counts = self._counts
        width = self.num_strategies
        same_role = self._role_of[:, None] == self._role_of[None, :]
        rows = np.full((self.num_profiles, width, width), -1, dtype=np.int64)
        for s in range(width):
            for t in range(width):
                if s == t or not same_role[s, t]:
                    continue
                movable = np.flatnonzero(counts[:, s] > 0)
                moved = counts[movable].copy()
                moved[:, s] -= 1
                moved[:, t] += 1
                rows[movable, s, t] = [self._index[row.tobytes()] for row in moved]
        return counts, self._costs, rows

    def count_regrets(self, counts: np.ndarray | Sequence[int]) -> np.ndarray:
        """Each role's regret at a count profile: the most one of its players gains by switching, shape ``(R,)``."""
        row = int(self.profile_indices(np.asarray(counts)[None])[0])
        return self._regrets_of_rows(np.array([row]))[0]

    def _regrets_of_rows(self, rows: np.ndarray) -> np.ndarray:
        counts = self._counts[rows]
        if self._missing[rows].any():
            self.require_complete("the regret of a count profile")
        regrets = np.zeros((len(rows), self.num_roles))
        for r in range(self.num_roles):
            part = self.role_slice(r)
            for s in range(part.start, part.stop):
                for t in range(part.start, part.stop):
                    if s == t:
                        continue
                    moved = counts.copy()
                    on = moved[:, s] > 0
                    if not on.any():
                        continue
                    moved[on, s] -= 1
                    moved[on, t] += 1
                    targets = self.profile_indices(moved[on])
                    if self._missing[targets].any():
                        self.require_complete("the regret of a count profile")
                    gain = self._costs[rows[on], s] - self._costs[targets, t]
                    regrets[on, r] = np.maximum(regrets[on, r], gain)
        return np.maximum(regrets, 0.0)

    def count_costs(self, counts: np.ndarray | Sequence[int]) -> np.ndarray:
        """Each role's mean cost per player at a count profile, shape ``(R,)``."""
        vector = np.asarray(counts)
        row = int(self.profile_indices(vector[None])[0])
        if self._missing[row]:
            raise IncompleteGameError(f"profile {self.count_label(vector)} has no costs")
        values = np.where(vector > 0, self._costs[row], 0.0) * vector
        return np.array(
            [values[self.role_slice(r)].sum() / self.role_players[r] for r in range(self.num_roles)], dtype=float
        )

    def pure_equilibria(self, tolerance: float = DEFAULT_TOLERANCE) -> list[np.ndarray]:
        """Every count profile at which no player gains more than ``tolerance`` (relative to :attr:`cost_scale`).

        Returned in canonical order, as count vectors (:meth:`count_dict` turns one into
        gameanalysis' ``{role: {strategy: count}}``).
        """
        self.require_complete("finding pure equilibria")
        regrets = self._regrets_of_rows(np.arange(self.num_profiles)).max(axis=1)
        return [self._counts[k].copy() for k in np.flatnonzero(regrets <= tolerance * self.cost_scale)]

    # ------------------------------------------------------------ restriction
    def restrict(self, subsets: Sequence[Sequence[int | str]]) -> RoleSymmetricGame:
        """The game in which role ``r`` may only use ``subsets[r]`` (indices within the role or labels)."""
        keep: list[int] = []
        labels: list[list[str]] = []
        for r, chosen in enumerate(strategy_subsets(subsets, self.strategies, self.roles, "role")):
            keep += [self.role_starts[r] + j for j in chosen]
            labels.append([self.strategies[r][j] for j in chosen])
        columns = np.array(keep, dtype=np.int64)
        dropped = np.setdiff1d(np.arange(self.num_strategies), columns)
        rows = np.flatnonzero((self._counts[:, dropped] == 0).all(axis=1) & ~self._missing)
        return RoleSymmetricGame(
            self.roles,
            self.role_players,
            labels,
            self._counts[np.ix_(rows, columns)],
            self._costs[np.ix_(rows, columns)],
            self.title,
        )

    # ------------------------------------------------------------- conversion
    def player_names(self) -> list[str]:
        """Names of the players of :meth:`to_metagame`: ``<role>_1 .. <role>_N_r``, role after role."""
        return [f"{role}_{k + 1}" for role, n in zip(self.roles, self.role_players, strict=True) for k in range(n)]

    def to_metagame(self, max_profiles: int = 2_000_000) -> MetaGame:
        """The full normal form: one player per seat, ``prod |S_r| ** N_r`` pure profiles.

        Raises :class:`InvalidProfileError` when that is more than ``max_profiles``.
        """
        seats = [r for r, n in enumerate(self.role_players) for _ in range(n)]
        shape = [self.shape[r] for r in seats]
        size = math.prod(shape)
        if size > max_profiles:
            raise InvalidProfileError(
                f"the normal form has {size:,} pure profiles, more than max_profiles={max_profiles:,}"
            )
        grid = np.indices(shape).reshape(len(seats), -1).T  # (size, seats): each seat's strategy within its role
        global_choice = grid + np.array([self.role_starts[r] for r in seats])
        counts = np.zeros((size, self.num_strategies), dtype=np.int64)
        for seat in range(len(seats)):
            np.add.at(counts, (np.arange(size), global_choice[:, seat]), 1)
        rows = self.profile_indices(counts)
        costs = self._costs[rows[:, None], global_choice]  # (size, seats)
        tensor = costs.reshape(*shape, len(seats))
        strategies = [self.strategies[r] for r in seats]
        return MetaGame(tensor, strategies, self.player_names(), self.title)

    @classmethod
    def from_metagame(
        cls,
        game: MetaGame,
        roles: Mapping[str, Sequence[str]] | None = None,
        *,
        tolerance: float = DEFAULT_TOLERANCE,
        average: bool = False,
    ) -> RoleSymmetricGame:
        """The role-symmetric form of a normal-form game whose players are interchangeable within roles.

        Parameters
        ----------
        game : MetaGame
            Complete, or not: a count profile is known when any seat assignment of it is (the
        permutations that are known must agree); one none of whose assignments is known is missing.
        roles : mapping of role name to player names, optional
            Which players form each role (default: one role ``"all"`` of every player). The
            players of a role must share their strategy labels.
        tolerance : float
            Relative to the cost range: how far two seats' costs in permuted profiles may
            differ before the game is refused as not role-symmetric.
        average : bool
            Symmetric only in expectation (a Monte Carlo game): no check; each strategy's cost in a
            count profile is the mean over the seats playing it in all of the profile's known seat
            assignments (:attr:`symmetry_spread` keeps the largest difference averaged away).

        Raises
        ------
        InvalidProfileError
            Naming a profile where the symmetry fails.
        """
        if roles is None:
            roles = {"all": list(game.players)}
        seat_role: dict[str, int] = {}
        for r, (role, members) in enumerate(roles.items()):
            for member in members:
                if member not in game.players:
                    raise InvalidProfileError(f"role {role!r}: no player {member!r} in the game")
                if member in seat_role:
                    raise InvalidProfileError(f"player {member!r} is in two roles")
                seat_role[member] = r
        if set(seat_role) != set(game.players):
            left = [p for p in game.players if p not in seat_role]
            raise InvalidProfileError(f"players {left} are in no role")
        role_names = list(roles)
        labels: list[tuple[str, ...]] = []
        for role, members in roles.items():
            sets = {game.strategies[game.players.index(m)] for m in members}
            if len(sets) != 1:
                raise InvalidProfileError(f"role {role!r}: its players have different strategy labels")
            labels.append(next(iter(sets)))
        shell = cls(role_names, [len(m) for m in roles.values()], labels)
        seat_offset = np.array([shell.role_starts[seat_role[p]] for p in game.players])
        grid = np.indices(game.shape).reshape(game.num_players, -1).T
        global_choice = grid + seat_offset
        size = len(grid)
        counts = np.zeros((size, shell.num_strategies), dtype=np.int64)
        for seat in range(game.num_players):
            np.add.at(counts, (np.arange(size), global_choice[:, seat]), 1)
        rows = shell.profile_indices(counts)
        flat_costs = game.costs.reshape(size, game.num_players)
        known = np.isfinite(flat_costs).all(axis=1)  # a missing profile says nothing about its count profile
        cells = (np.repeat(rows[known], game.num_players), global_choice[known].reshape(-1))
        values = flat_costs[known].reshape(-1)
        grid = grid[known]
        low = np.full(shell._counts.shape, np.inf)
        high = np.full(shell._counts.shape, -np.inf)
        np.minimum.at(low, cells, values)
        np.maximum.at(high, cells, values)
        spread = high[cells] - low[cells]
        clash = spread > tolerance * game.cost_scale
        if average:
            sums = np.zeros(shell._counts.shape)
            seats = np.zeros(shell._counts.shape)
            np.add.at(sums, cells, values)
            np.add.at(seats, cells, 1.0)
            table = np.full(shell._counts.shape, np.nan)
            seen = seats > 0
            table[seen] = sums[seen] / seats[seen]
            averaged = cls(role_names, shell.role_players, labels, shell._counts, table, game.title)
            averaged.symmetry_spread = float(spread.max()) if len(spread) else 0.0
            return averaged
        if clash.any():
            k = int(np.flatnonzero(clash)[0])
            profile, seat = divmod(k, game.num_players)
            raise InvalidProfileError(
                f"not role-symmetric: in profile {game.profile_label(tuple(grid[profile]))}, player "
                f"{game.players[seat]!r} costs {values[k]:.9g}, but players of its role on the same strategy cost "
                f"from {low[cells][k]:.9g} to {high[cells][k]:.9g} in the permutations of that profile"
            )
        table = np.full(shell._counts.shape, np.nan)
        seen = np.isfinite(low)
        table[seen] = (low[seen] + high[seen]) / 2
        return cls(role_names, shell.role_players, labels, shell._counts, table, game.title)
