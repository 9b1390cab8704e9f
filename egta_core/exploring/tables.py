"""The tables the exploration loop reads (:class:`~egta_core.exploring.contract.ExplorableTable`).

- :class:`CountingTable` — a complete normal-form game (a game file), each distinct cell read counted
  as a simulation; the whole table gives the answer's regret in the whole game for free.
- :class:`DomainTable` — a domain's role-sequence game from a state, each profile simulated when the
  loop first reads it through the one profile-evaluation engine (cache, executor, retries); a noisy
  simulator is read as the mean of ``samples`` seeded realizations.
- :class:`RoleSymmetricTable` — a complete role-symmetric game: one population per *role* (every
  player of a role shares it), cells are count profiles.
- :class:`FunctionTable` — a cost function of each player's parameter vector: an *open* strategy set
  that an oracle grows with :meth:`FunctionTable.add` (the parametric oracle's table).

**Seeds.** A noisy simulator's realization ``s`` is seeded ``sample_seed(seed, s)`` whatever profile
is simulated, in whatever order or process: every profile of realization ``s`` sees the same noise
(common random numbers), so a cell's value depends only on the profile and the sample index — 1, 2
or 4 workers give the same costs and so the same populations, and a rerun with the cache simulates
nothing new (each realization has its own cache key).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from typing import Any, cast

import numpy as np

from egta_core.errors import EgtaError
from egta_core.games.metagame import MetaGame


def _expected_costs(block: np.ndarray, player: int, others: Sequence[np.ndarray]) -> np.ndarray:
    """Player ``player``'s expected cost of each of its strategies in ``block`` (its axis whole, the others'
    axes their supports) against the others' probabilities ``others`` (in player order, ``player`` skipped)."""
    values = block[..., player]
    axis = 0
    for j in range(values.ndim):
        if j == player:
            axis += 1
            continue
        values = np.tensordot(values, others[j if j < player else j - 1], axes=([axis], [0]))
    return values


def _sampling_bound(game: Any, confidence: float) -> float:
    """Hoeffding's bound on every mean cost's error of a sampled game (0 for a game without samples)."""
    if getattr(game, "samples", None) is None:
        return 0.0
    from egta_core.games.samples import hoeffding_epsilon

    return hoeffding_epsilon(game, confidence=confidence)


class _NormalFormTable:
    """What every normal-form table shares: restricted games and deviation values from :meth:`block`."""

    players: tuple[str, ...]

    @property
    def strategies(self) -> tuple[tuple[str, ...], ...]:
        raise NotImplementedError

    @property
    def shape(self) -> tuple[int, ...]:
        raise NotImplementedError

    @property
    def noise_bound(self) -> float:
        """0: exact costs (a sampled table overrides it)."""
        return 0.0

    def block(self, indices: Sequence[Sequence[int] | np.ndarray]) -> np.ndarray:
        """Costs of every profile in the product of ``indices`` (one index list per player)."""
        raise NotImplementedError

    def restricted(self, populations: Sequence[Sequence[int]]) -> MetaGame:
        """The restricted game over ``populations``, labelled with the strategies' names."""
        labels = [[self.strategies[i][s] for s in pop] for i, pop in enumerate(populations)]
        return MetaGame(self.block(populations), labels, list(self.players))

    def values(self, player: int, mixed: Sequence[np.ndarray], candidates: Sequence[int]) -> np.ndarray:
        """Expected cost of each of ``candidates`` for ``player``, reading only the others' supports."""
        supports = [np.flatnonzero(np.asarray(m) > 0) for m in mixed]
        indices = [np.asarray(candidates, dtype=np.int64) if j == player else supports[j] for j in range(len(mixed))]
        block = self.block(indices)
        others = [np.asarray(mixed[j])[supports[j]] for j in range(len(mixed)) if j != player]
        return _expected_costs(block, player, others)


class _ReadAsSimulated(_NormalFormTable):
    """A fixed strategy set read profile by profile: the labels, the shape and the largest cost read so far."""

    _shape: tuple[int, ...]
    _strategies: tuple[tuple[str, ...], ...]
    _largest: float

    @property
    def strategies(self) -> tuple[tuple[str, ...], ...]:
        return self._strategies

    @property
    def shape(self) -> tuple[int, ...]:
        return self._shape

    @property
    def total_cells(self) -> int:
        """Profiles of the whole game."""
        return math.prod(self._shape)

    @property
    def scale(self) -> float:
        """The largest absolute cost read so far (ties are relative to it)."""
        return max(self._largest, 1e-300)


class CountingTable(_NormalFormTable):
    """A complete game's cost table read block by block, each distinct cell counted once.

    A sampled game (:attr:`MetaGame.samples`) is read at its means; :attr:`noise_bound` is then the
    Hoeffding bound on every mean's error at ``confidence``
    (:func:`~egta_core.games.samples.hoeffding_epsilon`).
    """

    def __init__(self, game: MetaGame, *, confidence: float = 0.95) -> None:
        game.require_complete("exploring a table")
        self.game = game
        self.costs = game.costs
        self.seen = np.zeros(game.shape, dtype=bool)
        self.players = tuple(game.players)
        self._strategies = tuple(tuple(s) for s in game.strategies)
        self._bound = _sampling_bound(game, confidence)

    @property
    def strategies(self) -> tuple[tuple[str, ...], ...]:
        return self._strategies

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(self.game.shape)

    @property
    def total_cells(self) -> int:
        """Profiles of the whole game."""
        return int(np.prod(self.game.shape))

    @property
    def scale(self) -> float:
        return self.game.cost_scale

    @property
    def noise_bound(self) -> float:
        return self._bound

    def block(self, indices: Sequence[Sequence[int] | np.ndarray]) -> np.ndarray:
        grid = np.ix_(*[np.asarray(i, dtype=np.int64) for i in indices])
        self.seen[grid] = True
        return self.costs[grid]

    @property
    def cells(self) -> int:
        """Distinct cells read."""
        return int(self.seen.sum())

    def regret(self, mixed: Sequence[np.ndarray]) -> float:
        """The regret of a mixed profile in the whole game (from the whole table: not counted as cells)."""
        return float(self.game.regret(list(mixed)))


class DomainTable(_ReadAsSimulated):
    """A domain's role-sequence game from a state, simulated cell by cell as the loop reads it.

    Cells are evaluated by the one profile-evaluation engine (through
    :class:`~egta_core.planning.exploration.ProfileOracle`: the cache, the executor, retries and failures
    as in every build), so a rerun with the same cache simulates nothing new. :attr:`cells` counts the
    distinct profiles read; :attr:`simulated` those simulated now (the rest came from the cache). A noisy
    simulator (or ``samples > 1``) is read as the mean of ``samples`` realizations seeded as the module
    docstring says. The whole game is never built: :meth:`regret` is NaN unless ``check`` builds it once.
    """

    def __init__(
        self,
        domain: Any,
        state: np.ndarray,
        *,
        k: int,
        steps_per_role: int,
        cache: Any = None,
        check: bool = False,
        samples: int = 1,
        seed: int = 0,
        executor: Any = None,
        parallelism: int = 1,
        confidence: float = 0.95,
    ) -> None:
        from egta_core.building.builder import (
            build_context,
            domain_source,
            sample_context,
            sample_seed,
            sequence_labels,
        )
        from egta_core.contracts import Stochastic, implements
        from egta_core.planning.exploration import ProfileOracle

        if samples < 1:
            raise EgtaError(f"samples must be at least 1, got {samples}")
        self.domain, self.state, self.k, self.steps_per_role = domain, np.asarray(state, dtype=float), k, steps_per_role
        source = domain_source(domain)
        noisy = implements(source, Stochastic) and bool(source.is_stochastic)
        if samples > 1 and not noisy:
            raise EgtaError(f"domain {domain.name!r} is deterministic with these parameters: samples must be 1")
        self.samples, self.seed, self.confidence = (samples if noisy else 1), int(seed), float(confidence)
        options = {"k": k, "steps_per_role": steps_per_role, "executor": executor, "parallelism": parallelism}
        if noisy:
            base = build_context(domain, self.state, steps_per_role) if cache is not None else None
            self.oracles = [
                ProfileOracle(
                    domain,
                    self.state,
                    cache=cache,
                    source=cast(Any, source).sample(sample_seed(self.seed, s)),
                    cache_context=None if base is None else sample_context(base, self.seed, s),
                    **options,
                )
                for s in range(self.samples)
            ]
        else:
            self.oracles = [ProfileOracle(domain, self.state, cache=cache, **options)]
        self.oracle = self.oracles[0]
        self.noisy = noisy
        self._shape = tuple(len(r) ** k for r in domain.roles)
        self.players = (
            tuple(domain.players) if hasattr(domain, "players") else tuple(f"P{i + 1}" for i in range(len(self._shape)))
        )
        self._strategies = tuple(tuple(sequence_labels(list(r), k)) for r in domain.roles)
        self.check = check
        self._largest = 0.0
        self._low = np.full(len(self._shape), np.inf)
        self._high = np.full(len(self._shape), -np.inf)

    @property
    def noise_bound(self) -> float:
        """With noise: Hoeffding's bound on every mean's error at ``confidence``, from the range of the samples
        read so far and a union bound over every cell of the whole game; 0 for a deterministic simulator."""
        if not self.noisy:
            return 0.0
        width = float(np.max(self._high - self._low)) if np.isfinite(self._low).all() else math.inf
        tests = self.total_cells * len(self._shape)
        return width * math.sqrt(math.log(2 * tests / (1.0 - self.confidence)) / (2 * self.samples))

    def block(self, indices: Sequence[Sequence[int] | np.ndarray]) -> np.ndarray:
        """Costs of every profile in the product of ``indices``, simulating those not read before."""
        lists = [[int(s) for s in i] for i in indices]
        profiles = list(itertools.product(*lists))
        draws = np.stack([oracle.costs(profiles) for oracle in self.oracles])  # (S, P, N)
        self._low = np.minimum(self._low, draws.min(axis=(0, 1)))
        self._high = np.maximum(self._high, draws.max(axis=(0, 1)))
        costs = draws.mean(axis=0).reshape(*[len(i) for i in lists], len(self._shape))
        self._largest = max(self._largest, float(np.abs(costs).max()))
        return costs

    @property
    def cells(self) -> int:
        """Distinct profiles read."""
        return self.oracle.evaluated

    @property
    def simulated(self) -> int:
        """Profile simulations run now (each realization of each profile; the rest came from the cache)."""
        return sum(oracle.simulated for oracle in self.oracles)

    def regret(self, mixed: Sequence[np.ndarray]) -> float:
        """With ``check``: the regret in the whole game, built once here (not counted as cells); else NaN."""
        if not self.check:
            return math.nan
        from egta_core.building.builder import build_domain_game

        game, _ = build_domain_game(
            self.domain,
            self.state,
            k=self.k,
            steps_per_role=self.steps_per_role,
            samples=self.samples,
            seed=self.seed,
        )
        return float(game.regret(list(mixed)))


class CostOracleTable(_ReadAsSimulated):
    """Any cost oracle of pure profiles as a table — the planner's view of a domain through a utility design.

    ``oracle`` follows :class:`~egta_core.planning.exploration.CostOracle` (``costs(profiles) -> (P, N)``,
    ``strategies``, ``num_players``, ``evaluated``, ``simulated``): a
    :class:`~egta_core.planning.exploration.ProfileOracle`, or one seen through a utility design
    (:class:`~egta_core.planning.utilities.UtilityOracle`). Its regret is not computable (NaN).
    """

    def __init__(self, oracle: Any, *, players: Sequence[str] | None = None) -> None:
        self.oracle = oracle
        self._shape = tuple(int(s) for s in oracle.strategies)
        self.players = tuple(players) if players is not None else tuple(f"P{i + 1}" for i in range(len(self._shape)))
        self._strategies = tuple(tuple(str(s) for s in range(size)) for size in self._shape)
        self._largest = 0.0

    @property
    def cells(self) -> int:
        return int(self.oracle.evaluated)

    @property
    def simulated(self) -> int:
        """Profiles the oracle simulated (the rest came from a cache)."""
        return int(self.oracle.simulated)

    def block(self, indices: Sequence[Sequence[int] | np.ndarray]) -> np.ndarray:
        lists = [[int(s) for s in i] for i in indices]
        costs = self.oracle.costs(list(itertools.product(*lists)))
        self._largest = max(self._largest, float(np.abs(costs).max()))
        return costs.reshape(*[len(i) for i in lists], len(self._shape))

    def regret(self, mixed: Sequence[np.ndarray]) -> float:
        """Not computable without the whole game: NaN."""
        return math.nan


class RoleSymmetricTable:
    """A complete role-symmetric game read by role populations; each count profile read is one cell.

    The loop's "players" are the game's roles: every player of role ``r`` draws from the role's one
    population, the restricted game is the role-symmetric game over the populations (solved by any
    solver that takes role-symmetric games), and a role's best response is against the mixture every
    other player — its own role's others included — plays. A deviation value reads only the count
    profiles with one player of the role on the candidate and everyone else in the supports.
    """

    def __init__(self, game: Any, *, confidence: float = 0.95) -> None:
        game.require_complete("exploring a table")
        self.game = game
        self.players = tuple(game.roles)
        self._strategies = tuple(tuple(s) for s in game.strategies)
        self._counts = np.asarray(game.counts)
        self.seen = np.zeros(len(self._counts), dtype=bool)
        self._bound = _sampling_bound(game, confidence)

    @property
    def strategies(self) -> tuple[tuple[str, ...], ...]:
        return self._strategies

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(self.game.shape)

    @property
    def total_cells(self) -> int:
        """Count profiles of the whole game."""
        return int(self.game.num_profiles)

    @property
    def scale(self) -> float:
        return float(self.game.cost_scale)

    @property
    def noise_bound(self) -> float:
        return self._bound

    @property
    def cells(self) -> int:
        """Distinct count profiles read."""
        return int(self.seen.sum())

    def _columns(self, role: int, strategies: Sequence[int] | np.ndarray) -> np.ndarray:
        return self.game.role_slice(role).start + np.asarray(strategies, dtype=np.int64)

    def restricted(self, populations: Sequence[Sequence[int]]) -> Any:
        """The role-symmetric game over the populations; its count profiles are marked read."""
        inside = np.zeros(self._counts.shape[1], dtype=bool)
        for r, pop in enumerate(populations):
            inside[self._columns(r, pop)] = True
        self.seen |= (self._counts[:, ~inside] == 0).all(axis=1)
        return self.game.restrict([list(p) for p in populations])

    def values(self, player: int, mixed: Sequence[np.ndarray], candidates: Sequence[int]) -> np.ndarray:
        """Role ``player``'s deviation cost of each of ``candidates`` against ``mixed`` (one mixture per role)."""
        inside = np.zeros(self._counts.shape[1], dtype=bool)
        for r, m in enumerate(mixed):
            inside[self._columns(r, np.flatnonzero(np.asarray(m) > 0))] = True
        for column in self._columns(player, candidates):
            others = self._counts.copy()
            others[:, column] -= 1  # the deviating player off, everyone else must be in the supports
            self.seen |= (self._counts[:, column] > 0) & (others[:, ~inside] == 0).all(axis=1)
        deviation = self.game.deviation_costs([np.asarray(m, dtype=float) for m in mixed])[player]
        return deviation[np.asarray(candidates, dtype=np.int64)]

    def regret(self, mixed: Sequence[np.ndarray]) -> float:
        """The mixture's regret in the whole game (from the whole table: not counted as cells)."""
        return float(self.game.regret([np.asarray(m, dtype=float) for m in mixed]))


class FunctionTable(_NormalFormTable):
    """Strategies are parameter vectors; a profile's costs are ``cost(params)`` — an open strategy set.

    Parameters
    ----------
    cost : callable
        ``cost([x_1, ..., x_N]) -> (N,)``: every player's cost (lower is better) when player ``i`` plays
        the parameter vector ``x_i``. Each call is one simulation (:attr:`simulations`).
    starts : sequence of sequence of array-like
        Each player's first strategies (parameter vectors); the table grows with :meth:`add`.
    players : sequence of str, optional
    decimals : int
        Two vectors equal after rounding to this many decimals are the same strategy.

    :meth:`regret` is the regret in the game over every strategy added so far — the largest game this
    table can evaluate; the profiles it needs are simulated then (counted in :attr:`simulations`, not in
    :attr:`cells`).
    """

    def __init__(
        self,
        cost: Callable[[Sequence[np.ndarray]], Any],
        starts: Sequence[Sequence[Any]],
        *,
        players: Sequence[str] | None = None,
        decimals: int = 9,
    ) -> None:
        if not starts or any(len(s) == 0 for s in starts):
            raise EgtaError("a function table needs at least one start strategy per player")
        self.cost = cost
        self.decimals = int(decimals)
        self.players = tuple(players) if players is not None else tuple(f"P{i + 1}" for i in range(len(starts)))
        if len(self.players) != len(starts):
            raise EgtaError(f"{len(self.players)} player names for {len(starts)} players")
        self._params: list[list[np.ndarray]] = [[] for _ in starts]
        self._keys: list[dict[tuple[float, ...], int]] = [{} for _ in starts]
        for i, group in enumerate(starts):
            for x in group:
                self.add(i, x)
        self._known: dict[tuple[int, ...], np.ndarray] = {}
        self.simulations = 0
        self._largest = 0.0

    @property
    def strategies(self) -> tuple[tuple[str, ...], ...]:
        return tuple(tuple("(" + ", ".join(f"{v:.6g}" for v in x) + ")" for x in params) for params in self._params)

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(p) for p in self._params)

    @property
    def total_cells(self) -> int:
        """Profiles of the game over every strategy added so far."""
        return math.prod(self.shape)

    @property
    def scale(self) -> float:
        return max(self._largest, 1e-300)

    def parameters(self, player: int, strategy: int) -> np.ndarray:
        """Player ``player``'s strategy ``strategy`` as its parameter vector."""
        return self._params[player][strategy]

    def add(self, player: int, params: Any) -> int:
        """Add a parameter vector to ``player``'s strategies (or find it); its strategy index."""
        x = np.atleast_1d(np.asarray(params, dtype=float)).copy()
        if not np.isfinite(x).all():
            raise EgtaError(f"player {self.players[player]!r}: a strategy's parameters must be finite, got {x}")
        key = tuple(np.round(x, self.decimals).tolist())
        if key not in self._keys[player]:
            x.flags.writeable = False
            self._keys[player][key] = len(self._params[player])
            self._params[player].append(x)
        return self._keys[player][key]

    def evaluate(self, params: Sequence[np.ndarray]) -> np.ndarray:
        """One simulation: every player's cost when player ``i`` plays ``params[i]``, checked."""
        self.simulations += 1
        costs = np.asarray(self.cost([np.asarray(x, dtype=float) for x in params]), dtype=float)
        if costs.shape != (len(self.players),):
            raise EgtaError(
                f"the cost function returned shape {costs.shape} for {len(self.players)} players; it must return "
                f"one cost per player, shape ({len(self.players)},)"
            )
        if not np.isfinite(costs).all():
            raise EgtaError(f"the cost function returned {costs} at {[list(x) for x in params]}: costs must be finite")
        return costs

    def block(self, indices: Sequence[Sequence[int] | np.ndarray]) -> np.ndarray:
        lists = [[int(s) for s in i] for i in indices]
        rows = []
        for profile in itertools.product(*lists):
            if profile not in self._known:
                value = self.evaluate([self._params[i][s] for i, s in enumerate(profile)])
                self._known[profile] = value
                self._largest = max(self._largest, float(np.abs(value).max()))
            rows.append(self._known[profile])
        return np.array(rows).reshape(*[len(i) for i in lists], len(self.players))

    @property
    def cells(self) -> int:
        """Distinct profiles read by the loop (simulations an oracle ran are in :attr:`simulations`)."""
        return len(self._known)

    def regret(self, mixed: Sequence[np.ndarray]) -> float:
        """The regret in the game over every strategy added so far (its missing profiles simulated now)."""
        game = MetaGame(self.block([range(s) for s in self.shape]))
        padded = [np.pad(np.asarray(m, dtype=float), (0, s - len(m))) for m, s in zip(mixed, self.shape, strict=True)]
        return float(game.regret(padded))


__all__ = ["CostOracleTable", "CountingTable", "DomainTable", "FunctionTable", "RoleSymmetricTable"]
